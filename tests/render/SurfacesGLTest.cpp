// Surfaces and outlines with the volume (Scene::surfaces, Scene::outline): opaque surfaces end
// the rays (checked against a volume that ends there by construction), a plane coloured by the
// scalar shows the node values through the transfer function and the headlight, the mesh
// follows the scene and not the time step, seam pieces draw their dataset zone's outline and no
// more, and bad surfaces are refused naming them.

#include <warpvis/grid/Synthetic.h>
#include <warpvis/grid/ZonePiece.h>
#include <warpvis/image/Compare.h>
#include <warpvis/render/Lighting.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/warp/Seams.h>

#include "GlTestContext.h"
#include "VolumeTestScenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace warpvis::render {
namespace {

using ZonePtr = std::shared_ptr<const grid::Zone>;

ZonePtr shearedBox(double shear = 0.3) {
  grid::ShearedBoxParams p;
  p.dims = {25, 17, 13};
  p.shearXY = shear;
  p.shearXZ = 0.0;
  return test::ownOrDie(grid::makeShearedBox(p));
}

Surface surface(const std::string& text) {
  auto s = parseSurface(text);
  EXPECT_TRUE(s) << (s ? "" : s.error().message);
  return s ? *s : Surface{};
}

image::Image renderOrDie(VolumeRenderer& r, const Scene& s) {
  auto f = r.render(s);
  EXPECT_TRUE(f) << (f ? "" : f.error().message);
  return f ? std::move(f->image) : image::Image::blank(s.width, s.height);
}

int channelDifference(const image::Image& a, const image::Image& b, int x, int y) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.pixel(x, y)[c]) - int(b.pixel(x, y)[c])));
  return d;
}

bool isBackground(const image::Image& im, int x, int y, const glm::dvec4& bg) {
  for (int c = 0; c < 3; ++c)
    if (im.pixel(x, y)[c] != image::toUnorm8(bg[c])) return false;
  return true;
}

// A renderer holding `zone` (32³ warp) with the ramp x / 30 as its scalars; null after a
// failure it reports.
std::unique_ptr<VolumeRenderer> rampRenderer(const ZonePtr& zone, const RendererOptions& options = {}) {
  auto r = test::makeRenderer(options);
  if (!r) return nullptr;
  auto volume = r->setVolume(zone, test::buildWarpOrDie(*zone, 32));
  auto scalars = r->setScalars(test::nodeField(*zone, [](const glm::dvec3& p) { return p.x / 30.0; }), 0);
  EXPECT_TRUE(volume && scalars);
  return volume && scalars ? std::move(r) : nullptr;
}

const RenderMode kGpuModes[] = {RenderMode::Raycast, RenderMode::Slice, RenderMode::Resampled};

TEST(SurfacesTest, TheTextFormReadsBackAndBadTextIsNamed) {
  for (const char* text : {"boundary", "k=0", "i=-1", "j=3@2", "boundary@1:scalar", "k=0:0.5,0.25,1"}) {
    auto s = parseSurface(text);
    ASSERT_TRUE(s) << text << ": " << s.error().message;
    EXPECT_EQ(toString(*s), text);
  }
  EXPECT_TRUE(parseSurface("k=0")->byScalar);
  EXPECT_FALSE(parseSurface("boundary")->byScalar);
  EXPECT_EQ(parseSurface("i=-1")->index, -1);
  for (const auto& [text, says] :
       {std::pair{"x=0", "'x=0' is not boundary"}, std::pair{"k=", "is not boundary"},
        std::pair{"k=1.5", "'1.5' is not a node index"}, std::pair{"k=0@z", "'@z' is not a zone index"},
        std::pair{"k=0:red", "colour 'red'"}, std::pair{"k=0:1,2,0", "0..1"}, std::pair{"k=0:", "nothing after ':'"}}) {
    auto s = parseSurface(text);
    ASSERT_FALSE(s) << text;
    EXPECT_NE(s.error().message.find(says), std::string::npos) << s.error().message;
  }
  const std::vector<grid::Dims> dims{{4, 5, 6}, {4, 5, 3}};
  EXPECT_TRUE(checkSurfaces({surface("k=-1"), surface("k=2"), surface("boundary@1")}, dims));
  auto outside = checkSurfaces({surface("k=5")}, dims);
  ASSERT_FALSE(outside);
  EXPECT_NE(outside.error().message.find("scene.surfaces[0] 'k=5': zone 1: the zone has nodes k = 0..2"),
            std::string::npos)
      << outside.error().message;
  EXPECT_FALSE(checkSurfaces({surface("k=0@2")}, dims));
  EXPECT_TRUE(checkSurfaces({surface("k=5@0")}, dims));
}

