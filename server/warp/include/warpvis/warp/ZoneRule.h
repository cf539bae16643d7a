#pragma once
// Which zone's scalar a point takes where several zones hold it (overset grids, overlapping
// blocks, shared faces of abutting blocks). One rule for the GPU renderer and the exact CPU
// reference, ranked per cell, lowest rank wins, ties to the lower zone index:
//   1. iblank decides where the data has it: a cell with a fringe node (iblank other than 1,
//      i.e. interpolated from or bordering another zone; 0 = hole cells are not in the zone at
//      all) yields to any cell of field nodes — rank + kFringeRank;
//   2. otherwise the finer cell wins (overset practice): rank = cbrt(|cell volume|) / scale,
//      with `scale` a length at least the dataset's diagonal, so ranks of field cells stay < 1.
// On a shared face of abutting zones both candidates interpolate the same face nodes, so the
// choice does not change the value there.

#include <warpvis/grid/CurvilinearGrid.h>

#include <vector>

namespace warpvis::warp {

inline constexpr float kFringeRank = 2.0f;

// Per cell of the zone ((ni-1)(nj-1)(nk-1), i fastest): its rank as above.
std::vector<float> cellRanks(const grid::Zone& zone, double scale);

// Whether any node of the zone has an iblank other than 0 or 1 (overset fringe or boundary).
bool hasFringe(const grid::Zone& zone);

}  // namespace warpvis::warp
