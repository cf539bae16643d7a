// Multi-zone volumes in one ray-casting pass (VolumeRenderer::setVolumes, MULTI_ZONE) against the
// multi-zone exact reference, with the image-error bound of VolumeAccuracyGLTest: RMSE ≤ 2P + 1,
// P the RMS of the reference's first-order colour bound from every zone's measured warp error
// (interfaces between zones count as boundaries: a sample next to one may change sides).
//
// Split invariance: cutting a grid into abutting zones changes no geometry and no value, so the
// exact references of the cut and the uncut grid agree to rounding, and the GPU images of both
// stay within their bounds of it.

#include <warpvis/grid/Synthetic.h>
#include <warpvis/grid/ZonePiece.h>
#include <warpvis/image/Compare.h>
#include <warpvis/pipeline/ZoneRender.h>
#include <warpvis/render/ReferenceRenderer.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/stream/Quantize.h>
#include <warpvis/warp/Seams.h>
#include <warpvis/warp/WarpError.h>
#include <warpvis/warp/WarpTexture.h>
#include <warpvis/warp/ZoneRule.h>

#include "GlTestContext.h"
#include "SharedData.h"
#include "VolumeTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <span>

namespace warpvis::render {
namespace {

constexpr int kWidth = test::kAccuracyWidth, kHeight = test::kAccuracyHeight;

using ZonePtr = std::shared_ptr<const grid::Zone>;
using WarpPtr = std::shared_ptr<const warp::Warp>;

struct Volume {
  std::vector<ZonePtr> zones;
  std::vector<WarpPtr> warps;
  std::vector<std::vector<float>> values;

