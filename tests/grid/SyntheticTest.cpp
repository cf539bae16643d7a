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
