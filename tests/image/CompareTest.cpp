// Image comparison: measures on tiny images checked against hand-computed values, alpha
// ignored, masks honoured, mismatched sizes refused, and the difference image's bytes.

#include <warpvis/image/Compare.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace warpvis::image {
namespace {

// a: (10,20,30,255) (0,0,0,0); b: (13,20,26,0) (0,0,0,7). Channel errors 3,0,4 and 0,0,0;
// the alpha differences must not count.
struct Pair {
  Image a{2, 1, {10, 20, 30, 255, 0, 0, 0, 0}};
  Image b{2, 1, {13, 20, 26, 0, 0, 0, 0, 7}};
};

TEST(CompareTest, HandComputedMeasures) {
  Pair p;
  auto c = compareImages(p.a, p.b);
  ASSERT_TRUE(c) << c.error().message;
  // Squared errors 9 + 16 = 25 over 2 pixels × 3 channels.
  EXPECT_DOUBLE_EQ(c->rmse, std::sqrt(25.0 / 6.0));
  EXPECT_DOUBLE_EQ(c->psnr, 20.0 * std::log10(255.0 / std::sqrt(25.0 / 6.0)));
  EXPECT_NEAR(c->psnr, 41.9329, 1e-4);
  EXPECT_EQ(c->maxError, 4);
  EXPECT_EQ(c->pixelsDiffering, 1);  // the second pixel differs in alpha only
  EXPECT_EQ(c->pixels, 2);
  EXPECT_DOUBLE_EQ(c->meanAbsError, 7.0 / 6.0);
  // Symmetric.
  auto back = compareImages(p.b, p.a);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->rmse, c->rmse);
  EXPECT_EQ(back->maxError, c->maxError);
}

TEST(CompareTest, ExtremesOfPsnr) {
  const Image black = Image::blank(3, 2);
  Image white = Image::blank(3, 2);
  for (auto& v : white.rgba) v = 255;
  auto worst = compareImages(black, white);
  ASSERT_TRUE(worst);
  EXPECT_DOUBLE_EQ(worst->rmse, 255.0);
  EXPECT_DOUBLE_EQ(worst->psnr, 0.0);
  EXPECT_EQ(worst->maxError, 255);
  EXPECT_EQ(worst->pixelsDiffering, 6);

  // Off by one everywhere: rmse 1, psnr 20·log10(255) = 48.13 dB.
  Image one = Image::blank(3, 2);
  for (auto& v : one.rgba) v = 1;
  auto c = compareImages(black, one);
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->rmse, 1.0);
  EXPECT_NEAR(c->psnr, 48.1308, 1e-4);
}

TEST(CompareTest, IdenticalImagesHaveInfinitePsnr) {
  Pair p;
  auto c = compareImages(p.a, p.a);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->rmse, 0.0);
  EXPECT_EQ(c->psnr, std::numeric_limits<double>::infinity());
  EXPECT_EQ(c->maxError, 0);
  EXPECT_EQ(c->pixelsDiffering, 0);
  EXPECT_EQ(c->meanAbsError, 0.0);

  // Differing in alpha only is identical too.
  Image alphaOnly = p.a;
  alphaOnly.rgba[3] = 1;
  auto alpha = compareImages(p.a, alphaOnly);
  ASSERT_TRUE(alpha);
  EXPECT_TRUE(std::isinf(alpha->psnr));
}

TEST(CompareTest, MismatchedSizesAreRefusedNamingBoth) {
  const Image a = Image::blank(2, 1);
  const Image b = Image::blank(1, 2);
  auto c = compareImages(a, b);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(c.error().message.find("2x1"), std::string::npos) << c.error().message;
  EXPECT_NE(c.error().message.find("1x2"), std::string::npos) << c.error().message;
  EXPECT_EQ(differenceImage(a, b).rgba.size(), 0u);

  Image malformed = Image::blank(2, 1);
  malformed.rgba.resize(5);
  EXPECT_FALSE(compareImages(a, malformed));
}

TEST(CompareTest, MaskSelectsPixels) {
  Pair p;
  const std::vector<std::uint8_t> second = {0, 1};
  auto c = compareImages(p.a, p.b, &second);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->pixels, 1);
  EXPECT_EQ(c->pixelsDiffering, 0);
  EXPECT_EQ(c->rmse, 0.0);
  EXPECT_TRUE(std::isinf(c->psnr));

  const std::vector<std::uint8_t> first = {255, 0};
  c = compareImages(p.a, p.b, &first);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->pixels, 1);
  EXPECT_EQ(c->pixelsDiffering, 1);
  EXPECT_DOUBLE_EQ(c->rmse, std::sqrt(25.0 / 3.0));
  EXPECT_DOUBLE_EQ(c->meanAbsError, 7.0 / 3.0);
  EXPECT_EQ(c->maxError, 4);

  const std::vector<std::uint8_t> none = {0, 0};
  c = compareImages(p.a, p.b, &none);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->pixels, 0);
  EXPECT_EQ(c->rmse, 0.0);

  const std::vector<std::uint8_t> wrongSize = {1, 1, 1};
  auto bad = compareImages(p.a, p.b, &wrongSize);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::InvalidArgument);
}

TEST(CompareTest, DifferenceImageScalesClampsAndIsOpaque) {
  Pair p;
  const Image d1 = differenceImage(p.a, p.b);
  EXPECT_EQ(d1.width, 2);
  EXPECT_EQ(d1.height, 1);
  EXPECT_EQ(d1.rgba, (std::vector<std::uint8_t>{3, 0, 4, 255, 0, 0, 0, 255}));
  EXPECT_EQ(differenceImage(p.a, p.b, 10.0).rgba, (std::vector<std::uint8_t>{30, 0, 40, 255, 0, 0, 0, 255}));
  EXPECT_EQ(differenceImage(p.a, p.b, 100.0).rgba, (std::vector<std::uint8_t>{255, 0, 255, 255, 0, 0, 0, 255}));
  // Rounded to nearest: 3 · 0.5 = 1.5 → 2, 4 · 0.5 = 2.
  EXPECT_EQ(differenceImage(p.a, p.b, 0.5).rgba, (std::vector<std::uint8_t>{2, 0, 2, 255, 0, 0, 0, 255}));
  EXPECT_EQ(differenceImage(p.a, p.b, std::numeric_limits<double>::quiet_NaN()).rgba,
            (std::vector<std::uint8_t>{0, 0, 0, 255, 0, 0, 0, 255}));
}

}  // namespace
}  // namespace warpvis::image