  grid::Aabb box() const {
    grid::Aabb b = zones[0]->bounds();
    for (const ZonePtr& z : zones) b.lo = glm::min(b.lo, z->bounds().lo), b.hi = glm::max(b.hi, z->bounds().hi);
    return b;
  }
};

struct Rendered {
  image::Image gpu, reference;
  double predicted = 0.0;  // P, 8-bit units
  double rmse = 0.0;
  ShaderFeatures features;
  double allowed() const { return 2.0 * predicted + 1.0; }
};

// Warps from one shared budget, built by the pipeline (the zones as they are: no seam splits).
std::vector<WarpPtr> warpsFor(const std::vector<ZonePtr>& zones, std::int64_t voxels) {
  std::vector<grid::Zone> copies;
  for (const ZonePtr& z : zones) copies.push_back(*z);
  pipeline::ZoneSetOptions o;
  o.splitSeams = false;
  o.warpVoxels = voxels;
  auto set = pipeline::prepareZoneSet(copies, o);
  EXPECT_TRUE(set) << set.error().message;
  std::vector<WarpPtr> out;
  if (set)
    for (const pipeline::ZonePiece& p : set->pieces) out.push_back(p.warp);
  return out;
}

// A grid's zone cut into parts[0]×parts[1]×parts[2] abutting zones, with its values.
Volume cut(const ZonePtr& zone, const std::vector<float>& values, std::array<int, 3> parts, std::int64_t voxels) {
  Volume v;
  for (const grid::NodeRange& r : grid::cutRange(grid::NodeRange::whole(zone->dims()), parts)) {
    v.zones.push_back(test::ownOrDie(grid::subZone(*zone, r, zone->name() + " piece")));
    v.values.push_back(grid::slicePieceScalars(zone->dims(), values, r));
  }
  v.warps = warpsFor(v.zones, voxels);
  return v;
}

Scene sceneFor(const grid::Aabb& box, const std::vector<std::vector<float>>& values) {
  double lo = 1e300, hi = -1e300;
  for (const auto& vs : values)
    for (float v : vs)
      if (std::isfinite(v)) lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
  if (!(hi > lo)) hi = lo + 1.0;
  Scene s = test::fittedScene(box, lo, hi, kWidth, kHeight);
  auto tf = preset("hue", lo, hi, 0.9);
  EXPECT_TRUE(tf);
  s.transfer = *tf;
  s.transfer.opacity = {{lo, 0.15}, {hi, 0.9}};
  s.background = {0.1, 0.1, 0.1, 1.0};
  return resolveScene(s, box);
}

pipeline::ZoneSet setOf(const Volume& v) {
  pipeline::ZoneSet set;
  set.box = v.box();
  for (std::size_t z = 0; z < v.zones.size(); ++z) {
    set.pieces.push_back({z, grid::NodeRange::whole(v.zones[z]->dims()), true, v.zones[z], v.warps[z]});
  }
  return set;
}

// The exact reference of the zones (overlap rule, per-zone error fields for the bound).
Result<ReferenceImage> reference(const Volume& v, const Scene& s, bool withBound) {
  const pipeline::ZoneSet set = setOf(v);
  auto r = pipeline::ZoneReference::build(set, v.values, {withBound, warp::Storage::Unorm16, 100'000, 0});
  if (!r) return r.error();
  return r->render(s);
}

Result<Frame> gpu(const Volume& v, const Scene& s, ShaderFeatures* features = nullptr) {
  auto r = VolumeRenderer::create();
  if (!r) return r.error();
  if (auto ok = pipeline::loadZoneSet(**r, setOf(v), v.values, 0); !ok) return ok.error();
  auto f = (*r)->render(s);
  if (f && features) *features = (*r)->featuresFor(s);
  return f;
}

Rendered renderBoth(const Volume& v, const Scene& s) {
  Rendered out;
  auto ref = reference(v, s, true);
  if (!ref) {
    ADD_FAILURE() << ref.error().message;
    return out;
  }
  out.predicted = pipeline::predictedRmse(*ref);
  out.reference = std::move(ref->image);
  auto f = gpu(v, s, &out.features);
  if (!f) {
    ADD_FAILURE() << f.error().message;
    return out;
  }
  out.gpu = std::move(f->image);
  auto c = image::compareImages(out.gpu, out.reference);
  EXPECT_TRUE(c);
  out.rmse = c ? c->rmse : 1e9;
  return out;
}

void expectWithinBound(const std::string& what, const Rendered& r) {
  EXPECT_LE(r.rmse, r.allowed()) << what << ": RMSE " << r.rmse << " against a predicted RMSE of " << r.predicted;
  std::printf("  %-34s RMSE %.3f  predicted %.3f  allowed %.3f  (%s)\n", what.c_str(), r.rmse, r.predicted, r.allowed(),
              r.features.key().c_str());
}

double rmse(const image::Image& a, const image::Image& b) {
  auto c = image::compareImages(a, b);
  EXPECT_TRUE(c);
  return c ? c->rmse : 1e9;
}

std::vector<float> wave(const grid::Zone& zone, const grid::Aabb& box) {
  const glm::dvec3 c = (box.lo + box.hi) * 0.5, size = box.size();
  return test::nodeField(zone, [&](const glm::dvec3& p) {
    const glm::dvec3 q = (p - c) / size;
    return std::sin(6.0 * q.x) * std::cos(5.0 * q.y) + 2.0 * q.z;
  });
}

class SplitInvariance : public ::testing::TestWithParam<std::array<int, 3>> {};

TEST_P(SplitInvariance, ACutShellRendersLikeTheUncutShell) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  grid::ShellSectorParams p;
  p.dims = {40, 40, 20};
  auto whole = test::ownOrDie(grid::makeShellSector(p));
  const auto values = wave(*whole, whole->bounds());
  const std::int64_t voxels = 64 * 64 * 64;
  Volume uncut{{whole}, warpsFor({whole}, voxels), {values}};
  const Volume pieces = cut(whole, values, GetParam(), voxels);
  const std::size_t expected = std::size_t(GetParam()[0] * GetParam()[1] * GetParam()[2]);
  ASSERT_EQ(pieces.zones.size(), expected);
  const Scene s = sceneFor(whole->bounds(), {values});

  // The exact references agree: the same geometry and values, whichever zone holds a face.
  auto refUncut = reference(uncut, s, false);
  auto refCut = reference(pieces, s, false);
  ASSERT_TRUE(refUncut && refCut);
  const double refDiff = rmse(refUncut->image, refCut->image);
  EXPECT_LE(refDiff, 0.05) << "the cut grid's exact reference differs from the uncut one's";

  const Rendered a = renderBoth(uncut, s);
  const Rendered b = renderBoth(pieces, s);
  const std::string name = std::to_string(expected) + " zones";
  expectWithinBound("uncut shell", a);
  expectWithinBound("shell in " + name, b);
  EXPECT_TRUE(b.features.multiZone);
  EXPECT_FALSE(b.features.overlap) << "abutting zones need no overlap rule";
  // Against each other: within the sum of both bounds (each is that close to the reference).
  const double between = rmse(a.gpu, b.gpu);
  EXPECT_LE(between, a.allowed() + b.allowed());
  std::printf("  uncut vs %s: GPU RMSE %.3f, references %.4f\n", name.c_str(), between, refDiff);
}

INSTANTIATE_TEST_SUITE_P(Cuts, SplitInvariance,
                         ::testing::Values(std::array<int, 3>{2, 1, 1}, std::array<int, 3>{2, 2, 2},
                                           std::array<int, 3>{5, 5, 5}),
                         [](const ::testing::TestParamInfo<std::array<int, 3>>& i) {
                           return std::to_string(i.param[0]) + "x" + std::to_string(i.param[1]) + "x" +
                                  std::to_string(i.param[2]);
                         });

TEST(MultiZoneGLTest, AClosedOGridRendersLikeItsSeamFreePieces) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  grid::TaperedCylinderParams p;
  p.dims = {48, 24, 12};
  auto cylinder = test::ownOrDie(grid::makeTaperedCylinder(p));
  const auto values = wave(*cylinder, cylinder->bounds());
  const std::int64_t voxels = 64 * 64 * 64;

  pipeline::ZoneSetOptions options;
  options.warpVoxels = voxels;
  auto set = pipeline::prepareZoneSet({*cylinder}, options);
  ASSERT_TRUE(set) << set.error().message;
  ASSERT_GE(set->pieces.size(), 2u) << "the O-grid's seam was not split";
  EXPECT_GT(set->seamCrossings[0], 0);
  Volume pieces;
  for (const pipeline::ZonePiece& piece : set->pieces) {
    EXPECT_EQ(piece.warp->stats.seamCrossings, 0) << piece.zone->name();
    pieces.zones.push_back(piece.zone);
    pieces.warps.push_back(piece.warp);
    pieces.values.push_back(grid::slicePieceScalars(cylinder->dims(), values, piece.range));
  }
  Volume seamed{{cylinder}, warpsFor({cylinder}, voxels), {values}};
  EXPECT_GT(seamed.warps[0]->stats.seamCrossings, 0);

  const Scene s = sceneFor(cylinder->bounds(), {values});
  const Rendered split = renderBoth(pieces, s);
  expectWithinBound("tapered cylinder, split at its seam", split);
  // The seamed warp maps points near the seam to the far side of the grid: its image is worse.
  auto whole = gpu(seamed, s);
  ASSERT_TRUE(whole) << whole.error().message;
  const double seamedError = rmse(whole->image, split.reference);
  std::printf("  seamed warp RMSE %.3f, split %.3f\n", seamedError, split.rmse);
  EXPECT_GT(seamedError, split.rmse);
}

// Two overlapping boxes: a coarse one with value 0 and a finer one inside it with value 1.
struct Overlapping {
  Volume volume;
  ZonePtr coarse, fine;
};

Overlapping overlappingBoxes(bool fineIsFringe) {
  grid::ShearedBoxParams a;
  a.dims = {9, 5, 5};
  a.spacing = {0.25, 0.25, 0.25};
  a.shearXY = 0.0;
  a.shearXZ = 0.0;
  auto coarse = test::ownOrDie(grid::makeShearedBox(a));
  std::vector<glm::dvec3> coords;
  const grid::Dims d{21, 11, 11};
  std::vector<std::int32_t> iblank;
  for (std::int64_t k = 0; k < d.nk; ++k)
    for (std::int64_t j = 0; j < d.nj; ++j)
      for (std::int64_t i = 0; i < d.ni; ++i) {
        coords.emplace_back(0.5 + 1.0 * double(i) / 20.0, 0.1 + 0.8 * double(j) / 10.0, 0.1 + 0.8 * double(k) / 10.0);
        iblank.push_back(fineIsFringe ? -1 : 1);
      }
  auto fine = test::ownOrDie(grid::Zone::create("fine", d, coords, iblank));
  Overlapping o;
  o.coarse = coarse;
  o.fine = fine;
  o.volume.zones = {coarse, fine};
  o.volume.warps = warpsFor(o.volume.zones, 48 * 48 * 48);
  o.volume.values = {std::vector<float>(std::size_t(coarse->dims().nodes()), 0.0f),
                     std::vector<float>(std::size_t(fine->dims().nodes()), 1.0f)};
  return o;
}

// The fine zone's value (1) shows strongly, the coarse one's (0) faintly.
Scene overlapScene(const Overlapping& o) {
  Scene s = sceneFor(o.volume.box(), o.volume.values);
  s.transfer.opacity = {{0.0, 0.1}, {1.0, 0.9}};
  return resolveScene(s, o.volume.box());
}

TEST(MultiZoneGLTest, TheFinerZoneWinsWhereZonesOverlap) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  const Overlapping o = overlappingBoxes(false);
  const Scene s = overlapScene(o);
  const Rendered r = renderBoth(o.volume, s);
  expectWithinBound("overlapping boxes, finer wins", r);
  EXPECT_TRUE(r.features.overlap);
  // The coarse zone alone looks different: the rule changed the picture, on the GPU as well.
  Volume coarseOnly{{o.coarse}, {o.volume.warps[0]}, {o.volume.values[0]}};
  auto ref = reference(coarseOnly, s, false);
  ASSERT_TRUE(ref);
  EXPECT_GT(rmse(ref->image, r.reference), 10.0);
  EXPECT_GT(rmse(ref->image, r.gpu), 10.0);
}

TEST(MultiZoneGLTest, AFringeZoneYieldsToTheFieldZoneThatHoldsThePoint) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  const Overlapping o = overlappingBoxes(true);  // every node of the fine zone is fringe
  const Scene s = overlapScene(o);
  const Rendered r = renderBoth(o.volume, s);
  expectWithinBound("overlapping boxes, fringe yields", r);
  EXPECT_TRUE(r.features.overlap);
  // The coarse zone holds every point of the fine one as field points: it alone is the picture.
  Volume coarseOnly{{o.coarse}, {o.volume.warps[0]}, {o.volume.values[0]}};
  auto ref = reference(coarseOnly, s, false);
  ASSERT_TRUE(ref);
  EXPECT_EQ(rmse(ref->image, r.reference), 0.0);
  auto coarseGpu = gpu(coarseOnly, s);
  ASSERT_TRUE(coarseGpu);
  EXPECT_LE(rmse(coarseGpu->image, r.gpu), 0.5);
}

