#include <warpvis/grid/CurvilinearGrid.h>
#include <warpvis/grid/Synthetic.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace warpvis::grid {
namespace {

TEST(CurvilinearGridTest, MapReturnsNodesExactlyAtIntegerCoordinates) {
  auto zone = makeShellSector({Dims{9, 7, 5}});
  ASSERT_TRUE(zone) << zone.error().message;
  for (std::int64_t k = 0; k < 5; ++k)
    for (std::int64_t j = 0; j < 7; ++j)
      for (std::int64_t i = 0; i < 9; ++i) {
        const glm::dvec3 p = zone->map(glm::dvec3(double(i), double(j), double(k)));
        EXPECT_EQ(p, zone->node(i, j, k)) << i << "," << j << "," << k;
      }
}

TEST(CurvilinearGridTest, MapIsExactForAnAffineGrid) {
  // Trilinear interpolation reproduces an affine map, so X(s,t,r) equals the closed form at any
  // interior point up to rounding (a few ulps of the coordinates).
  ShearedBoxParams p;
  p.dims = {6, 5, 4};
  p.origin = {1.0, -2.0, 0.5};
  p.spacing = {0.5, 0.25, 2.0};
  auto zone = makeShearedBox(p);
  ASSERT_TRUE(zone);
  for (double s : {0.0, 0.3, 2.71, 4.999, 5.0})
    for (double t : {0.0, 1.5, 3.25, 4.0})
      for (double r : {0.0, 0.125, 2.5, 3.0}) {
        glm::dvec3 expected = p.origin + glm::dvec3(s, t, r) * p.spacing;
        expected.x += p.shearXY * (t * p.spacing.y) + p.shearXZ * (r * p.spacing.z);
        const glm::dvec3 got = zone->map({s, t, r});
        EXPECT_NEAR(got.x, expected.x, 1e-13);
        EXPECT_NEAR(got.y, expected.y, 1e-13);
        EXPECT_NEAR(got.z, expected.z, 1e-13);
      }
}

TEST(CurvilinearGridTest, MapClampsOutsideTheGrid) {
  auto zone = makeShearedBox({});
  ASSERT_TRUE(zone);
  const Dims d = zone->dims();
  EXPECT_EQ(zone->map({-3.0, -1.0, -0.5}), zone->node(0, 0, 0));
  EXPECT_EQ(zone->map({1e9, 1e9, 1e9}), zone->node(d.ni - 1, d.nj - 1, d.nk - 1));
}

TEST(CurvilinearGridTest, BoundsAreTheCoordinateExtremes) {
  ShearedBoxParams p;
  p.dims = {3, 3, 3};
  p.shearXY = 0.0;
  p.shearXZ = 0.0;
  p.spacing = {1.0, 2.0, 3.0};
  auto zone = makeShearedBox(p);
  ASSERT_TRUE(zone);
  EXPECT_EQ(zone->bounds().lo, glm::dvec3(0.0));
  EXPECT_EQ(zone->bounds().hi, glm::dvec3(2.0, 4.0, 6.0));
  EXPECT_DOUBLE_EQ(zone->bounds().diagonal(), std::sqrt(4.0 + 16.0 + 36.0));
}

TEST(CurvilinearGridTest, InterpolateScalarIsTrilinear) {
  const Dims d{2, 2, 2};
  // f = 1 + 2s + 3t + 4r + 5str is trilinear, so interpolation is exact everywhere in the cell.
  std::vector<float> f(8);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
        f[static_cast<size_t>(d.index(i, j, k))] = float(1 + 2 * i + 3 * j + 4 * k + 5 * i * j * k);
  for (double s : {0.0, 0.25, 0.5, 1.0})
    for (double t : {0.0, 0.75})
      for (double r : {0.1, 0.9}) {
        EXPECT_NEAR(interpolateScalar(d, f.data(), {s, t, r}), 1 + 2 * s + 3 * t + 4 * r + 5 * s * t * r, 1e-12);
      }
}

TEST(CurvilinearGridTest, RejectsBadDimensions) {
  auto flat = validateDims({10, 10, 1}, 24, std::numeric_limits<std::int64_t>::max(), "grid.x");
  ASSERT_FALSE(flat);
  EXPECT_NE(flat.error().message.find("grid.x: dimensions 10x10x1 are not a 3D grid"), std::string::npos);

  auto negative = validateDims({-4, 10, 10}, 24, std::numeric_limits<std::int64_t>::max(), "z");
  EXPECT_FALSE(negative);

  auto overflow = validateDims({1ll << 40, 1ll << 40, 1ll << 40}, 24, std::numeric_limits<std::int64_t>::max(), "big");
  ASSERT_FALSE(overflow);
  EXPECT_EQ(overflow.error().code, ErrorCode::LimitExceeded);
  EXPECT_NE(overflow.error().message.find("overflow"), std::string::npos);

  auto memory = validateDims({100, 100, 100}, 24, 1000000, "limited");
  ASSERT_FALSE(memory);
  EXPECT_NE(memory.error().message.find("24000000 bytes, over the memory limit of 1000000"), std::string::npos);
}

TEST(CurvilinearGridTest, RejectsNonFiniteCoordinatesNamingTheNode) {
  std::vector<glm::dvec3> coords(8, glm::dvec3(1.0));
  coords[5].y = std::numeric_limits<double>::quiet_NaN();
  auto zone = Zone::create("bad", {2, 2, 2}, coords);
  ASSERT_FALSE(zone);
  EXPECT_NE(zone.error().message.find("node 5 has a non-finite coordinate"), std::string::npos);
}

TEST(CurvilinearGridTest, RejectsCoordinateCountMismatch) {
  auto zone = Zone::create("short", {2, 2, 2}, std::vector<glm::dvec3>(7));
  ASSERT_FALSE(zone);
  EXPECT_NE(zone.error().message.find("7 coordinates given for 2x2x2 = 8 nodes"), std::string::npos);
}

}  // namespace
}  // namespace warpvis::grid
