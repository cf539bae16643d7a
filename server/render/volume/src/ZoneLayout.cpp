#include <warpvis/render/ZoneLayout.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace warpvis::render {

Result<AtlasPlan> packAtlas(const std::vector<glm::ivec3>& boxes, int maxSide) {
  AtlasPlan plan;
  plan.offsets.assign(boxes.size(), glm::ivec3(0));
  if (boxes.empty()) return plan;
  double volume = 0.0;
  glm::ivec3 largest(1);
  for (const glm::ivec3& b : boxes) {
    if (b.x < 1 || b.y < 1 || b.z < 1 || b.x > maxSide || b.y > maxSide || b.z > maxSide) {
      return makeError(ErrorCode::LimitExceeded, "atlas: a box of " + std::to_string(b.x) + "x" + std::to_string(b.y) +
                                                     "x" + std::to_string(b.z) + " texels does not fit a side of " +
                                                     std::to_string(maxSide));
    }
    volume += double(b.x) * double(b.y) * double(b.z);
    largest = glm::max(largest, b);
  }
  // Rows no wider than `width`, layers no taller than `height`: near a cube, never under the
  // largest box.
  const int side = static_cast<int>(std::ceil(std::cbrt(volume) * 1.25));
  const int width = std::clamp(side, largest.x, maxSide);
  const int height = std::clamp(side, largest.y, maxSide);
  // Tallest (in z, then y) first, so shelves waste little.
  std::vector<std::size_t> order(boxes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return boxes[a].z != boxes[b].z ? boxes[a].z > boxes[b].z : boxes[a].y > boxes[b].y;
  });
  int x = 0, y = 0, z = 0, rowHeight = 0, layerDepth = 0;
  for (std::size_t n : order) {
    const glm::ivec3 b = boxes[n];
    if (x + b.x > width) {  // next row
      x = 0;
      y += rowHeight;
      rowHeight = 0;
    }
    if (y + b.y > height) {  // next layer
      x = 0;
      y = 0;
      z += layerDepth;
      rowHeight = 0;
      layerDepth = 0;
    }
    plan.offsets[n] = {x, y, z};
    x += b.x;
    rowHeight = std::max(rowHeight, b.y);
    layerDepth = std::max(layerDepth, b.z);
    plan.size = glm::max(plan.size, plan.offsets[n] + b);
  }
  if (plan.size.z > maxSide) {
    return makeError(ErrorCode::LimitExceeded, "atlas: " + std::to_string(boxes.size()) + " boxes need " +
                                                   std::to_string(plan.size.z) + " texel layers, over the side limit " +
                                                   std::to_string(maxSide) +
                                                   " (lower the warp budget or show fewer zones)");
  }
  return plan;
}

ZoneLookup buildZoneLookup(const glm::dvec3& size, const std::vector<ZoneRegion>& regions, std::int64_t cellBudget) {
  ZoneLookup out;
  const glm::dvec3 s = glm::max(size, glm::dvec3(1e-300));
  const double scale = std::cbrt(static_cast<double>(std::max<std::int64_t>(cellBudget, 1)) / (s.x * s.y * s.z));
  for (int a = 0; a < 3; ++a) {
    out.cells[a] = static_cast<int>(std::clamp<double>(std::round(s[a] * scale), 1.0, 256.0));
    out.cellsPerUnit[a] = double(out.cells[a]) / s[a];
  }
  const std::size_t total = static_cast<std::size_t>(out.cells.x) * static_cast<std::size_t>(out.cells.y) *
                            static_cast<std::size_t>(out.cells.z);
  std::vector<std::vector<std::uint32_t>> lists(total);
  const double pad = 1e-6 * glm::length(s);
  auto cellOf = [&](double v, int a) {
    return static_cast<int>(std::clamp(std::floor(v * out.cellsPerUnit[a]), 0.0, double(out.cells[a] - 1)));
  };
  for (const ZoneRegion& r : regions) {
    for (std::size_t b = 0; b + 1 < r.loHi.size(); b += 2) {
      glm::ivec3 lo, hi;
      for (int a = 0; a < 3; ++a) {
        lo[a] = cellOf(double(r.loHi[b][a]) - pad, a);
        hi[a] = cellOf(double(r.loHi[b + 1][a]) + pad, a);
      }
      for (int z = lo.z; z <= hi.z; ++z)
        for (int y = lo.y; y <= hi.y; ++y)
          for (int x = lo.x; x <= hi.x; ++x) {
            auto& list =
                lists[static_cast<std::size_t>(x) +
                      static_cast<std::size_t>(out.cells.x) *
                          (static_cast<std::size_t>(y) + static_cast<std::size_t>(out.cells.y) * std::size_t(z))];
            if (list.empty() || list.back() != r.zone) list.push_back(r.zone);
          }
    }
  }
  out.ranges.resize(total);
  for (std::size_t c = 0; c < total; ++c) {
    auto& list = lists[c];
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    out.ranges[c] = {static_cast<std::uint32_t>(out.zones.size()), static_cast<std::uint32_t>(list.size())};
    out.zones.insert(out.zones.end(), list.begin(), list.end());
    out.maxPerCell = std::max(out.maxPerCell, list.size());
  }
  return out;
}

namespace {

bool deepInterior(const warp::Warp& w, int x, int y, int z) {
  if (x < 1 || y < 1 || z < 1 || x + 1 >= w.res.nx || y + 1 >= w.res.ny || z + 1 >= w.res.nz) return false;
  const int n[7][3] = {{x, y, z},     {x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z},
                       {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
  for (const auto& q : n)
    if (w.cls[w.index(q[0], q[1], q[2])] != warp::VoxelClass::Interior) return false;
  return true;
}

}  // namespace

bool zonesOverlap(const std::vector<const warp::Warp*>& warps) {
  for (std::size_t a = 0; a < warps.size(); ++a)
    for (std::size_t b = 0; b < warps.size(); ++b) {
      if (a == b) continue;
      const warp::Warp& A = *warps[a];
      const warp::Warp& B = *warps[b];
      const glm::dvec3 lo = glm::max(A.box.lo, B.box.lo), hi = glm::min(A.box.hi, B.box.hi);
      if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) continue;
      const glm::dvec3 va = A.voxelSize(), vb = B.voxelSize();
      int x0[3], x1[3];
      for (int ax = 0; ax < 3; ++ax) {
        const int n = ax == 0 ? A.res.nx : (ax == 1 ? A.res.ny : A.res.nz);
        x0[ax] = std::clamp(static_cast<int>(std::ceil((lo[ax] - A.box.lo[ax]) / va[ax])), 0, n - 1);
        x1[ax] = std::clamp(static_cast<int>(std::floor((hi[ax] - A.box.lo[ax]) / va[ax])), 0, n - 1);
      }
      for (int z = x0[2]; z <= x1[2]; ++z)
        for (int y = x0[1]; y <= x1[1]; ++y)
          for (int x = x0[0]; x <= x1[0]; ++x) {
            if (!deepInterior(A, x, y, z)) continue;
            const glm::dvec3 q = (A.centre(x, y, z) - B.box.lo) / vb;
            const int bx = static_cast<int>(std::lround(q.x)), by = static_cast<int>(std::lround(q.y)),
                      bz = static_cast<int>(std::lround(q.z));
            if (deepInterior(B, bx, by, bz)) return true;
          }
    }
  return false;
}

}  // namespace warpvis::render