// A 24×24×12 shell cut in two along i with a 32³ warp budget, and its scene.
struct HalvedShell {
  Volume pieces;
  Scene scene;
};
HalvedShell halvedShell() {
  grid::ShellSectorParams p;
  p.dims = {24, 24, 12};
  auto whole = test::ownOrDie(grid::makeShellSector(p));
  const auto values = wave(*whole, whole->bounds());
  return {cut(whole, values, {2, 1, 1}, 32 * 32 * 32), sceneFor(whole->bounds(), {values})};
}

TEST(MultiZoneGLTest, HiddenZonesAreLeftOutAndShowingThemAgainUploadsNoWarp) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  const HalvedShell shell = halvedShell();
  const Volume& pieces = shell.pieces;
  Scene s = shell.scene;

  auto r = VolumeRenderer::create();
  ASSERT_TRUE(r);
  std::vector<ZoneVolume> zones;
  for (std::size_t z = 0; z < 2; ++z) zones.push_back({pieces.zones[z], pieces.warps[z]});
  ASSERT_TRUE((*r)->setVolumes(zones));
  ASSERT_TRUE((*r)->setScalars(0, pieces.values[0], 7));
  ASSERT_TRUE((*r)->setScalars(1, pieces.values[1], 7));
  auto both = (*r)->render(s);
  ASSERT_TRUE(both) << both.error().message;
  s.zones = {1};
  auto second = (*r)->render(s);
  ASSERT_TRUE(second) << second.error().message;
  s.zones = {0, 1};
  const auto warpsBefore = (*r)->counters().warpUploads;
  auto again = (*r)->render(s);
  ASSERT_TRUE(again);
  EXPECT_EQ((*r)->counters().warpUploads, warpsBefore);
  EXPECT_EQ(rmse(again->image, both->image), 0.0);

  // Zone 1 alone is the reference of zone 1 alone, not of both.
  Volume one{{pieces.zones[1]}, {pieces.warps[1]}, {pieces.values[1]}};
  Scene sOne = s;
  sOne.zones.clear();
  auto refOne = reference(one, sOne, false);
  ASSERT_TRUE(refOne);
  EXPECT_LT(rmse(second->image, refOne->image), 1.5);
  EXPECT_GT(rmse(second->image, both->image), 3.0);

  // Bad zone lists are refused, naming the problem.
  s.zones = {1, 0};
  auto unordered = (*r)->render(s);
  ASSERT_FALSE(unordered);
  EXPECT_NE(unordered.error().message.find("scene.zones"), std::string::npos) << unordered.error().message;
  s.zones = {2};
  auto missing = (*r)->render(s);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("scene.zones: 2"), std::string::npos) << missing.error().message;
  // Per-zone values of the wrong size name the zone.
  ASSERT_NE(pieces.values[0].size(), pieces.values[1].size());  // 12 and 13 nodes across the cut
  auto wrong = (*r)->setScalars(1, pieces.values[0], 8);
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find("zone 1"), std::string::npos) << wrong.error().message;
  // Resampled mode is one zone's.
  s.zones.clear();
  s.mode = RenderMode::Resampled;
  EXPECT_FALSE((*r)->render(s));
}

