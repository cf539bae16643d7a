#include <warpvis/render/TransferFunction.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace warpvis::render {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string errorOf(const Result<void>& r) {
  return r ? std::string() : r.error().message;
}

void expectRgba(const glm::dvec4& got, double r, double g, double b, double a, double tol = 0.0) {
  EXPECT_NEAR(got.r, r, tol);
  EXPECT_NEAR(got.g, g, tol);
  EXPECT_NEAR(got.b, b, tol);
  EXPECT_NEAR(got.a, a, tol);
}

TransferFunction sample() {
  TransferFunction tf;
  tf.color = {{0.0, 0.0, 0.0, 0.0}, {1.0, 1.0, 0.5, 0.0}, {3.0, 0.0, 1.0, 1.0}};
  tf.opacity = {{0.0, 0.0}, {2.0, 1.0}};
  return tf;
}

TEST(TransferFunctionTest, EvaluatesAtAndBetweenPoints) {
  const TransferFunction tf = sample();
  ASSERT_TRUE(validateTransferFunction(tf));
  EXPECT_EQ(tf.lo(), 0.0);
  EXPECT_EQ(tf.hi(), 3.0);
  expectRgba(evaluate(tf, 0.0), 0.0, 0.0, 0.0, 0.0);
  expectRgba(evaluate(tf, 1.0), 1.0, 0.5, 0.0, 0.5);
  expectRgba(evaluate(tf, 0.5), 0.5, 0.25, 0.0, 0.25);
  expectRgba(evaluate(tf, 2.0), 0.5, 0.75, 0.5, 1.0);
  expectRgba(evaluate(tf, 3.0), 0.0, 1.0, 1.0, 1.0);
  // Constant beyond the ends.
  expectRgba(evaluate(tf, -7.0), 0.0, 0.0, 0.0, 0.0);
  expectRgba(evaluate(tf, 1e300), 0.0, 1.0, 1.0, 1.0);
  expectRgba(evaluate(tf, std::numeric_limits<double>::infinity()), 0.0, 1.0, 1.0, 1.0);
  expectRgba(evaluate(tf, kNaN), 0.0, 0.0, 0.0, 0.0);
}

TEST(TransferFunctionTest, EqualValuedPointsMakeAStepTakingTheLaterPoint) {
  TransferFunction tf;
  tf.color = {{1.0, 1.0, 0.0, 0.0}, {1.0, 0.0, 0.0, 1.0}, {2.0, 0.0, 1.0, 0.0}, {2.0, 1.0, 1.0, 1.0}};
  tf.opacity = {{0.0, 0.2}, {1.5, 0.2}, {1.5, 0.8}, {3.0, 0.8}};
  ASSERT_TRUE(validateTransferFunction(tf)) << errorOf(validateTransferFunction(tf));
  expectRgba(evaluate(tf, 0.5), 1.0, 0.0, 0.0, 0.2);  // before the first point: the first
  expectRgba(evaluate(tf, 1.0), 0.0, 0.0, 1.0, 0.2);  // at the step: the later point
  expectRgba(evaluate(tf, 1.25), 0.0, 0.25, 0.75, 0.2);
  EXPECT_EQ(evaluate(tf, std::nextafter(1.5, 0.0)).a, 0.2);
  EXPECT_EQ(evaluate(tf, 1.5).a, 0.8);
  expectRgba(evaluate(tf, 2.0), 1.0, 1.0, 1.0, 0.8);  // the last point, also at the end
  expectRgba(evaluate(tf, std::nextafter(2.0, 0.0)), 0.0, 1.0, 0.0, 0.8, 1e-15);
}

