// PLOT3D readers on the real files of ../shared/data, checked against the numbers in each
// dataset's README (dims, bounding boxes, freestream, value ranges; READMEs round to the digits
// they print, so tolerances are half a unit of the last printed digit).

#include <warpvis/grid/Plot3d.h>

#include "SharedData.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace warpvis::grid::plot3d {
namespace {

std::pair<double, double> range(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return {*lo, *hi};
}

void expectBox(const Zone& z, glm::dvec3 lo, glm::dvec3 hi, double tol) {
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(z.bounds().lo[a], lo[a], tol) << "axis " << a;
    EXPECT_NEAR(z.bounds().hi[a], hi[a], tol) << "axis " << a;
  }
}

TEST(Plot3dRealDataTest, BluntFinGridAndPaddedQ) {
  WARPVIS_SHARED_DATA(xyz, "blunt-fin/bluntfinxyz.bin");
  WARPVIS_SHARED_DATA(q, "blunt-fin/bluntfinq.bin");
  auto g = readGrid(xyz);
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->format.encoding, Encoding::CBinary);
  EXPECT_TRUE(g->format.bigEndian);
  EXPECT_EQ(g->format.realBytes, 4);
  EXPECT_FALSE(g->format.multiBlock);
  EXPECT_FALSE(g->format.iblank);
  ASSERT_EQ(g->zones.size(), 1u);
  EXPECT_EQ(g->zones[0].dims(), (Dims{40, 32, 32}));
  expectBox(g->zones[0], {-7.815747, 0, 0}, {14.362204, 8.327559, 5.724251}, 5e-7);

  auto s = readSolution(q, g->zones);  // 484 zero bytes follow the last array
  ASSERT_TRUE(s) << s.error().message;
  const SolutionBlock& b = s->blocks[0];
  EXPECT_NEAR(b.freestream.mach, 2.95, 1e-6);
  EXPECT_EQ(b.freestream.alpha, 0.0);
  EXPECT_NEAR(b.freestream.reynolds, 2.1e6, 1.0);
  EXPECT_NEAR(b.freestream.time, 1.3911, 1e-6);
  auto [dlo, dhi] = range(b.q[0]);
  EXPECT_NEAR(dlo, 0.1926, 5e-5);
  EXPECT_NEAR(dhi, 4.9775, 5e-5);
  auto [elo, ehi] = range(b.q[4]);
  EXPECT_NEAR(elo, 0.768957, 5e-7);
  EXPECT_NEAR(ehi, 25.161, 5e-4);
  auto [ylo, yhi] = range(b.q[2]);
  EXPECT_NEAR(ylo, -0.32525, 5e-6);
  EXPECT_NEAR(yhi, 3.5454, 5e-5);
}

TEST(Plot3dRealDataTest, Combustor) {
  WARPVIS_SHARED_DATA(xyz, "combustor/combxyz.bin");
  WARPVIS_SHARED_DATA(q, "combustor/combq.bin");
  auto g = readGrid(xyz);
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->zones[0].dims(), (Dims{57, 33, 25}));
  expectBox(g->zones[0], {0, -5.662141, 23.33117}, {16.51, 5.662141, 36.195}, 5e-6);
  auto s = readSolution(q, g->zones);
  ASSERT_TRUE(s) << s.error().message;
  auto [dlo, dhi] = range(s->blocks[0].q[0]);
  EXPECT_NEAR(dlo, 0.1978131, 5e-8);
  EXPECT_NEAR(dhi, 0.71041924, 5e-9);
  auto [xlo, xhi] = range(s->blocks[0].q[1]);
  EXPECT_NEAR(xlo, -368.54117, 5e-5);
  EXPECT_NEAR(xhi, 368.37796, 5e-5);
  EXPECT_EQ(range(s->blocks[0].q[4]), (std::pair{0.0, 0.0}));
}

