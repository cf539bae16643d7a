// The CPU side of multi-zone volumes: zone pieces, seam splitting, the shared warp budget, the
// overlap rule's ranks, atlas packing, the zone lookup grid, the overlap test, zone lists, and
// the multi-zone exact reference.

#include <warpvis/grid/Synthetic.h>
#include <warpvis/grid/ZonePiece.h>
#include <warpvis/pipeline/ZoneSet.h>
#include <warpvis/render/ReferenceRenderer.h>
#include <warpvis/render/ZoneLayout.h>
#include <warpvis/warp/Seams.h>
#include <warpvis/warp/ZoneRule.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace warpvis {
namespace {

grid::Zone shell(grid::Dims dims = {24, 20, 10}) {
  grid::ShellSectorParams p;
  p.dims = dims;
  auto z = grid::makeShellSector(p);
  EXPECT_TRUE(z) << z.error().message;
  return std::move(*z);
}

TEST(ZonePieceTest, CutPiecesShareTheirCutNodesAndCoverTheZone) {
  const grid::Zone z = shell();
  const auto pieces = grid::cutRange(grid::NodeRange::whole(z.dims()), {3, 2, 1});
  ASSERT_EQ(pieces.size(), 6u);
  EXPECT_EQ(pieces[0].lo, (std::array<std::int64_t, 3>{0, 0, 0}));
  EXPECT_EQ(pieces[0].hi[0], pieces[1].lo[0]);  // abutting along i: the cut plane is shared
  EXPECT_EQ(pieces[5].hi, (std::array<std::int64_t, 3>{23, 19, 9}));
  std::int64_t cells = 0;
  for (const auto& r : pieces) cells += r.dims().cells();
  EXPECT_EQ(cells, z.dims().cells());

  auto sub = grid::subZone(z, pieces[4], "piece");
  ASSERT_TRUE(sub) << sub.error().message;
  EXPECT_EQ(sub->dims(), pieces[4].dims());
  EXPECT_EQ(sub->node(0, 0, 0), z.node(pieces[4].lo[0], pieces[4].lo[1], pieces[4].lo[2]));
  EXPECT_EQ(sub->node(sub->dims().ni - 1, 1, 2), z.node(pieces[4].hi[0], pieces[4].lo[1] + 1, 2));

  std::vector<float> values(std::size_t(z.dims().nodes()));
  std::iota(values.begin(), values.end(), 0.0f);
  const auto sliced = grid::slicePieceScalars(z.dims(), values, pieces[4]);
  ASSERT_EQ(sliced.size(), std::size_t(sub->dims().nodes()));
  EXPECT_EQ(sliced[0], float(z.dims().index(pieces[4].lo[0], pieces[4].lo[1], pieces[4].lo[2])));

  grid::NodeRange bad = pieces[0];
  bad.hi[2] = 10;  // beyond nk - 1
  auto refused = grid::subZone(z, bad, "bad");
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("axis k"), std::string::npos) << refused.error().message;
}

TEST(SeamsTest, AnOGridIsSplitIntoPiecesWithoutSeamsAndAShellIsLeftWhole) {
  grid::TaperedCylinderParams p;
  p.dims = {40, 16, 8};
  auto cylinder = grid::makeTaperedCylinder(p);
  ASSERT_TRUE(cylinder);
  auto split = warp::splitAtSeams(*cylinder, 32 * 32 * 32, 3, 2);
  ASSERT_TRUE(split) << split.error().message;
  EXPECT_GT(split->crossings, 0);
  ASSERT_GE(split->pieces.size(), 2u);
  for (const grid::NodeRange& r : split->pieces) {
    auto piece = grid::subZone(*cylinder, r, "piece");
    ASSERT_TRUE(piece);
    auto w =
        warp::buildWarp(*piece, {warp::resolutionForBudget(piece->bounds(), 48 * 48 * 48), warp::Method::Trilinear, 2});
    ASSERT_TRUE(w);
    EXPECT_EQ(w->stats.seamCrossings, 0) << "piece i " << r.lo[0] << ".." << r.hi[0];
    EXPECT_EQ(r.lo[1], 0);  // split around the cylinder (i), not outward or along it
    EXPECT_EQ(r.hi[1], 15);
  }
  auto whole = warp::splitAtSeams(shell(), 32 * 32 * 32, 3, 2);
  ASSERT_TRUE(whole);
  EXPECT_EQ(whole->pieces.size(), 1u);
  EXPECT_EQ(whole->crossings, 0);
}

