#pragma once
// Opaque surfaces drawn with the volume: a zone's boundary faces, or a grid plane (i, j or
// k = const, e.g. the body wall k = 0), shaded and either coloured by the scalar through the
// transfer function's colours or in one colour. They are meshes of the grid's own nodes, so
// their geometry is exact (no warp); the volume's rays end at them (VolumeRenderer).
//
// One text form everywhere (the CLI's --surface, the protocol's scene.surfaces, the browser):
//   WHERE[@ZONE][:COLOR]
//   WHERE  boundary | i=N | j=N | k=N    N a node index; negative counts from the last (-1)
//   ZONE   a dataset zone index; absent: every visible zone
//   COLOR  scalar | R,G,B (0..1); absent: scalar for planes, light grey for boundaries

#include <warpvis/core/Result.h>
#include <warpvis/grid/CurvilinearGrid.h>

#include <glm/vec3.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace warpvis::render {

enum class SurfaceKind { Boundary, Plane };

struct Surface {
  SurfaceKind kind = SurfaceKind::Plane;
  int axis = 2;                     // Plane: 0 i, 1 j, 2 k
  std::int64_t index = 0;           // Plane: the node index along `axis`; negative counts from the last
  std::optional<std::size_t> zone;  // a dataset zone; none: every visible zone
  bool byScalar = true;             // coloured by the transfer function; false: `color`
  glm::dvec3 color{0.8, 0.8, 0.8};
  bool operator==(const Surface&) const = default;
};

// At most this many surfaces per scene (each is one mesh per zone it cuts).
inline constexpr std::size_t kMaxSurfaces = 16;

// The text form above; errors name what is wrong in `text`.
Result<Surface> parseSurface(const std::string& text);
std::string toString(const Surface& s);

// The plane's node index in a zone of `dims` (negative indices counted from the last), or an
// error naming the surface and the zone's index range.
Result<std::int64_t> planeIndex(const Surface& s, const grid::Dims& dims);

// Whether zone `zone` of `dims` has the plane of surface `surfaces[n]` (always, for a boundary);
// the error reads "scene.surfaces[n] 'TEXT': zone Z: the zone has nodes k = 0..M (or -N..-1)".
Result<void> checkSurfaceInZone(const Surface& s, std::size_t n, std::size_t zone, const grid::Dims& dims);

// Each surface against the dataset's zones (their node dims): the zone exists, and a plane's
// index lies in every zone it applies to (validateScene checks their count and colours). Errors
// start "scene.surfaces[n] 'TEXT': ".
Result<void> checkSurfaces(const std::vector<Surface>& surfaces, const std::vector<grid::Dims>& zoneDims);

}  // namespace warpvis::render
