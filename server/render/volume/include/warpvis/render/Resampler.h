#pragma once
// The paper's alternative to the warp texture, for comparison: the scalar field resampled onto
// a regular grid over the zone's box, then ray cast directly. The lattice points' grid
// coordinates come from the warp (trilinear interpolation of the exact, unquantised warp, the
// stencil and the range test, as a warp fetch would) once per zone and resolution; per time step
// only the scalar is interpolated at them. Points outside the grid get mask 0 and the mean value
// of their inside neighbours, so interpolation up to the mask's half level (the boundary the
// shader uses) does not pull in arbitrary values (the padding of the paper's reference [6]).

#include <warpvis/warp/Warp.h>

#include <span>
#include <vector>

namespace warpvis::render {

class ResampledLattice {
 public:
  // `longestSide` lattice points along the box's longest side, the others in proportion (≥ 2).
  static Result<ResampledLattice> build(const grid::Zone& zone, const warp::Warp& warp, int longestSide,
                                        int threads = 0);

  const warp::Resolution& resolution() const { return mRes; }
  const grid::Aabb& box() const { return mBox; }
  std::int64_t insidePoints() const { return mInside; }

  // (value, mask) per lattice point, x fastest: what the RG32F texture holds.
  Result<std::vector<float>> resample(std::span<const float> scalars, int threads = 0) const;

 private:
  grid::Dims mDims;
  grid::Aabb mBox;
  warp::Resolution mRes;
  std::vector<glm::vec3> mStr;  // grid coordinates per lattice point; x < 0 marks outside
  std::int64_t mInside = 0;
};

}  // namespace warpvis::render
