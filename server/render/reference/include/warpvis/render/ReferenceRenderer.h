#pragma once
// The CPU reference renderer: the ray caster of Camera.h and Compositing.h with exact point
// location (PointLocator) at every ray sample, in double precision. A GPU image differs from it
// only in how a sample's scalar is found (the warp texture's approximate inverse, float
// arithmetic), so the difference of the two measures the warp's effect on the image.
//
// Per pixel (x, y): ray = pixelRay; [tNear, tFar] = intersectBox(ray, zone box); for each
// k of samplesOnRay, p_k = origin + t_k·dir with t_k = (k + 0.5)·h, located with the previous
// sample's cell as the walk's hint; outside samples are skipped; inside ones give
// v = grid::interpolateScalar(str), (rgb, a) = evaluate(tf, v), α = correctOpacity(a, h, unit)
// into an Accumulator until done(); pixel = over(background), each component toUnorm8. With
// Scene::shading, rgb = headlit(rgb, ∇S, -dir) (Lighting.h), ∇S the exact physical gradient of
// the trilinear scalar in the located cell (the predicted bound below does not cover shading).
// Rows run on several threads; each pixel depends on nothing but its ray, so the image is
// bit-identical for any thread count.
//
// Predicted colour error (`bound`, with ReferenceOptions::warpError). An approximate renderer
// finds, instead of p's grid coordinates, those of a point p' with |p' - p| ≤ e(p), e the warp's
// local position error (WarpErrorField: warp::measureError's localMax per warp voxel). To first
// order in e, for every colour channel c of a pixel:
//
//   value:    δv_k = |∇S(p_k)| · e(p_k), ∇S the physical gradient of the trilinear scalar in
//             the located cell, ∇S = J^{-T} ∇_uvw S (J = warp::jacobianAt: columns ∂X/∂u, ∂X/∂v,
//             ∂X/∂w);
//   sample:   δα_k = |dα/da| · |da/dv| · δv_k,  δc_k = |dc/dv|_∞ · δv_k, with da/dv and dc/dv
//             the transfer function's piecewise-linear slopes at v (in log10 v with the chain
//             rule 1/(v ln 10) for log mapping; at a point, the larger of the two sides' slopes;
//             0 beyond the end points) and dα/da = (h/u)(1 - a)^(h/u - 1), u the opacity unit
//             distance;
//   pixel:    the pixel P = Σ_k T_k α_k c_k + T_end·bg, T_k = Π_{j<k} (1 - α_j) = 1 - A before k.
//             ∂P/∂c_k = T_k α_k, and ∂P/∂α_k = T_k c_k - (Σ_{m>k} T_m α_m c_m + T_end bg)/(1 - α_k)
//             is a difference of two numbers in [0, T_k] (colours and background in [0, 1]), so
//             |∂P/∂α_k| ≤ T_k. Hence
//
//   bound = Σ_k T_k · (min(1, δα_k) + α_k · δc_k)  +  boundary terms,
//
//   where δα_k is capped at 1, the most an opacity can change (where 1 - a → 0 with h < u,
//   dα/da has no bound while α itself stays ≤ 1); below the cap the bound is linear in e.
//   Boundary terms: the approximate renderer's grid boundary lies within e of the true one, so
//   a sample within e of it may be classified the other way; for the inside sample of each pair
//   of consecutive samples that changes between inside and outside, and for the first and last
//   inside sample of the ray where its neighbour sample lies beyond the box, add
//   T_k · α_k · 1 · min(1, e(p_k)/h) (the sample's whole contribution, |c| ≤ 1, weighted by the
//   chance that a sample spacing h puts a sample within e of the boundary).
//   Samples after early termination are not looked at (whatever they hold adds < 1 - 0.99).
//
// Not covered (add them when comparing images): the byte rounding of both images (±0.5/255
// each), the GPU's float arithmetic and texture quantisation of the scalar and the transfer
// function, higher-order terms (e² ∇²S, crossings of transfer-function points within δv, a
// shifted early-termination sample, at most 1 - kEarlyTerminationAlpha).

