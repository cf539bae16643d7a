// PLOT3D files the test writes itself in every binary variant, read back exactly; then the same
// files truncated, bit-flipped and contradicted, which must give errors and never a crash (the
// asan preset runs this).

#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Synthetic.h>

#include "TempDir.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <random>

namespace warpvis::grid::plot3d {
namespace {

namespace fs = std::filesystem;

struct Variant {
  Encoding encoding;
  bool bigEndian;
  int realBytes;
  bool multiBlock;
  bool iblank;
};

std::string name(const Variant& v) {
  return std::string(v.encoding == Encoding::Fortran ? "Fortran" : "C") + (v.bigEndian ? "BE" : "LE") +
         (v.realBytes == 8 ? "f64" : "f32") + (v.multiBlock ? "Multi" : "Single") + (v.iblank ? "Iblank" : "");
}

// A little writer, independent of the reader: appends values in the variant's byte order.
class Writer {
 public:
  explicit Writer(const Variant& v) : mV(v) {}
  void i32(std::int32_t x) { put(x); }
  void real(double x) {
    if (mV.realBytes == 4) {
      put(static_cast<float>(x));
    } else {
      put(x);
    }
  }
  size_t beginRecord() {
    if (mV.encoding != Encoding::Fortran) return 0;
    const size_t at = mBytes.size();
    i32(0);
    return at;
  }
  void endRecord(size_t at) {
    if (mV.encoding != Encoding::Fortran) return;
    const auto len = static_cast<std::int32_t>(mBytes.size() - at - 4);
    Writer w(mV);
    w.i32(len);
    std::memcpy(&mBytes[at], w.mBytes.data(), 4);
    i32(len);
  }
  std::vector<unsigned char> mBytes;

