#include <warpvis/core/Parallel.h>
#include <warpvis/warp/CellInverse.h>
#include <warpvis/warp/WarpError.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace warpvis::warp {
namespace {

constexpr std::int64_t kChunk = 1 << 16;  // samples per task: the unit of reproducibility

struct Sample {
  float error;    // absolute distance
  bool interior;  // all 8 voxels of its neighbourhood interior
  std::uint32_t voxel;
};

ErrorStats summarise(std::vector<double>& errors, double diagonal) {
  ErrorStats s;
  s.samples = static_cast<std::int64_t>(errors.size());
  if (errors.empty()) return s;
  double sum = 0, sum2 = 0;
  for (double e : errors) {
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(errors.size());
  const double toPercent = 100.0 / diagonal;
  s.mean = sum / n * toPercent;
  s.stddev = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n))) * toPercent;
  const auto p99 = static_cast<std::size_t>(std::min(n - 1.0, std::floor(0.99 * n)));
  std::nth_element(errors.begin(), errors.begin() + static_cast<long>(p99), errors.end());
  s.p99 = errors[p99] * toPercent;
  s.max = *std::max_element(errors.begin(), errors.end()) * toPercent;
  return s;
}

}  // namespace

glm::dvec3 sampleWarp(const Warp& warp, const WarpTexture& texture, const glm::dvec3& p) {
  const glm::dvec3 t = (p - warp.box.lo) / warp.voxelSize();
  const int n[3] = {warp.res.nx, warp.res.ny, warp.res.nz};
  int base[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(t[a], 0.0, static_cast<double>(n[a] - 1));
    base[a] = std::min(static_cast<int>(c), n[a] - 2);
    f[a] = c - base[a];
  }
  glm::dvec3 out(0.0);
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const double w = (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]);
    out += w * texture.decode(warp.index(base[0] + dx, base[1] + dy, base[2] + dz));
  }
  return out;
}

WarpError measureError(const grid::Zone& zone, const Warp& warp, const WarpTexture& texture,
                       const ErrorParams& params) {
  WarpError out;
  out.diagonal = warp.box.diagonal();
  const glm::dvec3 h = warp.voxelSize();
  out.voxelWidth = (h.x + h.y + h.z) / 3.0;
  const std::int64_t chunks = (params.samples + kChunk - 1) / kChunk;
  std::vector<std::vector<Sample>> perChunk(static_cast<std::size_t>(chunks));
  std::vector<std::int64_t> outside(static_cast<std::size_t>(chunks), 0);
  const grid::Dims d = zone.dims();

  // Error of one point p known to lie at `loc` in the grid.
  auto errorAt = [&](const glm::dvec3& p) {
    const glm::dvec3 q = sampleWarp(warp, texture, p);
    return glm::length(zone.map(q) - p);
  };
  auto neighbourhood = [&](const glm::dvec3& p, bool& allInterior, std::int32_t& startCell, std::uint32_t& nearest) {
    const glm::dvec3 t = (p - warp.box.lo) / h;
    const int n[3] = {warp.res.nx, warp.res.ny, warp.res.nz};
    int base[3];
    for (int a = 0; a < 3; ++a) base[a] = std::clamp(static_cast<int>(std::floor(t[a])), 0, n[a] - 2);
    allInterior = true;
    startCell = -1;
    for (int c = 0; c < 8; ++c) {
      const std::size_t v = warp.index(base[0] + (c & 1), base[1] + ((c >> 1) & 1), base[2] + ((c >> 2) & 1));
      if (warp.cls[v] != VoxelClass::Interior) {
        allInterior = false;
      } else if (startCell < 0) {
        startCell = warp.cell[v];
      }
    }
    int near[3];
    for (int a = 0; a < 3; ++a) near[a] = std::clamp(static_cast<int>(std::lround(t[a])), 0, n[a] - 1);
    nearest = static_cast<std::uint32_t>(warp.index(near[0], near[1], near[2]));
  };

  parallelFor(chunks, params.threads, [&](std::int64_t chunk) {
    std::mt19937_64 rng(params.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(chunk));
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const std::int64_t count = std::min(kChunk, params.samples - chunk * kChunk);
    auto& samples = perChunk[static_cast<std::size_t>(chunk)];
    for (std::int64_t s = 0; s < count; ++s) {
      const glm::dvec3 p = warp.box.lo + glm::dvec3(u01(rng), u01(rng), u01(rng)) * warp.box.size();
      bool allInterior;
      std::int32_t startCell;
      std::uint32_t nearest;
      neighbourhood(p, allInterior, startCell, nearest);
      if (startCell < 0) {
        ++outside[static_cast<std::size_t>(chunk)];  // no interior voxel near: not rendered as inside
        continue;
      }
      const std::int64_t ci = d.ni - 1, cj = d.nj - 1;
      const Location loc = locate(zone, p, startCell % ci, (startCell / ci) % cj, startCell / (ci * cj));
      if (!loc.inside) {
        ++outside[static_cast<std::size_t>(chunk)];
        continue;
      }
      samples.push_back({static_cast<float>(errorAt(p)), allInterior, nearest});
    }
  });

  std::vector<double> interior, boundary, all;
  out.localMax.assign(warp.str.size(), 0.0f);
  auto add = [&](double e, bool isInterior, std::uint32_t voxel) {
    (isInterior ? interior : boundary).push_back(e);
    all.push_back(e);
    out.localMax[voxel] = std::max(out.localMax[voxel], static_cast<float>(e));
  };
  for (std::size_t c = 0; c < perChunk.size(); ++c) {
    out.outsideSamples += outside[c];
    for (const Sample& s : perChunk[c]) add(s.error, s.interior, s.voxel);
  }
  // Every interior voxel centre too (there the error is the storage's rounding alone).
  for (int z = 0; z < warp.res.nz; ++z)
    for (int y = 0; y < warp.res.ny; ++y)
      for (int x = 0; x < warp.res.nx; ++x) {
        const std::size_t v = warp.index(x, y, z);
        if (warp.cls[v] != VoxelClass::Interior) continue;
        const glm::dvec3 p = warp.centre(x, y, z);
        bool allInterior;
        std::int32_t startCell;
        std::uint32_t nearest;
        neighbourhood(p, allInterior, startCell, nearest);
        add(errorAt(p), allInterior, static_cast<std::uint32_t>(v));
      }
  out.interior = summarise(interior, out.diagonal);
  out.boundary = summarise(boundary, out.diagonal);
  out.all = summarise(all, out.diagonal);
  return out;
}

}  // namespace warpvis::warp
