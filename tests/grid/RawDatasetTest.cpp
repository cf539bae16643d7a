#include <warpvis/grid/DemoDataset.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Synthetic.h>

#include "TempDir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <bit>
#include <cstring>
#include <fstream>

namespace warpvis::grid {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void writeBytes(const fs::path& p, const std::vector<unsigned char>& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

template <class T>
std::vector<unsigned char> encode(const std::vector<T>& values, bool bigEndian) {
  std::vector<unsigned char> out(values.size() * sizeof(T));
  std::memcpy(out.data(), values.data(), out.size());
  if (bigEndian) {
    for (size_t v = 0; v < values.size(); ++v)
      std::reverse(out.begin() + long(v * sizeof(T)), out.begin() + long((v + 1) * sizeof(T)));
  }
  return out;
}

void writeJson(const fs::path& p, const json& j) {
  std::ofstream(p) << j.dump();
}

json descriptor(const std::string& coordFile, const std::string& dtype, const std::string& endian,
                const std::string& layout) {
  return {{"format", "warpvis-raw"},
          {"version", 1},
          {"name", "t"},
          {"zones",
           {{{"name", "z"},
             {"dims", {2, 2, 2}},
             {"coordinates", {{"file", coordFile}, {"dtype", dtype}, {"endian", endian}, {"layout", layout}}}}}},
          {"fields", json::array()}};
}

std::string errorOf(const Result<Zone>& r) {
  return r ? std::string("(no error)") : r.error().message;
}

TEST(RawDatasetTest, RoundTripsZonesAndSteps) {
  test::TempDir dir;
  auto zone = makeShellSector({Dims{7, 6, 5}});
  ASSERT_TRUE(zone);
  const OrbitingBlobs f = OrbitingBlobs::demo();
  std::vector<std::vector<std::vector<float>>> steps = {{f.sample(*zone, 0.0)}, {f.sample(*zone, 0.5)}};
  ASSERT_TRUE(writeRawDataset(dir.path() / "ds.json", "ds", {*zone}, {"density"}, {0.0, 0.5}, {steps}));

  auto ds = RawDataset::open(dir.path() / "ds.json");
  ASSERT_TRUE(ds) << ds.error().message;
  ASSERT_EQ(ds->desc().zones.size(), 1u);
  ASSERT_EQ(ds->desc().fields.size(), 1u);
  EXPECT_EQ(ds->desc().fields[0].steps[1].time, 0.5);
  auto back = ds->readZone(0);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->dims(), zone->dims());
  EXPECT_EQ(back->coords(), zone->coords());  // float64 on disk: bit-exact
  auto s1 = ds->readStep(0, 1, 0);
  ASSERT_TRUE(s1);
  EXPECT_EQ(*s1, steps[1][0]);
}

TEST(RawDatasetTest, ReadsBigEndianPlanarFloat32Coordinates) {
  test::TempDir dir;
  // Node n of a 2x2x2 grid at (n, 10 + n, 100 + n); planar stores all x, then y, then z.
  std::vector<float> planar;
  for (int axis = 0; axis < 3; ++axis)
    for (int n = 0; n < 8; ++n) planar.push_back(float(n + (axis == 1 ? 10 : axis == 2 ? 100 : 0)));
  writeBytes(dir.path() / "c.be", encode(planar, true));
  writeJson(dir.path() / "d.json", descriptor("c.be", "float32", "big", "planar"));
  auto ds = RawDataset::open(dir.path() / "d.json");
  ASSERT_TRUE(ds) << ds.error().message;
  auto z = ds->readZone(0);
  ASSERT_TRUE(z) << errorOf(z);
  for (int n = 0; n < 8; ++n) EXPECT_EQ(z->coords()[size_t(n)], glm::dvec3(n, 10 + n, 100 + n));
}

TEST(RawDatasetTest, TruncatedCoordinatesNameTheFileAndSizes) {
  test::TempDir dir;
  writeBytes(dir.path() / "c.f64", std::vector<unsigned char>(8 * 23));  // 24 doubles needed
  writeJson(dir.path() / "d.json", descriptor("c.f64", "float64", "little", "interleaved"));
  auto ds = RawDataset::open(dir.path() / "d.json");
  ASSERT_TRUE(ds);
  auto z = ds->readZone(0);
  ASSERT_FALSE(z);
  EXPECT_NE(errorOf(z).find("c.f64: holds 184 bytes, expected 192 (24 values of float64)"), std::string::npos)
      << errorOf(z);
}

TEST(RawDatasetTest, NonFiniteCoordinatesAreRefused) {
  test::TempDir dir;
  std::vector<double> c(24, 1.0);
  c[13] = std::numeric_limits<double>::infinity();
  writeBytes(dir.path() / "c.f64", encode(c, false));
  writeJson(dir.path() / "d.json", descriptor("c.f64", "float64", "little", "interleaved"));
  auto ds = RawDataset::open(dir.path() / "d.json");
  ASSERT_TRUE(ds);
  auto z = ds->readZone(0);
  EXPECT_NE(errorOf(z).find("node 4 has a non-finite coordinate"), std::string::npos) << errorOf(z);
}

struct BadDescriptorCase {
  const char* name;
  json patch;            // merged into a valid descriptor
  const char* expected;  // substring of the error
};

class RawDatasetBadDescriptorTest : public ::testing::TestWithParam<BadDescriptorCase> {};

TEST_P(RawDatasetBadDescriptorTest, FailsWithAClearMessage) {
  test::TempDir dir;
  json j = descriptor("c.f64", "float64", "little", "interleaved");
  j.merge_patch(GetParam().patch);
  writeJson(dir.path() / "d.json", j);
  auto ds = RawDataset::open(dir.path() / "d.json");
  ASSERT_FALSE(ds);
  EXPECT_NE(ds.error().message.find(GetParam().expected), std::string::npos) << ds.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, RawDatasetBadDescriptorTest,
    ::testing::Values(
        BadDescriptorCase{"format", {{"format", "other"}}, "\"format\" must be \"warpvis-raw\""},
        BadDescriptorCase{"version", {{"version", 2}}, "\"version\" must be 1"},
        BadDescriptorCase{"noZones", {{"zones", json::array()}}, "\"zones\" must be a non-empty array"},
        BadDescriptorCase{
            "flat", {{"zones", {{{"dims", {4, 4, 1}}, {"coordinates", {{"file", "c"}}}}}}}, "not a 3D grid"},
        BadDescriptorCase{"dims",
                          {{"zones", {{{"dims", {4, 4}}, {"coordinates", {{"file", "c"}}}}}}},
                          "\"dims\" must be [ni, nj, nk]"},
        BadDescriptorCase{"dtype",
                          {{"zones", {{{"dims", {2, 2, 2}}, {"coordinates", {{"file", "c"}, {"dtype", "int8"}}}}}}},
                          "dtype 'int8'"},
        BadDescriptorCase{"escape",
                          {{"zones", {{{"dims", {2, 2, 2}}, {"coordinates", {{"file", "../etc/passwd"}}}}}}},
                          "leaves the dataset folder"},
        BadDescriptorCase{"absolute",
                          {{"zones", {{{"dims", {2, 2, 2}}, {"coordinates", {{"file", "/etc/passwd"}}}}}}},
                          "must be a relative path"},
        BadDescriptorCase{"missingKey", {{"zones", {{{"dims", {2, 2, 2}}}}}}, "malformed descriptor"},
        BadDescriptorCase{
            "timesDecrease",
            {{"fields",
              {{{"name", "p"}, {"steps", {{{"time", 1.0}, {"files", {"a"}}}, {{"time", 0.5}, {"files", {"b"}}}}}}}}},
            "times must increase"},
        BadDescriptorCase{"filesPerZone",
                          {{"fields", {{{"name", "p"}, {"steps", {{{"time", 0.0}, {"files", {"a", "b"}}}}}}}}},
                          "names 2 files for 1 zones"}),
    [](const auto& p) { return std::string(p.param.name); });

TEST(RawDatasetTest, InvalidJsonIsReported) {
  test::TempDir dir;
  std::ofstream(dir.path() / "d.json") << "{ \"format\": ";
  auto ds = RawDataset::open(dir.path() / "d.json");
  ASSERT_FALSE(ds);
  EXPECT_NE(ds.error().message.find("not valid JSON"), std::string::npos);
}

TEST(RawDatasetTest, Float64StepOutsideFloatRangeIsAnError) {
  test::TempDir dir;
  writeBytes(dir.path() / "c.f64", encode(std::vector<double>(24, 0.0), false));
  std::vector<double> s(8, 1.0);
  s[6] = 1e300;
  writeBytes(dir.path() / "s.f64", encode(s, false));
  json j = descriptor("c.f64", "float64", "little", "interleaved");
  j["fields"] = {{{"name", "p"}, {"dtype", "float64"}, {"steps", {{{"time", 0.0}, {"files", {"s.f64"}}}}}}};
  writeJson(dir.path() / "d.json", j);
  auto ds = RawDataset::open(dir.path() / "d.json");
  ASSERT_TRUE(ds) << ds.error().message;
  auto step = ds->readStep(0, 0, 0);
  ASSERT_FALSE(step);
  EXPECT_NE(step.error().message.find("at index 6 is outside float32 range"), std::string::npos)
      << step.error().message;
}

TEST(RawDatasetTest, MissingStepFileIsNotFound) {
  test::TempDir dir;
  writeBytes(dir.path() / "c.f64", encode(std::vector<double>(24, 0.0), false));
  json j = descriptor("c.f64", "float64", "little", "interleaved");
  j["fields"] = {{{"name", "p"}, {"steps", {{{"time", 0.0}, {"files", {"gone.f32"}}}}}}};
  writeJson(dir.path() / "d.json", j);
  auto ds = RawDataset::open(dir.path() / "d.json");
  ASSERT_TRUE(ds);
  auto step = ds->readStep(0, 0, 0);
  ASSERT_FALSE(step);
  EXPECT_EQ(step.error().code, ErrorCode::NotFound);
  EXPECT_NE(step.error().message.find("gone.f32"), std::string::npos);
}

TEST(RawDatasetTest, ArrayLimitIsEnforcedBeforeReading) {
  test::TempDir dir;
  writeBytes(dir.path() / "c.f64", encode(std::vector<double>(24, 0.0), false));
  writeJson(dir.path() / "d.json", descriptor("c.f64", "float64", "little", "interleaved"));
  auto ds = RawDataset::open(dir.path() / "d.json", ReadLimits{.maxBytesPerArray = 100});
  ASSERT_TRUE(ds);
  auto z = ds->readZone(0);
  ASSERT_FALSE(z);
  EXPECT_EQ(z.error().code, ErrorCode::LimitExceeded);
}

TEST(DemoDatasetTest, GeneratesOnceAndMatchesTheClosedForm) {
  test::TempDir dir;
  DemoParams p;
  p.dims = {10, 8, 6};
  p.steps = 3;
  auto first = ensureDemoDataset(dir.path(), p);
  ASSERT_TRUE(first) << first.error().message;
  const auto stamp = fs::last_write_time(*first);
  auto again = ensureDemoDataset(dir.path(), p);
  ASSERT_TRUE(again);
  EXPECT_EQ(fs::last_write_time(*again), stamp);  // not rewritten

  auto ds = RawDataset::open(*first);
  ASSERT_TRUE(ds);
  auto zone = ds->readZone(0);
  ASSERT_TRUE(zone);
  auto step2 = ds->readStep(0, 2, 0);
  ASSERT_TRUE(step2);
  const OrbitingBlobs blobs = OrbitingBlobs::demo();
  const double t2 = ds->desc().fields[0].steps[2].time;
  EXPECT_DOUBLE_EQ(t2, 2 * p.timeStep);
  for (size_t n = 0; n < step2->size(); n += 37) {
    EXPECT_EQ((*step2)[n], static_cast<float>(blobs.value(zone->coords()[n], t2)));
  }
}

}  // namespace
}  // namespace warpvis::grid