// 16-bit scalars share one range over the visible zones: a frame of the same zones and steps
// uploads nothing again; hiding a zone repacks the others with their own range.
TEST(MultiZoneGLTest, Unorm16ScalarsKeepTheirRangeUntilTheZonesOrStepsChange) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  const HalvedShell shell = halvedShell();
  const Volume& pieces = shell.pieces;
  Scene s = shell.scene;
  s.scalarPrecision = ScalarFormat::Unorm16;
  auto r = VolumeRenderer::create();
  ASSERT_TRUE(r);
  ASSERT_TRUE(pipeline::loadZoneSet(**r, setOf(pieces), pieces.values, 0));
  auto first = (*r)->render(s);
  ASSERT_TRUE(first) << first.error().message;
  const auto uploads = (*r)->counters().scalarUploads;
  EXPECT_EQ(uploads, 2u);
  auto again = (*r)->render(s);
  ASSERT_TRUE(again);
  EXPECT_EQ((*r)->counters().scalarUploads, uploads) << "an unchanged scene uploaded scalars again";
  EXPECT_EQ(rmse(again->image, first->image), 0.0);
  s.zones = {1};
  auto one = (*r)->render(s);
  ASSERT_TRUE(one);
  EXPECT_EQ((*r)->counters().scalarUploads, uploads + 1) << "zone 1 alone is packed with its own range";
  // Against the float frame of zone 1 alone: within the 16-bit quantisation (well under a byte).
  s.scalarPrecision = ScalarFormat::Float32;
  auto exact = (*r)->render(s);
  ASSERT_TRUE(exact);
  EXPECT_LT(rmse(one->image, exact->image), 0.5);
}

