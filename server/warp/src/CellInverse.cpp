#include <warpvis/warp/CellInverse.h>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>

namespace warpvis::warp {
namespace {

constexpr int kMaxIterations = 40;
constexpr int kMaxHalvings = 20;
constexpr double kStepTolerance = 1e-12;

// Kuhn's six tetrahedra of the unit cube: corner paths 0 → a → a+b → 7 over the axis orders.
constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

glm::dvec3 cornerLocal(int c) {
  return glm::dvec3(c & 1, (c >> 1) & 1, (c >> 2) & 1);
}

// Columns ∂X/∂u, ∂X/∂v, ∂X/∂w of the trilinear map at uvw.
glm::dmat3 jacobian(const CellCorners& c, const glm::dvec3& q) {
  const auto& x = c.rel;
  const double u = q.x, v = q.y, w = q.z;
  const glm::dvec3 du = (1 - v) * (1 - w) * (x[1] - x[0]) + v * (1 - w) * (x[3] - x[2]) + (1 - v) * w * (x[5] - x[4]) +
                        v * w * (x[7] - x[6]);
  const glm::dvec3 dv = (1 - u) * (1 - w) * (x[2] - x[0]) + u * (1 - w) * (x[3] - x[1]) + (1 - u) * w * (x[6] - x[4]) +
                        u * w * (x[7] - x[5]);
  const glm::dvec3 dw = (1 - u) * (1 - v) * (x[4] - x[0]) + u * (1 - v) * (x[5] - x[1]) + (1 - u) * v * (x[6] - x[2]) +
                        u * v * (x[7] - x[3]);
  return glm::dmat3(du, dv, dw);
}

}  // namespace

glm::dmat3 jacobianAt(const CellCorners& c, const glm::dvec3& uvw) {
  return jacobian(c, uvw);
}

CellCorners cellCorners(const grid::Zone& zone, std::int64_t i, std::int64_t j, std::int64_t k) {
  CellCorners c;
  c.origin = zone.node(i, j, k);
  for (int n = 0; n < 8; ++n)
    c.rel[size_t(n)] = zone.node(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1)) - c.origin;
  // The corners' bounding-box diagonal: within a factor of the longest corner distance and far
  // cheaper (this runs once per cell and per walk step).
  glm::dvec3 lo = c.rel[0], hi = c.rel[0];
  for (const glm::dvec3& r : c.rel) {
    lo = glm::min(lo, r);
    hi = glm::max(hi, r);
  }
  c.size = glm::length(hi - lo);
  return c;
}

glm::dvec3 trilinearRelative(const CellCorners& c, const glm::dvec3& q) {
  const auto& x = c.rel;
  const glm::dvec3 a = glm::mix(x[0], x[1], q.x), b = glm::mix(x[2], x[3], q.x);
  const glm::dvec3 d = glm::mix(x[4], x[5], q.x), e = glm::mix(x[6], x[7], q.x);
  return glm::mix(glm::mix(a, b, q.y), glm::mix(d, e, q.y), q.z);
}

Inverse invertTrilinear(const CellCorners& c, const glm::dvec3& p, glm::dvec3 guess) {
  Inverse out;
  out.uvw = guess;
  const glm::dvec3 target = p - c.origin;
  if (!(c.size > 0.0)) return out;
  glm::dvec3 r = target - trilinearRelative(c, out.uvw);
  double residual = glm::length(r);
  for (out.iterations = 1; out.iterations <= kMaxIterations; ++out.iterations) {
    const glm::dmat3 J = jacobian(c, out.uvw);
    const double det = glm::determinant(J);
    // Singular relative to the cell's size: a collapsed cell has no unique inverse here.
    if (!(std::abs(det) > 1e-14 * c.size * c.size * c.size)) return out;
    glm::dvec3 step = glm::inverse(J) * r;
    // Keep a wild first step from leaving the neighbourhood of the cell.
    const double longest = std::max({std::abs(step.x), std::abs(step.y), std::abs(step.z)});
    if (longest > 2.0) step *= 2.0 / longest;
    double newResidual = 0.0;
    glm::dvec3 next = out.uvw;
    for (int h = 0; h <= kMaxHalvings; ++h) {
      next = out.uvw + step;
      newResidual = glm::length(target - trilinearRelative(c, next));
      if (newResidual < residual || newResidual == 0.0) break;
      step *= 0.5;
    }
    const double moved =
        std::max({std::abs(next.x - out.uvw.x), std::abs(next.y - out.uvw.y), std::abs(next.z - out.uvw.z)});
    out.uvw = next;
    r = target - trilinearRelative(c, out.uvw);
    residual = glm::length(r);
    if (moved < kStepTolerance || residual <= 1e-15 * c.size) {
      out.converged = residual <= 1e-9 * c.size;
      return out;
    }
  }
  out.converged = residual <= 1e-9 * c.size;
  return out;
}

