#include <warpvis/core/Log.h>
#include <warpvis/core/Parallel.h>
#include <warpvis/grid/CellQuality.h>
#include <warpvis/warp/CellInverse.h>
#include <warpvis/warp/Seams.h>
#include <warpvis/warp/Warp.h>

#include <glm/common.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <optional>
#include <utility>

namespace warpvis::warp {
namespace {

constexpr std::int32_t kNoCell = std::numeric_limits<std::int32_t>::max();
// Crossings closer to the interior centre than this fraction of the pairing line would
// magnify every rounding by 1/τ; such pairings are avoided (see Builder::extrapolate).
constexpr double kMinCrossing = 0.05;

struct VoxelRange {
  int lo[3], hi[3];  // inclusive; lo > hi when empty
};

// Lattice samples boxLo + i·h inside [a, b] along one axis of n samples. The tiny widening
// keeps samples that lie on a cell's extreme face (as on the bounding box's faces).
void axisRange(double a, double b, double boxLo, double h, int n, int& lo, int& hi) {
  const double slack = 1e-9;
  lo = std::max(0, static_cast<int>(std::ceil((a - boxLo) / h - slack)));
  hi = std::min(n - 1, static_cast<int>(std::floor((b - boxLo) / h + slack)));
}

struct Builder {
  Builder(const grid::Zone& z, const BuildParams& p, const Progress& pr, Warp& w)
      : zone(z), params(p), progress(pr), warp(w), d(z.dims()), h(w.voxelSize()) {}

  const grid::Zone& zone;
  const BuildParams& params;
  const Progress& progress;
  Warp& warp;
  grid::Dims d;
  glm::dvec3 h;
  std::atomic<std::int64_t> notConverged{0}, clamped{0};
  bool leftHanded = false;
  std::vector<std::uint8_t> inverted;  // per cell: folded against the zone's orientation
  std::mutex progressMutex;
  std::int64_t tasksDone = 0;  // guarded by progressMutex
  std::int64_t tasksTotal = 1;

  // Whether the build was cancelled: from then on tasks skip their work, and the warp is not
  // returned (sticky, so a flag cleared again cannot let a half-built warp out).
  std::atomic<bool> skipping{false};
  bool cancelled() {
    if (params.cancel && params.cancel->load(std::memory_order_relaxed)) skipping = true;
    return skipping.load(std::memory_order_relaxed);
  }

  // Reports progress after a task; the callback runs under a mutex, one call at a time.
  void taskDone() {
    if (!progress) return;
    // Count under the lock too: counting outside it let a later count be reported first
    // (found by WarpRobustnessTest.ProgressRisesToOne under load).
    std::lock_guard lock(progressMutex);
    const std::int64_t done = ++tasksDone;
    progress(std::min(1.0, static_cast<double>(done) / static_cast<double>(tasksTotal)));
  }

  std::int64_t cellCount() const { return d.cells(); }
  void cellIjk(std::int64_t c, std::int64_t& i, std::int64_t& j, std::int64_t& k) const {
    const std::int64_t ci = d.ni - 1, cj = d.nj - 1;
    i = c % ci;
    j = (c / ci) % cj;
    k = c / (ci * cj);
  }
  bool touchesBoundary(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return i == 0 || j == 0 || k == 0 || i == d.ni - 2 || j == d.nj - 2 || k == d.nk - 2;
  }
  std::int32_t cellIndex(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::int32_t>(i + (d.ni - 1) * (j + (d.nj - 1) * k));
  }

  VoxelRange range(const CellCorners& c) const {
    glm::dvec3 lo = c.origin + c.rel[0], hi = lo;
    for (const glm::dvec3& r : c.rel) {
      lo = glm::min(lo, c.origin + r);
      hi = glm::max(hi, c.origin + r);
    }
    VoxelRange v{};
    const int n[3] = {warp.res.nx, warp.res.ny, warp.res.nz};
    for (int a = 0; a < 3; ++a) axisRange(lo[a], hi[a], warp.box.lo[a], h[a], n[a], v.lo[a], v.hi[a]);
    return v;
  }

