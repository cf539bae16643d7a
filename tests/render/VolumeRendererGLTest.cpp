// The GPU volume renderer on the shared EGL context: exact images where the method gives exact
// answers (empty and opaque transfer functions), the paper's Figure 3 stencil case, shader
// variants, slicing against ray casting, refusals.

#include <warpvis/grid/Synthetic.h>
#include <warpvis/image/Image.h>
#include <warpvis/render/VolumeRenderer.h>

#include "GlTestContext.h"
#include "VolumeTestScenes.h"

#include <glm/vec2.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace warpvis::render {
namespace {

using test::fittedScene;
using test::makeRenderer;

std::shared_ptr<const grid::Zone> shell() {
  grid::ShellSectorParams p;
  p.dims = {40, 32, 24};
  auto z = grid::makeShellSector(p);
  EXPECT_TRUE(z);
  return std::make_shared<const grid::Zone>(std::move(*z));
}

std::shared_ptr<const grid::Zone> shearedBox() {
  grid::ShearedBoxParams p;
  p.dims = {24, 20, 16};
  auto z = grid::makeShearedBox(p);
  EXPECT_TRUE(z);
  return std::make_shared<const grid::Zone>(std::move(*z));
}

std::array<std::uint8_t, 4> bytes(const glm::dvec4& c) {
  return {image::toUnorm8(c.r), image::toUnorm8(c.g), image::toUnorm8(c.b), image::toUnorm8(c.a)};
}

bool pixelIs(const image::Image& im, int x, int y, const std::array<std::uint8_t, 4>& c) {
  const std::uint8_t* p = im.pixel(x, y);
  return p[0] == c[0] && p[1] == c[1] && p[2] == c[2] && p[3] == c[3];
}

const RenderMode kGpuModes[] = {RenderMode::Raycast, RenderMode::Slice, RenderMode::Resampled};

TEST(VolumeRendererGLTest, EmptyTransferFunctionRendersTheBackgroundExactly) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shell();
  auto warp = test::buildWarpOrDie(*zone, 32);
  auto r = makeRenderer();
  ASSERT_TRUE(r->setVolume(zone, warp));
  const auto field = test::nodeField(*zone, [](const glm::dvec3& p) { return p.x + p.y; });
  ASSERT_TRUE(r->setScalars(field, 0));
  Scene s = fittedScene(zone->bounds(), -4.0, 4.0, 64, 48);
  s.transfer.opacity = {{-4.0, 0.0}, {4.0, 0.0}};
  s.background = {0.2, 0.4, 0.6, 1.0};
  s.slices = 64;
  s.resampledResolution = 32;
  for (RenderMode mode : kGpuModes) {
    s.mode = mode;
    auto f = r->render(s);
    ASSERT_TRUE(f) << f.error().message;
    int wrong = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) wrong += !pixelIs(f->image, x, y, bytes(s.background));
    EXPECT_EQ(wrong, 0) << toString(mode);
  }
}

TEST(VolumeRendererGLTest, ConstantOpaqueFieldRendersOneColourWhereTheGridIs) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shearedBox();
  auto warp = test::buildWarpOrDie(*zone, 32);
  ASSERT_GT(warp->stats.exterior, 0) << "a sheared box leaves exterior voxels in its bounding box";
  auto r = makeRenderer();
  ASSERT_TRUE(r->setVolume(zone, warp));
  ASSERT_TRUE(r->setScalars(std::vector<float>(static_cast<std::size_t>(zone->dims().nodes()), 0.5f), 0));
  Scene s = fittedScene(zone->bounds(), 0.0, 1.0, 80, 60);
  // Components whose bytes are whole (0.8 · 255 = 204): no rounding tie for fp32 noise to tip.
  s.transfer.color = {{0.0, 0.8, 0.4, 0.2}};
  s.transfer.opacity = {{0.0, 1.0}};
  s.background = {0.0, 0.0, 0.0, 1.0};
  s.slices = 200;
  s.resampledResolution = 48;
  const auto colour = bytes({0.8, 0.4, 0.2, 1.0});
  const auto background = bytes(s.background);
  for (RenderMode mode : kGpuModes) {
    s.mode = mode;
    auto f = r->render(s);
    ASSERT_TRUE(f) << f.error().message;
    int inside = 0, other = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        if (pixelIs(f->image, x, y, colour)) {
          ++inside;
        } else if (!pixelIs(f->image, x, y, background)) {
          if (other++ == 0) {
            const std::uint8_t* p = f->image.pixel(x, y);
            ADD_FAILURE() << "pixel " << x << "," << y << " is " << int(p[0]) << " " << int(p[1]) << " " << int(p[2])
                          << " " << int(p[3]);
          }
        }
      }
    // Opacity 1: the first sample inside the grid decides the pixel, so every pixel is the
    // colour or the background, nothing in between.
    EXPECT_EQ(other, 0) << toString(mode);
    EXPECT_GT(inside, s.width * s.height / 6) << toString(mode);
  }
}

