#include <warpvis/selftest/TestPattern.h>

#include "GlTestContext.h"

#include <gtest/gtest.h>

namespace warpvis::selftest {
namespace {

TEST(TestPatternTest, ExpectedPixelsAreTheDocumentedPattern) {
  // (x, y, x xor y, 255) packed little-endian as RGBA.
  EXPECT_EQ(expectedPatternPixel(0, 0), 0xff000000u);
  EXPECT_EQ(expectedPatternPixel(3, 5), 0xff060503u);
  EXPECT_EQ(expectedPatternPixel(255, 0), 0xffff00ffu);
  EXPECT_EQ(expectedPatternPixel(256 + 7, 512 + 1), 0xff060107u);  // wraps every 256 pixels
}

class TestPatternGLTest : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(TestPatternGLTest, ReadbackIsBitExact) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  const auto [w, h] = GetParam();
  auto r = renderTestPattern(w, h);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->mismatches, 0);
  ASSERT_EQ(r->pixels.size(), static_cast<size_t>(w) * static_cast<size_t>(h) * 4);
  // Spot-check raw bytes independently of the mismatch counter: pixel (x, y) = (x, y, x^y, 255).
  for (int y = 0; y < h; y += 7) {
    for (int x = 0; x < w; x += 5) {
      const std::uint8_t* p =
          &r->pixels[4 * (static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x))];
      ASSERT_EQ(p[0], x & 255) << x << "," << y;
      ASSERT_EQ(p[1], y & 255) << x << "," << y;
      ASSERT_EQ(p[2], (x ^ y) & 255) << x << "," << y;
      ASSERT_EQ(p[3], 255) << x << "," << y;
    }
  }
}

// Odd sizes catch row-alignment mistakes in the readback (a 3-pixel row is 12 bytes).
INSTANTIATE_TEST_SUITE_P(Sizes, TestPatternGLTest,
                         ::testing::Values(std::pair{256, 256}, std::pair{3, 1}, std::pair{301, 17},
                                           std::pair{640, 480}));

TEST(TestPatternTest, RefusesAbsurdSizes) {
  EXPECT_FALSE(renderTestPattern(0, 10));
  EXPECT_FALSE(renderTestPattern(10, 20000));
}

}  // namespace
}  // namespace warpvis::selftest
