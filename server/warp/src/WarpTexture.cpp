#include <warpvis/warp/WarpTexture.h>

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace warpvis::warp {

const char* toString(Storage s) {
  return s == Storage::Float32 ? "rgba32f" : "rgba16";
}

glm::dvec3 WarpTexture::decode(std::size_t v) const {
  if (storage == Storage::Float32) {
    return glm::dvec3(rgba32f[4 * v], rgba32f[4 * v + 1], rgba32f[4 * v + 2]);
  }
  // GL's unorm16 → float conversion is c / 65535; the shader then applies scale and bias in float.
  glm::vec3 t(static_cast<float>(rgba16[4 * v]) / 65535.0f, static_cast<float>(rgba16[4 * v + 1]) / 65535.0f,
              static_cast<float>(rgba16[4 * v + 2]) / 65535.0f);
  return glm::dvec3(bias + scale * t);
}

double WarpTexture::stencil(std::size_t v) const {
  return storage == Storage::Float32 ? static_cast<double>(rgba32f[4 * v + 3]) : rgba16[4 * v + 3] / 65535.0;
}

WarpTexture pack(const Warp& warp, Storage storage) {
  WarpTexture t;
  t.storage = storage;
  t.res = warp.res;
  const std::size_t n = warp.str.size();
  if (storage == Storage::Float32) {
    t.rgba32f.resize(4 * n);
    for (std::size_t v = 0; v < n; ++v) {
      t.rgba32f[4 * v] = warp.str[v].x;
      t.rgba32f[4 * v + 1] = warp.str[v].y;
      t.rgba32f[4 * v + 2] = warp.str[v].z;
      t.rgba32f[4 * v + 3] = warp.cls[v] == VoxelClass::Interior ? 1.0f : 0.0f;
    }
    return t;
  }
  // The range of the stored values. Interior voxels hold grid coordinates inside the grid;
  // boundary voxels hold values extrapolated to put the grid's boundary where the line to their
  // interior neighbour crosses it, and next to stretched cells those reach far outside (s = -1000
  // beside a boundary-layer wall), which would widen the 16-bit step for every voxel. So
  // boundary values are clamped to the interior range widened by kBoundaryMargin of it (at least
  // kMinMarginCells): still on the same side of the range test, so inside stays inside and
  // outside stays outside, the crossing moving outward by at most a/(a + margin) of a voxel for an
  // interior neighbour a cells from the boundary, where the unclamped crossing sat a/(a + |b|) out.
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
  for (std::size_t v = 0; v < n; ++v) {
    if (warp.cls[v] != VoxelClass::Interior) continue;
    lo = glm::min(lo, warp.str[v]);
    hi = glm::max(hi, warp.str[v]);
  }
  if (lo.x > hi.x) lo = hi = glm::vec3(0.0f);  // no interior voxel
  const glm::vec3 margin = glm::max((hi - lo) * kBoundaryMargin, glm::vec3(kMinMarginCells));
  t.clampLo = lo - margin;
  t.clampHi = hi + margin;
  glm::vec3 storedLo(std::numeric_limits<float>::max()), storedHi(std::numeric_limits<float>::lowest());
  for (std::size_t v = 0; v < n; ++v) {
    if (warp.cls[v] == VoxelClass::Exterior) continue;
    const glm::vec3 c = glm::clamp(warp.str[v], t.clampLo, t.clampHi);
    storedLo = glm::min(storedLo, c);
    storedHi = glm::max(storedHi, c);
  }
  if (storedLo.x > storedHi.x) storedLo = storedHi = glm::vec3(0.0f);
  t.bias = storedLo;
  t.scale = glm::max(storedHi - storedLo, glm::vec3(1e-30f));
  t.rgba16.resize(4 * n);
  for (std::size_t v = 0; v < n; ++v) {
    // Exterior voxels take the code of their nearest representable value, 0: harmless, since
    // the stencil (0 there) cuts their neighbourhoods.
    const glm::vec3 u = warp.cls[v] == VoxelClass::Exterior
                            ? glm::vec3(0.0f)
                            : (glm::clamp(warp.str[v], t.clampLo, t.clampHi) - t.bias) / t.scale;
    for (int a = 0; a < 3; ++a) {
      const float c = std::clamp(u[a], 0.0f, 1.0f) * 65535.0f;
      t.rgba16[4 * v + size_t(a)] = static_cast<std::uint16_t>(std::lround(c));
    }
    t.rgba16[4 * v + 3] = warp.cls[v] == VoxelClass::Interior ? 65535 : 0;
  }
  return t;
}

}  // namespace warpvis::warp
