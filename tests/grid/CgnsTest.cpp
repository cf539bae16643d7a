// CGNS reader: the real files of ../shared/data checked against the numbers in their READMEs
// (and the delta wing against its PLOT3D copy, value for value), small files the test writes
// itself with libcgns whose cell-centred values are linear so that node averages are known
// exactly, moving grids (deforming and rigid) whose positions are known in closed form, and
// broken files (truncated, garbage, 2D, incomplete) that must give errors.

#include <warpvis/dataset/Dataset.h>
#include <warpvis/grid/Cgns.h>
#include <warpvis/grid/Plot3d.h>

#include "CgnsSeriesWrite.h"
#include "SharedData.h"
#include "TempDir.h"

#include <glm/common.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cgnslib.h>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <thread>
#include <zlib.h>

#if defined(__SANITIZE_ADDRESS__)
#define WARPVIS_CGNS_TEST_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WARPVIS_CGNS_TEST_LSAN 1
#endif
#endif
#ifdef WARPVIS_CGNS_TEST_LSAN
#include <sanitizer/lsan_interface.h>
#endif

namespace warpvis::grid::cgns {
namespace {

namespace fs = std::filesystem;

// --- Helpers for the READMEs' numbers ----------------------------------------------------------

// Half a unit of the last digit the README prints ("1.654392": 5e-7, "-1.2": 0.05). A
// printed 0 is exact.
double printedTolerance(const std::string& printed) {
  const double v = std::strtod(printed.c_str(), nullptr);
  if (v == 0.0) return 0.0;
  const std::string mantissa = printed.substr(0, printed.find_first_of("eE"));
  int significant = 0;
  bool leading = true;
  for (char c : mantissa) {
    if (c < '0' || c > '9') continue;
    if (leading && c == '0') continue;
    leading = false;
    ++significant;
  }
  return 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(v))) - significant + 1);
}

void expectPrinted(double actual, const std::string& printed, const std::string& what) {
  const double expected = std::strtod(printed.c_str(), nullptr);
  EXPECT_NEAR(actual, expected, printedTolerance(printed)) << what << " (README: " << printed << ")";
}

std::pair<double, double> range(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return {*lo, *hi};
}

Aabb boundsOf(const std::vector<Zone>& zones) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Aabb box{glm::dvec3(inf), glm::dvec3(-inf)};
  for (const Zone& z : zones) {
    box.lo = glm::min(box.lo, z.bounds().lo);
    box.hi = glm::max(box.hi, z.bounds().hi);
  }
  return box;
}

void expectBox(const Aabb& box, const std::array<std::string, 3>& lo, const std::array<std::string, 3>& hi) {
  for (int a = 0; a < 3; ++a) {
    expectPrinted(box.lo[a], lo[static_cast<size_t>(a)], "bounding box low, axis " + std::to_string(a));
    expectPrinted(box.hi[a], hi[static_cast<size_t>(a)], "bounding box high, axis " + std::to_string(a));
  }
}

const Field* findField(const ZoneSolution& zs, const std::string& name) {
  for (const Field& f : zs.fields)
    if (f.name == name) return &f;
  return nullptr;
}

std::vector<std::string> fieldNames(const ZoneSolution& zs) {
  std::vector<std::string> names;
  for (const Field& f : zs.fields) names.push_back(f.name);
  return names;
}

// Range of one field over every zone of a step.
std::pair<double, double> fieldRange(const Step& step, const std::string& name) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::pair<double, double> r{inf, -inf};
  for (const ZoneSolution& zs : step.zones) {
    const Field* f = findField(zs, name);
    EXPECT_NE(f, nullptr) << name << " missing in solution " << zs.solutionName;
    if (f == nullptr) continue;
    const auto [lo, hi] = range(f->values);
    r = {std::min(r.first, lo), std::max(r.second, hi)};
  }
  return r;
}

// The READMEs give ranges of the stored (cell) values; node averages of them lie inside.
void expectWithin(const std::pair<double, double>& r, const std::string& lo, const std::string& hi,
                  const std::string& what) {
  EXPECT_GE(r.first, std::strtod(lo.c_str(), nullptr) - printedTolerance(lo)) << what;
  EXPECT_LE(r.second, std::strtod(hi.c_str(), nullptr) + printedTolerance(hi)) << what;
}

bool hasNoteContaining(const CgnsFile& f, const std::string& text) {
  return std::any_of(f.notes.begin(), f.notes.end(), [&](const std::string& n) { return n.find(text) != n.npos; });
}

std::int64_t totalNodes(const CgnsFile& f) {
  std::int64_t n = 0;
  for (const Zone& z : f.zones) n += z.dims().nodes();
  return n;
}

const Zone* findZone(const CgnsFile& f, const std::string& name) {
  for (const Zone& z : f.zones)
    if (z.name() == name) return &z;
  return nullptr;
}

// Inflates a .gz with zlib, independently of the reader.
std::vector<char> gunzip(const fs::path& gz) {
  std::vector<char> out;
  gzFile in = gzopen(gz.c_str(), "rb");
  if (in == nullptr) return out;
  std::vector<char> buf(1 << 16);
  for (int n; (n = gzread(in, buf.data(), static_cast<unsigned>(buf.size()))) > 0;)
    out.insert(out.end(), buf.begin(), buf.begin() + n);
  gzclose(in);
  return out;
}

void writeBytes(const fs::path& path, const char* data, size_t size) {
  std::ofstream out(path, std::ios::binary);
  out.write(data, static_cast<std::streamsize>(size));
}

std::vector<char> readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// --- Real data --------------------------------------------------------------------------------

TEST(CgnsRealDataTest, DeltaWingVertexSolution) {
  WARPVIS_SHARED_DATA(path, "delta-wing/delta_vertex.cgns.gz");
  auto f = readCgns(path);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->baseName, "Base");
  ASSERT_EQ(f->zones.size(), 1u);
  EXPECT_EQ(f->zones[0].name(), "Zone1");
  EXPECT_EQ(f->zones[0].dims(), (Dims{37, 65, 65}));
  expectBox(f->zones[0].bounds(), {"-0.8", "-5.675e-15", "-1.654392"}, {"1.8", "1.654392", "1.772322"});

  ASSERT_EQ(f->steps.size(), 1u);
  EXPECT_EQ(f->steps[0].time, 0.0);
  ASSERT_EQ(f->steps[0].zones.size(), 1u);
  const ZoneSolution& zs = f->steps[0].zones[0];
  EXPECT_EQ(zs.solutionName, "FlowSolution");
  EXPECT_EQ(fieldNames(zs),
            (std::vector<std::string>{"Density", "MomentumX", "MomentumY", "MomentumZ", "EnergyStagnationDensity"}));
  for (const Field& fld : zs.fields) {
    EXPECT_EQ(fld.location, Location::Vertex) << fld.name;
    EXPECT_FALSE(fld.averagedToNodes) << fld.name;
    EXPECT_EQ(fld.values.size(), 156325u) << fld.name;
  }
  const std::map<std::string, std::pair<std::string, std::string>> readme{
      {"Density", {"0.864386", "1.016187"}},
      {"MomentumX", {"-0.00302648", "0.411652"}},
      {"MomentumY", {"-0.195831", "0.332269"}},
      {"MomentumZ", {"-0.191791", "0.310682"}},
      {"EnergyStagnationDensity", {"1.571331", "1.856045"}}};
  for (const auto& [name, r] : readme) {
    const auto [lo, hi] = fieldRange(f->steps[0], name);
    expectPrinted(lo, r.first, name + " min");
    expectPrinted(hi, r.second, name + " max");
  }
}

// The README says plot3d/ holds the very same float32 numbers: so equality is exact.
TEST(CgnsRealDataTest, DeltaWingEqualsItsPlot3dCopy) {
  WARPVIS_SHARED_DATA(path, "delta-wing/delta_vertex.cgns.gz");
  WARPVIS_SHARED_DATA(xyz, "delta-wing/plot3d/deltaxyz.bin");
  WARPVIS_SHARED_DATA(q, "delta-wing/plot3d/deltaq.bin");
  auto f = readCgns(path);
  ASSERT_TRUE(f) << f.error().message;
  auto g = plot3d::readGrid(xyz);
  ASSERT_TRUE(g) << g.error().message;
  auto s = plot3d::readSolution(q, g->zones);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(g->zones.size(), 1u);
  ASSERT_EQ(f->zones[0].dims(), g->zones[0].dims());
  EXPECT_TRUE(f->zones[0].coords() == g->zones[0].coords());
  const char* names[5] = {"Density", "MomentumX", "MomentumY", "MomentumZ", "EnergyStagnationDensity"};
  for (size_t v = 0; v < 5; ++v) {
    const Field* fld = findField(f->steps[0].zones[0], names[v]);
    ASSERT_NE(fld, nullptr) << names[v];
    EXPECT_TRUE(fld->values == s->blocks[0].q[v]) << names[v];
  }
}

