#include "VtkDataArray.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <limits>
#include <zlib.h>

namespace warpvis::grid::vtk::detail {
namespace {

Error bad(const std::string& what) {
  return makeError(ErrorCode::BadData, what);
}

Error tooBig(const std::string& what, std::uint64_t bytes, std::int64_t maxBytes) {
  return makeError(ErrorCode::LimitExceeded, what + " declares " + std::to_string(bytes) +
                                                 " bytes, over the limit of " + std::to_string(maxBytes));
}

bool mustSwap(bool bigEndian) {
  return bigEndian != (std::endian::native == std::endian::big);
}

// Reads one header integer (4 or 8 bytes, file byte order) from `bytes` at `at`.
std::uint64_t headerValue(const std::vector<std::uint8_t>& bytes, std::size_t at, const BinaryLayout& layout) {
  std::uint8_t b[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::memcpy(b, bytes.data() + at, layout.headerBytes);
  if (mustSwap(layout.bigEndian)) std::reverse(b, b + layout.headerBytes);
  if (layout.headerBytes == 4) {
    std::uint32_t v;
    std::memcpy(&v, b, 4);
    return v;
  }
  std::uint64_t v;
  std::memcpy(&v, b, 8);
  return v;
}

Result<std::vector<std::uint8_t>> readUncompressed(EncodedBytes& in, const BinaryLayout& layout,
                                                   std::uint64_t expectedBytes) {
  std::vector<std::uint8_t> header;
  if (auto ok = in.read(layout.headerBytes, header, "the byte-count header"); !ok) return ok.error();
  const std::uint64_t declared = headerValue(header, 0, layout);
  if (declared != expectedBytes) {
    return bad("the header declares " + std::to_string(declared) + " bytes of data, expected " +
               std::to_string(expectedBytes) + " (nodes × components × value size)");
  }
  std::vector<std::uint8_t> data;
  if (auto ok = in.read(static_cast<std::size_t>(expectedBytes), data, "the data"); !ok) return ok.error();
  return data;
}

struct BlockHeader {
  std::uint64_t blocks = 0;
  std::uint64_t blockSize = 0;
  std::uint64_t lastSize = 0;  // uncompressed size of the last block
  std::vector<std::uint64_t> compressedSizes;

  std::uint64_t uncompressedSize(std::uint64_t block) const {
    return block + 1 == blocks && lastSize != 0 ? lastSize : blockSize;
  }
};

// Reads and checks the compression header: the blocks must inflate to exactly `expectedBytes`.
Result<BlockHeader> readBlockHeader(EncodedBytes& in, const BinaryLayout& layout, std::uint64_t expectedBytes) {
  std::vector<std::uint8_t> raw;
  if (auto ok = in.read(3 * layout.headerBytes, raw, "the compression header"); !ok) return ok.error();
  BlockHeader h;
  h.blocks = headerValue(raw, 0, layout);
  h.blockSize = headerValue(raw, layout.headerBytes, layout);
  h.lastSize = headerValue(raw, 2 * layout.headerBytes, layout);
  const auto maxBytes = static_cast<std::uint64_t>(layout.maxBytes);
  if (h.blockSize > maxBytes) return tooBig("the compression header's block size", h.blockSize, layout.maxBytes);
  if (h.lastSize > h.blockSize) {
    return bad("the compression header's last block size " + std::to_string(h.lastSize) + " exceeds its block size " +
               std::to_string(h.blockSize));
  }
  if (h.blocks > 0 && h.blockSize == 0) {
    return bad("the compression header declares " + std::to_string(h.blocks) + " blocks of 0 bytes");
  }
  // Total = (blocks - 1) × blockSize + last, computed only once it cannot overflow.
  if (h.blocks > 0 && h.blocks - 1 > maxBytes / h.blockSize) {
    return makeError(ErrorCode::LimitExceeded, "the compression header declares " + std::to_string(h.blocks) +
                                                   " blocks of " + std::to_string(h.blockSize) +
                                                   " bytes, over the limit of " + std::to_string(layout.maxBytes));
  }
  const std::uint64_t total = h.blocks == 0 ? 0 : (h.blocks - 1) * h.blockSize + h.uncompressedSize(h.blocks - 1);
  if (total > maxBytes) return tooBig("the compression header", total, layout.maxBytes);
  if (total != expectedBytes) {
    return bad("the compression header declares " + std::to_string(total) + " uncompressed bytes (" +
               std::to_string(h.blocks) + " blocks of " + std::to_string(h.blockSize) + ", last " +
               std::to_string(h.lastSize) + "), expected " + std::to_string(expectedBytes) +
               " (nodes × components × value size)");
  }
  // `total` equals a size the caller has already bounded, so the block count is bounded too.
  raw.clear();
  const auto sizeBytes = static_cast<std::size_t>(h.blocks) * layout.headerBytes;
  if (auto ok = in.read(sizeBytes, raw, "the compressed block sizes"); !ok) return ok.error();
  h.compressedSizes.resize(static_cast<std::size_t>(h.blocks));
  for (std::size_t b = 0; b < h.compressedSizes.size(); ++b) {
    h.compressedSizes[b] = headerValue(raw, b * layout.headerBytes, layout);
  }
  return h;
}

// Deflate's best case is 258 bytes from about 2 bits, so no stream inflates more than ~1032-fold.
constexpr std::uint64_t kMaxInflateRatio = 1032;

const char* zlibReason(int code) {
  switch (code) {
    case Z_DATA_ERROR: return "the zlib stream is corrupt";
    case Z_BUF_ERROR: return "the zlib stream is truncated or inflates to more than the declared size";
    case Z_MEM_ERROR: return "zlib ran out of memory";
    default: return "zlib failed";
  }
}

Result<std::vector<std::uint8_t>> readCompressed(EncodedBytes& in, const BinaryLayout& layout,
                                                 std::uint64_t expectedBytes) {
  auto header = readBlockHeader(in, layout, expectedBytes);
  if (!header) return header.error();
  const BlockHeader& h = *header;
  // The output is allocated only once the compressed blocks are known to be there and able to
  // inflate to it: a short file with a lying header must not reserve gigabytes.
  std::uint64_t packedTotal = 0;
  for (std::uint64_t b = 0; b < h.blocks; ++b) {
    const std::uint64_t csize = h.compressedSizes[static_cast<std::size_t>(b)];
    if (csize > in.remainingBound() - std::min<std::uint64_t>(packedTotal, in.remainingBound())) {
      return bad("the compression header declares more compressed bytes than follow: block " + std::to_string(b) +
                 " of " + std::to_string(h.blocks) + " needs " + std::to_string(csize) + " after " +
                 std::to_string(packedTotal) + ", at most " + std::to_string(in.remainingBound()) + " remain");
    }
    packedTotal += csize;
    if (h.uncompressedSize(b) > csize * kMaxInflateRatio) {
      return bad("block " + std::to_string(b) + " of " + std::to_string(h.blocks) + ": " + std::to_string(csize) +
                 " compressed bytes cannot inflate to the declared " + std::to_string(h.uncompressedSize(b)) +
                 " (deflate expands at most " + std::to_string(kMaxInflateRatio) + "-fold)");
    }
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(expectedBytes));
  std::vector<std::uint8_t> packed;
  std::size_t at = 0;
  for (std::uint64_t b = 0; b < h.blocks; ++b) {
    const std::string block = "block " + std::to_string(b) + " of " + std::to_string(h.blocks);
    const std::uint64_t csize = h.compressedSizes[static_cast<std::size_t>(b)];
    if (csize > static_cast<std::uint64_t>(layout.maxBytes)) {
      return tooBig("the compressed size of " + block, csize, layout.maxBytes);
    }
    if (csize > std::numeric_limits<uLong>::max()) {
      return makeError(ErrorCode::LimitExceeded, block + " is too large for zlib on this platform");
    }
    packed.clear();
    if (auto ok = in.read(static_cast<std::size_t>(csize), packed, "compressed " + block); !ok) return ok.error();
    const std::uint64_t want = h.uncompressedSize(b);
    auto got = static_cast<uLongf>(want);
    const int rc = uncompress(out.data() + at, &got, packed.data(), static_cast<uLong>(csize));
    if (rc != Z_OK) {
      return bad(block + " (" + std::to_string(csize) + " compressed bytes) does not inflate to its declared " +
                 std::to_string(want) + " bytes: " + zlibReason(rc));
    }
    if (got != want) {
      return bad(block + " inflates to " + std::to_string(got) + " bytes, the header declares " + std::to_string(want));
    }
    at += static_cast<std::size_t>(want);
  }
  return out;
}

template <class T>
void convert(const std::vector<std::uint8_t>& bytes, bool swap, std::vector<double>& out) {
  const std::size_t n = bytes.size() / sizeof(T);
  out.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, bytes.data() + v * sizeof(T), sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    T value;
    std::memcpy(&value, b, sizeof(T));
    out[v] = static_cast<double>(value);
  }
}

}  // namespace

std::optional<ScalarType> parseScalarType(std::string_view name) {
  if (name == "Int8") return ScalarType::Int8;
  if (name == "UInt8") return ScalarType::UInt8;
  if (name == "Int16") return ScalarType::Int16;
  if (name == "UInt16") return ScalarType::UInt16;
  if (name == "Int32") return ScalarType::Int32;
  if (name == "UInt32") return ScalarType::UInt32;
  if (name == "Int64") return ScalarType::Int64;
  if (name == "UInt64") return ScalarType::UInt64;
  if (name == "Float32") return ScalarType::Float32;
  if (name == "Float64") return ScalarType::Float64;
  return std::nullopt;
}

std::size_t scalarBytes(ScalarType type) {
  switch (type) {
    case ScalarType::Int8:
    case ScalarType::UInt8: return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16: return 2;
    case ScalarType::Int32:
    case ScalarType::UInt32:
    case ScalarType::Float32: return 4;
    case ScalarType::Int64:
    case ScalarType::UInt64:
    case ScalarType::Float64: return 8;
  }
  return 8;
}

Result<void> EncodedBytes::read(std::size_t count, std::vector<std::uint8_t>& out, const std::string& what) {
  if (mIsBase64) return mBase64.read(count, out, what);
  const std::size_t left = mData.size() - mRawPos;
  if (count > left) {
    return bad("the appended data ends " + std::to_string(left) + " bytes after byte " + std::to_string(mRawPos) +
               " of this array, but " + what + " needs " + std::to_string(count));
  }
  const auto* begin = reinterpret_cast<const std::uint8_t*>(mData.data()) + mRawPos;
  out.insert(out.end(), begin, begin + count);
  mRawPos += count;
  return {};
}

Result<std::vector<std::uint8_t>> readPayload(EncodedBytes& in, const BinaryLayout& layout,
                                              std::uint64_t expectedBytes) {
  return layout.zlib ? readCompressed(in, layout, expectedBytes) : readUncompressed(in, layout, expectedBytes);
}

std::vector<double> toDoubles(const std::vector<std::uint8_t>& bytes, ScalarType type, bool bigEndian) {
  const bool swap = mustSwap(bigEndian);
  std::vector<double> out;
  switch (type) {
    case ScalarType::Int8: convert<std::int8_t>(bytes, swap, out); break;
    case ScalarType::UInt8: convert<std::uint8_t>(bytes, swap, out); break;
    case ScalarType::Int16: convert<std::int16_t>(bytes, swap, out); break;
    case ScalarType::UInt16: convert<std::uint16_t>(bytes, swap, out); break;
    case ScalarType::Int32: convert<std::int32_t>(bytes, swap, out); break;
    case ScalarType::UInt32: convert<std::uint32_t>(bytes, swap, out); break;
    case ScalarType::Int64: convert<std::int64_t>(bytes, swap, out); break;
    case ScalarType::UInt64: convert<std::uint64_t>(bytes, swap, out); break;
    case ScalarType::Float32: convert<float>(bytes, swap, out); break;
    case ScalarType::Float64: convert<double>(bytes, swap, out); break;
  }
  return out;
}

Result<std::vector<double>> parseAscii(std::string_view text, std::size_t count) {
  std::vector<double> out;
  // A value takes a character and a separator: never trust `count` (from the extent) further.
  out.reserve(std::min(count, text.size() / 2 + 1));
  std::size_t pos = 0;
  const auto isSpace = [](char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; };
  while (true) {
    while (pos < text.size() && isSpace(text[pos])) ++pos;
    if (pos >= text.size()) break;
    std::size_t end = pos;
    while (end < text.size() && !isSpace(text[end])) ++end;
    if (out.size() == count) {
      return bad("the ascii text holds more than the expected " + std::to_string(count) + " values");
    }
    // from_chars takes no leading '+', which some writers emit for positive exponents' mantissas.
    const std::size_t from = text[pos] == '+' ? pos + 1 : pos;
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(text.data() + from, text.data() + end, v);
    if (ec != std::errc() || ptr != text.data() + end) {
      return bad("ascii value " + std::to_string(out.size()) + " '" +
                 std::string(text.substr(pos, std::min<std::size_t>(end - pos, 40))) + "' is not a number");
    }
    out.push_back(v);
    pos = end;
  }
  if (out.size() != count) {
    return bad("the ascii text holds " + std::to_string(out.size()) + " values, expected " + std::to_string(count) +
               " (nodes × components)");
  }
  return out;
}

}  // namespace warpvis::grid::vtk::detail
