// The list a client sees (catalog::Listing): each entry described from its opened data, the same
// data under two names listed once, an entry that cannot open listed with its reason and no path
// of the server's.

#include <warpvis/catalog/Listing.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Synthetic.h>

#include "TempDir.h"

#include <gtest/gtest.h>

namespace warpvis::catalog {
namespace {

namespace fs = std::filesystem;

void writeBox(const fs::path& descriptor, grid::Dims dims, double shear) {
  fs::create_directories(descriptor.parent_path());
  grid::ShearedBoxParams p;
  p.dims = dims;
  p.shearXY = shear;
  auto zone = grid::makeShearedBox(p);
  ASSERT_TRUE(zone) << zone.error().message;
  const std::vector<float> values(static_cast<std::size_t>(dims.nodes()), 0.5f);
  auto ok = grid::writeRawDataset(descriptor, "box", {*zone}, {"density", "pressure"}, {0.0, 1.0},
                                  {{{values}, {values}}, {{values}, {values}}});
  ASSERT_TRUE(ok) << ok.error().message;
}

const ListedDataset* find(const Listing& l, const std::string& name) {
  for (const ListedDataset& d : l.datasets())
    if (d.name == name) return &d;
  return nullptr;
}

TEST(Listing, DescribesEachEntryListsTheSameDataOnceAndSaysWhyOneCannotOpen) {
  test::TempDir t;
  const fs::path r = t.path();
  writeBox(r / "a" / "one.json", {6, 5, 4}, 0.2);
  writeBox(r / "b" / "two.json", {6, 5, 4}, 0.2);    // the same data under another name
  writeBox(r / "c" / "other.json", {6, 5, 4}, 0.3);  // the same dims, other coordinates
  // A warpvis-raw descriptor whose data files are gone: listed by the scan, never opens.
  writeBox(r / "d" / "broken.json", {3, 3, 3}, 0.0);
  for (const auto& f : fs::directory_iterator(r / "d"))
    if (f.path().filename() != "broken.json") fs::remove_all(f.path());
  auto c = Catalog::scan(r);
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->entries().size(), 4u);
  const Listing l = Listing::build(*c);
  ASSERT_EQ(l.datasets().size(), 3u);

  const ListedDataset* one = find(l, "a/one");
  ASSERT_TRUE(one);
  EXPECT_EQ(one->description, "warpvis-raw · 1 zone 6×5×4 · 2 fields (density, pressure) · 2 steps");
  EXPECT_EQ(one->also, std::vector<std::string>{"b/two"});
  EXPECT_TRUE(one->openable);
  EXPECT_EQ(find(l, "b/two"), nullptr);
  const ListedDataset* other = find(l, "c/other");
  ASSERT_TRUE(other);
  EXPECT_TRUE(other->also.empty());

  const ListedDataset* broken = find(l, "d/broken");
  ASSERT_TRUE(broken);
  EXPECT_FALSE(broken->openable);
  EXPECT_EQ(broken->description, "cannot be opened");
  EXPECT_FALSE(broken->reason.empty());
  EXPECT_EQ(broken->reason.find(c->root().string()), std::string::npos) << broken->reason;
  EXPECT_NE(broken->reason.find("d/"), std::string::npos) << broken->reason;
  // The entry is still in the catalog: a client that asks gets the reader's error.
  EXPECT_TRUE(c->find("d/broken"));
}

TEST(Listing, AFingerprintIgnoresTheStoragePrecisionButNotTheData) {
  grid::ShearedBoxParams p;
  p.dims = {5, 4, 3};
  auto a = *grid::makeShearedBox(p);
  std::vector<glm::dvec3> coords = a.coords();
  for (auto& x : coords) x = glm::dvec3(glm::vec3(x));  // stored as float32 by another format
  auto b = *grid::Zone::create("b", a.dims(), coords);
  coords[7].y += 1e-3;
  auto moved = *grid::Zone::create("c", a.dims(), coords);
  test::TempDir t;
  const std::vector<float> v(60, 1.0f);
  for (const auto& [name, zone] : {std::pair{"a", &a}, std::pair{"b", &b}, std::pair{"c", &moved}}) {
    ASSERT_TRUE(grid::writeRawDataset(t.path() / (std::string(name) + ".json"), name, {*zone}, {"f"}, {0.0}, {{{v}}}));
  }
  auto fingerprint = [&](const char* n) {
    auto d = dataset::openDataset(t.path() / (std::string(n) + ".json"));
    EXPECT_TRUE(d) << (d ? "" : d.error().message);
    return d ? dataFingerprint(**d) : 0;
  };
  EXPECT_EQ(fingerprint("a"), fingerprint("b"));
  EXPECT_NE(fingerprint("a"), fingerprint("c"));
}

TEST(Listing, WithoutRootLeavesNoServerPath) {
  EXPECT_EQ(withoutRoot("/srv/data/x/y.q: bad header; see /srv/data", "/srv/data"),
            "x/y.q: bad header; see the data root");
  EXPECT_EQ(withoutRoot("nothing to remove", "/srv/data"), "nothing to remove");
}

}  // namespace
}  // namespace warpvis::catalog