void checkChannel(const CgnsFile& f) {
  EXPECT_EQ(f.baseName, "SQNZ");
  ASSERT_EQ(f.zones.size(), 12u);
  const std::map<std::string, Dims> dims{
      {"dom1_1_1_1", {15, 9, 9}}, {"dom1_2_1_1", {15, 9, 9}}, {"dom1_1_2_1", {15, 9, 9}}, {"dom1_2_2_1", {15, 9, 9}},
      {"dom1_1_1_2", {15, 9, 9}}, {"dom1_2_1_2", {15, 9, 9}}, {"dom1_1_2_2", {15, 9, 9}}, {"dom1_2_2_2", {15, 9, 9}},
      {"dom1_3_1_1", {17, 9, 9}}, {"dom1_3_2_1", {17, 9, 9}}, {"dom1_3_1_2", {17, 9, 9}}, {"dom1_3_2_2", {17, 9, 9}}};
  for (const auto& [name, d] : dims) {
    const Zone* z = findZone(f, name);
    ASSERT_NE(z, nullptr) << name;
    EXPECT_EQ(z->dims(), d) << name;
    EXPECT_TRUE(hasNoteContaining(f, "zone '" + name + "' solution 'sol_1': cell-centred fields averaged to nodes"))
        << name;
  }
  EXPECT_EQ(totalNodes(f), 15228);
  expectBox(boundsOf(f.zones), {"-1.2", "0", "0"}, {"1.0", "1.0", "1.0"});

  ASSERT_EQ(f.steps.size(), 1u);  // no BaseIterativeData: the one FlowSolution_t is the step
  EXPECT_EQ(f.steps[0].time, 0.0);
  ASSERT_EQ(f.steps[0].zones.size(), 12u);
  for (size_t z = 0; z < 12; ++z) {
    const ZoneSolution& zs = f.steps[0].zones[z];
    EXPECT_EQ(zs.solutionName, "sol_1");
    EXPECT_EQ(fieldNames(zs),
              (std::vector<std::string>{"Density", "MomentumX", "MomentumY", "MomentumZ", "EnergyStagnationDensity"}));
    for (const Field& fld : zs.fields) {
      EXPECT_EQ(fld.location, Location::CellCenter);
      EXPECT_TRUE(fld.averagedToNodes);
      EXPECT_EQ(static_cast<std::int64_t>(fld.values.size()), f.zones[z].dims().nodes());
    }
  }
  expectWithin(fieldRange(f.steps[0], "Density"), "0.160092", "0.973551", "Density");
  expectWithin(fieldRange(f.steps[0], "MomentumX"), "0.22479", "0.580965", "MomentumX");
  expectWithin(fieldRange(f.steps[0], "MomentumY"), "-0.108587", "0.106792", "MomentumY");
  expectWithin(fieldRange(f.steps[0], "MomentumZ"), "-0.108587", "0.106792", "MomentumZ");
  expectWithin(fieldRange(f.steps[0], "EnergyStagnationDensity"), "0.341461", "1.76738", "EnergyStagnationDensity");
}

TEST(CgnsRealDataTest, ConstrictingChannelHdf5) {
  WARPVIS_SHARED_DATA(path, "constricting-channel-cgns/sqnz_s.hdf.cgns.gz");
  auto f = readCgns(path);
  ASSERT_TRUE(f) << f.error().message;
  checkChannel(*f);
}

TEST(CgnsRealDataTest, ConstrictingChannelAdfEqualsHdf5) {
  WARPVIS_SHARED_DATA(hdfPath, "constricting-channel-cgns/sqnz_s.hdf.cgns.gz");
  WARPVIS_SHARED_DATA(adfPath, "constricting-channel-cgns/sqnz_s.adf.cgns.gz");
  auto hdf = readCgns(hdfPath);
  ASSERT_TRUE(hdf) << hdf.error().message;
  auto adf = readCgns(adfPath);
  ASSERT_TRUE(adf) << adf.error().message;
  checkChannel(*adf);
  ASSERT_EQ(adf->zones.size(), hdf->zones.size());
  ASSERT_EQ(adf->steps.size(), hdf->steps.size());
  for (size_t z = 0; z < adf->zones.size(); ++z) {
    const Zone* h = findZone(*hdf, adf->zones[z].name());
    ASSERT_NE(h, nullptr) << adf->zones[z].name();
    EXPECT_TRUE(adf->zones[z].coords() == h->coords()) << adf->zones[z].name();
    const auto hz = static_cast<size_t>(h - hdf->zones.data());
    const ZoneSolution& a = adf->steps[0].zones[z];
    const ZoneSolution& b = hdf->steps[0].zones[hz];
    ASSERT_EQ(fieldNames(a), fieldNames(b));
    for (size_t v = 0; v < a.fields.size(); ++v)
      EXPECT_TRUE(a.fields[v].values == b.fields[v].values) << adf->zones[z].name() << " " << a.fields[v].name;
  }
}

// Reads one raw cell array of the airfoil (rind included) with libcgns, to check the corners.
std::vector<double> rawAirfoilCells(const fs::path& cgnsFile, int zone, const char* fieldName,
                                    std::vector<cgsize_t>& dims) {
  std::vector<double> v;
  int fn = 0;
  if (cg_open(cgnsFile.c_str(), CG_MODE_READ, &fn) != CG_OK) return v;
  int nfields = 0;
  if (cg_goto(fn, 1, "Zone_t", zone, "FlowSolution_t", 1, "end") == CG_OK && cg_narrays(&nfields) == CG_OK) {
    for (int a = 1; a <= nfields; ++a) {
      char name[33] = {};
      CGNS_ENUMT(DataType_t) type;
      int ndim = 0;
      cgsize_t d[3] = {};
      cg_array_info(a, name, &type, &ndim, d);
      if (std::strcmp(name, fieldName) != 0 || ndim != 3) continue;
      dims.assign(d, d + 3);
      v.resize(static_cast<size_t>(d[0] * d[1] * d[2]));
      cg_array_read_as(a, CGNS_ENUMV(RealDouble), v.data());
    }
  }
  cg_close(fn);
  return v;
}

