// Ray casting against the exact CPU reference, on the synthetic grids and every real dataset:
// the image error must stay under a bound derived from the warp's own measured error.
//
// The bound: the reference renderer propagates the warp's local position error e(p) (measured
// by warp::measureError, per voxel) through the scalar gradient, the transfer function's slopes
// and the compositing weights to a first-order colour error per pixel (ReferenceRenderer.h).
// Let P be its RMS over the image, in 8-bit units. The GPU image must satisfy
//     RMSE ≤ 2 P + 1
// where 2 covers second-order terms and the first-order terms' signs we bound by magnitudes
// only, and 1 (8-bit unit) covers what the bound leaves out by design: both images round to
// 8 bits (a difference of up to 1 per channel), the fp32 arithmetic of the shader, the 4096-entry
// transfer-function table and the GPU's fixed-point filter weights. The PSNR bound is
// 20 log10(255 / (2 P + 1)). The test has teeth: a deliberately coarse warp breaks the bound
// derived from a fine one.

#include <warpvis/dataset/Dataset.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/image/Compare.h>
#include <warpvis/render/ReferenceRenderer.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/warp/WarpError.h>

#include "GlTestContext.h"
#include "SharedData.h"
#include "VolumeTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace warpvis::render {
namespace {

constexpr int kWidth = test::kAccuracyWidth, kHeight = test::kAccuracyHeight;

struct Outcome {
  double rmse = 0, psnr = 0, predicted = 0;
  double allowed() const { return 2.0 * predicted + 1.0; }
};

// A transfer function that shows the whole grid (opacity ≥ 0.15 everywhere) so that boundary
// errors count, with a hue ramp so that value errors change colours.
Scene accuracyScene(const grid::Zone& zone, const std::vector<float>& values) {
  double lo = 1e300, hi = -1e300;
  for (float v : values)
    if (std::isfinite(v)) lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
  if (!(hi > lo)) hi = lo + 1.0;
  Scene s = test::fittedScene(zone.bounds(), lo, hi, kWidth, kHeight);
  auto tf = preset("hue", lo, hi, 0.9);
  EXPECT_TRUE(tf);
  s.transfer = *tf;
  s.transfer.opacity = {{lo, 0.15}, {hi, 0.9}};
  s.background = {0.1, 0.1, 0.1, 1.0};
  return resolveScene(s, zone.bounds());
}

// Renders `zone` with a warp of `warpVoxels` and compares with the reference; the prediction
// comes from `boundWarpVoxels`'s warp (the same unless testing the bound's teeth).
Outcome compareWithReference(const std::shared_ptr<const grid::Zone>& zone, const std::vector<float>& values,
                             std::int64_t warpVoxels, std::int64_t boundWarpVoxels = 0) {
  Outcome out;
  const Scene s = accuracyScene(*zone, values);
  auto makeWarp = [&](std::int64_t voxels) {
    warp::BuildParams p;
    p.resolution = warp::resolutionForBudget(zone->bounds(), voxels);
    auto w = warp::buildWarp(*zone, p);
    EXPECT_TRUE(w) << w.error().message;
    return std::make_shared<const warp::Warp>(std::move(*w));
  };
  auto warp = makeWarp(warpVoxels);
  auto boundWarp = boundWarpVoxels > 0 ? makeWarp(boundWarpVoxels) : warp;
  const warp::WarpError e =
      warp::measureError(*zone, *boundWarp, warp::pack(*boundWarp, warp::Storage::Unorm16), {100'000, 1, 0});
  const WarpErrorField field{boundWarp->box, boundWarp->res.nx, boundWarp->res.ny, boundWarp->res.nz, e.localMax};
  auto ref = renderReference(s, *zone, values, {0, &field});
  if (!ref) {
    ADD_FAILURE() << ref.error().message;
    return {1e9, 0, 0};
  }
  double sq = 0.0;
  for (float b : ref->bound) sq += double(b) * double(b);
  out.predicted = 255.0 * std::sqrt(sq / double(ref->bound.size()));

  auto r = VolumeRenderer::create();
  if (!r || !(*r)->setVolume(zone, warp) || !(*r)->setScalars(values, 0)) {
    ADD_FAILURE() << "renderer set-up failed";
    return {1e9, 0, 0};
  }
  auto f = (*r)->render(s);
  if (!f) {
    ADD_FAILURE() << f.error().message;
    return {1e9, 0, 0};
  }
  auto c = image::compareImages(f->image, ref->image);
  if (!c) {
    ADD_FAILURE() << c.error().message;
    return {1e9, 0, 0};
  }
  out.rmse = c->rmse;
  out.psnr = c->psnr;
  return out;
}

void expectWithinBound(const std::string& what, const Outcome& o) {
  const double psnrBound = 20.0 * std::log10(255.0 / o.allowed());
  EXPECT_LE(o.rmse, o.allowed()) << what << ": RMSE " << o.rmse << " (PSNR " << o.psnr
                                 << " dB) against a predicted RMSE of " << o.predicted << " (PSNR bound " << psnrBound
                                 << " dB)";
  std::printf("  %-28s RMSE %.3f  PSNR %.1f dB  predicted %.3f  bound %.1f dB\n", what.c_str(), o.rmse, o.psnr,
              o.predicted, psnrBound);
}

TEST(VolumeAccuracyGLTest, SyntheticGridsStayWithinTheWarpErrorBound) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  grid::ShellSectorParams shell;
  shell.dims = {48, 48, 24};
  grid::TaperedCylinderParams cylinder;
  cylinder.dims = {48, 32, 16};
  grid::WallBoundedParams wall;
  wall.dims = {32, 24, 24};
  grid::ShearedBoxParams box;
  const std::vector<std::pair<std::string, std::shared_ptr<const grid::Zone>>> zones = {
      {"shell sector", test::ownOrDie(grid::makeShellSector(shell))},
      {"tapered cylinder", test::ownOrDie(grid::makeTaperedCylinder(cylinder))},
      {"wall-bounded", test::ownOrDie(grid::makeWallBounded(wall))},
      {"sheared box", test::ownOrDie(grid::makeShearedBox(box))}};
  for (const auto& [name, zone] : zones) {
    const glm::dvec3 c = (zone->bounds().lo + zone->bounds().hi) * 0.5, size = zone->bounds().size();
    const auto values = test::nodeField(*zone, [&](const glm::dvec3& p) {
      const glm::dvec3 q = (p - c) / size;
      return std::sin(6.0 * q.x) * std::cos(5.0 * q.y) + 2.0 * q.z;
    });
    expectWithinBound(name, compareWithReference(zone, values, 64 * 64 * 64));
  }
}

TEST(VolumeAccuracyGLTest, ACoarseWarpBreaksTheBoundOfAFineOne) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  grid::ShellSectorParams shell;
  shell.dims = {48, 48, 24};
  auto zone = test::ownOrDie(grid::makeShellSector(shell));
  const auto values = test::nodeField(*zone, [](const glm::dvec3& p) { return std::sin(3.0 * p.x) + p.y; });
  const Outcome fine = compareWithReference(zone, values, 64 * 64 * 64);
  const Outcome coarse = compareWithReference(zone, values, 12 * 12 * 12, 64 * 64 * 64);
  EXPECT_LE(fine.rmse, fine.allowed());
  EXPECT_GT(coarse.rmse, coarse.allowed())
      << "a 12^3 warp must fail the 64^3 warp's bound: RMSE " << coarse.rmse << ", allowed " << coarse.allowed();
}

struct RealCase {
  const char* name;
  const char* path;
  const char* q;  // "" when the file names its own fields
  const char* field;
  std::size_t zone;
};

class RealDataAccuracy : public ::testing::TestWithParam<RealCase> {};

TEST_P(RealDataAccuracy, RaycastStaysWithinTheWarpErrorBound) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  const RealCase& c = GetParam();
  WARPVIS_SHARED_DATA(path, c.path);
  dataset::OpenOptions options;
  if (*c.q) options.q = test::sharedDataRoot() / c.q;
  auto ds = dataset::openDataset(path, options);
  ASSERT_TRUE(ds) << ds.error().message;
  auto field = (*ds)->fieldIndex(c.field);
  ASSERT_TRUE(field) << field.error().message;
  auto values = (*ds)->readScalars(*field, 0, c.zone);
  ASSERT_TRUE(values) << values.error().message;
  auto zone = std::make_shared<const grid::Zone>((*ds)->zones()[c.zone]);
  expectWithinBound(c.name, compareWithReference(zone, *values, 64 * 64 * 64));
}

