#include <warpvis/core/Parallel.h>
#include <warpvis/render/Resampler.h>

#include <algorithm>
#include <cmath>

namespace warpvis::render {

namespace {

// Trilinear interpolation of the warp's (s,t,r) and stencil at p, as a filtered fetch of the
// unquantised texture (clamp to edge). False when the stencil is 0 or (s,t,r) out of range.
bool warpAt(const warp::Warp& w, const grid::Dims& dims, const glm::dvec3& p, glm::dvec3& str) {
  const glm::dvec3 u = (p - w.box.lo) / w.voxelSize();
  const int n[3] = {w.res.nx, w.res.ny, w.res.nz};
  int i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(u[a], 0.0, double(n[a] - 1));
    i0[a] = std::min(static_cast<int>(c), n[a] - 2);
    f[a] = c - i0[a];
  }
  glm::dvec3 s(0.0);
  double stencil = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const double weight = (dx ? f[0] : 1.0 - f[0]) * (dy ? f[1] : 1.0 - f[1]) * (dz ? f[2] : 1.0 - f[2]);
    const std::size_t v = w.index(i0[0] + dx, i0[1] + dy, i0[2] + dz);
    s += weight * glm::dvec3(w.str[v]);
    if (w.cls[v] == warp::VoxelClass::Interior) stencil += weight;
  }
  if (stencil <= 0.0) return false;
  const glm::dvec3 hi(double(dims.ni - 1), double(dims.nj - 1), double(dims.nk - 1));
  if (s.x < 0.0 || s.y < 0.0 || s.z < 0.0 || s.x > hi.x || s.y > hi.y || s.z > hi.z) return false;
  str = s;
  return true;
}

}  // namespace

Result<ResampledLattice> ResampledLattice::build(const grid::Zone& zone, const warp::Warp& warp, int longestSide,
                                                 int threads) {
  if (longestSide < 2 || longestSide > 1024) {  // 1024³ points: 12 GiB of grid coordinates at most
    return makeError(ErrorCode::InvalidArgument,
                     "resampled resolution " + std::to_string(longestSide) + " is outside 2..1024");
  }
  ResampledLattice l;
  l.mDims = zone.dims();
  l.mBox = warp.box;
  const glm::dvec3 size = warp.box.size();
  const double longest = std::max({size.x, size.y, size.z});
  auto axis = [&](double s) { return std::max(2, static_cast<int>(std::lround(longestSide * s / longest))); };
  l.mRes = warp::Resolution{axis(size.x), axis(size.y), axis(size.z)};
  const std::int64_t count = l.mRes.voxels();
  l.mStr.assign(static_cast<std::size_t>(count), glm::vec3(-1.0f));
  const glm::dvec3 spacing = size / glm::dvec3(l.mRes.nx - 1, l.mRes.ny - 1, l.mRes.nz - 1);
  std::vector<std::int64_t> inside(static_cast<std::size_t>(l.mRes.nz), 0);
  parallelFor(l.mRes.nz, threads, [&](std::int64_t z) {
    for (int y = 0; y < l.mRes.ny; ++y)
      for (int x = 0; x < l.mRes.nx; ++x) {
        const glm::dvec3 p = warp.box.lo + glm::dvec3(x, y, double(z)) * spacing;
        glm::dvec3 str;
        if (!warpAt(warp, l.mDims, p, str)) continue;
        l.mStr[static_cast<std::size_t>(x + l.mRes.nx * (y + l.mRes.ny * z))] = glm::vec3(str);
        ++inside[static_cast<std::size_t>(z)];
      }
  });
  for (std::int64_t c : inside) l.mInside += c;
  return l;
}

Result<std::vector<float>> ResampledLattice::resample(std::span<const float> scalars, int threads) const {
  if (static_cast<std::int64_t>(scalars.size()) != mDims.nodes()) {
    return makeError(ErrorCode::InvalidArgument, "resample: " + std::to_string(scalars.size()) +
                                                     " scalars for a zone of " + std::to_string(mDims.nodes()) +
                                                     " nodes");
  }
  const int nx = mRes.nx, ny = mRes.ny, nz = mRes.nz;
  std::vector<float> rg(2 * mStr.size(), 0.0f);
  parallelFor(nz, threads, [&](std::int64_t z) {
    for (std::size_t v = static_cast<std::size_t>(z) * nx * ny; v < static_cast<std::size_t>(z + 1) * nx * ny; ++v) {
      if (mStr[v].x < 0.0f) continue;
      rg[2 * v] = static_cast<float>(grid::interpolateScalar(mDims, scalars.data(), glm::dvec3(mStr[v])));
      rg[2 * v + 1] = 1.0f;
    }
  });
  // Padding: outside points next to inside ones take their inside neighbours' mean (reads only
  // inside points, so the pass is order-independent).
  parallelFor(nz, threads, [&](std::int64_t zz) {
    const int z = static_cast<int>(zz);
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const std::size_t v =
            static_cast<std::size_t>(x) +
            static_cast<std::size_t>(nx) *
                (static_cast<std::size_t>(y) + static_cast<std::size_t>(ny) * static_cast<std::size_t>(z));
        if (mStr[v].x >= 0.0f) continue;
        double sum = 0.0;
        int n = 0;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int a = x + dx, b = y + dy, c = z + dz;
              if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz) continue;
              const std::size_t u =
                  static_cast<std::size_t>(a) +
                  static_cast<std::size_t>(nx) *
                      (static_cast<std::size_t>(b) + static_cast<std::size_t>(ny) * static_cast<std::size_t>(c));
              if (mStr[u].x < 0.0f) continue;
              sum += static_cast<double>(rg[2 * u]);
              ++n;
            }
        if (n > 0) rg[2 * v] = static_cast<float>(sum / n);
      }
  });
  return rg;
}

}  // namespace warpvis::render
