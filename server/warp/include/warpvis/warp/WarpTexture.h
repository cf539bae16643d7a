#pragma once
// The warp as the GPU stores it: RGBA16 unorm ((s,t,r) scaled and biased into [0,1] over the
// interior voxels' range widened by a margin, extrapolated boundary values clamped to it; stencil
// in A) or RGBA32F (every value as built).
// decode() gives back exactly what a texture fetch at a voxel centre returns, so the error is
// measured on the quantised values.

#include <warpvis/warp/Storage.h>
#include <warpvis/warp/Warp.h>

#include <cstdint>
#include <vector>

namespace warpvis::warp {

struct WarpTexture {
  Storage storage = Storage::Unorm16;
  Resolution res;
  glm::vec3 scale{1.0f}, bias{0.0f};       // str = bias + scale · texel (texel in [0,1] for Unorm16)
  glm::vec3 clampLo{0.0f}, clampHi{0.0f};  // Unorm16: boundary values were clamped to this range
  std::vector<std::uint16_t> rgba16;       // Unorm16: 4 per voxel
  std::vector<float> rgba32f;              // Float32: 4 per voxel (scale 1, bias 0)

  glm::dvec3 decode(std::size_t voxel) const;
  double stencil(std::size_t voxel) const;
  std::size_t bytes() const { return rgba16.size() * 2 + rgba32f.size() * 4; }
};

// Unorm16's margin around the interior range, as a fraction of it and at least this many cells.
inline constexpr float kBoundaryMargin = 0.25f;
inline constexpr float kMinMarginCells = 2.0f;

WarpTexture pack(const Warp& warp, Storage storage);

}  // namespace warpvis::warp
