#pragma once
// Grids, fields and scenes shared by the volume-renderer tests.

#include <warpvis/grid/CurvilinearGrid.h>
#include <warpvis/render/Scene.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/warp/Warp.h>

#include <memory>
#include <vector>

namespace warpvis::test {

// The image size of the accuracy tests against the exact reference.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr int kAccuracyWidth = 48, kAccuracyHeight = 36;  // the sanitizer build runs the reference ~10x slower
#else
inline constexpr int kAccuracyWidth = 96, kAccuracyHeight = 72;
#endif

// The paper's Figure 3 case: an annulus (radius 1..2, z 0..thickness) open by `gapAngle`
// radians around +x, so its two arms (the t = 0 and t = max faces) face each other across a
// narrow gap; i runs in radius, j in angle, k in z.
std::shared_ptr<const grid::Zone> makeCGrid(double gapAngle, grid::Dims dims = {8, 96, 3}, double thickness = 0.25);

// Node values of f(x) at every node of the zone.
template <class F>
std::vector<float> nodeField(const grid::Zone& zone, F&& f) {
  std::vector<float> v(zone.coords().size());
  for (std::size_t n = 0; n < v.size(); ++n) v[n] = static_cast<float>(f(zone.coords()[n]));
  return v;
}

std::shared_ptr<const warp::Warp> buildWarpOrDie(const grid::Zone& zone, int res);

// The zone, shared; a zone that could not be made fails the test and stops it.
std::shared_ptr<const grid::Zone> ownOrDie(Result<grid::Zone> zone);

// A renderer on the current context, or null after a test failure naming why.
std::unique_ptr<render::VolumeRenderer> makeRenderer(const render::RendererOptions& options = {});

// A scene looking at the whole box from `direction` with a grey ramp over [lo, hi].
render::Scene fittedScene(const grid::Aabb& box, double lo, double hi, int width, int height,
                          glm::dvec3 direction = {0.6, 0.5, 1.0},
                          render::Projection projection = render::Projection::Perspective);

}  // namespace warpvis::test