// Pixel of world point (x, y) for an orthographic camera looking down -z at the box centre.
glm::ivec2 pixelOf(const Scene& s, const glm::dvec3& centre, double x, double y) {
  const double aspect = double(s.width) / s.height;
  const double nx = (x - centre.x) / (s.camera.parallelScale * aspect), ny = (y - centre.y) / s.camera.parallelScale;
  return {static_cast<int>(std::floor((nx + 1.0) / 2.0 * s.width)),
          static_cast<int>(std::floor((1.0 - ny) / 2.0 * s.height))};
}

TEST(VolumeRendererGLTest, StencilRemovesTheExtraneousGridBetweenArmsOfACGrid) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  // Warp voxels of 4/63 in x and y; the gap between the arms is 2.5 voxels wide at r = 1 and
  // 5 at r = 2, so lattice rows lie in the gap and their neighbourhoods hold no interior voxel
  // (paper §3.3, Figure 3): the warp there interpolates between s < 0 and s > max.
  auto zone = test::makeCGrid(0.16);
  warp::BuildParams params;
  params.resolution = {64, 64, 4};
  auto built = warp::buildWarp(*zone, params);
  ASSERT_TRUE(built) << built.error().message;
  auto warp = std::make_shared<const warp::Warp>(std::move(*built));
  ASSERT_GT(warp->stats.exterior, 0);

  Scene s = fittedScene(zone->bounds(), 0.0, 1.0, 200, 200, {0.0, 0.0, 1.0}, Projection::Orthographic);
  s.transfer.color = {{0.0, 1.0, 1.0, 1.0}};
  s.transfer.opacity = {{0.0, 1.0}};
  const glm::dvec3 centre = (zone->bounds().lo + zone->bounds().hi) * 0.5;
  auto gapPixelsColoured = [&](VolumeRenderer& r) {
    auto f = r.render(s);
    if (!f) {
      ADD_FAILURE() << f.error().message;
      return -1;
    }
    int coloured = 0, checked = 0;
    for (double x = 1.05; x <= 1.95; x += 0.01) {
      const double halfGap = x * std::sin(0.08);
      for (double y = -0.4 * halfGap; y <= 0.4 * halfGap; y += 0.2 * halfGap) {
        const glm::ivec2 p = pixelOf(s, centre, x, y);
        ++checked;
        coloured += f->image.pixel(p.x, p.y)[0] != 0;
      }
    }
    EXPECT_GT(checked, 200);
    // And the arms themselves are there.
    const glm::ivec2 arm = pixelOf(s, centre, 1.5, 0.3);
    EXPECT_EQ(f->image.pixel(arm.x, arm.y)[0], 255);
    return coloured;
  };
  const auto field = std::vector<float>(static_cast<std::size_t>(zone->dims().nodes()), 0.5f);
  auto with = makeRenderer();
  ASSERT_TRUE(with->setVolume(zone, warp));
  ASSERT_TRUE(with->setScalars(field, 0));
  EXPECT_EQ(gapPixelsColoured(*with), 0) << "the stencil must cut the gap";
  RendererOptions noStencil;
  noStencil.withoutStencil = true;
  auto without = makeRenderer(noStencil);
  ASSERT_TRUE(without->setVolume(zone, warp));
  ASSERT_TRUE(without->setScalars(field, 0));
  EXPECT_GT(gapPixelsColoured(*without), 50) << "without the stencil the extraneous grid should fill the gap";
  EXPECT_FALSE(without->featuresFor(s).rayBounds);
}

