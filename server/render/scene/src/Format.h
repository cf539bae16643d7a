#pragma once
// Number formatting for error messages: the shortest text that reads back as the same double,
// so a message shows the value the user gave (0.1, not 0.100000).

#include <array>
#include <charconv>
#include <string>

namespace warpvis::render::detail {

inline std::string num(double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

}  // namespace warpvis::render::detail
