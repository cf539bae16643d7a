#include <warpvis/core/Parallel.h>
#include <warpvis/render/Compositing.h>
#include <warpvis/render/Lighting.h>
#include <warpvis/render/ReferenceRenderer.h>
#include <warpvis/warp/CellInverse.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

namespace warpvis::render {
namespace {

double lerp(double a, double b, double t) {
  return a + (b - a) * t;
}

// The largest |slope| of a piecewise-linear list at mapped coordinate x: the segment holding x,
// or both segments at a point (a conservative first-order slope at a kink); 0 outside the
// points' span, where the function is constant. Zero-width segments (steps) have no slope.
template <class Point, class Get>
double listSlope(const std::vector<Point>& points, Mapping m, double x, Get get) {
  auto mapped = [m](double v) { return m == Mapping::Log ? std::log10(v) : v; };
  double slope = 0.0;
  for (std::size_t n = 0; n + 1 < points.size(); ++n) {
    const double xa = mapped(points[n].value), xb = mapped(points[n + 1].value);
    if (!(xb > xa) || x < xa || x > xb) continue;
    slope = std::max(slope, std::abs((get(points[n + 1]) - get(points[n])) / (xb - xa)));
  }
  return slope;
}

struct RowStats {
  std::int64_t samples = 0, inside = 0, walk = 0, buckets = 0;
};

Error invalid(const std::string& message) {
  return makeError(ErrorCode::InvalidArgument, message);
}

Result<void> checkErrorField(const WarpErrorField& f) {
  if (f.nx < 2 || f.ny < 2 || f.nz < 2) {
    return invalid("warp error field: lattice " + std::to_string(f.nx) + "x" + std::to_string(f.ny) + "x" +
                   std::to_string(f.nz) + " needs at least 2 samples per axis");
  }
  const std::size_t n =
      static_cast<std::size_t>(f.nx) * static_cast<std::size_t>(f.ny) * static_cast<std::size_t>(f.nz);
  if (f.local.size() != n) {
    return invalid("warp error field: " + std::to_string(f.local.size()) + " values for a lattice of " +
                   std::to_string(n));
  }
  for (std::size_t v = 0; v < n; ++v) {
    if (!(f.local[v] >= 0.0f) || !std::isfinite(f.local[v])) {
      return invalid("warp error field: value " + std::to_string(v) + " is " + std::to_string(f.local[v]) +
                     ", not a finite distance ≥ 0");
    }
  }
  const glm::dvec3 size = f.box.size();
  if (!(size.x >= 0.0 && size.y >= 0.0 && size.z >= 0.0)) return invalid("warp error field: box.hi < box.lo");
  return {};
}

}  // namespace

double WarpErrorField::at(const glm::dvec3& p) const {
  // Nearest lattice sample, computed as warp::measureError picks the voxel of its samples.
  const glm::dvec3 spacing = box.size() / glm::dvec3(nx - 1, ny - 1, nz - 1);
  const int n[3] = {nx, ny, nz};
  int idx[3];
  for (int a = 0; a < 3; ++a) {
    const double t = spacing[a] > 0.0 ? (p[a] - box.lo[a]) / spacing[a] : 0.0;
    // Clamp before rounding: a far point's coordinate would overflow lround.
    idx[a] = static_cast<int>(std::lround(std::clamp(t, 0.0, static_cast<double>(n[a] - 1))));
  }
  return static_cast<double>(
      local[static_cast<std::size_t>(idx[0]) +
            static_cast<std::size_t>(nx) *
                (static_cast<std::size_t>(idx[1]) + static_cast<std::size_t>(ny) * static_cast<std::size_t>(idx[2]))]);
}

glm::dvec3 scalarGradient(const grid::Zone& zone, std::span<const float> scalars, std::int64_t i, std::int64_t j,
                          std::int64_t k, const glm::dvec3& uvw) {
  const grid::Dims& d = zone.dims();
  double s[8];
  for (int c = 0; c < 8; ++c) {
    s[c] = static_cast<double>(
        scalars[static_cast<std::size_t>(d.index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)))]);
  }
  // Each partial derivative is the bilinear interpolation of the 4 edge differences along its
  // axis, in interpolateScalar's lerp form: equal differences give exactly that difference.
  const double u = uvw.x, v = uvw.y, w = uvw.z;
  const glm::dvec3 g(lerp(lerp(s[1] - s[0], s[3] - s[2], v), lerp(s[5] - s[4], s[7] - s[6], v), w),
                     lerp(lerp(s[2] - s[0], s[3] - s[1], u), lerp(s[6] - s[4], s[7] - s[5], u), w),
                     lerp(lerp(s[4] - s[0], s[5] - s[1], u), lerp(s[6] - s[2], s[7] - s[3], u), v));
  const warp::CellCorners corners = warp::cellCorners(zone, i, j, k);
  const double tiny = 1e-14 * corners.size * corners.size * corners.size;
  glm::dmat3 J = warp::jacobianAt(corners, uvw);
  if (!(std::abs(glm::determinant(J)) > tiny)) J = warp::jacobianAt(corners, glm::dvec3(0.5));
  if (!(std::abs(glm::determinant(J)) > tiny)) return glm::dvec3(0.0);  // a collapsed cell: nothing is located in it
  // dS/du_a = ∇S · ∂X/∂u_a, i.e. J^T ∇S = ∇_uvw S.
  return glm::inverse(glm::transpose(J)) * g;
}

