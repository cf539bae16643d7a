#include <warpvis/grid/Plot3dMeta.h>

#include "SharedData.h"
#include "TempDir.h"

#include <gtest/gtest.h>

#include <fstream>

namespace warpvis::grid::plot3d {
namespace {

TEST(Plot3dMetaTest, AutoDetectingDescriptorListsItsFiles) {
  WARPVIS_SHARED_DATA(p3d, "vtk-plot3d-format-tests/multi.p3d");
  auto m = readMeta(p3d);
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->steps.size(), 1u);
  EXPECT_EQ(m->steps[0].grid.filename(), "multi-bin.xyz");
  ASSERT_TRUE(m->steps[0].solution && m->steps[0].function);
  EXPECT_FALSE(m->options.hints.bigEndian);  // auto-detect: no hints
  auto g = readGrid(m->steps[0].grid, m->options);
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->zones.size(), 2u);
}

TEST(Plot3dMetaTest, DescriptorNamingFilesElsewhereSaysWhichIsMissing) {
  // VTK's test.p3d names combxyz.bin next to itself, but the file lives in ../combustor.
  WARPVIS_SHARED_DATA(p3d, "vtk-plot3d-format-tests/test.p3d");
  auto m = readMeta(p3d);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().code, ErrorCode::NotFound);
  EXPECT_NE(m.error().message.find("filenames[0].xyz names 'combxyz.bin', which does not exist"), std::string::npos)
      << m.error().message;
}

TEST(Plot3dMetaTest, ExplicitFormatBecomesHintsAndGasModel) {
  test::TempDir dir;
  for (const char* f : {"a.xyz", "a.q", "b.xyz"}) std::ofstream(dir.path() / f) << "x";
  std::ofstream(dir.path() / "d.p3d")
      << R"({"byte-order": "big", "precision": 64, "multi-grid": true, "format": "binary", "language": "fortran",
            "blanking": true, "R": 8.314, "gamma": 1.3,
            "filenames": [{"time": 4.5, "xyz": "b.xyz"}, {"time": 3.5, "xyz": "a.xyz", "q": "a.q"}]})";
  auto m = readMeta(dir.path() / "d.p3d");
  ASSERT_TRUE(m) << m.error().message;
  const FormatHints& h = m->options.hints;
  EXPECT_EQ(h.bigEndian, true);
  EXPECT_EQ(h.realBytes, 8);
  EXPECT_EQ(h.multiBlock, true);
  EXPECT_EQ(h.iblank, true);
  EXPECT_EQ(h.encoding, Encoding::Fortran);
  EXPECT_DOUBLE_EQ(m->gas.gasConstant, 8.314);
  EXPECT_DOUBLE_EQ(m->gas.gamma, 1.3);
  ASSERT_EQ(m->steps.size(), 2u);
  EXPECT_EQ(m->steps[0].time, 3.5);  // sorted by time
  EXPECT_TRUE(m->steps[0].solution);
  EXPECT_FALSE(m->steps[1].solution);
}

struct BadMeta {
  const char* name;
  const char* json;
  const char* expected;
};

class Plot3dMetaBadTest : public ::testing::TestWithParam<BadMeta> {};

TEST_P(Plot3dMetaBadTest, FailsClearly) {
  test::TempDir dir;
  std::ofstream(dir.path() / "a.xyz") << "x";
  std::ofstream(dir.path() / "d.p3d") << GetParam().json;
  auto m = readMeta(dir.path() / "d.p3d");
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find(GetParam().expected), std::string::npos) << m.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, Plot3dMetaBadTest,
    ::testing::Values(
        BadMeta{"twoD", R"({"2D": true, "filenames": [{"xyz": "a.xyz"}]})", "3D volumes only"},
        BadMeta{"order", R"({"byte-order": "middle", "filenames": [{"xyz": "a.xyz"}]})", "'middle'"},
        BadMeta{"precision", R"({"precision": 16, "filenames": [{"xyz": "a.xyz"}]})", "precision\" 16"},
        BadMeta{"escape", R"({"auto-detect-format": true, "filenames": [{"xyz": "../a.xyz"}]})",
                "inside the descriptor's folder"},
        BadMeta{"noGrid", R"({"auto-detect-format": true, "filenames": [{"q": "a.xyz"}]})", "no \"xyz\""},
        BadMeta{
            "sameTime",
            R"({"auto-detect-format": true, "filenames": [{"time": 1, "xyz": "a.xyz"}, {"time": 1, "xyz": "a.xyz"}]})",
            "share time"},
        BadMeta{"type", R"({"multi-grid": "yes", "filenames": [{"xyz": "a.xyz"}]})", "malformed descriptor"},
        BadMeta{"json", R"({"filenames": [)", "not valid JSON"}),
    [](const auto& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace warpvis::grid::plot3d
