#include <warpvis/grid/Synthetic.h>

#include <algorithm>
#include <cmath>

namespace warpvis::grid {
namespace {

// Fraction along a geometrically stretched axis of n nodes: spacings grow by `ratio` each step.
double stretched(double index, std::int64_t n, double ratio) {
  const double last = static_cast<double>(n - 1);
  if (std::abs(ratio - 1.0) < 1e-12) return index / last;
  return (std::pow(ratio, index) - 1.0) / (std::pow(ratio, last) - 1.0);
}

template <class PointFn>
Result<Zone> buildZone(std::string name, const Dims& d, PointFn&& point) {
  if (auto ok = validateDims(d, sizeof(glm::dvec3), std::int64_t{1} << 36, name); !ok) return ok.error();
  std::vector<glm::dvec3> coords(static_cast<size_t>(d.nodes()));
  for (std::int64_t k = 0; k < d.nk; ++k)
    for (std::int64_t j = 0; j < d.nj; ++j)
      for (std::int64_t i = 0; i < d.ni; ++i)
        coords[static_cast<size_t>(d.index(i, j, k))] =
            point(glm::dvec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)));
  return Zone::create(std::move(name), d, std::move(coords));
}

}  // namespace

glm::dvec3 shellSectorPoint(const ShellSectorParams& p, const glm::dvec3& str) {
  const double phi = p.phiMin + (p.phiMax - p.phiMin) * str.x / static_cast<double>(p.dims.ni - 1);
  const double theta = p.thetaMin + (p.thetaMax - p.thetaMin) * str.y / static_cast<double>(p.dims.nj - 1);
  const double radius = p.innerRadius + (p.outerRadius - p.innerRadius) * stretched(str.z, p.dims.nk, p.radialRatio);
  return radius * glm::dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
}

Result<Zone> makeShellSector(const ShellSectorParams& p) {
  if (!(p.innerRadius > 0.0) || !(p.outerRadius > p.innerRadius) || !(p.radialRatio > 0.0) || !(p.phiMax > p.phiMin) ||
      !(p.thetaMax > p.thetaMin) || p.thetaMin < 0.0 || p.thetaMax > 3.15) {
    return makeError(ErrorCode::InvalidArgument,
                     "shell sector: need 0 < innerRadius < outerRadius, radialRatio > 0, phiMin < phiMax and "
                     "0 <= thetaMin < thetaMax <= pi");
  }
  return buildZone("shell-sector", p.dims, [&](const glm::dvec3& str) { return shellSectorPoint(p, str); });
}

Result<Zone> makeShearedBox(const ShearedBoxParams& p) {
  return buildZone("sheared-box", p.dims, [&](const glm::dvec3& str) {
    glm::dvec3 q = p.origin + str * p.spacing;
    q.x += p.shearXY * (q.y - p.origin.y) + p.shearXZ * (q.z - p.origin.z);
    return q;
  });
}

Result<Zone> makeTaperedCylinder(const TaperedCylinderParams& p) {
  if (!(p.baseRadius > 0.0) || !(p.tipRadius > 0.0) || !(p.outerRadius > std::max(p.baseRadius, p.tipRadius)) ||
      !(p.length > 0.0) || !(p.radialRatio > 0.0)) {
    return makeError(ErrorCode::InvalidArgument,
                     "tapered cylinder: need radii > 0, outerRadius above both, length > 0, radialRatio > 0");
  }
  constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
  return buildZone("tapered-cylinder", p.dims, [&](const glm::dvec3& str) {
    const double zf = str.z / static_cast<double>(p.dims.nk - 1);
    const double wall = p.baseRadius + (p.tipRadius - p.baseRadius) * zf;
    const double r = wall + (p.outerRadius - wall) * stretched(str.y, p.dims.nj, p.radialRatio);
    // The last i repeats the first exactly (not merely within rounding): the seam is closed.
    const double a =
        str.x >= static_cast<double>(p.dims.ni - 1) ? 0.0 : kTwoPi * str.x / static_cast<double>(p.dims.ni - 1);
    return glm::dvec3(r * std::cos(a), r * std::sin(a), p.length * zf);
  });
}

