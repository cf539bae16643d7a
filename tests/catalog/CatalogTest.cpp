#include <warpvis/catalog/Catalog.h>

#include "TempDir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

namespace warpvis::catalog {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text = "x") {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

const char* kRaw = R"({"format": "warpvis-raw", "version": 1, "name": "demo", "zones": [], "fields": []})";

std::vector<std::string> names(const Catalog& c) {
  std::vector<std::string> n;
  for (const Entry& e : c.entries()) n.push_back(e.name);
  return n;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

TEST(Catalog, ScanByExtension) {
  test::TempDir t;
  const fs::path r = t.path();
  write(r / "fin" / "bluntfinxyz.bin");
  write(r / "fin" / "bluntfinq.bin");
  write(r / "multi" / "multi-bin.xyz");
  write(r / "multi" / "multi-bin.q");
  write(r / "multi" / "multi-bin.f");
  write(r / "bare" / "lonely.xyz");  // no Q beside it: not listed
  write(r / "wing.cgns.gz");
  write(r / "chan" / "sqnz_s.adf.cgns.gz");
  write(r / "chan" / "sqnz_s.hdf.cgns");
  write(r / "raw" / "demo.json", kRaw);
  write(r / "raw" / "settings.json", R"({"format": "something-else"})");
  write(r / "raw" / "broken.json", "{not json");
  write(r / "notes.txt");
  write(r / ".hidden" / "a.vts");
  write(r / "a.vts");

  auto c = Catalog::scan(r);
  ASSERT_TRUE(c) << c.error().message;
  const auto n = names(*c);
  EXPECT_EQ(n, (std::vector<std::string>{"a", "chan/sqnz_s.adf", "chan/sqnz_s.hdf", "fin/bluntfin", "multi/multi-bin",
                                         "raw/demo", "wing"}))
      << joined(n);
  auto fin = c->find("fin/bluntfin");
  ASSERT_TRUE(fin) << fin.error().message;
  EXPECT_EQ((*fin)->path, fs::canonical(r / "fin" / "bluntfinxyz.bin"));
  ASSERT_TRUE((*fin)->open.q);
  EXPECT_EQ(*(*fin)->open.q, fs::canonical(r / "fin" / "bluntfinq.bin"));
  EXPECT_FALSE((*fin)->open.function);
  auto multi = c->find("multi/multi-bin");
  ASSERT_TRUE(multi);
  ASSERT_TRUE((*multi)->open.function);
  EXPECT_EQ((*multi)->open.function->filename(), "multi-bin.f");
  EXPECT_TRUE((*multi)->defaultScene.is_null());
  EXPECT_EQ(c->root(), fs::canonical(r));
  for (const Entry& e : c->entries()) {
    EXPECT_TRUE(e.path.is_absolute());
    EXPECT_TRUE(checkName(e.name)) << e.name;
  }
}

TEST(Catalog, PvdPiecesAreNotListedSeparately) {
  test::TempDir t;
  const fs::path r = t.path();
  write(r / "series.pvd", R"(<?xml version="1.0"?>
<VTKFile type="Collection"><Collection>
  <DataSet timestep="0" part="0" file="series/p0.vts"/>
  <DataSet timestep="1" part="0" file="series/p1.vts"/>
</Collection></VTKFile>)");
  write(r / "series" / "p0.vts");
  write(r / "series" / "p1.vts");
  write(r / "series" / "other.vts");  // named by no .pvd: listed
  write(r / "blocks.vtm", R"(<?xml version="1.0"?>
<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet>
  <Block index="0"><DataSet index="0" file="blocks/b0.vts"/></Block>
  <DataSet index="1" file="blocks/b1.vts"/>
</vtkMultiBlockDataSet></VTKFile>)");
  write(r / "blocks" / "b0.vts");
  write(r / "blocks" / "b1.vts");
  write(r / "bad.pvd", "<VTKFile><Collection>");
  auto c = Catalog::scan(r);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(names(*c), (std::vector<std::string>{"blocks", "series", "series/other"})) << joined(names(*c));
  EXPECT_TRUE(std::any_of(c->notes().begin(), c->notes().end(), [](const std::string& n) {
    return n.find("bad.pvd") != std::string::npos;
  })) << joined(c->notes());
}

TEST(Catalog, NumberedPiecesAreOneDataset) {
  test::TempDir t;
  const fs::path r = t.path();
  for (const char* f : {"blocks/wing_0.vts", "blocks/wing_1.vts", "blocks/wing_2.vts",  // one dataset
                        "gap/part_0.vts", "gap/part_2.vts",                             // a gap: two
                        "alone/solo_0.vts",                                             // one piece: itself
                        "late/run_4.vts", "late/run_5.vts"}) {                          // not from 0 or 1
    write(r / f);
  }
  auto c = Catalog::scan(r);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(names(*c), (std::vector<std::string>{"alone/solo_0", "blocks/wing", "gap/part_0", "gap/part_2",
                                                 "late/run_4", "late/run_5"}))
      << joined(names(*c));
  auto wing = c->find("blocks/wing");
  ASSERT_TRUE(wing);
  EXPECT_EQ((*wing)->path.filename(), "wing_0.vts");
  ASSERT_EQ((*wing)->open.pieces.size(), 2u);
  EXPECT_EQ((*wing)->open.pieces[0].filename(), "wing_1.vts");
  EXPECT_EQ((*wing)->open.pieces[1].filename(), "wing_2.vts");
}

TEST(Catalog, CollidingNamesKeepTheirExtension) {
  test::TempDir t;
  write(t.path() / "flow.vts");
  write(t.path() / "flow.cgns");
  write(t.path() / "solo.cgns");
  auto c = Catalog::scan(t.path());
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(names(*c), (std::vector<std::string>{"flow.cgns", "flow.vts", "solo"}));
}

TEST(Catalog, DepthLimitEntriesLimitAndUnsafeNames) {
  test::TempDir t;
  write(t.path() / "a" / "b" / "c" / "deep.vts");
  write(t.path() / "top.vts");
  write(t.path() / "with space.vts");
  write(t.path() / "caf\xc3\xa9.vts");
  CatalogOptions o;
  o.maxDepth = 2;
  auto c = Catalog::scan(t.path(), o);
  ASSERT_TRUE(c);
  EXPECT_EQ(names(*c), std::vector<std::string>{"top"});
  EXPECT_TRUE(std::any_of(c->notes().begin(), c->notes().end(),
                          [](const std::string& n) { return n.find("with space") != std::string::npos; }));
  o.maxDepth = 3;
  c = Catalog::scan(t.path(), o);
  ASSERT_TRUE(c);
  EXPECT_EQ(names(*c), (std::vector<std::string>{"a/b/c/deep", "top"}));
  o.maxEntries = 1;
  c = Catalog::scan(t.path(), o);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->entries().size(), 1u);
  EXPECT_TRUE(std::any_of(c->notes().begin(), c->notes().end(),
                          [](const std::string& n) { return n.find("maxEntries") != std::string::npos; }));
}

TEST(Catalog, SymlinkOutsideRootIsNotListed) {
  test::TempDir outside, t;
  write(outside.path() / "secret.vts");
  write(outside.path() / "dir" / "more.vts");
  write(t.path() / "inside.vts");
  fs::create_symlink(outside.path() / "secret.vts", t.path() / "leak.vts");
  fs::create_directory_symlink(outside.path() / "dir", t.path() / "linkdir");
  fs::create_symlink(t.path() / "inside.vts", t.path() / "alias.vts");  // inside: listed
  fs::create_directory_symlink(t.path(), t.path() / "loop");            // a cycle: walked once
  auto c = Catalog::scan(t.path());
  ASSERT_TRUE(c) << c.error().message;
  const auto n = names(*c);
  EXPECT_TRUE(contains(n, "inside"));
  EXPECT_TRUE(contains(n, "alias"));
  EXPECT_FALSE(contains(n, "leak"));
  EXPECT_FALSE(contains(n, "linkdir/more"));
  for (const Entry& e : c->entries()) EXPECT_EQ(e.path.parent_path(), fs::canonical(t.path())) << e.name;
  EXPECT_TRUE(std::any_of(c->notes().begin(), c->notes().end(),
                          [](const std::string& s) { return s.find("outside the data root") != std::string::npos; }));
  EXPECT_FALSE(resolveInsideRoot(t.path(), "leak.vts"));
  EXPECT_FALSE(resolveInsideRoot(t.path(), "linkdir/more.vts"));
  EXPECT_FALSE(resolveInsideRoot(t.path(), "linkdir/new-file"));
  EXPECT_TRUE(resolveInsideRoot(t.path(), "alias.vts"));
}

// A file listed at the scan and swapped for a link out of the root afterwards (issue 18) is
// refused when it is next looked up, without naming where it points; a file that is gone says so.
TEST(Catalog, AFileSwappedForALinkOutOfTheRootAfterTheScanIsRefused) {
  test::TempDir outside, t;
  write(outside.path() / "secret.vts");
  write(t.path() / "inside.vts");
  write(t.path() / "gone.vts");
  auto c = Catalog::scan(t.path());
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_TRUE(c->find("inside"));
  fs::remove(t.path() / "inside.vts");
  fs::create_symlink(outside.path() / "secret.vts", t.path() / "inside.vts");
  auto swapped = c->find("inside");
  ASSERT_FALSE(swapped);
  EXPECT_EQ(swapped.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(swapped.error().message.find("inside.vts now resolves outside the data root"), std::string::npos)
      << swapped.error().message;
  EXPECT_EQ(swapped.error().message.find(outside.path().string()), std::string::npos) << "where it points is not said";
  fs::remove(t.path() / "gone.vts");
  auto gone = c->find("gone");
  ASSERT_FALSE(gone);
  EXPECT_EQ(gone.error().code, ErrorCode::NotFound);
}

TEST(Catalog, ResolveInsideRoot) {
  test::TempDir t;
  write(t.path() / "a" / "x.vts");
  const fs::path root = fs::canonical(t.path());
  auto ok = resolveInsideRoot(t.path(), "a/x.vts");
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(*ok, root / "a" / "x.vts");
  EXPECT_EQ(*resolveInsideRoot(t.path(), "a/../a/./x.vts"), root / "a" / "x.vts");
  EXPECT_EQ(*resolveInsideRoot(t.path(), "not-yet/there"), root / "not-yet" / "there");
  for (const char* bad : {"../x", "a/../../x", "/etc/passwd", "..", "a/../..", "../"}) {
    auto r = resolveInsideRoot(t.path(), bad);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument) << bad;
  }
  // A sibling whose name starts with the root's is still outside.
  const std::string sibling = "../" + root.filename().string() + "2/x";
  EXPECT_FALSE(resolveInsideRoot(t.path(), sibling));
  EXPECT_FALSE(resolveInsideRoot(t.path(), std::string_view("a\0b", 3)));
  EXPECT_FALSE(resolveInsideRoot(t.path(), "a\nb"));
  EXPECT_EQ(resolveInsideRoot(t.path() / "missing", "x").error().code, ErrorCode::NotFound);
  // Literal, already URL-decoded text: "%2e%2e" is an ordinary (odd) file name inside the root.
  auto pct = resolveInsideRoot(t.path(), "%2e%2e/x");
  ASSERT_TRUE(pct);
  EXPECT_EQ(*pct, root / "%2e%2e" / "x");
}

TEST(Catalog, FindRefusesTraversalBeforeLookup) {
  test::TempDir t;
  write(t.path() / "good.vts");
  auto c = Catalog::scan(t.path());
  ASSERT_TRUE(c);
  ASSERT_TRUE(c->find("good"));
  for (std::string_view bad : {std::string_view("../x"), std::string_view("a/../../x"), std::string_view("/etc/passwd"),
                               std::string_view(".."), std::string_view("a\\b"), std::string_view("go\0od", 5),
                               std::string_view("good\n"), std::string_view("\x7f"), std::string_view("")}) {
    auto r = c->find(bad);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument) << bad;
  }
  auto missing = c->find("%2e%2e");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::NotFound);
  EXPECT_NE(missing.error().message.find("good"), std::string::npos) << missing.error().message;
  EXPECT_EQ(c->find("a..b").error().code, ErrorCode::NotFound);  // ".." only as a component
}