CellTetrahedra prepareTetrahedra(const CellCorners& c) {
  CellTetrahedra t;
  for (int n = 0; n < 6; ++n) {
    const glm::dvec3 a = c.rel[size_t(kTets[n][0])];
    const glm::dmat3 m(c.rel[size_t(kTets[n][1])] - a, c.rel[size_t(kTets[n][2])] - a, c.rel[size_t(kTets[n][3])] - a);
    const double det = glm::determinant(m);
    t.usable[size_t(n)] = std::abs(det) > 1e-14 * c.size * c.size * c.size;  // flat tetrahedra hold nothing
    if (t.usable[size_t(n)]) t.inverse[size_t(n)] = glm::inverse(m);
  }
  return t;
}

std::optional<glm::dvec3> locateInTetrahedra(const CellCorners& c, const CellTetrahedra& t, const glm::dvec3& p,
                                             double eps) {
  const glm::dvec3 target = p - c.origin;
  for (int n = 0; n < 6; ++n) {
    if (!t.usable[size_t(n)]) continue;
    const auto& tet = kTets[n];
    const glm::dvec3 l = t.inverse[size_t(n)] * (target - c.rel[size_t(tet[0])]);  // barycentric λ1..λ3
    const double l0 = 1.0 - l.x - l.y - l.z;
    if (l.x >= -eps && l.y >= -eps && l.z >= -eps && l0 >= -eps) {
      return l0 * cornerLocal(tet[0]) + l.x * cornerLocal(tet[1]) + l.y * cornerLocal(tet[2]) +
             l.z * cornerLocal(tet[3]);
    }
  }
  return std::nullopt;
}

std::optional<glm::dvec3> locateInTetrahedra(const CellCorners& c, const glm::dvec3& p, double eps) {
  return locateInTetrahedra(c, prepareTetrahedra(c), p, eps);
}

Location locate(const grid::Zone& zone, const glm::dvec3& p, std::int64_t i, std::int64_t j, std::int64_t k,
                int maxSteps) {
  const grid::Dims& d = zone.dims();
  Location loc{false, i, j, k, glm::dvec3(0.5)};
  glm::dvec3 guess(0.5);
  for (int step = 0; step < maxSteps; ++step) {
    const CellCorners c = cellCorners(zone, loc.i, loc.j, loc.k);
    const Inverse inv = invertTrilinear(c, p, guess);
    loc.uvw = inv.uvw;
    if (inv.converged && inUnitCube(inv.uvw)) {
      loc.uvw = glm::clamp(inv.uvw, glm::dvec3(0.0), glm::dvec3(1.0));
      loc.inside = true;
      return loc;
    }
    // Step across the face with the largest violation; leaving the grid means outside. When
    // Newton failed (the point is far from this cell), the linearisation at the cell centre
    // still says which way to go.
    glm::dvec3 dir = inv.uvw;
    if (!inv.converged) {
      const glm::dmat3 J = jacobian(c, glm::dvec3(0.5));
      if (std::abs(glm::determinant(J)) > 1e-14 * c.size * c.size * c.size) {
        dir = glm::dvec3(0.5) + glm::inverse(J) * (p - c.origin - trilinearRelative(c, glm::dvec3(0.5)));
      }
    }
    const double viol[3] = {std::max(-dir.x, dir.x - 1.0), std::max(-dir.y, dir.y - 1.0),
                            std::max(-dir.z, dir.z - 1.0)};
    const int axis = int(std::max_element(viol, viol + 3) - viol);
    if (!(viol[axis] > 0.0)) return loc;  // no convergence but no direction either: give up
    std::int64_t* idx[3] = {&loc.i, &loc.j, &loc.k};
    const std::int64_t cellsOnAxis[3] = {d.ni - 1, d.nj - 1, d.nk - 1};
    const bool up = dir[axis] > 1.0;
    if ((up && *idx[axis] + 1 >= cellsOnAxis[axis]) || (!up && *idx[axis] == 0)) return loc;
    *idx[axis] += up ? 1 : -1;
    guess = glm::clamp(dir, glm::dvec3(0.0), glm::dvec3(1.0));
    guess[axis] = up ? 0.0 : 1.0;
  }
  return loc;
}

}  // namespace warpvis::warp
