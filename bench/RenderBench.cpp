// Frame times of the GPU volume renderer on the EGL device, the roofline of that device, the
// cost of each shader feature, and the image error against the exact CPU reference, printed as
// markdown tables (medians of rotating frames, 3 degrees of azimuth per frame, like the VTK
// peers in ../shared/peers/vtk).
//
//   build/dev/bench/warpvis_bench_render [--quick] [--frames N] [--only NAME]
//   build/dev/bench/warpvis_bench_render --pvd FILE [--pvd FILE ...] [--frames N] [--warmup N]
//                                        [--steps N] [--view AZ,EL] [--up y|z]
//
// Real datasets come from $WARPVIS_DATA (default ../shared/data); absent ones are skipped
// with a message.
//
// --pvd FILE (repeatable; any dataset openDataset reads) replaces the built-in cases with that
// dataset's zone 0 and first field, in the form bench/peers-side-by-side.sh compares with the
// VTK peers: warp budgets 128^3 and 256^3, modes raycast and resampled (256 along the longest
// side); first frame, median rotating frame after --warmup frames (default 1), median new time
// step (the next step's values are read before the timer starts, as the peers leave out
// their field generation; then setScalars + render) over --steps steps (default 3; the
// dataset's steps are cycled), and the warp build (one-off). The camera is the existing
// sphere fit (bounding sphere fills 95 % of the view) from --view (default 30,20, as the
// built-in cases); --up z puts that view into a z-up frame (azimuth about +z starting from -y,
// like VTK's Azimuth/Elevation from its front view) for grids whose "height" is z. One more
// row per dataset times raycast at 256^3 with the camera zoomed so that the projected grid
// nodes fill 95 % of the window over the whole orbit ("grid fit"), the peers' framing, and a
// last one adds the peers' gpu256 sample distance (half a voxel of 256^3 over the box).

#include <warpvis/core/Environment.h>
#include <warpvis/dataset/Dataset.h>
#include <warpvis/egl/EglContext.h>
#include <warpvis/gl/ShaderBuild.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/image/Compare.h>
#include <warpvis/render/ReferenceRenderer.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/warp/WarpError.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace warpvis;
using Clock = std::chrono::steady_clock;

int gFrames = 5;
bool gQuick = false;
std::string gOnly;
std::vector<std::string> gPvd;          // --pvd files: benchmark these instead of the built-in cases
int gWarmup = 1;                        // --pvd: rotating frames left out before the timed ones
int gSteps = 3;                         // --pvd: timed new time steps
bool gUpZ = false;                      // --pvd: z-up view frame
double gViewAz = 30.0, gViewEl = 20.0;  // --pvd: view direction (defaultScene's)

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Volume {
  std::string name;
  std::shared_ptr<const grid::Zone> zone;
  std::function<std::vector<float>(int step)> field;  // node values of step `step`
};

Volume shellVolume() {
  grid::ShellSectorParams p;  // the paper's KDPhrd size, 192x192x64
  auto z = grid::makeShellSector(p);
  auto zone = std::make_shared<const grid::Zone>(std::move(*z));
  return {"shell 192x192x64", zone,
          [zone](int step) { return grid::OrbitingBlobs::demo().sample(*zone, 0.25 * step); }};
}

Volume cylinderVolume() {
  auto z = grid::makeTaperedCylinder({});
  auto zone = std::make_shared<const grid::Zone>(std::move(*z));
  return {"tapered cylinder 64x64x32", zone,
          [zone](int step) { return grid::TravellingWake{}.sample(*zone, 0.25 * step); }};
}

