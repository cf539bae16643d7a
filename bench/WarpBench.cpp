// Warp build time and error, the paper's Figure 4 cases (§6: "< 20 minutes" for its largest
// warps; our target: 256^3 for the 192x192x64 shell in under 5 s on a 2-core machine).
//   build/dev/bench/warpvis_bench_warp --benchmark_repetitions=3 --benchmark_report_aggregates_only
// Counters: voxels classified, and the §4 error (Monte Carlo, 10^6 points + all interior centres,
// RGBA16 storage) in % of the bounding-box diagonal, measured once per case outside the timing.

#include <warpvis/core/Environment.h>
#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/warp/Warp.h>
#include <warpvis/warp/WarpError.h>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>

namespace {

using namespace warpvis;

const grid::Zone* shellZone() {
  static std::unique_ptr<grid::Zone> zone = [] {
    grid::ShellSectorParams p;  // the paper's KDPhrd-sized 192x192x64 spherical shell
    auto z = grid::makeShellSector(p);
    return std::make_unique<grid::Zone>(std::move(*z));
  }();
  return zone.get();
}

const grid::Zone* bluntFinZone() {
  static std::unique_ptr<grid::Zone> zone = []() -> std::unique_ptr<grid::Zone> {
    const auto path = env::dataRoot(WARPVIS_DATA_DEFAULT) / "blunt-fin/bluntfinxyz.bin";
    auto g = grid::plot3d::readGrid(path);
    if (!g) return nullptr;
    return std::make_unique<grid::Zone>(std::move(g->zones[0]));
  }();
  return zone.get();
}

void buildCase(benchmark::State& state, const grid::Zone* zone, warp::Resolution res, warp::Method method) {
  if (zone == nullptr) {
    state.SkipWithError("dataset absent (set WARPVIS_DATA)");
    return;
  }
  const warp::BuildParams params{res, method, 0};
  Result<warp::Warp> w = makeError(ErrorCode::Internal, "not built");
  for (auto _ : state) {
    w = warp::buildWarp(*zone, params);
    if (!w) {
      state.SkipWithError(w.error().message.c_str());
      return;
    }
  }
  state.counters["voxels"] = static_cast<double>(res.voxels());
  state.counters["interior"] = static_cast<double>(w->stats.interior);
  state.counters["boundary"] = static_cast<double>(w->stats.boundary);
  const warp::WarpError e = warp::measureError(*zone, *w, warp::pack(*w, warp::Storage::Unorm16), {1'000'000, 1, 0});
  state.counters["err_mean_pct"] = e.all.mean;
  state.counters["err_std_pct"] = e.all.stddev;
  state.counters["err_p99_pct"] = e.all.p99;
  state.counters["err_max_pct"] = e.all.max;
}

#define WARP_CASE(name, zoneFn, nx, ny, nz, method)                                                \
  BENCHMARK_CAPTURE(buildCase, name, zoneFn(), warp::Resolution{nx, ny, nz}, warp::Method::method) \
      ->Unit(benchmark::kMillisecond)                                                              \
      ->Iterations(1)

WARP_CASE(Shell192x192x64_128x128x256_trilinear, shellZone, 128, 128, 256, Trilinear);
WARP_CASE(Shell192x192x64_256x128x256_trilinear, shellZone, 256, 128, 256, Trilinear);
WARP_CASE(Shell192x192x64_256x256x256_trilinear, shellZone, 256, 256, 256, Trilinear);
WARP_CASE(Shell192x192x64_256x256x256_tetra, shellZone, 256, 256, 256, Tetra);
WARP_CASE(BluntFin_64x64x64_trilinear, bluntFinZone, 64, 64, 64, Trilinear);
WARP_CASE(BluntFin_128x128x128_trilinear, bluntFinZone, 128, 128, 128, Trilinear);
WARP_CASE(BluntFin_256x128x128_trilinear, bluntFinZone, 256, 128, 128, Trilinear);
WARP_CASE(BluntFin_128x128x128_tetra, bluntFinZone, 128, 128, 128, Tetra);

}  // namespace

BENCHMARK_MAIN();
