// Quantisation: 8- and 16-bit codes within half a step of the float value (and the reported
// error agreeing with a recount), NaN kept as code 0, infinities clamped, the decode the
// renderer folds into its table mapping.

#include <warpvis/stream/Quantize.h>
#include <warpvis/stream/StepSource.h>

#include "StreamTestData.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace warpvis::stream {
namespace {

std::vector<float> randomValues(std::size_t n, float lo, float hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(lo, hi);
  std::vector<float> v(n);
  for (float& x : v) x = d(rng);
  return v;
}

TEST(Quantize, EightBitErrorIsWithinHalfAStep) {
  const auto v = randomValues(100'000, -3.0f, 7.5f, 1);
  for (ScalarFormat f : {ScalarFormat::Unorm8, ScalarFormat::Unorm16}) {
    auto p = prepareStep(v, f, finiteRange(v));
    ASSERT_TRUE(p) << p.error().message;
    const double levels = f == ScalarFormat::Unorm8 ? 255.0 : 65535.0;
    EXPECT_DOUBLE_EQ(p->error.bound, (p->hi - p->lo) / (2.0 * levels));
    double maxAbs = 0.0, sq = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double e = std::abs(p->decode(i) - double(v[i]));
      ASSERT_LE(e, p->error.bound * (1.0 + 1e-9)) << toString(f) << " value " << v[i];
      maxAbs = std::max(maxAbs, e);
      sq += e * e;
    }
    EXPECT_NEAR(p->error.maxAbs, maxAbs, 1e-9);
    EXPECT_NEAR(p->error.rms, std::sqrt(sq / double(v.size())), 1e-9);
    // Uniform data: the error is spread over the step, RMS about step / sqrt(12).
    EXPECT_GT(p->error.maxAbs, 0.9 * p->error.bound) << "the test would pass with any error";
    EXPECT_EQ(p->bytes.size(), v.size() * bytesPerValue(f));
  }
}

TEST(Quantize, GlobalRangeMapsTheSameValueToTheSameCodeEveryStep) {
  const auto a = randomValues(1000, 0.0f, 1.0f, 2), b = randomValues(1000, 0.5f, 2.0f, 3);
  const ValueRange global{0.0, 2.0};
  auto pa = prepareStep(a, ScalarFormat::Unorm8, global), pb = prepareStep(b, ScalarFormat::Unorm8, global);
  ASSERT_TRUE(pa && pb);
  EXPECT_EQ(pa->lo, pb->lo);
  EXPECT_EQ(pa->hi, pb->hi);
  EXPECT_DOUBLE_EQ(pa->error.bound, 2.0 / 510.0);
  EXPECT_EQ(pa->error.clamped, 0);
  // A range narrower than the data clamps, and says so.
  auto narrow = prepareStep(b, ScalarFormat::Unorm8, {0.0, 1.0});
  ASSERT_TRUE(narrow);
  EXPECT_GT(narrow->error.clamped, 0);
  EXPECT_GT(narrow->error.maxAbs, narrow->error.bound);
}

TEST(Quantize, NanTakesCodeZeroAndInfinitiesClamp) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<float> v{0.0f, nan, 1.0f, inf, -inf, 0.5f};
  auto p = prepareStep(v, ScalarFormat::Unorm8, finiteRange(v));
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_TRUE(p->nanCode);
  EXPECT_EQ(p->lo, 0.0);
  EXPECT_EQ(p->hi, 1.0);
  EXPECT_EQ(std::to_integer<int>(p->bytes[1]), 0);
  EXPECT_EQ(std::to_integer<int>(p->bytes[0]), 1) << "the first value code follows the NaN code";
  EXPECT_EQ(std::to_integer<int>(p->bytes[3]), 255);
  EXPECT_EQ(std::to_integer<int>(p->bytes[4]), 1);
  EXPECT_TRUE(std::isnan(p->decode(1)));
  EXPECT_DOUBLE_EQ(p->decode(0), 0.0);
  EXPECT_DOUBLE_EQ(p->decode(2), 1.0);
  EXPECT_EQ(p->error.nanCount, 1);
  EXPECT_EQ(p->error.clamped, 2);
  EXPECT_DOUBLE_EQ(p->error.bound, 1.0 / (2.0 * 254.0));
  // The decode as the shader sees a texel t = code / 255.
  EXPECT_NEAR(p->decodeScale() * (128.0 / 255.0) + p->decodeBias(), p->decode(5), 1e-12);
  // Without NaN every code is used.
  auto full = prepareStep(std::vector<float>{0.0f, 1.0f}, ScalarFormat::Unorm8, {0.0, 1.0});
  ASSERT_TRUE(full);
  EXPECT_FALSE(full->nanCode);
  EXPECT_EQ(std::to_integer<int>(full->bytes[0]), 0);
}

TEST(Quantize, FloatKeepsTheValuesAndRefusesNothing) {
  const std::vector<float> v{1.0f, std::numeric_limits<float>::quiet_NaN(), -2.0f};
  auto p = prepareStep(v, ScalarFormat::Float32, {});
  ASSERT_TRUE(p);
  EXPECT_EQ(p->decode(0), 1.0);
  EXPECT_TRUE(std::isnan(p->decode(1)));
  EXPECT_EQ(p->error.bound, 0.0);
  EXPECT_EQ(p->lo, -2.0);
  EXPECT_FALSE(prepareStep(v, ScalarFormat::Unorm8, {1.0, 0.0})) << "an empty range";
  auto flat = prepareStep(std::vector<float>{3.0f, 3.0f}, ScalarFormat::Unorm16, {3.0, 3.0});
  ASSERT_TRUE(flat);
  EXPECT_DOUBLE_EQ(flat->decode(1), 3.0);
}

TEST(Quantize, GlobalRangeScansEveryStepAndSkipsFailures) {
  MemoryStepSource m("m", {test::smallZone()});
  ValueRange expect{1e9, -1e9};
  for (std::size_t s = 0; s < 5; ++s) {
    auto v = test::seriesValues(s);
    const ValueRange r = finiteRange(v);
    expect.lo = std::min(expect.lo, r.lo);
    expect.hi = std::max(expect.hi, r.hi);
    ASSERT_TRUE(m.publish(double(s), {std::move(v)}));
  }
  const RangeScan scan = scanGlobalRange(m);
  EXPECT_EQ(scan.range.lo, expect.lo);
  EXPECT_EQ(scan.range.hi, expect.hi);
  EXPECT_TRUE(scan.failedSteps.empty());
}

TEST(Quantize, ParsesItsNames) {
  for (ScalarFormat f : {ScalarFormat::Unorm8, ScalarFormat::Unorm16, ScalarFormat::Float32}) {
    EXPECT_EQ(*parseScalarFormat(toString(f)), f);
  }
  EXPECT_FALSE(parseScalarFormat("unorm12"));
  EXPECT_EQ(*parseRangeMode("per-step"), RangeMode::PerStep);
  EXPECT_FALSE(parseRangeMode("auto"));
}

}  // namespace
}  // namespace warpvis::stream