TEST(Catalog, NotFoundListsAtMostTenNames) {
  test::TempDir t;
  for (int i = 0; i < 15; ++i) write(t.path() / ("d" + std::to_string(100 + i) + ".vts"));
  auto c = Catalog::scan(t.path());
  ASSERT_TRUE(c);
  ASSERT_EQ(c->entries().size(), 15u);
  auto r = c->find("nope");
  ASSERT_FALSE(r);
  const std::string& m = r.error().message;
  EXPECT_NE(m.find("d109"), std::string::npos) << m;
  EXPECT_EQ(m.find("d110"), std::string::npos) << m;
  EXPECT_NE(m.find("5 more"), std::string::npos) << m;
}

TEST(Catalog, CatalogFile) {
  test::TempDir t;
  const fs::path r = t.path();
  write(r / "fin" / "bluntfinxyz.bin");
  write(r / "fin" / "bluntfinq.bin");
  write(r / "w.cgns");
  write(r / "ignored.vts");  // a catalog file replaces discovery
  write(r / kCatalogFileName, R"({"datasets": [
    {"name": "blunt-fin", "file": "fin/bluntfinxyz.bin", "q": "fin/bluntfinq.bin",
     "description": "NASA blunt fin", "scene": {"field": "density"}},
    {"name": "wing/cgns", "file": "w.cgns", "scene": null}
  ]})");
  auto c = Catalog::scan(r);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(names(*c), (std::vector<std::string>{"blunt-fin", "wing/cgns"}));
  const Entry* fin = *c->find("blunt-fin");
  EXPECT_EQ(fin->description, "NASA blunt fin");
  EXPECT_EQ(fin->defaultScene["field"], "density");
  ASSERT_TRUE(fin->open.q);
  EXPECT_EQ(*fin->open.q, fs::canonical(r / "fin" / "bluntfinq.bin"));
  EXPECT_TRUE((*c->find("wing/cgns"))->defaultScene.is_null());
}