// Zone 0 and the first field of a real dataset (one step: later "steps" re-upload it).
std::optional<Volume> realVolume(const std::string& label, const std::string& rel, const std::string& q,
                                 const std::string& field) {
  const auto root = env::dataRoot(WARPVIS_DATA_DEFAULT);
  dataset::OpenOptions o;
  if (!q.empty()) o.q = root / q;
  auto ds = dataset::openDataset(root / rel, o);
  if (!ds) {
    std::printf("(skipped %s: %s)\n", label.c_str(), ds.error().message.c_str());
    return std::nullopt;
  }
  std::shared_ptr<dataset::Dataset> data(std::move(*ds));
  std::size_t f = 0;
  if (!field.empty()) {
    if (auto fi = data->fieldIndex(field)) f = *fi;
  }
  auto values = data->readScalars(f, 0, 0);
  if (!values) {
    std::printf("(skipped %s: %s)\n", label.c_str(), values.error().message.c_str());
    return std::nullopt;
  }
  auto zone = std::make_shared<const grid::Zone>(data->zones()[0]);
  auto v = std::make_shared<std::vector<float>>(std::move(*values));
  return Volume{label + " " + zone->dims().toString(), zone, [v](int) { return *v; }};
}

std::pair<double, double> finiteRange(const std::vector<float>& v) {
  double lo = 1e300, hi = -1e300;
  for (float x : v)
    if (std::isfinite(x)) lo = std::min(lo, double(x)), hi = std::max(hi, double(x));
  return {lo, hi > lo ? hi : lo + 1.0};
}

render::Scene defaultScene(const grid::Zone& zone, const std::vector<float>& values, int width = 640,
                           int height = 480) {
  render::Scene s;
  s.width = width;
  s.height = height;
  s.camera = render::fitCamera(zone.bounds(), render::orbitDirection(30.0, 20.0), {0, 1, 0}, double(width) / height,
                               render::Projection::Perspective, 30.0, 0.95);
  const auto [lo, hi] = finiteRange(values);
  s.transfer = *render::preset("viridis", lo, hi, 0.8);
  return render::resolveScene(s, zone.bounds());
}

// Rotates the camera by `degrees` of azimuth about the view-up axis through the focal point.
void orbit(render::Camera& c, double degrees) {
  const double a = degrees * 3.14159265358979323846 / 180.0;
  const glm::dvec3 up = glm::normalize(c.viewUp), r = c.position - c.focalPoint;
  const glm::dvec3 along = up * glm::dot(up, r), across = r - along;
  const glm::dvec3 side = glm::cross(up, across);
  c.position = c.focalPoint + along + across * std::cos(a) + side * std::sin(a);
}

struct Timing {
  double first = 0, frame = 0, step = 0;
  std::uint64_t samples = 0;
  render::RenderStats stats;
};

// First frame (compile + upload), median rotating frame (after `warmup` untimed ones), median
// new-time-step frame over `stepFrames` steps (-1: 1 with --quick, else 3).
std::optional<Timing> timeFrames(render::VolumeRenderer& r, const Volume& v, render::Scene s, int warmup = 0,
                                 int stepFrames = -1) {
  Timing t;
  auto values = v.field(0);
  if (!r.setScalars(values, 0)) return std::nullopt;
  auto t0 = Clock::now();
  auto f = r.render(s);
  if (!f) {
    std::printf("render failed: %s\n", f.error().message.c_str());
    return std::nullopt;
  }
  t.first = since(t0);
  std::vector<double> frames, steps;
  for (int i = 0; i < warmup + gFrames; ++i) {
    orbit(s.camera, 3.0);
    t0 = Clock::now();
    auto g = r.render(s);
    if (!g) {
      std::printf("render failed: %s\n", g.error().message.c_str());
      return std::nullopt;
    }
    if (i < warmup) continue;
    frames.push_back(since(t0));
    t.stats = g->stats;
    t.samples = g->stats.samples;
  }
  if (stepFrames < 0) stepFrames = gQuick ? 1 : 3;
  for (int i = 1; i <= stepFrames; ++i) {
    auto next = v.field(i);  // the field's evaluation is not the renderer's cost (as in the peers)
    t0 = Clock::now();
    if (!r.setScalars(next, std::uint64_t(i))) return std::nullopt;
    auto g = r.render(s);
    if (!g) {
      std::printf("render failed: %s\n", g.error().message.c_str());
      return std::nullopt;
    }
    steps.push_back(since(t0));
  }
  t.frame = median(frames);
  t.step = median(steps);
  return t;
}

std::unique_ptr<render::VolumeRenderer> makeRenderer(const render::RendererOptions& options) {
  auto r = render::VolumeRenderer::create(options);
  if (!r) {
    std::printf("renderer: %s\n", r.error().message.c_str());
    std::exit(1);
  }
  return std::move(*r);
}

