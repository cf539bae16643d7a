// In-situ publishing costs (Google Benchmark):
//   BM_PublishStep/NI/NJ/NK     the simulation's cost of publishStep (the bounded copy into the
//                               queue), with the sender and an in-process daemon running; the
//                               counter step_pct is that cost as % of the example solver's step.
//   BM_SolverStep/NI/NJ/NK      the example solver's time per step (the 100 % reference).
//   BM_PublishToFrame/NI/NJ/NK  publishStep until a following client has a frame of that step
//                               (send, daemon ingest, render 320×240, encode JPEG, receive).
//   BM_StepAssembly/RANKS       one step of the 64×64×32 annulus cut in 4 blocks reaching the
//                               daemon: RANKS 1 is one connection sending the 4 blocks whole,
//                               RANKS 4 four connections (the ranks) sending a block each, the
//                               daemon assembling; the difference is what parallel publishing
//                               adds per step.

#include <warpvis/client/Client.h>
#include <warpvis/daemon/Daemon.h>
#include <warpvis/insitu/Publisher.h>

#include "AdvectionDiffusion.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

namespace {

using namespace warpvis;
using Clock = std::chrono::steady_clock;

daemon::Daemon& sharedDaemon() {
  static std::unique_ptr<daemon::Daemon> d = [] {
    const auto root = std::filesystem::temp_directory_path() / "warpvis-insitu-bench";
    std::filesystem::create_directories(root);
    daemon::DaemonOptions o;
    o.server.port = 0;
    o.dataRoot = root;
    o.maxPublishBytes = std::size_t{256} << 20;
    o.store.live.warpVoxels = 64 * 64 * 64;
    auto started = daemon::Daemon::start(o);
    if (!started) {
      std::fprintf(stderr, "daemon: %s\n", started.error().message.c_str());
      std::exit(1);
    }
    return std::move(*started);
  }();
  return *d;
}

insitu::example::AnnulusParams paramsOf(const benchmark::State& state) {
  insitu::example::AnnulusParams p;
  p.dims = {state.range(0), state.range(1), state.range(2)};
  return p;
}

void BM_SolverStep(benchmark::State& state) {
  insitu::example::AnnulusAdvectionDiffusion sim(paramsOf(state));
  for (auto _ : state) sim.step();
}

void BM_PublishStep(benchmark::State& state) {
  const auto params = paramsOf(state);
  insitu::example::AnnulusAdvectionDiffusion sim(params);
  // The solver's step time, for the percentage: the median of warm steps (a few cold ones first,
  // then at least 20 steps and 0.2 s), as BM_SolverStep measures it.
  for (int i = 0; i < 3; ++i) sim.step();
  std::vector<double> steps;
  const auto s0 = Clock::now();
  while (steps.size() < 20 || std::chrono::duration<double>(Clock::now() - s0).count() < 0.2) {
    const auto t0 = Clock::now();
    sim.step();
    steps.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  const double stepSeconds = steps[steps.size() / 2];
  insitu::PublisherOptions o;
  o.url = "ws://127.0.0.1:" + std::to_string(sharedDaemon().port());
  o.dataset = "bench-" + params.dims.toString();
  o.report = [](const std::string&) {};
  auto pub = insitu::Publisher::create(o);
  if (!pub || !(*pub)->publishGrid({{"annulus", params.dims, sim.coordinates()}})) {
    state.SkipWithError("publisher");
    return;
  }
  double t = sim.time();
  for (auto _ : state) {
    t += 1.0;
    auto r = (*pub)->publishStep(t, "temperature", sim.temperature());
    benchmark::DoNotOptimize(r);
  }
  const auto st = (*pub)->stats();
  const double perStep = st.copySecondsTotal / double(std::max<std::uint64_t>(st.published, 1));
  state.counters["us"] = perStep * 1e6;
  state.counters["solver_ms"] = stepSeconds * 1e3;
  state.counters["step_pct"] = 100.0 * perStep / stepSeconds;
  state.counters["dropped"] = double(st.droppedOldest);
  state.SetBytesProcessed(state.iterations() * params.dims.nodes() * 4);
}

void BM_PublishToFrame(benchmark::State& state) {
  const auto params = paramsOf(state);
  insitu::example::AnnulusAdvectionDiffusion sim(params);
  const std::string name = "latency-" + params.dims.toString();
  insitu::PublisherOptions o;
  o.url = "ws://127.0.0.1:" + std::to_string(sharedDaemon().port());
  o.dataset = name;
  o.queueSteps = 64;
  o.report = [](const std::string&) {};
  auto pub = insitu::Publisher::create(o);
  if (!pub || !(*pub)->publishGrid({{"annulus", params.dims, sim.coordinates()}})) {
    state.SkipWithError("publisher");
    return;
  }
  double t = 0.0;
  if (!(*pub)->publishStep(t, "temperature", sim.temperature())) {
    state.SkipWithError("publishStep");
    return;
  }
  (*pub)->flush(std::chrono::seconds(60));
  auto c = client::Client::connect(o.url);
  if (!c) {
    state.SkipWithError("client");
    return;
  }
  Result<protocol::Opened> opened = makeError(ErrorCode::Unavailable, "");
  for (int i = 0; i < 600 && !opened; ++i) {
    opened = (*c)->open({"live/" + name, std::nullopt, std::nullopt, std::nullopt});
    if (!opened) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  protocol::SceneUpdate follow;
  follow.follow = true;
  follow.size = std::array<std::int64_t, 2>{320, 240};
  if (!opened || !(*c)->scene(follow)) {
    state.SkipWithError("open/follow");
    return;
  }
  std::uint32_t step = 0;
  for (auto _ : state) {
    sim.step();
    t += 1.0;
    ++step;
    const auto t0 = Clock::now();
    if (!(*pub)->publishStep(t, "temperature", sim.temperature())) {
      state.SkipWithError("publishStep");
      return;
    }
    for (;;) {
      auto f = (*c)->nextFrame(std::chrono::seconds(60));
      if (!f) {
        state.SkipWithError(f.error().message.c_str());
        return;
      }
      if (f->header.step >= step) break;
    }
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - t0).count());
  }
}

void BM_StepAssembly(benchmark::State& state) {
  const int ranks = static_cast<int>(state.range(0));
  insitu::example::AnnulusParams params;
  params.dims = {64, 64, 32};
  std::vector<insitu::example::AnnulusAdvectionDiffusion> slabs;
  for (int r = 0; r < 4; ++r) slabs.emplace_back(params, insitu::example::Slab{r, 4});
  const std::string name = "assembly-" + std::to_string(ranks);
  const std::string url = "ws://127.0.0.1:" + std::to_string(sharedDaemon().port());
  std::vector<std::unique_ptr<client::Client>> clients;
  for (int c = 0; c < ranks; ++c) {
    auto cl = client::Client::connect(url);
    if (!cl) {
      state.SkipWithError("client");
      return;
    }
    clients.push_back(std::move(*cl));
  }
  const auto bytes = [](const std::vector<double>& v) {
    return std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(v.data()), v.size() * 8);
  };
  if (ranks == 1) {
    protocol::PublishGrid g{name, {}, "float64"};
    std::vector<double> xyz;
    for (int r = 0; r < 4; ++r) {
      const auto d = slabs[r].zoneDims();
      g.zones.push_back({"annulus." + std::to_string(r), {d.ni, d.nj, d.nk}});
      xyz.insert(xyz.end(), slabs[r].coordinates().begin(), slabs[r].coordinates().end());
    }
    if (!clients[0]->publishGrid(g, bytes(xyz))) state.SkipWithError("grid");
  } else {
    for (int r = 0; r < 4; ++r) {
      const auto d = slabs[r].zoneDims();
      protocol::PublishGrid g{name, {{"annulus." + std::to_string(r), {d.ni, d.nj, d.nk}}}, "float64", r, 4};
      if (!clients[r]->publishGrid(g, bytes(slabs[r].coordinates()))) state.SkipWithError("grid");
    }
  }
  std::vector<float> joined;
  for (const auto& slab : slabs) joined.insert(joined.end(), slab.temperature().begin(), slab.temperature().end());
  static double time[5] = {};  // per RANKS, on from the last run: steps go forward in time
  double& t = time[ranks];
  for (auto _ : state) {
    t += 1.0;
    if (ranks == 1) {
      auto p = clients[0]->publishStep({name, t, "temperature"}, joined);
      if (!p) state.SkipWithError(p.error().message.c_str());
      continue;
    }
    for (int r = 0; r < 4; ++r) {
      auto p = clients[r]->publishStep({name, t, "temperature", r}, slabs[r].temperature());
      if (!p) state.SkipWithError(p.error().message.c_str());
      if (p && r == 3 && !p->step) state.SkipWithError("the last part did not assemble the step");
    }
  }
}

}  // namespace

BENCHMARK(BM_SolverStep)->Args({64, 64, 32})->Args({192, 192, 64})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PublishStep)->Args({64, 64, 32})->Args({192, 192, 64})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PublishToFrame)
    ->Args({64, 64, 32})
    ->Args({192, 192, 64})
    ->UseManualTime()
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond);

BENCHMARK(BM_StepAssembly)->Arg(1)->Arg(4)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