TransferSlopes transferSlopes(const TransferFunction& tf, double value) {
  TransferSlopes out;
  if (std::isnan(value) || tf.color.empty() || tf.opacity.empty()) return out;
  double chain = 1.0;
  double x = value;
  if (tf.mapping == Mapping::Log) {
    if (!(value > 0.0)) return out;  // evaluate() holds the first point's entry there: constant
    x = std::log10(value);
    chain = 1.0 / (value * std::log(10.0));
  }
  out.alpha = chain * listSlope(tf.opacity, tf.mapping, x, [](const OpacityPoint& p) { return p.alpha; });
  const double r = listSlope(tf.color, tf.mapping, x, [](const ColorPoint& p) { return p.r; });
  const double g = listSlope(tf.color, tf.mapping, x, [](const ColorPoint& p) { return p.g; });
  const double b = listSlope(tf.color, tf.mapping, x, [](const ColorPoint& p) { return p.b; });
  out.color = chain * std::max({r, g, b});
  return out;
}

double correctOpacityDerivative(double a, double h, double unitDistance) {
  const double r = h / unitDistance;
  if (a >= 1.0) return r < 1.0 ? std::numeric_limits<double>::infinity() : (r == 1.0 ? 1.0 : 0.0);
  // correctOpacity is 0 for a ≤ 0: the slope from above.
  return r * std::pow(1.0 - std::max(a, 0.0), r - 1.0);
}

