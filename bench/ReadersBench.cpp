// Read throughput of the grid readers on the real datasets (MB/s of file read and parsed,
// including format detection and the checks every reader does).
//   build/dev/bench/warpvis_bench_readers --benchmark_repetitions=5 --benchmark_report_aggregates_only

#include <warpvis/core/Environment.h>
#include <warpvis/grid/Plot3d.h>

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {

namespace fs = std::filesystem;
using namespace warpvis::grid;

fs::path data(const char* rel) {
  return warpvis::env::dataRoot(WARPVIS_DATA_DEFAULT) / rel;
}

void readPlot3d(benchmark::State& state, const char* xyzRel, const char* qRel) {
  const fs::path xyz = data(xyzRel), q = data(qRel);
  if (!fs::exists(xyz) || !fs::exists(q)) {
    state.SkipWithError(("dataset absent: " + xyz.string() + " (set WARPVIS_DATA)").c_str());
    return;
  }
  const auto bytes = static_cast<std::int64_t>(fs::file_size(xyz) + fs::file_size(q));
  for (auto _ : state) {
    auto g = plot3d::readGrid(xyz);
    if (!g) {
      state.SkipWithError(g.error().message.c_str());
      return;
    }
    auto s = plot3d::readSolution(q, g->zones);
    benchmark::DoNotOptimize(s);
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}

BENCHMARK_CAPTURE(readPlot3d, BluntFin, "blunt-fin/bluntfinxyz.bin", "blunt-fin/bluntfinq.bin")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(readPlot3d, LoxPostIblank, "lox-post/postxyz.bin", "lox-post/postq.bin")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(readPlot3d, DeltaWing, "delta-wing/plot3d/deltaxyz.bin", "delta-wing/plot3d/deltaq.bin")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
