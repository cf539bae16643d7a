#pragma once
// Zones that close on themselves (O- and C-grids: the tapered cylinder, the airfoil, the LOx
// post) have a seam where grid coordinate s jumps from its top to 0. A warp over such a zone
// interpolates across the jump and maps points near the seam to the far side of the grid (the
// paper's §5.3). Splitting the zone there into pieces that do not wrap removes the jump: each
// piece's warp sees the seam as an ordinary boundary, and the pieces abut like the blocks of a
// multi-block grid.

#include <warpvis/grid/ZonePiece.h>
#include <warpvis/warp/Warp.h>

#include <array>
#include <vector>

namespace warpvis::warp {

// BuildStats::seamCrossings by the grid axis whose coordinate jumps (a pair jumping on several
// axes counts on each): axis-adjacent interior voxels whose grid coordinates differ by over half
// the zone and whose interpolated midpoint maps back over two voxel diagonals from the midpoint.
std::array<std::int64_t, 3> seamCrossingsByAxis(const Warp& warp, const grid::Zone& zone);

struct SeamSplit {
  std::vector<grid::NodeRange> pieces;  // of the zone, abutting; the whole zone when it has no seam
  std::int64_t crossings = 0;           // seam crossings of the whole zone's probe warp
  int cuts = 0;                         // halvings made
};

// Halves the zone, recursively and at most `maxDepth` times per piece, along the axis with the
// most seam crossings, until probe warps of `probeVoxels` voxels (built with `threads`) show none.
// A piece that still crosses at maxDepth is kept as it is (its crossings stay in its warp's stats).
Result<SeamSplit> splitAtSeams(const grid::Zone& zone, std::int64_t probeVoxels = 32 * 32 * 32, int maxDepth = 3,
                               int threads = 0);

// Resolutions for zones that share one budget: the same voxel spacing in every zone (each axis
// ≥ 2 voxels, so tiny zones take a little more than their share).
std::vector<Resolution> resolutionsForBudget(const std::vector<grid::Aabb>& boxes, std::int64_t voxels);

}  // namespace warpvis::warp
