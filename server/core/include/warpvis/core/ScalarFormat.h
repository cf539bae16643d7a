#pragma once
// How a time step's scalars are stored on their way to the GPU and in the scalar texture: the
// values as read (float32, R32F) or quantised to 16 or 8 bits (unorm16 R16, unorm8 R8; the
// paper's 8-bit storage). One enum for the whole pipeline: the stream quantises to it
// (stream/Quantize.h), scenes and the protocol choose it, the renderer stores it.

#include <warpvis/core/Result.h>

#include <cstddef>
#include <string>

namespace warpvis {

enum class ScalarFormat { Unorm8, Unorm16, Float32 };
const char* toString(ScalarFormat f);  // "unorm8", "unorm16", "float32"
// The error names the text and the three words.
Result<ScalarFormat> parseScalarFormat(const std::string& text);
std::size_t bytesPerValue(ScalarFormat f);

}  // namespace warpvis