// Each broken catalog file is refused with a message naming the file and what is wrong.
TEST(Catalog, CatalogFileErrors) {
  struct Case {
    const char* text;
    const char* expect;  // in the message
    ErrorCode code;
  };
  const std::vector<Case> cases = {
      {"{\"datasets\": [\n  {\"name\": \"a\", }\n]}", "line 2, column 17", ErrorCode::BadData},
      {"[1, 2]", "expected an object", ErrorCode::BadData},
      {R"({"datasets": [], "extra": 1})", "unknown key \"extra\"", ErrorCode::BadData},
      {R"({"datasets": [{"name": "a", "file": "a.vts", "colour": "red"}]})", "unknown key \"colour\"",
       ErrorCode::BadData},
      {R"({"datasets": [{"name": "a", "file": "a.vts"}, {"name": "a", "file": "a.vts"}]})",
       "already used by datasets[0]", ErrorCode::InvalidArgument},
      {R"({"datasets": [{"name": "b", "file": "missing.vts"}]})", "does not exist", ErrorCode::NotFound},
      {R"({"datasets": [{"name": "b", "file": "../outside.vts"}]})", "outside the data root",
       ErrorCode::InvalidArgument},
      {R"({"datasets": [{"name": "b", "file": "/etc/passwd"}]})", "absolute", ErrorCode::InvalidArgument},
      {R"({"datasets": [{"name": "../b", "file": "a.vts"}]})", "dataset name", ErrorCode::InvalidArgument},
      {R"({"datasets": [{"name": "b"}]})", "\"file\" is missing", ErrorCode::BadData},
      {R"({"datasets": [{"name": "b", "file": "a.vts", "q": "a.vts"}]})", "bare PLOT3D grid only",
       ErrorCode::InvalidArgument},
      {R"({"datasets": [{"name": "b", "file": "a.vts", "scene": 3}]})", "\"scene\" must be", ErrorCode::BadData},
      {R"({"datasets": [{"name": 7, "file": "a.vts"}]})", "must be a string", ErrorCode::BadData},
  };
  for (const Case& k : cases) {
    test::TempDir t;
    write(t.path() / "a.vts");
    write(t.path() / kCatalogFileName, k.text);
    auto c = Catalog::scan(t.path());
    ASSERT_FALSE(c) << k.text;
    EXPECT_EQ(c.error().code, k.code) << k.text << "\n" << c.error().message;
    EXPECT_NE(c.error().message.find(kCatalogFileName), std::string::npos) << c.error().message;
    EXPECT_NE(c.error().message.find(k.expect), std::string::npos) << k.text << "\n" << c.error().message;
  }
}

