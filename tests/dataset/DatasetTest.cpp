// Dataset: the one view of every input format. Files this test writes (warpvis-raw, PLOT3D, VTK)
// are read back value for value; the real datasets of ../shared/data are checked against their
// READMEs (field names, step counts, freestream, ranges); bad input gives errors that say what
// is wrong and never a crash.

#include <warpvis/dataset/Dataset.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Synthetic.h>

#include "SharedData.h"
#include "TempDir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

namespace warpvis::dataset {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// --- helpers ------------------------------------------------------------------------------------

std::unique_ptr<Dataset> openOrFail(const fs::path& path, const OpenOptions& options = {}) {
  auto ds = openDataset(path, options);
  if (!ds) {
    ADD_FAILURE() << "openDataset(" << path << "): " << ds.error().message;
    return nullptr;
  }
  return std::move(*ds);
}

std::string openError(const fs::path& path, const OpenOptions& options = {}) {
  auto ds = openDataset(path, options);
  return ds ? std::string("(opened without error)") : ds.error().message;
}

std::vector<std::string> fieldNames(const Dataset& ds) {
  std::vector<std::string> out;
  for (const FieldInfo& f : ds.fields()) out.push_back(f.name);
  return out;
}

std::vector<float> read(const Dataset& ds, const std::string& field, std::size_t step = 0, std::size_t zone = 0) {
  auto f = ds.fieldIndex(field);
  if (!f) {
    ADD_FAILURE() << f.error().message;
    return {};
  }
  auto v = ds.readScalars(*f, step, zone);
  if (!v) {
    ADD_FAILURE() << "readScalars(" << field << ", " << step << ", " << zone << "): " << v.error().message;
    return {};
  }
  EXPECT_EQ(v->size(), static_cast<std::size_t>(ds.zones()[zone].dims().nodes())) << field;
  return std::move(*v);
}

// Range over the finite values (NaN is kept by the dataset and would poison min/max).
std::pair<double, double> finiteRange(const std::vector<float>& v) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (float x : v) {
    if (!std::isfinite(x)) continue;
    lo = std::min(lo, static_cast<double>(x));
    hi = std::max(hi, static_cast<double>(x));
  }
  return {lo, hi};
}

std::pair<double, double> rangeOverZones(const Dataset& ds, const std::string& field, std::size_t step = 0) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t z = 0; z < ds.zones().size(); ++z) {
    const auto [l, h] = finiteRange(read(ds, field, step, z));
    lo = std::min(lo, l);
    hi = std::max(hi, h);
  }
  return {lo, hi};
}

bool hasNote(const Dataset& ds, const std::string& needle) {
  return std::any_of(ds.notes().begin(), ds.notes().end(),
                     [&](const std::string& n) { return n.find(needle) != std::string::npos; });
}

void expectContains(const std::string& text, const std::string& needle) {
  EXPECT_NE(text.find(needle), std::string::npos) << "'" << needle << "' not in: " << text;
}

void writeBytes(const fs::path& p, const void* data, std::size_t size) {
  std::ofstream out(p, std::ios::binary);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// A box grid of 4 x 3 x 2 nodes at (i, 10 + j, 100 + k) (node n = i + 4 (j + 3 k)).
constexpr grid::Dims kDims{4, 3, 2};
constexpr std::size_t kNodes = 24;

glm::dvec3 boxNode(std::size_t n) {
  const auto i = static_cast<double>(n % 4), j = static_cast<double>((n / 4) % 3), k = static_cast<double>(n / 12);
  return {i, 10.0 + j, 100.0 + k};
}

grid::Zone boxZone(const std::string& name) {
  std::vector<glm::dvec3> coords;
  for (std::size_t n = 0; n < kNodes; ++n) coords.push_back(boxNode(n));
  auto z = grid::Zone::create(name, kDims, coords);
  EXPECT_TRUE(z) << z.error().message;
  return std::move(*z);
}

// --- classification -------------------------------------------------------------------------------

TEST(DatasetFormatTest, ClassifiesByNameAlone) {
  EXPECT_EQ(classifyGridFile("a/b.json"), GridFormat::Raw);
  EXPECT_EQ(classifyGridFile("b.vts"), GridFormat::Vtk);
  EXPECT_EQ(classifyGridFile("b.pvd"), GridFormat::Vtk);
  EXPECT_EQ(classifyGridFile("b.cgns"), GridFormat::Cgns);
  EXPECT_EQ(classifyGridFile("dir.cgns.gz/b.cgns.gz"), GridFormat::Cgns);
  EXPECT_EQ(classifyGridFile("b.p3d"), GridFormat::Plot3dMeta);
  EXPECT_EQ(classifyGridFile("bluntfinxyz.bin"), GridFormat::Plot3d);
  EXPECT_EQ(classifyGridFile("grid.x"), GridFormat::Plot3d);
  EXPECT_EQ(classifyGridFile("b.gz"), GridFormat::Plot3d);
  EXPECT_STREQ(toString(GridFormat::Plot3dMeta), "PLOT3D descriptor");
}

// --- warpvis-raw ------------------------------------------------------------------------------------

// Value of field f, step s, zone z at node n: distinct everywhere and exact in float32.
float rawValue(std::size_t f, std::size_t s, std::size_t z, std::size_t n) {
  return static_cast<float>(1000 * f + 100 * s + 10 * z) + static_cast<float>(n) * 0.25f;
}

fs::path writeRaw(const fs::path& dir, std::size_t fieldCount = 2) {
  const std::vector<grid::Zone> zones = {boxZone("a"), boxZone("b")};
  const std::vector<std::string> names = {"density", "pressure"};
  const std::vector<double> times = {0.0, 0.5, 2.0};
  std::vector<std::vector<std::vector<std::vector<float>>>> steps(fieldCount);
  for (std::size_t f = 0; f < fieldCount; ++f) {
    steps[f].resize(times.size());
    for (std::size_t s = 0; s < times.size(); ++s) {
      for (std::size_t z = 0; z < zones.size(); ++z) {
        std::vector<float> v(kNodes);
        for (std::size_t n = 0; n < kNodes; ++n) v[n] = rawValue(f, s, z, n);
        steps[f][s].push_back(v);
      }
    }
  }
  const fs::path p = dir / "ds.json";
  auto ok = grid::writeRawDataset(
      p, "synthetic", zones, std::vector<std::string>(names.begin(), names.begin() + long(fieldCount)), times, steps);
  EXPECT_TRUE(ok) << ok.error().message;
  return p;
}

// OpenOptions::guard is asked for every file the dataset names before it is read, at open and
// at every later read, and a refusal is the read's error (the daemon refuses files outside its
// data root that way).
TEST(DatasetRawTest, TheGuardIsAskedForEveryFileBeforeItIsRead) {
  test::TempDir dir;
  const fs::path descriptor = writeRaw(dir.path());
  std::vector<std::string> asked;
  bool refuse = false;
  OpenOptions o;
  o.guard = [&](const fs::path& file) -> Result<void> {
    asked.push_back(file.filename().string());
    if (refuse) return makeError(ErrorCode::InvalidArgument, file.filename().string() + " refused");
    return {};
  };
  auto ds = openDataset(descriptor, o);
  ASSERT_TRUE(ds) << ds.error().message;
  EXPECT_FALSE(asked.empty()) << "the grid files at open";
  asked.clear();
  ASSERT_TRUE((*ds)->readScalars(0, 1, 1));
  ASSERT_EQ(asked.size(), 1u);
  refuse = true;
  auto refused = (*ds)->readScalars(0, 1, 1);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find(asked.front() + " refused"), std::string::npos) << refused.error().message;
}

