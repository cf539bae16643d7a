#include <warpvis/warp/Seams.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace warpvis::warp {

std::array<std::int64_t, 3> seamCrossingsByAxis(const Warp& warp, const grid::Zone& zone) {
  const grid::Dims& d = zone.dims();
  const double half[3] = {0.5 * double(d.ni - 1), 0.5 * double(d.nj - 1), 0.5 * double(d.nk - 1)};
  // A jump of over half the zone also happens without a seam where a voxel spans most of a
  // strongly stretched direction (a boundary layer thinner than a voxel). There, the midpoint's
  // interpolated grid coordinates still map back next to the midpoint; across a seam they map to
  // the far side of the grid. Only the second is a crossing.
  const double tolerance = 2.0 * glm::length(warp.voxelSize());
  std::array<std::int64_t, 3> out{0, 0, 0};
  for (int z = 0; z < warp.res.nz; ++z)
    for (int y = 0; y < warp.res.ny; ++y)
      for (int x = 0; x < warp.res.nx; ++x) {
        const std::size_t v = warp.index(x, y, z);
        if (warp.cls[v] != VoxelClass::Interior) continue;
        const int next[3][3] = {{x + 1, y, z}, {x, y + 1, z}, {x, y, z + 1}};
        for (const auto& q : next) {
          if (q[0] >= warp.res.nx || q[1] >= warp.res.ny || q[2] >= warp.res.nz) continue;
          const std::size_t n = warp.index(q[0], q[1], q[2]);
          if (warp.cls[n] != VoxelClass::Interior) continue;
          bool jumps[3] = {false, false, false};
          bool any = false;
          for (int a = 0; a < 3; ++a) {
            jumps[a] = half[a] >= 1.0 && std::abs(static_cast<double>(warp.str[n][a] - warp.str[v][a])) > half[a];
            any = any || jumps[a];
          }
          if (!any) continue;
          const glm::dvec3 mid = 0.5 * (warp.centre(x, y, z) + warp.centre(q[0], q[1], q[2]));
          const glm::dvec3 str = 0.5 * (glm::dvec3(warp.str[v]) + glm::dvec3(warp.str[n]));
          if (glm::length(zone.map(str) - mid) <= tolerance) continue;
          for (int a = 0; a < 3; ++a) out[static_cast<std::size_t>(a)] += jumps[a];
        }
      }
  return out;
}

namespace {

struct Splitter {
  const grid::Zone& zone;
  std::int64_t probeVoxels;
  int threads;
  SeamSplit out;

  Result<void> split(const grid::NodeRange& range, int depth) {
    auto piece = grid::subZone(zone, range, zone.name());
    if (!piece) return piece.error();
    BuildParams params;
    params.resolution = resolutionForBudget(piece->bounds(), probeVoxels);
    params.threads = threads;
    params.warnSeams = false;  // finding seams is the point here
    auto w = buildWarp(*piece, params);
    if (!w) return w.error();
    const auto byAxis = seamCrossingsByAxis(*w, *piece);
    if (depth == 0) out.crossings = byAxis[0] + byAxis[1] + byAxis[2];
    const int axis = static_cast<int>(std::max_element(byAxis.begin(), byAxis.end()) - byAxis.begin());
    const std::int64_t cells = range.hi[axis] - range.lo[axis];
    if (byAxis[static_cast<std::size_t>(axis)] == 0 || depth >= maxDepth || cells < 2) {
      out.pieces.push_back(range);
      return {};
    }
    ++out.cuts;
    for (const grid::NodeRange& half : grid::halveRange(range, axis)) {
      if (auto ok = split(half, depth + 1); !ok) return ok;
    }
    return {};
  }
  int maxDepth = 3;
};

}  // namespace

Result<SeamSplit> splitAtSeams(const grid::Zone& zone, std::int64_t probeVoxels, int maxDepth, int threads) {
  Splitter s{zone, probeVoxels, threads, {}};
  s.maxDepth = maxDepth;
  if (auto ok = s.split(grid::NodeRange::whole(zone.dims()), 0); !ok) return ok.error();
  return std::move(s.out);
}

std::vector<Resolution> resolutionsForBudget(const std::vector<grid::Aabb>& boxes, std::int64_t voxels) {
  double volume = 0.0;
  for (const grid::Aabb& b : boxes) {
    const glm::dvec3 s = glm::max(b.size(), glm::dvec3(1e-300));
    volume += s.x * s.y * s.z;
  }
  const double scale = std::cbrt(static_cast<double>(std::max<std::int64_t>(voxels, 8)) / std::max(volume, 1e-300));
  std::vector<Resolution> out;
  for (const grid::Aabb& b : boxes) {
    const glm::dvec3 s = glm::max(b.size(), glm::dvec3(1e-300));
    auto axis = [&](double len) { return static_cast<int>(std::clamp<double>(std::round(len * scale), 2.0, 4096.0)); };
    out.push_back({axis(s.x), axis(s.y), axis(s.z)});
  }
  return out;
}

}  // namespace warpvis::warp