TEST(TransferFunctionTest, LogMappingInterpolatesInLog10) {
  TransferFunction tf;
  tf.mapping = Mapping::Log;
  tf.color = {{1.0, 0.0, 0.0, 0.0}, {100.0, 1.0, 1.0, 1.0}};
  tf.opacity = {{1.0, 0.0}, {1000.0, 0.9}};
  ASSERT_TRUE(validateTransferFunction(tf));
  const glm::dvec4 v = evaluate(tf, 10.0);
  EXPECT_NEAR(v.r, 0.5, 1e-15);  // linear would give 9/99
  EXPECT_NEAR(v.a, 0.3, 1e-15);
  EXPECT_NEAR(evaluate(tf, std::sqrt(10.0)).g, 0.25, 1e-15);
  // Values ≤ 0 have no logarithm: they take the first point's entry.
  expectRgba(evaluate(tf, 0.0), 0.0, 0.0, 0.0, 0.0);
  expectRgba(evaluate(tf, -5.0), 0.0, 0.0, 0.0, 0.0);
  expectRgba(evaluate(tf, 0.5), 0.0, 0.0, 0.0, 0.0);

  const TableMapping m = tableMapping(tf);
  EXPECT_TRUE(m.log);
  EXPECT_EQ(m.offset, 0.0);
  EXPECT_NEAR(m.scale, 1.0 / 3.0, 1e-16);
  EXPECT_NEAR(tableCoordinate(tf, 10.0), 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(tableCoordinate(tf, 100.0), 2.0 / 3.0, 1e-15);
  EXPECT_EQ(tableCoordinate(tf, 0.0), 0.0);
  EXPECT_EQ(tableCoordinate(tf, 1e9), 1.0);
}

TEST(TransferFunctionTest, TableMappingLinear) {
  TransferFunction tf;
  tf.color = {{2.0, 0.0, 0.0, 0.0}, {5.0, 1.0, 1.0, 1.0}};
  tf.opacity = {{3.0, 0.0}, {6.0, 1.0}};
  const TableMapping m = tableMapping(tf);
  EXPECT_FALSE(m.log);
  EXPECT_EQ(m.offset, 2.0);
  EXPECT_EQ(m.scale, 0.25);
  EXPECT_EQ(tableCoordinate(tf, 3.0), 0.25);
  EXPECT_EQ(tableCoordinate(tf, 1.0), 0.0);
  EXPECT_EQ(tableCoordinate(tf, 7.0), 1.0);
  // The shader's formula gives the same coordinate.
  for (double v : {2.5, 4.0, 5.9}) EXPECT_EQ(tableCoordinate(tf, v), (v - m.offset) * m.scale);

  TransferFunction constant;
  constant.color = {{4.0, 0.2, 0.3, 0.4}};
  constant.opacity = {{4.0, 0.5}};
  ASSERT_TRUE(validateTransferFunction(constant));
  EXPECT_EQ(tableMapping(constant).scale, 0.0);
  EXPECT_EQ(tableCoordinate(constant, 100.0), 0.0);
  expectRgba(evaluate(constant, -3.0), 0.2, 0.3, 0.4, 0.5);
  for (const glm::vec4& t : table(constant, 4)) EXPECT_EQ(t, glm::vec4(0.2f, 0.3f, 0.4f, 0.5f));
}

// A GL_LINEAR fetch from a 1D texture of `t.size()` texels with clamp-to-edge.
glm::dvec4 fetchLinear(const std::vector<glm::vec4>& t, double s) {
  const auto n = static_cast<double>(t.size());
  const double p = std::clamp(s * n - 0.5, 0.0, n - 1.0);
  const auto i = static_cast<std::size_t>(std::floor(p));
  const std::size_t j = std::min(i + 1, t.size() - 1);
  const double f = p - static_cast<double>(i);
  return glm::dvec4(t[i]) * (1.0 - f) + glm::dvec4(t[j]) * f;
}

TEST(TransferFunctionTest, TableHoldsTheFunctionAtTexelPositions) {
  const TransferFunction tf = sample();
  const int n = 7;
  const auto t = table(tf, n);
  ASSERT_EQ(t.size(), std::size_t{n});
  for (int i = 0; i < n; ++i) {
    const double u = double(i) / (n - 1);
    const double value = tf.lo() + u * (tf.hi() - tf.lo());
    EXPECT_EQ(t[std::size_t(i)], glm::vec4(evaluate(tf, value))) << i;
    // The shader's fetch at u·(n-1)/n + 0.5/n lands on texel i's centre.
    const glm::dvec4 f = fetchLinear(t, u * (n - 1) / n + 0.5 / n);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(f[c], evaluate(tf, value)[c], 1e-7) << i;
  }
  EXPECT_EQ(t.front(), glm::vec4(evaluate(tf, tf.lo())));
  EXPECT_EQ(t.back(), glm::vec4(evaluate(tf, tf.hi())));
  EXPECT_EQ(table(tf, 1).size(), 1u);
  EXPECT_TRUE(table(tf, 0).empty());
}

TEST(TransferFunctionTest, TableFetchReproducesAFunctionWithPointsOnTexels) {
  // Points at texel positions (every 1/8 of the range for 9 texels, in log10 space for the log
  // function): the filtered fetch then equals the function everywhere, up to fp32 storage.
  for (Mapping mapping : {Mapping::Linear, Mapping::Log}) {
    TransferFunction tf;
    tf.mapping = mapping;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int i = 0; i <= 8; ++i) {
      const double x = mapping == Mapping::Log ? std::pow(10.0, -1.0 + 3.0 * i / 8.0) : 2.0 + 4.0 * i / 8.0;
      tf.color.push_back({x, u01(rng), u01(rng), u01(rng)});
      tf.opacity.push_back({x, u01(rng)});
    }
    ASSERT_TRUE(validateTransferFunction(tf)) << errorOf(validateTransferFunction(tf));
    const auto t = table(tf, 9);
    for (int k = 0; k <= 1000; ++k) {
      const double u = k / 1000.0;
      const double value = mapping == Mapping::Log ? std::pow(10.0, -1.0 + 3.0 * u) : 2.0 + 4.0 * u;
      EXPECT_NEAR(tableCoordinate(tf, value), u, 1e-14);
      const glm::dvec4 f = fetchLinear(t, u * 8.0 / 9.0 + 0.5 / 9.0);
      const glm::dvec4 e = evaluate(tf, value);
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(f[c], e[c], 1e-6) << toString(mapping) << " u " << u;
    }
  }
}

