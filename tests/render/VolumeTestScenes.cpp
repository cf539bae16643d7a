#include "VolumeTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

namespace warpvis::test {

std::shared_ptr<const grid::Zone> makeCGrid(double gapAngle, grid::Dims dims, double thickness) {
  std::vector<glm::dvec3> coords;
  coords.reserve(static_cast<std::size_t>(dims.nodes()));
  const double pi = 3.14159265358979323846;
  for (std::int64_t k = 0; k < dims.nk; ++k)
    for (std::int64_t j = 0; j < dims.nj; ++j)
      for (std::int64_t i = 0; i < dims.ni; ++i) {
        const double r = 1.0 + double(i) / double(dims.ni - 1);
        const double a = gapAngle / 2 + (2 * pi - gapAngle) * double(j) / double(dims.nj - 1);
        coords.emplace_back(r * std::cos(a), r * std::sin(a), thickness * double(k) / double(dims.nk - 1));
      }
  auto zone = grid::Zone::create("c-grid", dims, std::move(coords));
  if (!zone) {
    ADD_FAILURE() << zone.error().message;
    std::abort();
  }
  return std::make_shared<const grid::Zone>(std::move(*zone));
}

std::shared_ptr<const warp::Warp> buildWarpOrDie(const grid::Zone& zone, int res) {
  warp::BuildParams params;
  params.resolution = warp::resolutionForBudget(zone.bounds(), std::int64_t{res} * res * res);
  auto w = warp::buildWarp(zone, params);
  if (!w) {
    ADD_FAILURE() << w.error().message;
    std::abort();
  }
  return std::make_shared<const warp::Warp>(std::move(*w));
}

std::shared_ptr<const grid::Zone> ownOrDie(Result<grid::Zone> zone) {
  if (!zone) {
    ADD_FAILURE() << zone.error().message;
    std::abort();
  }
  return std::make_shared<const grid::Zone>(std::move(*zone));
}

std::unique_ptr<render::VolumeRenderer> makeRenderer(const render::RendererOptions& options) {
  auto r = render::VolumeRenderer::create(options);
  EXPECT_TRUE(r) << (r ? "" : r.error().message);
  return r ? std::move(*r) : nullptr;
}

render::Scene fittedScene(const grid::Aabb& box, double lo, double hi, int width, int height, glm::dvec3 direction,
                          render::Projection projection) {
  render::Scene s;
  s.width = width;
  s.height = height;
  s.camera = render::fitCamera(box, direction, {0.0, 1.0, 0.0}, double(width) / height, projection, 30.0, 0.95);
  auto tf = render::preset("grey", lo, hi, 0.8);
  if (!tf) {
    ADD_FAILURE() << tf.error().message;
    std::abort();
  }
  s.transfer = *tf;
  return s;
}

}  // namespace warpvis::test