TEST(VolumeRendererGLTest, VariantsLeaveOutWhatTheSceneDoesNotUse) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  // An axis-aligned box grid fills its bounding box: no exterior voxels, no stencil.
  grid::ShearedBoxParams boxParams;
  boxParams.dims = {12, 10, 8};
  boxParams.shearXY = boxParams.shearXZ = 0.0;
  auto box = std::make_shared<const grid::Zone>(std::move(*grid::makeShearedBox(boxParams)));
  auto boxWarp = test::buildWarpOrDie(*box, 16);
  ASSERT_EQ(boxWarp->stats.exterior, 0);
  auto r = makeRenderer();
  ASSERT_TRUE(r->setVolume(box, boxWarp));
  ASSERT_TRUE(r->setScalars(test::nodeField(*box, [](const glm::dvec3& p) { return 1.0 + p.x; }), 0));
  Scene s = fittedScene(box->bounds(), 1.0, 12.0, 32, 24);
  s.warpPrecision = warp::Storage::Float32;
  s.filter = Filter::Hardware;

  auto uniform = [&](const Scene& scene, const char* name) {
    auto program = const_cast<ProgramCache&>(r->programs()).get(r->featuresFor(scene));
    EXPECT_TRUE(program);
    return (*program)->uniformLocation(name);
  };
  auto f = r->render(s);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->stats.variant, "raycast");
  EXPECT_TRUE(f->stats.compiled);
  // Left-out features are not in the compiled program: their uniforms do not exist.
  EXPECT_EQ(uniform(s, "uStencilCut"), -1);
  EXPECT_EQ(uniform(s, "uScalarDecode"), -1);
  EXPECT_EQ(uniform(s, "uWarpTexels"), -1);
  EXPECT_EQ(uniform(s, "uWarpScale"), -1);
  // The same features again: nothing is compiled.
  s.camera.position += glm::dvec3(0.5, 0.0, 0.0);
  auto again = r->render(s);
  ASSERT_TRUE(again);
  EXPECT_FALSE(again->stats.compiled);

  // Each feature asked for is compiled in.
  Scene all = s;
  all.warpPrecision = warp::Storage::Unorm16;
  all.scalarPrecision = ScalarFormat::Unorm16;
  all.filter = Filter::Manual;
  auto log = preset("grey", 1.0, 12.0, 0.8, Mapping::Log);
  ASSERT_TRUE(log);
  all.transfer = *log;
  auto g = r->render(all);
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->stats.variant, "raycast+MANUAL_FILTER+SCALAR_UNORM16+LOG_MAPPING");
  EXPECT_GE(uniform(all, "uWarpScale"), 0);
  EXPECT_GE(uniform(all, "uScalarDecode"), 0);
  // A 16-bit scalar under a linear mapping needs no decode: it is folded into the mapping.
  Scene linear16 = s;
  linear16.scalarPrecision = ScalarFormat::Unorm16;
  EXPECT_EQ(r->featuresFor(linear16).key(), "raycast");
  EXPECT_GE(uniform(all, "uWarpTexels"), 0);

  // A grid with exterior voxels gets the stencil.
  auto sheared = shearedBox();
  auto shearedWarp = test::buildWarpOrDie(*sheared, 16);
  ASSERT_TRUE(r->setVolume(sheared, shearedWarp));
  EXPECT_TRUE(r->featuresFor(s).stencil);
  EXPECT_GE(uniform(s, "uStencilCut"), 0);
}