TEST(SurfacesGLTest, AnOpaqueBoundaryHidesTheVolumeInEveryMode) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shearedBox();
  auto r = rampRenderer(zone);
  ASSERT_TRUE(r);
  Scene s = test::fittedScene(zone->bounds(), 0.0, 1.0, 96, 72);
  s.slices = 300;
  s.resampledResolution = 48;
  Scene surfacesOnly = s, withBoundary = s;
  withBoundary.surfaces = {surface("boundary:0.6,0.3,0.2")};
  surfacesOnly.surfaces = withBoundary.surfaces;
  surfacesOnly.transfer.opacity = {{0.0, 0.0}, {1.0, 0.0}};
  for (RenderMode mode : kGpuModes) {
    s.mode = withBoundary.mode = surfacesOnly.mode = mode;
    const image::Image volume = renderOrDie(*r, s), hidden = renderOrDie(*r, withBoundary),
                       bare = renderOrDie(*r, surfacesOnly);
    int covered = 0, differs = 0, volumeDiffers = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        if (isBackground(bare, x, y, s.background)) continue;
        ++covered;
        differs += channelDifference(hidden, bare, x, y) > 2;
        volumeDiffers += channelDifference(volume, bare, x, y) > 2;
      }
    EXPECT_GT(covered, s.width * s.height / 6) << toString(mode);
    // Every sample in front of the boundary is outside the grid: nothing of the volume shows.
    // Resampled mode's grid ends where its mask's trilinear half level does, up to half a
    // resampled voxel outside the sheared faces, so rays grazing those faces pick up a fringe.
    EXPECT_LE(differs, mode == RenderMode::Resampled ? covered / 10 : covered / 200) << toString(mode);
    EXPECT_GT(volumeDiffers, covered / 2) << toString(mode) << ": the check must see the volume if it showed";
  }
}

// The daemon draws costly frames in bands of rows, other sessions' frames in between: a band
// must be exactly those rows of the whole frame, with every pass (surfaces, outlines, the
// gradient under the volume, slices' resolve) scissored to it.
TEST(SurfacesGLTest, ABandOfRowsIsExactlyThoseRowsOfTheWholeFrameInEveryMode) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shearedBox();
  auto r = rampRenderer(zone);
  ASSERT_TRUE(r);
  Scene s = test::fittedScene(zone->bounds(), 0.0, 1.0, 96, 72);
  s.slices = 300;
  s.resampledResolution = 48;
  s.surfaces = {surface("k=0:0.6,0.3,0.2")};
  s.outline = true;
  s.backgroundTop = glm::dvec4(0.1, 0.2, 0.5, 1.0);
  for (RenderMode mode : kGpuModes) {
    s.mode = mode;
    const image::Image whole = renderOrDie(*r, s);
    image::Image assembled = image::Image::blank(s.width, s.height);
    for (const RowBand band : {RowBand{0, 17}, RowBand{17, 30}, RowBand{47, 25}}) {
      auto part = r->render(s, {}, band);
      ASSERT_TRUE(part) << part.error().message;
      ASSERT_EQ(part->image.width, s.width);
      ASSERT_EQ(part->image.height, band.rows);
      for (int y = 0; y < band.rows; ++y) {
        std::memcpy(assembled.pixel(0, band.top + y), part->image.pixel(0, y), std::size_t(s.width) * 4);
      }
    }
    auto same = image::compareImages(assembled, whole);
    ASSERT_TRUE(same);
    EXPECT_EQ(same->maxError, 0) << toString(mode) << " RMSE " << same->rmse;
  }
  // A band is drawn alone: the frame drawn after it is whole again, and a band outside is refused.
  s.mode = RenderMode::Raycast;
  const image::Image before = renderOrDie(*r, s);
  ASSERT_TRUE(r->render(s, {}, RowBand{10, 5}));
  auto after = image::compareImages(renderOrDie(*r, s), before);
  ASSERT_TRUE(after);
  EXPECT_EQ(after->maxError, 0);
  // Only the band is marched: a sixth of the rows (across the volume's middle) takes under half.
  render::RendererOptions counting;
  counting.countSamples = true;
  auto counter = rampRenderer(zone, counting);
  ASSERT_TRUE(counter);
  auto all = counter->render(s), sixth = counter->render(s, {}, RowBand{30, 12});
  ASSERT_TRUE(all && sixth);
  EXPECT_GT(all->stats.samples, 0u);
  EXPECT_LT(sixth->stats.samples, all->stats.samples / 2) << sixth->stats.samples << " of " << all->stats.samples;
  auto outside = r->render(s, {}, RowBand{70, 5});
  ASSERT_FALSE(outside);
  EXPECT_NE(outside.error().message.find("render band: rows 70 + 5 are outside the frame's 72"), std::string::npos)
      << outside.error().message;
}

