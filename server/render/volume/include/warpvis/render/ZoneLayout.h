#pragma once
// How the zones of a multi-zone dataset sit on the GPU, computed on the CPU (and tested there):
//  - texture atlases: every zone's warp in one 3D texture and every zone's scalars in another,
//    each zone a box of texels at its own offset, so the zone count is bounded by texture size
//    and memory, not by texture units;
//  - a lookup grid over the dataset's box: per cell, the zones that can hold a point of it, in
//    ascending zone order; a ray sample tests only those.
//  - whether zones overlap in volume (more than sharing faces): only then does a sample need the
//    overlap rule (warp/ZoneRule.h); abutting zones take the first zone that holds the sample.

#include <warpvis/core/Result.h>
#include <warpvis/grid/CurvilinearGrid.h>
#include <warpvis/warp/Warp.h>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace warpvis::render {

struct AtlasPlan {
  glm::ivec3 size{0};               // texels of the atlas
  std::vector<glm::ivec3> offsets;  // per box, its first texel
  std::int64_t texels() const { return std::int64_t{size.x} * size.y * size.z; }
};

// Boxes of texels packed in shelves (rows along x, layers of rows along y, layers along z), the
// atlas's sides kept near the cube root of the total and at most `maxSide`. Fails naming the
// sizes when they cannot fit.
Result<AtlasPlan> packAtlas(const std::vector<glm::ivec3>& boxes, int maxSide);

struct ZoneLookup {
  glm::ivec3 cells{1};
  glm::dvec3 cellsPerUnit{0.0};      // lookup cells per world unit along each axis
  std::vector<glm::uvec2> ranges;    // per cell (x fastest): (first, count) into `zones`
  std::vector<std::uint32_t> zones;  // zone indices, ascending within a cell
  std::size_t maxPerCell = 0;
};

// One zone's region that can hold points: boxes relative to the dataset box's lo corner (lo, hi
// pairs), e.g. its occupied empty-space bricks.
struct ZoneRegion {
  std::uint32_t zone = 0;
  std::vector<glm::vec3> loHi;
};

// The lookup grid over a dataset box of `size` (relative coordinates [0, size]) with about
// `cellBudget` cells following the box's aspect; a zone is listed in every cell that one of its
// boxes touches (closed intervals, widened by a millionth of the box so rounding cannot drop one).
ZoneLookup buildZoneLookup(const glm::dvec3& size, const std::vector<ZoneRegion>& regions, std::int64_t cellBudget);

// Whether two of the warps' zones hold a common point away from their boundaries: a voxel centre
// that is interior in one warp with its 6 neighbours interior too, and whose nearest voxel in
// the other warp is interior with its 6 neighbours interior. Abutting zones, which share only
// faces, never pass that test; overlaps thinner than about two voxels are not seen.
bool zonesOverlap(const std::vector<const warp::Warp*>& warps);

}  // namespace warpvis::render
