// warpvis-insitu-example: the annulus advection–diffusion simulation attached to warpvisd.
//   warpvis-insitu-example --url ws://127.0.0.1:8080 --dataset annulus --steps 2000
// It runs whether or not the daemon is there (steps are dropped per the policy while it is
// gone; it reconnects), and prints its time per step with the library attached.
//
// Built as warpvis-insitu-example-mpi (WARPVIS_EXAMPLE_MPI), the same run decomposed over MPI
// ranks: `mpirun -np 4 warpvis-insitu-example-mpi --url …` — each rank steps its slab of
// k-planes, swaps halo planes with its neighbours after every step, and publishes its own block
// of live/NAME; the daemon assembles the grid and each step from the four parts.

#include <warpvis/insitu/Publisher.h>
#ifdef WARPVIS_EXAMPLE_MPI
#include <warpvis/insitu/MpiPublisher.h>
#endif

#include "AdvectionDiffusion.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <thread>

namespace {

#ifdef WARPVIS_EXAMPLE_MPI
// After a step: each rank's edge planes to its neighbours' ghost planes (k below, k above).
void exchangeHalos(warpvis::insitu::example::AnnulusAdvectionDiffusion& sim) {  // this rank's slab
  const auto& slab = sim.slab();
  const int below = slab.rank > 0 ? slab.rank - 1 : MPI_PROC_NULL;
  const int above = slab.rank + 1 < slab.ranks ? slab.rank + 1 : MPI_PROC_NULL;
  auto first = sim.firstOwnedPlane(), last = sim.lastOwnedPlane();
  auto lower = sim.lowerGhost(), upper = sim.upperGhost();
  // Upward: my last plane to the rank above, my lower ghost from the rank below.
  MPI_Sendrecv(last.data(), static_cast<int>(last.size()), MPI_FLOAT, above, 0, lower.data(),
               static_cast<int>(lower.size()), MPI_FLOAT, below, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  MPI_Sendrecv(first.data(), static_cast<int>(first.size()), MPI_FLOAT, below, 1, upper.data(),
               static_cast<int>(upper.size()), MPI_FLOAT, above, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}
#endif

}  // namespace

int run(int argc, char** argv) {
  using namespace warpvis;
  CLI::App app{"warpvis-insitu-example: advection-diffusion on an annulus, published to warpvisd"};
  insitu::PublisherOptions o;
  o.dataset = "annulus";
  std::string dims = "64x64x32", policy = "drop";
  int steps = 1000, every = 1, queue = 4, blockMs = 1000, blocks = 1;
  double sleepMs = 0.0;
  bool noPublish = false;
  app.add_option("--url", o.url, "The daemon (ws://HOST:PORT)");
  app.add_option("--token", o.token, "Access token");
  app.add_option("--dataset", o.dataset, "Published as live/NAME");
  app.add_option("--dims", dims, "NIxNJxNK (azimuth x radius x height)");
  app.add_option("--steps", steps, "Time steps to run");
  app.add_option("--publish-every", every, "Publish every Nth step");
  app.add_option("--blocks", blocks,
                 "Cut the annulus into N slabs in k, stepped in this process and published as N zones (the blocks "
                 "`mpirun -np N` of the -mpi build publishes, one per rank)");
  app.add_option("--policy", policy, "When the queue is full: drop (the oldest) or block");
  app.add_option("--queue", queue, "Queued steps at most");
  app.add_option("--block-ms", blockMs, "Block policy: longest wait for room");
  app.add_option("--sleep-ms", sleepMs, "Extra pause per step (a slower simulation)");
  app.add_flag("--no-publish", noPublish, "Run without the library (the baseline)");
  CLI11_PARSE(app, argc, argv);

  insitu::example::AnnulusParams p;
  if (std::sscanf(dims.c_str(), "%ldx%ldx%ld", &p.dims.ni, &p.dims.nj, &p.dims.nk) != 3) {
    std::cerr << "warpvis-insitu-example: --dims '" << dims << "' is not NIxNJxNK\n";
    return 2;
  }
  if (policy != "drop" && policy != "block") {
    std::cerr << "warpvis-insitu-example: --policy is drop or block\n";
    return 2;
  }
  o.policy = policy == "block" ? insitu::OverflowPolicy::Block : insitu::OverflowPolicy::DropOldest;
  o.queueSteps = static_cast<std::size_t>(std::max(queue, 1));
  o.blockTimeout = std::chrono::milliseconds(blockMs);
  insitu::example::Slab slab;
#ifdef WARPVIS_EXAMPLE_MPI
  MPI_Comm_rank(MPI_COMM_WORLD, &slab.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &slab.ranks);
  if (slab.ranks > p.dims.nk - 1) {
    std::cerr << "warpvis-insitu-example: " << slab.ranks << " ranks cannot split " << p.dims.nk << " k-planes\n";
    return 2;
  }
#endif
  const bool first = slab.rank == 0;  // the rank that prints
  // This process's slabs: its rank's (MPI), or with --blocks the whole annulus cut into those
  // slabs and stepped here one after another — the decomposed run in one process, publishing the
  // same blocks as `mpirun -np N` (one publisher, N zones).
  std::vector<insitu::example::AnnulusAdvectionDiffusion> slabs;
  if (blocks > 1 && slab.ranks > 1) {
    std::cerr << "warpvis-insitu-example: --blocks is for one process; under MPI each rank is a block\n";
    return 2;
  }
  if (blocks > p.dims.nk - 1 || blocks < 1) {
    std::cerr << "warpvis-insitu-example: --blocks " << blocks << " cannot split " << p.dims.nk << " k-planes\n";
    return 2;
  }
  for (int b = 0; b < blocks; ++b) slabs.emplace_back(p, blocks > 1 ? insitu::example::Slab{b, blocks} : slab);
  const int blockBase = slab.ranks > 1 ? slab.rank : 0;
  std::vector<insitu::ZoneGrid> zones;
  for (std::size_t b = 0; b < slabs.size(); ++b) {
    const int index = blockBase + static_cast<int>(b);
    const bool cut = slabs.size() > 1 || slab.ranks > 1;
    zones.push_back(
        {cut ? "annulus." + std::to_string(index) : "annulus", slabs[b].zoneDims(), slabs[b].coordinates()});
  }
  std::vector<float> values;

  std::unique_ptr<insitu::Publisher> publisher;
  if (!noPublish) {
#ifdef WARPVIS_EXAMPLE_MPI
    auto pub = insitu::createMpiPublisher(o, MPI_COMM_WORLD);
#else
    auto pub = insitu::Publisher::create(o);
#endif
    if (!pub) {
      std::cerr << "warpvis-insitu-example: " << pub.error().message << '\n';
      return 2;
    }
    publisher = std::move(*pub);
    if (auto ok = publisher->publishGrid(zones); !ok) {
      std::cerr << "warpvis-insitu-example: " << ok.error().message << '\n';
      return 1;
    }
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  for (int s = 1; s <= steps; ++s) {
    for (auto& sim : slabs) sim.step();
      // The ghosts (and the shared plane each block publishes) current again.
#ifdef WARPVIS_EXAMPLE_MPI
    exchangeHalos(slabs[0]);
#else
    insitu::example::exchangeHalos(slabs);
#endif
    if (publisher && s % every == 0) {
      values.clear();
      for (const auto& sim : slabs) values.insert(values.end(), sim.temperature().begin(), sim.temperature().end());
      if (auto r = publisher->publishStep(slabs[0].time(), "temperature", values); !r) {
        std::cerr << "warpvis-insitu-example: " << r.error().message << '\n';
        return 1;
      }
    }
    if (sleepMs > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(sleepMs));
    if (s % 100 == 0) {
      double heat = 0.0;
      for (const auto& sim : slabs) heat += sim.heat();
#ifdef WARPVIS_EXAMPLE_MPI
      double local = heat;
      MPI_Reduce(&local, &heat, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
#endif
      if (first) std::cout << "step " << s << " t=" << slabs[0].time() << " heat=" << heat << std::endl;
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (slab.ranks > 1)
    std::cout << "rank " << slab.rank << " of " << slab.ranks << " (" << slabs[0].zoneDims().toString() << "): ";
  std::cout << "ran " << steps << " steps of " << p.dims.toString() << " in " << seconds
            << " s: " << 1e3 * seconds / steps << " ms/step";
  if (publisher) {
    const auto st = publisher->stats();
    std::cout << "; published " << st.published << ", sent " << st.sent << ", dropped " << st.droppedOldest << "+"
              << st.droppedTimeout << ", connects " << st.connects << ", copy "
              << 1e6 * st.copySecondsTotal / double(std::max<std::uint64_t>(st.published, 1)) << " us/step";
  }
  std::cout << std::endl;
  return 0;
}

int main(int argc, char** argv) {
#ifdef WARPVIS_EXAMPLE_MPI
  MPI_Init(&argc, &argv);
  const int status = run(argc, argv);
  MPI_Finalize();
  return status;
#else
  return run(argc, argv);
#endif
}
