#pragma once
// A GL self-test with an exact answer: render shaders/test_pattern.frag into an RGBA8
// framebuffer and compare every pixel with the value the CPU expects. Run by `warpvis info`,
// at daemon start-up and by the GL tests, so a broken driver is found before a user sees it.

#include <warpvis/core/Result.h>

#include <cstdint>
#include <vector>

namespace warpvis::selftest {

// The exact RGBA8 value test_pattern.frag writes at pixel (x, y).
std::uint32_t expectedPatternPixel(int x, int y);

struct PatternReport {
  int width = 0, height = 0;
  std::int64_t mismatches = 0;       // pixels that differ from expectedPatternPixel
  std::vector<std::uint8_t> pixels;  // the readback, RGBA8, rows bottom-up
};

// Renders and reads back the pattern; needs a current GL 4.5 context.
Result<PatternReport> renderTestPattern(int width, int height);

}  // namespace warpvis::selftest