TEST(TransferFunctionTest, CorrectOpacityComposes) {
  for (double alpha : {0.01, 0.3, 0.95}) {
    for (int n : {1, 2, 7, 100}) {
      const double unit = 0.7;
      const double h = unit / n;
      double transmitted = 1.0;
      for (int i = 0; i < n; ++i) transmitted *= 1.0 - correctOpacity(alpha, h, unit);
      EXPECT_NEAR(1.0 - transmitted, alpha, 1e-13) << alpha << " " << n;
    }
  }
  EXPECT_NEAR(correctOpacity(0.3, 1.4, 0.7), 1.0 - 0.7 * 0.7, 1e-15);
  EXPECT_EQ(correctOpacity(1.0, 0.01, 1.0), 1.0);
  EXPECT_EQ(correctOpacity(1.5, 0.01, 1.0), 1.0);
  EXPECT_EQ(correctOpacity(0.0, 5.0, 1.0), 0.0);
  EXPECT_EQ(correctOpacity(-0.1, 5.0, 1.0), 0.0);
  EXPECT_EQ(correctOpacity(0.4, 0.0, 1.0), 0.0);  // a zero-length segment is transparent
}

TEST(TransferFunctionTest, PresetsHaveTheirColoursAndRamp) {
  for (const std::string& name : presetNames()) {
    auto tf = preset(name, -2.0, 6.0, 0.8);
    ASSERT_TRUE(tf) << name << ": " << tf.error().message;
    EXPECT_TRUE(validateTransferFunction(*tf)) << name;
    EXPECT_EQ(tf->lo(), -2.0);
    EXPECT_EQ(tf->hi(), 6.0);
    EXPECT_EQ(tf->color.front().value, -2.0);
    EXPECT_EQ(tf->color.back().value, 6.0);
    EXPECT_EQ(evaluate(*tf, -2.0).a, 0.0) << name;
    EXPECT_NEAR(evaluate(*tf, 2.0).a, 0.4, 1e-15) << name;
    EXPECT_EQ(evaluate(*tf, 6.0).a, 0.8) << name;
    // Points spread evenly.
    const std::size_t n = tf->color.size();
    for (std::size_t i = 0; i < n; ++i)
      EXPECT_NEAR(tf->color[i].value, -2.0 + 8.0 * double(i) / double(n - 1), 1e-14) << name << " " << i;
  }
  auto viridis = *preset("viridis", 0.0, 1.0);
  EXPECT_GE(viridis.color.size(), 16u);
  expectRgba(evaluate(viridis, 0.0), 0.267004, 0.004874, 0.329415, 0.0);
  expectRgba(evaluate(viridis, 1.0), 0.993248, 0.906157, 0.143936, 1.0);
  // matplotlib's viridis(0.5) is entry 128 (0.127568, 0.566949, 0.550556); the 1/15 samples
  // interpolate it within a few thousandths.
  expectRgba(evaluate(viridis, 128.0 / 255.0), 0.127568, 0.566949, 0.550556, 128.0 / 255.0, 4e-3);

  auto coolWarm = *preset("cool-warm", -1.0, 1.0);
  expectRgba(evaluate(coolWarm, -1.0), 0.230, 0.299, 0.754, 0.0, 1e-3);
  expectRgba(evaluate(coolWarm, 0.0), 0.865, 0.865, 0.865, 0.5, 1e-3);
  expectRgba(evaluate(coolWarm, 1.0), 0.706, 0.016, 0.150, 1.0, 1e-3);

  auto grey = *preset("grey", 0.0, 4.0, 1.0);
  expectRgba(evaluate(grey, 1.0), 0.25, 0.25, 0.25, 0.25);

  // Hue: 240° (blue) at lo to 0° (red) at hi, linear in hue.
  auto hue = *preset("hue", 0.0, 1.0);
  expectRgba(evaluate(hue, 0.0), 0.0, 0.0, 1.0, 0.0, 1e-15);
  expectRgba(evaluate(hue, 0.25), 0.0, 1.0, 1.0, 0.25, 1e-15);  // 180°: cyan
  expectRgba(evaluate(hue, 0.5), 0.0, 1.0, 0.0, 0.5, 1e-15);    // 120°: green
  expectRgba(evaluate(hue, 0.75), 1.0, 1.0, 0.0, 0.75, 1e-15);  // 60°: yellow
  expectRgba(evaluate(hue, 1.0), 1.0, 0.0, 0.0, 1.0, 1e-15);
  expectRgba(evaluate(hue, 1.0 / 12.0), 0.0, 1.0 / 3.0, 1.0, 1.0 / 12.0, 1e-15);  // 220°

  // MATLAB's jet: dark blue, blue at 1/8, cyan at 3/8, yellow at 5/8, red at 7/8, dark red.
  auto jet = *preset("jet", 0.0, 8.0);
  expectRgba(evaluate(jet, 0.0), 0.0, 0.0, 0.5, 0.0, 1e-15);
  expectRgba(evaluate(jet, 0.5), 0.0, 0.0, 0.75, 0.0625, 1e-15);
  expectRgba(evaluate(jet, 3.0), 0.0, 1.0, 1.0, 0.375, 1e-15);
  expectRgba(evaluate(jet, 4.0), 0.5, 1.0, 0.5, 0.5, 1e-15);
  expectRgba(evaluate(jet, 7.0), 1.0, 0.0, 0.0, 0.875, 1e-15);
  expectRgba(evaluate(jet, 8.0), 0.5, 0.0, 0.0, 1.0, 1e-15);
  // hot: red ramps up to 3/8, green to 6/8, blue to 1.
  auto hot = *preset("hot", 0.0, 8.0);
  expectRgba(evaluate(hot, 1.5), 0.5, 0.0, 0.0, 1.5 / 8.0, 1e-15);
  expectRgba(evaluate(hot, 4.5), 1.0, 0.5, 0.0, 4.5 / 8.0, 1e-15);
  expectRgba(evaluate(hot, 7.0), 1.0, 1.0, 0.5, 7.0 / 8.0, 1e-15);
  auto bwr = *preset("blue-white-red", -1.0, 1.0);
  expectRgba(evaluate(bwr, -0.5), 0.5, 0.5, 1.0, 0.25, 1e-15);
  expectRgba(evaluate(bwr, 0.0), 1.0, 1.0, 1.0, 0.5, 1e-15);
}

