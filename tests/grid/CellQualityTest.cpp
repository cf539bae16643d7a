#include <warpvis/grid/CellQuality.h>
#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Synthetic.h>

#include "SharedData.h"

#include <gtest/gtest.h>

namespace warpvis::grid {
namespace {

TEST(CellQualityTest, RegularBoxHasOnlyGoodCellsAndItsAspectRatio) {
  ShearedBoxParams p;
  p.dims = {5, 4, 3};
  p.spacing = {1.0, 2.0, 8.0};
  p.shearXY = 0.0;
  p.shearXZ = 0.0;
  auto box = makeShearedBox(p);
  ASSERT_TRUE(box);
  const CellQuality q = measureCells(*box);
  EXPECT_EQ(q.cells, 4 * 3 * 2);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_EQ(q.degenerate, 0);
  EXPECT_FALSE(q.leftHanded);
  EXPECT_DOUBLE_EQ(q.minAspect, 8.0);
  EXPECT_DOUBLE_EQ(q.maxAspect, 8.0);
}

TEST(CellQualityTest, MirroredGridIsLeftHandedNotInverted) {
  auto box = makeShearedBox({Dims{3, 3, 3}});
  ASSERT_TRUE(box);
  std::vector<glm::dvec3> c = box->coords();
  for (auto& x : c) x.z = -x.z;
  auto mirrored = Zone::create("m", box->dims(), c);
  const CellQuality q = measureCells(*mirrored);
  EXPECT_TRUE(q.leftHanded);
  EXPECT_EQ(q.inverted, 0);
}

TEST(CellQualityTest, AFoldedNodeInvertsExactlyTheCellsAroundIt) {
  // Moving the interior node (1,1,1) of a 3x3x3 unit box from x = 1 to x = 2.5, past its
  // neighbour (2,1,1), reverses the +i edge of the 4 cells with i = 1 (inverted) and only
  // lengthens the edge of the 4 cells with i = 0 (still regular).
  ShearedBoxParams p;
  p.dims = {3, 3, 3};
  p.shearXY = 0.0;
  p.shearXZ = 0.0;
  auto box = makeShearedBox(p);
  std::vector<glm::dvec3> c = box->coords();
  c[size_t(box->dims().index(1, 1, 1))].x = 2.5;
  auto folded = Zone::create("f", box->dims(), c);
  const CellQuality q = measureCells(*folded);
  EXPECT_EQ(q.inverted, 4);
  EXPECT_FALSE(q.leftHanded);
}

TEST(CellQualityTest, CollapsedEdgeIsDegenerate) {
  ShearedBoxParams p;
  p.dims = {2, 2, 2};
  auto box = makeShearedBox(p);
  std::vector<glm::dvec3> c = box->coords();
  c[size_t(box->dims().index(1, 0, 0))] = c[size_t(box->dims().index(0, 0, 0))];  // an edge of length 0
  auto pinched = Zone::create("p", box->dims(), c);
  const CellQuality q = measureCells(*pinched);
  EXPECT_EQ(q.degenerate, 1);
  EXPECT_EQ(q.inverted, 0);
}

TEST(CellQualityTest, BluntFinHasDegenerateCellsAndNoInvertedOnes) {
  WARPVIS_SHARED_DATA(xyz, "blunt-fin/bluntfinxyz.bin");
  auto g = plot3d::readGrid(xyz);
  ASSERT_TRUE(g);
  const CellQuality q = measureCells(g->zones[0]);
  EXPECT_EQ(q.cells, 39 * 31 * 31);
  EXPECT_GT(q.degenerate, 0);  // the fin's collapsed leading edge (singular Jacobian at node 1)
  EXPECT_EQ(q.inverted, 0);
  EXPECT_GT(q.maxAspect, q.minAspect);
}

// Node volumes add up to the zone's volume: a sheared box is a parallelepiped (volume = the
// product of its spacings, shear changes nothing), its corner nodes stand for an eighth of a
// cell, interior nodes for a whole one; a blanked node stands for nothing.
TEST(CellQualityTest, NodeVolumesAddUpToTheZone) {
  ShearedBoxParams p;
  p.dims = {5, 4, 3};
  p.spacing = {0.5, 2.0, 1.0};
  auto box = makeShearedBox(p);
  ASSERT_TRUE(box);
  const std::vector<float> v = nodeVolumes(*box);
  ASSERT_EQ(v.size(), 60u);
  double sum = 0.0;
  for (float x : v) sum += double(x);
  EXPECT_NEAR(sum, 4 * 0.5 * 3 * 2.0 * 2 * 1.0, 1e-5);
  EXPECT_NEAR(v[size_t(box->dims().index(0, 0, 0))], 1.0 / 8.0, 1e-7);
  EXPECT_NEAR(v[size_t(box->dims().index(2, 2, 1))], 1.0, 1e-6);
  std::vector<std::int32_t> iblank(60, 1);
  iblank[size_t(box->dims().index(2, 2, 1))] = 0;
  auto blanked = Zone::create("b", box->dims(), box->coords(), iblank);
  ASSERT_TRUE(blanked);
  EXPECT_EQ(nodeVolumes(*blanked)[size_t(box->dims().index(2, 2, 1))], 0.0f);
}

}  // namespace
}  // namespace warpvis::grid