TEST(CgnsRealDataTest, MultiElementAirfoilRindCells) {
  WARPVIS_SHARED_DATA(path, "multielement-airfoil-cgns/multi_hdf5.cgns.gz");
  auto f = readCgns(path);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->baseName, "Base");
  ASSERT_EQ(f->zones.size(), 4u);
  const Dims dims[4] = {{2, 123, 25}, {2, 275, 45}, {2, 289, 29}, {2, 321, 17}};
  for (size_t z = 0; z < 4; ++z) {
    const std::string name = "Zone   " + std::to_string(z + 1);  // CFL3D pads the names
    EXPECT_EQ(f->zones[z].name(), name);
    EXPECT_EQ(f->zones[z].dims(), dims[z]) << name;
    EXPECT_TRUE(hasNoteContaining(f.value(), "zone '" + name +
                                                 "' solution 'FlowSolution': cell-centred fields "
                                                 "averaged to nodes (rind [0,0,1,1,1,1]"))
        << name;
  }
  EXPECT_EQ(totalNodes(*f), 58576);
  expectBox(boundsOf(f->zones), {"-10", "-1", "-10.0001"}, {"10", "0", "10.0035"});

  ASSERT_EQ(f->steps.size(), 1u);  // BaseIterativeData: 1 step, TimeValues 0
  EXPECT_EQ(f->steps[0].time, 0.0);
  const Step& step = f->steps[0];
  ASSERT_EQ(step.zones.size(), 4u);
  for (const ZoneSolution& zs : step.zones) {
    EXPECT_EQ(zs.solutionName, "FlowSolution");
    EXPECT_EQ(fieldNames(zs),
              (std::vector<std::string>{"Density", "MomentumX", "MomentumY", "MomentumZ", "EnergyStagnationDensity",
                                        "ViscosityEddy", "TurbulentDistance", "TurbulentSANuTilde"}));
    for (const Field& fld : zs.fields) EXPECT_TRUE(fld.averagedToNodes && fld.location == Location::CellCenter);
  }
  expectWithin(fieldRange(step, "Density"), "0.706337", "1.01972", "Density");
  expectWithin(fieldRange(step, "MomentumX"), "-0.325868", "0.417807", "MomentumX");
  EXPECT_EQ(fieldRange(step, "MomentumY"), (std::pair{0.0, 0.0}));
  expectWithin(fieldRange(step, "MomentumZ"), "-0.106331", "0.546708", "MomentumZ");
  expectWithin(fieldRange(step, "EnergyStagnationDensity"), "1.2396", "1.83768", "EnergyStagnationDensity");
  expectWithin(fieldRange(step, "ViscosityEddy"), "0", "0.000789159", "ViscosityEddy");
  expectWithin(fieldRange(step, "TurbulentDistance"), "1.10838e-06", "12.4985", "TurbulentDistance");
  expectWithin(fieldRange(step, "TurbulentSANuTilde"), "-2.19956e-08", "0.000793816", "TurbulentSANuTilde");

  // Zone 1's Density is stored as 1 x 124 x 26 (122 x 24 cells plus a rind layer on each side
  // in j and k). Corner nodes must average the 2 x 2 cells around them, rind included.
  test::TempDir dir;
  const std::vector<char> bytes = gunzip(path);
  ASSERT_FALSE(bytes.empty());
  writeBytes(dir.path() / "multi.cgns", bytes.data(), bytes.size());
  std::vector<cgsize_t> rd;
  const std::vector<double> raw = rawAirfoilCells(dir.path() / "multi.cgns", 1, "Density", rd);
  ASSERT_EQ(rd, (std::vector<cgsize_t>{1, 124, 26}));
  auto cell = [&](cgsize_t j, cgsize_t k) { return raw[static_cast<size_t>(j + 124 * k)]; };
  const Field* density = findField(step.zones[0], "Density");
  ASSERT_NE(density, nullptr);
  const Dims& d = f->zones[0].dims();
  auto node = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return density->values[static_cast<size_t>(d.index(i, j, k))];
  };
  const double low = (cell(0, 0) + cell(1, 0) + cell(0, 1) + cell(1, 1)) / 4.0;
  const double high = (cell(122, 24) + cell(123, 24) + cell(122, 25) + cell(123, 25)) / 4.0;
  const double mid = (cell(60, 10) + cell(61, 10) + cell(60, 11) + cell(61, 11)) / 4.0;
  EXPECT_DOUBLE_EQ(node(0, 0, 0), low);
  EXPECT_DOUBLE_EQ(node(1, 0, 0), low);  // one cell across i: both i planes see it
  EXPECT_DOUBLE_EQ(node(1, 122, 24), high);
  EXPECT_DOUBLE_EQ(node(0, 60, 10), mid);
}

TEST(CgnsRealDataTest, ButterflyGridOnly) {
  WARPVIS_SHARED_DATA(path, "butterfly-5blocks-cgns/5blocks.cgns.gz");
  auto f = readCgns(path);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->baseName, "BASE#1");
  ASSERT_EQ(f->zones.size(), 5u);
  const Dims dims[5] = {{4, 4, 10}, {4, 4, 10}, {4, 4, 10}, {7, 10, 10}, {16, 9, 10}};
  for (size_t z = 0; z < 5; ++z) {
    EXPECT_EQ(f->zones[z].name(), "domain." + std::to_string(z + 1));
    EXPECT_EQ(f->zones[z].dims(), dims[z]);
  }
  EXPECT_EQ(totalNodes(*f), 2620);
  expectBox(boundsOf(f->zones), {"-305.841", "-321.293", "-1.64e-11"}, {"342.527", "56", "217.179"});
  EXPECT_TRUE(f->steps.empty());
}

