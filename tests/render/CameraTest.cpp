#include <warpvis/render/Camera.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec2.hpp>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace warpvis::render {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Camera oblique(Projection projection) {
  Camera c;
  c.position = {1.0, 2.0, 3.0};
  c.focalPoint = {-2.0, 0.5, 1.0};
  c.viewUp = {0.0, 0.0, 1.0};
  c.viewAngle = 40.0;
  c.parallelScale = 1.75;
  c.projection = projection;
  return c;
}

double angleBetween(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

std::string errorOf(const Result<void>& r) {
  return r ? std::string() : r.error().message;
}

TEST(CameraTest, CentrePixelRayOfAnOddImagePointsAtTheFocalPoint) {
  for (Projection p : {Projection::Perspective, Projection::Orthographic}) {
    const Camera c = oblique(p);
    ASSERT_TRUE(validateCamera(c));
    const RayFrame f = makeRayFrame(c, 101, 51);
    const Ray r = pixelRay(f, 50, 25);  // nx = ny = 0 exactly
    const double dist = glm::length(c.focalPoint - c.position);
    const glm::dvec3 hit = r.origin + r.dir * dist;
    EXPECT_LT(glm::length(hit - c.focalPoint), 1e-14 * dist) << toString(p);
    EXPECT_NEAR(glm::length(r.dir), 1.0, 1e-15);
  }
}

TEST(CameraTest, FrameIsOrthonormalWithViewUpMadeOrthogonal) {
  Camera c = oblique(Projection::Perspective);
  c.viewUp = {0.3, 0.2, 1.0};  // not orthogonal to the view direction
  const RayFrame f = makeRayFrame(c, 64, 48);
  EXPECT_NEAR(glm::length(f.forward), 1.0, 1e-15);
  EXPECT_NEAR(glm::length(f.right), 1.0, 1e-15);
  EXPECT_NEAR(glm::length(f.up), 1.0, 1e-15);
  EXPECT_NEAR(glm::dot(f.forward, f.right), 0.0, 1e-15);
  EXPECT_NEAR(glm::dot(f.forward, f.up), 0.0, 1e-15);
  EXPECT_NEAR(glm::dot(f.right, f.up), 0.0, 1e-15);
  EXPECT_GT(glm::dot(f.up, c.viewUp), 0.0);
  // Right-handed: right × up = -forward (the camera looks down its -z).
  EXPECT_LT(glm::length(glm::cross(f.right, f.up) + f.forward), 1e-15);
}

TEST(CameraTest, EdgeAndCornerRaysMakeTheViewAngle) {
  const Camera c = oblique(Projection::Perspective);
  const int w = 81, h = 41;  // odd: a centre row and column exist
  const RayFrame f = makeRayFrame(c, w, h);
  const double t = std::tan(glm::radians(c.viewAngle) / 2.0);
  const double aspect = double(w) / double(h);
  // Pixel centres sit half a pixel inside the image edge, where n = ±(1 - 1/N).
  const double ey = 1.0 - 1.0 / h, ex = 1.0 - 1.0 / w;

  const Ray top = pixelRay(f, w / 2, 0);
  const Ray bottom = pixelRay(f, w / 2, h - 1);
  EXPECT_NEAR(angleBetween(top.dir, f.forward), std::atan(ey * t), 1e-14);
  EXPECT_NEAR(angleBetween(top.dir, bottom.dir), 2.0 * std::atan(ey * t), 1e-14);
  EXPECT_GT(glm::dot(top.dir, f.up), 0.0);  // row 0 is the top
  EXPECT_NEAR(glm::dot(top.dir, f.right), 0.0, 1e-15);

  const Ray right = pixelRay(f, w - 1, h / 2);
  EXPECT_NEAR(angleBetween(right.dir, f.forward), std::atan(ex * t * aspect), 1e-14);
  EXPECT_GT(glm::dot(right.dir, f.right), 0.0);

  const Ray corner = pixelRay(f, 0, 0);  // top left
  EXPECT_NEAR(angleBetween(corner.dir, f.forward), std::atan(t * std::hypot(ex * aspect, ey)), 1e-14);
  EXPECT_LT(glm::dot(corner.dir, f.right), 0.0);
  EXPECT_GT(glm::dot(corner.dir, f.up), 0.0);

  // As the pixels shrink, the top and bottom edge rays approach the full view angle.
  const RayFrame fine = makeRayFrame(c, 3, 100001);
  const double full = angleBetween(pixelRay(fine, 1, 0).dir, pixelRay(fine, 1, 100000).dir);
  EXPECT_NEAR(full, glm::radians(c.viewAngle), 1e-4);
}

TEST(CameraTest, OrthographicRaysAreParallelAndSpanTheParallelScale) {
  const Camera c = oblique(Projection::Orthographic);
  const int w = 30, h = 20;
  const RayFrame f = makeRayFrame(c, w, h);
  EXPECT_TRUE(f.orthographic);
  for (int y = 0; y < h; y += 7) {
    for (int x = 0; x < w; x += 5) {
      const Ray r = pixelRay(f, x, y);
      EXPECT_LT(glm::length(r.dir - f.forward), 1e-15);
      EXPECT_NEAR(glm::dot(r.origin - c.position, f.forward), 0.0, 1e-14);  // origins in the camera plane
    }
  }
  const Ray topLeft = pixelRay(f, 0, 0);
  const Ray bottomRight = pixelRay(f, w - 1, h - 1);
  const glm::dvec3 span = bottomRight.origin - topLeft.origin;
  // Pixel centres: the full extents (2·scale·W/H, 2·scale) less one pixel.
  EXPECT_NEAR(glm::dot(span, f.right), 2.0 * c.parallelScale * w / h * (1.0 - 1.0 / w), 1e-13);
  EXPECT_NEAR(glm::dot(span, f.up), -2.0 * c.parallelScale * (1.0 - 1.0 / h), 1e-13);
}

TEST(CameraTest, IntersectBoxAlongAndAcrossAxes) {
  const grid::Aabb box{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};
  double t0 = -1.0, t1 = -1.0;
  ASSERT_TRUE(intersectBox({{-1.0, 0.5, 0.5}, {1.0, 0.0, 0.0}}, box, t0, t1));
  EXPECT_EQ(t0, 1.0);
  EXPECT_EQ(t1, 2.0);
  ASSERT_TRUE(intersectBox({{2.0, 0.25, 0.75}, {-1.0, 0.0, 0.0}}, box, t0, t1));
  EXPECT_EQ(t0, 1.0);
  EXPECT_EQ(t1, 2.0);
  // Origin inside: clipped to t = 0.
  ASSERT_TRUE(intersectBox({{0.5, 0.5, 0.5}, {0.0, 0.0, 1.0}}, box, t0, t1));
  EXPECT_EQ(t0, 0.0);
  EXPECT_EQ(t1, 0.5);
  // The box behind the origin is not hit.
  EXPECT_FALSE(intersectBox({{2.0, 0.5, 0.5}, {1.0, 0.0, 0.0}}, box, t0, t1));
  // Parallel to a slab: outside it misses, inside or on its face hits.
  EXPECT_FALSE(intersectBox({{-1.0, 1.5, 0.5}, {1.0, 0.0, 0.0}}, box, t0, t1));
  EXPECT_FALSE(intersectBox({{-1.0, 0.5, -0.001}, {1.0, 0.0, 0.0}}, box, t0, t1));
  ASSERT_TRUE(intersectBox({{-1.0, 1.0, 0.0}, {1.0, 0.0, 0.0}}, box, t0, t1));
  EXPECT_EQ(t0, 1.0);
  EXPECT_EQ(t1, 2.0);
  // Diagonal through two corners.
  const glm::dvec3 d = glm::normalize(glm::dvec3(1.0));
  ASSERT_TRUE(intersectBox({{-1.0, -1.0, -1.0}, d}, box, t0, t1));
  EXPECT_NEAR(t0, std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(t1, 2.0 * std::sqrt(3.0), 1e-15);
  // Passing beside the box.
  EXPECT_FALSE(intersectBox({{-1.0, 1.5, 0.5}, glm::normalize(glm::dvec3(1.0, 0.1, 0.0))}, box, t0, t1));
  // A NaN origin is a miss, not a hit.
  EXPECT_FALSE(intersectBox({{kNaN, 0.5, 0.5}, {1.0, 0.0, 0.0}}, box, t0, t1));
  EXPECT_FALSE(intersectBox({{kNaN, 0.5, 0.5}, {0.0, 1.0, 0.0}}, box, t0, t1));
}

TEST(CameraTest, SamplesOnRayHandComputed) {
  // h = 0.5: t_k = 0.25, 0.75, 1.25, ...
  SampleRange s = samplesOnRay(0.1, 1.0, 0.5);
  EXPECT_EQ(s.first, 0);
  EXPECT_EQ(s.end, 2);
  // A boundary exactly at a sample: tNear ≤ t_k includes it, t_k < tFar excludes it.
  s = samplesOnRay(0.75, 1.25, 0.5);
  EXPECT_EQ(s.first, 1);
  EXPECT_EQ(s.end, 2);
  s = samplesOnRay(0.75, 1.2500001, 0.5);
  EXPECT_EQ(s.end, 3);
  s = samplesOnRay(0.7499999, 1.25, 0.5);
  EXPECT_EQ(s.first, 1);
  s = samplesOnRay(0.7500001, 1.25, 0.5);
  EXPECT_LE(s.end, s.first);  // no sample in (0.75, 1.25)
  s = samplesOnRay(0.7500001, 1.3, 0.5);
  EXPECT_EQ(s.first, 2);
  EXPECT_EQ(s.end, 3);
  // Segment between two samples: none.
  s = samplesOnRay(0.3, 0.7, 0.5);
  EXPECT_LE(s.end, s.first);
  // Negative tNear: samples start at k = 0.
  s = samplesOnRay(-3.0, 2.0, 0.25);
  EXPECT_EQ(s.first, 0);
  EXPECT_EQ(s.end, 8);  // t_7 = 1.875 < 2 ≤ t_8 = 2.125
  // Anchored at the ray origin, not at the entry.
  s = samplesOnRay(10.0, 11.0, 0.25);
  EXPECT_EQ(s.first, 40);  // t_40 = 10.125
  EXPECT_EQ(s.end, 44);    // t_43 = 10.875 < 11
}

TEST(CameraTest, SamplesOnRayGuardsBadInput) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [a, b, h] : std::array<std::array<double, 3>, 8>{{{0.0, 1.0, 0.0},
                                                                     {0.0, 1.0, -1.0},
                                                                     {0.0, 1.0, kNaN},
                                                                     {kNaN, 1.0, 0.1},
                                                                     {0.0, kNaN, 0.1},
                                                                     {0.0, inf, 0.1},
                                                                     {1.0, 1.0, 0.1},
                                                                     {2.0, 1.0, 0.1}}}) {
    const SampleRange s = samplesOnRay(a, b, h);
    EXPECT_LE(s.end, s.first) << a << " " << b << " " << h;
  }
  // Huge counts stay defined (no int64 overflow) and ordered.
  const SampleRange s = samplesOnRay(1.0, 1e300, 1e-300);
  EXPECT_GE(s.first, 0);
  EXPECT_GE(s.end, s.first);
  EXPECT_LE(s.end, std::int64_t{1} << 53);
}