TEST(DatasetRawTest, FieldsStepsAndZonesAsWritten) {
  test::TempDir dir;
  auto ds = openOrFail(writeRaw(dir.path()));
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->name(), "synthetic");
  EXPECT_EQ(ds->format(), GridFormat::Raw);
  ASSERT_EQ(ds->zones().size(), 2u);
  EXPECT_EQ(ds->zones()[1].name(), "b");
  EXPECT_EQ(ds->zones()[0].dims(), kDims);
  EXPECT_EQ(ds->zones()[0].node(3, 2, 1), glm::dvec3(3, 12, 101));
  EXPECT_EQ(fieldNames(*ds), (std::vector<std::string>{"density", "pressure"}));
  ASSERT_EQ(ds->steps().size(), 3u);
  EXPECT_EQ(ds->steps()[1].time, 0.5);
  EXPECT_EQ(ds->steps()[2].time, 2.0);
  for (std::size_t f = 0; f < 2; ++f)
    for (std::size_t s = 0; s < 3; ++s)
      for (std::size_t z = 0; z < 2; ++z) {
        auto v = ds->readScalars(f, s, z);
        ASSERT_TRUE(v) << v.error().message;
        ASSERT_EQ(v->size(), kNodes);
        for (std::size_t n = 0; n < kNodes; ++n) ASSERT_EQ((*v)[n], rawValue(f, s, z, n)) << f << s << z << n;
      }
}

TEST(DatasetRawTest, UnknownFieldListsTheAvailableOnes) {
  test::TempDir dir;
  auto ds = openOrFail(writeRaw(dir.path()));
  ASSERT_TRUE(ds);
  EXPECT_EQ(*ds->fieldIndex("pressure"), 1u);
  auto missing = ds->fieldIndex("temperature");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::NotFound);
  expectContains(missing.error().message, "no field 'temperature'; available: density, pressure");
}

TEST(DatasetRawTest, IndicesOutOfRangeAreNamed) {
  test::TempDir dir;
  auto ds = openOrFail(writeRaw(dir.path()));
  ASSERT_TRUE(ds);
  auto step = ds->readScalars(0, 3, 0);
  ASSERT_FALSE(step);
  EXPECT_EQ(step.error().code, ErrorCode::InvalidArgument);
  expectContains(step.error().message, "step 3 is out of range (it has 3)");
  auto zone = ds->readScalars(0, 0, 2);
  ASSERT_FALSE(zone);
  expectContains(zone.error().message, "zone 2 is out of range (it has 2)");
  auto field = ds->readScalars(2, 0, 0);
  ASSERT_FALSE(field);
  expectContains(field.error().message, "field 2 is out of range (it has 2)");
}

TEST(DatasetRawTest, FieldsWithDifferentStepsAreRefusedByName) {
  test::TempDir dir;
  const fs::path p = writeRaw(dir.path());
  json j = json::parse(std::ifstream(p));
  json fewer = j;
  fewer["fields"][1]["steps"].erase(2);
  writeText(dir.path() / "fewer.json", fewer.dump());
  const std::string e1 = openError(dir.path() / "fewer.json");
  expectContains(e1, "field 'pressure' and field 'density' have 2 and 3 steps");
  expectContains(e1, "every field at the same times");
  json shifted = j;
  shifted["fields"][1]["steps"][1]["time"] = 0.75;
  writeText(dir.path() / "shifted.json", shifted.dump());
  expectContains(openError(dir.path() / "shifted.json"),
                 "field 'pressure' and field 'density' differ in step 1's time");
}

TEST(DatasetRawTest, NanIsKeptAsRead) {
  test::TempDir dir;
  const fs::path p = writeRaw(dir.path());
  // Overwrite node 5 of density step 0 zone 0 with a NaN, in place in its file.
  const json j = json::parse(std::ifstream(p));
  const fs::path file = dir.path() / j["fields"][0]["steps"][0]["files"][0].get<std::string>();
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  f.seekp(5 * 4);
  f.write(reinterpret_cast<const char*>(&nan), 4);
  f.close();
  auto ds = openOrFail(p);
  ASSERT_TRUE(ds);
  const std::vector<float> v = read(*ds, "density");
  ASSERT_EQ(v.size(), kNodes);
  EXPECT_TRUE(std::isnan(v[5]));
  EXPECT_EQ(v[6], rawValue(0, 0, 0, 6));
}

TEST(DatasetRawTest, NoFieldsGivesTheCoordinates) {
  test::TempDir dir;
  auto ds = openOrFail(writeRaw(dir.path(), 0));
  ASSERT_TRUE(ds);
  EXPECT_EQ(fieldNames(*ds), (std::vector<std::string>{"x", "y", "z"}));
  ASSERT_EQ(ds->steps().size(), 1u);
  EXPECT_EQ(ds->steps()[0].time, 0.0);
  EXPECT_TRUE(hasNote(*ds, "coordinates are offered as fields x, y, z"));
  const std::vector<float> y = read(*ds, "y", 0, 1);
  const std::vector<float> z = read(*ds, "z", 0, 1);
  ASSERT_EQ(y.size(), kNodes);
  for (std::size_t n = 0; n < kNodes; ++n) {
    EXPECT_EQ(static_cast<double>(y[n]), boxNode(n).y);
    EXPECT_EQ(static_cast<double>(z[n]), boxNode(n).z);
  }
}

TEST(DatasetOpenTest, MissingFileAndMisplacedOptions) {
  test::TempDir dir;
  auto missing = openDataset(dir.path() / "nothing.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::NotFound);
  expectContains(missing.error().message, "nothing.json: no such file");
  OpenOptions withQ;
  withQ.q = dir.path() / "a.q";
  auto raw = openDataset(writeRaw(dir.path()), withQ);
  ASSERT_FALSE(raw);
  EXPECT_EQ(raw.error().code, ErrorCode::InvalidArgument);
  expectContains(raw.error().message, "is a warpvis-raw file, which names its own fields");
}

// --- PLOT3D written here ------------------------------------------------------------------------------
// C binary, little-endian, float32, single block: the layout is forced through hints so that
// the test is about the dataset, not about layout detection.

void appendInts(std::vector<unsigned char>& out, std::initializer_list<std::int32_t> values) {
  for (std::int32_t v : values) {
    unsigned char b[4];
    std::memcpy(b, &v, 4);
    out.insert(out.end(), b, b + 4);
  }
}

void appendFloats(std::vector<unsigned char>& out, const std::vector<float>& values) {
  const auto* b = reinterpret_cast<const unsigned char*>(values.data());
  out.insert(out.end(), b, b + values.size() * sizeof(float));
}

void writeGrid(const fs::path& p, double shift = 0.0) {
  std::vector<unsigned char> bytes;
  appendInts(bytes, {4, 3, 2});
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<float> v;
    for (std::size_t n = 0; n < kNodes; ++n) v.push_back(static_cast<float>(boxNode(n)[axis] + shift));
    appendFloats(bytes, v);
  }
  writeBytes(p, bytes.data(), bytes.size());
}

