#pragma once
// Cell quality of a zone, for `warpvis info` and for the warp builder's robustness checks.
// At each of a hexahedral cell's 8 corners, the Jacobian determinant of the trilinear map is the
// triple product of the three edges leaving that corner (each pointing toward +i, +j, +k).
// A zone's orientation is the sign most corners share (left-handed grids are common); a cell
// with a corner of the other sign is inverted (folded), one with a corner whose determinant
// vanishes relative to its edge lengths is degenerate (a collapsed edge or face).

#include <warpvis/grid/CurvilinearGrid.h>

namespace warpvis::grid {

struct CellQuality {
  std::int64_t cells = 0;
  std::int64_t inverted = 0;
  std::int64_t degenerate = 0;  // degenerate but not inverted
  bool leftHanded = false;      // most corner determinants are negative
  double minAspect = 0.0;       // longest / shortest edge over the regular cells
  double maxAspect = 0.0;
};

CellQuality measureCells(const Zone& zone);

}  // namespace warpvis::grid