TEST(TransferFunctionTest, ReversedColoursMirrorTheMapAndKeepTheOpacity) {
  for (const std::string& name : presetNames()) {
    const auto tf = *preset(name, -1.0, 3.0, 0.7);
    auto reversed = tf;
    reverseColors(reversed);
    for (double v : {-1.0, -0.3, 0.5, 1.0, 2.2, 3.0}) {
      const glm::dvec4 a = evaluate(reversed, v), b = evaluate(tf, 2.0 - v);  // mirrored about the middle, 1
      EXPECT_NEAR(a.r, b.r, 1e-12) << name << " at " << v;
      EXPECT_NEAR(a.g, b.g, 1e-12) << name << " at " << v;
      EXPECT_NEAR(a.b, b.b, 1e-12) << name << " at " << v;
      EXPECT_EQ(a.a, evaluate(tf, v).a) << name;
    }
    reverseColors(reversed);
    for (std::size_t i = 0; i < tf.color.size(); ++i) EXPECT_EQ(reversed.color[i].g, tf.color[i].g) << name;
  }
}

TEST(TransferFunctionTest, LogPresetSpreadsPointsInLogSpace) {
  auto tf = preset("viridis", 1.0, 1000.0, 1.0, Mapping::Log);
  ASSERT_TRUE(tf);
  EXPECT_EQ(tf->mapping, Mapping::Log);
  ASSERT_EQ(tf->color.size(), 16u);
  EXPECT_NEAR(tf->color[5].value, 10.0, 1e-12);  // 5/15 of three decades
  EXPECT_NEAR(tf->color[10].value, 100.0, 1e-11);
  EXPECT_EQ(tf->color.back().value, 1000.0);
  EXPECT_NEAR(evaluate(*tf, 10.0).a, 1.0 / 3.0, 1e-15);  // the ramp is linear in log10 too

  for (double lo : {0.0, -1.0}) {
    auto bad = preset("viridis", lo, 10.0, 1.0, Mapping::Log);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().code, ErrorCode::InvalidArgument);
  }
}

