#include <warpvis/core/Parallel.h>
#include <warpvis/grid/CellQuality.h>
#include <warpvis/render/PointLocator.h>
#include <warpvis/warp/CellInverse.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace warpvis::render {
namespace {

// inUnitCube's tolerance for accepting a Newton solution, in local units: the warp builder's.
constexpr double kUnitCubeEps = 1e-9;
// invertTrilinear's convergence test: a residual |X(uvw) - p| up to this fraction of the cell's
// size counts as a solution.
constexpr double kResidual = 1e-9;
// A cell's corner box is widened by this fraction of the cell's size (its corner-box diagonal),
// so that no point Newton accepts is cut off by the box: a solution up to kUnitCubeEps outside
// the unit cube along each axis lies within Σ_a kUnitCubeEps·|∂X/∂u_a| ≤ 3·kUnitCubeEps·size of
// the cell's trilinear image, which lies in the corner box, and p within kResidual·size of that.
constexpr double kBoxPadding = 3.0 * kUnitCubeEps + kResidual;

// Buckets per axis for about `target` buckets over a box of extent `size`, following its aspect;
// a flat axis gets one bucket and the budget goes to the others.
std::array<int, 3> bucketCounts(const glm::dvec3& size, std::int64_t target) {
  const double longest = std::max({size.x, size.y, size.z});
  double volume = 1.0;
  int dims = 0;
  for (int a = 0; a < 3; ++a) {
    if (size[a] > 1e-12 * longest) {
      volume *= size[a];
      ++dims;
    }
  }
  std::array<int, 3> n{1, 1, 1};
  if (dims == 0) return n;
  const double scale = std::pow(static_cast<double>(std::max<std::int64_t>(target, 1)) / volume, 1.0 / dims);
  for (int a = 0; a < 3; ++a) {
    if (size[a] > 1e-12 * longest) {
      n[static_cast<size_t>(a)] = static_cast<int>(std::clamp(std::lround(size[a] * scale), 1L, 4096L));
    }
  }
  return n;
}

// Newton whose iterate is clamped to [-0.5, 1.5]³ instead of shortening the step: the fallback
// for cells where warp::invertTrilinear stalls. In a thin curved cell (a boundary-layer cell of
// aspect 1e6 over a bump) the faces sag by far more than the cell is thick, so the first steps
// ask for a change of w of thousands of cell widths; invertTrilinear scales the whole step down to
// keep it local and then barely moves in u and v, while clamping w alone lets u and v converge
// (w follows, the map being linear in it). Its result only seeds invertTrilinear, whose
// convergence test decides, so both paths accept a point by the same rule.
glm::dvec3 projectedNewton(const warp::CellCorners& c, const glm::dvec3& p, glm::dvec3 x) {
  const glm::dvec3 target = p - c.origin;
  for (int it = 0; it < 30; ++it) {
    const glm::dvec3 r = target - warp::trilinearRelative(c, x);
    if (glm::length(r) <= 1e-15 * c.size) break;
    const glm::dmat3 J = warp::jacobianAt(c, x);
    if (!(std::abs(glm::determinant(J)) > 1e-14 * c.size * c.size * c.size)) break;
    const glm::dvec3 next = glm::clamp(x + glm::inverse(J) * r, glm::dvec3(-0.5), glm::dvec3(1.5));
    // Rounding keeps a thin cell's w moving by ~1e-10 (1e-16 of the cell's size over its 1e-6
    // thickness): good enough to seed the final solve.
    const glm::dvec3 moved = glm::abs(next - x);
    x = next;
    if (std::max({moved.x, moved.y, moved.z}) < 1e-9) break;
  }
  return x;
}

// The filter's affine inverse at a point relative to the zone's origin, in double from the
// stored floats: the same expression at build time (for the margin) and at query time.
glm::dvec3 affineGuess(const PointLocator::CellFilter& f, const glm::dvec3& rel) {
  return glm::dvec3(0.5) + glm::dmat3(f.inverse) * (rel - glm::dvec3(f.centre));
}

PointLocator::CellFilter makeFilter(const warp::CellCorners& c, const glm::dvec3& origin) {
  PointLocator::CellFilter f;
  glm::dvec3 lo = c.rel[0], hi = c.rel[0];
  for (const glm::dvec3& r : c.rel) {
    lo = glm::min(lo, r);
    hi = glm::max(hi, r);
  }
  const double pad = kBoxPadding * c.size;
  const glm::dvec3 base = c.origin - origin;
  for (int a = 0; a < 3; ++a) {
    // Rounded outward: the float box holds the double one.
    f.lo[a] = std::nextafter(static_cast<float>(base[a] + lo[a] - pad), -std::numeric_limits<float>::infinity());
    f.hi[a] = std::nextafter(static_cast<float>(base[a] + hi[a] + pad), std::numeric_limits<float>::infinity());
  }
  const glm::dmat3 J = warp::jacobianAt(c, glm::dvec3(0.5));
  if (!(std::abs(glm::determinant(J)) > 1e-14 * c.size * c.size * c.size)) {
    f.margin = glm::vec3(std::numeric_limits<float>::infinity());  // no linearisation: Newton decides
    return f;
  }
  f.centre = glm::vec3(base + warp::trilinearRelative(c, glm::dvec3(0.5)));
  f.inverse = glm::mat3(glm::inverse(J));
  glm::dvec3 m(0.0);
  for (int n = 0; n < 8; ++n) {
    const glm::dvec3 corner(n & 1, (n >> 1) & 1, (n >> 2) & 1);
    m = glm::max(m, glm::abs(affineGuess(f, base + c.rel[size_t(n)]) - corner));
  }
  // Padding for what the corner maximum leaves out: Newton accepts solutions up to kUnitCubeEps
  // outside the cube (where the trilinear difference grows by a factor ≤ (1 + 2 eps)³) and with
  // a residual up to kResidual·size (|inverse| times that in q), and the rounding of evaluating
  // q at the query (a few 1e-16 of |inverse| times the coordinates' magnitude: p - mOrigin, up
  // to the box's size, and p - centre, below the cell's size for points in its box), generously.
  const glm::dmat3 inv(f.inverse);
  const double magnitude = 2.0 * c.size + glm::length(base);
  for (int a = 0; a < 3; ++a) {
    const double row = std::abs(inv[0][a]) + std::abs(inv[1][a]) + std::abs(inv[2][a]);
    const double padded = m[a] * (1.0 + 1e-6) + 1e-8 + row * (2.0 * kResidual * c.size + 1e-12 * magnitude);
    f.margin[a] = std::nextafter(static_cast<float>(padded), std::numeric_limits<float>::infinity());
  }
  return f;
}

}  // namespace

