// Stiff and extreme grids: folded cells, an O-grid seam, boundary-layer cells of aspect ratio
// 1e6, a polar axis. Each builds without NaN, reports what is wrong with the grid, and keeps the
// voxels that valid cells own correct.

#include <warpvis/grid/Synthetic.h>
#include <warpvis/warp/Warp.h>
#include <warpvis/warp/WarpError.h>
#include <warpvis/warp/WarpTexture.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>

namespace warpvis::warp {
namespace {

void expectFinite(const Warp& w) {
  for (const glm::vec3& s : w.str) ASSERT_TRUE(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z));
}

// Every interior voxel maps back onto its centre within `tol` (the Newton + float tolerance).
void expectInteriorMapsBack(const grid::Zone& zone, const Warp& w, double tol) {
  for (int z = 0; z < w.res.nz; ++z)
    for (int y = 0; y < w.res.ny; ++y)
      for (int x = 0; x < w.res.nx; ++x) {
        const std::size_t v = w.index(x, y, z);
        if (w.cls[v] != VoxelClass::Interior) continue;
        ASSERT_LT(glm::length(zone.map(glm::dvec3(w.str[v])) - w.centre(x, y, z)), tol) << x << "," << y << "," << z;
      }
}

TEST(WarpRobustnessTest, FoldedCellsAreReportedAndDoNotPoisonTheirNeighbours) {
  grid::ShearedBoxParams p;
  p.dims = {5, 5, 5};
  p.shearXY = 0.0;
  p.shearXZ = 0.0;
  auto box = grid::makeShearedBox(p);
  std::vector<glm::dvec3> c = box->coords();
  c[size_t(box->dims().index(2, 2, 2))].x = 3.5;  // folds the 4 cells with i = 2 around it
  auto folded = grid::Zone::create("folded", box->dims(), c);
  auto w = buildWarp(*folded, {Resolution{17, 17, 17}, Method::Trilinear, 2});
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(w->stats.invertedCells, 4);
  expectFinite(*w);
  expectInteriorMapsBack(*folded, *w, 1e-5);
}

TEST(WarpRobustnessTest, OGridSeamIsDetected) {
  grid::TaperedCylinderParams p;
  p.dims = {32, 16, 8};
  auto cylinder = grid::makeTaperedCylinder(p);
  ASSERT_TRUE(cylinder);
  auto w = buildWarp(*cylinder, {Resolution{48, 48, 16}, Method::Trilinear, 2});
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_GT(w->stats.seamCrossings, 0);
  expectFinite(*w);

  auto shell = grid::makeShellSector({grid::Dims{16, 12, 10}});
  auto ws = buildWarp(*shell, {Resolution{32, 32, 32}, Method::Trilinear, 2});
  ASSERT_TRUE(ws);
  EXPECT_EQ(ws->stats.seamCrossings, 0);
}

TEST(WarpRobustnessTest, BoundaryLayerCellsOfAspectRatioAMillion) {
  grid::WallBoundedParams p;
  p.dims = {20, 16, 24};
  p.firstSpacing = 1e-6;  // first cells ~1 wide and 1e-6 thick
  auto wall = grid::makeWallBounded(p);
  ASSERT_TRUE(wall) << wall.error().message;
  auto w = buildWarp(*wall, {Resolution{40, 24, 32}, Method::Trilinear, 2});
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(w->stats.newtonNotConverged, 0);
  EXPECT_EQ(w->stats.invertedCells, 0);
  expectFinite(*w);
  expectInteriorMapsBack(*wall, *w, 1e-5 * wall->bounds().diagonal());
  const WarpError e = measureError(*wall, *w, pack(*w, Storage::Float32), {50000, 2, 2});
  EXPECT_TRUE(std::isfinite(e.all.max));
  EXPECT_GT(e.all.samples, 25000);
}

// Boundary values extrapolated beside 1e-6-thick wall cells reach far outside the grid's index
// range; packed as they are they would set the 16-bit step for every voxel. Clamped to the
// interior range plus a margin, the interior voxels keep a step near (extent + 2 margin) / 65535
// and every voxel centre stays on its side of the range test.
TEST(WarpRobustnessTest, Unorm16KeepsItsHalfStepBoundOnAStiffGrid) {
  grid::WallBoundedParams p;
  p.dims = {20, 16, 24};
  p.firstSpacing = 1e-6;
  auto wall = grid::makeWallBounded(p);
  ASSERT_TRUE(wall) << wall.error().message;
  auto w = buildWarp(*wall, {Resolution{40, 24, 32}, Method::Trilinear, 2});
  ASSERT_TRUE(w) << w.error().message;
  const WarpTexture t = pack(*w, Storage::Unorm16);
  const glm::dvec3 gridMax(19.0, 15.0, 23.0);
  glm::dvec3 rawLo(1e300), rawHi(-1e300), worst(0.0);
  for (std::size_t v = 0; v < w->str.size(); ++v) {
    if (w->cls[v] == VoxelClass::Exterior) continue;
    const glm::dvec3 str(w->str[v]), decoded = t.decode(v);
    rawLo = glm::min(rawLo, str);
    rawHi = glm::max(rawHi, str);
    for (int a = 0; a < 3; ++a) {
      // The range test sees the same side at every stored voxel not within quantisation of its
      // thresholds.
      const double tolerance = 0.5 * double(t.scale[a]) / 65535.0 + 4e-6 * gridMax[a];
      if (std::abs(str[a]) > tolerance && std::abs(str[a] - gridMax[a]) > tolerance) {
        EXPECT_EQ(str[a] >= 0.0 && str[a] <= gridMax[a], decoded[a] >= 0.0 && decoded[a] <= gridMax[a])
            << "voxel " << v << " axis " << a << ": " << str[a] << " stored as " << decoded[a];
      }
      if (w->cls[v] == VoxelClass::Interior) worst[a] = std::max(worst[a], std::abs(decoded[a] - str[a]));
    }
  }
  for (int a = 0; a < 3; ++a) {
    const double extent = gridMax[a];
    const double step = double(t.scale[a]) / 65535.0;
    EXPECT_LE(double(t.scale[a]), extent * (1.0 + 2.0 * double(kBoundaryMargin)) + 2.0 * double(kMinMarginCells) + 1e-3)
        << "axis " << a << ": the packed range was not clamped";
    // Half a step, plus float rounding of bias + scale · texel.
    EXPECT_LE(worst[a], 0.5 * step + 4e-6 * extent) << "axis " << a;
    std::printf(
        "  axis %c: unclamped range %.4g cells (half step %.3g), clamped %.4g (half step %.3g), worst interior "
        "error %.3g cells\n",
        "str"[a], rawHi[a] - rawLo[a], 0.5 * (rawHi[a] - rawLo[a]) / 65535.0, double(t.scale[a]), 0.5 * step, worst[a]);
  }
  EXPECT_GT(rawHi.z - rawLo.z, 4.0 * double(t.scale.z)) << "the stiff grid should extrapolate far outside";
}

TEST(WarpRobustnessTest, PolarAxisWhereAFaceCollapsesToALine) {
  grid::ShellSectorParams p;
  p.dims = {16, 12, 8};
  p.thetaMin = 0.0;  // the j = 0 face collapses onto the z axis
  auto shell = grid::makeShellSector(p);
  ASSERT_TRUE(shell);
  auto w = buildWarp(*shell, {Resolution{32, 32, 32}, Method::Trilinear, 2});
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_GT(w->stats.degenerateCells, 0);
  EXPECT_EQ(w->stats.invertedCells, 0);
  expectFinite(*w);
  const WarpError e = measureError(*shell, *w, pack(*w, Storage::Unorm16), {50000, 2, 2});
  EXPECT_TRUE(std::isfinite(e.all.max));
  EXPECT_LT(e.all.mean, 1.0);  // % of the diagonal
}

TEST(WarpRobustnessTest, ProgressRisesToOne) {
  auto shell = grid::makeShellSector({grid::Dims{12, 10, 8}});
  std::vector<double> seen;
  const BuildParams params{Resolution{24, 24, 24}, Method::Trilinear, 2};
  ASSERT_TRUE(buildWarp(*shell, params, std::int64_t{1} << 30, [&](double f) { seen.push_back(f); }));
  ASSERT_FALSE(seen.empty());
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
}

TEST(WarpRobustnessTest, ACancelledBuildStopsAtItsNextTaskAndReturnsNoWarp) {
  auto shell = grid::makeShellSector({grid::Dims{12, 10, 8}});
  const BuildParams base{Resolution{48, 48, 48}, Method::Trilinear, 2};
  // Cancelled at its first progress report: the tasks after it skip their work.
  std::atomic<bool> cancel{false};
  BuildParams params = base;
  params.cancel = &cancel;
  double furthest = 0.0;
  auto w = buildWarp(*shell, params, std::int64_t{1} << 30, [&](double f) {
    furthest = std::max(furthest, f);
    cancel = true;
  });
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().code, ErrorCode::Cancelled);
  EXPECT_NE(w.error().message.find("cancelled"), std::string::npos) << w.error().message;
  // At most the tasks already running on the two threads finish: a few of 64 + 16.
  EXPECT_LT(furthest, 0.1);
  // Cancelled before it starts: nothing is done.
  int reports = 0;
  auto early = buildWarp(*shell, params, std::int64_t{1} << 30, [&](double) { ++reports; });
  ASSERT_FALSE(early);
  EXPECT_EQ(reports, 0);
  // A flag that stays clear changes nothing: the same warp as without one.
  cancel = false;
  auto kept = buildWarp(*shell, params);
  auto plain = buildWarp(*shell, base);
  ASSERT_TRUE(kept && plain);
  EXPECT_EQ(kept->str, plain->str);
}

}  // namespace
}  // namespace warpvis::warp