TEST(SurfacesGLTest, APlaneEndsTheRaysWhereItCutsTheVolume) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  // The grid's nodes i ≤ 12 are the part in front of the plane i = 12 for a camera on the low-x
  // side: that half alone, with its own warp and its last i plane drawn, is the reference.
  auto zone = shearedBox(0.1);
  grid::NodeRange front = grid::NodeRange::whole(zone->dims());
  front.hi[0] = 12;
  auto half = test::ownOrDie(grid::subZone(*zone, front, "front half"));
  auto field = [](const glm::dvec3& p) { return 0.5 + 0.5 * std::sin(0.4 * p.y) * std::cos(0.3 * p.z); };
  auto full = test::makeRenderer(), reference = test::makeRenderer();
  ASSERT_TRUE(full->setVolume(zone, test::buildWarpOrDie(*zone, 48)));
  ASSERT_TRUE(full->setScalars(test::nodeField(*zone, field), 0));
  ASSERT_TRUE(reference->setVolume(half, test::buildWarpOrDie(*half, 48)));
  ASSERT_TRUE(reference->setScalars(test::nodeField(*half, field), 0));
  Scene s = test::fittedScene(zone->bounds(), 0.0, 1.0, 96, 72, {-1.0, 0.35, 0.25});
  s.background = {0.1, 0.1, 0.15, 1.0};
  s.transfer.opacity = {{0.0, 0.0}, {1.0, 0.5}};
  s.surfaces = {surface("i=12:0.9,0.8,0.3")};
  // The distances of the whole box for both (the automatic ones follow each volume's box).
  const Scene resolved = resolveScene(s, zone->bounds());
  s.sampleDistance = resolved.sampleDistance;
  s.opacityUnitDistance = resolved.opacityUnitDistance;
  Scene ref = s;
  ref.surfaces = {surface("i=-1:0.9,0.8,0.3")};
  Scene bare = ref;
  bare.transfer.opacity = {{0.0, 0.0}, {1.0, 0.0}};
  Scene noPlane = s;
  noPlane.surfaces.clear();
  for (RenderMode mode : {RenderMode::Raycast, RenderMode::Slice}) {
    s.mode = ref.mode = bare.mode = noPlane.mode = mode;
    s.slices = ref.slices = bare.slices = noPlane.slices = 400;
    const image::Image cut = renderOrDie(*full, s), expected = renderOrDie(*reference, ref),
                       plane = renderOrDie(*reference, bare), whole = renderOrDie(*full, noPlane);
    double squared = 0.0, squaredWhole = 0.0;
    int covered = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        if (isBackground(plane, x, y, s.background)) continue;
        ++covered;
        squared += std::pow(channelDifference(cut, expected, x, y), 2);
        squaredWhole += std::pow(channelDifference(whole, expected, x, y), 2);
      }
    ASSERT_GT(covered, s.width * s.height / 12) << toString(mode);
    const double rmse = std::sqrt(squared / covered), rmseWhole = std::sqrt(squaredWhole / covered);
    std::printf("%s: plane pixels %d, RMSE vs the front half %.2f, the whole volume without the plane %.2f\n",
                toString(mode), covered, rmse, rmseWhole);
    // The two volumes differ only by their warps' errors and the samples next to the plane.
    EXPECT_LT(rmse, 3.0) << toString(mode);
    EXPECT_GT(rmseWhole, 4.0 * rmse + 5.0) << toString(mode) << ": the check must see the far half if it showed";
  }
}