namespace warpvis::grid {
namespace {

TEST(RawDatasetTest, MappedStepsAreTheSameValuesWithoutACopy) {
  test::TempDir dir;
  DemoParams p;
  p.dims = {9, 7, 5};
  p.steps = 2;
  auto descriptor = ensureDemoDataset(dir.path(), p);
  ASSERT_TRUE(descriptor);
  auto ds = RawDataset::open(*descriptor);
  ASSERT_TRUE(ds);
  auto copied = ds->readStep(0, 1, 0);
  auto mapped = ds->mapStep(0, 1, 0);
  ASSERT_TRUE(copied && mapped) << (mapped ? "" : mapped.error().message);
  ASSERT_EQ(mapped->values().size(), copied->size());
  EXPECT_TRUE(std::equal(copied->begin(), copied->end(), mapped->values().begin()));
  MappedFloats moved = std::move(*mapped);  // the mapping moves with its owner
  EXPECT_EQ(moved.values()[3], (*copied)[3]);
  EXPECT_FALSE(ds->mapStep(0, 5, 0));
}

TEST(RawDatasetTest, MappingRefusesFilesThatNeedConversion) {
  test::TempDir dir;
  writeBytes(dir.path() / "c.f64", encode(std::vector<double>(24, 0.0), false));
  writeBytes(dir.path() / "s.f64", encode(std::vector<double>(8, 1.0), false));
  writeBytes(dir.path() / "short.f32", encode(std::vector<float>(7, 1.0f), false));
  json j = descriptor("c.f64", "float64", "little", "interleaved");
  j["fields"] = {{{"name", "p"}, {"dtype", "float64"}, {"steps", {{{"time", 0.0}, {"files", {"s.f64"}}}}}},
                 {{"name", "q"}, {"dtype", "float32"}, {"steps", {{{"time", 0.0}, {"files", {"short.f32"}}}}}}};
  writeJson(dir.path() / "d.json", j);
  auto ds = RawDataset::open(dir.path() / "d.json");
  ASSERT_TRUE(ds) << ds.error().message;
  auto f64 = ds->mapStep(0, 0, 0);
  ASSERT_FALSE(f64);
  EXPECT_NE(f64.error().message.find("cannot be used in place; use readStep"), std::string::npos);
  auto shortFile = ds->mapStep(1, 0, 0);
  ASSERT_FALSE(shortFile);
  EXPECT_NE(shortFile.error().message.find("holds 28 bytes, expected 32"), std::string::npos)
      << shortFile.error().message;
}

}  // namespace
}  // namespace warpvis::grid