bool selected(const std::string& name) {
  return gOnly.empty() || name.find(gOnly) != std::string::npos;
}

// ---- frame times per mode ----------------------------------------------------------------

void frameTable(const std::vector<Volume>& volumes, const std::vector<std::string>& warpRes) {
  std::printf("\n## Frame time, 640x480, per mode (median of %d rotating frames)\n\n", gFrames);
  std::printf("| volume | warp | mode | variant | first s | frame s | frames/s | new step s | warp build s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const Volume& v : volumes) {
    if (!selected(v.name)) continue;
    for (const std::string& res : warpRes) {
      warp::BuildParams bp;
      bp.resolution =
          res.empty() ? warp::resolutionForBudget(v.zone->bounds(), 128 * 128 * 128) : *warp::Resolution::parse(res);
      auto w = warp::buildWarp(*v.zone, bp);
      if (!w) continue;
      auto warp = std::make_shared<const warp::Warp>(std::move(*w));
      const auto values = v.field(0);
      for (render::RenderMode mode :
           {render::RenderMode::Raycast, render::RenderMode::Slice, render::RenderMode::Resampled}) {
        if (gQuick && mode != render::RenderMode::Raycast) continue;
        auto r = makeRenderer({});
        if (!r->setVolume(v.zone, warp)) continue;
        render::Scene s = defaultScene(*v.zone, values);
        s.mode = mode;
        auto t = timeFrames(*r, v, s);
        if (!t) continue;
        std::printf("| %s | %s | %s | %s | %.3f | %.3f | %.2f | %.3f | %.2f |\n", v.name.c_str(),
                    warp->res.toString().c_str(), render::toString(mode), t->stats.variant.c_str(), t->first, t->frame,
                    1.0 / t->frame, t->step, warp->stats.seconds);
        std::fflush(stdout);
      }
    }
  }
}

// ---- roofline -------------------------------------------------------------------------------

const char* kRooflineFrag = R"(
layout(location = 0) out vec4 outColor;
layout(binding = 0) uniform sampler3D uWarp;
layout(binding = 1) uniform sampler3D uScalar;
uniform vec2 uViewport;
uniform int uPairs;
void main() {
  // Coherent: neighbouring pixels fetch neighbouring texels, marching in z like a ray.
  const vec3 start = vec3(gl_FragCoord.xy / uViewport * 0.8 + 0.1, 0.02);
  const vec3 step = vec3(0.0003, 0.0002, 0.96 / float(uPairs));
  float sum = 0.0;
  for (int k = 0; k < uPairs; ++k) {
    const vec4 w = texture(uWarp, start + float(k) * step);  // the warp fetch ...
    sum += texture(uScalar, w.xyz).r;                         // ... and the scalar fetch it feeds
  }
  outColor = vec4(sum / float(uPairs), 0.0, 0.0, 1.0);
}
)";

