#include <warpvis/grid/Synthetic.h>
#include <warpvis/warp/Warp.h>
#include <warpvis/warp/WarpError.h>
#include <warpvis/warp/WarpTexture.h>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace warpvis::warp {
namespace {

grid::ShearedBoxParams shearedBox() {
  grid::ShearedBoxParams p;
  p.dims = {9, 7, 6};
  p.origin = {1.0, -2.0, 0.5};
  p.spacing = {0.5, 0.4, 0.3};
  p.shearXY = 0.3;
  p.shearXZ = 0.1;
  return p;
}

// The exact inverse of the sheared box's affine map.
glm::dvec3 boxInverse(const grid::ShearedBoxParams& p, const glm::dvec3& x) {
  const double t = (x.y - p.origin.y) / p.spacing.y, r = (x.z - p.origin.z) / p.spacing.z;
  const double xs = x.x - p.shearXY * (x.y - p.origin.y) - p.shearXZ * (x.z - p.origin.z);
  return {(xs - p.origin.x) / p.spacing.x, t, r};
}

TEST(WarpBuilderTest, AffineGridInteriorAndBoundaryValuesAreTheExactInverse) {
  const auto p = shearedBox();
  auto zone = grid::makeShearedBox(p);
  ASSERT_TRUE(zone);
  for (Method m : {Method::Trilinear, Method::Tetra}) {
    auto warp = buildWarp(*zone, {Resolution{20, 16, 12}, m, 2});
    ASSERT_TRUE(warp) << warp.error().message;
    EXPECT_GT(warp->stats.interior, 0);
    EXPECT_GT(warp->stats.boundary, 0);
    for (int z = 0; z < 12; ++z)
      for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 20; ++x) {
          const std::size_t v = warp->index(x, y, z);
          if (warp->cls[v] == VoxelClass::Exterior) continue;
          // An affine map's inverse is affine, so the boundary's linear extrapolation is exact
          // too. Tolerance: float32 storage, 2^-24 relative to the value (extrapolated values
          // can be large).
          const glm::dvec3 exact = boxInverse(p, warp->centre(x, y, z));
          ASSERT_LT(glm::length(glm::dvec3(warp->str[v]) - exact), 2e-7 * (1.0 + glm::length(exact)))
              << toString(m) << " voxel " << x << "," << y << "," << z << " class " << int(warp->cls[v]);
        }
  }
}

TEST(WarpBuilderTest, AffineGridErrorIsAtRoundingLevelForBothMethods) {
  auto zone = grid::makeShearedBox(shearedBox());
  for (Method m : {Method::Trilinear, Method::Tetra}) {
    auto warp = buildWarp(*zone, {Resolution{24, 20, 16}, m, 2});
    ASSERT_TRUE(warp);
    const WarpError e = measureError(*zone, *warp, pack(*warp, Storage::Float32), {100000, 3, 2});
    EXPECT_GT(e.all.samples, 50000);
    EXPECT_LT(e.all.max, 1e-4) << toString(m);  // % of the diagonal: float32 rounding only
  }
}

TEST(WarpBuilderTest, BoxAlignedGridIsInteriorEverywhere) {
  grid::ShearedBoxParams p;
  p.dims = {5, 5, 5};
  p.shearXY = 0.0;
  p.shearXZ = 0.0;
  auto zone = grid::makeShearedBox(p);
  auto warp = buildWarp(*zone, {Resolution{8, 8, 8}, Method::Trilinear, 1});
  ASSERT_TRUE(warp);
  EXPECT_EQ(warp->stats.interior, 512);
  EXPECT_EQ(warp->stats.boundary, 0);
  EXPECT_EQ(warp->stats.exterior, 0);
}

TEST(WarpBuilderTest, CurvedGridTrilinearIsExactAtCentresAndBeatsTetra) {
  grid::ShellSectorParams p;
  p.dims = {24, 20, 12};
  p.radialRatio = 1.1;
  auto zone = grid::makeShellSector(p);
  ASSERT_TRUE(zone);
  auto tri = buildWarp(*zone, {Resolution{40, 40, 32}, Method::Trilinear, 2});
  auto tet = buildWarp(*zone, {Resolution{40, 40, 32}, Method::Tetra, 2});
  ASSERT_TRUE(tri && tet);
  EXPECT_EQ(tri->stats.newtonNotConverged, 0);
  // At interior voxel centres the trilinear warp maps back onto the centre: Newton's tolerance
  // plus float32 storage (values < 24, so 24 · 2^-24 index units ≈ 1.5e-6 of a cell).
  double cell = 0;
  for (std::size_t n = 1; n < zone->coords().size(); ++n)
    cell = std::max(cell, glm::length(zone->coords()[n] - zone->coords()[n - 1]));
  for (int z = 0; z < 32; ++z)
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x) {
        const std::size_t v = tri->index(x, y, z);
        if (tri->cls[v] != VoxelClass::Interior) continue;
        ASSERT_LT(glm::length(zone->map(glm::dvec3(tri->str[v])) - tri->centre(x, y, z)), 4e-6 * cell);
      }
  const ErrorParams ep{200000, 11, 2};
  const WarpError etri = measureError(*zone, *tri, pack(*tri, Storage::Float32), ep);
  const WarpError etet = measureError(*zone, *tet, pack(*tet, Storage::Float32), ep);
  EXPECT_GT(etri.all.samples, 80000);  // the sector fills about half its box
  EXPECT_LT(etri.interior.mean, etet.interior.mean);
  EXPECT_GT(etet.interior.mean / etri.interior.mean, 1.2) << etet.interior.mean << " vs " << etri.interior.mean;
}

