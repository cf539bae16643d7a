#pragma once
// How a rendered frame is compressed: JPEG (lossy, the interactive default) or PNG (lossless).
// One enum for the encoder (encode::EncodeOptions) and the wire (the frame header's byte 24,
// whose values these are: they must not change).

#include <cstdint>

namespace warpvis {

enum class ImageEncoding : std::uint8_t { Jpeg = 0, Png = 1 };
const char* toString(ImageEncoding e);  // "jpeg", "png"

}  // namespace warpvis
