#pragma once
// The warp's geometric error (paper §4): for a point p inside the grid, q = W(p) by trilinear
// interpolation of the stored (quantised) warp, p' = X(q) by the grid's trilinear map, and
// error = |p - p'|. Points: a seeded Monte Carlo sample of the bounding box (those inside the
// grid by exact point location) plus every interior voxel centre. Statistics in % of the box
// diagonal (the paper's unit) and in voxel widths, for neighbourhoods whose 8 voxels are all
// interior and for those next to the boundary. Reproducible for a seed, any thread count.

#include <warpvis/warp/WarpTexture.h>

#include <cstdint>
#include <vector>

namespace warpvis::warp {

struct ErrorStats {
  std::int64_t samples = 0;
  double mean = 0, stddev = 0, p99 = 0, max = 0;  // in % of the bounding-box diagonal
};

struct WarpError {
  ErrorStats interior, boundary, all;
  double diagonal = 0;              // of the bounding box
  double voxelWidth = 0;            // mean voxel edge; divide % · diagonal / 100 by it for voxel units
  std::int64_t outsideSamples = 0;  // Monte Carlo points outside the grid (not counted)
  std::vector<float> localMax;      // per voxel: the largest error of the points nearest it (absolute)
};

struct ErrorParams {
  std::int64_t samples = 1'000'000;
  std::uint64_t seed = 1;
  int threads = 0;
};

WarpError measureError(const grid::Zone& zone, const Warp& warp, const WarpTexture& texture,
                       const ErrorParams& params = {});

// W(p): what a GPU's trilinear fetch of `texture` at physical point p returns (clamp to edge).
glm::dvec3 sampleWarp(const Warp& warp, const WarpTexture& texture, const glm::dvec3& p);

}  // namespace warpvis::warp