// Dependent, coherent trilinear fetch pairs per second on this device at 640x480.
double roofline() {
  const auto vert = R"(
out vec2 vUv;
void main() {
  const vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  vUv = corner;
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
})";
  const std::array<gl::SourceFile, 1> vf{gl::SourceFile{"roofline.vert", vert}};
  const std::array<gl::SourceFile, 1> ff{gl::SourceFile{"roofline.frag", kRooflineFrag}};
  auto vs = gl::compileShader(GL_VERTEX_SHADER, {}, vf);
  auto fs = gl::compileShader(GL_FRAGMENT_SHADER, {}, ff);
  if (!vs || !fs) {
    std::printf("roofline shader failed: %s\n", (!vs ? vs.error() : fs.error()).message.c_str());
    return 0.0;
  }
  const std::array<const gl::Shader*, 2> stages{&*vs, &*fs};
  auto program = gl::linkProgram(stages, "roofline");
  if (!program) return 0.0;
  // A smooth RGBA16 "warp" (identity map) of 128^3 and an R32F scalar of 192x192x64.
  const int n = 128;
  std::vector<std::uint16_t> warpTexels(std::size_t(n) * n * n * 4);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        std::uint16_t* t = &warpTexels[4 * (std::size_t(x) + std::size_t(n) * (std::size_t(y) + std::size_t(n) * z))];
        t[0] = std::uint16_t(x * 65535 / (n - 1));
        t[1] = std::uint16_t(y * 65535 / (n - 1));
        t[2] = std::uint16_t(z * 65535 / (n - 1));
        t[3] = 65535;
      }
  gl::Texture warpTex(GL_TEXTURE_3D), scalarTex(GL_TEXTURE_3D);
  glTextureStorage3D(warpTex.id(), 1, GL_RGBA16, n, n, n);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage3D(warpTex.id(), 0, 0, 0, 0, n, n, n, GL_RGBA, GL_UNSIGNED_SHORT, warpTexels.data());
  std::vector<float> scalar(192 * 192 * 64);
  for (std::size_t i = 0; i < scalar.size(); ++i) scalar[i] = float(i % 977) / 977.0f;
  glTextureStorage3D(scalarTex.id(), 1, GL_R32F, 192, 192, 64);
  glTextureSubImage3D(scalarTex.id(), 0, 0, 0, 0, 192, 192, 64, GL_RED, GL_FLOAT, scalar.data());
  for (GLuint t : {warpTex.id(), scalarTex.id()}) {
    glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  }
  gl::Renderbuffer color(GL_RGBA8, 640, 480);
  gl::Framebuffer fbo;
  fbo.attach(GL_COLOR_ATTACHMENT0, color);
  gl::VertexArray vao;
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo.id());
  glViewport(0, 0, 640, 480);
  glUseProgram(program->id());
  glProgramUniform2f(program->id(), program->uniformLocation("uViewport"), 640.0f, 480.0f);
  const int pairs = 200;
  glProgramUniform1i(program->id(), program->uniformLocation("uPairs"), pairs);
  glBindTextureUnit(0, warpTex.id());
  glBindTextureUnit(1, scalarTex.id());
  glBindVertexArray(vao.id());
  std::vector<double> times;
  for (int i = 0; i < 1 + gFrames; ++i) {
    const auto t0 = Clock::now();
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glFinish();
    if (i > 0) times.push_back(since(t0));  // the first draw compiles the shader in llvmpipe
  }
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  const double rate = 640.0 * 480.0 * pairs / median(times);
  std::printf(
      "\n## Roofline\n\n%.3g dependent coherent trilinear fetch pairs per second (640x480, %d pairs per "
      "pixel, median %.3f s)\n",
      rate, pairs, median(times));
  return rate;
}

// ---- samples per second and feature costs -----------------------------------------------

