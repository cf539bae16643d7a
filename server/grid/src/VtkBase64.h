#pragma once
// Base64 text decoded on demand. VTK encodes a DataArray's header and its data as two separately
// padded base64 runs ("AQAAAACAAAA…==eJx…"), while other writers encode both as one run; a '='
// therefore ends one run and another may follow, and the reader decodes any such concatenation
// as a single byte stream. Whitespace between characters is skipped.

#include <warpvis/core/Result.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace warpvis::grid::vtk::detail {

class Base64Reader {
 public:
  explicit Base64Reader(std::string_view text) : mText(text) {}

  // Appends exactly `count` decoded bytes to `out`, or fails naming the character where the text
  // stops being base64 or runs out. `what` names the bytes in the message ("the data", …). Before
  // growing `out` it checks that the remaining text can hold `count` bytes at all, so a lying size
  // never allocates more than the text could decode to.
  Result<void> read(std::size_t count, std::vector<std::uint8_t>& out, const std::string& what);

  // Text characters consumed so far (decoded groups and skipped whitespace).
  std::size_t position() const { return mPos; }

  // The most bytes the rest of the text could decode to.
  std::size_t remainingBound() const { return mPendingEnd - mPendingBegin + (mText.size() - mPos) / 4 * 3; }

 private:
  Result<void> decodeGroup(const std::string& what);

  std::string_view mText;
  std::size_t mPos = 0;
  // Bytes of the last decoded group that the caller has not taken yet.
  std::uint8_t mPending[3] = {0, 0, 0};
  std::size_t mPendingBegin = 0;
  std::size_t mPendingEnd = 0;
};

}  // namespace warpvis::grid::vtk::detail
