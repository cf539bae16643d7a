#pragma once
// The camera and the rays it casts, in ParaView/VTK's conventions (position, focal point, view
// up, vertical view angle in degrees; orthographic: parallel scale = half the viewport height
// in world units), so a user can put the same camera into ParaView and compare.
//
// Every renderer (the GPU shaders and the CPU reference) casts the same ray through the centre
// of each pixel and places samples at the same positions, so their images differ only in how
// a sample's scalar value is found. The definitions here are that contract:
//
//   pixel (x, y), row y = 0 at the top of the image (PNG order), centre (x + 0.5, y + 0.5);
//   nx = 2 (x + 0.5) / W - 1,  ny = 1 - 2 (y + 0.5) / H;
//   perspective:  origin = position,  dir = normalize(forward + nx·R + ny·U),
//                 R = right · tan(angle/2) · W/H,  U = up · tan(angle/2);
//   orthographic: origin = position + nx·right·scale·W/H + ny·up·scale,  dir = forward;
//   forward = normalize(focal - position), right = normalize(forward × viewUp),
//   up = right × forward (view up made orthogonal).
//
// Ray samples (see samplesOnRay): t_k = (k + 0.5)·h for integer k ≥ 0 with tNear ≤ t_k < tFar,
// where [tNear, tFar] is the ray's intersection with the volume's box, clipped to t ≥ 0, and h
// the scene's sample distance. Anchoring the samples to the ray origin rather than to the box
// entry keeps them where they are when the box changes, and is what both renderers do.

#include <warpvis/core/Result.h>
#include <warpvis/grid/CurvilinearGrid.h>

#include <glm/vec3.hpp>

#include <cstdint>

namespace warpvis::render {

enum class Projection { Perspective, Orthographic };
const char* toString(Projection p);

struct Camera {
  glm::dvec3 position{0.0, 0.0, 1.0};
  glm::dvec3 focalPoint{0.0};
  glm::dvec3 viewUp{0.0, 1.0, 0.0};
  double viewAngle = 30.0;     // vertical, degrees, perspective only (VTK's default)
  double parallelScale = 1.0;  // half the viewport height in world units, orthographic only
  Projection projection = Projection::Perspective;
  bool operator==(const Camera&) const = default;
};

// Fails naming the field when the camera cannot define rays: a non-finite value, position equal
// to the focal point, view up parallel to the view direction, view angle outside (0, 180),
// parallel scale not positive.
Result<void> validateCamera(const Camera& camera);

// A camera looking at the box centre from `direction` (focal point → camera, need not be unit),
// far enough that the box's bounding sphere fills `fill` (0..1] of the smaller of the vertical
// and horizontal view extents. Orthographic: the parallel scale does the same.
Camera fitCamera(const grid::Aabb& box, const glm::dvec3& direction, const glm::dvec3& viewUp, double aspect,
                 Projection projection = Projection::Perspective, double viewAngle = 30.0, double fill = 1.0);

// Direction from azimuth (about the view-up axis, degrees) and elevation (degrees above the
// plane normal to view up) relative to a base direction +z, view up +y: what VTK's
// Azimuth()/Elevation() do to a camera at +z. Used by the CLI's `--view AZ,EL`.
glm::dvec3 orbitDirection(double azimuthDeg, double elevationDeg);

// The orthonormal frame and the per-pixel ray constants of one image.
struct RayFrame {
  glm::dvec3 origin{0.0};  // camera position
  glm::dvec3 forward{0.0, 0.0, -1.0}, right{1.0, 0.0, 0.0}, up{0.0, 1.0, 0.0};
  glm::dvec3 stepRight{0.0}, stepUp{0.0};  // R and U above (perspective) or right·scale·W/H, up·scale (ortho)
  bool orthographic = false;
  int width = 1, height = 1;
};

RayFrame makeRayFrame(const Camera& camera, int width, int height);

struct Ray {
  glm::dvec3 origin{0.0};
  glm::dvec3 dir{0.0, 0.0, -1.0};  // unit length
};

// The ray through the centre of pixel (x, y), row 0 at the top.
Ray pixelRay(const RayFrame& frame, int x, int y);

// Slab intersection of a ray with a box, clipped to t ≥ 0; false when it misses.
bool intersectBox(const Ray& ray, const grid::Aabb& box, double& tNear, double& tFar);

// The sample indices k of a ray: first ≤ k < end, t_k = (k + 0.5)·h (none when end ≤ first).
struct SampleRange {
  std::int64_t first = 0, end = 0;
};
SampleRange samplesOnRay(double tNear, double tFar, double h);

}  // namespace warpvis::render