 private:
  template <class T>
  void put(T x) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &x, sizeof(T));
    if (mV.bigEndian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
    mBytes.insert(mBytes.end(), b, b + sizeof(T));
  }
  Variant mV;
};

void writeHeader(Writer& w, const Variant& v, const std::vector<Dims>& dims, std::vector<int> extraPerBlock = {}) {
  if (v.multiBlock) {
    const size_t r = w.beginRecord();
    w.i32(static_cast<std::int32_t>(dims.size()));
    w.endRecord(r);
  }
  const size_t r = w.beginRecord();
  for (size_t b = 0; b < dims.size(); ++b) {
    w.i32(static_cast<std::int32_t>(dims[b].ni));
    w.i32(static_cast<std::int32_t>(dims[b].nj));
    w.i32(static_cast<std::int32_t>(dims[b].nk));
    if (!extraPerBlock.empty()) w.i32(extraPerBlock[b]);
  }
  w.endRecord(r);
}

// Coordinates that float32 holds exactly, so every variant reads back bit for bit.
std::vector<Zone> testZones(bool multi) {
  std::vector<Zone> zones;
  ShellSectorParams p;
  p.dims = {5, 4, 3};
  auto shell = makeShellSector(p);
  ShearedBoxParams bp;
  bp.dims = {3, 6, 2};
  auto box = makeShearedBox(bp);
  for (const Zone* z : {&*shell, &*box}) {
    std::vector<glm::dvec3> c = z->coords();
    for (glm::dvec3& node : c) {
      const float fx = static_cast<float>(node.x), fy = static_cast<float>(node.y), fz = static_cast<float>(node.z);
      node = glm::dvec3(fx, fy, fz);
    }
    zones.push_back(*Zone::create(z->name(), z->dims(), c));
    if (!multi) break;
  }
  return zones;
}

std::vector<unsigned char> gridBytes(const Variant& v, const std::vector<Zone>& zones) {
  Writer w(v);
  std::vector<Dims> dims;
  for (const Zone& z : zones) dims.push_back(z.dims());
  writeHeader(w, v, dims);
  for (const Zone& z : zones) {
    const size_t r = w.beginRecord();
    for (int a = 0; a < 3; ++a)
      for (const glm::dvec3& p : z.coords()) w.real(p[a]);
    if (v.iblank)
      for (size_t n = 0; n < z.coords().size(); ++n) w.i32(n % 7 == 0 ? 0 : 1);
    w.endRecord(r);
  }
  return w.mBytes;
}

std::vector<unsigned char> solutionBytes(const Variant& v, const std::vector<Zone>& zones) {
  Writer w(v);
  std::vector<Dims> dims;
  for (const Zone& z : zones) dims.push_back(z.dims());
  writeHeader(w, v, dims);
  for (size_t b = 0; b < zones.size(); ++b) {
    size_t r = w.beginRecord();
    for (double x : {0.5, 10.0, 1e5, 2.25 + double(b)}) w.real(x);
    w.endRecord(r);
    r = w.beginRecord();
    for (int a = 0; a < 5; ++a)
      for (size_t n = 0; n < zones[b].coords().size(); ++n) w.real(1.0 + a + 0.125 * double(n));
    w.endRecord(r);
  }
  return w.mBytes;
}

void writeFile(const fs::path& p, const std::vector<unsigned char>& bytes) {
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::vector<Variant> allVariants() {
  std::vector<Variant> out;
  for (Encoding e : {Encoding::CBinary, Encoding::Fortran})
    for (bool big : {false, true})
      for (int rb : {4, 8})
        for (bool multi : {false, true})
          for (bool ib : {false, true}) out.push_back({e, big, rb, multi, ib});
  return out;
}

class Plot3dVariantTest : public ::testing::TestWithParam<Variant> {};

TEST_P(Plot3dVariantTest, GridAndSolutionReadBackExactly) {
  const Variant v = GetParam();
  test::TempDir dir;
  const std::vector<Zone> zones = testZones(v.multiBlock);
  writeFile(dir.path() / "g.xyz", gridBytes(v, zones));
  writeFile(dir.path() / "s.q", solutionBytes(v, zones));

  auto g = readGrid(dir.path() / "g.xyz");
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->format.encoding, v.encoding);
  EXPECT_EQ(g->format.bigEndian, v.bigEndian);
  EXPECT_EQ(g->format.realBytes, v.realBytes);
  EXPECT_EQ(g->format.multiBlock, v.multiBlock);
  EXPECT_EQ(g->format.iblank, v.iblank);
  ASSERT_EQ(g->zones.size(), zones.size());
  for (size_t b = 0; b < zones.size(); ++b) {
    EXPECT_EQ(g->zones[b].dims(), zones[b].dims());
    ASSERT_EQ(g->zones[b].coords().size(), zones[b].coords().size());
    for (size_t n = 0; n < zones[b].coords().size(); ++n) {
      ASSERT_EQ(g->zones[b].coords()[n], zones[b].coords()[n]) << "block " << b << " node " << n;
    }
    EXPECT_EQ(g->zones[b].iblank().has_value(), v.iblank);
    if (v.iblank) {
      EXPECT_EQ((*g->zones[b].iblank())[7], 0);
    }
  }

  auto s = readSolution(dir.path() / "s.q", g->zones);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->format.realBytes, v.realBytes);
  for (size_t b = 0; b < zones.size(); ++b) {
    EXPECT_EQ(s->blocks[b].freestream.mach, 0.5);
    EXPECT_EQ(s->blocks[b].freestream.time, 2.25 + double(b));
    for (int a = 0; a < 5; ++a) EXPECT_EQ(s->blocks[b].q[size_t(a)][3], 1.0 + a + 0.375);
  }
}

TEST_P(Plot3dVariantTest, HintsThatContradictTheFileFail) {
  const Variant v = GetParam();
  test::TempDir dir;
  writeFile(dir.path() / "g.xyz", gridBytes(v, testZones(v.multiBlock)));
  Options o;
  o.hints.bigEndian = !v.bigEndian;
  auto g = readGrid(dir.path() / "g.xyz", o);
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().message.find("not a readable PLOT3D grid file in any layout the hints allow"), std::string::npos)
      << g.error().message;
}

TEST_P(Plot3dVariantTest, EveryTruncationIsAnErrorNotACrash) {
  const Variant v = GetParam();
  test::TempDir dir;
  const std::vector<unsigned char> full = gridBytes(v, testZones(v.multiBlock));
  for (size_t cut = 0; cut < full.size(); cut += std::max<size_t>(1, full.size() / 97)) {
    writeFile(dir.path() / "t.xyz", {full.begin(), full.begin() + long(cut)});
    auto g = readGrid(dir.path() / "t.xyz");
    EXPECT_FALSE(g) << "a file cut to " << cut << " of " << full.size() << " bytes was accepted";
  }
}