void featureTable(const Volume& v, double rooflineRate) {
  const auto values = v.field(0);
  auto w = warp::buildWarp(*v.zone, {warp::resolutionForBudget(v.zone->bounds(), 128 * 128 * 128), {}, 0});
  auto warp = std::make_shared<const warp::Warp>(std::move(*w));

  // Samples per second: the counting variant gives the count, the plain variant the time.
  render::RendererOptions counting;
  counting.countSamples = true;
  auto rc = makeRenderer(counting);
  (void)rc->setVolume(v.zone, warp);
  (void)rc->setScalars(values, 0);
  render::Scene s = defaultScene(*v.zone, values);
  auto counted = rc->render(s);
  auto r = makeRenderer({});
  (void)r->setVolume(v.zone, warp);
  (void)r->setScalars(values, 0);
  (void)r->render(s);
  std::vector<double> times;
  for (int i = 0; i < gFrames; ++i) {
    auto f = r->render(s);
    times.push_back(f->stats.drawSeconds);
  }
  const double rate = double(counted->stats.samples) / median(times);
  std::printf(
      "\n## Ray caster throughput, %s, warp %s, 640x480\n\n%llu samples per frame, draw %.3f s: %.3g "
      "samples/s = %.2f of the roofline\n",
      v.name.c_str(), warp->res.toString().c_str(), static_cast<unsigned long long>(counted->stats.samples),
      median(times), rate, rate / rooflineRate);

  std::printf("\n## Shader feature costs, %s, 640x480 (median draw of %d frames)\n\n", v.name.c_str(), gFrames);
  std::printf("| feature | in: variant | in s | out: variant | out s | in/out |\n|---|---|---|---|---|---|\n");
  struct Case {
    const char* name;
    std::function<void(render::Scene&, render::RendererOptions&)> in, out;
  };
  const std::vector<Case> cases = {
      {"stencil test", [](auto&, auto&) {}, [](auto&, render::RendererOptions& o) { o.withoutStencil = true; }},
      {"16-bit warp (vs float32 warp; same code, the decode is folded)", [](auto&, auto&) {},
       [](render::Scene& sc, auto&) { sc.warpPrecision = warp::Storage::Float32; }},
      {"manual fp32 filtering (vs hardware)", [](render::Scene& sc, auto&) { sc.filter = render::Filter::Manual; },
       [](render::Scene& sc, auto&) { sc.filter = render::Filter::Hardware; }},
      {"log mapping", [](render::Scene& sc, auto&) { sc.transfer.mapping = render::Mapping::Log; },
       [](auto&, auto&) {}},
      {"sample counter", [](auto&, render::RendererOptions& o) { o.countSamples = true; }, [](auto&, auto&) {}},
      {"empty-space skipping (same image)", [](auto&, auto&) {},
       [](auto&, render::RendererOptions& o) { o.skipEmptySpace = false; }},
  };
  for (const Case& c : cases) {
    double secs[2];
    std::string variant[2];
    for (int side = 0; side < 2; ++side) {
      render::Scene sc = s;
      render::RendererOptions o;
      (side == 0 ? c.in : c.out)(sc, o);
      if (sc.transfer.mapping == render::Mapping::Log) {
        const auto [lo, hi] = finiteRange(values);
        sc.transfer = *render::preset("viridis", std::max(lo, hi * 1e-4), hi, 0.8, render::Mapping::Log);
      }
      auto rr = makeRenderer(o);
      (void)rr->setVolume(v.zone, warp);
      (void)rr->setScalars(values, 0);
      (void)rr->render(sc);
      std::vector<double> t;
      for (int i = 0; i < gFrames; ++i) {
        auto f = rr->render(sc);
        t.push_back(f->stats.drawSeconds);
        variant[side] = f->stats.variant;
      }
      secs[side] = median(t);
    }
    std::printf("| %s | %s | %.3f | %s | %.3f | %.3f |\n", c.name, variant[0].c_str(), secs[0], variant[1].c_str(),
                secs[1], secs[0] / secs[1]);
    std::fflush(stdout);
  }
}

// ---- image error against the reference ----------------------------------------------------