// libcgns is not thread-safe; the reader serialises it, so parallel reads must all succeed.
TEST(CgnsRealDataTest, ParallelReads) {
  WARPVIS_SHARED_DATA(path, "butterfly-5blocks-cgns/5blocks.cgns.gz");
  std::vector<int> ok(6, 0);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < ok.size(); ++t) {
    threads.emplace_back([&, t] {
      auto f = readCgns(path);
      ok[t] = f && f->zones.size() == 5 && totalNodes(*f) == 2620;
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(std::count(ok.begin(), ok.end(), 1), 6);
}

// --- Files written here -----------------------------------------------------------------------

#define CG_CHECK(call) ASSERT_EQ((call), CG_OK) << #call << ": " << cg_get_error()

// The linear function of the analytic tests, at grid coordinates (x, y, z). With x, y, z
// multiples of 0.5 every value, sum of 8 values and their mean is exact in double.
double linear(double x, double y, double z) {
  return 1.0 + 2.0 * x + 3.0 * y + 5.0 * z;
}

constexpr int kNi = 5, kNj = 4, kNk = 3;

// A CGNS file with one uniform zone (node (i,j,k) at (i,j,k)) and what `addSolutions` writes.
void writeUniformFile(const fs::path& path, const std::function<void(int fn, int b, int z)>& addSolutions,
                      bool withZ = true) {
  int fn = 0, b = 0, z = 0, c = 0;
  CG_CHECK(cg_open(path.c_str(), CG_MODE_WRITE, &fn));
  CG_CHECK(cg_base_write(fn, "Analytic", 3, 3, &b));
  cgsize_t size[9] = {kNi, kNj, kNk, kNi - 1, kNj - 1, kNk - 1, 0, 0, 0};
  CG_CHECK(cg_zone_write(fn, b, "box", size, CGNS_ENUMV(Structured), &z));
  std::vector<double> x, y, zz;
  for (int k = 0; k < kNk; ++k)
    for (int j = 0; j < kNj; ++j)
      for (int i = 0; i < kNi; ++i) {
        x.push_back(i);
        y.push_back(j);
        zz.push_back(k);
      }
  CG_CHECK(cg_coord_write(fn, b, z, CGNS_ENUMV(RealDouble), "CoordinateX", x.data(), &c));
  CG_CHECK(cg_coord_write(fn, b, z, CGNS_ENUMV(RealDouble), "CoordinateY", y.data(), &c));
  if (withZ) {
    CG_CHECK(cg_coord_write(fn, b, z, CGNS_ENUMV(RealDouble), "CoordinateZ", zz.data(), &c));
  }
  if (addSolutions) addSolutions(fn, b, z);
  CG_CHECK(cg_close(fn));
}

// A cell-centred solution of `linear` at the cell centres, with `rind` layers (CGNS order
// imin, imax, jmin, jmax, kmin, kmax) filled with the linear function's continuation.
void writeCellSolution(int fn, int b, int z, const char* name, const std::array<int, 6>& rind) {
  int s = 0, fld = 0;
  CG_CHECK(cg_sol_write(fn, b, z, name, CGNS_ENUMV(CellCenter), &s));
  if (rind != std::array<int, 6>{}) {
    CG_CHECK(cg_goto(fn, b, "Zone_t", z, "FlowSolution_t", s, "end"));
    std::array<int, 6> r = rind;
    CG_CHECK(cg_rind_write(r.data()));
  }
  std::vector<double> v;
  for (int k = -rind[4]; k < kNk - 1 + rind[5]; ++k)
    for (int j = -rind[2]; j < kNj - 1 + rind[3]; ++j)
      for (int i = -rind[0]; i < kNi - 1 + rind[1]; ++i) v.push_back(linear(i + 0.5, j + 0.5, k + 0.5));
  CG_CHECK(cg_field_write(fn, b, z, s, CGNS_ENUMV(RealDouble), "Linear", v.data(), &fld));
}

void writeVertexSolution(int fn, int b, int z, const char* name, double offset) {
  int s = 0, fld = 0;
  CG_CHECK(cg_sol_write(fn, b, z, name, CGNS_ENUMV(Vertex), &s));
  std::vector<float> v;
  for (int k = 0; k < kNk; ++k)
    for (int j = 0; j < kNj; ++j)
      for (int i = 0; i < kNi; ++i) v.push_back(static_cast<float>(linear(i, j, k) + offset));
  CG_CHECK(cg_field_write(fn, b, z, s, CGNS_ENUMV(RealSingle), "Linear", v.data(), &fld));
}

// What node (i,j,k) must hold: along each axis, the mean position of the cells it averages.
// A side with a rind layer gives the node its own position; one without, the nearest centre.
double expectedNode(std::int64_t i, std::int64_t j, std::int64_t k, const std::array<int, 6>& rind) {
  auto axis = [](std::int64_t p, std::int64_t n, int lo, int hi) {
    if (p == 0 && lo == 0) return 0.5;
    if (p == n - 1 && hi == 0) return static_cast<double>(n) - 1.5;
    return static_cast<double>(p);
  };
  return linear(axis(i, kNi, rind[0], rind[1]), axis(j, kNj, rind[2], rind[3]), axis(k, kNk, rind[4], rind[5]));
}

void expectLinearNodes(const Field& f, const Dims& d, const std::array<int, 6>& rind) {
  ASSERT_EQ(static_cast<std::int64_t>(f.values.size()), d.nodes());
  for (std::int64_t k = 0; k < d.nk; ++k)
    for (std::int64_t j = 0; j < d.nj; ++j)
      for (std::int64_t i = 0; i < d.ni; ++i)
        EXPECT_EQ(f.values[static_cast<size_t>(d.index(i, j, k))], expectedNode(i, j, k, rind))
            << "node " << i << "," << j << "," << k;
}

TEST(CgnsWrittenTest, CellCentredLinearFieldAveragesExactly) {
  test::TempDir dir;
  const fs::path path = dir.path() / "linear.cgns";
  const std::array<int, 6> none{}, ghost{0, 1, 1, 0, 2, 1};
  writeUniformFile(path, [&](int fn, int b, int z) {
    writeCellSolution(fn, b, z, "plain", none);
    writeCellSolution(fn, b, z, "ghost", ghost);
    writeVertexSolution(fn, b, z, "nodes", 0.0);
  });
  auto f = readCgns(path);
  ASSERT_TRUE(f) << f.error().message;
  ASSERT_EQ(f->zones.size(), 1u);
  const Dims& d = f->zones[0].dims();
  EXPECT_EQ(d, (Dims{kNi, kNj, kNk}));
  EXPECT_EQ(f->zones[0].bounds().lo, glm::dvec3(0.0));
  EXPECT_EQ(f->zones[0].bounds().hi, glm::dvec3(kNi - 1, kNj - 1, kNk - 1));

  // Three FlowSolution_t and no iterative data: three steps at times 0, 1, 2.
  ASSERT_EQ(f->steps.size(), 3u);
  EXPECT_TRUE(hasNoteContaining(*f, "3 FlowSolution_t nodes per zone without iterative data"));
  const char* names[3] = {"plain", "ghost", "nodes"};
  for (size_t s = 0; s < 3; ++s) {
    EXPECT_EQ(f->steps[s].time, static_cast<double>(s));
    ASSERT_EQ(f->steps[s].zones.size(), 1u);
    EXPECT_EQ(f->steps[s].zones[0].solutionName, names[s]);
    ASSERT_EQ(f->steps[s].zones[0].fields.size(), 1u);
  }
  const Field& plain = f->steps[0].zones[0].fields[0];
  EXPECT_EQ(plain.location, Location::CellCenter);
  EXPECT_TRUE(plain.averagedToNodes);
  expectLinearNodes(plain, d, none);
  EXPECT_TRUE(hasNoteContaining(*f, "zone 'box' solution 'plain': cell-centred fields averaged to nodes (no rind"));

  const Field& withRind = f->steps[1].zones[0].fields[0];
  EXPECT_TRUE(withRind.averagedToNodes);
  expectLinearNodes(withRind, d, ghost);
  EXPECT_TRUE(hasNoteContaining(*f, "solution 'ghost': cell-centred fields averaged to nodes (rind [0,1,1,0,2,1]"));
  // Interior nodes are exact in both.
  EXPECT_EQ(plain.values[static_cast<size_t>(d.index(2, 1, 1))], linear(2, 1, 1));

  const Field& nodes = f->steps[2].zones[0].fields[0];
  EXPECT_EQ(nodes.location, Location::Vertex);
  EXPECT_FALSE(nodes.averagedToNodes);
  expectLinearNodes(nodes, d, {1, 1, 1, 1, 1, 1});  // every side "has rind": the node's own value
}

TEST(CgnsWrittenTest, VertexRindIsStripped) {
  test::TempDir dir;
  const fs::path path = dir.path() / "vrind.cgns";
  writeUniformFile(path, [](int fn, int b, int z) {
    int s = 0, fld = 0;
    CG_CHECK(cg_sol_write(fn, b, z, "padded", CGNS_ENUMV(Vertex), &s));
    CG_CHECK(cg_goto(fn, b, "Zone_t", z, "FlowSolution_t", s, "end"));
    int rind[6] = {1, 0, 0, 2, 1, 1};
    CG_CHECK(cg_rind_write(rind));
    std::vector<double> v;
    for (int k = -1; k < kNk + 1; ++k)
      for (int j = 0; j < kNj + 2; ++j)
        for (int i = -1; i < kNi; ++i) v.push_back(linear(i, j, k));
    CG_CHECK(cg_field_write(fn, b, z, s, CGNS_ENUMV(RealDouble), "Linear", v.data(), &fld));
  });
  auto f = readCgns(path);
  ASSERT_TRUE(f) << f.error().message;
  ASSERT_EQ(f->steps.size(), 1u);
  expectLinearNodes(f->steps[0].zones[0].fields[0], f->zones[0].dims(), {1, 1, 1, 1, 1, 1});
  EXPECT_TRUE(hasNoteContaining(*f, "vertex rind layers [1,0,0,2,1,1] dropped"));
}

TEST(CgnsWrittenTest, IterativeDataMapsStepsToSolutions) {
  test::TempDir dir;
  const fs::path path = dir.path() / "steps.cgns";
  writeUniformFile(path, [](int fn, int b, int z) {
    writeVertexSolution(fn, b, z, "solA", 0.0);
    writeVertexSolution(fn, b, z, "solB", 100.0);
    CG_CHECK(cg_biter_write(fn, b, "TimeIterValues", 3));
    CG_CHECK(cg_goto(fn, b, "BaseIterativeData_t", 1, "end"));
    const double times[3] = {0.25, 0.75, 1.25};
    cgsize_t n = 3;
    CG_CHECK(cg_array_write("TimeValues", CGNS_ENUMV(RealDouble), 1, &n, times));
    CG_CHECK(cg_ziter_write(fn, b, z, "ZoneIterativeData"));
    CG_CHECK(cg_goto(fn, b, "Zone_t", z, "ZoneIterativeData_t", 1, "end"));
    char pointers[3 * 32];
    std::memset(pointers, ' ', sizeof pointers);
    std::memcpy(pointers, "solB", 4);
    std::memcpy(pointers + 32, "solA", 4);
    std::memcpy(pointers + 64, "solB", 4);
    cgsize_t dims[2] = {32, 3};
    CG_CHECK(cg_array_write("FlowSolutionPointers", CGNS_ENUMV(Character), 2, dims, pointers));
  });
  auto f = readCgns(path);
  ASSERT_TRUE(f) << f.error().message;
  ASSERT_EQ(f->steps.size(), 3u);
  const double times[3] = {0.25, 0.75, 1.25};
  const char* names[3] = {"solB", "solA", "solB"};
  for (size_t s = 0; s < 3; ++s) {
    EXPECT_EQ(f->steps[s].time, times[s]);
    EXPECT_EQ(f->steps[s].zones[0].solutionName, names[s]);
    ASSERT_EQ(f->steps[s].zones[0].fields.size(), 1u);
    const double offset = s == 1 ? 0.0 : 100.0;
    EXPECT_EQ(f->steps[s].zones[0].fields[0].values[0], linear(0, 0, 0) + offset);
  }
}

TEST(CgnsWrittenTest, FaceCentredSolutionSkippedWithNote) {
  test::TempDir dir;
  const fs::path path = dir.path() / "faces.cgns";
  writeUniformFile(path, [](int fn, int b, int z) {
    int s = 0, fld = 0;
    CG_CHECK(cg_sol_write(fn, b, z, "ifaces", CGNS_ENUMV(IFaceCenter), &s));
    std::vector<double> v(static_cast<size_t>(kNi * (kNj - 1) * (kNk - 1)), 1.0);
    CG_CHECK(cg_field_write(fn, b, z, s, CGNS_ENUMV(RealDouble), "Flux", v.data(), &fld));
  });
  auto f = readCgns(path);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_TRUE(
      hasNoteContaining(*f, "zone 'box' solution 'ifaces': GridLocation IFaceCenter is not supported: skipped"));
  ASSERT_EQ(f->steps.size(), 1u);
  EXPECT_EQ(f->steps[0].zones[0].solutionName, "ifaces");
  EXPECT_TRUE(f->steps[0].zones[0].fields.empty());
}

TEST(CgnsWrittenTest, UnstructuredZoneSkippedWithNote) {
  test::TempDir dir;
  const fs::path path = dir.path() / "mixed.cgns";
  writeUniformFile(path, [](int fn, int b, int) {
    int z = 0, c = 0;
    cgsize_t size[3] = {4, 1, 0};  // one tetrahedron's nodes; its element section is not needed here
    CG_CHECK(cg_zone_write(fn, b, "tets", size, CGNS_ENUMV(Unstructured), &z));
    const double x[4] = {0, 1, 0, 0}, y[4] = {0, 0, 1, 0}, zz[4] = {0, 0, 0, 1};
    CG_CHECK(cg_coord_write(fn, b, z, CGNS_ENUMV(RealDouble), "CoordinateX", x, &c));
    CG_CHECK(cg_coord_write(fn, b, z, CGNS_ENUMV(RealDouble), "CoordinateY", y, &c));
    CG_CHECK(cg_coord_write(fn, b, z, CGNS_ENUMV(RealDouble), "CoordinateZ", zz, &c));
  });
  auto f = readCgns(path);
  ASSERT_TRUE(f) << f.error().message;
  ASSERT_EQ(f->zones.size(), 1u);
  EXPECT_EQ(f->zones[0].name(), "box");
  EXPECT_TRUE(hasNoteContaining(*f, "zone 'tets' is not Structured: skipped"));
}

TEST(CgnsWrittenTest, TwoDimensionalZoneIsAnError) {
  test::TempDir dir;
  const fs::path path = dir.path() / "flat.cgns";
  {
    int fn = 0, b = 0, z = 0, c = 0;
    CG_CHECK(cg_open(path.c_str(), CG_MODE_WRITE, &fn));
    CG_CHECK(cg_base_write(fn, "Flat", 2, 2, &b));
    cgsize_t size[6] = {3, 3, 2, 2, 0, 0};
    CG_CHECK(cg_zone_write(fn, b, "sheet", size, CGNS_ENUMV(Structured), &z));
    const double x[9] = {0, 1, 2, 0, 1, 2, 0, 1, 2}, y[9] = {0, 0, 0, 1, 1, 1, 2, 2, 2};
    CG_CHECK(cg_coord_write(fn, b, z, CGNS_ENUMV(RealDouble), "CoordinateX", x, &c));
    CG_CHECK(cg_coord_write(fn, b, z, CGNS_ENUMV(RealDouble), "CoordinateY", y, &c));
    CG_CHECK(cg_close(fn));
  }
  auto f = readCgns(path);
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, ErrorCode::BadData);
  EXPECT_NE(f.error().message.find(path.string()), std::string::npos) << f.error().message;
  EXPECT_NE(f.error().message.find("zone 'sheet'"), std::string::npos) << f.error().message;
  EXPECT_NE(f.error().message.find("2D"), std::string::npos) << f.error().message;
}

TEST(CgnsWrittenTest, MissingCoordinateIsAnError) {
  test::TempDir dir;
  const fs::path path = dir.path() / "noz.cgns";
  writeUniformFile(path, nullptr, /*withZ=*/false);
  auto f = readCgns(path);
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, ErrorCode::BadData);
  EXPECT_NE(f.error().message.find("zone 'box'"), std::string::npos) << f.error().message;
  EXPECT_NE(f.error().message.find("CoordinateZ"), std::string::npos) << f.error().message;
}