Result<PointLocator> PointLocator::build(const grid::Zone& zone, int threads) {
  const grid::Dims& d = zone.dims();
  const std::int64_t cells = d.cells();
  if (cells >= std::numeric_limits<std::int32_t>::max()) {
    return makeError(ErrorCode::LimitExceeded, "zone '" + zone.name() + "' has too many cells (" +
                                                   std::to_string(cells) + ") for the reference point locator");
  }
  PointLocator loc(zone);
  loc.mStats.cells = cells;
  loc.mOrigin = zone.bounds().lo;
  const auto n = static_cast<std::size_t>(cells);
  loc.mUsable.assign(n, 0);
  loc.mFilter.assign(n, CellFilter{});
  std::vector<std::array<std::int8_t, 8>> signs(n);
  const std::int64_t ci = d.ni - 1, cj = d.nj - 1, ck = d.nk - 1;

  // Pass 1 (parallel over k-planes of cells): corner Jacobian signs and the cells' filters.
  parallelFor(ck, threads, [&](std::int64_t k) {
    for (std::int64_t j = 0; j < cj; ++j)
      for (std::int64_t i = 0; i < ci; ++i) {
        const auto c = static_cast<std::size_t>(loc.cellIndex(i, j, k));
        signs[c] = grid::cornerSigns(zone, i, j, k);
        loc.mFilter[c] = makeFilter(warp::cellCorners(zone, i, j, k), loc.mOrigin);
      }
  });

  // The zone's orientation and the cells the warp builder skips, decided as markCells does.
  std::int64_t positive = 0, negative = 0;
  for (const auto& s : signs)
    for (std::int8_t v : s) {
      positive += v > 0;
      negative += v < 0;
    }
  const bool leftHanded = negative > positive;
  const auto& iblank = zone.iblank();
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (std::int64_t k = 0; k < ck; ++k)
    for (std::int64_t j = 0; j < cj; ++j)
      for (std::int64_t i = 0; i < ci; ++i) {
        const auto c = static_cast<std::size_t>(loc.cellIndex(i, j, k));
        bool hole = false;
        if (iblank) {
          for (int m = 0; m < 8 && !hole; ++m) {
            hole = (*iblank)[static_cast<size_t>(d.index(i + (m & 1), j + ((m >> 1) & 1), k + ((m >> 2) & 1)))] == 0;
          }
        }
        if (hole) {
          ++loc.mStats.blankedCells;
        } else if (grid::isInverted(signs[c], leftHanded)) {
          ++loc.mStats.invertedCells;
        } else {
          loc.mUsable[c] = 1;
          ++loc.mStats.usableCells;
          lo = glm::min(lo, loc.mOrigin + glm::dvec3(loc.mFilter[c].lo));
          hi = glm::max(hi, loc.mOrigin + glm::dvec3(loc.mFilter[c].hi));
        }
      }
  if (loc.mStats.usableCells == 0) {
    // Every query is outside: an empty box (lo > hi) that no point passes.
    loc.mLo = glm::dvec3(1.0);
    loc.mHi = glm::dvec3(0.0);
    return loc;
  }
  loc.mLo = lo;
  loc.mHi = hi;

  // Pass 2: the bucket lists (count, then fill in ascending cell order).
  const glm::dvec3 size = hi - lo;
  loc.mBuckets = bucketCounts(size, std::min(cells, kMaxBuckets));
  for (int a = 0; a < 3; ++a) {
    loc.mBucketScale[a] = size[a] > 0.0 ? loc.mBuckets[static_cast<size_t>(a)] / size[a] : 0.0;
  }
  loc.mStats.buckets = loc.mBuckets;
  const auto buckets = static_cast<std::size_t>(loc.mBuckets[0]) * static_cast<std::size_t>(loc.mBuckets[1]) *
                       static_cast<std::size_t>(loc.mBuckets[2]);
  loc.mBucketStart.assign(buckets + 1, 0);
  auto forEachBucket = [&](std::size_t c, auto&& fn) {
    int b0[3], b1[3];
    for (int a = 0; a < 3; ++a) {
      b0[a] = loc.bucketAxis(loc.mOrigin[a] + static_cast<double>(loc.mFilter[c].lo[a]), a);
      b1[a] = loc.bucketAxis(loc.mOrigin[a] + static_cast<double>(loc.mFilter[c].hi[a]), a);
    }
    for (int z = b0[2]; z <= b1[2]; ++z)
      for (int y = b0[1]; y <= b1[1]; ++y)
        for (int x = b0[0]; x <= b1[0]; ++x)
          fn(static_cast<std::size_t>(x) +
             static_cast<std::size_t>(loc.mBuckets[0]) *
                 (static_cast<std::size_t>(y) +
                  static_cast<std::size_t>(loc.mBuckets[1]) * static_cast<std::size_t>(z)));
  };
  for (std::size_t c = 0; c < n; ++c) {
    if (loc.mUsable[c]) forEachBucket(c, [&](std::size_t b) { ++loc.mBucketStart[b + 1]; });
  }
  for (std::size_t b = 0; b < buckets; ++b) {
    loc.mStats.maxBucket = std::max(loc.mStats.maxBucket, loc.mBucketStart[b + 1]);
    loc.mBucketStart[b + 1] += loc.mBucketStart[b];
  }
  loc.mStats.entries = loc.mBucketStart[buckets];
  loc.mBucketCells.resize(static_cast<std::size_t>(loc.mStats.entries));
  std::vector<std::int64_t> fill(loc.mBucketStart.begin(), loc.mBucketStart.end() - 1);
  for (std::size_t c = 0; c < n; ++c) {
    if (!loc.mUsable[c]) continue;
    forEachBucket(c, [&](std::size_t b) {
      loc.mBucketCells[static_cast<std::size_t>(fill[b]++)] = static_cast<std::int32_t>(c);
    });
  }
  return loc;
}

