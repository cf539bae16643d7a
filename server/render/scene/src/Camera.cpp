#include <warpvis/render/Camera.h>

#include "Format.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <string>

namespace warpvis::render {
namespace {

using detail::num;

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string str(const glm::dvec3& v) {
  return "[" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + "]";
}

// Below this sine of the angle between view up and the view direction the right vector is
// mostly rounding noise: the camera's roll is then undefined, so it is refused.
constexpr double kMinUpSine = 1e-6;

double upSine(const glm::dvec3& forward, const glm::dvec3& viewUp) {
  const double upLen = glm::length(viewUp);
  if (!(upLen > 0.0) || !std::isfinite(upLen)) return 0.0;
  return glm::length(glm::cross(forward, viewUp / upLen));
}

// A view up usable with `forward` (unit): `viewUp` itself when it is not (nearly) parallel,
// else the coordinate axis least aligned with `forward`, made orthogonal to it. fitCamera
// returns a Camera, not a Result, so it must produce valid rays for any direction, including
// orbitDirection(az, ±90) with view up +y.
glm::dvec3 usableUp(const glm::dvec3& forward, const glm::dvec3& viewUp) {
  if (upSine(forward, viewUp) >= kMinUpSine) return viewUp;
  glm::dvec3 axis{1.0, 0.0, 0.0};
  const glm::dvec3 a = glm::abs(forward);
  if (a.y <= a.x && a.y <= a.z) {
    axis = {0.0, 1.0, 0.0};
  } else if (a.z <= a.x && a.z <= a.y) {
    axis = {0.0, 0.0, 1.0};
  }
  return glm::normalize(axis - glm::dot(axis, forward) * forward);
}

}  // namespace

const char* toString(Projection p) {
  switch (p) {
    case Projection::Perspective: return "perspective";
    case Projection::Orthographic: return "orthographic";
  }
  return "?";
}

Result<void> validateCamera(const Camera& camera) {
  if (!finite(camera.position))
    return makeError(ErrorCode::InvalidArgument, "camera.position: " + str(camera.position) + " is not finite");
  if (!finite(camera.focalPoint))
    return makeError(ErrorCode::InvalidArgument, "camera.focal_point: " + str(camera.focalPoint) + " is not finite");
  if (!finite(camera.viewUp))
    return makeError(ErrorCode::InvalidArgument, "camera.view_up: " + str(camera.viewUp) + " is not finite");
  if (!std::isfinite(camera.viewAngle) || !(camera.viewAngle > 0.0) || !(camera.viewAngle < 180.0)) {
    return makeError(ErrorCode::InvalidArgument,
                     "camera.view_angle: " + num(camera.viewAngle) + " is outside (0, 180) degrees");
  }
  if (!std::isfinite(camera.parallelScale) || !(camera.parallelScale > 0.0)) {
    return makeError(ErrorCode::InvalidArgument,
                     "camera.parallel_scale: " + num(camera.parallelScale) + " is not a positive number");
  }
  const glm::dvec3 d = camera.focalPoint - camera.position;
  const double d2 = glm::dot(d, d);
  // DBL_MIN rather than 0: a squared length that underflowed would make normalize() divide by 0.
  if (!(d2 > DBL_MIN) || !std::isfinite(d2)) {
    return makeError(ErrorCode::InvalidArgument, "camera.focal_point: " + str(camera.focalPoint) +
                                                     " is (too close to) camera.position; no view direction");
  }
  if (upSine(d / std::sqrt(d2), camera.viewUp) < kMinUpSine) {
    return makeError(ErrorCode::InvalidArgument,
                     "camera.view_up: " + str(camera.viewUp) + " is zero or parallel to the view direction " + str(d));
  }
  return {};
}

Camera fitCamera(const grid::Aabb& box, const glm::dvec3& direction, const glm::dvec3& viewUp, double aspect,
                 Projection projection, double viewAngle, double fill) {
  // Out-of-range arguments fall back to neutral values so the result always defines rays.
  if (!(aspect > 0.0) || !std::isfinite(aspect)) aspect = 1.0;
  if (!(fill > 0.0) || !(fill <= 1.0)) fill = 1.0;
  if (!(viewAngle > 0.0) || !(viewAngle < 180.0)) viewAngle = 30.0;
  double radius = 0.5 * box.diagonal();
  if (!(radius > 0.0) || !std::isfinite(radius)) radius = 1.0;  // a point box: still a valid camera
  glm::dvec3 dir{0.0, 0.0, 1.0};
  if (finite(direction) && glm::dot(direction, direction) > DBL_MIN) dir = glm::normalize(direction);

  const double halfY = glm::radians(viewAngle) / 2.0;
  const double halfX = std::atan(std::tan(halfY) * aspect);
  const double distance = radius / std::sin(std::min(halfY, halfX)) / fill;

  Camera c;
  c.focalPoint = 0.5 * (box.lo + box.hi);
  c.position = c.focalPoint + dir * distance;
  c.viewUp = usableUp(-dir, viewUp);
  c.viewAngle = viewAngle;
  // The sphere must fit vertically (parallel scale) and horizontally (parallel scale · aspect).
  c.parallelScale = radius / fill / std::min(1.0, aspect);
  c.projection = projection;
  return c;
}

glm::dvec3 orbitDirection(double azimuthDeg, double elevationDeg) {
  const double az = glm::radians(azimuthDeg);
  const double el = glm::radians(elevationDeg);
  // +z rotated about +y by az (towards +x), then tilted towards +y by el.
  return {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
}

RayFrame makeRayFrame(const Camera& camera, int width, int height) {
  RayFrame f;
  f.width = width;
  f.height = height;
  f.orthographic = camera.projection == Projection::Orthographic;
  f.origin = camera.position;
  f.forward = glm::normalize(camera.focalPoint - camera.position);
  f.right = glm::normalize(glm::cross(f.forward, camera.viewUp));
  f.up = glm::cross(f.right, f.forward);
  const double aspect = static_cast<double>(width) / static_cast<double>(height);
  const double half = f.orthographic ? camera.parallelScale : std::tan(glm::radians(camera.viewAngle) / 2.0);
  f.stepRight = f.right * (half * aspect);
  f.stepUp = f.up * half;
  return f;
}

Ray pixelRay(const RayFrame& frame, int x, int y) {
  const double nx = 2.0 * (static_cast<double>(x) + 0.5) / static_cast<double>(frame.width) - 1.0;
  const double ny = 1.0 - 2.0 * (static_cast<double>(y) + 0.5) / static_cast<double>(frame.height);
  Ray r;
  if (frame.orthographic) {
    r.origin = frame.origin + nx * frame.stepRight + ny * frame.stepUp;
    r.dir = frame.forward;
  } else {
    r.origin = frame.origin;
    r.dir = glm::normalize(frame.forward + nx * frame.stepRight + ny * frame.stepUp);
  }
  return r;
}

bool intersectBox(const Ray& ray, const grid::Aabb& box, double& tNear, double& tFar) {
  double t0 = 0.0;  // clipped to t ≥ 0: nothing behind the origin is seen
  double t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double o = ray.origin[a];
    const double d = ray.dir[a];
    const double lo = box.lo[a];
    const double hi = box.hi[a];
    if (d == 0.0) {
      // Parallel to this slab: inside it for every t or never (1/0 would give inf·0 = NaN).
      if (!(o >= lo && o <= hi)) return false;
      continue;
    }
    double ta = (lo - o) / d;
    double tb = (hi - o) / d;
    if (ta > tb) std::swap(ta, tb);
    if (std::isnan(ta) || std::isnan(tb)) return false;  // a NaN origin: no ray, not a silent hit
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 <= t1)) return false;
  tNear = t0;
  tFar = t1;
  return true;
}

SampleRange samplesOnRay(double tNear, double tFar, double h) {
  if (!(h > 0.0) || !std::isfinite(h) || !std::isfinite(tNear) || !std::isfinite(tFar) || !(tFar > tNear)) return {};
  // 2^53: every integer up to it is exact in a double, and its int64 conversion is defined.
  constexpr double kMax = 9007199254740992.0;
  const double first = std::clamp(std::ceil(tNear / h - 0.5), 0.0, kMax);  // t_k ≥ tNear
  const double end = std::clamp(std::ceil(tFar / h - 0.5), 0.0, kMax);     // t_k < tFar
  if (!(end > first)) return {};
  return {static_cast<std::int64_t>(first), static_cast<std::int64_t>(end)};
}

}  // namespace warpvis::render
