// Multi-zone volumes (issue 15), printed as markdown tables, medians of rotating frames (3° of
// azimuth per frame), all on the EGL device of this machine in one run:
//  1. frame time of a shell cut into 2×2×2 and 5×5×5 abutting zones against the uncut shell at
//     the same total warp voxels (one pass over every zone);
//  2. the constricting channel's 12 zones in one pass against the sum of its zones rendered one
//     by one (each its own one-zone volume with the same warp);
//  3. GPU memory per zone (warp, scalars) and the atlases' slack;
//  4. the tapered cylinder's §4 warp error with its O-grid seam and after the seam split.
//
//   build/dev/bench/warpvis_bench_multizone [--frames N] [--quick]
//
// Real datasets come from $WARPVIS_DATA (default ../shared/data); absent ones are skipped with a
// message.

#include <warpvis/core/Environment.h>
#include <warpvis/dataset/Dataset.h>
#include <warpvis/egl/EglContext.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/grid/ZonePiece.h>
#include <warpvis/pipeline/ZoneRender.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/warp/Seams.h>
#include <warpvis/warp/WarpError.h>
#include <warpvis/warp/WarpTexture.h>

#include <glm/trigonometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

namespace {

using namespace warpvis;
using Clock = std::chrono::steady_clock;

int gFrames = 5;
bool gQuick = false;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "warpvis_bench_multizone: %s\n", what.c_str());
  std::exit(1);
}

template <class T>
T orDie(Result<T> r, const char* what) {
  if (!r) die(std::string(what) + ": " + r.error().message);
  return std::move(*r);
}

render::Scene sceneFor(const grid::Aabb& box, const std::vector<std::vector<float>>& values) {
  double lo = 1e300, hi = -1e300;
  for (const auto& vs : values)
    for (float v : vs)
      if (std::isfinite(v)) lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
  if (!(hi > lo)) hi = lo + 1.0;
  render::Scene s;
  s.width = 640;
  s.height = 480;
  s.transfer = orDie(render::preset("viridis", lo, hi, 0.8), "preset");
  s.camera = render::fitCamera(box, render::orbitDirection(30.0, 20.0), {0.0, 1.0, 0.0}, 640.0 / 480.0,
                               render::Projection::Perspective, 30.0, 0.95);
  return s;
}

// Median draw + readback of `frames` frames rotating 3° each, after one untimed first frame.
double medianFrame(render::VolumeRenderer& r, render::Scene s, const grid::Aabb& box) {
  std::vector<double> times;
  for (int f = 0; f <= gFrames; ++f) {
    s.camera = render::fitCamera(box, render::orbitDirection(30.0 + 3.0 * f, 20.0), {0.0, 1.0, 0.0}, 640.0 / 480.0,
                                 render::Projection::Perspective, 30.0, 0.95);
    auto frame = r.render(s);
    if (!frame) die("render: " + frame.error().message);
    if (f > 0) times.push_back(frame->stats.drawSeconds + frame->stats.readbackSeconds);
  }
  return median(times);
}

std::string mib(std::size_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", double(bytes) / (1024.0 * 1024.0));
  return b;
}

