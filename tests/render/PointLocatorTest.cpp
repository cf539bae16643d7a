#include <warpvis/grid/CellQuality.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/render/PointLocator.h>
#include <warpvis/warp/CellInverse.h>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/vector_relational.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace warpvis::render {
namespace {

// A Newton iteration of its own (each step component limited to ±0.5, from the centre and the
// 8 corners), polished by warp::invertTrilinear whose convergence test is the definition of
// "inside a cell" that the locator must reproduce.
bool insideCell(const warp::CellCorners& c, const glm::dvec3& p, glm::dvec3& uvw) {
  for (int start = 0; start < 9; ++start) {
    glm::dvec3 x = start == 0 ? glm::dvec3(0.5) : glm::dvec3((start - 1) & 1, ((start - 1) >> 1) & 1, (start - 1) >> 2);
    for (int it = 0; it < 60; ++it) {
      const glm::dmat3 J = warp::jacobianAt(c, x);
      if (!(std::abs(glm::determinant(J)) > 1e-14 * c.size * c.size * c.size)) break;
      const glm::dvec3 step = glm::clamp(glm::inverse(J) * (p - c.origin - warp::trilinearRelative(c, x)),
                                         glm::dvec3(-0.5), glm::dvec3(0.5));
      x += step;
    }
    const warp::Inverse inv = warp::invertTrilinear(c, p, x);
    if (inv.converged && warp::inUnitCube(inv.uvw)) {
      uvw = glm::clamp(inv.uvw, glm::dvec3(0.0), glm::dvec3(1.0));
      return true;
    }
  }
  return false;
}

// Every usable cell in index order (those whose generously padded corner box holds p), the
// lowest index that holds p.
PointLocator::Hit bruteForce(const PointLocator& loc, const glm::dvec3& p) {
  const grid::Zone& zone = loc.zone();
  const grid::Dims& d = zone.dims();
  PointLocator::Hit hit;
  for (std::int64_t k = 0; k + 1 < d.nk; ++k)
    for (std::int64_t j = 0; j + 1 < d.nj; ++j)
      for (std::int64_t i = 0; i + 1 < d.ni; ++i) {
        if (!loc.usable(i, j, k)) continue;
        const warp::CellCorners c = warp::cellCorners(zone, i, j, k);
        glm::dvec3 lo = c.rel[0], hi = c.rel[0];
        for (const glm::dvec3& r : c.rel) {
          lo = glm::min(lo, r);
          hi = glm::max(hi, r);
        }
        const glm::dvec3 q = p - c.origin;
        const double pad = 1e-6 * c.size;
        if (glm::any(glm::lessThan(q, lo - pad)) || glm::any(glm::greaterThan(q, hi + pad))) continue;
        if (insideCell(c, p, hit.uvw)) {
          hit.inside = true;
          hit.i = i;
          hit.j = j;
          hit.k = k;
          hit.str = glm::dvec3(double(i), double(j), double(k)) + hit.uvw;
          return hit;
        }
      }
  return hit;
}

bool onCellFace(const glm::dvec3& uvw) {
  for (int a = 0; a < 3; ++a)
    if (uvw[a] < 1e-7 || uvw[a] > 1.0 - 1e-7) return true;
  return false;
}

// Random points in the box widened by 5 % (so some are outside it), located without and with a
// hint (consecutive points along random segments, as ray samples come), against brute force.
void checkAgainstBruteForce(const grid::Zone& zone, int points, std::uint32_t seed, int& insideCount) {
  auto built = PointLocator::build(zone, 2);
  ASSERT_TRUE(built) << built.error().message;
  const PointLocator& loc = *built;
  const grid::Aabb box = zone.bounds();
  const glm::dvec3 lo = box.lo - 0.05 * box.size(), size = 1.1 * box.size();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  insideCount = 0;
  PointLocator::Hint hint;
  glm::dvec3 p = lo + glm::dvec3(u(rng), u(rng), u(rng)) * size;
  glm::dvec3 step(0.0);
  for (int n = 0; n < points; ++n) {
    if (n % 40 == 0) {  // a new segment: a random start and a short random step
      p = lo + glm::dvec3(u(rng), u(rng), u(rng)) * size;
      step = (glm::dvec3(u(rng), u(rng), u(rng)) - 0.5) * size * 0.01;
      hint = {};
    }
    p += step;
    const PointLocator::Hit expected = bruteForce(loc, p);
    const PointLocator::Hit cold = loc.locate(p);
    const PointLocator::Hit warm = loc.locate(p, hint);
    ASSERT_EQ(cold.inside, expected.inside) << "point " << n;
    ASSERT_EQ(warm.inside, expected.inside) << "point " << n;
    EXPECT_FALSE(cold.walked);
    if (!expected.inside) {
      EXPECT_FALSE(hint.valid());
      continue;
    }
    ++insideCount;
    for (const PointLocator::Hit& h : {cold, warm}) {
      EXPECT_TRUE(loc.usable(h.i, h.j, h.k));
      // Within the cell, and the trilinear map takes the grid coordinates back to p.
      const warp::CellCorners c = warp::cellCorners(zone, h.i, h.j, h.k);
      EXPECT_LT(glm::length(c.origin + warp::trilinearRelative(c, h.uvw) - p), 1e-8 * c.size) << "point " << n;
      EXPECT_EQ(h.str, glm::dvec3(double(h.i), double(h.j), double(h.k)) + h.uvw);
      // The same cell as brute force unless p lies on a face shared by two cells.
      if (!onCellFace(expected.uvw)) {
        EXPECT_EQ(h.i, expected.i) << "point " << n;
        EXPECT_EQ(h.j, expected.j) << "point " << n;
        EXPECT_EQ(h.k, expected.k) << "point " << n;
        EXPECT_LT(glm::length(h.uvw - expected.uvw), 1e-8) << "point " << n;
      }
    }
    // The cold query is brute force's own rule (lowest usable cell index first): identical.
    EXPECT_EQ(cold.i, expected.i);
    EXPECT_EQ(cold.j, expected.j);
    EXPECT_EQ(cold.k, expected.k);
    EXPECT_EQ(hint.i, warm.i);
  }
}

// Points at known grid coordinates of random cells: the locator returns them.
void checkKnownCoordinates(const grid::Zone& zone, int points, std::uint32_t seed, std::int64_t maxK) {
  auto loc = PointLocator::build(zone);
  ASSERT_TRUE(loc);
  const grid::Dims& d = zone.dims();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.02, 0.98);
  for (int n = 0; n < points; ++n) {
    const auto i = static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(d.ni - 1));
    const auto j = static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(d.nj - 1));
    const auto k = static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(std::min(maxK, d.nk - 1)));
    const glm::dvec3 uvw(u(rng), u(rng), u(rng));
    const warp::CellCorners c = warp::cellCorners(zone, i, j, k);
    const glm::dvec3 p = c.origin + warp::trilinearRelative(c, uvw);
    const PointLocator::Hit h = loc->locate(p);
    ASSERT_TRUE(h.inside) << n;
    EXPECT_EQ(h.i, i);
    EXPECT_EQ(h.j, j);
    EXPECT_EQ(h.k, k);
    EXPECT_LT(glm::length(h.uvw - uvw), 1e-8) << n;
  }
}