// --- Files that must be refused ---------------------------------------------------------------

void expectRefused(const fs::path& path, const std::string& what) {
  auto f = readCgns(path);
  ASSERT_FALSE(f) << what << " was accepted";
  EXPECT_NE(f.error().code, ErrorCode::Internal) << what << ": " << f.error().message;
  EXPECT_NE(f.error().message.find(path.string()), std::string::npos) << what << ": " << f.error().message;
}

TEST(CgnsBrokenFileTest, MissingFileIsNotFound) {
  test::TempDir dir;
  auto f = readCgns(dir.path() / "absent.cgns");
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, ErrorCode::NotFound);
  auto g = readCgns(dir.path() / "absent.cgns.gz");
  ASSERT_FALSE(g);
  EXPECT_EQ(g.error().code, ErrorCode::NotFound);
}

TEST(CgnsBrokenFileTest, GarbageAndEmptyFiles) {
  test::TempDir dir;
  std::mt19937 rng(7);
  std::vector<char> garbage(100000);
  for (char& c : garbage) c = static_cast<char>(rng() & 0xff);
  writeBytes(dir.path() / "garbage.cgns", garbage.data(), garbage.size());
  expectRefused(dir.path() / "garbage.cgns", "random bytes");
  writeBytes(dir.path() / "garbage.cgns.gz", garbage.data(), garbage.size());
  expectRefused(dir.path() / "garbage.cgns.gz", "random bytes named .gz");
  writeBytes(dir.path() / "empty.cgns", "", 0);
  expectRefused(dir.path() / "empty.cgns", "an empty file");
  const char hdf5Magic[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  writeBytes(dir.path() / "magic.cgns", hdf5Magic, sizeof hdf5Magic);
  expectRefused(dir.path() / "magic.cgns", "an HDF5 signature alone");
}

// libcgns 3.4 leaks the node lists it allocated when cg_open fails part way through a
// truncated file (cgi_get_nodes under cgi_read_base; cg_close cannot reach them). Not ours, so
// LeakSanitizer ignores what this thread allocates while one is in scope.
class IgnoreLibcgnsLeaks {
 public:
#ifdef WARPVIS_CGNS_TEST_LSAN
  IgnoreLibcgnsLeaks() {
    __lsan_disable();
  }
  ~IgnoreLibcgnsLeaks() {
    __lsan_enable();
  }
#else
  IgnoreLibcgnsLeaks() = default;
#endif
  IgnoreLibcgnsLeaks(const IgnoreLibcgnsLeaks&) = delete;
  IgnoreLibcgnsLeaks& operator=(const IgnoreLibcgnsLeaks&) = delete;
};

Result<CgnsFile> readBrokenFile(const fs::path& path) {
  [[maybe_unused]] IgnoreLibcgnsLeaks ignore;
  return readCgns(path);
}

bool sameContent(const CgnsFile& a, const CgnsFile& b) {
  if (a.zones.size() != b.zones.size() || a.steps.size() != b.steps.size()) return false;
  for (size_t z = 0; z < a.zones.size(); ++z) {
    if (a.zones[z].name() != b.zones[z].name() || a.zones[z].coords() != b.zones[z].coords()) return false;
  }
  for (size_t s = 0; s < a.steps.size(); ++s) {
    for (size_t z = 0; z < a.steps[s].zones.size(); ++z) {
      const auto& fa = a.steps[s].zones[z].fields;
      const auto& fb = b.steps[s].zones[z].fields;
      if (fa.size() != fb.size()) return false;
      for (size_t v = 0; v < fa.size(); ++v)
        if (fa[v].name != fb[v].name || fa[v].values != fb[v].values) return false;
    }
  }
  return true;
}

// Every real file, inflated and cut at several lengths, and its .gz cut too. A cut that only
// loses unused space at the end (ADF allocates in blocks) may be read, but then it must give
// exactly what the whole file gives.
TEST(CgnsBrokenFileTest, TruncatedRealFiles) {
  const char* files[] = {"delta-wing/delta_vertex.cgns.gz", "constricting-channel-cgns/sqnz_s.adf.cgns.gz",
                         "constricting-channel-cgns/sqnz_s.hdf.cgns.gz",
                         "multielement-airfoil-cgns/multi_hdf5.cgns.gz"};
  test::TempDir dir;
  int tried = 0;
  for (const char* rel : files) {
    const fs::path gz = test::sharedDataRoot() / rel;
    if (!fs::exists(gz)) continue;
    ++tried;
    const std::vector<char> full = gunzip(gz);
    ASSERT_FALSE(full.empty()) << rel;
    auto whole = readCgns(gz);
    ASSERT_TRUE(whole) << whole.error().message;
    int refused = 0;
    for (double fraction : {0.0005, 0.1, 0.5, 0.9, 0.99, 0.999}) {
      const auto n = static_cast<size_t>(static_cast<double>(full.size()) * fraction);
      const fs::path cut = dir.path() / ("cut-" + std::to_string(tried) + "-" + std::to_string(n) + ".cgns");
      writeBytes(cut, full.data(), n);
      auto f = readBrokenFile(cut);
      if (f) {
        EXPECT_TRUE(sameContent(*f, *whole)) << rel << " cut to " << n << " bytes was read, but differently";
      } else {
        ++refused;
        EXPECT_NE(f.error().code, ErrorCode::Internal) << f.error().message;
        EXPECT_NE(f.error().message.find(cut.string()), std::string::npos) << f.error().message;
      }
    }
    EXPECT_GE(refused, 4) << rel;
    const std::vector<char> packed = readBytes(gz);
    const fs::path cutGz = dir.path() / ("cut-" + std::to_string(tried) + ".cgns.gz");
    writeBytes(cutGz, packed.data(), packed.size() / 2);
    auto f = readCgns(cutGz);
    ASSERT_FALSE(f) << rel;
    EXPECT_EQ(f.error().code, ErrorCode::BadData) << f.error().message;
    EXPECT_NE(f.error().message.find("gzip"), std::string::npos) << f.error().message;
  }
  if (tried == 0) GTEST_SKIP() << "no real CGNS file under " << test::sharedDataRoot();
}

TEST(CgnsBrokenFileTest, BitFlippedRealFilesNeverCrash) {
  // Random bit flips in an ADF and an HDF5 file: each read either succeeds (the flip hit data or
  // unused space) or fails with an error naming the file; it never crashes or hangs.
  const char* files[] = {"constricting-channel-cgns/sqnz_s.adf.cgns.gz",
                         "constricting-channel-cgns/sqnz_s.hdf.cgns.gz"};
  test::TempDir dir;
  std::mt19937 rng(2026);
  int tried = 0;
  for (const char* rel : files) {
    const fs::path gz = test::sharedDataRoot() / rel;
    if (!fs::exists(gz)) continue;
    ++tried;
    const std::vector<char> full = gunzip(gz);
    ASSERT_FALSE(full.empty()) << rel;
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<char> flipped = full;
      for (int f = 0; f < 4; ++f) {
        // Half the flips in the first 4 KiB, where both formats keep their headers and trees.
        const size_t at = (f % 2 == 0) ? rng() % std::min<size_t>(4096, flipped.size()) : rng() % flipped.size();
        flipped[at] = static_cast<char>(flipped[at] ^ static_cast<char>(1 << (rng() % 8)));
      }
      const fs::path path = dir.path() / ("flip-" + std::to_string(tried) + "-" + std::to_string(trial) + ".cgns");
      writeBytes(path, flipped.data(), flipped.size());
      auto r = readBrokenFile(path);
      if (!r) {
        EXPECT_NE(r.error().message.find(path.string()), std::string::npos) << r.error().message;
      } else {
        for (const Zone& z : r->zones) EXPECT_EQ(z.coords().size(), static_cast<size_t>(z.dims().nodes()));
      }
      fs::remove(path);
    }
  }
  if (tried == 0) GTEST_SKIP() << "no real CGNS file under " << test::sharedDataRoot();
}