Result<ReferenceImage> renderReference(const Scene& scene, std::span<const ReferenceZone> zones,
                                       const ReferenceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (zones.empty()) return invalid("reference renderer: no zones");
  grid::Aabb box = grid::Aabb::none();
  bool withBound = true;
  for (std::size_t z = 0; z < zones.size(); ++z) {
    const ReferenceZone& rz = zones[z];
    if (rz.locator == nullptr) return invalid("reference renderer: zone " + std::to_string(z) + " has no locator");
    const grid::Zone& zone = rz.locator->zone();
    const grid::Dims& dims = zone.dims();
    if (rz.scalars.size() != static_cast<std::size_t>(dims.nodes())) {
      return invalid("reference renderer: " + std::to_string(rz.scalars.size()) + " scalar values for zone '" +
                     zone.name() + "' of " + dims.toString() + " = " + std::to_string(dims.nodes()) + " nodes");
    }
    if (zones.size() > 1 && rz.ranks.size() != static_cast<std::size_t>(dims.cells())) {
      return invalid("reference renderer: " + std::to_string(rz.ranks.size()) + " cell ranks for zone '" + zone.name() +
                     "' of " + std::to_string(dims.cells()) + " cells");
    }
    if (rz.warpError) {
      if (auto ok = checkErrorField(*rz.warpError); !ok) return ok.error();
    } else {
      withBound = false;
    }
    box.extend(zone.bounds());
  }
  if (scene.width < 1 || scene.height < 1) {
    return invalid("scene.width × scene.height: " + std::to_string(scene.width) + "×" + std::to_string(scene.height) +
                   " must be at least 1×1");
  }
  const double h = scene.sampleDistance;
  const double unit = scene.opacityUnitDistance;
  if (!(h > 0.0) || !std::isfinite(h)) {
    return invalid("scene.sample_distance: " + std::to_string(h) +
                   " is not a positive distance (resolve the scene first: resolveScene)");
  }
  if (!(unit > 0.0) || !std::isfinite(unit)) {
    return invalid("scene.opacity_unit_distance: " + std::to_string(unit) +
                   " is not a positive distance (resolve the scene first: resolveScene)");
  }
  // The rest as every renderer checks it (this renderer draws the zones it is given: no indices).
  Scene checked = scene;
  checked.zone = 0;
  checked.zones.clear();
  checked.step = 0;
  if (auto ok = validateScene(checked, SceneLimits{}, box, 1, 1); !ok) return ok.error();

  const int width = scene.width, height = scene.height;
  ReferenceImage out;
  out.image = image::Image::blank(width, height);
  if (withBound) out.bound.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0f);
  const RayFrame frame = makeRayFrame(scene.camera, width, height);
  const TransferFunction& tf = scene.transfer;
  std::vector<RowStats> rows(static_cast<std::size_t>(height));

  parallelFor(height, options.threads, [&](std::int64_t row) {
    const int y = static_cast<int>(row);
    RowStats& st = rows[static_cast<std::size_t>(row)];
    std::vector<PointLocator::Hint> hints(zones.size());
    for (int x = 0; x < width; ++x) {
      const Ray ray = pixelRay(frame, x, y);
      Accumulator acc;
      double bound = 0.0;
      double tNear = 0.0, tFar = 0.0;
      if (intersectBox(ray, box, tNear, tFar)) {
        const SampleRange range = samplesOnRay(tNear, tFar, h);
        std::fill(hints.begin(), hints.end(), PointLocator::Hint{});
        bool prevInside = false;  // the sample before `first` lies beyond the box
        std::size_t prevZone = 0;
        double prevEdge = 0.0;  // the previous inside sample's boundary term
        std::int64_t k = range.first;
        bool terminated = false;
        for (; k < range.end; ++k) {
          const double t = (static_cast<double>(k) + 0.5) * h;
          const glm::dvec3 p = ray.origin + t * ray.dir;
          ++st.samples;
          // The zone that holds p by the overlap rule.
          PointLocator::Hit hit;
          std::size_t zone = 0;
          float bestRank = std::numeric_limits<float>::infinity();
          for (std::size_t z = 0; z < zones.size(); ++z) {
            const PointLocator::Hit h2 = zones[z].locator->locate(p, hints[z]);
            st.walk += h2.walked;
            st.buckets += h2.searchedBuckets;
            if (!h2.inside) continue;
            if (zones.size() == 1) {
              hit = h2;
              break;
            }
            const grid::Dims& d = zones[z].locator->zone().dims();
            const float rank = zones[z].ranks[static_cast<std::size_t>(h2.i + (d.ni - 1) * (h2.j + (d.nj - 1) * h2.k))];
            if (rank < bestRank) {
              bestRank = rank;
              hit = h2;
              zone = z;
            }
          }
          if (!hit.inside) {
            if (withBound && prevInside) bound += prevEdge;  // inside → outside
            prevInside = false;
            continue;
          }
          ++st.inside;
          const ReferenceZone& rz = zones[zone];
          const grid::Zone& g = rz.locator->zone();
          const double value = grid::interpolateScalar(g.dims(), rz.scalars.data(), hit.str);
          const glm::dvec4 c = evaluate(tf, value);
          const double alpha = correctOpacity(c.a, h, unit);
          if (withBound) {
            const double e = rz.warpError->at(p);
            const double T = 1.0 - acc.alpha;
            const double edge = T * alpha * std::min(1.0, e / h);
            if (!prevInside) {
              bound += edge;  // outside → inside, or the first sample in the box
            } else if (prevZone != zone) {
              bound += prevEdge + edge;  // a zone interface: either side may flip
            }
            prevEdge = edge;
            const double dv = glm::length(scalarGradient(g, rz.scalars, hit.i, hit.j, hit.k, hit.uvw)) * e;
            const TransferSlopes s = transferSlopes(tf, value);
            const double da = s.alpha * dv;  // 0 × ∞ must not turn a flat opacity into NaN below
            const double dAlpha = da > 0.0 ? std::min(1.0, correctOpacityDerivative(c.a, h, unit) * da) : 0.0;
            bound += T * (dAlpha + alpha * s.color * dv);
          }
          prevInside = true;
          prevZone = zone;
          // Shading: the exact physical gradient of the trilinear scalar in the located cell.
          const glm::dvec3 rgb =
              scene.shading && alpha > 0.0
                  ? headlit(glm::dvec3(c), scalarGradient(g, rz.scalars, hit.i, hit.j, hit.k, hit.uvw), -ray.dir)
                  : glm::dvec3(c);
          acc.add(rgb, alpha);
          if (acc.done()) {
            terminated = true;
            break;
          }
        }
        // The last sample looked at was inside and its successor lies beyond the box.
        if (withBound && prevInside && (!terminated || k + 1 == range.end)) bound += prevEdge;
      }
      const glm::dvec4 px = acc.over(backgroundAt(scene, y));
      std::uint8_t* dst = out.image.pixel(x, y);
      for (int ch = 0; ch < 4; ++ch) dst[ch] = image::toUnorm8(px[ch]);
      if (withBound) {
        out.bound[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] =
            static_cast<float>(bound);
      }
    }
  });

  for (const RowStats& st : rows) {
    out.stats.samples += st.samples;
    out.stats.insideSamples += st.inside;
    out.stats.walkHits += st.walk;
    out.stats.bucketQueries += st.buckets;
  }
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Result<ReferenceImage> renderReference(const Scene& scene, const PointLocator& locator, std::span<const float> scalars,
                                       const ReferenceOptions& options) {
  const ReferenceZone zone{&locator, scalars, {}, options.warpError};
  return renderReference(scene, std::span<const ReferenceZone>(&zone, 1), options);
}

Result<ReferenceImage> renderReference(const Scene& scene, const grid::Zone& zone, std::span<const float> scalars,
                                       const ReferenceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  auto locator = PointLocator::build(zone, options.threads);
  if (!locator) return locator.error();
  auto out = renderReference(scene, *locator, scalars, options);
  if (out) out->stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace warpvis::render
