#include "SurfaceMesh.h"

#include <glm/geometric.hpp>

#include <array>

namespace warpvis::render::detail {
namespace {

using Ijk = std::array<std::int64_t, 3>;

struct MeshBuilder {
  const SurfaceZone& z;
  const glm::dvec3& boxLo;
  SurfaceMesh& mesh;

  const grid::Dims& dims() const { return z.zone->dims(); }
  std::int64_t extent(int axis) const { return axis == 0 ? dims().ni : (axis == 1 ? dims().nj : dims().nk); }
  const glm::dvec3& at(const Ijk& n) const { return z.zone->node(n[0], n[1], n[2]); }
  bool blanked(const Ijk& n) const {
    const auto& iblank = z.zone->iblank();
    return iblank && (*iblank)[static_cast<std::size_t>(dims().index(n[0], n[1], n[2]))] == 0;
  }

  std::uint32_t vertex(const Ijk& n, const glm::vec3& normal, SurfaceStyle style, const glm::vec3& color) {
    const glm::ivec3 texel = z.scalarTexel + glm::ivec3(int(n[0]), int(n[1]), int(n[2]));
    mesh.vertices.push_back({glm::vec3(at(n) - boxLo), normal, glm::ivec4(texel, int(style)), glm::vec4(color, 1.0f)});
    return static_cast<std::uint32_t>(mesh.vertices.size() - 1);
  }

  // The zone's nodes with node[axis] = index as triangles (a structured quad mesh).
  void plane(int axis, std::int64_t index, SurfaceStyle style, const glm::vec3& color) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const std::int64_t nu = extent(u), nv = extent(v);
    const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
    Ijk n{};
    n[axis] = index;
    for (std::int64_t iv = 0; iv < nv; ++iv) {
      for (std::int64_t iu = 0; iu < nu; ++iu) {
        // In-plane tangents by central differences (one-sided at the edges): the normal is
        // their cross product, 0 where the grid folds to a line or point.
        auto node = [&](std::int64_t a, std::int64_t b) {
          Ijk m = n;
          m[u] = a;
          m[v] = b;
          return at(m);
        };
        const glm::dvec3 du = node(std::min(iu + 1, nu - 1), iv) - node(std::max(iu - 1, std::int64_t{0}), iv);
        const glm::dvec3 dv = node(iu, std::min(iv + 1, nv - 1)) - node(iu, std::max(iv - 1, std::int64_t{0}));
        const glm::dvec3 c = glm::cross(du, dv);
        const double length = glm::length(c);
        const glm::vec3 normal = length > 1e-300 ? glm::vec3(c / length) : glm::vec3(0.0f);
        n[u] = iu;
        n[v] = iv;
        vertex(n, normal, style, color);
      }
    }
    auto id = [&](std::int64_t iu, std::int64_t iv) { return first + static_cast<std::uint32_t>(iv * nu + iu); };
    for (std::int64_t iv = 0; iv + 1 < nv; ++iv) {
      for (std::int64_t iu = 0; iu + 1 < nu; ++iu) {
        bool hole = false;
        for (int c = 0; c < 4 && !hole; ++c) {
          Ijk m = n;
          m[u] = iu + (c & 1);
          m[v] = iv + (c >> 1);
          hole = blanked(m);
        }
        if (hole) continue;
        mesh.triangles.insert(mesh.triangles.end(), {id(iu, iv), id(iu + 1, iv), id(iu + 1, iv + 1), id(iu, iv),
                                                     id(iu + 1, iv + 1), id(iu, iv + 1)});
      }
    }
  }

  // The grid line along `axis` at the other axes' local indices in `n`.
  void edge(int axis, Ijk n, const glm::vec3& color) {
    std::uint32_t previous = 0;
    for (std::int64_t i = 0; i < extent(axis); ++i) {
      n[axis] = i;
      const std::uint32_t id = vertex(n, glm::vec3(0.0f), SurfaceStyle::Line, color);
      if (i > 0) mesh.lines.insert(mesh.lines.end(), {previous, id});
      previous = id;
    }
  }

  bool onDatasetSide(int axis, bool high) const {
    return high ? z.range.hi[axis] == z.datasetRange.hi[axis] : z.range.lo[axis] == z.datasetRange.lo[axis];
  }
};

}  // namespace

SurfaceMesh buildSurfaceMesh(const std::vector<SurfaceZone>& zones, const std::vector<Surface>& surfaces, bool outline,
                             const glm::dvec3& boxLo, const glm::vec3& lineColor) {
  SurfaceMesh mesh;
  for (const SurfaceZone& z : zones) {
    MeshBuilder b{z, boxLo, mesh};
    for (const Surface& s : surfaces) {
      if (s.zone && *s.zone != z.datasetZone) continue;
      const SurfaceStyle style = s.byScalar ? SurfaceStyle::Scalar : SurfaceStyle::Solid;
      const glm::vec3 color(s.color);
      if (s.kind == SurfaceKind::Plane) {
        auto global = planeIndex(s, z.datasetRange.dims());
        if (!global) continue;  // checkSurfaces has said so; a piece never holds more than its zone
        const std::int64_t local = *global - z.range.lo[s.axis];
        if (local >= 0 && local < b.extent(s.axis)) b.plane(s.axis, local, style, color);
        continue;
      }
      for (int axis = 0; axis < 3; ++axis) {
        for (bool high : {false, true}) {
          if (b.onDatasetSide(axis, high)) b.plane(axis, high ? b.extent(axis) - 1 : 0, style, color);
        }
      }
    }
    if (!outline) continue;
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int corner = 0; corner < 4; ++corner) {
        const bool highU = corner & 1, highV = corner & 2;
        if (!b.onDatasetSide(u, highU) || !b.onDatasetSide(v, highV)) continue;
        Ijk n{};
        n[u] = highU ? b.extent(u) - 1 : 0;
        n[v] = highV ? b.extent(v) - 1 : 0;
        b.edge(axis, n, lineColor);
      }
    }
  }
  return mesh;
}

}  // namespace warpvis::render::detail