// NaN nodes in several zones at 16 and 8 bits: code 0 marks them and the samples whose footprint
// inside their own zone touches one are missing, as float32's NaN texels make them — the frame
// stays within the quantisation of the float frame, never drawing a NaN node as the low end.
// Prepared uploads (the daemon's and playback's path) and float values the renderer quantises
// give the same frame.
TEST(MultiZoneGLTest, MissingValuesInSeveralZonesStayTransparentAtEveryPrecision) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  HalvedShell shell = halvedShell();
  Volume& pieces = shell.pieces;
  for (std::vector<float>& v : pieces.values)
    for (std::size_t i = 0; i < v.size(); i += 53) v[i] = std::numeric_limits<float>::quiet_NaN();
  Scene s = shell.scene;
  auto r = VolumeRenderer::create();
  ASSERT_TRUE(r);
  ASSERT_TRUE(pipeline::loadZoneSet(**r, setOf(pieces), pieces.values, 0));
  auto exact = (*r)->render(s);
  ASSERT_TRUE(exact) << exact.error().message;
  // As low-end values instead of NaN: what a missing code that were not tested would draw.
  std::vector<std::vector<float>> lowEnd = pieces.values;
  float lo = std::numeric_limits<float>::max();
  for (const auto& v : lowEnd)
    for (float x : v)
      if (!std::isnan(x)) lo = std::min(lo, x);
  for (auto& v : lowEnd)
    for (float& x : v)
      if (std::isnan(x)) x = lo;
  auto rl = VolumeRenderer::create();
  ASSERT_TRUE(rl);
  ASSERT_TRUE(pipeline::loadZoneSet(**rl, setOf(pieces), lowEnd, 0));
  auto wrong = (*rl)->render(s);
  ASSERT_TRUE(wrong);
  const double wrongRmse = rmse(wrong->image, exact->image);
  ASSERT_GT(wrongRmse, 1.0) << "the NaN nodes must matter to the picture";
  for (ScalarFormat f : {ScalarFormat::Unorm16, ScalarFormat::Unorm8}) {
    Scene q = s;
    q.scalarPrecision = f;
    auto quantised = (*r)->render(q);
    ASSERT_TRUE(quantised) << toString(f) << ": " << quantised.error().message;
    EXPECT_NE(quantised->stats.variant.find("SCALAR_MISSING"), std::string::npos) << quantised->stats.variant;
    const double e = rmse(quantised->image, exact->image);
    std::printf("%s: RMSE %.3f against float32 (NaN as the low end: %.3f)\n", toString(f), e, wrongRmse);
    EXPECT_LT(e, f == ScalarFormat::Unorm16 ? 0.25 : 1.0) << toString(f) << " against float32";
    EXPECT_LT(e, wrongRmse / 4) << toString(f);
    // The same step prepared outside (one range over both zones), uploaded as it is.
    std::vector<float> all;
    for (const auto& v : pieces.values) all.insert(all.end(), v.begin(), v.end());
    auto prepared = stream::prepareStep(all, f, stream::finiteRange(all));
    ASSERT_TRUE(prepared);
    ASSERT_TRUE(prepared->nanCode);
    auto rp = VolumeRenderer::create();
    ASSERT_TRUE(rp);
    ASSERT_TRUE(pipeline::loadZoneSet(**rp, setOf(pieces), pieces.values, 0));
    std::size_t offset = 0;
    for (std::size_t z = 0; z < pieces.values.size(); ++z) {
      ScalarUpload u;
      u.format = f;
      const std::size_t bytes = pieces.values[z].size() * bytesPerValue(f);
      u.texels = std::span<const std::byte>(prepared->bytes).subspan(offset, bytes);
      offset += bytes;
      u.decodeScale = prepared->decodeScale();
      u.decodeBias = prepared->decodeBias();
      u.missingCode = true;
      u.step = 7;
      ASSERT_TRUE((*rp)->setScalars(z, u));
    }
    auto uploaded = (*rp)->render(s);
    ASSERT_TRUE(uploaded) << uploaded.error().message;
    EXPECT_EQ(rmse(uploaded->image, quantised->image), 0.0) << toString(f);
  }
}