// Q at node n: ρ = 1 + n/4 + offset, ρu = (2n, 0, -n), E = 100 + n.
float qValue(int component, std::size_t n, float offset) {
  const float fn = static_cast<float>(n);
  switch (component) {
    case 0: return 1.0f + fn * 0.25f + offset;
    case 1: return 2.0f * fn;
    case 2: return 0.0f;
    case 3: return -fn;
    default: return 100.0f + fn;
  }
}

void writeQ(const fs::path& p, float time, float offset = 0.0f) {
  std::vector<unsigned char> bytes;
  appendInts(bytes, {4, 3, 2});
  appendFloats(bytes, {0.5f, 3.0f, 1e6f, time});  // mach, alpha, re, time
  for (int c = 0; c < 5; ++c) {
    std::vector<float> v;
    for (std::size_t n = 0; n < kNodes; ++n) v.push_back(qValue(c, n, offset));
    appendFloats(bytes, v);
  }
  writeBytes(p, bytes.data(), bytes.size());
}

// Two function variables: f1 = n + offset, f2 = -n.
void writeFunction(const fs::path& p, float offset = 0.0f) {
  std::vector<unsigned char> bytes;
  appendInts(bytes, {4, 3, 2, 2});
  std::vector<float> f1, f2;
  for (std::size_t n = 0; n < kNodes; ++n) {
    f1.push_back(static_cast<float>(n) + offset);
    f2.push_back(-static_cast<float>(n));
  }
  appendFloats(bytes, f1);
  appendFloats(bytes, f2);
  writeBytes(p, bytes.data(), bytes.size());
}

OpenOptions cLittleSingle() {
  OpenOptions o;
  o.hints.encoding = grid::plot3d::Encoding::CBinary;
  o.hints.bigEndian = false;
  o.hints.realBytes = 4;
  o.hints.multiBlock = false;
  o.hints.iblank = false;
  return o;
}

const std::vector<std::string> kQuantities = {
    "density",  "momentum-x",  "momentum-y", "momentum-z",         "energy",
    "pressure", "temperature", "mach",       "velocity-magnitude", "vorticity-magnitude"};

TEST(DatasetPlot3dTest, GridQAndFunction) {
  test::TempDir dir;
  writeGrid(dir.path() / "g.xyz");
  writeQ(dir.path() / "g.q", 2.5f);
  writeFunction(dir.path() / "g.f");
  OpenOptions o = cLittleSingle();
  o.q = dir.path() / "g.q";
  o.function = dir.path() / "g.f";
  auto ds = openOrFail(dir.path() / "g.xyz", o);
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->name(), "g");
  EXPECT_EQ(ds->format(), GridFormat::Plot3d);
  std::vector<std::string> expected = kQuantities;
  expected.push_back("f1");
  expected.push_back("f2");
  EXPECT_EQ(fieldNames(*ds), expected);
  ASSERT_EQ(ds->steps().size(), 1u);
  EXPECT_EQ(ds->steps()[0].time, 2.5);  // the Q header's
  EXPECT_TRUE(hasNote(*ds, "g.q: freestream mach 0.5, alpha 3, re 1e+06, time 2.5"));
  ASSERT_EQ(ds->zones().size(), 1u);
  EXPECT_EQ(ds->zones()[0].node(3, 2, 1), glm::dvec3(3, 12, 101));

  const std::vector<float> rho = read(*ds, "density");
  const std::vector<float> mz = read(*ds, "momentum-z");
  const std::vector<float> p = read(*ds, "pressure");
  const std::vector<float> speed = read(*ds, "velocity-magnitude");
  const std::vector<float> f1 = read(*ds, "f1");
  const std::vector<float> f2 = read(*ds, "f2");
  ASSERT_EQ(rho.size(), kNodes);
  for (std::size_t n = 0; n < kNodes; ++n) {
    EXPECT_EQ(rho[n], qValue(0, n, 0.0f));
    EXPECT_EQ(mz[n], qValue(3, n, 0.0f));
    const auto r = static_cast<double>(qValue(0, n, 0.0f)), u = 2.0 * double(n) / r, w = -double(n) / r;
    const double kinetic = 0.5 * r * (u * u + w * w);
    EXPECT_FLOAT_EQ(p[n], static_cast<float>(0.4 * (100.0 + double(n) - kinetic))) << n;
    EXPECT_FLOAT_EQ(speed[n], static_cast<float>(std::sqrt(u * u + w * w))) << n;
    EXPECT_EQ(f1[n], static_cast<float>(n));
    EXPECT_EQ(f2[n], -static_cast<float>(n));
  }
  // The velocity field (2n, 0, -n)/ρ varies with the node index, so vorticity is defined.
  const std::vector<float> vorticity = read(*ds, "vorticity-magnitude");
  EXPECT_TRUE(std::all_of(vorticity.begin(), vorticity.end(), [](float v) { return std::isfinite(v); }));
}

TEST(DatasetPlot3dTest, BareGridGivesCoordinatesAndFunctionOnlyHasTimeZero) {
  test::TempDir dir;
  writeGrid(dir.path() / "g.xyz");
  writeFunction(dir.path() / "g.f");
  auto bare = openOrFail(dir.path() / "g.xyz", cLittleSingle());
  ASSERT_TRUE(bare);
  EXPECT_EQ(fieldNames(*bare), (std::vector<std::string>{"x", "y", "z"}));
  const std::vector<float> x = read(*bare, "x");
  for (std::size_t n = 0; n < x.size(); ++n) EXPECT_EQ(static_cast<double>(x[n]), boxNode(n).x);

  OpenOptions o = cLittleSingle();
  o.function = dir.path() / "g.f";
  auto fn = openOrFail(dir.path() / "g.xyz", o);
  ASSERT_TRUE(fn);
  EXPECT_EQ(fieldNames(*fn), (std::vector<std::string>{"f1", "f2"}));
  EXPECT_EQ(fn->steps()[0].time, 0.0);
}

TEST(DatasetPlot3dTest, MissingQFileIsNotFound) {
  test::TempDir dir;
  writeGrid(dir.path() / "g.xyz");
  OpenOptions o = cLittleSingle();
  o.q = dir.path() / "absent.q";
  auto ds = openDataset(dir.path() / "g.xyz", o);
  ASSERT_FALSE(ds);
  expectContains(ds.error().message, "absent.q");
}

json p3dDescriptor(const json& filenames) {
  return {{"auto-detect-format", false}, {"byte-order", "little"}, {"precision", 32},   {"multi-grid", false},
          {"format", "binary"},          {"language", "C"},        {"blanking", false}, {"filenames", filenames}};
}