TEST(SeamsTest, ASharedBudgetGivesEveryZoneTheSameVoxelSpacing) {
  const std::vector<grid::Aabb> boxes = {{{0, 0, 0}, {1, 1, 1}}, {{1, 0, 0}, {3, 1, 1}}, {{0, 0, 1}, {1, 1, 5}}};
  const auto res = warp::resolutionsForBudget(boxes, 7 * 32 * 32 * 32);
  ASSERT_EQ(res.size(), 3u);
  EXPECT_EQ(res[0].nx, 32);
  EXPECT_EQ(res[1].nx, 64);
  EXPECT_EQ(res[2].nz, 128);
  EXPECT_EQ(res[2].nx, 32);
}

TEST(ZoneRuleTest, FinerCellsRankLowerAndFringeCellsYield) {
  grid::ShearedBoxParams coarse;
  coarse.dims = {3, 3, 3};
  coarse.spacing = {1.0, 1.0, 1.0};
  grid::ShearedBoxParams fine = coarse;
  fine.spacing = {0.5, 0.5, 0.5};
  auto a = grid::makeShearedBox(coarse), b = grid::makeShearedBox(fine);
  ASSERT_TRUE(a && b);
  const auto ra = warp::cellRanks(*a, 10.0), rb = warp::cellRanks(*b, 10.0);
  ASSERT_EQ(ra.size(), 8u);
  EXPECT_NEAR(ra[0], 0.1, 1e-6);
  EXPECT_NEAR(rb[0], 0.05, 1e-6);
  std::vector<std::int32_t> iblank(27, 1);
  iblank[26] = -4;  // the last node interpolates from zone 4: its one cell is fringe
  auto c = grid::Zone::create("c", a->dims(), a->coords(), iblank);
  ASSERT_TRUE(c);
  EXPECT_TRUE(warp::hasFringe(*c));
  EXPECT_FALSE(warp::hasFringe(*a));
  const auto rc = warp::cellRanks(*c, 10.0);
  EXPECT_NEAR(rc[0], 0.1, 1e-6);
  EXPECT_NEAR(rc[7], 0.1 + double(warp::kFringeRank), 1e-6);
}

TEST(ZoneLayoutTest, AtlasBoxesDoNotOverlapAndStayInside) {
  std::vector<glm::ivec3> boxes;
  for (int n = 0; n < 125; ++n) boxes.push_back({10 + n % 7, 12 + n % 5, 8 + n % 3});
  boxes.push_back({90, 40, 30});
  auto plan = render::packAtlas(boxes, 2048);
  ASSERT_TRUE(plan) << plan.error().message;
  std::int64_t used = 0;
  for (std::size_t a = 0; a < boxes.size(); ++a) {
    const glm::ivec3 lo = plan->offsets[a], hi = lo + boxes[a];
    EXPECT_TRUE(lo.x >= 0 && lo.y >= 0 && lo.z >= 0);
    EXPECT_TRUE(hi.x <= plan->size.x && hi.y <= plan->size.y && hi.z <= plan->size.z);
    used += std::int64_t{boxes[a].x} * boxes[a].y * boxes[a].z;
    for (std::size_t b = 0; b < a; ++b) {
      const glm::ivec3 lo2 = plan->offsets[b], hi2 = lo2 + boxes[b];
      const bool apart =
          hi.x <= lo2.x || hi2.x <= lo.x || hi.y <= lo2.y || hi2.y <= lo.y || hi.z <= lo2.z || hi2.z <= lo.z;
      EXPECT_TRUE(apart) << "boxes " << a << " and " << b << " overlap";
    }
  }
  EXPECT_LT(double(plan->texels()), 3.0 * double(used)) << "the packing wastes most of the atlas";
  auto tooBig = render::packAtlas({{10, 10, 3000}}, 2048);
  ASSERT_FALSE(tooBig);
  EXPECT_EQ(tooBig.error().code, ErrorCode::LimitExceeded);
  auto tooMany = render::packAtlas(std::vector<glm::ivec3>(4000, glm::ivec3(64)), 256);
  ASSERT_FALSE(tooMany);
  EXPECT_NE(tooMany.error().message.find("over the side limit"), std::string::npos) << tooMany.error().message;
}