#include <warpvis/image/Image.h>
#include <warpvis/render/PointLocator.h>
#include <warpvis/render/Scene.h>

#include <glm/vec3.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace warpvis::render {

// A local warp position error (world units) on a lattice from box.lo to box.hi inclusive
// (spacing size / (n - 1) per axis, x fastest): the warp's own lattice. The value at p is the
// nearest lattice sample's, as warp::measureError assigns its localMax samples.
struct WarpErrorField {
  grid::Aabb box;
  int nx = 0, ny = 0, nz = 0;
  std::vector<float> local;

  double at(const glm::dvec3& p) const;
};

struct ReferenceOptions {
  int threads = 0;                            // 0: all hardware threads
  const WarpErrorField* warpError = nullptr;  // given: also compute the per-pixel bound
};

struct ReferenceStats {
  std::int64_t samples = 0;        // ray samples in the box (up to early termination)
  std::int64_t insideSamples = 0;  // of which inside the grid
  std::int64_t walkHits = 0;       // located in the previous sample's cell or a face neighbour
  std::int64_t bucketQueries = 0;  // that searched the bucket grid
  double seconds = 0.0;            // wall time of the call (locator build included)
};

struct ReferenceImage {
  image::Image image;
  std::vector<float> bound;  // per pixel, row 0 at the top, colour units (0..1); empty without warpError
  ReferenceStats stats;
};

// `scene` must be resolved (resolveScene: sampleDistance and opacityUnitDistance set); `scalars`
// holds one value per node of `zone` (i fastest). Fails on a scalar count that does not match
// the zone, a zero sample or opacity unit distance, width or height < 1, an invalid scene
// (validateScene with default limits) or an inconsistent error field.
Result<ReferenceImage> renderReference(const Scene& scene, const grid::Zone& zone, std::span<const float> scalars,
                                       const ReferenceOptions& options = {});
// The same with a locator built once for several images of its zone.
Result<ReferenceImage> renderReference(const Scene& scene, const PointLocator& locator, std::span<const float> scalars,
                                       const ReferenceOptions& options = {});

// One zone of a multi-zone render. Where several zones hold a sample the overlap rule of
// warp/ZoneRule.h picks one (lowest cell rank, ties to the earlier zone); where a ray passes
// from one zone into another, both sides' samples get the boundary term (each renderer may put
// the interface within e of where the other does).
struct ReferenceZone {
  const PointLocator* locator = nullptr;
  std::span<const float> scalars;             // one per node of the locator's zone
  std::span<const float> ranks;               // warp::cellRanks(zone, dataset diagonal); unused for one zone
  const WarpErrorField* warpError = nullptr;  // the bound is computed when every zone has one
};

// The zones together, in the box of all of them; `options.warpError` is not used (each zone
// brings its own). The first overload's zone list of one is the same image as the one-zone calls.
Result<ReferenceImage> renderReference(const Scene& scene, std::span<const ReferenceZone> zones,
                                       const ReferenceOptions& options = {});

// Pieces of the bound, exposed for tests.

// The physical-space gradient of the trilinear scalar in cell (i, j, k) at local uvw:
// J^{-T} ∇_uvw S (J from warp::jacobianAt; at a singular point, J at the cell centre).
glm::dvec3 scalarGradient(const grid::Zone& zone, std::span<const float> scalars, std::int64_t i, std::int64_t j,
                          std::int64_t k, const glm::dvec3& uvw);

// |da/dv| and max over r, g, b of |dc/dv| of the transfer function at v (see above).
struct TransferSlopes {
  double alpha = 0.0;
  double color = 0.0;
};
TransferSlopes transferSlopes(const TransferFunction& tf, double value);

// d correctOpacity(a, h, unit) / da: (h/unit)(1 - a)^(h/unit - 1); at a ≥ 1 the limit from below
// (infinite when h < unit).
double correctOpacityDerivative(double a, double h, double unitDistance);

}  // namespace warpvis::render