TEST(DatasetPlot3dMetaTest, StepsOnOneGridReadLaterStepsOnDemand) {
  test::TempDir dir;
  writeGrid(dir.path() / "g.xyz");
  writeQ(dir.path() / "t0.q", 9.0f, 0.0f);  // the descriptor's times win over the Q headers'
  writeQ(dir.path() / "t1.q", 9.0f, 10.0f);
  writeFunction(dir.path() / "t0.f", 0.0f);
  writeFunction(dir.path() / "t1.f", 0.5f);
  // Listed out of order: the descriptor reader sorts by time.
  writeText(dir.path() / "series.p3d",
            p3dDescriptor({{{"time", 1.5}, {"xyz", "g.xyz"}, {"q", "t1.q"}, {"function", "t1.f"}},
                           {{"time", 0.5}, {"xyz", "g.xyz"}, {"q", "t0.q"}, {"function", "t0.f"}}})
                .dump());
  auto ds = openOrFail(dir.path() / "series.p3d");
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->name(), "series");
  EXPECT_EQ(ds->format(), GridFormat::Plot3dMeta);
  EXPECT_EQ(ds->fields().size(), kQuantities.size() + 2);
  ASSERT_EQ(ds->steps().size(), 2u);
  EXPECT_EQ(ds->steps()[0].time, 0.5);
  EXPECT_EQ(ds->steps()[1].time, 1.5);
  const std::vector<float> rho0 = read(*ds, "density", 0);
  const std::vector<float> rho1 = read(*ds, "density", 1);
  const std::vector<float> f1 = read(*ds, "f1", 1);
  ASSERT_EQ(rho1.size(), kNodes);
  for (std::size_t n = 0; n < kNodes; ++n) {
    EXPECT_EQ(rho0[n], qValue(0, n, 0.0f));
    EXPECT_EQ(rho1[n], qValue(0, n, 10.0f));
    EXPECT_EQ(f1[n], static_cast<float>(n) + 0.5f);
  }
  // A later step's file that goes bad after opening is an error on read, naming the file.
  writeText(dir.path() / "t1.q", "garbage");
  auto bad = ds->readScalars(0, 1, 0);
  ASSERT_FALSE(bad);
  expectContains(bad.error().message, "t1.q");
  EXPECT_TRUE(ds->readScalars(0, 0, 0));  // the first step stays in memory
}

TEST(DatasetPlot3dMetaTest, AGridPerStepIsAMovingGridOfGenerations) {
  test::TempDir dir;
  writeGrid(dir.path() / "g0.xyz");
  writeGrid(dir.path() / "g1.xyz", 0.5);
  writeQ(dir.path() / "t0.q", 0.0f);
  writeQ(dir.path() / "t1.q", 1.0f, 10.0f);
  writeQ(dir.path() / "t2.q", 2.0f, 20.0f);
  // Steps 0 and 2 share g0.xyz: two generations for three steps.
  writeText(dir.path() / "moving.p3d", p3dDescriptor({{{"time", 0}, {"xyz", "g0.xyz"}, {"q", "t0.q"}},
                                                      {{"time", 1}, {"xyz", "g1.xyz"}, {"q", "t1.q"}},
                                                      {{"time", 2}, {"xyz", "g0.xyz"}, {"q", "t2.q"}}})
                                           .dump());
  auto ds = openOrFail(dir.path() / "moving.p3d");
  ASSERT_TRUE(ds);
  EXPECT_TRUE(ds->movingGrid());
  EXPECT_EQ(ds->gridGenerations(), 2u);
  EXPECT_EQ(ds->gridGeneration(0), 0u);
  EXPECT_EQ(ds->gridGeneration(1), 1u);
  EXPECT_EQ(ds->gridGeneration(2), 0u);
  auto g1 = ds->readGrid(1);
  ASSERT_TRUE(g1) << g1.error().message;
  ASSERT_EQ(g1->size(), 1u);
  for (std::size_t n = 0; n < kNodes; ++n) {
    EXPECT_EQ((*g1)[0].coords()[n], boxNode(n) + glm::dvec3(0.5)) << n;
    EXPECT_EQ(ds->zones()[0].coords()[n], boxNode(n)) << n;
  }
  EXPECT_EQ(read(*ds, "density", 1)[3], qValue(0, 3, 10.0f));
  expectContains(ds->readGrid(2).error().message, "grid generation 2 is out of range (it has 2)");
  bool noted = false;
  for (const std::string& n : ds->notes()) noted = noted || n.find("a moving grid: 2 grid files for 3 steps") == 0;
  EXPECT_TRUE(noted);

  // A grid rewritten with other dims after opening: an error on read, naming the file.
  fs::copy_file(dir.path() / "g1.xyz", dir.path() / "g1.keep");
  {
    std::vector<unsigned char> bytes;
    appendInts(bytes, {6, 2, 2});
    appendFloats(bytes, std::vector<float>(3 * kNodes, 1.0f));
    writeBytes(dir.path() / "g1.xyz", bytes.data(), bytes.size());
  }
  auto bad = ds->readGrid(1);
  ASSERT_FALSE(bad);
  expectContains(bad.error().message, "g1.xyz block 0 is 6x2x2, g0.xyz 4x3x2; a moving grid keeps its dims");
  fs::rename(dir.path() / "g1.keep", dir.path() / "g1.xyz");
}

TEST(DatasetPlot3dMetaTest, GridsThatDoNotFitAndUnevenStepsAreRefused) {
  test::TempDir dir;
  writeGrid(dir.path() / "g0.xyz");
  {
    std::vector<unsigned char> bytes;  // 5x3x2: another size
    appendInts(bytes, {5, 3, 2});
    appendFloats(bytes, std::vector<float>(3 * 30, 1.0f));
    writeBytes(dir.path() / "wide.xyz", bytes.data(), bytes.size());
  }
  writeQ(dir.path() / "t0.q", 0.0f);
  writeQ(dir.path() / "t1.q", 1.0f);
  writeText(dir.path() / "wide.p3d", p3dDescriptor({{{"time", 0}, {"xyz", "g0.xyz"}, {"q", "t0.q"}},
                                                    {{"time", 1}, {"xyz", "wide.xyz"}, {"q", "t1.q"}}})
                                         .dump());
  expectContains(openError(dir.path() / "wide.p3d"),
                 "step 1 (t = 1) names grid 'wide.xyz' (1 block(s), the first 5x3x2), step 0 'g0.xyz' (1, 4x3x2): the "
                 "grids of a moving grid must have the same blocks and dims");
  writeGrid(dir.path() / "g1.xyz", 0.5);
  writeText(dir.path() / "bare.p3d",
            p3dDescriptor({{{"time", 0}, {"xyz", "g0.xyz"}}, {{"time", 1}, {"xyz", "g1.xyz"}}}).dump());
  expectContains(openError(dir.path() / "bare.p3d"), "a moving grid needs a field to show");
  writeText(dir.path() / "uneven.p3d",
            p3dDescriptor({{{"time", 0}, {"xyz", "g0.xyz"}, {"q", "t0.q"}}, {{"time", 1}, {"xyz", "g0.xyz"}}}).dump());
  expectContains(openError(dir.path() / "uneven.p3d"), "step 1 (t = 1) names no \"q\" file, step 0 does");
}