TEST(TransferFunctionTest, PresetRefusesBadArguments) {
  auto unknown = preset("rainbow", 0.0, 1.0);
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().code, ErrorCode::NotFound);
  for (const std::string& name : presetNames())
    EXPECT_NE(unknown.error().message.find(name), std::string::npos) << unknown.error().message;
  EXPECT_FALSE(preset("grey", 1.0, 1.0));
  EXPECT_FALSE(preset("grey", 2.0, 1.0));
  EXPECT_FALSE(preset("grey", 0.0, kNaN));
  EXPECT_FALSE(preset("grey", 0.0, 1.0, 1.5));
  EXPECT_FALSE(preset("grey", 0.0, 1.0, -0.5));
}

TEST(TransferFunctionTest, ValidateNamesThePoint) {
  const auto expectError = [](const TransferFunction& tf, const std::string& field) {
    const std::string msg = errorOf(validateTransferFunction(tf));
    EXPECT_EQ(msg.rfind(field + ":", 0), 0u) << "'" << msg << "' should start with " << field;
  };
  TransferFunction tf = sample();
  tf.color.clear();
  expectError(tf, "transfer_function.color");
  tf = sample();
  tf.opacity.clear();
  expectError(tf, "transfer_function.opacity");
  tf = sample();
  tf.opacity = {{2.0, 0.0}, {1.0, 1.0}};  // inverted
  expectError(tf, "transfer_function.opacity[1]");
  tf = sample();
  tf.color[2].value = 0.5;  // below point 1's 1.0
  expectError(tf, "transfer_function.color[2]");
  tf = sample();
  tf.color[1].g = 1.5;
  expectError(tf, "transfer_function.color[1]");
  tf = sample();
  tf.color[0].b = kNaN;
  expectError(tf, "transfer_function.color[0]");
  tf = sample();
  tf.opacity[1].alpha = -0.1;
  expectError(tf, "transfer_function.opacity[1]");
  tf = sample();
  tf.opacity[0].value = kNaN;
  expectError(tf, "transfer_function.opacity[0]");
  tf = sample();
  tf.mapping = Mapping::Log;  // point 0 is at 0
  expectError(tf, "transfer_function.color[0]");
  // A zero-width range is allowed only for a constant function.
  tf.mapping = Mapping::Linear;
  tf.color = {{1.0, 0.0, 0.0, 0.0}, {1.0, 1.0, 1.0, 1.0}};
  tf.opacity = {{1.0, 0.5}};
  expectError(tf, "transfer_function.color");
  tf.color = {{1.0, 0.1, 0.2, 0.3}, {1.0, 0.1, 0.2, 0.3}};
  tf.opacity = {{1.0, 0.5}, {1.0, 0.6}};
  expectError(tf, "transfer_function.opacity");
  tf.opacity = {{1.0, 0.5}, {1.0, 0.5}};
  EXPECT_TRUE(validateTransferFunction(tf));
}

TEST(TransferFunctionTest, RangeSpansBothLists) {
  TransferFunction tf;
  tf.color = {{1.0, 0.0, 0.0, 0.0}, {3.0, 1.0, 1.0, 1.0}};
  tf.opacity = {{0.5, 0.0}, {2.0, 1.0}};
  EXPECT_EQ(tf.lo(), 0.5);
  EXPECT_EQ(tf.hi(), 3.0);
  const auto t = table(tf, 6);  // u = i/5 over [0.5, 3]
  EXPECT_EQ(t[1], glm::vec4(evaluate(tf, 1.0)));
  EXPECT_EQ(t[0].r, 0.0f);  // below the first colour point: its colour
  EXPECT_EQ(t[5].a, 1.0f);  // beyond the last opacity point: its alpha
}

}  // namespace
}  // namespace warpvis::render
