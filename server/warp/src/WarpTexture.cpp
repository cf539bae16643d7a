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
  // The range of every value a fetch can interpolate between: interior and boundary voxels.
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
  for (std::size_t v = 0; v < n; ++v) {
    if (warp.cls[v] == VoxelClass::Exterior) continue;
    lo = glm::min(lo, warp.str[v]);
    hi = glm::max(hi, warp.str[v]);
  }
  if (lo.x > hi.x) lo = hi = glm::vec3(0.0f);
  t.bias = lo;
  t.scale = glm::max(hi - lo, glm::vec3(1e-30f));
  t.rgba16.resize(4 * n);
  for (std::size_t v = 0; v < n; ++v) {
    // Exterior voxels take the code of their nearest representable value, 0: harmless, since
    // the stencil (0 there) cuts their neighbourhoods.
    const glm::vec3 u = warp.cls[v] == VoxelClass::Exterior ? glm::vec3(0.0f) : (warp.str[v] - t.bias) / t.scale;
    for (int a = 0; a < 3; ++a) {
      const float c = std::clamp(u[a], 0.0f, 1.0f) * 65535.0f;
      t.rgba16[4 * v + size_t(a)] = static_cast<std::uint16_t>(std::lround(c));
    }
    t.rgba16[4 * v + 3] = warp.cls[v] == VoxelClass::Interior ? 65535 : 0;
  }
  return t;
}

}  // namespace warpvis::warp