// --- VTK written here ----------------------------------------------------------------------------------

std::string asciiArray(const std::string& name, int components, const std::vector<double>& values) {
  std::string out = "<DataArray type=\"Float64\" Name=\"" + name + "\" NumberOfComponents=\"" +
                    std::to_string(components) + "\" format=\"ascii\">";
  for (double v : values) out += std::to_string(v) + " ";
  return out + "</DataArray>\n";
}

// The box grid with a scalar T = n + offset and a vector V = (3, 4, 0) * n.
std::string boxVts(double offset, int ni = 4) {
  std::vector<double> points, t, v;
  const std::size_t nodes = static_cast<std::size_t>(ni) * 6;
  for (std::size_t n = 0; n < nodes; ++n) {
    const double i = static_cast<double>(n % static_cast<std::size_t>(ni));
    const double j = static_cast<double>((n / static_cast<std::size_t>(ni)) % 3);
    const double k = static_cast<double>(n / (static_cast<std::size_t>(ni) * 3));
    points.insert(points.end(), {i, 10.0 + j, 100.0 + k});
    t.push_back(static_cast<double>(n) + offset);
    v.insert(v.end(), {3.0 * double(n), 4.0 * double(n), 0.0});
  }
  const std::string extent = "0 " + std::to_string(ni - 1) + " 0 2 0 1";
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"StructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
         "<StructuredGrid WholeExtent=\"" +
         extent + "\">\n<Piece Extent=\"" + extent + "\">\n<PointData>\n" + asciiArray("T", 1, t) +
         asciiArray("V", 3, v) + "</PointData>\n<Points>\n" + asciiArray("Points", 3, points) +
         "</Points>\n</Piece>\n</StructuredGrid>\n</VTKFile>\n";
}

std::string pvd(const std::string& dataSets) {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n" + dataSets +
         "</Collection>\n</VTKFile>\n";
}

TEST(DatasetVtkTest, ScalarsByNameVectorsByMagnitude) {
  test::TempDir dir;
  writeText(dir.path() / "box.vts", boxVts(0.5));
  auto ds = openOrFail(dir.path() / "box.vts");
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->name(), "box");
  EXPECT_EQ(ds->format(), GridFormat::Vtk);
  EXPECT_EQ(fieldNames(*ds), (std::vector<std::string>{"T", "V_magnitude"}));
  ASSERT_EQ(ds->steps().size(), 1u);
  const std::vector<float> t = read(*ds, "T");
  const std::vector<float> v = read(*ds, "V_magnitude");
  ASSERT_EQ(v.size(), kNodes);
  for (std::size_t n = 0; n < kNodes; ++n) {
    EXPECT_EQ(t[n], static_cast<float>(n) + 0.5f);
    EXPECT_EQ(v[n], 5.0f * static_cast<float>(n));  // |(3n, 4n, 0)|
  }
}

TEST(DatasetVtkTest, PvdTimesAreStepsAndPartsAreZones) {
  test::TempDir dir;
  writeText(dir.path() / "a0.vts", boxVts(0.0));
  writeText(dir.path() / "b0.vts", boxVts(100.0));
  writeText(dir.path() / "a1.vts", boxVts(1.0));
  writeText(dir.path() / "b1.vts", boxVts(101.0));
  writeText(dir.path() / "series.pvd", pvd("<DataSet timestep=\"0.25\" part=\"1\" file=\"b1.vts\"/>\n"
                                           "<DataSet timestep=\"0.25\" part=\"0\" file=\"a1.vts\"/>\n"
                                           "<DataSet timestep=\"0\" part=\"0\" file=\"a0.vts\"/>\n"
                                           "<DataSet timestep=\"0\" part=\"1\" file=\"b0.vts\"/>\n"));
  auto ds = openOrFail(dir.path() / "series.pvd");
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->name(), "series");
  ASSERT_EQ(ds->zones().size(), 2u);
  EXPECT_EQ(ds->zones()[0].name(), "a0");
  EXPECT_EQ(ds->zones()[1].name(), "b0");
  ASSERT_EQ(ds->steps().size(), 2u);
  EXPECT_EQ(ds->steps()[1].time, 0.25);
  EXPECT_EQ(read(*ds, "T", 0, 1)[3], 103.0f);
  EXPECT_EQ(read(*ds, "T", 1, 0)[3], 4.0f);  // re-read from a1.vts
  EXPECT_EQ(read(*ds, "T", 1, 1)[3], 104.0f);
  EXPECT_EQ(read(*ds, "V_magnitude", 1, 1)[3], 15.0f);
}

TEST(DatasetVtkTest, PvdPiecesThatMoveTheirPointsAreGridGenerations) {
  test::TempDir dir;
  writeText(dir.path() / "a0.vts", boxVts(0.0));
  writeText(dir.path() / "a1.vts", boxVts(1.0));  // the same points
  std::string moved = boxVts(2.0);
  // Shift the first point's x (ascii "0.000000 10.000000 100.000000" starts the Points array).
  const auto points = moved.find("Name=\"Points\"");
  const auto first = moved.find(">", points) + 1;
  moved.replace(first, 8, "0.250000");
  writeText(dir.path() / "a2.vts", moved);
  writeText(dir.path() / "moving.pvd", pvd("<DataSet timestep=\"0\" file=\"a0.vts\"/>\n"
                                           "<DataSet timestep=\"1\" file=\"a1.vts\"/>\n"
                                           "<DataSet timestep=\"2\" file=\"a2.vts\"/>\n"));
  auto ds = openOrFail(dir.path() / "moving.pvd");
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->gridGenerations(), 2u);
  EXPECT_EQ(ds->gridGeneration(1), 0u);
  EXPECT_EQ(ds->gridGeneration(2), 1u);
  auto g = ds->readGrid(1);
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ((*g)[0].coords()[0], glm::dvec3(0.25, 10.0, 100.0));
  EXPECT_EQ(ds->zones()[0].coords()[0], glm::dvec3(0.0, 10.0, 100.0));
  EXPECT_EQ((*g)[0].coords()[1], ds->zones()[0].coords()[1]);
  EXPECT_EQ(read(*ds, "T", 2, 0)[3], 5.0f);
}

