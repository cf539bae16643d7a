#include <warpvis/grid/Synthetic.h>
#include <warpvis/warp/CellInverse.h>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <random>

namespace warpvis::warp {
namespace {

TEST(CellInverseTest, NewtonInvertsACurvedStretchedCell) {
  grid::ShellSectorParams p;
  p.dims = {6, 5, 4};
  p.radialRatio = 1.5;
  auto zone = grid::makeShellSector(p);
  ASSERT_TRUE(zone);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const std::int64_t i = trial % 5, j = (trial / 5) % 4, k = (trial / 20) % 3;
    const CellCorners c = cellCorners(*zone, i, j, k);
    const glm::dvec3 truth(u(rng), u(rng), u(rng));
    const glm::dvec3 x = c.origin + trilinearRelative(c, truth);
    const Inverse inv = invertTrilinear(c, x, glm::dvec3(0.5));
    ASSERT_TRUE(inv.converged) << trial;
    // Newton stops on a step below 1e-12 local units; quadratic convergence leaves far less.
    EXPECT_NEAR(inv.uvw.x, truth.x, 1e-10);
    EXPECT_NEAR(inv.uvw.y, truth.y, 1e-10);
    EXPECT_NEAR(inv.uvw.z, truth.z, 1e-10);
    EXPECT_LE(inv.iterations, 12);
    // The map agrees with Zone::map, the renderer's reference.
    const glm::dvec3 viaZone = zone->map(glm::dvec3(double(i), double(j), double(k)) + truth);
    EXPECT_LT(glm::length(viaZone - x), 1e-14 * (1.0 + glm::length(x)));
  }
}

TEST(CellInverseTest, TetrahedraAreExactForAnAffineCell) {
  grid::ShearedBoxParams p;
  p.dims = {2, 2, 2};
  p.spacing = {2.0, 1.0, 0.5};
  auto zone = grid::makeShearedBox(p);
  const CellCorners c = cellCorners(*zone, 0, 0, 0);
  for (const glm::dvec3 truth : {glm::dvec3(0.1, 0.2, 0.3), glm::dvec3(0.9, 0.05, 0.5), glm::dvec3(0.5)}) {
    auto bary = locateInTetrahedra(c, c.origin + trilinearRelative(c, truth));
    ASSERT_TRUE(bary);
    EXPECT_NEAR(glm::length(*bary - truth), 0.0, 1e-14);
  }
  EXPECT_FALSE(locateInTetrahedra(c, c.origin + trilinearRelative(c, glm::dvec3(1.2, 0.5, 0.5))));
}

TEST(CellInverseTest, CollapsedCellIsRefusedNotDividedBy) {
  grid::ShearedBoxParams p;
  p.dims = {2, 2, 2};
  auto box = grid::makeShearedBox(p);
  std::vector<glm::dvec3> c = box->coords();
  for (auto& x : c) x.z = 0.0;  // flat: every Jacobian is singular
  auto flat = grid::Zone::create("flat", box->dims(), c);
  ASSERT_TRUE(flat);
  const CellCorners corners = cellCorners(*flat, 0, 0, 0);
  const Inverse inv = invertTrilinear(corners, glm::dvec3(0.5, 0.5, 0.0), glm::dvec3(0.5));
  EXPECT_FALSE(inv.converged);
  EXPECT_TRUE(std::isfinite(inv.uvw.x) && std::isfinite(inv.uvw.y) && std::isfinite(inv.uvw.z));
}

TEST(CellInverseTest, LocateWalksAcrossCellsAndStopsAtTheBoundary) {
  grid::ShellSectorParams p;
  p.dims = {12, 10, 8};
  auto zone = grid::makeShellSector(p);
  const glm::dvec3 truth(8.3, 6.7, 5.2);
  // A walk is local: it starts near the point (the builder starts from a neighbour's cell).
  const Location loc = locate(*zone, zone->map(truth), 5, 4, 3);
  ASSERT_TRUE(loc.inside);
  EXPECT_EQ(loc.i, 8);
  EXPECT_EQ(loc.j, 6);
  EXPECT_EQ(loc.k, 5);
  EXPECT_NEAR(glm::length(loc.grid() - truth), 0.0, 1e-9);
  // Beyond the outer radius: outside.
  const glm::dvec3 beyond = zone->map(glm::dvec3(5, 5, 7)) * 1.05;
  EXPECT_FALSE(locate(*zone, beyond, 5, 5, 6).inside);
}

}  // namespace
}  // namespace warpvis::warp