INSTANTIATE_TEST_SUITE_P(
    Datasets, RealDataAccuracy,
    ::testing::Values(
        RealCase{"blunt_fin", "blunt-fin/bluntfinxyz.bin", "blunt-fin/bluntfinq.bin", "density", 0},
        RealCase{"delta_wing", "delta-wing/plot3d/deltaxyz.bin", "delta-wing/plot3d/deltaq.bin", "density", 0},
        RealCase{"lox_post", "lox-post/postxyz.bin", "lox-post/postq.bin", "momentum-y", 0},
        RealCase{"combustor", "combustor/combxyz.bin", "combustor/combq.bin", "momentum-x", 0},
        RealCase{"constricting_channel", "constricting-channel-cgns/sqnz_s.hdf.cgns.gz", "", "Density", 0},
        RealCase{"multielement_airfoil", "multielement-airfoil-cgns/multi_hdf5.cgns.gz", "", "Density", 0},
        RealCase{"butterfly", "butterfly-5blocks-cgns/5blocks.cgns.gz", "", "x", 0},
        RealCase{"vtk_multi_bin", "vtk-plot3d-format-tests/multi-bin.xyz", "vtk-plot3d-format-tests/multi-bin.q",
                 "density", 0}),
    [](const ::testing::TestParamInfo<RealCase>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace warpvis::render