TEST(DatasetVtkTest, PvdEntriesThatDoNotFitAreRefused) {
  test::TempDir dir;
  writeText(dir.path() / "a.vts", boxVts(0.0));
  writeText(dir.path() / "wide.vts", boxVts(0.0, 5));
  writeText(dir.path() / "dims.pvd", pvd("<DataSet timestep=\"0\" file=\"a.vts\"/>\n"
                                         "<DataSet timestep=\"1\" file=\"wide.vts\"/>\n"));
  const std::string dims = openError(dir.path() / "dims.pvd");
  expectContains(dims, "wide.vts is 5x3x2");
  expectContains(dims, "a.vts 4x3x2; every step must have the first step's grid dims");
  std::string noVector = boxVts(0.0);
  const auto at = noVector.find("<DataArray type=\"Float64\" Name=\"V\"");
  noVector.erase(at, noVector.find("</DataArray>", at) + 13 - at);
  writeText(dir.path() / "novector.vts", noVector);
  writeText(dir.path() / "arrays.pvd", pvd("<DataSet timestep=\"0\" file=\"a.vts\"/>\n"
                                           "<DataSet timestep=\"1\" file=\"novector.vts\"/>\n"));
  const std::string arrays = openError(dir.path() / "arrays.pvd");
  expectContains(arrays, "novector.vts has T(1), ");
  expectContains(arrays, "a.vts T(1), V(3); every step must have the same point arrays");
  writeText(dir.path() / "parts.pvd", pvd("<DataSet timestep=\"0\" part=\"0\" file=\"a.vts\"/>\n"
                                          "<DataSet timestep=\"0\" part=\"1\" file=\"a.vts\"/>\n"
                                          "<DataSet timestep=\"1\" part=\"0\" file=\"a.vts\"/>\n"));
  expectContains(openError(dir.path() / "parts.pvd"), "time 1 has 1 part(s), time 0 2");
}

// --- real datasets ------------------------------------------------------------------------------------
// READMEs print rounded numbers: tolerances are half a unit of the last printed digit, widened
// to float32's resolution where the value is read as float32 here.

void expectRange(std::pair<double, double> r, double lo, double hi, double tol, const std::string& what) {
  EXPECT_NEAR(r.first, lo, tol) << what << " min";
  EXPECT_NEAR(r.second, hi, tol) << what << " max";
}

TEST(DatasetRealDataTest, BluntFinGridAndQ) {
  WARPVIS_SHARED_DATA(xyz, "blunt-fin/bluntfinxyz.bin");
  WARPVIS_SHARED_DATA(q, "blunt-fin/bluntfinq.bin");
  OpenOptions o;
  o.q = q;
  auto ds = openOrFail(xyz, o);
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->name(), "bluntfinxyz");
  EXPECT_EQ(fieldNames(*ds), kQuantities);
  ASSERT_EQ(ds->steps().size(), 1u);
  EXPECT_NEAR(ds->steps()[0].time, 1.3911, 1e-6);
  EXPECT_TRUE(hasNote(*ds, "bluntfinq.bin: freestream mach 2.95, alpha 0, re 2.1e+06, time 1.3911"));
  ASSERT_EQ(ds->zones().size(), 1u);
  EXPECT_EQ(ds->zones()[0].dims(), (grid::Dims{40, 32, 32}));
  expectRange(finiteRange(read(*ds, "density")), 0.1926, 4.9775, 5e-5, "density");
  expectRange(finiteRange(read(*ds, "momentum-x")), -2.1835, 5.7903, 5e-5, "x-momentum");
  expectRange(finiteRange(read(*ds, "energy")), 0.768957, 25.161, 5e-4, "energy");
  // No-slip walls stop the flow (Mach 0 there); the expansion around the fin goes past the
  // freestream's 2.95 (to about 3.39), but not far past it.
  const auto [mlo, mhi] = finiteRange(read(*ds, "mach"));
  EXPECT_EQ(mlo, 0.0);
  EXPECT_GT(mhi, 2.95);
  EXPECT_LT(mhi, 3.5);
  for (const std::string& f : kQuantities) {
    const std::vector<float> v = read(*ds, f);
    EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); })) << f;
  }
}

TEST(DatasetRealDataTest, BluntFinBareGridOffersCoordinates) {
  WARPVIS_SHARED_DATA(xyz, "blunt-fin/bluntfinxyz.bin");
  auto ds = openOrFail(xyz);
  ASSERT_TRUE(ds);
  EXPECT_EQ(fieldNames(*ds), (std::vector<std::string>{"x", "y", "z"}));
  expectRange(finiteRange(read(*ds, "x")), -7.815747, 14.362204, 5e-7, "x");
  expectRange(finiteRange(read(*ds, "y")), 0.0, 8.327559, 5e-7, "y");
  expectRange(finiteRange(read(*ds, "z")), 0.0, 5.724251, 5e-7, "z");
}

// The combustor's stagnation energy is 0 everywhere (README), so its pressure is negative and its
// Mach number has no speed of sound: NaN, kept as such.
TEST(DatasetRealDataTest, CombustorMachIsNanWhereThePressureIsNegative) {
  WARPVIS_SHARED_DATA(xyz, "combustor/combxyz.bin");
  WARPVIS_SHARED_DATA(q, "combustor/combq.bin");
  OpenOptions o;
  o.q = q;
  auto ds = openOrFail(xyz, o);
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->steps()[0].time, 0.0);
  expectRange(finiteRange(read(*ds, "density")), 0.1978131, 0.71041924, 5e-8, "density");
  const std::vector<float> energy = read(*ds, "energy");
  EXPECT_TRUE(std::all_of(energy.begin(), energy.end(), [](float e) { return e == 0.0f; }));
  const std::vector<float> p = read(*ds, "pressure");
  EXPECT_TRUE(std::all_of(p.begin(), p.end(), [](float x) { return x <= 0.0f; }));
  const std::vector<float> mach = read(*ds, "mach");
  EXPECT_GT(std::count_if(mach.begin(), mach.end(), [](float m) { return std::isnan(m); }), 0);
}

TEST(DatasetRealDataTest, LoxPostDensityIsOneEverywhere) {
  WARPVIS_SHARED_DATA(xyz, "lox-post/postxyz.bin");
  WARPVIS_SHARED_DATA(q, "lox-post/postq.bin");
  OpenOptions o;
  o.q = q;
  auto ds = openOrFail(xyz, o);
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->steps()[0].time, 46.0);
  EXPECT_TRUE(hasNote(*ds, "freestream mach 1, alpha 1, re 1000, time 46"));
  EXPECT_EQ(ds->zones()[0].dims(), (grid::Dims{38, 76, 38}));
  ASSERT_TRUE(ds->zones()[0].iblank());
  expectRange(finiteRange(read(*ds, "density")), 1.0, 1.0, 0.0, "density");
  expectRange(finiteRange(read(*ds, "momentum-y")), -0.67563146, 0.6854044, 5e-8, "y-momentum");
}