TEST(PointLocatorTest, ShellSectorMatchesBruteForce) {
  grid::ShellSectorParams p;
  p.dims = {24, 16, 12};
  auto zone = grid::makeShellSector(p);
  ASSERT_TRUE(zone);
  int inside = 0;
  checkAgainstBruteForce(*zone, 2000, 11, inside);
  EXPECT_GT(inside, 200);   // the test exercises both answers
  EXPECT_LT(inside, 1800);  // the hollow core and the missing quarter are outside
  checkKnownCoordinates(*zone, 500, 12, 1 << 20);
}

TEST(PointLocatorTest, TaperedCylinderAcrossTheSeam) {
  grid::TaperedCylinderParams p;
  p.dims = {24, 12, 8};
  auto zone = grid::makeTaperedCylinder(p);
  ASSERT_TRUE(zone);
  int inside = 0;
  checkAgainstBruteForce(*zone, 2000, 21, inside);
  EXPECT_GT(inside, 200);
  checkKnownCoordinates(*zone, 500, 22, 1 << 20);

  // A line crossing the O-grid seam (angle 0, the +x half-plane at y = 0): the one-ring walk
  // cannot step across it (the neighbour is at the other end of i), the bucket grid finds the
  // other side.
  auto loc = PointLocator::build(*zone);
  ASSERT_TRUE(loc);
  PointLocator::Hint hint;
  int walked = 0;
  for (int n = 0; n <= 200; ++n) {
    const glm::dvec3 q(3.0, -0.5 + n * 0.005, 4.0);
    const PointLocator::Hit h = loc->locate(q, hint);
    ASSERT_TRUE(h.inside) << n;
    walked += h.walked;
    const glm::dvec3 back = zone->map(h.str);
    EXPECT_LT(glm::length(back - q), 1e-9) << n;
    if (q.y < -1e-6) {
      EXPECT_EQ(h.i, p.dims.ni - 2) << n;
    } else if (q.y > 1e-6) {
      EXPECT_EQ(h.i, 0) << n;
    }
  }
  EXPECT_GT(walked, 150);  // most consecutive points are found by the walk
}

TEST(PointLocatorTest, StiffWallBoundedGrid) {
  grid::WallBoundedParams p;
  p.dims = {20, 16, 24};
  p.firstSpacing = 1e-6;  // boundary-layer cells of aspect ~1e6
  auto zone = grid::makeWallBounded(p);
  ASSERT_TRUE(zone);
  int inside = 0;
  checkAgainstBruteForce(*zone, 1500, 31, inside);
  EXPECT_GT(inside, 500);
  // The thin wall cells (the random points above rarely fall in them).
  checkKnownCoordinates(*zone, 800, 32, 3);
  checkKnownCoordinates(*zone, 400, 33, 1 << 20);
}