void shellCuts() {
  grid::ShellSectorParams p;
  p.dims = gQuick ? grid::Dims{96, 96, 32} : grid::Dims{192, 192, 64};
  auto whole = std::make_shared<const grid::Zone>(orDie(grid::makeShellSector(p), "shell"));
  const auto values = grid::OrbitingBlobs::demo().sample(*whole, 0.0);
  const std::int64_t voxels = 128 * 128 * 128;
  std::printf("## Shell %s cut into abutting zones, 640x480, warp budget 128^3 shared\n\n",
              whole->dims().toString().c_str());
  std::printf(
      "| zones | variant | frame s | vs uncut | samples per frame | ns per sample | GPU MiB (warp + scalar atlases) "
      "|\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  double uncut = 0.0;
  for (const std::array<int, 3> parts : {std::array<int, 3>{1, 1, 1}, {2, 1, 1}, {2, 2, 2}, {5, 5, 5}}) {
    std::vector<grid::Zone> zones;
    std::vector<std::vector<float>> pieceValues;
    for (const grid::NodeRange& r : grid::cutRange(grid::NodeRange::whole(whole->dims()), parts)) {
      zones.push_back(orDie(grid::subZone(*whole, r, "piece"), "piece"));
      pieceValues.push_back(grid::slicePieceScalars(whole->dims(), values, r));
    }
    // The pieces as they are (no seam splitting), warps from the shared budget.
    pipeline::ZoneSetOptions o;
    o.splitSeams = false;
    o.warpVoxels = voxels;
    const pipeline::ZoneSet set = orDie(pipeline::prepareZoneSet(zones, o), "zones");
    auto r = orDie(render::VolumeRenderer::create(), "renderer");
    if (auto ok = pipeline::loadZoneSet(*r, set, pieceValues, 0); !ok) die(ok.error().message);
    const render::Scene s = sceneFor(set.box, pieceValues);
    const double t = medianFrame(*r, s, set.box);
    if (zones.size() == 1) uncut = t;
    const render::GpuMemory m = r->gpuMemory();
    // The same frame once more with the sample counter compiled in (not timed).
    render::RendererOptions counting;
    counting.countSamples = true;
    auto rc = orDie(render::VolumeRenderer::create(counting), "renderer");
    if (auto ok = pipeline::loadZoneSet(*rc, set, pieceValues, 0); !ok) die(ok.error().message);
    auto counted = orDie(rc->render(s), "counted frame");
    const double samples = double(counted.stats.samples);
    std::printf("| %zu | %s | %.3f | %.2f | %.3g | %.2f | %s |\n", zones.size(), r->featuresFor(s).key().c_str(), t,
                t / uncut, samples, 1e9 * t / std::max(samples, 1.0), mib(m.warpAtlas + m.scalarAtlas).c_str());
  }
  std::printf("\n");
}

void channel() {
  const auto root = env::dataRoot(WARPVIS_DATA_DEFAULT);
  const auto path = root / "constricting-channel-cgns" / "sqnz_s.hdf.cgns.gz";
  auto ds = dataset::openDataset(path);
  if (!ds) {
    std::printf("(constricting channel skipped: %s)\n\n", ds.error().message.c_str());
    return;
  }
  pipeline::ZoneSetOptions o;
  o.warpVoxels = 128 * 128 * 128;
  const pipeline::ZoneSet set = orDie(pipeline::prepareZoneSet((*ds)->zones(), o), "zones");
  const auto field = orDie((*ds)->fieldIndex("Density"), "field");
  const auto values = orDie(pipeline::readPieceScalars(**ds, field, 0, set), "scalars");
  const render::Scene s = sceneFor(set.box, values);
  auto all = orDie(render::VolumeRenderer::create(), "renderer");
  if (auto ok = pipeline::loadZoneSet(*all, set, values, 0); !ok) die(ok.error().message);
  const double together = medianFrame(*all, s, set.box);
  double sum = 0.0;
  std::printf("## Constricting channel (%zu zones), 640x480, warp budget 128^3 shared\n\n", set.pieces.size());
  std::printf("| zone | dims | warp | frame s alone | GPU warp MiB | GPU scalar MiB |\n|---|---|---|---|---|---|\n");
  const render::GpuMemory mem = all->gpuMemory();
  for (std::size_t z = 0; z < set.pieces.size(); ++z) {
    auto one = orDie(render::VolumeRenderer::create(), "renderer");
    if (auto ok = one->setVolume(set.pieces[z].zone, set.pieces[z].warp); !ok) die(ok.error().message);
    if (auto ok = one->setScalars(values[z], 0); !ok) die(ok.error().message);
    // The same camera as the whole channel's: each zone where it sits in the picture.
    const double t = medianFrame(*one, s, set.box);
    sum += t;
    std::printf("| %zu | %s | %s | %.3f | %s | %s |\n", z, set.pieces[z].zone->dims().toString().c_str(),
                set.pieces[z].warp->res.toString().c_str(), t, mib(mem.zones[z].warp).c_str(),
                mib(mem.zones[z].scalar).c_str());
  }
  std::printf(
      "\nAll %zu zones in one pass: %.3f s per frame; the zones one by one: %.3f s in sum (%.2f of the sum). "
      "Atlases: warp %s MiB, scalars %s MiB, lookup grid and zone constants %s MiB.\n\n",
      set.pieces.size(), together, sum, together / sum, mib(mem.warpAtlas).c_str(), mib(mem.scalarAtlas).c_str(),
      mib(mem.lookup).c_str());
}

void cylinderSeam() {
  grid::TaperedCylinderParams p;
  p.dims = {64, 64, 32};
  const grid::Zone cylinder = orDie(grid::makeTaperedCylinder(p), "cylinder");
  const std::int64_t samples = gQuick ? 200'000 : 1'000'000;
  std::printf("## Tapered cylinder 64x64x32 (O-grid), §4 error in %% of the box diagonal, %lld Monte Carlo points\n\n",
              static_cast<long long>(samples));
  std::printf("| warp | pieces | seam crossings | mean %% | std %% | build s |\n|---|---|---|---|---|---|\n");
  for (const std::int64_t voxels : {std::int64_t{64} * 64 * 64, std::int64_t{128} * 128 * 128}) {
    for (const bool split : {false, true}) {
      pipeline::ZoneSetOptions o;
      o.splitSeams = split;
      o.warpVoxels = voxels;
      const auto t0 = Clock::now();
      const pipeline::ZoneSet set = orDie(pipeline::prepareZoneSet({cylinder}, o), "zones");
      const double build = since(t0);
      std::int64_t crossings = 0;
      for (const pipeline::ZonePiece& piece : set.pieces) crossings += piece.warp->stats.seamCrossings;
      const warp::ErrorStats c = pipeline::measureZoneSetError(set, warp::Storage::Unorm16, samples).all;
      const int side = static_cast<int>(std::lround(std::cbrt(double(voxels))));
      std::printf("| %d^3 | %zu | %lld | %.5f | %.4f | %.2f |\n", side, set.pieces.size(),
                  static_cast<long long>(crossings), c.mean, c.stddev, build);
    }
  }
  std::printf("\n(The paper's Figure 4, tapered cylinder: mean .01893 %%, std .02106 %%.)\n\n");
}

}  // namespace

int main(int argc, char** argv) {
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0) {
      gQuick = true;
      gFrames = 3;
    } else if (std::strcmp(argv[a], "--frames") == 0 && a + 1 < argc) {
      gFrames = std::max(1, std::atoi(argv[++a]));
    } else {
      std::fprintf(stderr, "usage: warpvis_bench_multizone [--frames N] [--quick]\n");
      return 2;
    }
  }
  auto context = orDie(egl::Context::create({}), "EGL context");
  std::printf("# warpvis multi-zone benchmark on %s (%s)\n\n", context.info().glRenderer.c_str(),
              context.info().glVersion.c_str());
  shellCuts();
  channel();
  cylinderSeam();
  return 0;
}
