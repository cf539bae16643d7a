#pragma once
// The warp texture (paper §3): over a regular voxel grid covering a zone's bounding box, the
// grid coordinates (s,t,r) of each voxel centre, the voxel's class and the stencil.
//
// Interior voxels (centre inside a cell) hold the exact inverse of the grid's trilinear map
// (method Trilinear, safeguarded Newton) or the tetrahedral barycentric approximation (method
// Tetra, the paper's). Boundary voxels (not interior, 26-adjacent to an interior voxel) hold
// values extrapolated along a line to an interior neighbour so that interpolation reaches the
// grid boundary where the line crosses it (§3.2). Grid coordinates are in node-index units.
//
// Unlike the paper's texture, whose voxel centres sit half a voxel inside the bounding box, the
// samples here lie on a lattice from box.lo to box.hi inclusive (spacing size / (n-1)), so no
// point of the box is outside the samples' hull: clamp-to-edge would otherwise freeze the warp
// in the outer half voxel, where the grid's own boundary touches the box (an error of up to half
// a voxel there). A renderer maps p to texture coordinates (p - lo) / size · (n-1)/n + 0.5/n.

#include <warpvis/grid/CurvilinearGrid.h>

#include <glm/vec3.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace warpvis::warp {

enum class Method { Trilinear, Tetra };
const char* toString(Method m);
Result<Method> parseMethod(const std::string& text);  // "trilinear" or "tetra"

enum class VoxelClass : std::uint8_t { Exterior = 0, Boundary = 1, Interior = 2 };

struct Resolution {
  int nx = 0, ny = 0, nz = 0;

  std::int64_t voxels() const { return std::int64_t{nx} * ny * nz; }
  std::string toString() const;
  // "128x128x256" or "64" (cubic); each axis 2..4096.
  static Result<Resolution> parse(const std::string& text);
};

// Per-axis resolutions with about `voxels` in total, following the box's aspect (each ≥ 2).
Resolution resolutionForBudget(const grid::Aabb& box, std::int64_t voxels);

struct BuildParams {
  Resolution resolution{64, 64, 64};
  Method method = Method::Trilinear;
  int threads = 0;        // 0: all hardware threads
  bool warnSeams = true;  // log a warning when the zone closes on itself (probes that split it: false)
  // Set (by any thread) when nobody needs the warp any more: the build stops before its next
  // task (a slab or a plane of voxels, each a small share of the whole) and fails with
  // ErrorCode::Cancelled. Null: never cancelled.
  const std::atomic<bool>* cancel = nullptr;
};

// Called with the fraction done (0..1), from the building threads, one call at a time.
using Progress = std::function<void(double)>;

struct BuildStats {
  std::int64_t interior = 0, boundary = 0, exterior = 0;
  std::int64_t newtonNotConverged = 0;     // candidate voxels whose Newton solve failed
  std::int64_t extrapolationsClamped = 0;  // boundary crossings too close to the interior centre
  std::int64_t invertedCells = 0;          // cells folded against the zone's orientation: skipped
  std::int64_t degenerateCells = 0;        // cells with a collapsed edge or face
  std::int64_t blankedCells = 0;           // cells with an iblank = 0 (hole) node: skipped
  // Axis-adjacent interior voxel pairs whose grid coordinates jump by over half the zone with
  // the midpoint mapping to elsewhere (per jumping axis, warp/Seams.h seamCrossingsByAxis):
  // the zone closes on itself there (an O-grid seam, paper §5.3) and interpolating across the
  // jump maps to the wrong side of the grid. Non-zero means: split the zone at the seam.
  std::int64_t seamCrossings = 0;
  double seconds = 0.0;
};

class Warp {
 public:
  grid::Aabb box;
  Resolution res;
  Method method = Method::Trilinear;
  std::vector<glm::vec3> str;  // per voxel (x fastest): (s,t,r); zero for exterior voxels
  std::vector<VoxelClass> cls;
  std::vector<std::int32_t> cell;  // interior: the cell holding the centre; boundary: its pair's; else -1
  BuildStats stats;

  // Spacing of the sample lattice ("voxel size").
  glm::dvec3 voxelSize() const { return box.size() / glm::dvec3(res.nx - 1, res.ny - 1, res.nz - 1); }
  glm::dvec3 centre(int x, int y, int z) const { return box.lo + glm::dvec3(x, y, z) * voxelSize(); }
  std::size_t index(int x, int y, int z) const {
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(res.nx) *
               (static_cast<std::size_t>(y) + static_cast<std::size_t>(res.ny) * static_cast<std::size_t>(z));
  }
};

// Builds the warp of one zone on `params.threads` threads. Fails on invalid resolutions or when
// the voxel arrays would exceed `maxBytes`.
Result<Warp> buildWarp(const grid::Zone& zone, const BuildParams& params, std::int64_t maxBytes = std::int64_t{8} << 30,
                       const Progress& progress = {});

}  // namespace warpvis::warp