TEST(Catalog, Single) {
  test::TempDir t;
  write(t.path() / "bluntfinxyz.bin");
  write(t.path() / "bluntfinq.bin");
  write(t.path() / "my data.vts");
  auto c = Catalog::single(t.path() / "bluntfinxyz.bin");
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->entries().size(), 1u);
  EXPECT_EQ(c->entries()[0].name, "bluntfin");
  EXPECT_TRUE(c->entries()[0].open.q);
  EXPECT_EQ(c->root(), fs::canonical(t.path()));
  EXPECT_TRUE(c->find("bluntfin"));
  EXPECT_EQ((*Catalog::single(t.path() / "my data.vts")).entries()[0].name, "my-data");
  EXPECT_EQ((*Catalog::single(t.path() / "my data.vts", "chosen/name")).entries()[0].name, "chosen/name");
  EXPECT_EQ(Catalog::single(t.path() / "my data.vts", "../bad").error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(Catalog::single(t.path() / "absent.vts").error().code, ErrorCode::NotFound);
  EXPECT_EQ(Catalog::single(t.path()).error().code, ErrorCode::NotFound);  // a folder
}

TEST(Catalog, ScanOfMissingRoot) {
  test::TempDir t;
  auto c = Catalog::scan(t.path() / "nope");
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().code, ErrorCode::NotFound);
}

}  // namespace
}  // namespace warpvis::catalog