TEST(WarpBuilderTest, ErrorIsReproducibleForASeedOnAnyThreadCount) {
  auto zone = grid::makeShellSector({grid::Dims{16, 12, 10}});
  auto warp = buildWarp(*zone, {Resolution{24, 24, 20}, Method::Trilinear, 2});
  ASSERT_TRUE(warp);
  const WarpTexture t = pack(*warp, Storage::Unorm16);
  const WarpError a = measureError(*zone, *warp, t, {150000, 42, 1});
  const WarpError b = measureError(*zone, *warp, t, {150000, 42, 2});
  const WarpError c = measureError(*zone, *warp, t, {150000, 43, 2});
  EXPECT_EQ(a.all.samples, b.all.samples);
  EXPECT_EQ(a.all.mean, b.all.mean);
  EXPECT_EQ(a.all.p99, b.all.p99);
  EXPECT_EQ(a.all.max, b.all.max);
  EXPECT_NE(a.all.mean, c.all.mean);
  // And the build itself does not depend on the thread count.
  auto warp1 = buildWarp(*zone, {Resolution{24, 24, 20}, Method::Trilinear, 1});
  ASSERT_TRUE(warp1);
  EXPECT_EQ(warp1->str, warp->str);
  EXPECT_EQ(warp1->cls, warp->cls);
}

TEST(WarpBuilderTest, Unorm16QuantisationIsHalfAStepAndAddsTheExpectedError) {
  auto zone = grid::makeShellSector({grid::Dims{16, 12, 10}});
  auto warp = buildWarp(*zone, {Resolution{24, 24, 20}, Method::Trilinear, 2});
  ASSERT_TRUE(warp);
  const WarpTexture t16 = pack(*warp, Storage::Unorm16);
  const WarpTexture t32 = pack(*warp, Storage::Float32);
  // Each decoded value is within half a quantisation step of the stored float (plus the float
  // arithmetic of bias + scale · c/65535).
  for (std::size_t v = 0; v < warp->str.size(); ++v) {
    if (warp->cls[v] == VoxelClass::Exterior) continue;
    const glm::dvec3 got = t16.decode(v);
    for (int a = 0; a < 3; ++a) {
      const double step = static_cast<double>(t16.scale[a]) / 65535.0;
      ASSERT_LE(std::abs(got[a] - static_cast<double>(warp->str[v][a])), 0.5 * step * 1.01 + 1e-6)
          << v << " axis " << a;
    }
    EXPECT_EQ(t16.stencil(v), warp->cls[v] == VoxelClass::Interior ? 1.0 : 0.0);
  }
  const WarpError e16 = measureError(*zone, *warp, t16, {100000, 5, 2});
  const WarpError e32 = measureError(*zone, *warp, t32, {100000, 5, 2});
  EXPECT_GT(e16.all.mean, e32.all.mean);
  // The quantisation adds at most half a step per axis, mapped through the grid (cells here are
  // under 1 unit, the diagonal ~9): far below the warp's own interpolation error.
  EXPECT_LT(e16.all.mean - e32.all.mean, 0.05 * e32.all.mean + 1e-3);
}