TEST(Plot3dRealDataTest, LoxPostWithIblank) {
  WARPVIS_SHARED_DATA(xyz, "lox-post/postxyz.bin");
  WARPVIS_SHARED_DATA(q, "lox-post/postq.bin");
  auto g = readGrid(xyz);
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_TRUE(g->format.iblank);
  const Zone& z = g->zones[0];
  EXPECT_EQ(z.dims(), (Dims{38, 76, 38}));
  ASSERT_TRUE(z.iblank());
  EXPECT_EQ(std::count(z.iblank()->begin(), z.iblank()->end(), 1), 105412);
  EXPECT_EQ(std::count(z.iblank()->begin(), z.iblank()->end(), -1), 4332);
  expectBox(z, {-14.986842, -14.99671, 0}, {15.0, 14.99671, 4.820525}, 5e-6);
  auto s = readSolution(q, g->zones);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->blocks[0].freestream.time, 46.0);
  EXPECT_EQ(range(s->blocks[0].q[0]), (std::pair{1.0, 1.0}));
  auto [elo, ehi] = range(s->blocks[0].q[4]);
  EXPECT_NEAR(elo, -0.5415063, 5e-8);
  EXPECT_NEAR(ehi, 4.3958373, 5e-7);
}

TEST(Plot3dRealDataTest, DeltaWing) {
  WARPVIS_SHARED_DATA(xyz, "delta-wing/plot3d/deltaxyz.bin");
  WARPVIS_SHARED_DATA(q, "delta-wing/plot3d/deltaq.bin");
  auto g = readGrid(xyz);
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->zones[0].dims(), (Dims{37, 65, 65}));
  expectBox(g->zones[0], {-0.8, -5.675e-15, -1.654392}, {1.8, 1.654392, 1.772322}, 5e-7);
  auto s = readSolution(q, g->zones);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_NEAR(s->blocks[0].freestream.mach, 0.3, 1e-7);
  EXPECT_NEAR(s->blocks[0].freestream.alpha, 20.5, 1e-6);
  auto [dlo, dhi] = range(s->blocks[0].q[0]);
  EXPECT_NEAR(dlo, 0.864386, 5e-7);
  EXPECT_NEAR(dhi, 1.016187, 5e-7);
  auto [elo, ehi] = range(s->blocks[0].q[4]);
  EXPECT_NEAR(elo, 1.571331, 5e-7);
  EXPECT_NEAR(ehi, 1.856045, 5e-7);
}

// The VTK format-test files: one data set (2 blocks of 8x12x12, float64) in several encodings.
struct Encoded {
  const char* xyz;
  const char* q;
  Encoding encoding;
};

class Plot3dFormatTestFiles : public ::testing::TestWithParam<Encoded> {};

TEST_P(Plot3dFormatTestFiles, AllEncodingsGiveTheSameData) {
  WARPVIS_SHARED_DATA(xyz, std::string("vtk-plot3d-format-tests/") + GetParam().xyz);
  WARPVIS_SHARED_DATA(q, std::string("vtk-plot3d-format-tests/") + GetParam().q);
  WARPVIS_SHARED_DATA(ref, "vtk-plot3d-format-tests/multi-bin.xyz");
  auto g = readGrid(xyz);
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->format.encoding, GetParam().encoding);
  EXPECT_TRUE(g->format.multiBlock);
  ASSERT_EQ(g->zones.size(), 2u);
  for (const Zone& z : g->zones) EXPECT_EQ(z.dims(), (Dims{8, 12, 12}));
  const double tol = GetParam().encoding == Encoding::Ascii ? 5e-7 : 5e-7;
  expectBox(g->zones[0], {-7.815747, 0, 0}, {0.443918, 8.188975, 5.724251}, tol);
  expectBox(g->zones[1], {-1.002283, 0.496845, 0}, {14.362204, 8.327559, 5.724251}, tol);

  auto r = readGrid(ref);
  ASSERT_TRUE(r);
  for (size_t b = 0; b < 2; ++b) {
    for (size_t n = 0; n < r->zones[b].coords().size(); ++n) {
      const glm::dvec3 d = g->zones[b].coords()[n] - r->zones[b].coords()[n];
      // Binary encodings hold the same doubles; ASCII prints 6 decimals.
      ASSERT_LE(std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}),
                GetParam().encoding == Encoding::Ascii ? 5e-7 : 0.0)
          << "block " << b << " node " << n;
    }
  }

  auto s = readSolution(q, g->zones);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_NEAR(s->blocks[0].freestream.mach, 2.95, 5e-7);  // float32 values stored as float64
  EXPECT_NEAR(s->blocks[1].freestream.time, 1.3911, 5e-7);
  auto [d0lo, d0hi] = range(s->blocks[0].q[0]);
  EXPECT_NEAR(d0lo, 0.29036, 5e-6);
  EXPECT_NEAR(d0hi, 4.8283, 5e-5);
  auto [e1lo, e1hi] = range(s->blocks[1].q[4]);
  EXPECT_NEAR(e1lo, 0.78864, 5e-6);
  EXPECT_NEAR(e1hi, 17.232, 5e-4);
}