Result<Zone> makeWallBounded(const WallBoundedParams& p) {
  if (!(p.lengthX > 0.0) || !(p.widthY > 0.0) || !(p.height > p.bumpHeight) || !(p.bumpWidth > 0.0) ||
      !(p.firstSpacing > 0.0) || !(p.firstSpacing < p.height - p.bumpHeight)) {
    return makeError(ErrorCode::InvalidArgument,
                     "wall-bounded grid: need positive sizes, height above the bump and firstSpacing below the gap");
  }
  // The clustering ratio q whose first step, over the smallest gap (above the bump), is
  // firstSpacing: solve gap · (q - 1) / (q^(n-1) - 1) = firstSpacing by bisection.
  const double gap = p.height - p.bumpHeight;
  const double steps = static_cast<double>(p.dims.nk - 1);
  double lo = 1.0 + 1e-12, hi = 2.0;
  auto first = [&](double q) { return gap * (q - 1.0) / (std::pow(q, steps) - 1.0); };
  const bool uniformEnough = gap / steps <= p.firstSpacing;
  while (!uniformEnough && first(hi) > p.firstSpacing) hi *= 2.0;
  for (int it = 0; it < 200 && !uniformEnough; ++it) {
    const double mid = 0.5 * (lo + hi);
    (first(mid) > p.firstSpacing ? lo : hi) = mid;
  }
  const double ratio = uniformEnough ? 1.0 : 0.5 * (lo + hi);
  return buildZone("wall-bounded", p.dims, [&](const glm::dvec3& str) {
    const double x = -0.35 * p.lengthX + p.lengthX * str.x / static_cast<double>(p.dims.ni - 1);
    const double y = p.widthY * str.y / static_cast<double>(p.dims.nj - 1);
    const double wall = p.bumpHeight * std::exp(-(x * x + y * y) / (p.bumpWidth * p.bumpWidth));
    return glm::dvec3(x, y, wall + (p.height - wall) * stretched(str.z, p.dims.nk, ratio));
  });
}

double TravellingWake::value(const glm::dvec3& p, double time) const {
  const double dz = p.z - zCentre;
  return std::sin(wavenumber * (p.x - speed * time)) * std::cos(0.5 * wavenumber * p.y) *
         std::exp(-(p.y * p.y + dz * dz) / (2.0 * width * width));
}

std::vector<float> TravellingWake::sample(const Zone& zone, double time) const {
  std::vector<float> out(zone.coords().size());
  for (size_t n = 0; n < out.size(); ++n) out[n] = static_cast<float>(value(zone.coords()[n], time));
  return out;
}

OrbitingBlobs OrbitingBlobs::demo() {
  OrbitingBlobs f;
  f.blobs = {
      {1.0, 0.45, 2.2, 0.9, 0.0, 0.4},
      {0.7, 0.30, 1.6, -1.4, 2.0, -0.6},
      {0.5, 0.60, 3.0, 0.5, 4.0, 0.0},
  };
  return f;
}

double OrbitingBlobs::value(const glm::dvec3& p, double time) const {
  double sum = 0.0;
  for (const Blob& b : blobs) {
    const double a = b.angularVelocity * time + b.phase;
    const glm::dvec3 c(b.orbitRadius * std::cos(a), b.orbitRadius * std::sin(a), b.z);
    const glm::dvec3 d = p - c;
    sum += b.amplitude * std::exp(-(d.x * d.x + d.y * d.y + d.z * d.z) / (2.0 * b.sigma * b.sigma));
  }
  return sum;
}

std::vector<float> OrbitingBlobs::sample(const Zone& zone, double time) const {
  std::vector<float> out(zone.coords().size());
  for (size_t n = 0; n < out.size(); ++n) out[n] = static_cast<float>(value(zone.coords()[n], time));
  return out;
}

}  // namespace warpvis::grid
