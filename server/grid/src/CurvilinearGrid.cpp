#include <warpvis/grid/CurvilinearGrid.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace warpvis::grid {
namespace {

// Cell index and local coordinate along one axis, clamped so that the last node belongs to the
// last cell (the deterministic choice for points on shared faces).
inline void locateAxis(double x, std::int64_t n, std::int64_t& cell, double& frac) {
  const double clamped = std::clamp(x, 0.0, static_cast<double>(n - 1));
  cell = std::min(static_cast<std::int64_t>(clamped), n - 2);
  frac = clamped - static_cast<double>(cell);
}

}  // namespace

std::string Dims::toString() const {
  return std::to_string(ni) + "x" + std::to_string(nj) + "x" + std::to_string(nk);
}

Result<void> validateDims(const Dims& d, std::int64_t bytesPerNode, std::int64_t maxBytes, const std::string& what) {
  if (d.ni < 2 || d.nj < 2 || d.nk < 2) {
    return makeError(ErrorCode::BadData, what + ": dimensions " + d.toString() +
                                             " are not a 3D grid (each of ni, nj, nk must be at least 2)");
  }
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  if (d.ni > kMax / d.nj || d.ni * d.nj > kMax / d.nk || d.nodes() > kMax / std::max<std::int64_t>(bytesPerNode, 1)) {
    return makeError(ErrorCode::LimitExceeded, what + ": dimensions " + d.toString() + " overflow a 64-bit size");
  }
  if (d.nodes() * bytesPerNode > maxBytes) {
    return makeError(ErrorCode::LimitExceeded, what + ": dimensions " + d.toString() + " need " +
                                                   std::to_string(d.nodes() * bytesPerNode) +
                                                   " bytes, over the memory limit of " + std::to_string(maxBytes));
  }
  return {};
}

double Aabb::diagonal() const {
  return glm::length(hi - lo);
}

Aabb Aabb::none() {
  return {glm::dvec3(std::numeric_limits<double>::max()), glm::dvec3(std::numeric_limits<double>::lowest())};
}

void Aabb::extend(const Aabb& other) {
  lo = glm::min(lo, other.lo);
  hi = glm::max(hi, other.hi);
}

Result<Zone> Zone::create(std::string name, Dims dims, std::vector<glm::dvec3> coords,
                          std::optional<std::vector<std::int32_t>> iblank) {
  if (auto ok = validateDims(dims, sizeof(glm::dvec3), std::numeric_limits<std::int64_t>::max(), "zone '" + name + "'");
      !ok) {
    return ok.error();
  }
  if (static_cast<std::int64_t>(coords.size()) != dims.nodes()) {
    return makeError(ErrorCode::BadData, "zone '" + name + "': " + std::to_string(coords.size()) +
                                             " coordinates given for " + dims.toString() + " = " +
                                             std::to_string(dims.nodes()) + " nodes");
  }
  if (iblank && static_cast<std::int64_t>(iblank->size()) != dims.nodes()) {
    return makeError(ErrorCode::BadData, "zone '" + name + "': iblank has " + std::to_string(iblank->size()) +
                                             " entries for " + std::to_string(dims.nodes()) + " nodes");
  }
  Aabb box{glm::dvec3(std::numeric_limits<double>::infinity()), glm::dvec3(-std::numeric_limits<double>::infinity())};
  for (size_t n = 0; n < coords.size(); ++n) {
    const glm::dvec3& p = coords[n];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      return makeError(ErrorCode::BadData,
                       "zone '" + name + "': node " + std::to_string(n) + " has a non-finite coordinate (NaN or Inf)");
    }
    box.lo = glm::min(box.lo, p);
    box.hi = glm::max(box.hi, p);
  }
  Zone z;
  z.mName = std::move(name);
  z.mDims = dims;
  z.mCoords = std::move(coords);
  z.mIblank = std::move(iblank);
  z.mBounds = box;
  return z;
}

glm::dvec3 Zone::map(const glm::dvec3& str) const {
  std::int64_t i = 0, j = 0, k = 0;
  double u = 0, v = 0, w = 0;
  locateAxis(str.x, mDims.ni, i, u);
  locateAxis(str.y, mDims.nj, j, v);
  locateAxis(str.z, mDims.nk, k, w);
  const glm::dvec3 c00 = glm::mix(node(i, j, k), node(i + 1, j, k), u);
  const glm::dvec3 c10 = glm::mix(node(i, j + 1, k), node(i + 1, j + 1, k), u);
  const glm::dvec3 c01 = glm::mix(node(i, j, k + 1), node(i + 1, j, k + 1), u);
  const glm::dvec3 c11 = glm::mix(node(i, j + 1, k + 1), node(i + 1, j + 1, k + 1), u);
  return glm::mix(glm::mix(c00, c10, v), glm::mix(c01, c11, v), w);
}

double interpolateScalar(const Dims& d, const float* values, const glm::dvec3& str) {
  std::int64_t i = 0, j = 0, k = 0;
  double u = 0, v = 0, w = 0;
  locateAxis(str.x, d.ni, i, u);
  locateAxis(str.y, d.nj, j, v);
  locateAxis(str.z, d.nk, k, w);
  auto at = [&](std::int64_t a, std::int64_t b, std::int64_t c) {
    return static_cast<double>(values[static_cast<size_t>(d.index(a, b, c))]);
  };
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const double c00 = lerp(at(i, j, k), at(i + 1, j, k), u);
  const double c10 = lerp(at(i, j + 1, k), at(i + 1, j + 1, k), u);
  const double c01 = lerp(at(i, j, k + 1), at(i + 1, j, k + 1), u);
  const double c11 = lerp(at(i, j + 1, k + 1), at(i + 1, j + 1, k + 1), u);
  return lerp(lerp(c00, c10, v), lerp(c01, c11, v), w);
}

}  // namespace warpvis::grid