  // The same range straight from the 8 nodes (no corner set-up): for bucketing cells by slab.
  VoxelRange nodeRange(std::int64_t i, std::int64_t j, std::int64_t k) const {
    glm::dvec3 lo = zone.node(i, j, k), hi = lo;
    for (int n = 1; n < 8; ++n) {
      const glm::dvec3& x = zone.node(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
      lo = glm::min(lo, x);
      hi = glm::max(hi, x);
    }
    VoxelRange v{};
    const int res[3] = {warp.res.nx, warp.res.ny, warp.res.nz};
    for (int a = 0; a < 3; ++a) axisRange(lo[a], hi[a], warp.box.lo[a], h[a], res[a], v.lo[a], v.hi[a]);
    return v;
  }

  // Offers `cell` as the owner of voxel v; the lowest cell index wins, so the result does not
  // depend on the order cells are visited in (shared faces get one deterministic answer).
  void offer(std::size_t v, std::int32_t cell, const glm::dvec3& str) {
    if (cell < warp.cell[v]) {
      warp.cell[v] = cell;
      warp.str[v] = glm::vec3(str);
    }
  }

  // Interior classification for the cells of one z-slab of voxels [z0, z1].
  void scatterSlab(const std::vector<std::int32_t>& cells, int z0, int z1) {
    for (std::int32_t c : cells) {
      // A folded cell's trilinear map is not invertible; its neighbours (or the boundary pass)
      // give the voxels it overlaps their values, so it cannot poison them.
      if (inverted[static_cast<size_t>(c)]) continue;
      std::int64_t i, j, k;
      cellIjk(c, i, j, k);
      const CellCorners corners = cellCorners(zone, i, j, k);
      VoxelRange r = range(corners);
      r.lo[2] = std::max(r.lo[2], z0);
      r.hi[2] = std::min(r.hi[2], z1);
      if (r.lo[0] > r.hi[0] || r.lo[1] > r.hi[1] || r.lo[2] > r.hi[2]) continue;
      const CellTetrahedra tets = prepareTetrahedra(corners);
      const glm::dvec3 base{double(i), double(j), double(k)};
      const bool boundaryCell = touchesBoundary(i, j, k);
      for (int z = r.lo[2]; z <= r.hi[2]; ++z)
        for (int y = r.lo[1]; y <= r.hi[1]; ++y)
          for (int x = r.lo[0]; x <= r.hi[0]; ++x) {
            const glm::dvec3 p = warp.centre(x, y, z);
            const std::size_t v = warp.index(x, y, z);
            const auto bary = locateInTetrahedra(corners, tets, p, 1e-10);
            if (params.method == Method::Tetra) {
              if (bary) offer(v, c, base + *bary);
              continue;
            }
            if (!bary && !boundaryCell) continue;  // another cell's tetrahedra hold it
            const Inverse inv = invertTrilinear(corners, p, bary ? *bary : glm::dvec3(0.5));
            if (inv.converged && inUnitCube(inv.uvw)) {
              offer(v, c, base + glm::clamp(inv.uvw, glm::dvec3(0.0), glm::dvec3(1.0)));
            } else if (bary) {
              // In this cell's tetrahedra but outside its curved trilinear faces: the point
              // belongs to a neighbour's trilinear cell (or lies just outside the grid).
              const Location loc = locate(zone, p, i, j, k, 4);
              if (loc.inside && !inverted[static_cast<size_t>(cellIndex(loc.i, loc.j, loc.k))]) {
                offer(v, cellIndex(loc.i, loc.j, loc.k), loc.grid());
              } else if (!inv.converged) {
                ++notConverged;
              }
            }
          }
    }
  }

  void classifyInterior() {
    const int nz = warp.res.nz;
    const int threads = threadCount(params.threads);
    const int slabs = std::min(nz, 8 * threads);
    std::vector<std::vector<std::int32_t>> slabCells(static_cast<size_t>(slabs));
    auto slabOf = [&](int z) { return static_cast<int>(std::int64_t{z} * slabs / nz); };
    for (std::int64_t c = 0; c < cellCount(); ++c) {
      std::int64_t i, j, k;
      cellIjk(c, i, j, k);
      const VoxelRange r = nodeRange(i, j, k);
      if (r.lo[0] > r.hi[0] || r.lo[1] > r.hi[1] || r.lo[2] > r.hi[2]) continue;
      for (int s = slabOf(r.lo[2]); s <= slabOf(r.hi[2]); ++s)
        slabCells[size_t(s)].push_back(static_cast<std::int32_t>(c));
    }
    parallelFor(slabs, params.threads, [&](std::int64_t s) {
      if (cancelled()) return;
      int z0 = 0;
      while (slabOf(z0) < s) ++z0;
      int z1 = z0;
      while (z1 + 1 < nz && slabOf(z1 + 1) == s) ++z1;
      scatterSlab(slabCells[size_t(s)], z0, z1);
      taskDone();
    });
    for (std::size_t v = 0; v < warp.cls.size(); ++v) {
      if (warp.cell[v] != kNoCell) warp.cls[v] = VoxelClass::Interior;
    }
  }

  // The interior neighbours a boundary voxel may pair with, in preference order: axis-aligned
  // first, then face diagonals, then corners (§3.2), each group in a fixed order.
  int pairCandidates(int x, int y, int z, std::array<glm::ivec3, 26>& out) const {
    int count = 0;
    for (int manhattan = 1; manhattan <= 3; ++manhattan)
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (std::abs(dx) + std::abs(dy) + std::abs(dz) != manhattan) continue;
            const int qx = x + dx, qy = y + dy, qz = z + dz;
            if (qx < 0 || qy < 0 || qz < 0 || qx >= warp.res.nx || qy >= warp.res.ny || qz >= warp.res.nz) continue;
            if (warp.cls[warp.index(qx, qy, qz)] == VoxelClass::Interior) out[size_t(count++)] = {qx, qy, qz};
          }
    return count;
  }