// The bucket holding coordinate x along `axis`. The same monotone expression serves cell boxes and
// query points, so a point inside a cell's box always falls in one of the cell's buckets.
int PointLocator::bucketAxis(double x, int axis) const {
  const double b = std::floor((x - mLo[axis]) * mBucketScale[axis]);
  const int n = mBuckets[static_cast<size_t>(axis)];
  if (!(b > 0.0)) return 0;
  return b >= n - 1 ? n - 1 : static_cast<int>(b);
}

bool PointLocator::inCell(std::int32_t cell, const glm::dvec3& p, const glm::dvec3& guess, Hit& hit) const {
  const grid::Dims& d = mZone->dims();
  const std::int64_t ci = d.ni - 1, cj = d.nj - 1;
  const std::int64_t i = cell % ci, j = (cell / ci) % cj, k = cell / (ci * cj);
  const warp::CellCorners c = warp::cellCorners(*mZone, i, j, k);
  warp::Inverse inv = warp::invertTrilinear(c, p, guess);
  if (!inv.converged) {
    // Stalled (a thin curved cell): try again from where the clamped iteration leads. A solution
    // that converged outside the cube is final: the point is not in this cell.
    inv = warp::invertTrilinear(c, p, projectedNewton(c, p, guess));
  }
  if (!inv.converged || !warp::inUnitCube(inv.uvw, kUnitCubeEps)) return false;
  hit.inside = true;
  hit.i = i;
  hit.j = j;
  hit.k = k;
  hit.uvw = glm::clamp(inv.uvw, glm::dvec3(0.0), glm::dvec3(1.0));
  return true;
}

