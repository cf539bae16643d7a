// Gradient shading of the volume (Scene::shading, SHADING): the GPU lights each sample with the
// scalar's gradient taken by central differences through the warp; the CPU reference lights it
// with the exact physical gradient of the trilinear scalar in the located cell (J^-T ∇_uvw S).
// Both use render/Lighting.h's headlight, so their difference is the GPU's gradient and warp
// error; shading must change the picture, cost nothing when off, and refuse resampled mode.

#include <warpvis/grid/Synthetic.h>
#include <warpvis/grid/ZonePiece.h>
#include <warpvis/image/Compare.h>
#include <warpvis/render/ReferenceRenderer.h>
#include <warpvis/render/VolumeRenderer.h>

#include "GlTestContext.h"
#include "VolumeTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace warpvis::render {
namespace {

constexpr int kWidth = test::kAccuracyWidth, kHeight = test::kAccuracyHeight;

std::shared_ptr<const grid::Zone> shell() {
  grid::ShellSectorParams p;
  p.dims = {40, 36, 24};
  return test::ownOrDie(grid::makeShellSector(p));
}

// Smooth blobs with clear iso-surfaces: shading has gradients to show.
double blobs(const glm::dvec3& p) {
  return 0.5 + 0.5 * std::sin(1.3 * p.x) * std::cos(1.1 * p.y) * std::sin(0.9 * p.z + 0.4);
}

Scene shadedScene(const grid::Aabb& box) {
  Scene s = test::fittedScene(box, 0.0, 1.0, kWidth, kHeight);
  // A colourful map (so lighting changes every channel) with a step of opacity at the blobs.
  s.transfer.color = {{0.0, 0.2, 0.4, 0.9}, {0.5, 0.9, 0.9, 0.3}, {1.0, 0.9, 0.2, 0.1}};
  s.transfer.opacity = {{0.0, 0.0}, {0.55, 0.0}, {0.7, 0.6}, {1.0, 0.9}};
  return resolveScene(s, box);
}

struct Pair {
  double shaded = 0.0, unshaded = 0.0;  // RMSE GPU vs reference, 8-bit units
  int shadingChange = 0;                // max channel change the shading makes (reference)
};

Pair compareWithReference(VolumeRenderer& r, const std::vector<ReferenceZone>& zones, const Scene& base) {
  Pair out;
  image::Image ref[2];
  for (int shaded = 0; shaded < 2; ++shaded) {
    Scene s = base;
    s.shading = shaded == 1;
    auto gpu = r.render(s);
    EXPECT_TRUE(gpu) << (gpu ? "" : gpu.error().message);
    if (!gpu) return out;
    EXPECT_EQ(gpu->stats.variant.find("SHADING") != std::string::npos, s.shading) << gpu->stats.variant;
    auto reference = renderReference(s, zones, {});
    EXPECT_TRUE(reference) << (reference ? "" : reference.error().message);
    if (!reference) return out;
    const double rmse = image::compareImages(gpu->image, reference->image)->rmse;
    (shaded ? out.shaded : out.unshaded) = rmse;
    ref[shaded] = std::move(reference->image);
  }
  out.shadingChange = image::compareImages(ref[0], ref[1])->maxError;
  return out;
}

TEST(ShadingGLTest, TheGradientThroughTheWarpLightsLikeTheExactGradient) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shell();
  const std::vector<float> values = test::nodeField(*zone, blobs);
  auto r = test::makeRenderer();
  ASSERT_TRUE(r);
  ASSERT_TRUE(r->setVolume(zone, test::buildWarpOrDie(*zone, 96)));
  ASSERT_TRUE(r->setScalars(values, 0));
  auto locator = PointLocator::build(*zone, 0);
  ASSERT_TRUE(locator);
  const std::vector<ReferenceZone> zones{{&*locator, values, {}, nullptr}};
  const Scene s = shadedScene(zone->bounds());
  for (RenderMode mode : {RenderMode::Raycast, RenderMode::Slice}) {
    Scene m = s;
    m.mode = mode;
    m.slices = 600;
    const Pair p = compareWithReference(*r, zones, m);
    std::printf("%s: RMSE against the reference, unshaded %.2f, shaded %.2f; shading changes pixels by up to %d\n",
                toString(mode), p.unshaded, p.shaded, p.shadingChange);
    EXPECT_GT(p.shadingChange, 40) << "the lighting must show";
    // The gradient's own error (central differences over one sample distance, the warp's
    // position error in each of the six points) adds to the unshaded difference, not a new order.
    EXPECT_LT(p.shaded, 1.5 * p.unshaded + 1.5) << toString(mode);
  }
}

TEST(ShadingGLTest, ZonesAreShadedEachThroughItsOwnWarp) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shell();
  std::vector<ZoneVolume> volumes;
  std::vector<std::vector<float>> values;
  std::vector<PointLocator> locators;
  const auto ranges = grid::halveRange(grid::NodeRange::whole(zone->dims()), 1);
  for (const grid::NodeRange& range : ranges) {
    auto owned = test::ownOrDie(grid::subZone(*zone, range, "piece"));
    values.push_back(test::nodeField(*owned, blobs));
    volumes.push_back({owned, test::buildWarpOrDie(*owned, 64), ZoneOrigin{0, range}});
    auto locator = PointLocator::build(*owned, 0);
    ASSERT_TRUE(locator);
    locators.push_back(std::move(*locator));
  }
  auto r = test::makeRenderer();
  ASSERT_TRUE(r);
  ASSERT_TRUE(r->setVolumes(volumes));
  for (std::size_t z = 0; z < 2; ++z) ASSERT_TRUE(r->setScalars(z, values[z], 0));
  // Abutting halves: equal cell ranks everywhere, the earlier zone wins ties.
  std::vector<std::vector<float>> ranks(2);
  std::vector<ReferenceZone> zones;
  for (std::size_t z = 0; z < 2; ++z) {
    const grid::Dims d = volumes[z].zone->dims();
    ranks[z].assign(std::size_t((d.ni - 1) * (d.nj - 1) * (d.nk - 1)), 0.0f);
    zones.push_back({&locators[z], values[z], ranks[z], nullptr});
  }
  const Pair p = compareWithReference(*r, zones, shadedScene(zone->bounds()));
  std::printf("two zones: RMSE unshaded %.2f, shaded %.2f; shading changes pixels by up to %d\n", p.unshaded, p.shaded,
              p.shadingChange);
  EXPECT_GT(p.shadingChange, 40);
  EXPECT_LT(p.shaded, 1.5 * p.unshaded + 1.5);
}

TEST(ShadingGLTest, ResampledModeIsRefusedRatherThanDrawnUnlit) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shell();
  auto r = test::makeRenderer();
  ASSERT_TRUE(r);
  ASSERT_TRUE(r->setVolume(zone, test::buildWarpOrDie(*zone, 24)));
  ASSERT_TRUE(r->setScalars(test::nodeField(*zone, blobs), 0));
  Scene s = shadedScene(zone->bounds());
  s.shading = true;
  s.mode = RenderMode::Resampled;
  s.resampledResolution = 32;
  auto f = r->render(s);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("scene.shading: resampled mode is not shaded"), std::string::npos)
      << f.error().message;
}

}  // namespace
}  // namespace warpvis::render
