// The background under the volume (Scene::background, Scene::backgroundTop): a vertical gradient
// is the same row for row in every GPU mode as backgroundAt says, composites under a translucent
// volume as the exact reference does, and shows around opaque surfaces, which hide it; one colour
// compiles no gradient code.

#include <warpvis/grid/Synthetic.h>
#include <warpvis/image/Compare.h>
#include <warpvis/render/ReferenceRenderer.h>
#include <warpvis/render/VolumeRenderer.h>

#include "GlTestContext.h"
#include "VolumeTestScenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace warpvis::render {
namespace {

std::shared_ptr<const grid::Zone> shearedBox() {
  grid::ShearedBoxParams p;
  p.dims = {25, 17, 13};
  p.shearXY = 0.3;
  p.shearXZ = 0.0;
  return test::ownOrDie(grid::makeShearedBox(p));
}

// A renderer holding the box with the scalar x / 30 (0 .. 1 across it), its warp at 32³.
std::unique_ptr<VolumeRenderer> rampRenderer(const std::shared_ptr<const grid::Zone>& zone) {
  auto r = test::makeRenderer();
  if (!r) return r;
  EXPECT_TRUE(r->setVolume(zone, test::buildWarpOrDie(*zone, 32)));
  EXPECT_TRUE(r->setScalars(test::nodeField(*zone, [](const glm::dvec3& p) { return p.x / 30.0; }), 0));
  return r;
}

image::Image renderOrDie(VolumeRenderer& r, const Scene& s) {
  auto f = r.render(s);
  EXPECT_TRUE(f) << (f ? "" : f.error().message);
  if (f && s.mode != RenderMode::Slice) {  // slices get the background in their resolve pass
    EXPECT_EQ(f->stats.variant.find("BACKGROUND_GRADIENT") != std::string::npos, s.backgroundTop.has_value());
  }
  return f ? std::move(f->image) : image::Image::blank(s.width, s.height);
}

// The largest channel difference between the pixel and the scene's background on its row.
int offBackground(const image::Image& im, const Scene& s, int x, int y) {
  const glm::dvec4 bg = backgroundAt(s, y);
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(im.pixel(x, y)[c]) - image::toUnorm8(bg[c])));
  return d;
}

Scene gradientScene(const grid::Aabb& box) {
  Scene s = test::fittedScene(box, 0.0, 1.0, 96, 72);
  s.background = {0.05, 0.1, 0.3, 1.0};
  s.backgroundTop = glm::dvec4(0.9, 0.6, 0.2, 1.0);
  s.slices = 300;
  s.resampledResolution = 48;
  return s;
}

TEST(BackgroundTest, AGradientRunsFromTheBottomRowToTheTopRow) {
  Scene s;
  s.height = 5;
  s.background = {0.0, 0.2, 1.0, 1.0};
  EXPECT_EQ(backgroundAt(s, 0), s.background);  // one colour: every row
  s.backgroundTop = glm::dvec4(1.0, 0.6, 0.0, 1.0);
  EXPECT_EQ(backgroundAt(s, 4), s.background);  // image rows count from the top
  EXPECT_EQ(backgroundAt(s, 0), *s.backgroundTop);
  EXPECT_NEAR(backgroundAt(s, 1).r, 0.75, 1e-15);
  EXPECT_NEAR(backgroundAt(s, 2).g, 0.4, 1e-15);
  s.height = 1;  // one row: the bottom colour
  EXPECT_EQ(backgroundAt(s, 0), s.background);
  const grid::Aabb box{{0, 0, 0}, {1, 1, 1}};
  Scene valid = test::fittedScene(box, 0.0, 1.0, 8, 6);
  valid.backgroundTop = glm::dvec4(1.0, 1.0, 1.0, 1.0);
  EXPECT_TRUE(validateScene(valid, {}, box, 1, 1));
  valid.backgroundTop = glm::dvec4(1.0, 1.5, 0.0, 1.0);
  auto bad = validateScene(valid, {}, box, 1, 1);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "scene.background.top[1]: 1.5 is outside 0..1");
}