TEST(DatasetRealDataTest, DeltaWingPlot3dAndCgnsAgreeExactly) {
  WARPVIS_SHARED_DATA(xyz, "delta-wing/plot3d/deltaxyz.bin");
  WARPVIS_SHARED_DATA(q, "delta-wing/plot3d/deltaq.bin");
  WARPVIS_SHARED_DATA(cgns, "delta-wing/delta_vertex.cgns.gz");
  OpenOptions o;
  o.q = q;
  auto p3d = openOrFail(xyz, o);
  auto cg = openOrFail(cgns);
  ASSERT_TRUE(p3d && cg);
  EXPECT_TRUE(hasNote(*p3d, "freestream mach 0.3, alpha 20.5, re 500000, time 0"));
  EXPECT_EQ(cg->name(), "delta_vertex");
  EXPECT_EQ(cg->format(), GridFormat::Cgns);
  EXPECT_EQ(fieldNames(*cg),
            (std::vector<std::string>{"Density", "MomentumX", "MomentumY", "MomentumZ", "EnergyStagnationDensity"}));
  ASSERT_EQ(cg->steps().size(), 1u);
  EXPECT_EQ(cg->steps()[0].time, 0.0);
  ASSERT_EQ(cg->zones().size(), 1u);
  EXPECT_EQ(cg->zones()[0].dims(), (grid::Dims{37, 65, 65}));
  expectRange(finiteRange(read(*cg, "Density")), 0.864386, 1.016187, 5e-7, "Density");
  expectRange(finiteRange(read(*cg, "MomentumZ")), -0.191791, 0.310682, 5e-7, "MomentumZ");
  // The README: plot3d/ holds the very same float32 numbers as the CGNS file.
  EXPECT_EQ(read(*p3d, "density"), read(*cg, "Density"));
  EXPECT_EQ(read(*p3d, "energy"), read(*cg, "EnergyStagnationDensity"));
}

TEST(DatasetRealDataTest, ConstrictingChannelTwelveZonesCellDataAveraged) {
  for (const char* file :
       {"constricting-channel-cgns/sqnz_s.hdf.cgns.gz", "constricting-channel-cgns/sqnz_s.adf.cgns.gz"}) {
    SCOPED_TRACE(file);
    WARPVIS_SHARED_DATA(path, file);
    auto ds = openOrFail(path);
    ASSERT_TRUE(ds);
    ASSERT_EQ(ds->zones().size(), 12u);
    EXPECT_EQ(ds->zones()[0].name(), "dom1_1_1_1");
    EXPECT_EQ(fieldNames(*ds),
              (std::vector<std::string>{"Density", "MomentumX", "MomentumY", "MomentumZ", "EnergyStagnationDensity"}));
    ASSERT_EQ(ds->steps().size(), 1u);
    EXPECT_TRUE(hasNote(*ds, "averaged to nodes"));
    // Node averages of cell values lie within the cells' range (README: [0.160092, 0.973551]).
    const auto [lo, hi] = rangeOverZones(*ds, "Density");
    EXPECT_GE(lo, 0.160092 - 5e-7);
    EXPECT_LE(hi, 0.973551 + 5e-7);
    EXPECT_LT(lo, hi);
    auto outOfRange = ds->readScalars(0, 0, 12);
    ASSERT_FALSE(outOfRange);
    expectContains(outOfRange.error().message, "zone 12 is out of range (it has 12)");
  }
}

TEST(DatasetRealDataTest, MultiElementAirfoilEightFieldsFourZones) {
  WARPVIS_SHARED_DATA(path, "multielement-airfoil-cgns/multi_hdf5.cgns.gz");
  auto ds = openOrFail(path);
  ASSERT_TRUE(ds);
  ASSERT_EQ(ds->zones().size(), 4u);
  EXPECT_EQ(ds->zones()[3].dims(), (grid::Dims{2, 321, 17}));
  EXPECT_EQ(fieldNames(*ds),
            (std::vector<std::string>{"Density", "MomentumX", "MomentumY", "MomentumZ", "EnergyStagnationDensity",
                                      "ViscosityEddy", "TurbulentDistance", "TurbulentSANuTilde"}));
  ASSERT_EQ(ds->steps().size(), 1u);
  const auto [lo, hi] = rangeOverZones(*ds, "Density");
  EXPECT_GE(lo, 0.706337 - 5e-7);
  EXPECT_LE(hi, 1.01972 + 5e-6);
  expectRange(rangeOverZones(*ds, "MomentumY"), 0.0, 0.0, 0.0, "MomentumY");
}

TEST(DatasetRealDataTest, ButterflyGridOnlyOffersCoordinates) {
  WARPVIS_SHARED_DATA(path, "butterfly-5blocks-cgns/5blocks.cgns.gz");
  auto ds = openOrFail(path);
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->name(), "5blocks");
  ASSERT_EQ(ds->zones().size(), 5u);
  EXPECT_EQ(fieldNames(*ds), (std::vector<std::string>{"x", "y", "z"}));
  ASSERT_EQ(ds->steps().size(), 1u);
  expectRange(rangeOverZones(*ds, "x"), -305.841, 342.527, 5e-4, "x");
}

// VTK's multi.p3d: Fortran multi-block grid, Q and function file; the README says the function
// file's two variables are the Q file's density and energy.
TEST(DatasetRealDataTest, VtkMultiP3dFunctionEqualsDensityAndEnergy) {
  WARPVIS_SHARED_DATA(path, "vtk-plot3d-format-tests/multi.p3d");
  auto ds = openOrFail(path);
  ASSERT_TRUE(ds);
  std::vector<std::string> expected = kQuantities;
  expected.push_back("f1");
  expected.push_back("f2");
  EXPECT_EQ(fieldNames(*ds), expected);
  ASSERT_EQ(ds->steps().size(), 1u);
  EXPECT_EQ(ds->steps()[0].time, 0.0);  // the descriptor's, not the Q header's 1.3911
  ASSERT_EQ(ds->zones().size(), 2u);
  for (std::size_t z = 0; z < 2; ++z) {
    EXPECT_EQ(ds->zones()[z].dims(), (grid::Dims{8, 12, 12}));
    EXPECT_EQ(read(*ds, "f1", 0, z), read(*ds, "density", 0, z)) << z;
    EXPECT_EQ(read(*ds, "f2", 0, z), read(*ds, "energy", 0, z)) << z;
  }
  expectRange(finiteRange(read(*ds, "density", 0, 0)), 0.29036, 4.8283, 5e-5, "block 0 density");
  expectRange(finiteRange(read(*ds, "energy", 0, 1)), 0.78864, 17.232, 5e-4, "block 1 energy");
}

TEST(DatasetRealDataTest, OverflowQOnTheFortranGrid) {
  WARPVIS_SHARED_DATA(xyz, "vtk-plot3d-format-tests/multi-bin.xyz");
  WARPVIS_SHARED_DATA(q, "vtk-plot3d-format-tests/multi-bin-oflow.q");
  OpenOptions o;
  o.q = q;
  auto ds = openOrFail(xyz, o);
  ASSERT_TRUE(ds);
  EXPECT_NEAR(ds->steps()[0].time, 1.3911, 1e-6);
  expectRange(finiteRange(read(*ds, "density", 0, 1)), 0.19896, 3.1799, 5e-5, "block 1 density");
}