TEST(PointLocatorTest, PointsOutsideTheGrid) {
  grid::ShellSectorParams p;
  p.dims = {12, 10, 8};
  auto zone = grid::makeShellSector(p);
  ASSERT_TRUE(zone);
  auto loc = PointLocator::build(*zone);
  ASSERT_TRUE(loc);
  PointLocator::Hint hint;
  // The centre (inside the inner sphere), far away, beyond the outer sphere inside the box, in
  // the missing quarter of azimuth, and NaN.
  for (const glm::dvec3& q :
       {glm::dvec3(0.0), glm::dvec3(100.0, 0.0, 0.0), glm::dvec3(-1e300, 0.0, 0.0), glm::dvec3(3.9, -3.9, 0.0),
        glm::dvec3(1.5, -1.5, 0.1), glm::dvec3(std::nan(""), 0.0, 0.0)}) {
    EXPECT_FALSE(loc->locate(q).inside) << q.x << " " << q.y << " " << q.z;
    EXPECT_FALSE(loc->locate(q, hint).inside);
  }
  // After an inside point, the hint holds its cell; after an outside one it is cleared.
  ASSERT_TRUE(loc->locate(zone->map(glm::dvec3(3.5, 4.5, 2.5)), hint).inside);
  EXPECT_EQ(hint.i, 3);
  EXPECT_EQ(hint.j, 4);
  EXPECT_EQ(hint.k, 2);
  EXPECT_FALSE(loc->locate(glm::dvec3(0.0), hint).inside);
  EXPECT_FALSE(hint.valid());
}

TEST(PointLocatorTest, SkipsBlankedAndInvertedCellsLikeTheWarpBuilder) {
  grid::ShearedBoxParams p;
  p.dims = {6, 5, 4};
  auto box = grid::makeShearedBox(p);
  ASSERT_TRUE(box);
  const grid::Dims d = box->dims();
  // A hole at node (2, 2, 1): the 8 cells around it leave the domain.
  std::vector<std::int32_t> iblank(static_cast<size_t>(d.nodes()), 1);
  iblank[static_cast<size_t>(d.index(2, 2, 1))] = 0;
  auto holed = grid::Zone::create("holed", d, box->coords(), iblank);
  ASSERT_TRUE(holed);
  auto loc = PointLocator::build(*holed);
  ASSERT_TRUE(loc);
  EXPECT_EQ(loc->stats().blankedCells, 8);
  EXPECT_FALSE(loc->usable(1, 1, 0));
  EXPECT_FALSE(loc->usable(2, 2, 1));
  EXPECT_TRUE(loc->usable(0, 0, 0));
  EXPECT_FALSE(loc->locate(holed->map(glm::dvec3(1.5, 1.5, 0.5))).inside);
  PointLocator::Hint hint{0, 1, 0};  // a walk from a usable neighbour does not count the hole either
  EXPECT_FALSE(loc->locate(holed->map(glm::dvec3(1.5, 1.5, 0.5)), hint).inside);
  EXPECT_TRUE(loc->locate(holed->map(glm::dvec3(0.5, 0.5, 0.5))).inside);

  // A folded cell: one node pushed through its cell's opposite face.
  std::vector<glm::dvec3> coords = box->coords();
  coords[static_cast<size_t>(d.index(3, 3, 2))] += glm::dvec3(-1.6, -1.6, -1.6);
  auto folded = grid::Zone::create("folded", d, coords);
  ASSERT_TRUE(folded);
  auto fl = PointLocator::build(*folded);
  ASSERT_TRUE(fl);
  EXPECT_GT(fl->stats().invertedCells, 0);
  std::int64_t inverted = 0;
  const grid::CellQuality q = grid::measureCells(*folded);
  for (std::int64_t k = 0; k + 1 < d.nk; ++k)
    for (std::int64_t j = 0; j + 1 < d.nj; ++j)
      for (std::int64_t i = 0; i + 1 < d.ni; ++i) {
        const bool bad = grid::isInverted(grid::cornerSigns(*folded, i, j, k), q.leftHanded);
        EXPECT_EQ(fl->usable(i, j, k), !bad);
        inverted += bad;
      }
  EXPECT_EQ(fl->stats().invertedCells, inverted);
}

TEST(PointLocatorTest, BucketsAreAboutOnePerCell) {
  grid::ShellSectorParams p;
  p.dims = {40, 30, 20};
  auto zone = grid::makeShellSector(p);
  ASSERT_TRUE(zone);
  auto loc = PointLocator::build(*zone);
  ASSERT_TRUE(loc);
  const auto& s = loc->stats();
  const std::int64_t buckets = std::int64_t{s.buckets[0]} * s.buckets[1] * s.buckets[2];
  EXPECT_GT(buckets, s.cells / 2);
  EXPECT_LT(buckets, s.cells * 2);
  EXPECT_EQ(s.usableCells, s.cells);
  EXPECT_GE(s.entries, s.usableCells);
}

}  // namespace
}  // namespace warpvis::render
