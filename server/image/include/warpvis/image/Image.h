#pragma once
// An 8-bit RGBA image, row 0 at the top (PNG and JPEG order; GL's readback is bottom-up and is
// flipped once, where it is read).

#include <cstdint>
#include <vector>

namespace warpvis::image {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width × height × 4, row-major from the top row

  std::uint8_t* pixel(int x, int y) { return &rgba[4 * (static_cast<std::size_t>(y) * width + x)]; }
  const std::uint8_t* pixel(int x, int y) const { return &rgba[4 * (static_cast<std::size_t>(y) * width + x)]; }
  static Image blank(int width, int height) {
    return Image{width, height, std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height * 4, 0)};
  }
};

// The byte a colour component c ∈ [0, 1] becomes: round(clamp(c) · 255), as GL converts to unorm8.
inline std::uint8_t toUnorm8(double c) {
  const double v = c <= 0.0 ? 0.0 : (c >= 1.0 ? 1.0 : c);
  return static_cast<std::uint8_t>(v * 255.0 + 0.5);
}

}  // namespace warpvis::image