TEST(BackgroundGLTest, AGradientIsTheSameRowForRowInEveryMode) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shearedBox();
  auto r = rampRenderer(zone);
  ASSERT_TRUE(r);
  Scene s = gradientScene(zone->bounds());
  s.transfer.opacity = {{0.0, 0.0}, {1.0, 0.0}};  // a volume that shows nothing
  for (RenderMode mode : {RenderMode::Raycast, RenderMode::Slice, RenderMode::Resampled}) {
    s.mode = mode;
    const image::Image im = renderOrDie(*r, s);
    int worst = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) worst = std::max(worst, offBackground(im, s, x, y));
    // One rounding to 8 bits of a float mix: at most one step off.
    EXPECT_LE(worst, 1) << toString(mode);
  }
}

TEST(BackgroundGLTest, AVolumeCompositesOverTheGradientAsTheReferenceDoes) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shearedBox();
  const std::vector<float> values = test::nodeField(
      *zone, [](const glm::dvec3& p) { return 0.5 + 0.45 * std::sin(0.35 * p.x) * std::cos(0.4 * p.y); });
  auto r = test::makeRenderer();
  ASSERT_TRUE(r->setVolume(zone, test::buildWarpOrDie(*zone, 64)));
  ASSERT_TRUE(r->setScalars(values, 0));
  Scene s = resolveScene(gradientScene(zone->bounds()), zone->bounds());
  s.transfer.opacity = {{0.0, 0.0}, {1.0, 0.6}};
  Scene uniform = s;
  uniform.backgroundTop.reset();
  for (RenderMode mode : {RenderMode::Raycast, RenderMode::Slice}) {
    s.mode = uniform.mode = mode;
    auto ref = renderReference(s, *zone, values);
    auto refUniform = renderReference(uniform, *zone, values);
    ASSERT_TRUE(ref && refUniform);
    const double rmse = image::compareImages(renderOrDie(*r, s), ref->image)->rmse;
    const double rmseUniform = image::compareImages(renderOrDie(*r, uniform), refUniform->image)->rmse;
    // The gradient must matter to the check: a uniform background is far from its reference.
    const double apart = image::compareImages(refUniform->image, ref->image)->rmse;
    std::printf("%s: RMSE against the reference, gradient %.2f, one colour %.2f (the two references %.1f apart)\n",
                toString(mode), rmse, rmseUniform, apart);
    EXPECT_GT(apart, 20.0);
    // The gradient adds one rounding of the background per pixel, no new error.
    EXPECT_LT(rmse, rmseUniform + 0.5) << toString(mode);
  }
}

TEST(BackgroundGLTest, OpaqueSurfacesHideTheGradientAndItShowsAroundThem) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shearedBox();
  auto r = rampRenderer(zone);
  ASSERT_TRUE(r);
  Scene s = gradientScene(zone->bounds());
  s.transfer.opacity = {{0.0, 0.0}, {1.0, 0.4}};
  auto boundary = parseSurface("boundary:0.6,0.3,0.2");
  ASSERT_TRUE(boundary);
  s.surfaces = {*boundary};
  s.outline = true;
  Scene black = s;
  black.backgroundTop.reset();
  black.background = {0.0, 0.0, 0.0, 1.0};
  for (RenderMode mode : {RenderMode::Raycast, RenderMode::Slice, RenderMode::Resampled}) {
    s.mode = black.mode = mode;
    const image::Image gradient = renderOrDie(*r, s), onBlack = renderOrDie(*r, black);
    int surfacePixels = 0, backgroundPixels = 0, neither = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        bool same = true, blackThere = true;
        for (int c = 0; c < 3; ++c) {
          same = same && std::abs(int(gradient.pixel(x, y)[c]) - int(onBlack.pixel(x, y)[c])) <= 1;
          blackThere = blackThere && onBlack.pixel(x, y)[c] == 0;
        }
        if (!blackThere) {
          // A surface or its outline: drawn the same over either background.
          ++surfacePixels;
          neither += !same;
        } else {
          ++backgroundPixels;
          neither += offBackground(gradient, s, x, y) > 1;
        }
      }
    EXPECT_GT(surfacePixels, s.width * s.height / 6) << toString(mode);
    EXPECT_GT(backgroundPixels, s.width * s.height / 6) << toString(mode);
    // Resampled mode's mask fringe past the sheared faces (SurfacesGLTest) blends the volume into
    // a few edge pixels, where the backgrounds then differ.
    EXPECT_LE(neither, mode == RenderMode::Resampled ? surfacePixels / 10 : 0) << toString(mode);
  }
}

}  // namespace
}  // namespace warpvis::render