TEST(ZoneLayoutTest, TheLookupGridListsEveryZoneThatCanHoldAPointInAscendingOrder) {
  const glm::dvec3 size(4.0, 2.0, 2.0);
  const std::vector<render::ZoneRegion> regions = {
      {3, {{2.0f, 0.0f, 0.0f}, {4.0f, 2.0f, 2.0f}}},
      {1, {{0.0f, 0.0f, 0.0f}, {2.0f, 2.0f, 2.0f}}},
      {2, {{1.5f, 0.5f, 0.5f}, {2.5f, 1.0f, 1.0f}, {0.1f, 0.1f, 0.1f}, {0.2f, 0.2f, 0.2f}}}};
  const render::ZoneLookup l = render::buildZoneLookup(size, regions, 1024);
  EXPECT_EQ(l.cells, glm::ivec3(16, 8, 8));
  auto listAt = [&](glm::dvec3 p) {
    const glm::ivec3 c(glm::floor(p * l.cellsPerUnit));
    const glm::uvec2 r = l.ranges[std::size_t(c.x + l.cells.x * (c.y + l.cells.y * c.z))];
    return std::vector<std::uint32_t>(l.zones.begin() + r.x, l.zones.begin() + r.x + r.y);
  };
  EXPECT_EQ(listAt({0.5, 1.5, 1.5}), (std::vector<std::uint32_t>{1}));
  EXPECT_EQ(listAt({3.5, 1.5, 1.5}), (std::vector<std::uint32_t>{3}));
  EXPECT_EQ(listAt({2.3, 0.7, 0.7}), (std::vector<std::uint32_t>{2, 3}));
  EXPECT_EQ(listAt({0.15, 0.15, 0.15}), (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(l.maxPerCell, 3u);  // the cells around x = 2, y and z in [0.5, 1]: zones 1, 2, 3
}

TEST(ZoneLayoutTest, AbuttingZonesDoNotOverlapAndNestedOnesDo) {
  const grid::Zone z = shell({32, 24, 12});
  std::vector<warp::Warp> warps;
  for (const grid::NodeRange& r : grid::cutRange(grid::NodeRange::whole(z.dims()), {2, 2, 1})) {
    auto piece = grid::subZone(z, r, "piece");
    ASSERT_TRUE(piece);
    auto w =
        warp::buildWarp(*piece, {warp::resolutionForBudget(piece->bounds(), 40 * 40 * 40), warp::Method::Trilinear, 2});
    ASSERT_TRUE(w);
    warps.push_back(std::move(*w));
  }
  std::vector<const warp::Warp*> abutting;
  for (const warp::Warp& w : warps) abutting.push_back(&w);
  EXPECT_FALSE(render::zonesOverlap(abutting));

  auto whole = warp::buildWarp(z, {warp::Resolution{40, 40, 20}, warp::Method::Trilinear, 2});
  ASSERT_TRUE(whole);
  EXPECT_TRUE(render::zonesOverlap({&*whole, &warps[0]}));
}

TEST(ZoneSetTest, ZoneListsParseAndBadOnesNameTheItem) {
  auto l = pipeline::parseZoneList("5-7,0,2", 12);
  ASSERT_TRUE(l);
  EXPECT_EQ(*l, (std::vector<std::size_t>{0, 2, 5, 6, 7}));
  EXPECT_TRUE(pipeline::parseZoneList("all", 3)->empty());
  for (const char* bad : {"12", "x", "3-1", "1-", "-2", "1.5"}) {
    auto r = pipeline::parseZoneList(bad, 12);
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error().message.find(std::string("'") + bad + "'"), std::string::npos) << r.error().message;
  }
  const grid::Zone z = shell({8, 8, 4});
  pipeline::ZoneSetOptions o;
  o.zones = {1};
  auto missing = pipeline::prepareZoneSet({z}, o);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("zone 1 is outside 0..0"), std::string::npos) << missing.error().message;
}