  struct Crossing {
    double tau = 0.0;      // where the line from the interior centre leaves the grid
    glm::dvec3 grid{0.0};  // the grid coordinates there
    Location start;        // the interior centre's location
  };

  // Where the line from an interior centre to cb leaves the grid. A short bisection brackets the
  // crossing to 1/1024 of the line; then Newton on the boundary face the walk leaves by solves
  // X(face(a, b)) = c_in + τ (cb - c_in) for (a, b, τ) directly. When that does not converge
  // inside the face and the bracket (a crossing at an edge or corner of faces), bisection goes
  // on to 26 halvings (1.5e-8 of the line, below the stored values' float rounding).
  Crossing crossing(const glm::ivec3& in, const glm::dvec3& cb) const {
    const std::size_t n = warp.index(in.x, in.y, in.z);
    const glm::dvec3 cin = warp.centre(in.x, in.y, in.z);
    std::int64_t ci, cj, ck;
    cellIjk(warp.cell[n], ci, cj, ck);
    Crossing out;
    out.start = {true, ci, cj, ck, glm::dvec3(warp.str[n]) - glm::dvec3(double(ci), double(cj), double(ck))};
    // The stored value is float; extrapolation magnifies its rounding by 1/τ, so start from
    // the double-precision inverse (one or two Newton steps from the stored value).
    const Inverse refined = invertTrilinear(cellCorners(zone, ci, cj, ck), cin, out.start.uvw);
    if (refined.converged) out.start.uvw = refined.uvw;
    out.grid = out.start.grid();
    Location last = out.start;
    double inside = 0.0, outside = 1.0;
    auto halve = [&] {
      const double mid = 0.5 * (inside + outside);
      const Location loc = locate(zone, glm::mix(cin, cb, mid), last.i, last.j, last.k);
      if (loc.inside) {
        inside = mid;
        last = loc;
      } else {
        outside = mid;
      }
    };
    for (int it = 0; it < 10; ++it) halve();
    if (auto face = solveOnFace(cin, cb, last, inside, outside)) {
      out.tau = face->first;
      out.grid = face->second;
      return out;
    }
    for (int it = 10; it < 26; ++it) halve();
    out.tau = inside;
    if (inside > 0.0) out.grid = last.grid();
    return out;
  }