TEST(CgnsBrokenFileTest, TruncatedWrittenFile) {
  test::TempDir dir;
  const fs::path path = dir.path() / "whole.cgns";
  writeUniformFile(path, [](int fn, int b, int z) { writeCellSolution(fn, b, z, "plain", {}); });
  const std::vector<char> full = readBytes(path);
  ASSERT_FALSE(full.empty());
  for (size_t n = 0; n < full.size(); n += std::max<size_t>(full.size() / 40, 1)) {
    const fs::path cut = dir.path() / ("cut-" + std::to_string(n) + ".cgns");
    writeBytes(cut, full.data(), n);
    expectRefused(cut, "written file cut to " + std::to_string(n) + " bytes");
  }
}

TEST(CgnsBrokenFileTest, SizeLimits) {
  test::TempDir dir;
  const fs::path path = dir.path() / "small.cgns";
  writeUniformFile(path, [](int fn, int b, int z) { writeCellSolution(fn, b, z, "plain", {}); });
  auto f = readCgns(path, Options{.maxBytes = 100});
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, ErrorCode::LimitExceeded) << f.error().message;

  // The limit applies to the inflated size of a .gz, not to its compressed size.
  const std::vector<char> bytes = readBytes(path);
  const fs::path gz = dir.path() / "small.cgns.gz";
  gzFile out = gzopen(gz.c_str(), "wb9");
  ASSERT_NE(out, nullptr);
  ASSERT_EQ(gzwrite(out, bytes.data(), static_cast<unsigned>(bytes.size())), static_cast<int>(bytes.size()));
  ASSERT_EQ(gzclose(out), Z_OK);
  ASSERT_LT(static_cast<std::int64_t>(fs::file_size(gz)), static_cast<std::int64_t>(bytes.size()));
  auto g = readCgns(gz, Options{.maxBytes = static_cast<std::int64_t>(fs::file_size(gz)) + 1});
  ASSERT_FALSE(g);
  EXPECT_EQ(g.error().code, ErrorCode::LimitExceeded) << g.error().message;
  auto h = readCgns(gz);
  ASSERT_TRUE(h) << h.error().message;
  EXPECT_EQ(h->steps.size(), 1u);
}

// The inflated copy lives in the system temp dir only while the file is read.
TEST(CgnsBrokenFileTest, TemporaryFilesAreRemoved) {
  test::TempDir dir;
  const fs::path tmp = dir.path() / "tmp";
  fs::create_directory(tmp);
  const fs::path path = dir.path() / "small.cgns";
  writeUniformFile(path, [](int fn, int b, int z) { writeCellSolution(fn, b, z, "plain", {}); });
  const std::vector<char> bytes = readBytes(path);
  const fs::path good = dir.path() / "good.cgns.gz", bad = dir.path() / "bad.cgns.gz";
  for (const auto& [target, size] : {std::pair{good, bytes.size()}, std::pair{bad, bytes.size() / 3}}) {
    gzFile out = gzopen(target.c_str(), "wb");
    ASSERT_NE(out, nullptr);
    gzwrite(out, bytes.data(), static_cast<unsigned>(size));  // bad: a complete .gz of a cut file
    gzclose(out);
  }
  const char* saved = std::getenv("TMPDIR");
  const std::string savedValue = saved ? saved : "";
  setenv("TMPDIR", tmp.c_str(), 1);
  auto ok = readCgns(good);
  auto failed = readCgns(bad);
  auto limited = readCgns(good, Options{.maxBytes = 10});
  if (saved) {
    setenv("TMPDIR", savedValue.c_str(), 1);
  } else {
    unsetenv("TMPDIR");
  }
  EXPECT_TRUE(ok) << ok.error().message;
  EXPECT_FALSE(failed);
  EXPECT_FALSE(limited);
  EXPECT_TRUE(fs::is_empty(tmp));
}

// --- Moving grids -----------------------------------------------------------------------------

constexpr double kPi = 3.14159265358979323846;

// A uniform zone of kNi × kNj × kNk nodes at (i, j, k) + offset.
Zone boxZone(const std::string& name, glm::dvec3 offset = glm::dvec3(0.0)) {
  std::vector<glm::dvec3> coords;
  for (int k = 0; k < kNk; ++k)
    for (int j = 0; j < kNj; ++j)
      for (int i = 0; i < kNi; ++i) coords.push_back(glm::dvec3(i, j, k) + offset);
  auto zone = Zone::create(name, Dims{kNi, kNj, kNk}, std::move(coords));
  EXPECT_TRUE(zone);
  return std::move(*zone);
}

// The box stretched along x by `factor` and bent: a deformation no rigid motion gives.
std::vector<glm::dvec3> deformed(const Zone& zone, double factor) {
  std::vector<glm::dvec3> out;
  for (const glm::dvec3& p : zone.coords()) out.push_back({p.x * factor, p.y + 0.125 * p.x * p.x, p.z});
  return out;
}

