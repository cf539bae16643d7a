#include <warpvis/grid/Synthetic.h>
#include <warpvis/render/Compositing.h>
#include <warpvis/render/ReferenceRenderer.h>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace warpvis::render {
namespace {

TransferFunction constantTf(const glm::dvec3& rgb, double alpha) {
  TransferFunction tf;
  tf.color = {{0.0, rgb.r, rgb.g, rgb.b}, {1.0, rgb.r, rgb.g, rgb.b}};
  tf.opacity = {{0.0, alpha}, {1.0, alpha}};
  return tf;
}

std::array<std::uint8_t, 4> bytes(const glm::dvec4& c) {
  return {image::toUnorm8(c.r), image::toUnorm8(c.g), image::toUnorm8(c.b), image::toUnorm8(c.a)};
}

std::array<std::uint8_t, 4> pixelAt(const image::Image& im, int x, int y) {
  const std::uint8_t* p = im.pixel(x, y);
  return {p[0], p[1], p[2], p[3]};
}

// The closed form of n equal samples of opacity alpha, front to back with early termination:
// after m samples A = 1 - (1 - alpha)^m and C = rgb · A; compositing stops at the first m with
// A ≥ 0.99.
glm::dvec4 closedForm(const glm::dvec3& rgb, double alpha, std::int64_t n, const glm::dvec4& bg, std::int64_t& used) {
  used = 0;
  double A = 0.0;
  while (used < n && !(A >= kEarlyTerminationAlpha)) {
    ++used;
    A = 1.0 - std::pow(1.0 - alpha, static_cast<double>(used));
  }
  return {rgb * A + (1.0 - A) * glm::dvec3(bg), A + (1.0 - A) * bg.a};
}

struct BoxCase {
  grid::Zone zone;
  std::vector<float> scalars;
};

BoxCase axisAlignedBox(float value) {
  grid::ShearedBoxParams p;
  p.dims = {5, 4, 3};  // box [0,4] x [0,3] x [0,2]
  p.shearXY = 0.0;
  p.shearXZ = 0.0;
  auto zone = grid::makeShearedBox(p);
  std::vector<float> s(static_cast<size_t>(zone->dims().nodes()), value);
  return {std::move(*zone), std::move(s)};
}

// Orthographic, straight down -z onto the box: every ray that hits the box crosses it from
// z = 2 (t = 8) to z = 0 (t = 10). Pixel centres avoid the box's side faces.
Scene topDownScene(const TransferFunction& tf, double h) {
  Scene s;
  s.width = 40;
  s.height = 30;
  s.camera.position = {2.0, 1.5, 10.0};
  s.camera.focalPoint = {2.0, 1.5, 0.0};
  s.camera.viewUp = {0.0, 1.0, 0.0};
  s.camera.projection = Projection::Orthographic;
  s.camera.parallelScale = 2.5;
  s.transfer = tf;
  s.sampleDistance = h;
  s.opacityUnitDistance = 0.5;
  s.background = {0.1, 0.2, 0.3, 1.0};
  return s;
}

TEST(ReferenceRendererTest, ConstantFieldMatchesTheClosedForm) {
  BoxCase box = axisAlignedBox(0.5f);
  const glm::dvec3 rgb(0.2, 0.6, 0.9);
  const double h = 0.1;
  std::int64_t n = 0;  // samples t_k = (k + 0.5) h in [8, 10)
  for (std::int64_t k = 0; k < 1000; ++k) {
    const double t = (static_cast<double>(k) + 0.5) * h;
    n += t >= 8.0 && t < 10.0;
  }
  ASSERT_EQ(n, 20);
  for (double a : {0.5, 0.95}) {  // 0.95: A reaches 0.99 after 8 samples (early termination)
    const Scene s = topDownScene(constantTf(rgb, a), h);
    auto out = renderReference(s, box.zone, box.scalars, {2, nullptr});
    ASSERT_TRUE(out) << out.error().message;
    const double alpha = correctOpacity(a, h, s.opacityUnitDistance);
    std::int64_t used = 0;
    const glm::dvec4 expected = closedForm(rgb, alpha, n, s.background, used);
    EXPECT_EQ(used, a < 0.9 ? 20 : 8);
    const auto inside = bytes(expected), background = bytes(s.background);
    int hits = 0, misses = 0;
    const RayFrame frame = makeRayFrame(s.camera, s.width, s.height);
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const glm::dvec3 o = pixelRay(frame, x, y).origin;
        const bool hit = o.x > 0.0 && o.x < 4.0 && o.y > 0.0 && o.y < 3.0;
        EXPECT_EQ(pixelAt(out->image, x, y), hit ? inside : background) << x << "," << y;
        (hit ? hits : misses)++;
      }
    EXPECT_GT(hits, 100);
    EXPECT_GT(misses, 100);
    EXPECT_EQ(out->stats.insideSamples, hits * used);
    EXPECT_EQ(out->bound.size(), 0u);
  }
}