TEST(VolumeRendererGLTest, SlicingConvergesToRayCasting) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shell();
  auto warp = test::buildWarpOrDie(*zone, 48);
  auto r = makeRenderer();
  ASSERT_TRUE(r->setVolume(zone, warp));
  ASSERT_TRUE(r->setScalars(test::nodeField(*zone, [](const glm::dvec3& p) { return std::sin(2.0 * p.x) + p.z; }), 0));
  Scene s = fittedScene(zone->bounds(), -2.0, 5.0, 96, 72);
  s.transfer.opacity = {{-2.0, 0.0}, {5.0, 0.3}};
  s.sampleDistance = zone->bounds().diagonal() / 1500.0;
  s.mode = RenderMode::Raycast;
  auto ray = r->render(s);
  ASSERT_TRUE(ray) << ray.error().message;
  auto rms = [&](int slices) {
    Scene sl = s;
    sl.mode = RenderMode::Slice;
    sl.slices = slices;
    auto f = r->render(sl);
    EXPECT_TRUE(f) << f.error().message;
    double sum = 0.0;
    for (std::size_t i = 0; i < f->image.rgba.size(); ++i) {
      if (i % 4 == 3) continue;
      const double d = double(f->image.rgba[i]) - double(ray->image.rgba[i]);
      sum += d * d;
    }
    return std::sqrt(sum / (double(f->image.rgba.size()) * 0.75));
  };
  const double coarse = rms(60), fine = rms(1500);
  // Both sample the same volume integral; planes and spheres sample it at different points, a
  // difference that falls with the spacing.
  EXPECT_LT(fine, 2.0);
  EXPECT_LT(fine, coarse);
}

TEST(VolumeRendererGLTest, RefusesBadScenesWithAClearMessage) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shearedBox();
  auto warp = test::buildWarpOrDie(*zone, 16);
  auto r = makeRenderer();
  ASSERT_TRUE(r->setVolume(zone, warp));
  EXPECT_FALSE(r->render(fittedScene(zone->bounds(), 0, 1, 32, 24))) << "no scalars yet";
  ASSERT_TRUE(r->setScalars(std::vector<float>(static_cast<std::size_t>(zone->dims().nodes()), 0.5f), 0));
  EXPECT_FALSE(r->setScalars(std::vector<float>(5, 0.0f), 1)) << "wrong count";

  Scene s = fittedScene(zone->bounds(), 0, 1, 32, 24);
  Scene zero = s;
  zero.width = 0;
  auto e1 = r->render(zero);
  ASSERT_FALSE(e1);
  EXPECT_NE(e1.error().message.find("width"), std::string::npos) << e1.error().message;
  Scene nan = s;
  nan.camera.position.x = std::numeric_limits<double>::quiet_NaN();
  auto e2 = r->render(nan);
  ASSERT_FALSE(e2);
  EXPECT_NE(e2.error().message.find("position"), std::string::npos) << e2.error().message;
  SceneLimits small;
  small.maxWidth = 16;
  auto e3 = r->render(s, small);
  ASSERT_FALSE(e3);
  EXPECT_NE(e3.error().message.find("16"), std::string::npos) << e3.error().message;
  Scene ref = s;
  ref.mode = RenderMode::Reference;
  EXPECT_FALSE(r->render(ref));
  // Nothing accepted is lost: the renderer still renders the good scene.
  EXPECT_TRUE(r->render(s));
}

}  // namespace
}  // namespace warpvis::render

namespace warpvis::render {
namespace {

TEST(VolumeRendererGLTest, EmptySpaceSkippingChangesNoPixel) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  grid::TaperedCylinderParams cylinder;
  cylinder.dims = {40, 24, 12};
  std::vector<std::shared_ptr<const grid::Zone>> zones{
      shell(), test::makeCGrid(0.3),
      std::make_shared<const grid::Zone>(std::move(*grid::makeTaperedCylinder(cylinder)))};
  RendererOptions off;
  off.skipEmptySpace = false;
  for (const auto& zone : zones) {
    auto warp = test::buildWarpOrDie(*zone, 48);
    const glm::dvec3 c = (zone->bounds().lo + zone->bounds().hi) * 0.5;
    const auto values = test::nodeField(*zone, [&](const glm::dvec3& p) { return std::sin(3.0 * (p.x - c.x)) + p.z; });
    auto with = makeRenderer(), without = makeRenderer(off);
    for (auto* r : {with.get(), without.get()}) {
      ASSERT_TRUE(r->setVolume(zone, warp));
      ASSERT_TRUE(r->setScalars(values, 0));
    }
    for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
      for (const glm::dvec3& direction : {glm::dvec3(0.6, 0.5, 1.0), glm::dvec3(-1.0, 0.2, -0.3)}) {
        Scene s = fittedScene(zone->bounds(), -1.0, 1.0 + zone->bounds().hi.z, 80, 60, direction, projection);
        s.transfer.opacity = {{-1.0, 0.2}, {1.0 + zone->bounds().hi.z, 0.7}};
        const ShaderFeatures f = with->featuresFor(s);
        EXPECT_TRUE(f.rayBounds) << zone->name() << ": the camera is outside every brick";
        auto a = with->render(s), b = without->render(s);
        ASSERT_TRUE(a && b);
        EXPECT_FALSE(without->featuresFor(s).rayBounds);
        EXPECT_TRUE(a->image.rgba == b->image.rgba) << zone->name() << " " << toString(projection) << ": "
                                                    << a->stats.variant << " against " << b->stats.variant;
      }
    }
    // From inside the box, next to the grid, skipping would start rays inside a brick: it is off,
    // and the image is still the plain one.
    Scene inside = fittedScene(zone->bounds(), -1.0, 1.0, 40, 30);
    inside.camera.position = zone->node(zone->dims().ni / 2, zone->dims().nj / 2, zone->dims().nk / 2);
    inside.camera.focalPoint = inside.camera.position + glm::dvec3(1.0, 0.1, 0.2);
    EXPECT_FALSE(with->featuresFor(inside).rayBounds) << zone->name();
  }
}

