#pragma once
// Cell quality of a zone, for `warpvis info` and for the warp builder's robustness checks.
// At each of a hexahedral cell's 8 corners, the Jacobian determinant of the trilinear map is the
// triple product of the three edges leaving that corner (each pointing toward +i, +j, +k).
// A zone's orientation is the sign most corners share (left-handed grids are common); a cell
// with a corner of the other sign is inverted (folded), one with a corner whose determinant
// vanishes relative to its edge lengths is degenerate (a collapsed edge or face).

#include <warpvis/grid/CurvilinearGrid.h>

#include <array>
#include <cstdint>
#include <vector>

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

// The volume each node stands for: an eighth of each cell it is a corner of (a cell's volume
// is its trilinear map's Jacobian determinant at the centre, |e_i · (e_j × e_k)| with e the
// mean of its four edges along each axis); 0 for a blanked node (iblank 0), which shows nothing.
// Histograms of a field weighted by these show what fills space, not where the grid is fine.
std::vector<float> nodeVolumes(const Zone& zone);

// The sign of each of cell (i,j,k)'s 8 corner Jacobians: +1, -1, or 0 (degenerate).
std::array<std::int8_t, 8> cornerSigns(const Zone& zone, std::int64_t i, std::int64_t j, std::int64_t k);

// Whether cell (i,j,k) has a corner of the sign opposite to the zone's orientation.
inline bool isInverted(const std::array<std::int8_t, 8>& signs, bool leftHanded) {
  const std::int8_t wrong = leftHanded ? 1 : -1;
  for (std::int8_t s : signs)
    if (s == wrong) return true;
  return false;
}

}  // namespace warpvis::grid