TEST(ReferenceRendererTest, ShearedBoxAgreesWithItsAnalyticInverse) {
  grid::ShearedBoxParams p;
  p.dims = {6, 5, 4};
  p.spacing = {0.5, 0.75, 1.0};
  p.shearXY = 0.4;
  p.shearXZ = -0.3;
  auto zone = grid::makeShearedBox(p);
  ASSERT_TRUE(zone);
  const std::vector<float> scalars(static_cast<size_t>(zone->dims().nodes()), 0.25f);
  Scene s;
  s.width = 48;
  s.height = 36;
  s.camera = fitCamera(zone->bounds(), {0.7, 0.5, 1.0}, {0, 1, 0}, 48.0 / 36.0);
  const glm::dvec3 rgb(0.9, 0.4, 0.1);
  s.transfer = constantTf(rgb, 0.3);
  s.background = {0.0, 0.0, 0.0, 0.0};
  s = resolveScene(s, zone->bounds());
  auto out = renderReference(s, *zone, scalars, {1, nullptr});
  ASSERT_TRUE(out) << out.error().message;
  // The affine map's inverse: (s, t, r) of p, inside when all lie in [0, n-1].
  auto gridOf = [&](const glm::dvec3& q) {
    const double r = q.z / p.spacing.z, t = q.y / p.spacing.y;
    const double sx = (q.x - p.shearXY * q.y - p.shearXZ * q.z) / p.spacing.x;
    return glm::dvec3(sx, t, r);
  };
  const double alpha = correctOpacity(0.3, s.sampleDistance, s.opacityUnitDistance);
  const RayFrame frame = makeRayFrame(s.camera, s.width, s.height);
  int checked = 0, partial = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const Ray ray = pixelRay(frame, x, y);
      double t0 = 0, t1 = 0;
      std::int64_t n = 0;
      bool ambiguous = false;
      if (intersectBox(ray, zone->bounds(), t0, t1)) {
        const SampleRange r = samplesOnRay(t0, t1, s.sampleDistance);
        for (std::int64_t k = r.first; k < r.end; ++k) {
          const glm::dvec3 g = gridOf(ray.origin + (static_cast<double>(k) + 0.5) * s.sampleDistance * ray.dir);
          double margin = 1e300;
          for (int a = 0; a < 3; ++a) {
            const double top = a == 0 ? 5.0 : (a == 1 ? 4.0 : 3.0);
            margin = std::min({margin, std::abs(g[a]), std::abs(g[a] - top)});
          }
          ambiguous |= margin < 1e-6;
          n += g.x >= 0 && g.y >= 0 && g.z >= 0 && g.x <= 5.0 && g.y <= 4.0 && g.z <= 3.0;
        }
      }
      if (ambiguous) continue;
      std::int64_t used = 0;
      const glm::dvec4 c = closedForm(rgb, alpha, n, s.background, used);
      // Iterated compositing and the closed form differ by rounding only; a byte could flip at
      // an exact .5, so allow one unit there and count exact matches.
      const auto expected = bytes(c);
      const auto got = pixelAt(out->image, x, y);
      for (int ch = 0; ch < 4; ++ch) EXPECT_NEAR(got[size_t(ch)], expected[size_t(ch)], 1) << x << "," << y;
      checked += got == expected;
      partial += n > 0;
    }
  EXPECT_GT(checked, s.width * s.height * 9 / 10);
  EXPECT_GT(partial, 200);
}

struct ShellCase {
  grid::Zone zone;
  std::vector<float> scalars;
  Scene scene;
};