  // Newton for the crossing of the line with the boundary face through which the bracket's
  // outer end leaves `last`'s cell; nullopt unless it converges inside the face and bracket.
  std::optional<std::pair<double, glm::dvec3>> solveOnFace(const glm::dvec3& cin, const glm::dvec3& cb,
                                                           const Location& last, double lo, double hi) const {
    const Location exit = locate(zone, glm::mix(cin, cb, hi), last.i, last.j, last.k);
    if (exit.inside) return std::nullopt;
    const double viol[3] = {std::max(-exit.uvw.x, exit.uvw.x - 1.0), std::max(-exit.uvw.y, exit.uvw.y - 1.0),
                            std::max(-exit.uvw.z, exit.uvw.z - 1.0)};
    const int axis = int(std::max_element(viol, viol + 3) - viol);
    if (!(viol[axis] > 0.0)) return std::nullopt;
    const double side = exit.uvw[axis] > 1.0 ? 1.0 : 0.0;
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const CellCorners c = cellCorners(zone, exit.i, exit.j, exit.k);
    const glm::dvec3 dir = cb - cin;
    glm::dvec3 uvw = glm::clamp(exit.uvw, glm::dvec3(0.0), glm::dvec3(1.0));
    uvw[axis] = side;
    double tau = 0.5 * (lo + hi);
    for (int it = 0; it < 12; ++it) {
      const glm::dvec3 r = c.origin + trilinearRelative(c, uvw) - (cin + tau * dir);
      const glm::dmat3 J = jacobianAt(c, uvw);
      const glm::dmat3 m(J[a1], J[a2], -dir);
      const double det = glm::determinant(m);
      if (!(std::abs(det) > 1e-14 * c.size * c.size * glm::length(dir))) return std::nullopt;
      const glm::dvec3 step = glm::inverse(m) * r;
      uvw[a1] -= step.x;
      uvw[a2] -= step.y;
      tau -= step.z;
      if (std::max({std::abs(step.x), std::abs(step.y), std::abs(step.z)}) < 1e-13) {
        const double eps = 1e-9;
        if (uvw[a1] < -eps || uvw[a1] > 1 + eps || uvw[a2] < -eps || uvw[a2] > 1 + eps) return std::nullopt;
        if (tau < lo - 1e-9 || tau > hi + 1e-9) return std::nullopt;
        const glm::dvec3 g = glm::dvec3(double(exit.i), double(exit.j), double(exit.k)) +
                             glm::clamp(uvw, glm::dvec3(0.0), glm::dvec3(1.0));
        return std::pair{tau, g};
      }
    }
    return std::nullopt;
  }

  // g_b for boundary voxel centre cb: g_in + (g* - g_in)/τ puts the interpolated warp on the
  // boundary crossing g* exactly (§3.2). An interior centre lying on the boundary itself
  // (τ ≈ 0) would extrapolate without bound, so such pairs are passed over for the next
  // candidate; if every candidate is like that, the warp's own derivative at the best one
  // extrapolates instead (exact for affine cells), and the voxel is counted as clamped.
  bool extrapolate(int x, int y, int z, glm::vec3& value, std::int32_t& pairCell) {
    std::array<glm::ivec3, 26> cands;
    const int count = pairCandidates(x, y, z, cands);
    if (count == 0) return false;
    const glm::dvec3 cb = warp.centre(x, y, z);
    Crossing best;
    int bestIndex = -1;
    for (int c = 0; c < count; ++c) {
      const Crossing cr = crossing(cands[size_t(c)], cb);
      if (bestIndex < 0 || cr.tau > best.tau) {
        best = cr;
        bestIndex = c;
      }
      if (cr.tau >= kMinCrossing) break;
    }
    const glm::ivec3& in = cands[size_t(bestIndex)];
    const std::size_t n = warp.index(in.x, in.y, in.z);
    const glm::dvec3 gin = best.start.grid();
    pairCell = warp.cell[n];
    if (best.tau >= kMinCrossing) {
      value = glm::vec3(gin + (best.grid - gin) / best.tau);
      return true;
    }
    ++clamped;
    const CellCorners corners = cellCorners(zone, best.start.i, best.start.j, best.start.k);
    const glm::dmat3 J = jacobianAt(corners, best.start.uvw);
    const double det = glm::determinant(J);
    if (std::abs(det) > 1e-14 * corners.size * corners.size * corners.size) {
      value = glm::vec3(gin + glm::inverse(J) * (cb - warp.centre(in.x, in.y, in.z)));
    } else {
      value = glm::vec3(gin);
    }
    return true;
  }

  // PLOT3D/OVERFLOW iblank: 0 marks a hole (no flow there); cells with a hole node are not part
  // of the domain. Negative values (overset fringe points) are valid nodes.
  bool touchesHole(const std::vector<std::int32_t>& iblank, std::int64_t c) const {
    std::int64_t i, j, k;
    cellIjk(c, i, j, k);
    for (int n = 0; n < 8; ++n) {
      if (iblank[static_cast<size_t>(d.index(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1)))] == 0) return true;
    }
    return false;
  }