test::CgnsZoneSeries zoneSeries(Zone zone, std::size_t steps) {
  test::CgnsZoneSeries zs{std::move(zone), {}, {}, {}};
  for (std::size_t s = 0; s < steps; ++s) {
    test::CgnsZoneAt at;
    at.density.assign(zs.zone.coords().size(), static_cast<double>(s));
    zs.steps.push_back(at);
  }
  return zs;
}

void expectCoordinates(const std::vector<Zone>& zones, std::size_t z, const std::vector<glm::dvec3>& expected,
                       double tolerance, const std::string& what) {
  ASSERT_LT(z, zones.size()) << what;
  ASSERT_EQ(zones[z].coords().size(), expected.size()) << what;
  double worst = 0.0;
  for (std::size_t n = 0; n < expected.size(); ++n) {
    const glm::dvec3 d = glm::abs(zones[z].coords()[n] - expected[n]);
    worst = std::max({worst, d.x, d.y, d.z});
  }
  EXPECT_LE(worst, tolerance) << what;
}

TEST(CgnsMotionTest, GridCoordinatesPointersGiveEachStepItsOwnNodes) {
  test::TempDir dir;
  const fs::path path = dir.path() / "deforming.cgns";
  test::CgnsSeries series;
  series.times = {0.0, 0.5, 1.0, 1.5};
  test::CgnsZoneSeries zs = zoneSeries(boxZone("box"), 4);
  const std::vector<glm::dvec3> stretched = deformed(zs.zone, 1.5);
  zs.grids = {{"Stretched", stretched}, {"Unused", deformed(zs.zone, 3.0)}};
  zs.steps[1].grid = "Stretched";
  zs.steps[2].grid = "GridCoordinates";  // the original, named outright
  zs.steps[3].grid = "Stretched";
  series.zones.push_back(zs);
  ASSERT_TRUE(test::writeCgnsSeries(path, series));

  auto file = readCgns(path);
  ASSERT_TRUE(file) << file.error().message;
  ASSERT_EQ(file->steps.size(), 4u);
  ASSERT_EQ(file->movedGrids.size(), 1u);
  ASSERT_EQ(file->movedGrids[0].size(), 1u);  // only the grid a step names is read
  EXPECT_EQ(file->movedGrids[0][0], stretched);
  const std::size_t grids[4] = {0, 1, 0, 1};
  for (std::size_t s = 0; s < 4; ++s) {
    ASSERT_EQ(file->steps[s].placements.size(), 1u);
    EXPECT_EQ(file->steps[s].placements[0].grid, grids[s]) << "step " << s;
    EXPECT_FALSE(file->steps[s].placements[0].rigid) << "step " << s;
  }

  auto ds = dataset::openDataset(path);
  ASSERT_TRUE(ds) << ds.error().message;
  EXPECT_TRUE((*ds)->movingGrid());
  EXPECT_EQ((*ds)->gridGenerations(), 2u);
  for (std::size_t s = 0; s < 4; ++s) EXPECT_EQ((*ds)->gridGeneration(s), grids[s]) << "step " << s;
  EXPECT_EQ((*ds)->zones()[0].coords(), zs.zone.coords());
  auto moved = (*ds)->readGrid(1);
  ASSERT_TRUE(moved) << moved.error().message;
  expectCoordinates(*moved, 0, stretched, 0.0, "generation 1");
  auto values = (*ds)->readScalars(0, 3, 0);
  ASSERT_TRUE(values);
  EXPECT_EQ(values->front(), 3.0f);  // the step's own solution, whatever its grid
}

TEST(CgnsMotionTest, RigidGridMotionMovesTheOriginalNodesByOriginAndAngle) {
  test::TempDir dir;
  const fs::path path = dir.path() / "rigid.cgns";
  test::CgnsSeries series;
  series.times = {0.0, 1.0, 2.0};
  series.anglesInDegrees = true;  // written as 90 and 180 degrees: read as radians
  test::CgnsZoneSeries zs = zoneSeries(boxZone("box"), 3);
  RigidMotion quarter{{1.0, 0.0, 0.0}, {1.0, 2.0, 0.0}, {0.0, 0.0, kPi / 2}};
  RigidMotion half{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, kPi}};
  zs.rigidMotions = {{"Quarter", quarter}, {"Half", half}};
  zs.steps[1].rigid = "Quarter";
  zs.steps[2].rigid = "Half";
  series.zones.push_back(zs);
  ASSERT_TRUE(test::writeCgnsSeries(path, series));

  auto ds = dataset::openDataset(path);
  ASSERT_TRUE(ds) << ds.error().message;
  ASSERT_EQ((*ds)->gridGenerations(), 3u);
  // Closed forms, not applyRigidMotion: a quarter turn about z about (1, 0, 0), the origin
  // carried to (1, 2, 0): (x, y, z) → (1 − y, 2 + x − 1, z); a half turn about the origin:
  // (x, y, z) → (−x, −y, z).
  std::vector<glm::dvec3> quarterTurned, halfTurned;
  for (const glm::dvec3& p : zs.zone.coords()) {
    quarterTurned.push_back({1.0 - p.y, 1.0 + p.x, p.z});
    halfTurned.push_back({-p.x, -p.y, p.z});
  }
  auto g1 = (*ds)->readGrid(1), g2 = (*ds)->readGrid(2);
  ASSERT_TRUE(g1) << g1.error().message;
  ASSERT_TRUE(g2) << g2.error().message;
  expectCoordinates(*g1, 0, quarterTurned, 1e-12, "quarter turn");
  expectCoordinates(*g2, 0, halfTurned, 1e-12, "half turn");
}

TEST(CgnsMotionTest, RotationsAboutSeveralAxesTurnAboutXThenYThenZWithANote) {
  // A quarter turn about x then one about z: (x, y, z) → (x, −z, y) → (z, x, y).
  const RigidMotion both{{0.0, 0.0, 0.0}, {5.0, 0.0, 0.0}, {kPi / 2, 0.0, kPi / 2}};
  const glm::dvec3 got = applyRigidMotion(both, {1.0, 2.0, 3.0});
  EXPECT_NEAR(got.x, 5.0 + 3.0, 1e-12);
  EXPECT_NEAR(got.y, 1.0, 1e-12);
  EXPECT_NEAR(got.z, 2.0, 1e-12);

  test::TempDir dir;
  const fs::path path = dir.path() / "tumbling.cgns";
  test::CgnsSeries series;
  series.times = {0.0, 1.0};
  test::CgnsZoneSeries zs = zoneSeries(boxZone("box"), 2);
  zs.rigidMotions = {{"Tumble", both}};
  zs.steps[1].rigid = "Tumble";
  series.zones.push_back(zs);
  ASSERT_TRUE(test::writeCgnsSeries(path, series));
  auto file = readCgns(path);
  ASSERT_TRUE(file) << file.error().message;
  EXPECT_TRUE(hasNoteContaining(*file, "applied about x, then y, then z")) << ::testing::PrintToString(file->notes);
  ASSERT_TRUE(file->steps[1].placements[0].rigid);
  EXPECT_EQ(*file->steps[1].placements[0].rigid, both);  // radians in, radians out
}

TEST(CgnsMotionTest, ZonesMovingApartMakeOneGenerationPerDistinctPlacement) {
  test::TempDir dir;
  const fs::path path = dir.path() / "two.cgns";
  test::CgnsSeries series;
  series.times = {0.0, 1.0, 2.0, 3.0, 4.0};
  test::CgnsZoneSeries deforming = zoneSeries(boxZone("deforming"), 5);
  test::CgnsZoneSeries turning = zoneSeries(boxZone("turning", {10.0, 0.0, 0.0}), 5);
  deforming.grids = {{"D1", deformed(deforming.zone, 1.25)}};
  const RigidMotion slide{{0.0, 0.0, 0.0}, {0.0, 0.0, 4.0}, {0.0, 0.0, 0.0}};
  const RigidMotion still{{2.0, 2.0, 2.0}, {2.0, 2.0, 2.0}, {0.0, 0.0, 0.0}};  // moves nothing
  turning.rigidMotions = {{"Slide", slide}, {"Still", still}};
  // deforming: -, D1, D1, -, D1; turning: -, -, Slide, Slide, Still
  for (std::size_t s : {1u, 2u, 4u}) deforming.steps[s].grid = "D1";
  for (std::size_t s : {2u, 3u}) turning.steps[s].rigid = "Slide";
  turning.steps[4].rigid = "Still";
  series.zones = {deforming, turning};
  ASSERT_TRUE(test::writeCgnsSeries(path, series));

  auto ds = dataset::openDataset(path);
  ASSERT_TRUE(ds) << ds.error().message;
  // (orig, orig) (D1, orig) (D1, slid) (orig, slid) (D1, orig): the identity motion is no move.
  ASSERT_EQ((*ds)->gridGenerations(), 4u);
  const std::size_t expected[5] = {0, 1, 2, 3, 1};
  for (std::size_t s = 0; s < 5; ++s) EXPECT_EQ((*ds)->gridGeneration(s), expected[s]) << "step " << s;
  auto g2 = (*ds)->readGrid(2);
  ASSERT_TRUE(g2) << g2.error().message;
  expectCoordinates(*g2, 0, deformed(deforming.zone, 1.25), 0.0, "generation 2, deforming");
  std::vector<glm::dvec3> slid;
  for (const glm::dvec3& p : turning.zone.coords()) slid.push_back(p + glm::dvec3(0.0, 0.0, 4.0));
  expectCoordinates(*g2, 1, slid, 1e-12, "generation 2, slid");
  auto g3 = (*ds)->readGrid(3);
  ASSERT_TRUE(g3);
  expectCoordinates(*g3, 0, deforming.zone.coords(), 0.0, "generation 3, deforming back");
}