ShellCase shellCase(int width = 64, int height = 48) {
  grid::ShellSectorParams p;
  p.dims = {24, 16, 12};
  auto zone = grid::makeShellSector(p);
  std::vector<float> s = grid::OrbitingBlobs::demo().sample(*zone, 0.0);
  float lo = s[0], hi = s[0];
  for (float v : s) lo = std::min(lo, v), hi = std::max(hi, v);
  Scene sc;
  sc.width = width;
  sc.height = height;
  sc.camera = fitCamera(zone->bounds(), orbitDirection(30.0, 20.0), {0, 1, 0}, double(width) / height);
  sc.transfer = *preset("viridis", lo, hi, 0.8);
  sc.background = {0.05, 0.1, 0.15, 1.0};
  sc = resolveScene(sc, zone->bounds());
  return {std::move(*zone), std::move(s), sc};
}

WarpErrorField constantField(const grid::Aabb& box, float e) {
  WarpErrorField f{box, 9, 8, 7, {}};
  f.local.assign(9 * 8 * 7, e);
  return f;
}

TEST(ReferenceRendererTest, EmptyTransferFunctionRendersTheBackground) {
  ShellCase c = shellCase();
  c.scene.transfer.opacity = {{0.0, 0.0}, {1.0, 0.0}};
  auto out = renderReference(c.scene, c.zone, c.scalars);
  ASSERT_TRUE(out) << out.error().message;
  const auto bg = bytes(c.scene.background);
  for (int y = 0; y < c.scene.height; ++y)
    for (int x = 0; x < c.scene.width; ++x) ASSERT_EQ(pixelAt(out->image, x, y), bg) << x << "," << y;
  EXPECT_GT(out->stats.insideSamples, 1000);  // the rays did cross the grid
  EXPECT_GT(out->stats.walkHits, out->stats.insideSamples / 2);
}

TEST(ReferenceRendererTest, ThreadCountDoesNotChangeTheImage) {
  ShellCase c = shellCase();
  const WarpErrorField field = constantField(c.zone.bounds(), 1e-3f);
  auto one = renderReference(c.scene, c.zone, c.scalars, {1, &field});
  auto two = renderReference(c.scene, c.zone, c.scalars, {2, &field});
  ASSERT_TRUE(one && two);
  EXPECT_EQ(one->image.rgba, two->image.rgba);
  EXPECT_EQ(one->bound, two->bound);
  EXPECT_EQ(one->stats.samples, two->stats.samples);
  EXPECT_EQ(one->stats.walkHits, two->stats.walkHits);
  // Not a blank image: the blobs show.
  int lit = 0;
  const auto bg = bytes(c.scene.background);
  for (int y = 0; y < c.scene.height; ++y)
    for (int x = 0; x < c.scene.width; ++x) lit += pixelAt(one->image, x, y) != bg;
  EXPECT_GT(lit, 200);
}

TEST(ReferenceRendererTest, BoundIsZeroForNoErrorAndLinearInTheError) {
  ShellCase c = shellCase();
  const WarpErrorField zero = constantField(c.zone.bounds(), 0.0f);
  auto z = renderReference(c.scene, c.zone, c.scalars, {0, &zero});
  ASSERT_TRUE(z) << z.error().message;
  ASSERT_EQ(z->bound.size(), static_cast<size_t>(c.scene.width * c.scene.height));
  for (float b : z->bound) ASSERT_EQ(b, 0.0f);

  // A varying field, and twice that field.
  WarpErrorField f1 = constantField(c.zone.bounds(), 0.0f), f2 = f1;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1e-4f);
  for (size_t v = 0; v < f1.local.size(); ++v) {
    f1.local[v] = u(rng);
    f2.local[v] = 2.0f * f1.local[v];  // exact in float
  }
  auto b1 = renderReference(c.scene, c.zone, c.scalars, {0, &f1});
  auto b2 = renderReference(c.scene, c.zone, c.scalars, {0, &f2});
  ASSERT_TRUE(b1 && b2);
  EXPECT_EQ(b1->image.rgba, z->image.rgba);  // the error field changes only the bound
  double largest = 0.0;
  int nonzero = 0;
  for (size_t i = 0; i < b1->bound.size(); ++i) {
    const double a = b1->bound[i], b = b2->bound[i];
    EXPECT_NEAR(b, 2.0 * a, 1e-6 * a + 1e-30) << i;
    largest = std::max(largest, a);
    nonzero += a > 0.0;
  }
  EXPECT_GT(nonzero, 200);
  EXPECT_GT(largest, 1e-6);
  EXPECT_LT(largest, 0.5);
}