TEST(CameraTest, SamplesOnRayMatchTheDefinition) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::uniform_real_distribution<double> uh(0.01, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    double a = u(rng) - 2.0, b = u(rng);
    if (a > b) std::swap(a, b);
    const double h = uh(rng);
    const SampleRange s = samplesOnRay(a, b, h);
    const auto t = [h](std::int64_t k) { return (double(k) + 0.5) * h; };
    if (s.end > s.first) {
      EXPECT_GE(t(s.first), a) << trial;
      EXPECT_TRUE(s.first == 0 || t(s.first - 1) < a) << trial;
      EXPECT_LT(t(s.end - 1), b) << trial;
      EXPECT_GE(t(s.end), b) << trial;
    } else {
      std::int64_t k = 0;  // the first sample at or after tNear lies at or after tFar
      while (t(k) < a) ++k;
      EXPECT_GE(t(k), b) << trial;
    }
  }
}

TEST(CameraTest, OrbitDirectionFollowsVtkAzimuthElevation) {
  const auto near = [](const glm::dvec3& a, const glm::dvec3& b) { return glm::length(a - b) < 1e-15; };
  EXPECT_TRUE(near(orbitDirection(0.0, 0.0), {0.0, 0.0, 1.0}));
  EXPECT_TRUE(near(orbitDirection(90.0, 0.0), {1.0, 0.0, 0.0}));  // positive azimuth: towards +x
  EXPECT_TRUE(near(orbitDirection(-90.0, 0.0), {-1.0, 0.0, 0.0}));
  EXPECT_TRUE(near(orbitDirection(180.0, 0.0), {0.0, 0.0, -1.0}));
  EXPECT_TRUE(near(orbitDirection(0.0, 90.0), {0.0, 1.0, 0.0}));  // positive elevation: towards +y
  const glm::dvec3 d = orbitDirection(45.0, 30.0);
  EXPECT_NEAR(glm::length(d), 1.0, 1e-15);
  EXPECT_NEAR(d.y, 0.5, 1e-15);
  EXPECT_NEAR(d.x, d.z, 1e-15);
  EXPECT_GT(d.x, 0.0);
}