TEST_P(Plot3dVariantTest, BitFlipsNeverCrash) {
  const Variant v = GetParam();
  test::TempDir dir;
  const std::vector<Zone> zones = testZones(v.multiBlock);
  const std::vector<unsigned char> grid = gridBytes(v, zones);
  const std::vector<unsigned char> q = solutionBytes(v, zones);
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<unsigned char> g = grid, s = q;
    // Flip bits in the first 64 bytes (headers, markers) and anywhere else.
    for (int f = 0; f < 3; ++f) {
      g[rng() % std::min<size_t>(64, g.size())] ^= static_cast<unsigned char>(1u << (rng() % 8));
      s[rng() % s.size()] ^= static_cast<unsigned char>(1u << (rng() % 8));
    }
    writeFile(dir.path() / "f.xyz", g);
    writeFile(dir.path() / "f.q", s);
    auto rg = readGrid(dir.path() / "f.xyz");  // may succeed (a flipped coordinate bit) or fail
    if (rg) {
      for (const Zone& z : rg->zones) EXPECT_EQ(z.coords().size(), static_cast<size_t>(z.dims().nodes()));
    }
    auto rs = readSolution(dir.path() / "f.q", zones);
    if (rs) {
      for (const SolutionBlock& b : rs->blocks) EXPECT_EQ(b.q[4].size(), static_cast<size_t>(b.dims.nodes()));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(All, Plot3dVariantTest, ::testing::ValuesIn(allVariants()),
                         [](const auto& p) { return name(p.param); });

TEST(Plot3dBadInputTest, MismatchedRecordMarkersAreNamed) {
  const Variant v{Encoding::Fortran, false, 4, false, false};
  test::TempDir dir;
  std::vector<unsigned char> bytes = gridBytes(v, testZones(false));
  bytes[bytes.size() - 4] ^= 0x01;  // the last closing marker no longer matches
  writeFile(dir.path() / "m.xyz", bytes);
  Options o;
  o.hints.encoding = Encoding::Fortran;
  o.hints.bigEndian = false;
  o.hints.multiBlock = false;
  auto g = readGrid(dir.path() / "m.xyz", o);
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().message.find("the record marker after block 0 is"), std::string::npos) << g.error().message;
}

TEST(Plot3dBadInputTest, NonZeroBytesAfterTheQArraysAreRefused) {
  const Variant v{Encoding::CBinary, true, 4, false, false};
  test::TempDir dir;
  const std::vector<Zone> zones = testZones(false);
  std::vector<unsigned char> q = solutionBytes(v, zones);
  q.insert(q.end(), 16, 0);  // zero padding is fine …
  writeFile(dir.path() / "pad.q", q);
  EXPECT_TRUE(readSolution(dir.path() / "pad.q", zones));
  q.back() = 7;  // … anything else is not
  writeFile(dir.path() / "junk.q", q);
  auto s = readSolution(dir.path() / "junk.q", zones);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("not zero padding"), std::string::npos) << s.error().message;
}

TEST(Plot3dBadInputTest, NanCoordinatesNameTheNode) {
  const Variant v{Encoding::CBinary, false, 8, false, false};
  test::TempDir dir;
  std::vector<unsigned char> bytes = gridBytes(v, testZones(false));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(&bytes[12 + 8 * 9], &nan, 8);  // x of node 9
  writeFile(dir.path() / "nan.xyz", bytes);
  auto g = readGrid(dir.path() / "nan.xyz");
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().message.find("node 9 has a non-finite coordinate"), std::string::npos) << g.error().message;
}

TEST(Plot3dBadInputTest, FileSizeLimitIsEnforced) {
  test::TempDir dir;
  writeFile(dir.path() / "g.xyz", gridBytes({Encoding::CBinary, false, 4, false, false}, testZones(false)));
  Options o;
  o.maxFileBytes = 100;
  auto g = readGrid(dir.path() / "g.xyz", o);
  ASSERT_FALSE(g);
  EXPECT_EQ(g.error().code, ErrorCode::LimitExceeded);
}

TEST(Plot3dBadInputTest, MissingFileIsNotFound) {
  auto g = readGrid("/nonexistent/grid.xyz");
  ASSERT_FALSE(g);
  EXPECT_EQ(g.error().code, ErrorCode::NotFound);
  EXPECT_NE(g.error().message.find("/nonexistent/grid.xyz"), std::string::npos);
}

TEST(Plot3dBadInputTest, AsciiGarbageIsNamed) {
  test::TempDir dir;
  std::ofstream(dir.path() / "a.xyz") << "2 3 3\n1.0 2.0 x\n";
  auto g = readGrid(dir.path() / "a.xyz", Options{FormatHints{Encoding::Ascii, {}, {}, {}, {}}});
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().message.find("not a number"), std::string::npos) << g.error().message;
}

}  // namespace
}  // namespace warpvis::grid::plot3d