TEST(MultiZoneGLTest, AWarpBuiltForAnotherZoneIsRefusedNamingTheZone) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  grid::ShellSectorParams p;
  p.dims = {16, 16, 8};
  auto whole = test::ownOrDie(grid::makeShellSector(p));
  const Volume pieces = cut(whole, wave(*whole, whole->bounds()), {2, 1, 1}, 16 * 16 * 16);
  auto r = VolumeRenderer::create();
  ASSERT_TRUE(r);
  auto bad = (*r)->setVolumes({{pieces.zones[0], pieces.warps[0]}, {pieces.zones[1], pieces.warps[0]}});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("zone 1"), std::string::npos) << bad.error().message;
}

TEST(MultiZoneGLTest, RenderersOnOneContextShareTheirCompiledVariants) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  grid::ShellSectorParams p;
  p.dims = {16, 16, 8};
  auto whole = test::ownOrDie(grid::makeShellSector(p));
  const auto values = wave(*whole, whole->bounds());
  const Volume a = cut(whole, values, {2, 1, 1}, 16 * 16 * 16);
  const Volume b = cut(whole, values, {1, 2, 1}, 16 * 16 * 16);
  RendererOptions o;
  o.programs = std::make_shared<ProgramCache>();
  const Scene s = sceneFor(whole->bounds(), {values});
  auto first = VolumeRenderer::create(o), second = VolumeRenderer::create(o);
  ASSERT_TRUE(first && second);
  ASSERT_TRUE(pipeline::loadZoneSet(**first, setOf(a), a.values, 0));
  ASSERT_TRUE(pipeline::loadZoneSet(**second, setOf(b), b.values, 0));
  auto f1 = (*first)->render(s);
  ASSERT_TRUE(f1) << f1.error().message;
  EXPECT_TRUE(f1->stats.compiled);
  auto f2 = (*second)->render(s);
  ASSERT_TRUE(f2) << f2.error().message;
  EXPECT_EQ(f1->stats.variant, f2->stats.variant);
  EXPECT_FALSE(f2->stats.compiled) << "the second renderer compiled the variant again";
  EXPECT_EQ(o.programs->compiles(), 1);
}