void errorTable(const std::vector<Volume>& volumes) {
  const int w = gQuick ? 160 : 320, h = gQuick ? 120 : 240;
  std::printf("\n## Image error against the exact CPU reference, %dx%d\n\n", w, h);
  std::printf("| volume | mode | warp | frame s | reference s | RMSE | PSNR dB | max | predicted RMSE |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const Volume& v : volumes) {
    if (!selected(v.name)) continue;
    const auto values = v.field(0);
    // The whole grid visible (opacity ≥ 0.15), a hue ramp: boundary and value errors both show.
    render::Scene s = defaultScene(*v.zone, values, w, h);
    s.transfer = *render::preset("hue", s.transfer.lo(), s.transfer.hi(), 0.9);
    s.transfer.opacity = {{s.transfer.lo(), 0.15}, {s.transfer.hi(), 0.9}};
    const auto t0 = Clock::now();
    auto ref = render::renderReference(s, *v.zone, values, {0, nullptr});
    const double refSeconds = since(t0);
    if (!ref) continue;
    for (int res : {64, 128, 256}) {
      if (gQuick && res == 256) continue;
      auto built =
          warp::buildWarp(*v.zone, {warp::resolutionForBudget(v.zone->bounds(), std::int64_t(res) * res * res), {}, 0});
      if (!built) continue;
      auto warp = std::make_shared<const warp::Warp>(std::move(*built));
      const warp::WarpError e =
          warp::measureError(*v.zone, *warp, warp::pack(*warp, warp::Storage::Unorm16), {200'000, 1, 0});
      render::WarpErrorField field{warp->box, warp->res.nx, warp->res.ny, warp->res.nz, e.localMax};
      auto predicted = render::renderReference(s, *v.zone, values, {0, &field});
      double boundSq = 0;
      for (float b : predicted->bound) boundSq += double(b) * double(b);
      const double predictedRmse = 255.0 * std::sqrt(boundSq / double(predicted->bound.size()));
      auto r = makeRenderer({});
      (void)r->setVolume(v.zone, warp);
      (void)r->setScalars(values, 0);
      for (render::RenderMode mode :
           {render::RenderMode::Raycast, render::RenderMode::Slice, render::RenderMode::Resampled}) {
        render::Scene sm = s;
        sm.mode = mode;
        sm.resampledResolution = res;
        (void)r->render(sm);
        auto f = r->render(sm);
        if (!f) continue;
        auto c = image::compareImages(f->image, ref->image);
        std::printf("| %s | %s | %s | %.3f | %.2f | %.3f | %.2f | %d | %s |\n", v.name.c_str(), render::toString(mode),
                    mode == render::RenderMode::Resampled ? ("grid " + std::to_string(res)).c_str()
                                                          : warp->res.toString().c_str(),
                    f->stats.drawSeconds, refSeconds, c->rmse, c->psnr, c->maxError,
                    mode == render::RenderMode::Raycast ? std::to_string(predictedRmse).c_str() : "-");
        std::fflush(stdout);
      }
    }
  }
}

// ---- --pvd: one dataset, in the form of the VTK peers' table -------------------------------

// Zone 0 and the first field of a dataset, with all of its time steps (cycled).
std::optional<Volume> fileVolume(const std::string& path) {
  auto ds = dataset::openDataset(path);
  if (!ds) {
    std::printf("(skipped %s: %s)\n", path.c_str(), ds.error().message.c_str());
    return std::nullopt;
  }
  std::shared_ptr<dataset::Dataset> data(std::move(*ds));
  if (data->zones().empty() || data->fields().empty() || data->steps().empty()) {
    std::printf("(skipped %s: no zone, field or step)\n", path.c_str());
    return std::nullopt;
  }
  auto zone = std::make_shared<const grid::Zone>(data->zones()[0]);
  const std::size_t steps = data->steps().size();
  const std::string label = std::filesystem::path(path).stem().string() + " " + zone->dims().toString();
  return Volume{label, zone, [data, steps, path](int step) {
                  auto values = data->readScalars(0, std::size_t(step) % steps, 0);
                  if (!values) {
                    std::printf("%s: %s\n", path.c_str(), values.error().message.c_str());
                    std::exit(1);
                  }
                  return std::move(*values);
                }};
}

// The largest |NDC x| or |NDC y| of the zone's nodes (at most ~200k of them) seen by a
// perspective camera: 1 means the projected grid just touches the window's edge.
double gridExtent(const grid::Zone& zone, const render::Camera& c, double aspect) {
  const glm::dvec3 forward = glm::normalize(c.focalPoint - c.position);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, c.viewUp));
  const glm::dvec3 up = glm::cross(right, forward);
  const double ty = std::tan(glm::radians(c.viewAngle) / 2.0), tx = ty * aspect;
  const auto& nodes = zone.coords();
  const std::size_t stride = std::max<std::size_t>(1, nodes.size() / 200000);
  double ext = 0.0;
  for (std::size_t i = 0; i < nodes.size(); i += stride) {
    const glm::dvec3 d = nodes[i] - c.position;
    const double z = glm::dot(d, forward);
    if (!(z > 0.0)) continue;  // behind the camera (not with a fitted camera)
    ext = std::max({ext, std::abs(glm::dot(d, right)) / (z * tx), std::abs(glm::dot(d, up)) / (z * ty)});
  }
  return ext;
}

// The largest grid extent over the orbit of `degrees` (start, middle and end, as VTK's peers).
double sweepExtent(const grid::Zone& zone, const render::Camera& c, double aspect, double degrees) {
  double ext = 0.0;
  for (double a : {0.0, 0.5 * degrees, degrees}) {
    render::Camera o = c;
    orbit(o, a);
    ext = std::max(ext, gridExtent(zone, o, aspect));
  }
  return ext;
}

