#pragma once
// Structured curvilinear grids: zones of ni×nj×nk nodes with double-precision coordinates,
// and the trilinear forward map X(s,t,r) from grid coordinates to physical space.
//
// Grid coordinates are in node-index units: s ∈ [0, ni-1], t ∈ [0, nj-1], r ∈ [0, nk-1]; node
// (i,j,k) sits at (s,t,r) = (i,j,k). Arrays are stored with i fastest (Fortran/PLOT3D order).

#include <warpvis/core/Result.h>

#include <glm/vec3.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace warpvis::grid {

struct Dims {
  std::int64_t ni = 0, nj = 0, nk = 0;

  std::int64_t nodes() const { return ni * nj * nk; }
  std::int64_t cells() const { return (ni - 1) * (nj - 1) * (nk - 1); }
  std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const { return i + ni * (j + nj * k); }
  bool operator==(const Dims&) const = default;
  std::string toString() const;  // "NIxNJxNK"
};

// Checks that a zone of these dims is 3D (every dim ≥ 2), that the node count does not overflow,
// and that `bytesPerNode` × nodes stays under `maxBytes`. `what` names the zone or file in errors.
Result<void> validateDims(const Dims& dims, std::int64_t bytesPerNode, std::int64_t maxBytes, const std::string& what);

struct Aabb {
  glm::dvec3 lo{0.0}, hi{0.0};

  glm::dvec3 size() const { return hi - lo; }
  double diagonal() const;
  // The box that holds nothing: extend() it by boxes to get their union.
  static Aabb none();
  bool holdsNothing() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
  void extend(const Aabb& other);
};

// One block of a structured grid. Immutable once built.
class Zone {
 public:
  // Fails if dims are invalid, the coordinate count does not match, or a coordinate is not finite.
  static Result<Zone> create(std::string name, Dims dims, std::vector<glm::dvec3> coords,
                             std::optional<std::vector<std::int32_t>> iblank = std::nullopt);

  const std::string& name() const { return mName; }
  const Dims& dims() const { return mDims; }
  const Aabb& bounds() const { return mBounds; }
  const std::vector<glm::dvec3>& coords() const { return mCoords; }
  const std::optional<std::vector<std::int32_t>>& iblank() const { return mIblank; }

  const glm::dvec3& node(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return mCoords[static_cast<size_t>(mDims.index(i, j, k))];
  }

  // X(s,t,r): trilinear interpolation of the node coordinates of the cell that holds (s,t,r).
  // Coordinates outside the grid are clamped to it.
  glm::dvec3 map(const glm::dvec3& str) const;

 private:
  Zone() = default;
  std::string mName;
  Dims mDims;
  std::vector<glm::dvec3> mCoords;
  std::optional<std::vector<std::int32_t>> mIblank;
  Aabb mBounds;
};

// Trilinear interpolation of a node-centred scalar array (i fastest) at grid coordinates `str`,
// clamped to the grid. Shared by every scalar evaluation so they agree bit for bit.
double interpolateScalar(const Dims& dims, const float* values, const glm::dvec3& str);

}  // namespace warpvis::grid
