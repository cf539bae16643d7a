#pragma once
// Empty-space skipping: the warp lattice in bricks of kCellsPerBrick³ cells; a brick is occupied
// when any voxel on its cells' corners is not exterior (so, with the stencil test compiled in,
// every point whose warp fetch could pass the stencil and range tests lies in an occupied brick). The ray caster
// marches only between a pixel's first entry into and last exit from an occupied brick.

#include <warpvis/warp/Warp.h>

#include <glm/vec3.hpp>

#include <vector>

namespace warpvis::render::detail {

inline constexpr int kCellsPerBrick = 8;

struct Bricks {
  std::vector<glm::vec3> loHi;  // per occupied brick: lo, hi (half a voxel wider), box-relative
  std::size_t total = 0;        // bricks in the lattice
  std::size_t occupied() const { return loHi.size() / 2; }
};

Bricks occupiedBricks(const warp::Warp& warp);

// Distance from box-relative point p to the nearest occupied brick (0 inside one).
double distanceToBricks(const Bricks& bricks, const glm::dvec3& p);

// The smallest depth along `forward` from p of any occupied brick corner.
double nearestBrickDepth(const Bricks& bricks, const glm::dvec3& p, const glm::dvec3& forward);

}  // namespace warpvis::render::detail