TEST(VolumeRendererGLTest, DiagnosticsWithoutTheStencilMarchEveryBrick) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  // Without the stencil, exterior voxels' warp values show (the point of the diagnostic), so
  // bricks holding only exterior voxels are not empty any more.
  auto zone = shell();
  auto warp = test::buildWarpOrDie(*zone, 32);
  RendererOptions noStencil;
  noStencil.withoutStencil = true;
  auto r = makeRenderer(noStencil);
  ASSERT_TRUE(r->setVolume(zone, warp));
  const Scene s = fittedScene(zone->bounds(), 0.0, 1.0, 32, 24);
  EXPECT_FALSE(r->featuresFor(s).stencil);
  EXPECT_FALSE(r->featuresFor(s).rayBounds);
  auto normal = makeRenderer();
  ASSERT_TRUE(normal->setVolume(zone, warp));
  EXPECT_TRUE(normal->featuresFor(s).rayBounds);
}

// Float values quantised by the renderer go through the one quantiser (stream/Quantize.h): a NaN
// node takes code 0 and SCALAR_MISSING leaves its cells transparent, as a float texture does.
TEST(VolumeRendererGLTest, QuantisedScalarsLeaveMissingValuesTransparentAsFloatDoes) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shearedBox();
  auto warp = test::buildWarpOrDie(*zone, 16);
  auto r = makeRenderer();
  ASSERT_TRUE(r->setVolume(zone, warp));
  std::vector<float> values(static_cast<std::size_t>(zone->dims().nodes()));
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = float(i % 7) / 6.0f;
  for (std::size_t i = 0; i < values.size(); i += 97) values[i] = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(r->setScalars(values, 0));
  Scene s = fittedScene(zone->bounds(), 0.0, 1.0, 64, 48);
  auto exact = r->render(s);
  ASSERT_TRUE(exact) << exact.error().message;
  for (ScalarFormat f : {ScalarFormat::Unorm16, ScalarFormat::Unorm8}) {
    s.scalarPrecision = f;
    auto q = r->render(s);
    ASSERT_TRUE(q) << toString(f) << ": " << q.error().message;
    EXPECT_NE(q->stats.variant.find("SCALAR_MISSING"), std::string::npos) << q->stats.variant;
    // The codes are within half a step of the values (1/510 of the range at 8 bits): the colours
    // and the opacities within a few levels of 255, never a missing cell drawn.
    int worst = 0;
    for (std::size_t i = 0; i < exact->image.rgba.size(); ++i)
      worst = std::max(worst, std::abs(int(exact->image.rgba[i]) - int(q->image.rgba[i])));
    EXPECT_LE(worst, f == ScalarFormat::Unorm8 ? 4 : 1) << toString(f);
  }
}

TEST(VolumeRendererGLTest, RefusesAWarpOfAnotherZone) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto r = makeRenderer();
  auto a = shearedBox(), b = shell();
  auto e = r->setVolume(a, test::buildWarpOrDie(*b, 16));
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("the warp was not built for this zone"), std::string::npos) << e.error().message;
}

}  // namespace
}  // namespace warpvis::render