// Where a point lands in normalized image coordinates ([-1, 1] inside the image).
glm::dvec2 project(const Camera& c, const RayFrame& f, const glm::dvec3& p) {
  const glm::dvec3 v = p - c.position;
  if (f.orthographic)
    return {glm::dot(v, f.stepRight) / glm::dot(f.stepRight, f.stepRight),
            glm::dot(v, f.stepUp) / glm::dot(f.stepUp, f.stepUp)};
  const double z = glm::dot(v, f.forward);
  return {glm::dot(v, f.stepRight) / glm::dot(f.stepRight, f.stepRight) / z,
          glm::dot(v, f.stepUp) / glm::dot(f.stepUp, f.stepUp) / z};
}

TEST(CameraTest, FitCameraPutsTheBoxInsideAndTheSphereOnTheBorder) {
  const grid::Aabb box{{-1.0, -2.0, -0.5}, {3.0, 1.0, 2.5}};
  const glm::dvec3 centre = 0.5 * (box.lo + box.hi);
  const double radius = 0.5 * box.diagonal();
  for (Projection p : {Projection::Perspective, Projection::Orthographic}) {
    for (const auto& [w, h] : std::array<std::array<int, 2>, 3>{{{300, 200}, {120, 200}, {64, 64}}}) {
      const double aspect = double(w) / double(h);
      const Camera c = fitCamera(box, orbitDirection(30.0, 20.0), {0.0, 1.0, 0.0}, aspect, p, 35.0);
      ASSERT_TRUE(validateCamera(c)) << errorOf(validateCamera(c));
      EXPECT_LT(glm::length(c.focalPoint - centre), 1e-15);
      const double dist = glm::length(c.position - centre);
      EXPECT_GT(dist, radius);  // outside the sphere, also for orthographic
      const RayFrame f = makeRayFrame(c, w, h);
      for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec3 q{corner & 1 ? box.hi.x : box.lo.x, corner & 2 ? box.hi.y : box.lo.y,
                           corner & 4 ? box.hi.z : box.lo.z};
        const glm::dvec2 n = project(c, f, q);
        EXPECT_LE(std::abs(n.x), 1.0) << toString(p) << " " << w << "x" << h << " corner " << corner;
        EXPECT_LE(std::abs(n.y), 1.0) << toString(p) << " " << w << "x" << h << " corner " << corner;
      }
      // The sphere touches the nearer border: its distance to the border's edge ray (or, for
      // orthographic, to the border plane) is the radius.
      const glm::dvec3 edge = aspect >= 1.0 ? f.stepUp : f.stepRight;
      if (p == Projection::Perspective) {
        const glm::dvec3 dir = glm::normalize(f.forward + edge);
        const double lineDist = glm::length(glm::cross(centre - c.position, dir));
        EXPECT_NEAR(lineDist, radius, 1e-12 * radius) << w << "x" << h;
      } else {
        EXPECT_NEAR(glm::length(edge), radius, 1e-12 * radius) << w << "x" << h;
      }
    }
  }
}

