#pragma once
// The meshes of a scene's surfaces and outline (Surfaces.h), built on the CPU from the grid's
// nodes: triangles of each plane or boundary face a rendered zone holds, and line segments
// along the zone edges. Rendered zones may be pieces of a dataset zone (seam splits): surfaces
// are named in dataset-zone node indices, and a piece draws only the faces and edges that lie
// on its dataset zone's boundary, so a seam's cut faces are not drawn. Private to the volume
// module.

#include <warpvis/grid/ZonePiece.h>
#include <warpvis/render/Surfaces.h>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <vector>

namespace warpvis::render::detail {

// One rendered zone as the surfaces see it.
struct SurfaceZone {
  const grid::Zone* zone = nullptr;
  std::size_t datasetZone = 0;
  grid::NodeRange range;         // its nodes in the dataset zone
  grid::NodeRange datasetRange;  // every node of the dataset zone
  glm::ivec3 scalarTexel{0};     // where its node (0,0,0) is in the scalar texture (atlas)
};

// How a vertex is coloured (SurfaceVertex::style), surface.vert's kStyle*.
enum class SurfaceStyle : std::int32_t { Solid = 0, Scalar = 1, Line = 2 };

struct SurfaceVertex {
  glm::vec3 position;  // relative to the volume box's lo corner
  glm::vec3 normal;    // unit, or 0 where the grid is degenerate (drawn unlit)
  glm::ivec4 node;     // xyz: the node's scalar texel; w: SurfaceStyle
  glm::vec4 color;     // Solid: the colour
};
static_assert(sizeof(SurfaceVertex) == 56, "SurfaceVertex is read as packed attributes");

struct SurfaceMesh {
  std::vector<SurfaceVertex> vertices;
  std::vector<std::uint32_t> triangles;  // indices, 3 per triangle
  std::vector<std::uint32_t> lines;      // indices, 2 per segment
};

// The mesh of `surfaces` (checked with checkSurfaces) and, if `outline`, the zone edges, over
// `zones` (the visible rendered zones); positions relative to `boxLo`. Cells with a blanked
// node (iblank 0) are left out of planes and faces.
SurfaceMesh buildSurfaceMesh(const std::vector<SurfaceZone>& zones, const std::vector<Surface>& surfaces, bool outline,
                             const glm::dvec3& boxLo, const glm::vec3& lineColor);

}  // namespace warpvis::render::detail