TEST(CgnsMotionTest, AStepThatMovesAtStepZeroMakesThatTheFirstGrid) {
  test::TempDir dir;
  const fs::path path = dir.path() / "first.cgns";
  test::CgnsSeries series;
  series.times = {0.0, 1.0};
  test::CgnsZoneSeries zs = zoneSeries(boxZone("box"), 2);
  zs.grids = {{"Start", deformed(zs.zone, 2.0)}};
  zs.steps[0].grid = "Start";
  series.zones.push_back(zs);
  ASSERT_TRUE(test::writeCgnsSeries(path, series));
  auto ds = dataset::openDataset(path);
  ASSERT_TRUE(ds) << ds.error().message;
  EXPECT_EQ((*ds)->gridGenerations(), 2u);
  expectCoordinates((*ds)->zones(), 0, deformed(zs.zone, 2.0), 0.0, "zones() are step 0's nodes");
  auto g1 = (*ds)->readGrid(1);
  ASSERT_TRUE(g1);
  expectCoordinates(*g1, 0, zs.zone.coords(), 0.0, "step 1 on GridCoordinates");
}

TEST(CgnsMotionTest, BrokenMotionIsAnErrorNamingZoneStepAndNode) {
  test::TempDir dir;
  const auto openError = [&](const test::CgnsSeries& series, const std::string& name) -> std::string {
    const fs::path path = dir.path() / name;
    auto written = test::writeCgnsSeries(path, series);
    EXPECT_TRUE(written) << (written ? "" : written.error().message);
    auto file = readCgns(path);
    return file ? std::string("(opened)") : file.error().message;
  };
  test::CgnsSeries base;
  base.times = {0.0, 1.0};

  test::CgnsSeries missingGrid = base;
  missingGrid.zones.push_back(zoneSeries(boxZone("box"), 2));
  missingGrid.zones[0].grids = {{"Here", deformed(missingGrid.zones[0].zone, 2.0)}};
  missingGrid.zones[0].steps[1].grid = "Nowhere";
  const std::string e1 = openError(missingGrid, "grid.cgns");
  EXPECT_NE(e1.find("zone 'box': GridCoordinatesPointers names 'Nowhere' for step 1"), std::string::npos) << e1;

  test::CgnsSeries missingMotion = base;
  missingMotion.zones.push_back(zoneSeries(boxZone("box"), 2));
  missingMotion.zones[0].rigidMotions = {{"Spin", RigidMotion{{}, {}, {0.0, 0.0, 1.0}}}};
  missingMotion.zones[0].steps[1].rigid = "Spun";
  const std::string e2 = openError(missingMotion, "rigid.cgns");
  EXPECT_NE(e2.find("zone 'box': RigidGridMotionPointers names 'Spun' for step 1"), std::string::npos) << e2;

  test::CgnsSeries notFinite = base;
  notFinite.zones.push_back(zoneSeries(boxZone("box"), 2));
  std::vector<glm::dvec3> holed = notFinite.zones[0].zone.coords();
  holed[7].y = std::numeric_limits<double>::quiet_NaN();
  notFinite.zones[0].grids = {{"Holed", holed}};
  notFinite.zones[0].steps[1].grid = "Holed";
  const std::string e3 = openError(notFinite, "nan.cgns");
  EXPECT_NE(e3.find("zone 'box': Holed: holds a coordinate that is not finite"), std::string::npos) << e3;

  // A motion without its OriginLocation (SIDS requires one).
  test::CgnsSeries noOrigin = missingMotion;
  noOrigin.zones[0].steps[1].rigid = "Spin";
  const fs::path path = dir.path() / "origin.cgns";
  ASSERT_TRUE(test::writeCgnsSeries(path, noOrigin));
  int fn = 0;
  CG_CHECK(cg_open(path.c_str(), CG_MODE_MODIFY, &fn));
  CG_CHECK(cg_goto(fn, 1, "Zone_t", 1, "RigidGridMotion_t", 1, "end"));
  CG_CHECK(cg_delete_node("OriginLocation"));
  CG_CHECK(cg_close(fn));
  Result<CgnsFile> file = makeError(ErrorCode::Internal, "not read");
  {
    [[maybe_unused]] const IgnoreLibcgnsLeaks ignore;  // libcgns refuses it in cg_open, leaking its node lists
    file = readCgns(path);
  }
  ASSERT_FALSE(file);
  // libcgns 3.4 (Debian 12's) checks this itself when it loads the tree; the reader's own check (for
  // libraries that do not) names it the same way.
  EXPECT_NE(file.error().message.find("OriginLocation"), std::string::npos) << file.error().message;
  EXPECT_NE(file.error().message.find("'Spin'"), std::string::npos) << file.error().message;

  // Pointers for another number of steps than BaseIterativeData's.
  test::CgnsSeries fewer = base;
  fewer.zones.push_back(zoneSeries(boxZone("box"), 2));
  fewer.zones[0].grids = {{"Here", deformed(fewer.zones[0].zone, 2.0)}};
  fewer.zones[0].steps[1].grid = "Here";
  const fs::path shortPath = dir.path() / "short.cgns";
  ASSERT_TRUE(test::writeCgnsSeries(shortPath, fewer));
  CG_CHECK(cg_open(shortPath.c_str(), CG_MODE_MODIFY, &fn));
  CG_CHECK(cg_goto(fn, 1, "Zone_t", 1, "ZoneIterativeData_t", 1, "end"));
  CG_CHECK(cg_delete_node("GridCoordinatesPointers"));
  cgsize_t one[2] = {32, 1};
  std::string name(32, ' ');
  name.replace(0, 4, "Here");
  CG_CHECK(cg_array_write("GridCoordinatesPointers", CGNS_ENUMV(Character), 2, one, name.data()));
  CG_CHECK(cg_close(fn));
  Result<CgnsFile> shortFile = makeError(ErrorCode::Internal, "not read");
  {
    [[maybe_unused]] const IgnoreLibcgnsLeaks ignore;
    shortFile = readCgns(shortPath);
  }
  ASSERT_FALSE(shortFile);
  EXPECT_NE(shortFile.error().message.find("GridCoordinatesPointers"), std::string::npos) << shortFile.error().message;
}

TEST(CgnsMotionTest, AFixedGridWithIterativeDataStaysOneGeneration) {
  test::TempDir dir;
  const fs::path path = dir.path() / "fixed.cgns";
  test::CgnsSeries series;
  series.times = {0.0, 1.0, 2.0};
  test::CgnsZoneSeries zs = zoneSeries(boxZone("box"), 3);
  zs.rigidMotions = {{"None", RigidMotion{{1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0}}}};
  for (auto& at : zs.steps) at.rigid = "None";
  series.zones.push_back(zs);
  ASSERT_TRUE(test::writeCgnsSeries(path, series));
  auto file = readCgns(path);
  ASSERT_TRUE(file) << file.error().message;
  for (const Step& s : file->steps) EXPECT_TRUE(s.placements.empty());
  auto ds = dataset::openDataset(path);
  ASSERT_TRUE(ds);
  EXPECT_FALSE((*ds)->movingGrid());
}

}  // namespace
}  // namespace warpvis::grid::cgns