bool PointLocator::tryCell(std::int32_t c, const glm::dvec3& p, const glm::dvec3& rel, Hit& hit) const {
  const CellFilter& f = mFilter[static_cast<std::size_t>(c)];
  if (!(rel.x >= static_cast<double>(f.lo.x) && rel.y >= static_cast<double>(f.lo.y) &&
        rel.z >= static_cast<double>(f.lo.z) && rel.x <= static_cast<double>(f.hi.x) &&
        rel.y <= static_cast<double>(f.hi.y) && rel.z <= static_cast<double>(f.hi.z))) {
    return false;
  }
  const glm::dvec3 q = affineGuess(f, rel);
  const glm::dvec3 m(f.margin);
  if (!(q.x >= -m.x && q.y >= -m.y && q.z >= -m.z && q.x <= 1.0 + m.x && q.y <= 1.0 + m.y && q.z <= 1.0 + m.z)) {
    return false;
  }
  return inCell(c, p, glm::clamp(q, glm::dvec3(0.0), glm::dvec3(1.0)), hit);
}

PointLocator::Hit PointLocator::locate(const glm::dvec3& p, Hint& hint) const {
  Hit hit;
  auto finish = [&] {
    hit.str = glm::dvec3(double(hit.i), double(hit.j), double(hit.k)) + hit.uvw;
    hint = {hit.i, hit.j, hit.k};
    return hit;
  };
  // Outside the union of the usable cells' boxes (or not finite: every comparison fails) no cell
  // holds p.
  if (!(p.x >= mLo.x && p.y >= mLo.y && p.z >= mLo.z && p.x <= mHi.x && p.y <= mHi.y && p.z <= mHi.z)) {
    hint = {};
    return hit;
  }
  // The hint's cell and its 6 face neighbours first: consecutive ray samples a fraction of a
  // cell apart almost always fall in one of them, and the filter rejects the others at the cost
  // of a box test and a 3×3 product. (warp::locate's walk, tried first, took about 25 % longer
  // per image: it starts Newton at each cell's centre and runs it in full in every cell it walks
  // through, also for the many samples that just left the grid.)
  const glm::dvec3 rel = p - mOrigin;
  std::int32_t tried[7];
  int triedCount = 0;
  if (hint.valid()) {
    const grid::Dims& d = mZone->dims();
    const std::int64_t cells[3] = {d.ni - 1, d.nj - 1, d.nk - 1};
    for (int n = 0; n < 7; ++n) {
      std::int64_t idx[3] = {hint.i, hint.j, hint.k};
      if (n > 0) idx[(n - 1) / 2] += (n % 2) ? -1 : 1;
      if (idx[0] < 0 || idx[1] < 0 || idx[2] < 0 || idx[0] >= cells[0] || idx[1] >= cells[1] || idx[2] >= cells[2] ||
          !usable(idx[0], idx[1], idx[2])) {
        continue;
      }
      const auto c = static_cast<std::int32_t>(cellIndex(idx[0], idx[1], idx[2]));
      tried[triedCount++] = c;
      if (tryCell(c, p, rel, hit)) {
        hit.walked = true;
        return finish();
      }
    }
  }
  hint = {};
  hit.searchedBuckets = true;
  const std::size_t b = static_cast<std::size_t>(bucketAxis(p.x, 0)) +
                        static_cast<std::size_t>(mBuckets[0]) *
                            (static_cast<std::size_t>(bucketAxis(p.y, 1)) +
                             static_cast<std::size_t>(mBuckets[1]) * static_cast<std::size_t>(bucketAxis(p.z, 2)));
  for (std::int64_t e = mBucketStart[b]; e < mBucketStart[b + 1]; ++e) {
    const std::int32_t c = mBucketCells[static_cast<std::size_t>(e)];
    if (std::find(tried, tried + triedCount, c) == tried + triedCount && tryCell(c, p, rel, hit)) return finish();
  }
  return hit;
}

}  // namespace warpvis::render