  // Marks the cells the warp must not use (folded, or touching an iblank hole) and counts them.
  void markCells() {
    const std::int64_t cells = cellCount();
    inverted.assign(static_cast<size_t>(cells), 0);
    std::int64_t positive = 0, negative = 0;
    std::vector<std::array<std::int8_t, 8>> signs(static_cast<size_t>(cells));
    for (std::int64_t c = 0; c < cells; ++c) {
      std::int64_t i, j, k;
      cellIjk(c, i, j, k);
      signs[size_t(c)] = grid::cornerSigns(zone, i, j, k);
      for (std::int8_t v : signs[size_t(c)]) {
        positive += v > 0;
        negative += v < 0;
      }
    }
    leftHanded = negative > positive;
    const auto& iblank = zone.iblank();
    for (std::int64_t c = 0; c < cells; ++c) {
      const auto& sc = signs[size_t(c)];
      if (iblank && touchesHole(*iblank, c)) {
        inverted[size_t(c)] = 1;  // excluded like a folded cell, but counted apart
        ++warp.stats.blankedCells;
        continue;
      }
      if (grid::isInverted(sc, leftHanded)) {
        inverted[size_t(c)] = 1;
        ++warp.stats.invertedCells;
      } else if (std::find(sc.begin(), sc.end(), std::int8_t{0}) != sc.end()) {
        ++warp.stats.degenerateCells;
      }
    }
  }

  void countSeamCrossings() {
    const auto byAxis = seamCrossingsByAxis(warp, zone);
    warp.stats.seamCrossings = byAxis[0] + byAxis[1] + byAxis[2];
  }

  void extrapolateBoundary() {
    const int nz = warp.res.nz;
    std::vector<glm::vec3> out(warp.str.size());
    std::vector<std::int32_t> outCell(warp.str.size(), -1);
    std::vector<std::uint8_t> isBoundary(warp.str.size(), 0);
    parallelFor(nz, params.threads, [&](std::int64_t zz) {
      if (cancelled()) return;
      const int z = static_cast<int>(zz);
      for (int y = 0; y < warp.res.ny; ++y)
        for (int x = 0; x < warp.res.nx; ++x) {
          const std::size_t v = warp.index(x, y, z);
          if (warp.cls[v] == VoxelClass::Interior) continue;
          if (!extrapolate(x, y, z, out[v], outCell[v])) continue;
          isBoundary[v] = 1;
        }
      taskDone();
    });
    for (std::size_t v = 0; v < warp.str.size(); ++v) {
      if (isBoundary[v]) {
        warp.cls[v] = VoxelClass::Boundary;
        warp.str[v] = out[v];
        warp.cell[v] = outCell[v];
      } else if (warp.cls[v] != VoxelClass::Interior) {
        warp.cell[v] = -1;
        warp.str[v] = glm::vec3(0.0f);
      }
    }
  }
};

}  // namespace

const char* toString(Method m) {
  return m == Method::Trilinear ? "trilinear" : "tetra";
}

Result<Method> parseMethod(const std::string& text) {
  if (text == "trilinear") return Method::Trilinear;
  if (text == "tetra") return Method::Tetra;
  return makeError(ErrorCode::InvalidArgument, "warp method '" + text + "' is not trilinear or tetra");
}

std::string Resolution::toString() const {
  return std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz);
}

Result<Resolution> Resolution::parse(const std::string& text) {
  int a = 0, b = 0, c = 0, used = 0;
  Resolution r;
  if (std::sscanf(text.c_str(), "%dx%dx%d%n", &a, &b, &c, &used) == 3 && static_cast<size_t>(used) == text.size()) {
    r = {a, b, c};
  } else if (std::sscanf(text.c_str(), "%d%n", &a, &used) == 1 && static_cast<size_t>(used) == text.size()) {
    r = {a, a, a};
  } else {
    return makeError(ErrorCode::InvalidArgument, "warp resolution '" + text + "' is not NXxNYxNZ or N");
  }
  for (int n : {r.nx, r.ny, r.nz}) {
    if (n < 2 || n > 4096) {
      return makeError(ErrorCode::InvalidArgument, "warp resolution '" + text + "': each axis must be 2..4096");
    }
  }
  return r;
}