// The peers' framing: narrow the view angle (VTK's Zoom) until the projected grid nodes fill
// `fill` of the window over the whole orbit. Exact after one pass for a perspective camera.
render::Camera fitToGrid(const grid::Zone& zone, render::Camera c, double aspect, double degrees, double fill) {
  for (int pass = 0; pass < 2; ++pass) {
    const double ext = sweepExtent(zone, c, aspect, degrees);
    if (!(ext > 0.0)) break;
    c.viewAngle = 2.0 * glm::degrees(std::atan(std::tan(glm::radians(c.viewAngle) / 2.0) * ext / fill));
  }
  return c;
}

void pvdTable(const std::vector<std::string>& files) {
  const double sweep = 3.0 * (gWarmup + gFrames);
  std::printf(
      "\n## Peer comparison, 640x480 (first frame; median of %d rotating frames after %d warm-up, 3 deg/frame; "
      "median of %d new time steps)\n\n",
      gFrames, gWarmup, gSteps);
  std::printf(
      "camera: sphere = bounding sphere fills 95 %% of the view (fitCamera), grid = projected nodes fill 95 %% of "
      "the window over the %.0f deg orbit (the peers' framing); view %g,%g%s. grid extent: the largest |NDC| of the "
      "projected nodes over the orbit (1 = window edge; the peers' is 0.95). sample distance: box diagonal / 500, or "
      "half the smallest voxel side of a 256^3 lattice over the box (the peers' gpu256 step) in the last row.\n\n",
      sweep, gViewAz, gViewEl,
      gUpZ ? " in a z-up frame (azimuth about +z from -y, as VTK's Azimuth/Elevation)" : ", y up");
  std::printf(
      "| volume | budget | warp | mode | camera | variant | grid extent | first s | frame s | frames/s | new step s | "
      "warp build s | sample distance |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  for (const std::string& file : files) {
    auto v = fileVolume(file);
    if (!v) continue;
    const auto values = v->field(0);
    render::Scene base = defaultScene(*v->zone, values);
    {  // defaultScene's sphere fit, from --view; --up z maps +y -> +z and +z -> -y (a right-handed turn about x)
      const glm::dvec3 d = render::orbitDirection(gViewAz, gViewEl);
      base.camera = render::fitCamera(v->zone->bounds(), gUpZ ? glm::dvec3{d.x, -d.z, d.y} : d,
                                      gUpZ ? glm::dvec3{0, 0, 1} : glm::dvec3{0, 1, 0}, 640.0 / 480.0,
                                      render::Projection::Perspective, 30.0, 0.95);
    }
    struct Row {
      std::int64_t budget;
      render::RenderMode mode;
      bool gridFit = false;    // the peers' framing instead of the sphere fit
      bool halfVoxel = false;  // the peers' gpu256 step: half the smallest voxel side of 256^3 over the box
    };
    const std::vector<Row> rows = {
        {128, render::RenderMode::Raycast},       {128, render::RenderMode::Resampled},
        {256, render::RenderMode::Raycast},       {256, render::RenderMode::Resampled},
        {256, render::RenderMode::Raycast, true}, {256, render::RenderMode::Raycast, true, true},
    };
    std::shared_ptr<const warp::Warp> warp;
    std::int64_t warpBudget = 0;
    for (const Row& row : rows) {
      if (!warp || warpBudget != row.budget) {
        warp.reset();  // free the previous warp before building the next
        warpBudget = row.budget;
        warp::BuildParams bp;
        bp.resolution = warp::resolutionForBudget(v->zone->bounds(), row.budget * row.budget * row.budget);
        auto w = warp::buildWarp(*v->zone, bp);
        if (!w) {
          std::printf("(%s: warp %lld^3: %s)\n", v->name.c_str(), static_cast<long long>(row.budget),
                      w.error().message.c_str());
          break;
        }
        warp = std::make_shared<const warp::Warp>(std::move(*w));
      }
      auto r = makeRenderer({});
      if (auto ok = r->setVolume(v->zone, warp); !ok) {
        std::printf("(%s: %s)\n", v->name.c_str(), ok.error().message.c_str());
        continue;
      }
      render::Scene s = base;
      s.mode = row.mode;
      s.resampledResolution = 256;
      if (row.gridFit) s.camera = fitToGrid(*v->zone, s.camera, 640.0 / 480.0, sweep, 0.95);
      if (row.halfVoxel) {
        const glm::dvec3 size = v->zone->bounds().size();
        s.sampleDistance = 0.5 * std::min({size.x, size.y, size.z}) / 255.0;
      }
      const double extent = sweepExtent(*v->zone, s.camera, 640.0 / 480.0, sweep);
      auto t = timeFrames(*r, *v, s, gWarmup, gSteps);
      if (!t) continue;
      std::printf("| %s | %lld^3 | %s | %s | %s | %s | %.2f | %.3f | %.3f | %.2f | %.3f | %.2f | %.4g (%s) |\n",
                  v->name.c_str(), static_cast<long long>(row.budget), warp->res.toString().c_str(),
                  row.mode == render::RenderMode::Resampled ? "resampled(256)" : render::toString(row.mode),
                  row.gridFit ? "grid" : "sphere", t->stats.variant.c_str(), extent, t->first, t->frame, 1.0 / t->frame,
                  t->step, warp->stats.seconds, s.sampleDistance,
                  row.halfVoxel ? "half voxel of 256^3" : "diagonal/500");
      std::fflush(stdout);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) gQuick = true, gFrames = 3;
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) gFrames = std::atoi(argv[++i]);
    if (!std::strcmp(argv[i], "--only") && i + 1 < argc) gOnly = argv[++i];
    if (!std::strcmp(argv[i], "--pvd") && i + 1 < argc) gPvd.emplace_back(argv[++i]);
    if (!std::strcmp(argv[i], "--warmup") && i + 1 < argc) gWarmup = std::max(0, std::atoi(argv[++i]));
    if (!std::strcmp(argv[i], "--steps") && i + 1 < argc) gSteps = std::max(1, std::atoi(argv[++i]));
    if (!std::strcmp(argv[i], "--up") && i + 1 < argc) gUpZ = !std::strcmp(argv[++i], "z");
    if (!std::strcmp(argv[i], "--view") && i + 1 < argc && std::sscanf(argv[++i], "%lf,%lf", &gViewAz, &gViewEl) != 2) {
      std::printf("--view expects AZIMUTH,ELEVATION in degrees\n");
      return 2;
    }
  }
  egl::ContextOptions options;
  auto withEnv = egl::applyEnvironment(options);
  auto context = egl::Context::create(withEnv ? *withEnv : options);
  if (!context) {
    std::printf("no EGL context: %s\n", context.error().message.c_str());
    return 1;
  }
  std::printf("# warpvis render benchmark on %s (%s)\n", context->info().glRenderer.c_str(),
              context->info().glVersion.c_str());
  if (!gPvd.empty()) {
    pvdTable(gPvd);
    return 0;
  }

  const Volume shell = shellVolume();
  std::vector<Volume> others{cylinderVolume()};
  if (auto v = realVolume("blunt fin", "blunt-fin/bluntfinxyz.bin", "blunt-fin/bluntfinq.bin", "density"))
    others.push_back(*v);
  if (auto v = realVolume("delta wing", "delta-wing/plot3d/deltaxyz.bin", "delta-wing/plot3d/deltaq.bin", "density"))
    others.push_back(*v);
  if (auto v = realVolume("LOx post", "lox-post/postxyz.bin", "lox-post/postq.bin", "momentum-y")) others.push_back(*v);
  if (auto v = realVolume("combustor", "combustor/combxyz.bin", "combustor/combq.bin", "density")) others.push_back(*v);

  const double rate = roofline();
  if (gQuick) {
    frameTable({shell}, {"128x128x64"});
  } else {
    frameTable({shell}, {"128x128x256", "256x128x256", "256x256x256"});
    frameTable(others, {""});
  }
  featureTable(shell, rate);
  std::vector<Volume> all{shell};
  all.insert(all.end(), others.begin(), others.end());
  errorTable(gQuick ? std::vector<Volume>{shell} : all);
  return 0;
}