TEST(CameraTest, FitCameraFillShrinksTheSphere) {
  const grid::Aabb box{{0.0, 0.0, 0.0}, {2.0, 2.0, 2.0}};
  const Camera full = fitCamera(box, {0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}, 1.0);
  const Camera half = fitCamera(box, {0.0, 0.0, 5.0}, {0.0, 1.0, 0.0}, 1.0, Projection::Perspective, 30.0, 0.5);
  const glm::dvec3 centre{1.0};
  EXPECT_NEAR(glm::length(half.position - centre), 2.0 * glm::length(full.position - centre), 1e-12);
  EXPECT_NEAR(glm::length(full.position - centre), std::sqrt(3.0) / std::sin(glm::radians(15.0)), 1e-12);
  const Camera ortho = fitCamera(box, {0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}, 0.5, Projection::Orthographic, 30.0, 0.5);
  EXPECT_NEAR(ortho.parallelScale, std::sqrt(3.0) / 0.5 / 0.5, 1e-12);
}

TEST(CameraTest, FitCameraStaysValidForDegenerateInput) {
  const grid::Aabb box{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};
  // Looking straight down view up (elevation 90) and from a zero direction.
  for (const glm::dvec3& dir : {orbitDirection(10.0, 90.0), glm::dvec3(0.0), glm::dvec3(0.0, -3.0, 0.0)}) {
    const Camera c = fitCamera(box, dir, {0.0, 1.0, 0.0}, 1.0);
    EXPECT_TRUE(validateCamera(c)) << errorOf(validateCamera(c));
  }
  const grid::Aabb point{{1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}};
  const Camera c = fitCamera(point, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.0, Projection::Orthographic);
  EXPECT_TRUE(validateCamera(c)) << errorOf(validateCamera(c));
}

