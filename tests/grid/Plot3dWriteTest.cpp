// The PLOT3D writers: what they write, the readers read back exactly (float64 coordinates and
// the float values of function files), single- and multi-block, with a descriptor per step.

#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Plot3dMeta.h>
#include <warpvis/grid/Plot3dWrite.h>
#include <warpvis/grid/Synthetic.h>

#include "TempDir.h"

#include <gtest/gtest.h>

namespace warpvis::grid::plot3d {
namespace {

std::vector<Zone> twoShells() {
  ShellSectorParams a;
  a.dims = {7, 5, 4};
  ShellSectorParams b = a;
  b.dims = {3, 6, 5};
  b.innerRadius = 4.0;
  b.outerRadius = 5.5;
  return {*makeShellSector(a), *makeShellSector(b)};
}

TEST(Plot3dWriteTest, GridsAndFunctionsReadBackExactly) {
  test::TempDir dir;
  for (std::size_t blocks : {1u, 2u}) {
    std::vector<Zone> zones = twoShells();
    zones.erase(zones.begin() + static_cast<std::ptrdiff_t>(blocks), zones.end());
    const auto gridPath = dir.path() / ("g" + std::to_string(blocks) + ".xyz");
    ASSERT_TRUE(writeGrid(gridPath, zones));
    auto grid = readGrid(gridPath);
    ASSERT_TRUE(grid) << grid.error().message;
    EXPECT_EQ(grid->format.realBytes, 8);
    EXPECT_EQ(grid->format.multiBlock, blocks > 1);
    ASSERT_EQ(grid->zones.size(), blocks);
    std::vector<std::vector<std::vector<float>>> variables;
    for (std::size_t b = 0; b < blocks; ++b) {
      EXPECT_EQ(grid->zones[b].dims(), zones[b].dims());
      EXPECT_EQ(grid->zones[b].coords(), zones[b].coords());  // float64: bit for bit
      std::vector<float> f1, f2;
      for (std::int64_t n = 0; n < zones[b].dims().nodes(); ++n) {
        f1.push_back(0.1f * float(n) + float(b));
        f2.push_back(-1e-7f * float(n));
      }
      variables.push_back({f1, f2});
    }
    const auto fPath = dir.path() / ("f" + std::to_string(blocks) + ".f");
    ASSERT_TRUE(writeFunction(fPath, zones, variables));
    auto f = readFunction(fPath, grid->zones);
    ASSERT_TRUE(f) << f.error().message;
    for (std::size_t b = 0; b < blocks; ++b) {
      ASSERT_EQ(f->blocks[b].variables.size(), 2u);
      for (std::size_t v = 0; v < 2; ++v) {
        ASSERT_EQ(f->blocks[b].variables[v].size(), variables[b][v].size());
        for (std::size_t n = 0; n < variables[b][v].size(); ++n)
          EXPECT_EQ(static_cast<float>(f->blocks[b].variables[v][n]), variables[b][v][n]);
      }
    }
  }
}

TEST(Plot3dWriteTest, ADescriptorPerStepAndBadArgumentsAreNamed) {
  test::TempDir dir;
  const std::vector<Zone> zones = twoShells();
  ASSERT_TRUE(writeGrid(dir.path() / "g.xyz", zones));
  std::vector<std::vector<std::vector<float>>> variables;
  for (const Zone& z : zones)
    variables.push_back({std::vector<float>(static_cast<std::size_t>(z.dims().nodes()), 1.f)});
  ASSERT_TRUE(writeFunction(dir.path() / "a.f", zones, variables));
  ASSERT_TRUE(writeMeta(dir.path() / "s.p3d", {{0.5, "g.xyz", "a.f"}, {1.5, "g.xyz", "a.f"}}));
  auto meta = readMeta(dir.path() / "s.p3d");
  ASSERT_TRUE(meta) << meta.error().message;
  ASSERT_EQ(meta->steps.size(), 2u);
  EXPECT_EQ(meta->steps[1].time, 1.5);
  EXPECT_EQ(meta->steps[1].grid, dir.path() / "g.xyz");
  EXPECT_EQ(*meta->steps[0].function, dir.path() / "a.f");

  EXPECT_NE(writeMeta(dir.path() / "t.p3d", {{1.0, "g.xyz", {}}, {1.0, "g.xyz", {}}})
                .error()
                .message.find("step 1's time does not exceed the previous one's"),
            std::string::npos);
  variables[1].front().pop_back();
  EXPECT_NE(
      writeFunction(dir.path() / "b.f", zones, variables).error().message.find("block 1 has 89 values for 90 nodes"),
      std::string::npos);
  EXPECT_NE(writeGrid(dir.path() / "none" / "g.xyz", zones).error().message.find("cannot be created"),
            std::string::npos);
}

}  // namespace
}  // namespace warpvis::grid::plot3d