TEST(ReferenceRendererTest, GradientOfALinearField) {
  // S = x on an axis-aligned box of unit spacing: exactly (1, 0, 0) at dyadic local coordinates
  // (every product and sum in the Jacobian and the derivatives is exact there).
  BoxCase box = axisAlignedBox(0.0f);
  const grid::Dims d = box.zone.dims();
  for (std::int64_t n = 0; n < d.nodes(); ++n)
    box.scalars[size_t(n)] = static_cast<float>(box.zone.coords()[size_t(n)].x);
  for (const glm::dvec3& uvw : {glm::dvec3(0.5), glm::dvec3(0.25, 0.75, 0.125), glm::dvec3(0.0, 1.0, 0.5)}) {
    EXPECT_EQ(scalarGradient(box.zone, box.scalars, 1, 2, 0, uvw), glm::dvec3(1.0, 0.0, 0.0));
  }
  // S = x + 2y - z on a sheared, anisotropic box: the physical gradient, anywhere in a cell.
  grid::ShearedBoxParams p;
  p.dims = {5, 4, 3};
  p.spacing = {0.5, 2.0, 0.25};
  auto sheared = grid::makeShearedBox(p);
  std::vector<float> s(static_cast<size_t>(sheared->dims().nodes()));
  for (size_t n = 0; n < s.size(); ++n) {
    const glm::dvec3& q = sheared->coords()[n];
    s[n] = static_cast<float>(q.x + 2.0 * q.y - q.z);
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const glm::dvec3 g = scalarGradient(*sheared, s, trial % 4, trial % 3, trial % 2, {u(rng), u(rng), u(rng)});
    EXPECT_NEAR(g.x, 1.0, 1e-5);
    EXPECT_NEAR(g.y, 2.0, 1e-5);
    EXPECT_NEAR(g.z, -1.0, 1e-5);
  }
  // S = x on the curved shell: the trilinear scalar of the node x is the trilinear map's x.
  ShellCase c = shellCase();
  std::vector<float> x(c.scalars.size());
  for (size_t n = 0; n < x.size(); ++n) x[n] = static_cast<float>(c.zone.coords()[n].x);
  for (int trial = 0; trial < 50; ++trial) {
    const glm::dvec3 g = scalarGradient(c.zone, x, 3 + trial % 9, 2 + trial % 7, trial % 10, {u(rng), u(rng), u(rng)});
    EXPECT_LT(glm::length(g - glm::dvec3(1.0, 0.0, 0.0)), 1e-4) << trial;
  }
}

TEST(ReferenceRendererTest, SingleSampleBoundHasTheClosedForm) {
  // S = x on the box, one sample per ray at z = 1 (t = 9, h = 6: t = 3 and 15 lie outside the
  // box, so both neighbours are beyond it: two boundary terms), colour r = v/4, opacity a = v/8,
  // h = unit (so α = a and dα/da = 1), a constant error e.
  BoxCase box = axisAlignedBox(0.0f);
  for (size_t n = 0; n < box.scalars.size(); ++n) box.scalars[n] = static_cast<float>(box.zone.coords()[n].x);
  TransferFunction tf;
  tf.color = {{0.0, 0.0, 0.0, 0.0}, {4.0, 1.0, 0.0, 0.0}};
  tf.opacity = {{0.0, 0.0}, {4.0, 0.5}};
  Scene s = topDownScene(tf, 6.0);
  s.opacityUnitDistance = 6.0;
  const double e = 0.01;
  const WarpErrorField field = constantField(box.zone.bounds(), static_cast<float>(e));
  auto out = renderReference(s, box.zone, box.scalars, {0, &field});
  ASSERT_TRUE(out) << out.error().message;
  EXPECT_EQ(out->stats.insideSamples, out->stats.samples);
  const RayFrame frame = makeRayFrame(s.camera, s.width, s.height);
  int checked = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const glm::dvec3 o = pixelRay(frame, x, y).origin;
      const float b = out->bound[static_cast<size_t>(y * s.width + x)];
      if (!(o.x > 0.0 && o.x < 4.0 && o.y > 0.0 && o.y < 3.0)) {
        EXPECT_EQ(b, 0.0f);
        continue;
      }
      const double v = o.x, alpha = v / 8.0;
      const double expected = (1.0 / 8.0) * e + alpha * (1.0 / 4.0) * e + 2.0 * alpha * (e / 6.0);
      EXPECT_NEAR(b, expected, 1e-6 * expected) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 100);
}

