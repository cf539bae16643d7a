// Sustained playback: a new time step every frame at 640×480, for the tapered cylinder
// (64×64×32, 400 steps) and the shell (192×192×64, 100 steps), with the warp-texture ray caster
// on float32, unorm16 and unorm8 scalars against the `resampled` mode at 128 and 256 points
// along the longest side (which must resample the whole regular grid on the CPU and upload it
// every step). Printed as one markdown table: steps/s (from the median frame, and overall),
// bytes uploaded per step, and the ratios against both resampled modes.
//
//   build/dev/bench/warpvis_bench_playback [--quick]
//
// Steps are generated in memory (MemoryStepSource) before the timer starts: the closed-form
// fields of grid/Synthetic.h (the travelling wake on the cylinder, the orbiting blobs on the
// shell). Warp modes play through stream::Playback (prefetch thread, PBO upload); resampled
// modes take the same float steps from a float32 prefetcher and call setScalars(values).

#include <warpvis/egl/EglContext.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/stream/MovingShell.h>
#include <warpvis/stream/Playback.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

using namespace warpvis;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Case {
  std::string name;
  std::shared_ptr<stream::MemoryStepSource> source;
  std::size_t steps = 0;
  double lo = 0.0, hi = 1.0;
};

struct Row {
  std::string mode;
  double medianSeconds = 0.0, overallStepsPerSecond = 0.0;
  double bytesPerStep = 0.0;
  std::size_t failed = 0;
};

Case makeCase(const std::string& name, const grid::Zone& zone, std::size_t steps,
              const std::function<std::vector<float>(double)>& field) {
  Case c{name, std::make_shared<stream::MemoryStepSource>(name, std::vector<grid::Zone>{zone}), steps, 1e300, -1e300};
  for (std::size_t s = 0; s < steps; ++s) {
    const double t = 0.05 * double(s);
    std::vector<float> v = field(t);
    const stream::ValueRange r = stream::finiteRange(v);
    c.lo = std::min(c.lo, r.lo);
    c.hi = std::max(c.hi, r.hi);
    if (!c.source->publish(t, {std::move(v)})) std::abort();
  }
  return c;
}

