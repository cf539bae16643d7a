#pragma once
// The payload of one VTK XML <DataArray>: where its bytes come from (raw appended bytes or base64
// text), the optional byte-count or zlib block header in front of them, and the conversion of
// the values to double. Knows nothing of XML: the reader passes what the attributes said.

#include <warpvis/core/Result.h>

#include "VtkBase64.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace warpvis::grid::vtk::detail {

enum class ScalarType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

std::optional<ScalarType> parseScalarType(std::string_view name);
std::size_t scalarBytes(ScalarType type);

// What the <VTKFile> attributes say about every binary payload in the file.
struct BinaryLayout {
  bool bigEndian = false;       // byte_order="BigEndian": values and header integers alike
  std::size_t headerBytes = 4;  // header_type="UInt32" (4) or "UInt64" (8)
  bool zlib = false;            // compressor="vtkZLibDataCompressor"
  std::int64_t maxBytes = 0;    // no declared size above this is allocated
};

// A binary payload's bytes: either raw (appended encoding="raw") or base64 text (format="binary",
// appended encoding="base64"), read front to back, never past the end.
class EncodedBytes {
 public:
  static EncodedBytes raw(std::string_view bytes) { return EncodedBytes(bytes, false); }
  static EncodedBytes base64(std::string_view text) { return EncodedBytes(text, true); }

  // Appends exactly `count` bytes to `out`; fails, without allocating them, when fewer remain.
  Result<void> read(std::size_t count, std::vector<std::uint8_t>& out, const std::string& what);

  // The most bytes that are left to read.
  std::size_t remainingBound() const { return mIsBase64 ? mBase64.remainingBound() : mData.size() - mRawPos; }

 private:
  EncodedBytes(std::string_view data, bool isBase64) : mData(data), mIsBase64(isBase64), mBase64(data) {}

  std::string_view mData;
  bool mIsBase64;
  std::size_t mRawPos = 0;
  Base64Reader mBase64;
};

// Reads a payload that must decode to exactly `expectedBytes` bytes: [byte count][data] when
// uncompressed, [block count][block size][last block size][compressed sizes…][blocks…] when
// zlib-compressed. Every size the header declares is checked against `expectedBytes` and
// `layout.maxBytes` before anything is allocated or inflated.
Result<std::vector<std::uint8_t>> readPayload(EncodedBytes& in, const BinaryLayout& layout,
                                              std::uint64_t expectedBytes);

// Converts `bytes` (a whole number of values of `type`, in the file's byte order) to doubles.
// 64-bit integers above 2^53 lose their low bits, as they would in any double array.
std::vector<double> toDoubles(const std::vector<std::uint8_t>& bytes, ScalarType type, bool bigEndian);

// Parses exactly `count` whitespace-separated numbers (format="ascii").
Result<std::vector<double>> parseAscii(std::string_view text, std::size_t count);

}  // namespace warpvis::grid::vtk::detail
