#pragma once
// Bounds-checked reading of binary files: every read names the file, the byte offset and what
// was expected when the data runs out, so a truncated file can never be read past its end.

#include <warpvis/core/Result.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>

namespace warpvis::grid::detail {

class ByteCursor {
 public:
  ByteCursor(std::span<const std::uint8_t> data, bool bigEndian, std::string file)
      : mData(data), mSwap(bigEndian != (std::endian::native == std::endian::big)), mFile(std::move(file)) {}

  std::size_t offset() const { return mOffset; }
  std::size_t remaining() const { return mData.size() - mOffset; }
  std::size_t size() const { return mData.size(); }
  const std::string& file() const { return mFile; }
  void seek(std::size_t offset) { mOffset = offset; }

  Error error(const std::string& what) const {
    return makeError(ErrorCode::BadData, mFile + ": at byte " + std::to_string(mOffset) + ": " + what);
  }

  Result<void> need(std::size_t bytes, const std::string& what) const {
    if (bytes <= remaining()) return {};
    return error("expected " + what + " (" + std::to_string(bytes) + " bytes) but the file ends after " +
                 std::to_string(remaining()));
  }

  Result<std::int32_t> i32(const std::string& what) {
    if (auto ok = need(4, what); !ok) return ok.error();
    return take<std::int32_t>();
  }

  // Reads `count` reals of `realBytes` (4 or 8) into `out` as doubles.
  Result<void> reals(std::size_t count, int realBytes, double* out, const std::string& what) {
    if (count > remaining() / static_cast<std::size_t>(realBytes)) {
      return need(count * static_cast<std::size_t>(realBytes), what);
    }
    for (std::size_t n = 0; n < count; ++n) {
      out[n] = realBytes == 4 ? static_cast<double>(take<float>()) : take<double>();
    }
    return {};
  }

  Result<void> skip(std::size_t bytes, const std::string& what) {
    if (auto ok = need(bytes, what); !ok) return ok;
    mOffset += bytes;
    return {};
  }

 private:
  template <class T>
  T take() {
    unsigned char b[sizeof(T)];
    std::memcpy(b, mData.data() + mOffset, sizeof(T));
    if (mSwap) {
      for (std::size_t a = 0; a < sizeof(T) / 2; ++a) std::swap(b[a], b[sizeof(T) - 1 - a]);
    }
    mOffset += sizeof(T);
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }

  std::span<const std::uint8_t> mData;
  bool mSwap;
  std::string mFile;
  std::size_t mOffset = 0;
};

}  // namespace warpvis::grid::detail
