// What the fuzzers of tests/fuzz found (issue 18), each kept as a test that failed before its fix.

#include <warpvis/catalog/Catalog.h>
#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Plot3dMeta.h>
#include <warpvis/grid/RawDataset.h>

#include "TempDir.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <vector>

namespace warpvis::grid {
namespace {

void writeInts(const std::filesystem::path& p, const std::vector<std::int32_t>& ints, std::size_t extraBytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(ints.data()), static_cast<std::streamsize>(ints.size() * 4));
  out << std::string(extraBytes, '\0');
}

// A C-binary single-block grid header of 2^24 x 2^24 x 2^12 nodes: the byte count checked
// against the file (nodes x 12) overflowed int64 (UBSan: signed overflow in explainPayload).
TEST(FuzzFindingsTest, AGridHeaderOfAbsurdDimensionsIsRefusedNotOverflowed) {
  test::TempDir dir;
  writeInts(dir.path() / "g.xyz", {1 << 24, 1 << 24, 1 << 12}, 96);
  auto g = plot3d::readGrid(dir.path() / "g.xyz");
  ASSERT_FALSE(g);
  EXPECT_EQ(g.error().code, ErrorCode::BadData);
  // Many blocks whose node count sums past int64.
  std::vector<std::int32_t> multi{4096};
  for (int b = 0; b < 4096; ++b) multi.insert(multi.end(), {1 << 24, 1 << 24, 1 << 10});
  writeInts(dir.path() / "m.xyz", multi, 96);
  auto m = plot3d::readGrid(dir.path() / "m.xyz");
  ASSERT_FALSE(m);
  // ASCII, the same absurd block.
  std::ofstream(dir.path() / "a.xyz") << "16777216 16777216 16777216\n1 2 3\n";
  EXPECT_FALSE(plot3d::readGrid(dir.path() / "a.xyz"));
}

// An ASCII grid's iblank token that is no int32 (-inf, from -1e999) was cast to int: undefined (UBSan),
// and without the sanitizer a garbage iblank.
TEST(FuzzFindingsTest, AnAsciiIblankThatIsNoIntegerIsRefused) {
  test::TempDir dir;
  std::string text = "2 2 2\n";
  for (int a = 0; a < 3; ++a)
    for (int n = 0; n < 8; ++n) text += std::to_string((n >> a) & 1) + " ";
  const std::string good = text + "1 1 1 1 1 1 1 1\n";
  std::ofstream(dir.path() / "good.xyz") << good;
  auto g = plot3d::readGrid(dir.path() / "good.xyz");
  ASSERT_TRUE(g) << g.error().message;  // the same grid with integer iblanks reads
  EXPECT_TRUE(g->format.iblank);
  for (const char* bad : {"-1e999", "1e300", "0.5"}) {  // -1e999 reads as -inf
    std::ofstream(dir.path() / "bad.xyz") << text + "1 1 1 1 1 1 1 " + bad + "\n";
    auto b = plot3d::readGrid(dir.path() / "bad.xyz");
    ASSERT_FALSE(b) << bad;
    EXPECT_NE(b.error().message.find("is not an integer"), std::string::npos) << b.error().message;
  }
}

// A number out of double's range in a JSON descriptor or catalog file threw nlohmann's
// out_of_range, which nothing caught: the process ended (a daemon at its catalog scan).
TEST(FuzzFindingsTest, ANumberOutOfRangeInAJsonFileIsBadDataNotACrash) {
  test::TempDir dir;
  std::ofstream(dir.path() / "d.p3d") << R"({"filenames": [1e999]})";
  auto meta = plot3d::readMeta(dir.path() / "d.p3d");
  ASSERT_FALSE(meta);
  EXPECT_EQ(meta.error().code, ErrorCode::BadData);
  std::ofstream(dir.path() / "r.json") << R"({"format": "warpvis-raw", "version": 1e999})";
  auto raw = RawDataset::open(dir.path() / "r.json");
  ASSERT_FALSE(raw);
  EXPECT_EQ(raw.error().code, ErrorCode::BadData);
  std::ofstream(dir.path() / catalog::kCatalogFileName) << R"({"datasets": [{"name": "a", "scale": -1e999}]})";
  auto c = catalog::Catalog::scan(dir.path());
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("invalid JSON"), std::string::npos) << c.error().message;
}

}  // namespace
}  // namespace warpvis::grid
