#include <warpvis/render/Scene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

namespace warpvis::render {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Diagonal exactly 10.
const grid::Aabb kBox{{0.0, 0.0, 0.0}, {6.0, 8.0, 0.0}};

Scene validScene() {
  Scene s;
  s.transfer = *preset("viridis", 0.0, 1.0);
  return s;
}

Result<void> check(const Scene& s, const SceneLimits& limits = {}) {
  return validateScene(s, limits, kBox, 2, 5);
}

// The scene with `mutate` applied must be refused with a message starting with `prefix`.
void expectRefused(const std::function<void(Scene&)>& mutate, const std::string& prefix,
                   const SceneLimits& limits = {}) {
  Scene s = validScene();
  mutate(s);
  const auto r = check(s, limits);
  ASSERT_FALSE(r) << "accepted; expected " << prefix;
  EXPECT_EQ(r.error().message.rfind(prefix, 0), 0u) << "'" << r.error().message << "' should start with " << prefix;
}

TEST(SceneTest, DefaultSceneWithATransferFunctionIsValid) {
  const auto r = check(validScene());
  EXPECT_TRUE(r) << r.error().message;
}

TEST(SceneTest, RefusesSizesOutsideTheLimits) {
  expectRefused([](Scene& s) { s.width = 0; }, "scene.width: 0 is outside 1..8192");
  expectRefused([](Scene& s) { s.height = -3; }, "scene.height: -3 is outside 1..8192");
  expectRefused([](Scene& s) { s.width = 8193; }, "scene.width: 8193 is outside 1..8192");
  expectRefused([](Scene& s) { s.height = 100000; }, "scene.height: 100000 is outside 1..8192");
  expectRefused(
      [](Scene& s) {
        s.width = 8192;
        s.height = 8192;
      },
      "scene.width × scene.height");
  Scene big = validScene();
  big.width = 9000;
  EXPECT_EQ(check(big).error().code, ErrorCode::LimitExceeded);
  big.width = 0;
  EXPECT_EQ(check(big).error().code, ErrorCode::InvalidArgument);
  SceneLimits small;
  small.maxWidth = 100;
  expectRefused([](Scene& s) { s.width = 101; }, "scene.width: 101 is outside 1..100", small);
  Scene edge = validScene();
  edge.width = 8192;
  edge.height = 4096;  // exactly maxPixels
  EXPECT_TRUE(check(edge));
}

TEST(SceneTest, RefusesABadCameraOrTransferFunction) {
  expectRefused([](Scene& s) { s.camera.position.x = kNaN; }, "camera.position");
  expectRefused([](Scene& s) { s.camera.viewUp = {0.0, 0.0, 1.0}; }, "camera.view_up");
  expectRefused([](Scene& s) { s.transfer.opacity = {{1.0, 0.0}, {0.0, 1.0}}; }, "transfer_function.opacity[1]");
  expectRefused([](Scene& s) { s.transfer = TransferFunction{}; }, "transfer_function.color");
}

TEST(SceneTest, RefusesBadDistancesAndTooManySamples) {
  expectRefused([](Scene& s) { s.sampleDistance = -1.0; }, "scene.sample_distance");
  expectRefused([](Scene& s) { s.sampleDistance = kNaN; }, "scene.sample_distance");
  expectRefused([](Scene& s) { s.opacityUnitDistance = std::numeric_limits<double>::infinity(); },
                "scene.opacity_unit_distance");
  SceneLimits limits;
  limits.maxSamplesPerRay = 100;
  // Box diagonal 10: h = 0.1 gives 100 samples, h = 0.099 gives 101.
  Scene s = validScene();
  s.sampleDistance = 0.1;
  EXPECT_TRUE(check(s, limits));
  expectRefused([](Scene& sc) { sc.sampleDistance = 0.099; }, "scene.sample_distance", limits);
  s.sampleDistance = 0.099;
  EXPECT_EQ(check(s, limits).error().code, ErrorCode::LimitExceeded);
  // The automatic distance (diagonal / 500) counts too.
  expectRefused([](Scene&) {}, "scene.sample_distance", limits);
  limits.maxSamplesPerRay = 501;  // 500 samples and a margin for the rounding of 10 / (10 / 500)
  EXPECT_TRUE(check(validScene(), limits));
}

// What one frame costs is bounded (issue 18: an 8192×4096 scene at 65 000 samples a ray held the
// render thread for every session ~16 minutes; resampled 1024 took 3 GB).
TEST(SceneTest, RefusesAFrameThatWouldCostTooMuch) {
  SceneLimits limits;
  limits.maxSamplesPerFrame = 1000 * 100;  // diagonal 10 at h = 0.1: 100 samples a ray
  Scene s = validScene();
  s.sampleDistance = 0.1;
  s.width = 40;
  s.height = 25;  // 1000 pixels × 100 samples: at the limit
  EXPECT_TRUE(check(s, limits));
  s.height = 26;
  auto r = check(s, limits);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::LimitExceeded);
  EXPECT_EQ(r.error().message,
            "scene: 1040 pixels × 100 samples a ray (sample_distance 0.1) is 104000 samples a frame, "
            "over the limit of 100000: use a smaller size or a larger sample_distance");
  // Slicing: slices × pixels.
  s.height = 25;
  s.mode = RenderMode::Slice;
  s.slices = 101;
  expectRefused([&](Scene& sc) { sc = s; }, "scene: 1000 pixels × 101 slices is 101000", limits);
  // The scene, under the default limits.
  Scene attack = validScene();
  attack.width = 8192;
  attack.height = 4096;
  attack.sampleDistance = 10.0 / 65000.0;
  EXPECT_EQ(check(attack).error().code, ErrorCode::LimitExceeded);
  attack.sampleDistance = 0.0;  // automatic: diagonal / 500, a saved 8K image goes through
  EXPECT_TRUE(check(attack)) << check(attack).error().message;