Resolution resolutionForBudget(const grid::Aabb& box, std::int64_t voxels) {
  const glm::dvec3 s = glm::max(box.size(), glm::dvec3(1e-300));
  const double scale = std::cbrt(static_cast<double>(std::max<std::int64_t>(voxels, 8)) / (s.x * s.y * s.z));
  auto axis = [&](double len) { return std::clamp(static_cast<int>(std::lround(len * scale)), 2, 4096); };
  return {axis(s.x), axis(s.y), axis(s.z)};
}

Result<Warp> buildWarp(const grid::Zone& zone, const BuildParams& params, std::int64_t maxBytes,
                       const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const Resolution& res = params.resolution;
  if (res.nx < 2 || res.ny < 2 || res.nz < 2 || res.nx > 4096 || res.ny > 4096 || res.nz > 4096) {
    return makeError(ErrorCode::InvalidArgument, "warp resolution " + res.toString() + ": each axis must be 2..4096");
  }
  const std::int64_t bytesPerVoxel =
      sizeof(glm::vec3) + sizeof(VoxelClass) + sizeof(std::int32_t) + sizeof(glm::vec3) + 5;
  if (res.voxels() > maxBytes / bytesPerVoxel) {
    return makeError(ErrorCode::LimitExceeded, "warp resolution " + res.toString() + " needs " +
                                                   std::to_string(res.voxels() * bytesPerVoxel) +
                                                   " bytes to build, over the limit of " + std::to_string(maxBytes));
  }
  if (zone.dims().cells() >= kNoCell) {
    return makeError(ErrorCode::LimitExceeded, "zone '" + zone.name() + "' has too many cells for a 32-bit cell index");
  }
  const glm::dvec3 size = zone.bounds().size();
  if (!(size.x > 0.0) || !(size.y > 0.0) || !(size.z > 0.0)) {
    return makeError(ErrorCode::BadData, "zone '" + zone.name() + "' is flat (its bounding box has zero extent)");
  }
  Warp warp;
  warp.box = zone.bounds();
  warp.res = res;
  warp.method = params.method;
  const auto n = static_cast<std::size_t>(res.voxels());
  warp.str.assign(n, glm::vec3(0.0f));
  warp.cls.assign(n, VoxelClass::Exterior);
  warp.cell.assign(n, kNoCell);

  Builder b(zone, params, progress, warp);
  b.tasksTotal = std::min(res.nz, 8 * threadCount(params.threads)) + res.nz;
  const auto cancelled = [&] {
    return makeError(ErrorCode::Cancelled,
                     "warp " + res.toString() + " of zone '" + zone.name() + "': cancelled (nobody waits for it)");
  };
  if (b.cancelled()) return cancelled();
  b.markCells();
  b.classifyInterior();
  if (b.cancelled()) return cancelled();
  b.countSeamCrossings();
  const auto interiorDone = std::chrono::steady_clock::now();
  b.extrapolateBoundary();
  // Skipped tasks leave voxels unset: a warp cancelled at any point is never returned.
  if (b.cancelled()) return cancelled();
  log::debug("warp " + res.toString() + " of zone '" + zone.name() + "': interior " +
             std::to_string(std::chrono::duration<double>(interiorDone - start).count()) + " s, boundary " +
             std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - interiorDone).count()) +
             " s");
  for (VoxelClass c : warp.cls) {
    warp.stats.interior += c == VoxelClass::Interior;
    warp.stats.boundary += c == VoxelClass::Boundary;
  }
  warp.stats.exterior = res.voxels() - warp.stats.interior - warp.stats.boundary;
  warp.stats.newtonNotConverged = b.notConverged;
  warp.stats.extrapolationsClamped = b.clamped;
  warp.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (warp.stats.seamCrossings > 0 && params.warnSeams) {
    log::warn("warp of zone '" + zone.name() + "': " + std::to_string(warp.stats.seamCrossings) +
              " voxel pairs straddle a seam where the zone closes on itself (paper §5.3); split the zone there");
  }
  if (warp.stats.invertedCells > 0) {
    log::warn("warp of zone '" + zone.name() + "': " + std::to_string(warp.stats.invertedCells) +
              " folded (inverted) cells were skipped");
  }
  return warp;
}

}  // namespace warpvis::warp