TEST(SurfacesGLTest, APlaneColouredByTheScalarShowsTheNodeValuesLit) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  // A box (no shear) seen orthographically down -z: the plane k = -1 faces the camera, so the
  // headlight gives |n·v| = 1 and each pixel is min(grey(x) · (ambient + diffuse) + specular, 1).
  auto zone = shearedBox(0.0);
  const grid::Aabb box = zone->bounds();
  auto field = [&](const glm::dvec3& p) { return 0.6 * (p.x - box.lo.x) / (box.hi.x - box.lo.x); };
  Scene s = test::fittedScene(box, 0.0, 1.0, 96, 72, {0.0, 0.0, 1.0}, Projection::Orthographic);
  s.transfer.opacity = {{0.0, 0.0}, {1.0, 0.0}};
  s.surfaces = {surface("k=-1")};
  const Lighting& l = kHeadlight;
  auto check = [&](const image::Image& im, const char* what) {
    int checked = 0, wrong = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        if (isBackground(im, x, y, s.background)) continue;
        // The pixel centre's x in the world: the camera's image plane spans ±parallelScale·aspect.
        const double aspect = double(s.width) / s.height;
        const double wx = s.camera.focalPoint.x + ((x + 0.5) / s.width * 2.0 - 1.0) * s.camera.parallelScale * aspect;
        if (wx < box.lo.x + 0.6 || wx > box.hi.x - 0.6) continue;  // pixels on the plane's edge
        const double grey = field({wx, 0.0, 0.0});
        const double lit = std::min(grey * (l.ambient + l.diffuse) + l.specular, 1.0);
        ++checked;
        wrong += std::abs(int(im.pixel(x, y)[0]) - image::toUnorm8(lit)) > 2;
      }
    EXPECT_GT(checked, s.width * s.height / 4) << what;
    EXPECT_EQ(wrong, 0) << what;
  };
  {
    auto r = test::makeRenderer();
    ASSERT_TRUE(r->setVolume(zone, test::buildWarpOrDie(*zone, 24)));
    ASSERT_TRUE(r->setScalars(test::nodeField(*zone, field), 0));
    check(renderOrDie(*r, s), "one zone, float32");
    Scene u = s;
    u.scalarPrecision = ScalarFormat::Unorm16;
    check(renderOrDie(*r, u), "one zone, unorm16 (decoded in the vertex stage)");
  }
  // Two zones: each reads its own region of the scalar atlas.
  auto r = test::makeRenderer();
  std::vector<ZoneVolume> volumes;
  std::vector<std::vector<float>> values;
  for (const grid::NodeRange& range : grid::halveRange(grid::NodeRange::whole(zone->dims()), 0)) {
    auto piece = test::ownOrDie(grid::subZone(*zone, range, "piece"));
    values.push_back(test::nodeField(*piece, field));
    volumes.push_back({piece, test::buildWarpOrDie(*piece, 16), ZoneOrigin{0, range}});
  }
  ASSERT_TRUE(r->setVolumes(volumes));
  for (std::size_t z = 0; z < 2; ++z) ASSERT_TRUE(r->setScalars(z, values[z], 0));
  check(renderOrDie(*r, s), "two pieces of one zone");
}

TEST(SurfacesGLTest, TheMeshFollowsTheSceneNotTheTimeStep) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shearedBox();
  auto r = test::makeRenderer();
  ASSERT_TRUE(r->setVolume(zone, test::buildWarpOrDie(*zone, 24)));
  Scene s = test::fittedScene(zone->bounds(), 0.0, 1.0, 64, 48);
  s.surfaces = {surface("k=0")};
  s.outline = true;
  const image::Image* previous = nullptr;
  std::vector<image::Image> frames;
  for (std::uint64_t step = 0; step < 3; ++step) {
    ASSERT_TRUE(r->setScalars(
        test::nodeField(*zone, [&](const glm::dvec3& p) { return std::fmod(p.x / 10.0 + 0.3 * double(step), 1.0); }),
        step));
    frames.push_back(renderOrDie(*r, s));
  }
  EXPECT_EQ(r->counters().surfaceMeshes, 1u) << "a new step recolours the plane from the scalar texture";
  for (const image::Image& f : frames) {
    if (previous) {
      EXPECT_GT(image::compareImages(*previous, f)->maxError, 20) << "the plane's colours follow the step";
    }
    previous = &f;
  }
  s.surfaces.push_back(surface("i=3"));
  renderOrDie(*r, s);
  EXPECT_EQ(r->counters().surfaceMeshes, 2u);
  renderOrDie(*r, s);
  EXPECT_EQ(r->counters().surfaceMeshes, 2u);
}

