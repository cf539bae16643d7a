#include <warpvis/grid/CellQuality.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace warpvis::grid {
namespace {

// Relative size under which a corner determinant counts as zero: |det| ≤ eps · |e0||e1||e2|.
constexpr double kDegenerate = 1e-12;

enum class Corner : std::int8_t { Negative = -1, Zero = 0, Positive = 1 };

}  // namespace

std::array<std::int8_t, 8> cornerSigns(const Zone& zone, std::int64_t i, std::int64_t j, std::int64_t k) {
  std::array<std::int8_t, 8> out{};
  for (int c = 0; c < 8; ++c) {
    const int a = c & 1, b = (c >> 1) & 1, e = (c >> 2) & 1;
    const glm::dvec3& p = zone.node(i + a, j + b, k + e);
    const glm::dvec3 e0 = (zone.node(i + 1 - a, j + b, k + e) - p) * (a ? -1.0 : 1.0);
    const glm::dvec3 e1 = (zone.node(i + a, j + 1 - b, k + e) - p) * (b ? -1.0 : 1.0);
    const glm::dvec3 e2 = (zone.node(i + a, j + b, k + 1 - e) - p) * (e ? -1.0 : 1.0);
    const double det = glm::dot(e0, glm::cross(e1, e2));
    const double scale = glm::length(e0) * glm::length(e1) * glm::length(e2);
    if (scale > 0.0 && std::abs(det) > kDegenerate * scale) out[static_cast<size_t>(c)] = det > 0.0 ? 1 : -1;
  }
  return out;
}

std::vector<float> nodeVolumes(const Zone& zone) {
  const Dims& d = zone.dims();
  std::vector<double> acc(static_cast<std::size_t>(d.nodes()), 0.0);
  for (std::int64_t k = 0; k + 1 < d.nk; ++k)
    for (std::int64_t j = 0; j + 1 < d.nj; ++j)
      for (std::int64_t i = 0; i + 1 < d.ni; ++i) {
        glm::dvec3 c[8];
        for (int n = 0; n < 8; ++n) c[n] = zone.node(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
        const glm::dvec3 ei = 0.25 * ((c[1] - c[0]) + (c[3] - c[2]) + (c[5] - c[4]) + (c[7] - c[6]));
        const glm::dvec3 ej = 0.25 * ((c[2] - c[0]) + (c[3] - c[1]) + (c[6] - c[4]) + (c[7] - c[5]));
        const glm::dvec3 ek = 0.25 * ((c[4] - c[0]) + (c[5] - c[1]) + (c[6] - c[2]) + (c[7] - c[3]));
        const double eighth = std::abs(glm::dot(ei, glm::cross(ej, ek))) / 8.0;
        for (int n = 0; n < 8; ++n) {
          acc[static_cast<std::size_t>(d.index(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1)))] += eighth;
        }
      }
  std::vector<float> out(acc.size());
  const auto& iblank = zone.iblank();
  for (std::size_t n = 0; n < acc.size(); ++n) {
    out[n] = iblank && (*iblank)[n] == 0 ? 0.0f : static_cast<float>(acc[n]);
  }
  return out;
}

CellQuality measureCells(const Zone& zone) {
  const Dims& d = zone.dims();
  CellQuality q;
  q.cells = d.cells();
  // Pass 1: the sign of every corner of every cell (8 per cell), and the edge-length ratio.
  std::vector<std::array<Corner, 8>> corners(static_cast<size_t>(q.cells));
  std::vector<double> aspect(static_cast<size_t>(q.cells), 0.0);
  std::int64_t positive = 0, negative = 0;
  size_t cell = 0;
  for (std::int64_t k = 0; k + 1 < d.nk; ++k)
    for (std::int64_t j = 0; j + 1 < d.nj; ++j)
      for (std::int64_t i = 0; i + 1 < d.ni; ++i, ++cell) {
        const std::array<std::int8_t, 8> signs = cornerSigns(zone, i, j, k);
        for (int c = 0; c < 8; ++c) {
          const auto sc = static_cast<Corner>(signs[static_cast<size_t>(c)]);
          corners[cell][static_cast<size_t>(c)] = sc;
          positive += sc == Corner::Positive;
          negative += sc == Corner::Negative;
        }
        // The cell's 12 edges: 4 along each axis.
        double shortest = std::numeric_limits<double>::infinity(), longest = 0.0;
        for (int e = 0; e < 4; ++e) {
          const int u = e & 1, v = (e >> 1) & 1;
          const double lengths[3] = {glm::length(zone.node(i + 1, j + u, k + v) - zone.node(i, j + u, k + v)),
                                     glm::length(zone.node(i + u, j + 1, k + v) - zone.node(i + u, j, k + v)),
                                     glm::length(zone.node(i + u, j + v, k + 1) - zone.node(i + u, j + v, k))};
          for (double l : lengths) {
            shortest = std::min(shortest, l);
            longest = std::max(longest, l);
          }
        }
        aspect[cell] = shortest > 0.0 ? longest / shortest : std::numeric_limits<double>::infinity();
      }
  q.leftHanded = negative > positive;
  const Corner wrong = q.leftHanded ? Corner::Positive : Corner::Negative;
  q.minAspect = std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < corners.size(); ++c) {
    const auto& cs = corners[c];
    if (std::find(cs.begin(), cs.end(), wrong) != cs.end()) {
      ++q.inverted;
    } else if (std::find(cs.begin(), cs.end(), Corner::Zero) != cs.end()) {
      ++q.degenerate;
    } else {
      q.minAspect = std::min(q.minAspect, aspect[c]);
      q.maxAspect = std::max(q.maxAspect, aspect[c]);
    }
  }
  if (q.inverted + q.degenerate == q.cells) q.minAspect = 0.0;
  return q;
}

}  // namespace warpvis::grid