TEST(CameraTest, ValidateNamesTheField) {
  EXPECT_TRUE(validateCamera(Camera{}));
  const auto check = [](auto mutate, const std::string& field) {
    Camera c;
    mutate(c);
    const std::string msg = errorOf(validateCamera(c));
    EXPECT_EQ(msg.rfind(field + ":", 0), 0u) << "'" << msg << "' should start with " << field;
  };
  check([](Camera& c) { c.position.y = kNaN; }, "camera.position");
  check([](Camera& c) { c.focalPoint.x = std::numeric_limits<double>::infinity(); }, "camera.focal_point");
  check([](Camera& c) { c.viewUp.z = kNaN; }, "camera.view_up");
  check([](Camera& c) { c.viewAngle = kNaN; }, "camera.view_angle");
  check([](Camera& c) { c.viewAngle = 0.0; }, "camera.view_angle");
  check([](Camera& c) { c.viewAngle = 180.0; }, "camera.view_angle");
  check([](Camera& c) { c.parallelScale = 0.0; }, "camera.parallel_scale");
  check([](Camera& c) { c.focalPoint = c.position; }, "camera.focal_point");
  check([](Camera& c) { c.viewUp = {0.0, 0.0, -2.0}; }, "camera.view_up");  // parallel to the view direction
  check([](Camera& c) { c.viewUp = glm::dvec3(0.0); }, "camera.view_up");
}

}  // namespace
}  // namespace warpvis::render
