#include "VtkBase64.h"

#include <array>

namespace warpvis::grid::vtk::detail {
namespace {

constexpr std::uint8_t kInvalid = 0xff;
constexpr std::uint8_t kPad = 0xfe;

// Sextet value of each character: A-Z a-z 0-9 + / map to 0..63, '=' to kPad, the rest invalid.
constexpr std::array<std::uint8_t, 256> makeTable() {
  std::array<std::uint8_t, 256> t{};
  for (auto& v : t) v = kInvalid;
  for (int c = 0; c < 26; ++c) {
    t[static_cast<std::size_t>('A' + c)] = static_cast<std::uint8_t>(c);
    t[static_cast<std::size_t>('a' + c)] = static_cast<std::uint8_t>(26 + c);
  }
  for (int c = 0; c < 10; ++c) t[static_cast<std::size_t>('0' + c)] = static_cast<std::uint8_t>(52 + c);
  t[static_cast<std::size_t>('+')] = 62;
  t[static_cast<std::size_t>('/')] = 63;
  t[static_cast<std::size_t>('=')] = kPad;
  return t;
}

constexpr std::array<std::uint8_t, 256> kTable = makeTable();

bool isSpace(char c) {
  return c == ' ' || c == '\n' || c == '\r' || c == '\t';
}

std::uint8_t sextet(char c) {
  return kTable[static_cast<unsigned char>(c)];
}

std::string describeChar(char c) {
  const auto u = static_cast<unsigned char>(c);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex = "0x";
  hex += kHex[u >> 4];
  hex += kHex[u & 0xf];
  if (u >= 0x20 && u < 0x7f) return std::string("'") + c + "' (" + hex + ")";
  return hex;
}

Error bad(const std::string& what) {
  return makeError(ErrorCode::BadData, what);
}

}  // namespace

Result<void> Base64Reader::read(std::size_t count, std::vector<std::uint8_t>& out, const std::string& what) {
  // Every 4 characters give at most 3 bytes: refuse early rather than grow `out` for a lying size.
  const std::size_t capacity = remainingBound();
  if (count > capacity) {
    return bad("the base64 text ends after " + std::to_string(mText.size()) + " characters: it holds at most " +
               std::to_string(capacity) + " more bytes, but " + what + " needs " + std::to_string(count));
  }
  out.reserve(out.size() + count);
  std::size_t done = 0;
  while (done < count) {
    if (mPendingBegin < mPendingEnd) {
      out.push_back(mPending[mPendingBegin++]);
      ++done;
      continue;
    }
    // Fast path: four data characters in a row make three whole bytes.
    if (count - done >= 3 && mText.size() - mPos >= 4) {
      const std::uint8_t a = sextet(mText[mPos]), b = sextet(mText[mPos + 1]);
      const std::uint8_t c = sextet(mText[mPos + 2]), d = sextet(mText[mPos + 3]);
      if ((a | b | c | d) < 64) {
        const auto bits = (std::uint32_t{a} << 18) | (std::uint32_t{b} << 12) | (std::uint32_t{c} << 6) | d;
        out.push_back(static_cast<std::uint8_t>(bits >> 16));
        out.push_back(static_cast<std::uint8_t>(bits >> 8));
        out.push_back(static_cast<std::uint8_t>(bits));
        mPos += 4;
        done += 3;
        continue;
      }
    }
    if (auto ok = decodeGroup(what); !ok) return ok;
  }
  return {};
}

// Decodes the next group of four characters (skipping whitespace) into mPending: 3 bytes, or 2
// or 1 for a padded group ("xxx=", "xx==").
Result<void> Base64Reader::decodeGroup(const std::string& what) {
  std::uint8_t s[4] = {0, 0, 0, 0};
  std::size_t n = 0;
  std::size_t start = mPos;
  while (n < 4) {
    while (mPos < mText.size() && isSpace(mText[mPos])) ++mPos;
    if (mPos >= mText.size()) {
      if (n == 0) {
        return bad("the base64 text ends after " + std::to_string(mText.size()) + " characters, before the end of " +
                   what);
      }
      return bad("the base64 text ends inside a 4-character group (at character " + std::to_string(start) +
                 ") while reading " + what);
    }
    if (n == 0) start = mPos;
    const char ch = mText[mPos];
    const std::uint8_t v = sextet(ch);
    if (v == kInvalid) {
      return bad("character " + std::to_string(mPos) + " of the base64 text is " + describeChar(ch) +
                 ", not a base64 character (while reading " + what + ")");
    }
    s[n++] = v;
    ++mPos;
  }
  // '=' may only pad the end of a group: "xx==" or "xxx=".
  const bool pad2 = s[2] == kPad, pad3 = s[3] == kPad;
  if (s[0] == kPad || s[1] == kPad || (pad2 && !pad3)) {
    return bad("the base64 group at character " + std::to_string(start) + " has '=' before its data characters");
  }
  const auto bits = (std::uint32_t{s[0]} << 18) | (std::uint32_t{s[1]} << 12) | (pad2 ? 0u : std::uint32_t{s[2]} << 6) |
                    (pad3 ? 0u : std::uint32_t{s[3]});
  mPending[0] = static_cast<std::uint8_t>(bits >> 16);
  mPending[1] = static_cast<std::uint8_t>(bits >> 8);
  mPending[2] = static_cast<std::uint8_t>(bits);
  mPendingBegin = 0;
  mPendingEnd = pad2 ? 1 : (pad3 ? 2 : 3);
  return {};
}

}  // namespace warpvis::grid::vtk::detail
