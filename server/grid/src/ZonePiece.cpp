#include <warpvis/grid/ZonePiece.h>

#include <algorithm>

namespace warpvis::grid {

Result<Zone> subZone(const Zone& zone, const NodeRange& range, std::string name) {
  const Dims& d = zone.dims();
  const std::int64_t n[3] = {d.ni, d.nj, d.nk};
  for (int a = 0; a < 3; ++a) {
    if (range.lo[a] < 0 || range.hi[a] >= n[a] || range.hi[a] - range.lo[a] < 1) {
      return makeError(ErrorCode::InvalidArgument,
                       "zone '" + zone.name() + "': node range " + std::to_string(range.lo[a]) + ".." +
                           std::to_string(range.hi[a]) + " on axis " + "ijk"[a] + " is not a range of ≥ 2 of its " +
                           std::to_string(n[a]) + " nodes");
    }
  }
  const Dims out = range.dims();
  std::vector<glm::dvec3> coords;
  coords.reserve(static_cast<std::size_t>(out.nodes()));
  std::optional<std::vector<std::int32_t>> iblank;
  if (zone.iblank()) iblank.emplace().reserve(static_cast<std::size_t>(out.nodes()));
  for (std::int64_t k = range.lo[2]; k <= range.hi[2]; ++k)
    for (std::int64_t j = range.lo[1]; j <= range.hi[1]; ++j)
      for (std::int64_t i = range.lo[0]; i <= range.hi[0]; ++i) {
        coords.push_back(zone.node(i, j, k));
        if (iblank) iblank->push_back((*zone.iblank())[static_cast<std::size_t>(d.index(i, j, k))]);
      }
  return Zone::create(std::move(name), out, std::move(coords), std::move(iblank));
}

std::vector<float> slicePieceScalars(const Dims& parent, std::span<const float> values, const NodeRange& range) {
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(range.dims().nodes()));
  for (std::int64_t k = range.lo[2]; k <= range.hi[2]; ++k)
    for (std::int64_t j = range.lo[1]; j <= range.hi[1]; ++j)
      for (std::int64_t i = range.lo[0]; i <= range.hi[0]; ++i)
        out.push_back(values[static_cast<std::size_t>(parent.index(i, j, k))]);
  return out;
}

std::vector<NodeRange> cutRange(const NodeRange& range, const std::array<int, 3>& parts) {
  // Cut planes per axis: piece p spans nodes [cut[p], cut[p + 1]], sharing the cut nodes.
  std::array<std::vector<std::int64_t>, 3> cuts;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t cells = range.hi[a] - range.lo[a];
    const std::int64_t m = std::clamp<std::int64_t>(parts[a], 1, std::max<std::int64_t>(cells, 1));
    for (std::int64_t p = 0; p <= m; ++p) cuts[a].push_back(range.lo[a] + cells * p / m);
  }
  std::vector<NodeRange> out;
  for (std::size_t c = 0; c + 1 < cuts[2].size(); ++c)
    for (std::size_t b = 0; b + 1 < cuts[1].size(); ++b)
      for (std::size_t a = 0; a + 1 < cuts[0].size(); ++a) {
        out.push_back({{cuts[0][a], cuts[1][b], cuts[2][c]}, {cuts[0][a + 1], cuts[1][b + 1], cuts[2][c + 1]}});
      }
  return out;
}

std::array<NodeRange, 2> halveRange(const NodeRange& range, int axis) {
  NodeRange a = range, b = range;
  const std::int64_t mid = range.lo[axis] + (range.hi[axis] - range.lo[axis]) / 2;
  a.hi[axis] = mid;
  b.lo[axis] = mid;
  return {a, b};
}

}  // namespace warpvis::grid
