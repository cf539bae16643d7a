// warpvis-insitu-example: the annulus advection–diffusion simulation attached to warpvisd.
//   warpvis-insitu-example --url ws://127.0.0.1:8080 --dataset annulus --steps 2000
// It runs whether or not the daemon is there (steps are dropped per the policy while it is
// gone; it reconnects), and prints its time per step with the library attached.

#include <warpvis/insitu/Publisher.h>

#include "AdvectionDiffusion.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <thread>

int main(int argc, char** argv) {
  using namespace warpvis;
  CLI::App app{"warpvis-insitu-example: advection-diffusion on an annulus, published to warpvisd"};
  insitu::PublisherOptions o;
  o.dataset = "annulus";
  std::string dims = "64x64x32", policy = "drop";
  int steps = 1000, every = 1, queue = 4, blockMs = 1000;
  double sleepMs = 0.0;
  bool noPublish = false;
  app.add_option("--url", o.url, "The daemon (ws://HOST:PORT)");
  app.add_option("--token", o.token, "Access token");
  app.add_option("--dataset", o.dataset, "Published as live/NAME");
  app.add_option("--dims", dims, "NIxNJxNK (azimuth x radius x height)");
  app.add_option("--steps", steps, "Time steps to run");
  app.add_option("--publish-every", every, "Publish every Nth step");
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
  insitu::example::AnnulusAdvectionDiffusion sim(p);

  std::unique_ptr<insitu::Publisher> publisher;
  if (!noPublish) {
    auto pub = insitu::Publisher::create(o);
    if (!pub) {
      std::cerr << "warpvis-insitu-example: " << pub.error().message << '\n';
      return 2;
    }
    publisher = std::move(*pub);
    if (auto ok = publisher->publishGrid({{"annulus", p.dims, sim.coordinates()}}); !ok) {
      std::cerr << "warpvis-insitu-example: " << ok.error().message << '\n';
      return 1;
    }
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  for (int s = 1; s <= steps; ++s) {
    sim.step();
    if (publisher && s % every == 0) {
      if (auto r = publisher->publishStep(sim.time(), "temperature", sim.temperature()); !r) {
        std::cerr << "warpvis-insitu-example: " << r.error().message << '\n';
        return 1;
      }
    }
    if (sleepMs > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(sleepMs));
    if (s % 100 == 0) std::cout << "step " << s << " t=" << sim.time() << " heat=" << sim.heat() << std::endl;
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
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