// test.p3d fakes a time series with two different grids, and names files of ../combustor and
// ../blunt-fin as if they sat beside it: as shipped it cannot be opened; gathered into one
// folder, it is a moving grid.
TEST(DatasetRealDataTest, VtkTestP3dIsAMovingGrid) {
  WARPVIS_SHARED_DATA(p3d, "vtk-plot3d-format-tests/test.p3d");
  WARPVIS_SHARED_DATA(combustor, "combustor");
  WARPVIS_SHARED_DATA(bluntFin, "blunt-fin");
  expectContains(openError(p3d), "'combxyz.bin', which does not exist");
  test::TempDir dir;
  fs::copy_file(p3d, dir.path() / "test.p3d");
  for (const fs::path& f :
       {combustor / "combxyz.bin", combustor / "combq.bin", bluntFin / "bluntfinxyz.bin", bluntFin / "bluntfinq.bin"}) {
    fs::copy_file(f, dir.path() / f.filename());
  }
  // Its steps name the combustor's and the blunt fin's grids: no moving grid can be both.
  expectContains(openError(dir.path() / "test.p3d"),
                 "step 1 (t = 4.5) names grid 'bluntfinxyz.bin' (1 block(s), the "
                 "first 40x32x32), step 0 'combxyz.bin' (1, 57x33x25)");
}

TEST(DatasetRealDataTest, CombustorVtsPieces) {
  WARPVIS_SHARED_DATA(piece0, "combustor/vts-pieces/multicomb_0.vts");
  auto ds = openOrFail(piece0);
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->name(), "multicomb_0");
  EXPECT_EQ(fieldNames(*ds), (std::vector<std::string>{"Density", "Momentum_magnitude", "StagnationEnergy"}));
  EXPECT_EQ(ds->zones()[0].dims(), (grid::Dims{6, 12, 9}));
  expectRange(finiteRange(read(*ds, "Density")), 0.20300934, 0.71041924, 1e-8, "Density");
  expectRange(finiteRange(read(*ds, "StagnationEnergy")), 0.0, 0.0, 0.0, "StagnationEnergy");
  const std::vector<float> momentum = read(*ds, "Momentum_magnitude");
  EXPECT_TRUE(std::all_of(momentum.begin(), momentum.end(), [](float m) { return m >= 0.0f && std::isfinite(m); }));
}

// The three pieces as the parts of one time (three zones), and as three times (refused: dims differ).
TEST(DatasetRealDataTest, CombustorPiecesInAPvd) {
  WARPVIS_SHARED_DATA(pieces, "combustor/vts-pieces");
  test::TempDir dir;
  for (int p = 0; p < 3; ++p) {
    const std::string name = "multicomb_" + std::to_string(p) + ".vts";
    fs::copy_file(pieces / name, dir.path() / name);
  }
  writeText(dir.path() / "parts.pvd", pvd("<DataSet timestep=\"0\" part=\"0\" file=\"multicomb_0.vts\"/>\n"
                                          "<DataSet timestep=\"0\" part=\"1\" file=\"multicomb_1.vts\"/>\n"
                                          "<DataSet timestep=\"0\" part=\"2\" file=\"multicomb_2.vts\"/>\n"));
  auto parts = openOrFail(dir.path() / "parts.pvd");
  ASSERT_TRUE(parts);
  ASSERT_EQ(parts->zones().size(), 3u);
  ASSERT_EQ(parts->steps().size(), 1u);
  expectRange(finiteRange(read(*parts, "Density", 0, 1)), 0.19899878, 0.63863856, 1e-8, "piece 1 Density");
  expectRange(finiteRange(read(*parts, "Density", 0, 2)), 0.21289228, 0.63989735, 1e-8, "piece 2 Density");
  writeText(dir.path() / "times.pvd", pvd("<DataSet timestep=\"0\" file=\"multicomb_0.vts\"/>\n"
                                          "<DataSet timestep=\"1\" file=\"multicomb_1.vts\"/>\n"));
  expectContains(openError(dir.path() / "times.pvd"), "multicomb_1.vts is 8x12x9");
}

// The same pieces in a VTK multiblock (.vtm): its .vts leaves, nested blocks included, in
// document order, are the zones of one step; the same pieces as numbered files with
// OpenOptions::pieces; a leaf that is not a structured grid or leaves the folder is refused.
TEST(DatasetRealDataTest, CombustorPiecesInAVtmAndAsNumberedPieces) {
  WARPVIS_SHARED_DATA(pieces, "combustor/vts-pieces");
  test::TempDir dir;
  for (int p = 0; p < 3; ++p) {
    const std::string name = "multicomb_" + std::to_string(p) + ".vts";
    fs::copy_file(pieces / name, dir.path() / name);
  }
  auto vtm = [](const std::string& body) {
    return "<?xml version=\"1.0\"?>\n<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\">\n"
           "<vtkMultiBlockDataSet>\n" +
           body + "</vtkMultiBlockDataSet>\n</VTKFile>\n";
  };
  writeText(dir.path() / "blocks.vtm", vtm("<Block index=\"0\"><DataSet index=\"0\" file=\"multicomb_2.vts\"/>"
                                           "<DataSet index=\"1\" file=\"\"/></Block>\n"
                                           "<DataSet index=\"1\" file=\"multicomb_0.vts\"/>\n"
                                           "<Block index=\"2\"><Block index=\"0\">"
                                           "<DataSet index=\"0\" file=\"multicomb_1.vts\"/></Block></Block>\n"));
  auto blocks = openOrFail(dir.path() / "blocks.vtm");
  ASSERT_TRUE(blocks);
  ASSERT_EQ(blocks->zones().size(), 3u);
  EXPECT_EQ(blocks->zones()[0].name(), "multicomb_2");
  EXPECT_EQ(blocks->zones()[1].name(), "multicomb_0");
  EXPECT_EQ(blocks->zones()[2].name(), "multicomb_1");
  expectRange(finiteRange(read(*blocks, "Density", 0, 2)), 0.19899878, 0.63863856, 1e-8, "piece 1 Density");

  OpenOptions numbered;
  numbered.pieces = {dir.path() / "multicomb_1.vts", dir.path() / "multicomb_2.vts"};
  auto three = openDataset(dir.path() / "multicomb_0.vts", numbered);
  ASSERT_TRUE(three) << three.error().message;
  ASSERT_EQ((*three)->zones().size(), 3u);
  expectRange(finiteRange(read(**three, "Density", 0, 2)), 0.21289228, 0.63989735, 1e-8, "piece 2 Density");

  writeText(dir.path() / "unstructured.vtm", vtm("<DataSet index=\"0\" file=\"cells.vtu\"/>\n"));
  expectContains(openError(dir.path() / "unstructured.vtm"), "only StructuredGrid pieces (.vts)");
  writeText(dir.path() / "escape.vtm", vtm("<DataSet index=\"0\" file=\"../multicomb_0.vts\"/>\n"));
  expectContains(openError(dir.path() / "escape.vtm"), "leaves the .vtm's folder");
  writeText(dir.path() / "empty.vtm", vtm(""));
  expectContains(openError(dir.path() / "empty.vtm"), "holds no <DataSet> with a file");
  OpenOptions wrong;
  wrong.pieces = {dir.path() / "multicomb_1.vts"};
  auto refused = openDataset(dir.path() / "blocks.vtm", wrong);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("names its own pieces"), std::string::npos) << refused.error().message;
}

}  // namespace
}  // namespace warpvis::dataset