struct RealMultiZone {
  const char* name;
  const char* path;
  const char* q;
  const char* field;
  std::vector<const char*> pieces = {};  // more .vts pieces of the same dataset
};

class RealMultiZoneAccuracy : public ::testing::TestWithParam<RealMultiZone> {};

TEST_P(RealMultiZoneAccuracy, AllZonesStayWithinTheWarpErrorBound) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  const RealMultiZone& c = GetParam();
  WARPVIS_SHARED_DATA(path, c.path);
  dataset::OpenOptions options;
  if (*c.q) options.q = test::sharedDataRoot() / c.q;
  for (const char* piece : c.pieces) options.pieces.push_back(test::sharedDataRoot() / piece);
  auto ds = dataset::openDataset(path, options);
  ASSERT_TRUE(ds) << ds.error().message;
  auto field = (*ds)->fieldIndex(c.field);
  ASSERT_TRUE(field) << field.error().message;
  pipeline::ZoneSetOptions zo;
  zo.warpVoxels = 64 * 64 * 64;
  auto set = pipeline::prepareZoneSet((*ds)->zones(), zo);
  ASSERT_TRUE(set) << set.error().message;
  auto values = pipeline::readPieceScalars(**ds, *field, 0, *set);
  ASSERT_TRUE(values) << values.error().message;
  Volume v;
  for (const pipeline::ZonePiece& piece : set->pieces) {
    v.zones.push_back(piece.zone);
    v.warps.push_back(piece.warp);
  }
  v.values = std::move(*values);
  const Scene s = sceneFor(set->box, v.values);
  const Rendered r = renderBoth(v, s);
  expectWithinBound(std::string(c.name) + " (" + std::to_string((*ds)->zones().size()) + " zones, " +
                        std::to_string(set->pieces.size()) + " pieces)",
                    r);
}

INSTANTIATE_TEST_SUITE_P(
    Datasets, RealMultiZoneAccuracy,
    ::testing::Values(
        RealMultiZone{"constricting_channel", "constricting-channel-cgns/sqnz_s.hdf.cgns.gz", "", "Density"},
        RealMultiZone{"multielement_airfoil", "multielement-airfoil-cgns/multi_hdf5.cgns.gz", "", "Density"},
        RealMultiZone{"butterfly", "butterfly-5blocks-cgns/5blocks.cgns.gz", "", "x"},
        RealMultiZone{"lox_post", "lox-post/postxyz.bin", "lox-post/postq.bin", "momentum-y"},
        RealMultiZone{"combustor_pieces",
                      "combustor/vts-pieces/multicomb_0.vts",
                      "",
                      "Density",
                      {"combustor/vts-pieces/multicomb_1.vts", "combustor/vts-pieces/multicomb_2.vts"}},
        RealMultiZone{"vtk_multi_bin", "vtk-plot3d-format-tests/multi-bin.xyz", "vtk-plot3d-format-tests/multi-bin.q",
                      "density"}),
    [](const ::testing::TestParamInfo<RealMultiZone>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace warpvis::render
