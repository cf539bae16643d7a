#pragma once
// Synthetic grids with known geometry and time-varying scalars with a closed form, for tests,
// benchmarks and the demo dataset.

#include <warpvis/grid/CurvilinearGrid.h>

#include <glm/vec3.hpp>

#include <vector>

namespace warpvis::grid {

// A sector of a spherical shell, the astrophysics case of the paper (KDPhrd, 192×192×64):
// i runs in azimuth φ, j in polar angle θ, k in radius with geometric stretching (each radial
// spacing `radialRatio` times the previous one), so cells are thin near the inner sphere.
struct ShellSectorParams {
  Dims dims{192, 192, 64};
  double innerRadius = 1.0;
  double outerRadius = 4.0;
  double radialRatio = 1.04;
  double phiMin = 0.0, phiMax = 1.5 * 3.14159265358979323846;        // azimuth, radians
  double thetaMin = 0.35, thetaMax = 3.14159265358979323846 - 0.35;  // polar, radians
};
Result<Zone> makeShellSector(const ShellSectorParams& params);

// The exact physical position of grid coordinate (s,t,r) of the shell sector (the analytic map,
// of which the grid's trilinear map is an approximation).
glm::dvec3 shellSectorPoint(const ShellSectorParams& params, const glm::dvec3& str);

// A box sheared in x by y and z: an affine map, so trilinear interpolation reproduces it exactly.
struct ShearedBoxParams {
  Dims dims{32, 24, 16};
  glm::dvec3 origin{0.0};
  glm::dvec3 spacing{1.0, 1.0, 1.0};
  double shearXY = 0.3;  // x += shearXY · y
  double shearXZ = 0.1;  // x += shearXZ · z
};
Result<Zone> makeShearedBox(const ShearedBoxParams& params);

// An O-grid around a tapered cylinder (the paper's Tapered Cylinder case, 64×64×32): i runs
// around the cylinder and closes on itself (node i = ni-1 coincides with i = 0: the O-grid seam
// of the paper's §5.3), j runs outward from the wall with geometric stretching, k along the
// axis while the cylinder's radius shrinks linearly from baseRadius to tipRadius.
struct TaperedCylinderParams {
  Dims dims{64, 64, 32};
  double baseRadius = 1.0, tipRadius = 0.5;
  double outerRadius = 12.0;
  double length = 16.0;
  double radialRatio = 1.08;
};
Result<Zone> makeTaperedCylinder(const TaperedCylinderParams& params);

// A wall-bounded grid in the manner of the Blunt Fin: a plate at z = 0 with a smooth bump
// (height bumpHeight, width bumpWidth) at the origin; k runs from the wall to z = height with
// geometric clustering so the first cell is firstSpacing thick. A small firstSpacing gives
// boundary-layer cells of extreme aspect ratio (1e6 with the defaults' spacing 1e-6 on a 1-wide
// cell).
struct WallBoundedParams {
  Dims dims{40, 32, 32};
  double lengthX = 22.0, widthY = 8.6, height = 5.9;
  double bumpHeight = 1.0, bumpWidth = 2.0;
  double firstSpacing = 1e-3;
};
Result<Zone> makeWallBounded(const WallBoundedParams& params);

// A travelling wave pattern shed downstream (+x) of a body at the origin, a closed-form stand-in
// for an unsteady wake: f(p, t) = sin(k (x - U t)) · cos(k y / 2) · exp(-(y² + (z - zc)²) / (2 w²)).
struct TravellingWake {
  double wavenumber = 1.2, speed = 2.0, width = 2.5, zCentre = 8.0;
  double value(const glm::dvec3& p, double time) const;
  std::vector<float> sample(const Zone& zone, double time) const;
};

// Gaussian blobs that orbit the z axis: f(p, t) = Σ_m a_m exp(-|p - c_m(t)|² / (2 σ_m²)) with
// c_m(t) = (R_m cos(ω_m t + φ_m), R_m sin(ω_m t + φ_m), z_m). A closed form for exact checks.
struct OrbitingBlobs {
  struct Blob {
    double amplitude, sigma, orbitRadius, angularVelocity, phase, z;
  };
  std::vector<Blob> blobs;

  static OrbitingBlobs demo();  // three blobs that cross the shell sector
  double value(const glm::dvec3& p, double time) const;
  // The field at every node of `zone` (i fastest), as float32 as renderers upload it.
  std::vector<float> sample(const Zone& zone, double time) const;
};

}  // namespace warpvis::grid