TEST(SurfacesGLTest, SeamPiecesDrawTheirZonesOutlineAndNoCutFaces) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  grid::TaperedCylinderParams p;
  p.dims = {40, 12, 10};
  auto cylinder = test::ownOrDie(grid::makeTaperedCylinder(p));
  auto split0 = warp::splitAtSeams(*cylinder);
  ASSERT_TRUE(split0) << split0.error().message;
  ASSERT_GE(split0->pieces.size(), 2u);
  std::vector<ZoneVolume> pieces;
  for (const grid::NodeRange& range : split0->pieces) {
    auto piece = test::ownOrDie(grid::subZone(*cylinder, range, "piece"));
    pieces.push_back({piece, test::buildWarpOrDie(*piece, 16), ZoneOrigin{0, range}});
  }
  auto split = test::makeRenderer(), whole = test::makeRenderer();
  ASSERT_TRUE(split->setVolumes(pieces));
  for (std::size_t z = 0; z < pieces.size(); ++z)
    ASSERT_TRUE(split->setScalars(z, std::vector<float>(std::size_t(pieces[z].zone->dims().nodes()), 0.5f), 0));
  ASSERT_TRUE(whole->setVolume(cylinder, test::buildWarpOrDie(*cylinder, 24)));
  ASSERT_TRUE(whole->setScalars(std::vector<float>(std::size_t(cylinder->dims().nodes()), 0.5f), 0));
  Scene s = test::fittedScene(cylinder->bounds(), 0.0, 1.0, 96, 72, {0.3, 0.8, 0.6});
  s.transfer.opacity = {{0.0, 0.0}, {1.0, 0.0}};
  s.outline = true;
  for (const char* surfaceText : {"", "boundary"}) {
    s.surfaces.clear();
    if (*surfaceText) s.surfaces = {surface(surfaceText)};
    const image::Image a = renderOrDie(*split, s), b = renderOrDie(*whole, s);
    int lit = 0, differs = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        lit += !isBackground(b, x, y, s.background);
        differs += channelDifference(a, b, x, y) > 2;
      }
    EXPECT_GT(lit, 100) << surfaceText;
    EXPECT_EQ(differs, 0) << surfaceText << ": a piece drew a cut face or edge";
  }
  // Without the origins each piece is a zone of its own, and the cut's edges show.
  for (ZoneVolume& v : pieces) v.origin.reset();
  ASSERT_TRUE(split->setVolumes(pieces));
  for (std::size_t z = 0; z < pieces.size(); ++z)
    ASSERT_TRUE(split->setScalars(z, std::vector<float>(std::size_t(pieces[z].zone->dims().nodes()), 0.5f), 0));
  s.surfaces.clear();
  EXPECT_GT(image::compareImages(renderOrDie(*split, s), renderOrDie(*whole, s))->maxError, 100);
}

TEST(SurfacesGLTest, BadSurfacesAreRefusedNamingThem) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = shearedBox();
  auto r = test::makeRenderer();
  ASSERT_TRUE(r->setVolume(zone, test::buildWarpOrDie(*zone, 16)));
  ASSERT_TRUE(r->setScalars(std::vector<float>(std::size_t(zone->dims().nodes()), 0.5f), 0));
  Scene s = test::fittedScene(zone->bounds(), 0.0, 1.0, 32, 24);
  s.surfaces = {surface("k=0"), surface("j=17")};
  auto f = r->render(s);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("scene.surfaces[1] 'j=17': zone 0: the zone has nodes j = 0..16"), std::string::npos)
      << f.error().message;
  // A surface of a zone that is not shown is hidden with it.
  s.surfaces = {surface("k=0@3:1,0,0")};
  s.transfer.opacity = {{0.0, 0.0}, {1.0, 0.0}};
  f = r->render(s);
  ASSERT_TRUE(f) << f.error().message;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) ASSERT_TRUE(isBackground(f->image, x, y, s.background)) << x << "," << y;
  s.surfaces.assign(kMaxSurfaces + 1, surface("k=0"));
  f = r->render(s);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("at most 16"), std::string::npos) << f.error().message;
}

}  // namespace
}  // namespace warpvis::render