TEST(ZoneSetTest, AFlatZoneIsLeftOutWithANoteAndTheOthersStay) {
  std::vector<glm::dvec3> coords;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) coords.emplace_back(i, j, 0.0);  // both k planes at z = 0
  auto flat = grid::Zone::create("patch", {3, 3, 2}, coords);
  ASSERT_TRUE(flat);
  const grid::Zone solid = shell({8, 8, 4});
  pipeline::ZoneSetOptions o;
  o.warpVoxels = 16 * 16 * 16;
  auto set = pipeline::prepareZoneSet({*flat, solid}, o);
  ASSERT_TRUE(set) << set.error().message;
  ASSERT_EQ(set->pieces.size(), 1u);
  EXPECT_EQ(set->pieces[0].datasetZone, 1u);
  ASSERT_EQ(set->notes.size(), 1u);
  EXPECT_NE(set->notes[0].find("zone 0 'patch' has a flat bounding box"), std::string::npos) << set->notes[0];
  auto none = pipeline::prepareZoneSet({*flat}, o);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("none of the zones has a volume"), std::string::npos) << none.error().message;
}

TEST(MultiZoneReferenceTest, ACutGridRendersTheSameAsTheWholeGrid) {
  const grid::Zone z = shell({20, 16, 8});
  const glm::dvec3 c = (z.bounds().lo + z.bounds().hi) * 0.5;
  std::vector<float> values;
  for (const glm::dvec3& p : z.coords()) values.push_back(float(std::sin(3.0 * (p.x - c.x)) + p.y - c.y));
  render::Scene s;
  s.width = 40;
  s.height = 30;
  s.camera = render::fitCamera(z.bounds(), {0.6, 0.5, 1.0}, {0.0, 1.0, 0.0}, 40.0 / 30.0,
                               render::Projection::Perspective, 30.0, 0.95);
  auto tf = render::preset("hue", -2.0, 2.0, 0.9);
  ASSERT_TRUE(tf);
  s.transfer = *tf;
  s.transfer.opacity = {{-2.0, 0.2}, {2.0, 0.9}};
  s = render::resolveScene(s, z.bounds());
  auto whole = render::renderReference(s, z, values, {2, nullptr});
  ASSERT_TRUE(whole) << whole.error().message;

  std::vector<grid::Zone> pieces;
  std::vector<std::vector<float>> pieceValues;
  for (const grid::NodeRange& r : grid::cutRange(grid::NodeRange::whole(z.dims()), {3, 2, 2})) {
    auto piece = grid::subZone(z, r, "piece");
    ASSERT_TRUE(piece);
    pieces.push_back(std::move(*piece));
    pieceValues.push_back(grid::slicePieceScalars(z.dims(), values, r));
  }
  std::vector<render::PointLocator> locators;
  std::vector<std::vector<float>> ranks;
  for (const grid::Zone& piece : pieces) {
    auto l = render::PointLocator::build(piece, 2);
    ASSERT_TRUE(l);
    locators.push_back(std::move(*l));
    ranks.push_back(warp::cellRanks(piece, z.bounds().diagonal()));
  }
  std::vector<render::ReferenceZone> zones;
  for (std::size_t n = 0; n < pieces.size(); ++n) zones.push_back({&locators[n], pieceValues[n], ranks[n], nullptr});
  auto cut = render::renderReference(s, std::span<const render::ReferenceZone>(zones), {2, nullptr});
  ASSERT_TRUE(cut) << cut.error().message;
  int differing = 0, largest = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x)
      for (int ch = 0; ch < 3; ++ch) {
        const int d = std::abs(int(whole->image.pixel(x, y)[ch]) - int(cut->image.pixel(x, y)[ch]));
        differing += d > 0;
        largest = std::max(largest, d);
      }
  // Only byte rounding where a shared face's value comes out of the other zone's interpolation.
  EXPECT_LE(largest, 1);
  EXPECT_LE(differing, s.width * s.height * 3 / 100);
  EXPECT_EQ(cut->stats.insideSamples, whole->stats.insideSamples);

  // Ranks of the wrong size are refused, naming the zone.
  zones[1].ranks = ranks[0].size() == ranks[1].size() ? std::span<const float>() : std::span<const float>(ranks[0]);
  auto bad = render::renderReference(s, std::span<const render::ReferenceZone>(zones), {2, nullptr});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("cell ranks"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace warpvis
