#include "EmptySpace.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace warpvis::render::detail {

Bricks occupiedBricks(const warp::Warp& warp) {
  const int n[3] = {warp.res.nx, warp.res.ny, warp.res.nz};
  int nb[3];
  for (int a = 0; a < 3; ++a) nb[a] = (n[a] - 1 + kCellsPerBrick - 1) / kCellsPerBrick;
  Bricks out;
  out.total = static_cast<std::size_t>(nb[0]) * static_cast<std::size_t>(nb[1]) * static_cast<std::size_t>(nb[2]);
  const glm::dvec3 voxel = warp.voxelSize();
  for (int bz = 0; bz < nb[2]; ++bz)
    for (int by = 0; by < nb[1]; ++by)
      for (int bx = 0; bx < nb[0]; ++bx) {
        const int b[3] = {bx, by, bz};
        int lo[3], hi[3];  // voxel (corner) index range of the brick's cells, inclusive
        for (int a = 0; a < 3; ++a) {
          lo[a] = b[a] * kCellsPerBrick;
          hi[a] = std::min(lo[a] + kCellsPerBrick, n[a] - 1);
        }
        bool occupied = false;
        for (int z = lo[2]; z <= hi[2] && !occupied; ++z)
          for (int y = lo[1]; y <= hi[1] && !occupied; ++y)
            for (int x = lo[0]; x <= hi[0]; ++x)
              if (warp.cls[warp.index(x, y, z)] != warp::VoxelClass::Exterior) {
                occupied = true;
                break;
              }
        if (!occupied) continue;
        // Half a voxel wider on every side: a ray grazing a brick's silhouette might miss its
        // rasterised faces (fixed-point edges against float rays); the margin keeps such rays
        // half a voxel away from anything occupied.
        out.loHi.emplace_back((glm::dvec3(lo[0], lo[1], lo[2]) - 0.5) * voxel);
        out.loHi.emplace_back((glm::dvec3(hi[0], hi[1], hi[2]) + 0.5) * voxel);
      }
  return out;
}

double distanceToBricks(const Bricks& bricks, const glm::dvec3& p) {
  double best = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i + 1 < bricks.loHi.size(); i += 2) {
    const glm::dvec3 lo(bricks.loHi[i]), hi(bricks.loHi[i + 1]);
    const glm::dvec3 d = glm::max(glm::max(lo - p, p - hi), glm::dvec3(0.0));
    best = std::min(best, std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
  }
  return best;
}

double nearestBrickDepth(const Bricks& bricks, const glm::dvec3& p, const glm::dvec3& forward) {
  double best = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i + 1 < bricks.loHi.size(); i += 2) {
    const glm::dvec3 lo(bricks.loHi[i]), hi(bricks.loHi[i + 1]);
    // The nearest corner along forward: lo where forward is positive, hi where negative.
    const glm::dvec3 c(forward.x >= 0 ? lo.x : hi.x, forward.y >= 0 ? lo.y : hi.y, forward.z >= 0 ? lo.z : hi.z);
    best = std::min(best, glm::dot(c - p, forward));
  }
  return best;
}

}  // namespace warpvis::render::detail
