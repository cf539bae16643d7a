// The device-side warp probe (the report's debug pass) against the CPU's emulation of the
// trilinear fetch, warp::sampleWarp, on a grid where one warp texel is one grid unit (an
// axis-aligned box whose warp has one voxel per node), so differences of the fetched grid
// coordinates are differences in texels.
//
// Manual filtering (MANUAL_FILTER: 8 texelFetch, fp32 weights) must match sampleWarp to fp32
// rounding: the lattice coordinate u = (p·scale + 0.5)/n·n - 0.5 reaches 31 here, where one
// float ulp is 3.8e-6, and u passes through three roundings, so 1e-5 texel. Hardware filtering
// quantises the weights: 8 fractional bits on NVIDIA (an error below 1/256 texel, the bound
// asserted there). llvmpipe (Mesa 22.3) was measured to filter RGBA16 and RGBA32F 3D textures
// with fp32 weights: hardware and manual agreed with the CPU to 3.1e-6 texel at most, so on
// llvmpipe the hardware path is held to the manual path's 1e-5.

#include <warpvis/gl/Gl.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/render/WarpProbe.h>
#include <warpvis/warp/WarpError.h>

#include "GlTestContext.h"

#include <glm/common.hpp>
#include <gtest/gtest.h>

#include <random>

namespace warpvis::render {
namespace {

struct Deviation {
  double max = 0.0, mean = 0.0;
};

Deviation deviation(const std::vector<glm::dvec4>& gpu, const warp::Warp& w, const warp::WarpTexture& tex,
                    const std::vector<glm::dvec3>& points) {
  Deviation d;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::dvec3 cpu = warp::sampleWarp(w, tex, points[i]);
    const glm::dvec3 diff = glm::abs(glm::dvec3(gpu[i]) - cpu);
    const double m = std::max(diff.x, std::max(diff.y, diff.z));
    d.max = std::max(d.max, m);
    d.mean += m / double(points.size());
  }
  return d;
}

TEST(WarpProbeGLTest, ManualFilterMatchesTheCpuFetchAndHardwareStaysWithinItsWeightPrecision) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  grid::ShearedBoxParams gp;
  gp.dims = {32, 24, 16};
  gp.shearXY = 0.0;
  gp.shearXZ = 0.0;
  auto zone = grid::makeShearedBox(gp);
  ASSERT_TRUE(zone) << zone.error().message;
  warp::BuildParams bp;
  bp.resolution = {32, 24, 16};  // one texel per grid unit
  auto w = warp::buildWarp(*zone, bp);
  ASSERT_TRUE(w) << w.error().message;
  ASSERT_EQ(w->box.lo, glm::dvec3(0.0));

  // Points exactly representable in float (the probe rounds box-relative points to float).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> ux(0.0f, 31.0f), uy(0.0f, 23.0f), uz(0.0f, 15.0f);
  std::vector<glm::dvec3> points;
  for (int i = 0; i < 3000; ++i) points.emplace_back(ux(rng), uy(rng), uz(rng));
  // Texel centres and cell midpoints too: weights 0 and exactly 1/2.
  points.emplace_back(5.0, 6.0, 7.0);
  points.emplace_back(5.5, 6.5, 7.5);

  const auto* rendererName = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const bool llvmpipe = rendererName != nullptr && std::string(rendererName).find("llvmpipe") != std::string::npos;
  auto probe = WarpProbe::create();
  ASSERT_TRUE(probe) << probe.error().message;
  for (warp::Storage storage : {warp::Storage::Float32, warp::Storage::Unorm16}) {
    const warp::WarpTexture tex = warp::pack(*w, storage);
    ASSERT_TRUE((*probe)->setWarp(*w, storage));
    auto manual = (*probe)->probe(points, Filter::Manual);
    auto hardware = (*probe)->probe(points, Filter::Hardware);
    ASSERT_TRUE(manual) << manual.error().message;
    ASSERT_TRUE(hardware) << hardware.error().message;
    ASSERT_EQ(manual->size(), points.size());
    const Deviation m = deviation(*manual, *w, tex, points);
    const Deviation h = deviation(*hardware, *w, tex, points);
    std::printf("  %-7s manual: max %.3g mean %.3g texel; hardware: max %.3g mean %.3g texel (1/256 = %.3g)\n",
                warp::toString(storage), m.max, m.mean, h.max, h.mean, 1.0 / 256.0);
    EXPECT_LE(m.max, 1e-5) << warp::toString(storage);
    EXPECT_LE(h.max, llvmpipe ? 1e-5 : 1.0 / 256.0 + 1e-5) << warp::toString(storage);
    // The stencil of an all-interior box is 1 everywhere.
    for (const glm::dvec4& q : *manual) ASSERT_NEAR(q.w, 1.0, 1e-6);
  }
}

TEST(WarpProbeGLTest, RefusesAProbeBeforeAWarpIsSet) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto probe = WarpProbe::create();
  ASSERT_TRUE(probe) << probe.error().message;
  const std::vector<glm::dvec3> points{{0.0, 0.0, 0.0}};
  auto q = (*probe)->probe(points, Filter::Manual);
  ASSERT_FALSE(q);
  EXPECT_NE(q.error().message.find("setWarp"), std::string::npos);
}

}  // namespace
}  // namespace warpvis::render