TEST(ReferenceRendererTest, TransferSlopesMatchFiniteDifferences) {
  auto lin = preset("cool-warm", -2.0, 3.0, 0.7);
  auto log = preset("viridis", 0.01, 100.0, 0.9, Mapping::Log);
  ASSERT_TRUE(lin && log);
  std::mt19937 rng(9);
  for (const TransferFunction* tf : {&*lin, &*log}) {
    for (int trial = 0; trial < 200; ++trial) {
      const double m = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      const double v = tf->mapping == Mapping::Log ? std::pow(10.0, -2.0 + 4.0 * m) : -2.0 + 5.0 * m;
      const double d = 1e-7 * std::max(1.0, std::abs(v));
      const glm::dvec4 a = evaluate(*tf, v - d), b = evaluate(*tf, v + d);
      const glm::dvec4 fd = (b - a) / (2.0 * d);
      // Skip the rare v within d of a point (a kink: the difference mixes two slopes).
      const double c = std::max({std::abs(fd.r), std::abs(fd.g), std::abs(fd.b)});
      const TransferSlopes sl = transferSlopes(*tf, v);
      if (std::abs(sl.color - c) > 1e-4 * (1.0 + c)) {
        const glm::dvec4 a2 = evaluate(*tf, v - 0.1 * d), b2 = evaluate(*tf, v + 0.1 * d);
        const glm::dvec4 fd2 = (b2 - a2) / (0.2 * d);
        const double c2 = std::max({std::abs(fd2.r), std::abs(fd2.g), std::abs(fd2.b)});
        EXPECT_NE(c, c2) << "slope mismatch away from a kink at v = " << v;
        continue;
      }
      EXPECT_NEAR(sl.alpha, std::abs(fd.a), 1e-5 * (1.0 + std::abs(fd.a))) << v;
    }
    // Beyond the ends the function is constant.
    EXPECT_EQ(transferSlopes(*tf, 1e6).alpha, 0.0);
    EXPECT_EQ(transferSlopes(*tf, 1e6).color, 0.0);
  }
  EXPECT_EQ(transferSlopes(*log, -1.0).alpha, 0.0);  // ≤ 0 under log: the first entry, constant
  EXPECT_EQ(transferSlopes(*lin, std::nan("")).alpha, 0.0);

  for (double a : {0.0, 0.1, 0.5, 0.9}) {
    for (double r : {0.1, 1.0, 3.0}) {
      const double d = 1e-7;
      const double fd = (correctOpacity(a + d, r, 1.0) - correctOpacity(std::max(0.0, a - d), r, 1.0)) /
                        (a + d - std::max(0.0, a - d));
      EXPECT_NEAR(correctOpacityDerivative(a, r, 1.0), fd, 1e-5 * (1.0 + fd)) << a << " " << r;
    }
  }
  EXPECT_TRUE(std::isinf(correctOpacityDerivative(1.0, 0.5, 1.0)));
  EXPECT_EQ(correctOpacityDerivative(1.0, 2.0, 1.0), 0.0);
}

TEST(ReferenceRendererTest, RefusesBadInput) {
  ShellCase c = shellCase(8, 6);
  auto expectError = [](const Result<ReferenceImage>& r, const std::string& needle) {
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  };
  std::vector<float> tooFew(c.scalars.begin(), c.scalars.end() - 1);
  expectError(renderReference(c.scene, c.zone, tooFew), "scalar values");
  Scene s = c.scene;
  s.sampleDistance = 0.0;
  expectError(renderReference(s, c.zone, c.scalars), "sample_distance");
  s = c.scene;
  s.opacityUnitDistance = 0.0;
  expectError(renderReference(s, c.zone, c.scalars), "opacity_unit_distance");
  s = c.scene;
  s.width = 0;
  expectError(renderReference(s, c.zone, c.scalars), "width");
  s = c.scene;
  s.height = -3;
  expectError(renderReference(s, c.zone, c.scalars), "height");
  s = c.scene;
  s.camera.focalPoint = s.camera.position;
  EXPECT_FALSE(renderReference(s, c.zone, c.scalars));
  WarpErrorField f = constantField(c.zone.bounds(), 0.0f);
  f.local.pop_back();
  expectError(renderReference(c.scene, c.zone, c.scalars, {0, &f}), "warp error field");
  f = constantField(c.zone.bounds(), 0.0f);
  f.local[3] = -1.0f;
  expectError(renderReference(c.scene, c.zone, c.scalars, {0, &f}), "warp error field");
}

}  // namespace
}  // namespace warpvis::render
