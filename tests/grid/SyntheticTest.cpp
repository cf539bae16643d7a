#include <warpvis/grid/Synthetic.h>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace warpvis::grid {
namespace {

TEST(SyntheticTest, ShellNodesLieOnTheirSpheresWithGeometricSpacing) {
  ShellSectorParams p;
  p.dims = {12, 10, 8};
  p.innerRadius = 1.0;
  p.outerRadius = 5.0;
  p.radialRatio = 1.2;
  auto zone = makeShellSector(p);
  ASSERT_TRUE(zone) << zone.error().message;
  // Closed form of the radii: r_k = r0 + (r1 - r0) (q^k - 1) / (q^(n-1) - 1).
  std::vector<double> radius(8);
  for (int k = 0; k < 8; ++k) radius[size_t(k)] = 1.0 + 4.0 * (std::pow(1.2, k) - 1.0) / (std::pow(1.2, 7) - 1.0);
  for (std::int64_t k = 0; k < 8; ++k)
    for (std::int64_t j = 0; j < 10; ++j)
      for (std::int64_t i = 0; i < 12; ++i) EXPECT_NEAR(glm::length(zone->node(i, j, k)), radius[size_t(k)], 1e-14);
  EXPECT_NEAR(radius[0], 1.0, 0.0);
  EXPECT_NEAR(radius[7], 5.0, 1e-14);
  for (int k = 1; k < 7; ++k) {
    EXPECT_NEAR((radius[size_t(k) + 1] - radius[size_t(k)]) / (radius[size_t(k)] - radius[size_t(k) - 1]), 1.2, 1e-12);
  }
}

TEST(SyntheticTest, ShellGridNodesMatchTheAnalyticMap) {
  ShellSectorParams p;
  p.dims = {5, 6, 7};
  auto zone = makeShellSector(p);
  ASSERT_TRUE(zone);
  EXPECT_EQ(zone->node(3, 2, 4), shellSectorPoint(p, {3.0, 2.0, 4.0}));
}

TEST(SyntheticTest, ShellRejectsInvalidParameters) {
  ShellSectorParams p;
  p.innerRadius = 2.0;
  p.outerRadius = 1.0;
  auto zone = makeShellSector(p);
  ASSERT_FALSE(zone);
  EXPECT_EQ(zone.error().code, ErrorCode::InvalidArgument);
}

TEST(SyntheticTest, OrbitingBlobsFollowTheirClosedForm) {
  OrbitingBlobs f;
  f.blobs = {{2.0, 0.5, 1.0, 3.14159265358979323846, 0.0, 0.0}};
  // At t = 0 the blob sits at (1, 0, 0); half a period later (t = 1) at (-1, 0, 0).
  EXPECT_DOUBLE_EQ(f.value({1.0, 0.0, 0.0}, 0.0), 2.0);
  EXPECT_NEAR(f.value({-1.0, 0.0, 0.0}, 1.0), 2.0, 1e-12);
  EXPECT_NEAR(f.value({1.0, 0.5, 0.0}, 0.0), 2.0 * std::exp(-0.25 / 0.5), 1e-15);
  // At t = 1 the point (1, 0, 0) is 2 away from the blob centre: 2 exp(-4 / (2 · 0.25)).
  EXPECT_NEAR(f.value({1.0, 0.0, 0.0}, 1.0), 2.0 * std::exp(-8.0), 1e-15);
}

TEST(SyntheticTest, SampleEvaluatesAtEveryNodeAsFloat) {
  auto zone = makeShearedBox({Dims{4, 3, 2}});
  ASSERT_TRUE(zone);
  const OrbitingBlobs f = OrbitingBlobs::demo();
  const std::vector<float> s = f.sample(*zone, 1.5);
  ASSERT_EQ(s.size(), 24u);
  for (size_t n = 0; n < s.size(); ++n) EXPECT_EQ(s[n], static_cast<float>(f.value(zone->coords()[n], 1.5)));
}

}  // namespace
}  // namespace warpvis::grid

namespace warpvis::grid {
namespace {

TEST(SyntheticTest, TaperedCylinderClosesItsSeamAndTapers) {
  TaperedCylinderParams p;
  p.dims = {16, 10, 6};
  auto zone = makeTaperedCylinder(p);
  ASSERT_TRUE(zone) << zone.error().message;
  const Dims d = zone->dims();
  for (std::int64_t k = 0; k < d.nk; ++k) {
    const double wall = p.baseRadius + (p.tipRadius - p.baseRadius) * double(k) / double(d.nk - 1);
    for (std::int64_t j = 0; j < d.nj; ++j) {
      // The O-grid seam: the last i is bit-for-bit the first.
      EXPECT_EQ(zone->node(d.ni - 1, j, k), zone->node(0, j, k));
    }
    for (std::int64_t i = 0; i < d.ni; ++i) {
      const glm::dvec3 w = zone->node(i, 0, k), o = zone->node(i, d.nj - 1, k);
      EXPECT_NEAR(std::hypot(w.x, w.y), wall, 1e-12);
      EXPECT_NEAR(std::hypot(o.x, o.y), p.outerRadius, 1e-12);
      EXPECT_NEAR(w.z, p.length * double(k) / double(d.nk - 1), 1e-12);
    }
  }
}

TEST(SyntheticTest, WallBoundedGridHasTheRequestedFirstSpacing) {
  for (double first : {1e-2, 1e-6}) {
    WallBoundedParams p;
    p.dims = {12, 10, 16};
    p.firstSpacing = first;
    auto zone = makeWallBounded(p);
    ASSERT_TRUE(zone) << zone.error().message;
    // Above the bump's crest (x = 0, y = 0 is the closest node: i with x nearest 0) the first
    // cell is firstSpacing thick; everywhere it is at most that (larger gaps scale it up by
    // gap ratio, which is above 1 only away from the bump).
    double smallest = 1e300;
    for (std::int64_t j = 0; j < 10; ++j)
      for (std::int64_t i = 0; i < 12; ++i) {
        const double dz = zone->node(i, j, 1).z - zone->node(i, j, 0).z;
        smallest = std::min(smallest, dz);
        EXPECT_GT(dz, 0.0);
        EXPECT_NEAR(zone->node(i, j, 15).z, p.height, 1e-12);
      }
    EXPECT_GE(smallest, first * (1.0 - 1e-9));
    EXPECT_LE(smallest, first * (p.height / (p.height - p.bumpHeight)) * (1.0 + 1e-9));
  }
}

TEST(SyntheticTest, TravellingWakeMovesDownstream) {
  const TravellingWake w;
  const glm::dvec3 p(3.0, 0.5, 8.0);
  // A shift of U·dt in x at time dt gives the same value.
  EXPECT_NEAR(w.value(p + glm::dvec3(w.speed * 0.7, 0, 0), 0.7), w.value(p, 0.0), 1e-14);
  EXPECT_NEAR(w.value(glm::dvec3(0.0, 0.0, 8.0), 0.0), 0.0, 1e-15);
}

}  // namespace
}  // namespace warpvis::grid
