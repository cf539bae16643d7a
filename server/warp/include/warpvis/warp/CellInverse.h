#pragma once
// Point location inside one hexahedral cell of a curvilinear zone, the kernel of the warp
// builder and of its error measurement.
//
// Local coordinates (u,v,w) ∈ [0,1]³ map to physical space by the cell's trilinear map
// X(u,v,w) = Σ corners · weights, the same map Zone::map uses. Corner c has local coordinates
// (c & 1, c >> 1 & 1, c >> 2 & 1). Corners are stored relative to corner 0 so that grids far
// from the origin (offset 1e8) keep their precision.

#include <warpvis/grid/CurvilinearGrid.h>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <optional>

namespace warpvis::warp {

struct CellCorners {
  glm::dvec3 origin{0.0};           // corner 0 in physical space
  std::array<glm::dvec3, 8> rel{};  // corners minus origin
  double size = 0.0;                // the longest corner-to-corner distance: the tolerance scale
};

CellCorners cellCorners(const grid::Zone& zone, std::int64_t i, std::int64_t j, std::int64_t k);

// X(uvw) - origin.
glm::dvec3 trilinearRelative(const CellCorners& c, const glm::dvec3& uvw);

// Columns ∂X/∂u, ∂X/∂v, ∂X/∂w of the cell's trilinear map at uvw.
glm::dmat3 jacobianAt(const CellCorners& c, const glm::dvec3& uvw);

struct Inverse {
  bool converged = false;
  glm::dvec3 uvw{0.5};
  int iterations = 0;
};

// Safeguarded Newton iteration for X(uvw) = p: a step that does not reduce the residual is
// halved (up to 20 times); stops when the step is below 1e-12 in local units or after 40
// iterations; refuses singular Jacobians (degenerate cells) instead of dividing by ~0.
Inverse invertTrilinear(const CellCorners& c, const glm::dvec3& p, glm::dvec3 guess);

// The cell's 6 tetrahedra (Kuhn split along the 0-7 diagonal: conforming across neighbours).
// Returns the barycentric interpolation of the local corner coordinates when a tetrahedron
// holds p (within `eps` in barycentric units), which is the paper's point location (§3.1).
std::optional<glm::dvec3> locateInTetrahedra(const CellCorners& c, const glm::dvec3& p, double eps = 1e-12);

// The same with the tetrahedra's inverse matrices computed once per cell (the builder tests
// many voxel centres against each cell).
struct CellTetrahedra {
  std::array<glm::dmat3, 6> inverse{};
  std::array<bool, 6> usable{};
};
CellTetrahedra prepareTetrahedra(const CellCorners& c);
std::optional<glm::dvec3> locateInTetrahedra(const CellCorners& c, const CellTetrahedra& t, const glm::dvec3& p,
                                             double eps = 1e-12);

// Whether uvw lies in the unit cube, within `eps`.
inline bool inUnitCube(const glm::dvec3& uvw, double eps = 1e-9) {
  return uvw.x >= -eps && uvw.y >= -eps && uvw.z >= -eps && uvw.x <= 1.0 + eps && uvw.y <= 1.0 + eps &&
         uvw.z <= 1.0 + eps;
}

// Exact point location in a zone by walking from a start cell: Newton in the current cell, and
// a step to the neighbour across the face the solution leaves by, until the point is inside a
// cell or would leave the grid. At most `maxSteps` cells are visited. The walk is local: start it
// a few cells from the point (on a strongly curved grid a far start can walk out of the grid).
struct Location {
  bool inside = false;
  std::int64_t i = 0, j = 0, k = 0;  // the cell
  glm::dvec3 uvw{0.5};               // local coordinates in it
  glm::dvec3 grid() const { return glm::dvec3(double(i), double(j), double(k)) + uvw; }
};

Location locate(const grid::Zone& zone, const glm::dvec3& p, std::int64_t i, std::int64_t j, std::int64_t k,
                int maxSteps = 64);

}  // namespace warpvis::warp
