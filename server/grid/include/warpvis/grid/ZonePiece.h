#pragma once
// A piece of a zone: a box of its node indices, with the nodes on the cut planes shared by both
// sides (so pieces abut, as the blocks of a multi-block grid do). Seam splitting (warp/Seams.h)
// and test and benchmark splits make zones this way; scalars of a piece are the parent's values
// at the piece's nodes, so a dataset's fields reach split zones through slicePieceScalars.

#include <warpvis/grid/CurvilinearGrid.h>

#include <array>
#include <span>
#include <string>
#include <vector>

namespace warpvis::grid {

struct NodeRange {
  std::array<std::int64_t, 3> lo{0, 0, 0};  // first node per axis
  std::array<std::int64_t, 3> hi{0, 0, 0};  // last node per axis, inclusive

  Dims dims() const { return {hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1}; }
  static NodeRange whole(const Dims& d) { return {{0, 0, 0}, {d.ni - 1, d.nj - 1, d.nk - 1}}; }
  bool operator==(const NodeRange&) const = default;
};

// The zone made of `range`'s nodes of `zone` (coordinates and iblank), named `name`. Fails when
// the range is outside the zone or has fewer than 2 nodes on an axis.
Result<Zone> subZone(const Zone& zone, const NodeRange& range, std::string name);

// The parent's node values (i fastest, `parent` dims) at the range's nodes, i fastest.
std::vector<float> slicePieceScalars(const Dims& parent, std::span<const float> values, const NodeRange& range);

// `range` cut into `parts[a]` pieces along each axis (as equal as node counts allow), ordered i
// fastest. Each piece keeps ≥ 2 nodes per axis, so parts[a] is capped at the range's cells.
std::vector<NodeRange> cutRange(const NodeRange& range, const std::array<int, 3>& parts);

// `range` cut in two along `axis` at its middle node.
std::array<NodeRange, 2> halveRange(const NodeRange& range, int axis);

}  // namespace warpvis::grid
