#pragma once
// Exact point location in one zone, for the CPU reference renderer: which cell holds a physical
// point p and where in it (the exact inverse of the cell's trilinear map), or that no cell does.
//
// Every candidate cell goes through the same test: its padded corner box, then an affine
// filter (CellFilter below) that rejects most cells not holding p with a 3×3 product and seeds
// Newton for the others; then Newton (warp::invertTrilinear from that seed, retried from a
// clamped Newton iteration where it stalls, as it does in thin curved boundary-layer cells),
// accepted when it converges inside the unit cube within 1e-9 (the warp builder's rule). Which
// cells are candidates:
//  1. the hint's cell (the previous ray sample's) and its 6 face neighbours: samples a fraction
//     of a cell apart almost always lie in one of them (a one-ring walk);
//  2. otherwise, definitively, a uniform bucket grid over the zone's box (about one bucket per
//     cell) listing every usable cell whose corner box overlaps the bucket, tested in ascending
//     cell index (the lowest holding p wins, as in the warp builder); none holding p means p is
//     outside the grid. Unlike a walk this sees across O-grid seams and around holes.
//
// Usable cells are those the warp builder scatters into (WarpBuilder.cpp's markCells): not
// touching an iblank = 0 node, not inverted against the zone's orientation (the sign most
// corner Jacobians share, grid::cornerSigns / grid::isInverted). Degenerate cells (a corner
// Jacobian ≈ 0: collapsed edges at a pole or an axis) are kept as the builder keeps them;
// Newton refuses their singular points by itself. So the reference and the warp agree on which
// points are inside.
//
// Queries are const and thread-safe; the zone must outlive the locator.

#include <warpvis/core/Result.h>
#include <warpvis/grid/CurvilinearGrid.h>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace warpvis::render {

class PointLocator {
 public:
  // Where the previous query ended: the one-ring walk starts there. A default hint (no cell)
  // goes straight to the bucket grid; locate() updates it (and clears it after a miss).
  struct Hint {
    std::int64_t i = -1, j = 0, k = 0;
    bool valid() const { return i >= 0; }
  };

  struct Hit {
    bool inside = false;
    std::int64_t i = 0, j = 0, k = 0;  // the cell
    glm::dvec3 uvw{0.0};               // local coordinates in it, clamped to [0, 1]
    glm::dvec3 str{0.0};               // grid coordinates (i, j, k) + uvw
    bool walked = false;               // found in the hint's cell or a face neighbour
    bool searchedBuckets = false;      // not found there (or no hint): the bucket grid was searched
  };

  struct Stats {
    std::int64_t cells = 0;        // all cells of the zone
    std::int64_t usableCells = 0;  // registered in the buckets
    std::int64_t blankedCells = 0, invertedCells = 0;
    std::array<int, 3> buckets{1, 1, 1};
    std::int64_t entries = 0;    // cell registrations over all buckets
    std::int64_t maxBucket = 0;  // the longest bucket list
  };

  // Upper bound on the bucket count (about one per cell below it).
  static constexpr std::int64_t kMaxBuckets = std::int64_t{1} << 22;

  // Fails when the zone has too many cells for 32-bit cell indices. threads: 0 = all.
  static Result<PointLocator> build(const grid::Zone& zone, int threads = 0);

  Hit locate(const glm::dvec3& p, Hint& hint) const;
  Hit locate(const glm::dvec3& p) const {
    Hint none;
    return locate(p, none);
  }

  // Whether the warp builder uses cell (i, j, k) (see above).
  bool usable(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return mUsable[static_cast<std::size_t>(cellIndex(i, j, k))] != 0;
  }

  const grid::Zone& zone() const { return *mZone; }
  const Stats& stats() const { return mStats; }

  // A usable cell's cheap tests before Newton, relative to the zone's box corner mOrigin (so
  // that float keeps the precision of grids far from the origin):
  //  - its padded corner box, rounded outward to float;
  //  - an affine inverse q(p) = 0.5 + inverse · (p - mOrigin - centre) (the inverse of the
  //    cell's linearisation at its centre) and a margin: q(X(uvw)) - uvw is trilinear in uvw
  //    (q affine, X trilinear), so over the unit cube it is largest at a corner, and a point of
  //    the cell has q within `margin` (that corner maximum, padded) of [0, 1]³. Most candidates
  //    of a bucket fail one of the two, and q seeds Newton for the others.
  struct CellFilter {
    glm::vec3 lo{0.0f}, hi{0.0f};
    glm::vec3 centre{0.0f};
    glm::mat3 inverse{0.0f};
    glm::vec3 margin{0.0f};
  };

 private:
  explicit PointLocator(const grid::Zone& zone) : mZone(&zone) {}

  std::int64_t cellIndex(std::int64_t i, std::int64_t j, std::int64_t k) const {
    const grid::Dims& d = mZone->dims();
    return i + (d.ni - 1) * (j + (d.nj - 1) * k);
  }
  int bucketAxis(double x, int axis) const;
  bool inCell(std::int32_t cell, const glm::dvec3& p, const glm::dvec3& guess, Hit& hit) const;
  bool tryCell(std::int32_t cell, const glm::dvec3& p, const glm::dvec3& rel, Hit& hit) const;

  const grid::Zone* mZone;
  glm::dvec3 mOrigin{0.0};
  std::vector<std::uint8_t> mUsable;  // per cell
  std::vector<CellFilter> mFilter;    // per cell (meaningful for usable cells)
  glm::dvec3 mLo{0.0}, mHi{0.0};      // union of the padded boxes: outside it nothing is inside
  glm::dvec3 mBucketScale{0.0};       // buckets per world unit along each axis
  std::array<int, 3> mBuckets{1, 1, 1};
  std::vector<std::int64_t> mBucketStart;  // CSR: bucket b lists mBucketCells[start[b], start[b+1])
  std::vector<std::int32_t> mBucketCells;  // ascending cell indices within each bucket
  Stats mStats;
};

}  // namespace warpvis::render