render::Scene sceneFor(const grid::Zone& zone, const Case& c) {
  render::Scene s;
  s.width = 640;
  s.height = 480;
  s.camera = render::fitCamera(zone.bounds(), render::orbitDirection(30.0, 20.0), {0.0, 1.0, 0.0}, 640.0 / 480.0,
                               render::Projection::Perspective, 30.0, 0.95);
  auto tf = render::preset("viridis", c.lo, c.hi, 0.8);
  if (!tf) std::abort();
  s.transfer = *tf;
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Row playWarp(const Case& c, ScalarFormat format, const warp::BuildParams& warpParams) {
  Row row{std::string("raycast-warp ") + toString(format)};
  auto r = render::VolumeRenderer::create();
  if (!r) std::abort();
  stream::PlaybackOptions o;
  o.prefetch.format = format;
  o.prefetch.memoryBudget = std::size_t{256} << 20;
  o.warp = warpParams;
  auto play = stream::Playback::create(c.source, **r, o);
  if (!play) {
    std::fprintf(stderr, "%s\n", play.error().message.c_str());
    std::abort();
  }
  const grid::Zone& zone = *(*play)->zones().front();
  const render::Scene scene = sceneFor(zone, c);
  // One frame first: compiling the shader and uploading the warp are not playback.
  if (!(*play)->renderStep(0, scene)) std::abort();
  (*r)->resetCounters();
  std::vector<double> frames;
  const auto t0 = Clock::now();
  for (std::size_t s = 1; s < c.steps; ++s) {
    const auto f0 = Clock::now();
    auto frame = (*play)->renderStep(s, scene);
    frames.push_back(since(f0));
    if (!frame) ++row.failed;
  }
  const double total = since(t0);
  row.medianSeconds = median(frames);
  row.overallStepsPerSecond = double(frames.size()) / total;
  row.bytesPerStep = double((*r)->counters().bytes()) / double(frames.size());
  if ((*r)->counters().warpUploads != 0 || (*play)->stats().warpBuilds != 1) {
    std::fprintf(stderr, "playback re-uploaded the warp\n");
    std::abort();
  }
  return row;
}

Row playResampled(const Case& c, int side, const warp::BuildParams& warpParams) {
  Row row{"resampled " + std::to_string(side)};
  auto r = render::VolumeRenderer::create();
  if (!r) std::abort();
  auto zone = std::make_shared<const grid::Zone>(*c.source->readGrid(0, 0));
  auto w = warp::buildWarp(*zone, warpParams);
  if (!w || !(*r)->setVolume(zone, std::make_shared<const warp::Warp>(std::move(*w)))) std::abort();
  stream::PrefetchOptions po;
  po.memoryBudget = std::size_t{256} << 20;
  auto prefetcher = stream::Prefetcher::create(c.source, po);
  if (!prefetcher) std::abort();
  render::Scene scene = sceneFor(*zone, c);
  scene.mode = render::RenderMode::Resampled;
  scene.resampledResolution = side;
  std::vector<float> values(static_cast<std::size_t>(zone->dims().nodes()));
  auto show = [&](std::size_t s) {
    auto p = (*prefetcher)->get(s);
    if (!p) return false;
    std::memcpy(values.data(), (*p)->bytes.data(), (*p)->bytes.size());
    return (*r)->setScalars(values, s) && (*r)->render(scene);
  };
  if (!show(0)) std::abort();  // the lattice build (once per zone and resolution) is not playback
  (*r)->resetCounters();
  std::vector<double> frames;
  const auto t0 = Clock::now();
  for (std::size_t s = 1; s < c.steps; ++s) {
    const auto f0 = Clock::now();
    if (!show(s)) ++row.failed;
    frames.push_back(since(f0));
  }
  const double total = since(t0);
  row.medianSeconds = median(frames);
  row.overallStepsPerSecond = double(frames.size()) / total;
  row.bytesPerStep = double((*r)->counters().bytes()) / double(frames.size());
  return row;
}

void runCase(const Case& c, const warp::BuildParams& warpParams) {
  std::vector<Row> rows;
  for (ScalarFormat f : {ScalarFormat::Float32, ScalarFormat::Unorm16, ScalarFormat::Unorm8}) {
    rows.push_back(playWarp(c, f, warpParams));
  }
  rows.push_back(playResampled(c, 128, warpParams));
  rows.push_back(playResampled(c, 256, warpParams));
  const Row& r128 = rows[3];
  const Row& r256 = rows[4];
  std::printf("\n### %s, %zu steps, warp %s\n\n", c.name.c_str(), c.steps, warpParams.resolution.toString().c_str());
  std::printf(
      "| mode | steps/s (median frame) | steps/s (overall) | bytes uploaded per step | bytes vs resampled 128 / 256 "
      "| steps/s vs resampled 128 / 256 |\n| --- | --- | --- | --- | --- | --- |\n");
  for (const Row& row : rows) {
    const double sps = row.medianSeconds > 0.0 ? 1.0 / row.medianSeconds : 0.0;
    const double s128 = 1.0 / r128.medianSeconds, s256 = 1.0 / r256.medianSeconds;
    std::printf("| %s | %.2f | %.2f | %.0f | %.3f / %.3f | %.2f / %.2f |%s\n", row.mode.c_str(), sps,
                row.overallStepsPerSecond, row.bytesPerStep, row.bytesPerStep / r128.bytesPerStep,
                row.bytesPerStep / r256.bytesPerStep, sps / s128, sps / s256,
                row.failed > 0 ? (" " + std::to_string(row.failed) + " failed").c_str() : "");
  }
  std::fflush(stdout);
}

// Lagrangian playback: a moving grid brings new coordinates every step, so every step builds a
// warp and uploads it with the scalars. The table gives that rebuild cost per step.
void runMoving(bool quick) {
  stream::MovingShellParams mp;
  mp.shell.dims = quick ? grid::Dims{48, 48, 16} : grid::Dims{96, 96, 32};
  mp.steps = quick ? 4 : 13;
  auto source = std::make_shared<const stream::MovingShellSource>(mp);
  std::printf("\n### Lagrangian: moving shell %s (rotating, breathing), %zu steps\n\n",
              mp.shell.dims.toString().c_str(), mp.steps);
  std::printf(
      "| warp | frame s (median) | warp build s per step | bytes uploaded per step (warp + scalars) | warp uploads | "
      "warp builds |\n| --- | --- | --- | --- | --- | --- |\n");
  for (int side : quick ? std::vector<int>{32} : std::vector<int>{64, 128}) {
    auto r = render::VolumeRenderer::create();
    if (!r) std::abort();
    stream::PlaybackOptions o;
    o.prefetch.memoryBudget = std::size_t{256} << 20;
    o.warp.resolution = {side, side, side};
    o.warpCacheSteps = 1;  // no reuse: each step's grid is new
    auto play = stream::Playback::create(source, **r, o);
    if (!play) {
      std::fprintf(stderr, "%s\n", play.error().message.c_str());
      std::abort();
    }
    Case c{"moving shell", nullptr, mp.steps};
    auto first = source->read(0, 0);
    if (!first) std::abort();
    const auto [lo, hi] = std::minmax_element(first->begin(), first->end());
    c.lo = double(*lo);
    c.hi = double(*hi) > c.lo ? double(*hi) : c.lo + 1.0;
    auto grid0 = source->readGrid(0, 0);  // a moving grid has no zone before its first step
    if (!grid0) std::abort();
    const render::Scene scene = sceneFor(*grid0, c);
    if (!(*play)->renderStep(0, scene)) std::abort();  // compile and first upload are not playback
    (*r)->resetCounters();
    const std::size_t builds0 = (*play)->stats().warpBuilds;
    const double buildSeconds0 = (*play)->stats().warpBuildSeconds;
    std::vector<double> frames;
    for (std::size_t step = 1; step < mp.steps; ++step) {
      const auto f0 = Clock::now();
      if (!(*play)->renderStep(step, scene)) std::abort();
      frames.push_back(since(f0));
    }
    const double n = double(frames.size());
    const std::size_t builds = (*play)->stats().warpBuilds - builds0;
    std::printf("| %dx%dx%d | %.3f | %.3f | %.0f | %zu | %zu |\n", side, side, side, median(frames),
                ((*play)->stats().warpBuildSeconds - buildSeconds0) / double(std::max<std::size_t>(builds, 1)),
                double((*r)->counters().bytes()) / n, std::size_t((*r)->counters().warpUploads), builds);
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else {
      std::fprintf(stderr, "usage: %s [--quick]\n", argv[0]);
      return 2;
    }
  }
  auto context = egl::Context::create({});
  if (!context) {
    std::fprintf(stderr, "no EGL context: %s\n", context.error().message.c_str());
    return 1;
  }
  std::printf("# Playback benchmark (%s, %s)\n", context->info().glRenderer.c_str(), quick ? "quick" : "full");
  std::printf(
      "\n640x480, fixed camera (30, 20), a new step every frame; steps/s = 1 / median frame time "
      "(prefetch wait + upload + draw + readback); bytes = scalar (or resampled-grid) bytes uploaded per "
      "step; ratios are this mode's over the resampled mode's.\n");

  auto cylinder = grid::makeTaperedCylinder({});
  if (!cylinder) return 1;
  const grid::TravellingWake wake;
  const Case cyl = makeCase("tapered cylinder 64x64x32", *cylinder, quick ? 8 : 400,
                            [&](double t) { return wake.sample(*cylinder, t); });
  warp::BuildParams cylWarp;
  cylWarp.resolution = warp::resolutionForBudget(cylinder->bounds(), 128 * 128 * 128);
  runCase(cyl, cylWarp);

  grid::ShellSectorParams shellParams;
  if (quick) shellParams.dims = {96, 96, 32};
  auto shell = grid::makeShellSector(shellParams);
  if (!shell) return 1;
  const grid::OrbitingBlobs blobs = grid::OrbitingBlobs::demo();
  const Case sh = makeCase("shell " + shell->dims().toString(), *shell, quick ? 6 : 100,
                           [&](double t) { return blobs.sample(*shell, 4.0 * t); });
  warp::BuildParams shellWarp;
  shellWarp.resolution = quick ? warp::Resolution{64, 64, 128} : warp::Resolution{128, 128, 256};
  runCase(sh, shellWarp);
  runMoving(quick);
  return 0;
}
