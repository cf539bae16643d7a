// The default scene's rules (render/DefaultScene.h) on values whose answers are known: the robust
// range leaves out exactly the outliers, a constant field and a field without finite values get
// a usable range, the background that fills the volume (by weight, not by node count) is made
// transparent, the opacity scale makes a typical ray accumulate kTypicalRayOpacity, and log
// mapping is suggested for data spanning decades only.

#include <warpvis/render/DefaultScene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace warpvis::render {
namespace {

// 0, 1, …, n-1 as floats.
std::vector<float> ramp(int n) {
  std::vector<float> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = float(i);
  return v;
}

TEST(DefaultScene, RobustRangeLeavesOutTheOutliers) {
  // 1000 values 0..999 and four wild ones: the range is the 0.5th to 99.5th percentile.
  std::vector<float> v = ramp(1000);
  v.push_back(-1e6f);
  v.push_back(-1e5f);
  v.push_back(1e9f);
  v.push_back(std::numeric_limits<float>::quiet_NaN());
  const ValueSummary s = summariseValues(v);
  EXPECT_EQ(s.count, 1003);
  EXPECT_EQ(s.missing, 1);
  EXPECT_EQ(s.min, -1e6);
  EXPECT_EQ(s.max, 1e9);
  // Nearest rank of 1003 sorted values: the 6th (index 5) and the 998th (index 997).
  EXPECT_EQ(s.range.lo, 3.0);
  EXPECT_EQ(s.range.hi, 995.0);
  EXPECT_EQ(s.below, 5);  // -1e6, -1e5, 0, 1, 2
  EXPECT_EQ(s.above, 5);  // 996..999, 1e9
  EXPECT_FALSE(s.dominated()) << "a ramp has no background value";
  EXPECT_FALSE(s.suggestLog()) << "negative values";
}

TEST(DefaultScene, ConstantAndEmptyFieldsStillMakeAFunction) {
  const ValueSummary c = summariseValues(std::vector<float>(50, 2.5f));
  EXPECT_TRUE(c.constant());
  EXPECT_EQ(c.range.lo, 2.5);
  EXPECT_EQ(c.range.hi, 3.5);
  auto tf = defaultTransfer(c);
  ASSERT_TRUE(tf) << tf.error().message;
  EXPECT_TRUE(validateTransferFunction(*tf));

  const ValueSummary none = summariseValues(std::vector<float>(8, std::numeric_limits<float>::quiet_NaN()));
  EXPECT_EQ(none.count, 0);
  EXPECT_EQ(none.missing, 8);
  EXPECT_EQ(none.range.lo, 0.0);
  EXPECT_EQ(none.range.hi, 1.0);
  EXPECT_FALSE(none.constant());
  EXPECT_TRUE(defaultTransfer(none));
}

TEST(DefaultScene, TheBackgroundByVolumeIsTransparent) {
  // Zone 0: 100 nodes at 1.0 (the free stream) standing for a large volume; zone 1: values
  // spread over 0..2 on 900 nodes standing for a little. By node count 1.0 is 10 % of the data,
  // by volume 100/(100 + 9) of it.
  std::vector<float> stream(100, 1.0f), spread(900);
  for (std::size_t i = 0; i < spread.size(); ++i) spread[i] = 2.0f * float(i) / float(spread.size() - 1);
  const std::vector<std::vector<float>> zones{stream, spread};
  const std::vector<std::vector<float>> weights{std::vector<float>(100, 1.0f), std::vector<float>(900, 0.01f)};
  const ValueSummary byCount = summariseValues(zones);
  EXPECT_FALSE(byCount.dominated()) << byCount.modeShare;
  const ValueSummary byVolume = summariseValues(zones, weights);
  EXPECT_TRUE(byVolume.dominated());
  EXPECT_GT(byVolume.modeShare, 0.9);
  EXPECT_NEAR(byVolume.mode, 1.0, byVolume.modeWidth / 2.0 + 1e-12);
  EXPECT_NEAR(byVolume.volume, 109.0, 1e-3);

  auto tf = defaultTransfer(byVolume);
  ASSERT_TRUE(tf) << tf.error().message;
  EXPECT_EQ(evaluate(*tf, 1.0).a, 0.0) << "the free stream is transparent";
  EXPECT_NEAR(evaluate(*tf, byVolume.range.lo).a, kDefaultMaxOpacity, 1e-12);
  EXPECT_NEAR(evaluate(*tf, byVolume.range.hi).a, kDefaultMaxOpacity, 1e-12);
  EXPECT_GT(evaluate(*tf, 0.5).a, 0.0);
  EXPECT_LT(evaluate(*tf, 0.5).a, kDefaultMaxOpacity);

  // Without a dominant value: the preset's ramp, 0 at the low end.
  auto rampTf = defaultTransfer(byCount);
  ASSERT_TRUE(rampTf);
  EXPECT_EQ(evaluate(*rampTf, byCount.range.lo).a, 0.0);
  EXPECT_NEAR(evaluate(*rampTf, byCount.range.hi).a, kDefaultMaxOpacity, 1e-12);
}

TEST(DefaultScene, ATypicalRayAccumulatesTheTargetOpacity) {
  // Uniform values over a 10×10×10 box of volume 1000: the path is cbrt(1000) / (diagonal / 60).
  std::vector<float> v = ramp(1000);
  const std::vector<std::vector<float>> zones{v};
  const std::vector<std::vector<float>> weights{std::vector<float>(1000, 1.0f)};
  const ValueSummary s = summariseValues(zones, weights);
  const grid::Aabb box{glm::dvec3(0.0), glm::dvec3(10.0)};
  const double path = typicalPathUnits(box, s);
  EXPECT_NEAR(path, 10.0 / (std::sqrt(300.0) / 60.0), 1e-9);
  auto tf = defaultTransfer(s, "viridis", kDefaultMaxOpacity, Mapping::Linear, std::nullopt, path);
  ASSERT_TRUE(tf);
  // The mean opacity over the histogram, accumulated over the path, is the target.
  double mean = 0.0;
  const double width = (s.range.hi - s.range.lo) / double(s.histogram.size());
  for (std::size_t b = 0; b < s.histogram.size(); ++b) {
    mean += s.histogram[b] * evaluate(*tf, s.range.lo + (double(b) + 0.5) * width).a;
  }
  EXPECT_NEAR(1.0 - std::pow(1.0 - mean, path), kTypicalRayOpacity, 1e-9);
  // A thin slab needs no scaling: the ramp keeps its top.
  auto thin = defaultTransfer(s, "viridis", kDefaultMaxOpacity, Mapping::Linear, std::nullopt, 1.0);
  ASSERT_TRUE(thin);
  EXPECT_NEAR(evaluate(*thin, s.range.hi).a, kDefaultMaxOpacity, 1e-12);
}

TEST(DefaultScene, LogIsSuggestedForDecadesOfPositiveValues) {
  std::vector<float> decades;
  for (int i = 0; i <= 600; ++i) decades.push_back(std::pow(10.0f, float(i) / 100.0f));  // 1 .. 1e6
  const ValueSummary s = summariseValues(decades);
  EXPECT_TRUE(s.suggestLog());
  EXPECT_GT(s.positive.hi / s.positive.lo, 1e3);
  auto tf = defaultTransfer(s, "viridis", kDefaultMaxOpacity, Mapping::Log);
  ASSERT_TRUE(tf) << tf.error().message;
  EXPECT_EQ(tf->mapping, Mapping::Log);
  EXPECT_EQ(tf->lo(), s.positive.lo);

  EXPECT_FALSE(summariseValues(ramp(1000)).suggestLog()) << "0..999 spans under three decades robustly";
}

}  // namespace
}  // namespace warpvis::render