#include <warpvis/grid/Plot3d.h>

#include "SharedData.h"

namespace warpvis::warp {
namespace {

TEST(WarpRobustnessTest, IblankHolesAreLeftOut) {
  grid::ShearedBoxParams p;
  p.dims = {5, 5, 5};
  p.shearXY = 0.0;
  p.shearXZ = 0.0;
  auto box = grid::makeShearedBox(p);
  std::vector<std::int32_t> iblank(125, 1);
  iblank[size_t(box->dims().index(2, 2, 2))] = 0;  // a hole at the centre node: its 8 cells go
  auto holed = grid::Zone::create("holed", box->dims(), box->coords(), iblank);
  auto w = buildWarp(*holed, {Resolution{9, 9, 9}, Method::Trilinear, 2});
  ASSERT_TRUE(w);
  EXPECT_EQ(w->stats.blankedCells, 8);
  // The sample at the hole's centre (x = y = z = 2, lattice index 4) lies in no remaining cell.
  EXPECT_NE(w->cls[w->index(4, 4, 4)], VoxelClass::Interior);
  EXPECT_EQ(w->cls[w->index(0, 0, 0)], VoxelClass::Interior);
}

TEST(WarpRobustnessTest, RealBluntFinWarpIsCleanAndBeatsThePaper) {
  WARPVIS_SHARED_DATA(xyz, "blunt-fin/bluntfinxyz.bin");
  auto g = grid::plot3d::readGrid(xyz);
  ASSERT_TRUE(g);
  const grid::Zone& zone = g->zones[0];
  auto w = buildWarp(zone, {Resolution{64, 64, 64}, Method::Trilinear, 2});
  ASSERT_TRUE(w) << w.error().message;
  expectFinite(*w);
  EXPECT_EQ(w->stats.degenerateCells, 39);  // the collapsed edge `warpvis info` reports
  EXPECT_EQ(w->stats.invertedCells, 0);
  EXPECT_EQ(w->stats.seamCrossings, 0);
  const WarpError e = measureError(zone, *w, pack(*w, Storage::Unorm16), {200000, 1, 2});
  // The paper's Figure 4: Blunt Fin at 64^3, mean .02095 % of the diagonal.
  EXPECT_LT(e.all.mean, 0.02095);
}

}  // namespace
}  // namespace warpvis::warp