  // Resampled: points along the longest side, the others in proportion (kBox 6 × 8 × 0: 2 in z).
  Scene resampled = validScene();
  resampled.mode = RenderMode::Resampled;
  resampled.resampledResolution = 1000;
  limits = {};
  limits.maxResampledPoints = 750 * 1000 * 2;
  EXPECT_TRUE(check(resampled, limits));
  limits.maxResampledPoints -= 1;
  expectRefused(
      [&](Scene& sc) { sc = resampled; },
      "scene.resampled_resolution: 1000 gives 1500000 lattice points over this box, over the limit of 1499999", limits);
}

TEST(SceneTest, RefusesAnEmptyBox) {
  const grid::Aabb point{{1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}};
  const auto r = validateScene(validScene(), {}, point, 1, 1);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("box"), std::string::npos) << r.error().message;
}

TEST(SceneTest, RefusesOtherFields) {
  expectRefused([](Scene& s) { s.zone = 2; }, "scene.zone: 2 is outside 0..1");
  expectRefused([](Scene& s) { s.step = 5; }, "scene.step: 5 is outside 0..4");
  expectRefused([](Scene& s) { s.slices = 0; }, "scene.slices: 0 is outside 1..16384");
  expectRefused([](Scene& s) { s.slices = 16385; }, "scene.slices: 16385 is outside 1..16384");
  expectRefused([](Scene& s) { s.background.g = 1.5; }, "scene.background[1]: 1.5 is outside 0..1");
  expectRefused([](Scene& s) { s.background.a = kNaN; }, "scene.background[3]");
  expectRefused([](Scene& s) { s.errorTarget = -1.0; }, "scene.error_target");
  expectRefused([](Scene& s) { s.errorTarget = std::numeric_limits<double>::infinity(); }, "scene.error_target");
  expectRefused([](Scene& s) { s.resampledResolution = 1; }, "scene.resampled_resolution: 1 is outside 2..1024");
  expectRefused([](Scene& s) { s.resampledResolution = 2048; }, "scene.resampled_resolution: 2048 is outside 2..1024");
  const auto none = validateScene(validScene(), {}, kBox, 0, 1);
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().message.rfind("scene.zone:", 0), 0u) << none.error().message;
}

TEST(SceneTest, ResolveFillsTheAutomaticDistances) {
  const Scene r = resolveScene(validScene(), kBox);
  EXPECT_DOUBLE_EQ(r.sampleDistance, 10.0 / 500.0);
  EXPECT_DOUBLE_EQ(r.opacityUnitDistance, 10.0 / 60.0);
  Scene given = validScene();
  given.sampleDistance = 0.3;
  given.opacityUnitDistance = 0.7;
  const Scene kept = resolveScene(given, kBox);
  EXPECT_EQ(kept.sampleDistance, 0.3);
  EXPECT_EQ(kept.opacityUnitDistance, 0.7);
  const Scene empty = resolveScene(validScene(), grid::Aabb{});
  EXPECT_EQ(empty.sampleDistance, 0.0);
  EXPECT_EQ(empty.opacityUnitDistance, 0.0);
}

TEST(SceneTest, EffectiveFilter) {
  Scene s;
  EXPECT_EQ(effectiveFilter(s), Filter::Hardware);  // errorTarget 0: 8-bit weights suffice
  s.errorTarget = 1.0 / 512.0;
  EXPECT_EQ(effectiveFilter(s), Filter::Manual);
  s.errorTarget = 1.0 / 256.0;
  EXPECT_EQ(effectiveFilter(s), Filter::Hardware);
  s.errorTarget = 0.01;
  EXPECT_EQ(effectiveFilter(s), Filter::Hardware);
  s.filter = Filter::Hardware;
  s.errorTarget = 1e-6;
  EXPECT_EQ(effectiveFilter(s), Filter::Hardware);
  s.filter = Filter::Manual;
  s.errorTarget = 0.0;
  EXPECT_EQ(effectiveFilter(s), Filter::Manual);
}

TEST(SceneTest, WordsRoundTripAndErrorsListTheAcceptedWords) {
  for (RenderMode m : {RenderMode::Raycast, RenderMode::Slice, RenderMode::Resampled, RenderMode::Reference})
    EXPECT_EQ(*parseRenderMode(toString(m)), m);
  for (Filter f : {Filter::Auto, Filter::Hardware, Filter::Manual}) EXPECT_EQ(*parseFilter(toString(f)), f);
  for (warp::Storage p : {warp::Storage::Float32, warp::Storage::Unorm16})
    EXPECT_EQ(*parseWarpPrecision(warpPrecisionName(p)), p);

  const auto mode = parseRenderMode("Raycast");  // case matters
  ASSERT_FALSE(mode);
  EXPECT_EQ(mode.error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(mode.error().message, "render mode 'Raycast' is not one of raycast, slice, resampled, reference");
  const auto filter = parseFilter("linear");
  ASSERT_FALSE(filter);
  EXPECT_EQ(filter.error().message, "filter 'linear' is not one of auto, hardware, manual");
  const auto precision = parseWarpPrecision("float16");
  ASSERT_FALSE(precision);
  EXPECT_EQ(precision.error().message, "precision 'float16' is not one of float32, unorm16");
}

}  // namespace
}  // namespace warpvis::render