INSTANTIATE_TEST_SUITE_P(Encodings, Plot3dFormatTestFiles,
                         ::testing::Values(Encoded{"multi-bin.xyz", "multi-bin.q", Encoding::Fortran},
                                           Encoded{"multi-bin.xyz", "multi-bin-oflow.q", Encoding::Fortran},
                                           Encoded{"multi-bin-C.xyz", "multi-bin-C.q", Encoding::CBinary},
                                           Encoded{"multi-ascii.xyz", "multi-ascii.q", Encoding::Ascii}),
                         [](const auto& p) {
                           std::string n = std::string(p.param.q);
                           std::replace_if(
                               n.begin(), n.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); },
                               '_');
                           return n;
                         });

TEST(Plot3dRealDataTest, OverflowQIsRecognised) {
  WARPVIS_SHARED_DATA(xyz, "vtk-plot3d-format-tests/multi-bin.xyz");
  WARPVIS_SHARED_DATA(q, "vtk-plot3d-format-tests/multi-bin-oflow.q");
  WARPVIS_SHARED_DATA(qref, "vtk-plot3d-format-tests/multi-bin.q");
  auto g = readGrid(xyz);
  ASSERT_TRUE(g);
  auto s = readSolution(q, g->zones);
  auto ref = readSolution(qref, g->zones);
  ASSERT_TRUE(s && ref);
  EXPECT_TRUE(s->format.overflow);
  EXPECT_FALSE(ref->format.overflow);
  for (size_t b = 0; b < 2; ++b)
    for (size_t a = 0; a < 5; ++a) EXPECT_EQ(s->blocks[b].q[a], ref->blocks[b].q[a]) << b << "/" << a;
}

TEST(Plot3dRealDataTest, FunctionFileHoldsDensityAndEnergy) {
  WARPVIS_SHARED_DATA(xyz, "vtk-plot3d-format-tests/multi-bin.xyz");
  WARPVIS_SHARED_DATA(f, "vtk-plot3d-format-tests/multi-bin.f");
  WARPVIS_SHARED_DATA(q, "vtk-plot3d-format-tests/multi-bin.q");
  auto g = readGrid(xyz);
  ASSERT_TRUE(g);
  auto fn = readFunction(f, g->zones);
  ASSERT_TRUE(fn) << fn.error().message;
  auto s = readSolution(q, g->zones);
  ASSERT_TRUE(s);
  for (size_t b = 0; b < 2; ++b) {
    ASSERT_EQ(fn->blocks[b].variables.size(), 2u);
    EXPECT_EQ(range(fn->blocks[b].variables[0]), range(s->blocks[b].q[0]));
    EXPECT_EQ(range(fn->blocks[b].variables[1]), range(s->blocks[b].q[4]));
  }
}

TEST(Plot3dRealDataTest, TwoDimensionalFilesAreRefusedClearly) {
  WARPVIS_SHARED_DATA(xyz, "vtk-plot3d-format-tests/multi-bin-2D.xyz");
  auto g = readGrid(xyz);
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().message.find("is a 2D PLOT3D grid"), std::string::npos) << g.error().message;
  EXPECT_NE(g.error().message.find("3D volumes only"), std::string::npos);
}

TEST(Plot3dRealDataTest, QFromAnotherGridIsRefused) {
  WARPVIS_SHARED_DATA(xyz, "combustor/combxyz.bin");
  WARPVIS_SHARED_DATA(q, "blunt-fin/bluntfinq.bin");
  auto g = readGrid(xyz);
  ASSERT_TRUE(g);
  auto s = readSolution(q, g->zones);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("block 0 is 40x32x32 but the grid's block 0 is 57x33x25"), std::string::npos)
      << s.error().message;
}

}  // namespace
}  // namespace warpvis::grid::plot3d
