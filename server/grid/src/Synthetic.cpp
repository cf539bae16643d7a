#include <warpvis/grid/Synthetic.h>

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
