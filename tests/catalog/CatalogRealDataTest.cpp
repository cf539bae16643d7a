// The catalog of the real datasets in ../shared/data ($WARPVIS_DATA): the names a user sees,
// and every listed entry opens.

#include <warpvis/catalog/Catalog.h>
#include <warpvis/catalog/Listing.h>

#include "SharedData.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace warpvis::catalog {
namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "  " + x + "\n";
  return s;
}

TEST(CatalogRealData, ListsTheDatasetsAndEachOpens) {
  WARPVIS_SHARED_DATA(root, "");
  if (!std::filesystem::exists(root / "blunt-fin")) GTEST_SKIP() << "real datasets absent under " << root;
  auto c = Catalog::scan(root);
  ASSERT_TRUE(c) << c.error().message;
  std::vector<std::string> names;
  for (const Entry& e : c->entries()) names.push_back(e.name);
  for (const char* expected :
       {"blunt-fin/bluntfin", "combustor/comb", "lox-post/post", "delta-wing/delta_vertex", "delta-wing/plot3d/delta",
        "constricting-channel-cgns/sqnz_s.adf", "constricting-channel-cgns/sqnz_s.hdf",
        "multielement-airfoil-cgns/multi_hdf5", "butterfly-5blocks-cgns/5blocks", "vtk-plot3d-format-tests/multi",
        "combustor/vts-pieces/multicomb", "vtk-plot3d-format-tests/multi-bin"}) {
    EXPECT_TRUE(std::find(names.begin(), names.end(), expected) != names.end())
        << expected << " is not listed; listed:\n"
        << joined(names) << "notes:\n"
        << joined(c->notes());
  }
  // The combustor's numbered pieces are one dataset of three zones, not three datasets.
  for (const char* piece : {"combustor/vts-pieces/multicomb_0", "combustor/vts-pieces/multicomb_1"}) {
    EXPECT_TRUE(std::find(names.begin(), names.end(), piece) == names.end()) << piece << " is listed on its own";
  }
  auto pieces = c->find("combustor/vts-pieces/multicomb");
  ASSERT_TRUE(pieces);
  auto combustor = dataset::openDataset((*pieces)->path, (*pieces)->open);
  ASSERT_TRUE(combustor) << combustor.error().message;
  EXPECT_EQ((*combustor)->zones().size(), 3u);
  // test.p3d names grids of other folders: refused by readMeta, so not listed, with a note.
  EXPECT_TRUE(std::find(names.begin(), names.end(), "vtk-plot3d-format-tests/test") == names.end());

  // Every entry opens, except the 2D PLOT3D grid, which only the cheap scan cannot tell apart.
  std::vector<std::string> failed;
  for (const Entry& e : c->entries()) {
    auto ds = dataset::openDataset(e.path, e.open);
    if (!ds) failed.push_back(e.name + ": " + ds.error().message);
  }
  ASSERT_LE(failed.size(), 1u) << joined(failed);
  if (!failed.empty()) {
    EXPECT_EQ(failed[0].rfind("vtk-plot3d-format-tests/multi-bin-2D:", 0), 0u) << failed[0];
  }
}

TEST(CatalogRealData, TheListDescribesEachDatasetOnceAndTheOneThatCannotOpen) {
  WARPVIS_SHARED_DATA(root, "");
  if (!std::filesystem::exists(root / "blunt-fin")) GTEST_SKIP() << "real datasets absent under " << root;
  auto c = Catalog::scan(root);
  ASSERT_TRUE(c) << c.error().message;
  const Listing l = Listing::build(*c);
  std::printf("%zu entries listed as %zu in %.2f s:\n", c->entries().size(), l.datasets().size(), l.seconds());
  const ListedDataset* adf = nullptr;
  const ListedDataset* twoD = nullptr;
  std::size_t closed = 0;
  for (const ListedDataset& d : l.datasets()) {
    std::printf("  %s: %s%s%s\n", d.name.c_str(), d.description.c_str(), d.openable ? "" : ": ", d.reason.c_str());
    for (const std::string& a : d.also) std::printf("    also as %s\n", a.c_str());
    if (d.name == "constricting-channel-cgns/sqnz_s.adf") adf = &d;
    if (d.name == "vtk-plot3d-format-tests/multi-bin-2D") twoD = &d;
    closed += !d.openable;
    EXPECT_EQ(d.reason.find(c->root().string()), std::string::npos) << d.reason;
  }
  // The channel in ADF and HDF5 is one grid: listed once, the other name under it.
  ASSERT_TRUE(adf);
  EXPECT_EQ(adf->also, std::vector<std::string>{"constricting-channel-cgns/sqnz_s.hdf"});
  EXPECT_EQ(adf->description.rfind("CGNS · 12 zones", 0), 0u) << adf->description;
  // The delta wing in CGNS and PLOT3D: the same grid and density, listed once under the name
  // with more fields (PLOT3D derives ten from Q).
  bool delta = false;
  for (const ListedDataset& d : l.datasets()) {
    EXPECT_NE(d.name, "delta-wing/delta_vertex");
    if (d.name != "delta-wing/plot3d/delta") continue;
    delta = true;
    EXPECT_EQ(d.also, std::vector<std::string>{"delta-wing/delta_vertex"});
  }
  EXPECT_TRUE(delta);
  // The 2D PLOT3D grid is the one that can never open.
  ASSERT_TRUE(twoD);
  EXPECT_FALSE(twoD->openable);
  EXPECT_EQ(closed, 1u);
}

}  // namespace
}  // namespace warpvis::catalog