TEST(WarpBuilderTest, BoundaryExtrapolationReachesTheCurvedBoundary) {
  // Along a boundary voxel's pairing line, the linear warp between the pair's two values
  // reaches the grid's boundary (a grid coordinate at 0 or n-1) exactly where the line crosses
  // the true boundary. The builder's pair is one of the voxel's interior 26-neighbours; the
  // property must hold for one of them.
  grid::ShellSectorParams p;
  p.dims = {16, 12, 10};
  auto zone = grid::makeShellSector(p);
  auto warp = buildWarp(*zone, {Resolution{32, 32, 28}, Method::Trilinear, 2});
  ASSERT_TRUE(warp);
  const double hi[3] = {15.0, 11.0, 9.0};
  const double tol = 1e-4 * glm::length(warp->voxelSize());
  int checked = 0, failed = 0;
  for (int z = 1; z < 27; ++z)
    for (int y = 1; y < 31; ++y)
      for (int x = 1; x < 31; ++x) {
        const std::size_t v = warp->index(x, y, z);
        if (warp->cls[v] != VoxelClass::Boundary) continue;
        double best = std::numeric_limits<double>::infinity();
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const std::size_t n = warp->index(x + dx, y + dy, z + dz);
              if (warp->cls[n] != VoxelClass::Interior) continue;
              const glm::dvec3 gin(warp->str[n]), gb(warp->str[v]);
              double tau = 1.0;  // where the linear warp leaves the grid's index box
              for (int a = 0; a < 3; ++a) {
                if (gb[a] > hi[a]) tau = std::min(tau, (hi[a] - gin[a]) / (gb[a] - gin[a]));
                if (gb[a] < 0.0) tau = std::min(tau, (0.0 - gin[a]) / (gb[a] - gin[a]));
              }
              const glm::dvec3 cross = glm::mix(warp->centre(x + dx, y + dy, z + dz), warp->centre(x, y, z), tau);
              best = std::min(best, glm::length(zone->map(glm::mix(gin, gb, tau)) - cross));
            }
        ++checked;
        if (best > tol) ++failed;
      }
  EXPECT_GT(checked, 100);
  // Pairs whose crossing hugs the interior centre are extrapolated from the warp's derivative
  // instead (counted in extrapolationsClamped); only those may miss.
  EXPECT_LE(failed, warp->stats.extrapolationsClamped) << failed << " of " << checked;
}

TEST(WarpBuilderTest, ExtremeScalesGiveTheSameRelativeError) {
  // The same sheared box moved 1e8 from the origin, and shrunk to 1e-9: the classification is
  // identical and no value is NaN (tolerances are relative to each cell).
  auto base = shearedBox();
  auto far = base;
  far.origin += glm::dvec3(1e8);
  auto tiny = base;
  tiny.origin *= 1e-9;
  tiny.spacing *= 1e-9;
  auto z0 = grid::makeShearedBox(base), z1 = grid::makeShearedBox(far), z2 = grid::makeShearedBox(tiny);
  const BuildParams bp{Resolution{16, 16, 12}, Method::Trilinear, 2};
  auto w0 = buildWarp(*z0, bp), w1 = buildWarp(*z1, bp), w2 = buildWarp(*z2, bp);
  ASSERT_TRUE(w0 && w1 && w2);
  EXPECT_EQ(w0->cls, w2->cls);
  EXPECT_EQ(w0->stats.interior, w1->stats.interior);
  for (const Warp* w : {&*w0, &*w1, &*w2})
    for (const glm::vec3& s : w->str) ASSERT_TRUE(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z));
  const WarpError e2 = measureError(*z2, *w2, pack(*w2, Storage::Float32), {20000, 1, 2});
  EXPECT_LT(e2.all.max, 1e-4);
}

TEST(WarpBuilderTest, SingleCellGridAndTinyResolution) {
  auto zone = grid::makeShellSector({grid::Dims{2, 2, 2}});
  ASSERT_TRUE(zone);
  auto warp = buildWarp(*zone, {Resolution{2, 2, 2}, Method::Trilinear, 1});
  ASSERT_TRUE(warp) << warp.error().message;
  EXPECT_EQ(warp->stats.interior + warp->stats.boundary + warp->stats.exterior, 8);
}

TEST(WarpBuilderTest, RefusesBadResolutionsAndMemory) {
  auto zone = grid::makeShearedBox({});
  EXPECT_FALSE(buildWarp(*zone, {Resolution{1, 8, 8}, Method::Trilinear, 1}));
  auto big = buildWarp(*zone, {Resolution{4096, 4096, 4096}, Method::Trilinear, 1}, std::int64_t{1} << 30);
  ASSERT_FALSE(big);
  EXPECT_EQ(big.error().code, ErrorCode::LimitExceeded);
}

TEST(ResolutionTest, ParsesAndFollowsTheAspect) {
  EXPECT_EQ(Resolution::parse("128x128x256")->nz, 256);
  EXPECT_EQ(Resolution::parse("64")->ny, 64);
  EXPECT_FALSE(Resolution::parse("64x64"));
  EXPECT_FALSE(Resolution::parse("1x64x64"));
  const Resolution r = resolutionForBudget({glm::dvec3(0.0), glm::dvec3(4.0, 2.0, 1.0)}, 8 * 4 * 2 * 1000);
  EXPECT_EQ(r.toString(), "80x40x20");
}

}  // namespace
}  // namespace warpvis::warp
