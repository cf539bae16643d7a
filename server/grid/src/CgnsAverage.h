#pragma once
// Private to the CGNS reader: the index arithmetic that turns solution arrays, which may carry
// rind (ghost) layers, into one value per node of the zone.

#include <warpvis/grid/CurvilinearGrid.h>

#include <array>
#include <span>
#include <string>
#include <vector>

namespace warpvis::grid::cgns::detail {

// CGNS Rind_t order: i-min, i-max, j-min, j-max, k-min, k-max layers.
using Rind = std::array<std::int64_t, 6>;

bool hasRind(const Rind& rind);
std::string rindText(const Rind& rind);  // "[0,0,1,1,1,1]"

// Extent of an array of `core` entries per axis padded by `rind`.
Dims padded(const Dims& core, const Rind& rind);

// Vertex data of padded(nodes, rind) entries (i fastest) without its rind layers.
std::vector<double> stripRind(const Dims& nodes, std::span<const double> data, const Rind& rind);

// Node values from cell values. `cells` holds padded(nodes - 1, rind) entries, i fastest.
// Node (i,j,k) is the mean of the cells (i-1..i, j-1..j, k-1..k) the array holds: all 8 inside,
// and on the boundary too when a rind layer is there, else only the ones inside the zone (so a
// boundary node is the mean of 4, an edge node of 2, a corner node is its one cell's value).
std::vector<double> averageCellsToNodes(const Dims& nodes, std::span<const double> cells, const Rind& rind);

}  // namespace warpvis::grid::cgns::detail
