// The daemon on loopback, measured side by side in one run (issue 7's benchmark):
//   1. render-only frames/s: the VolumeRenderer's upload + draw + readback alone on the daemon's
//      render thread (the ceiling), as the frame headers report it;
//   2. latency: one client, one request at a time, a new camera each (never an unchanged
//      scene); request-to-frame time minus the render, readback and encode times the frame
//      header reports = what the daemon and the network add;
//   3. delivered frames/s with 1, 4 and 16 concurrent clients, each sending a new camera as
//      soon as its last frame arrived, as a fraction of render-only frames/s.
//
//   build/dev/bench/warpvis_bench_daemon [--quick] [--seconds S] [--size WxH] [--dims NIxNJxNK]
//
// Dataset: the project's demo (a spherical-shell sector with orbiting blobs), generated into a
// temporary folder; JPEG quality 80, 4:2:0, 640x480 unless --size.

#include <warpvis/client/Connection.h>
#include <warpvis/daemon/Daemon.h>
#include <warpvis/grid/DemoDataset.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

namespace {

using namespace warpvis;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

protocol::Request sceneRequest(double azimuth, int w, int h) {
  protocol::SceneUpdate u;
  u.view = std::array<double, 2>{azimuth, 20.0};
  u.size = std::array<std::int64_t, 2>{w, h};
  u.quality = protocol::Quality{"jpeg", 80, "420"};
  return {std::nullopt, u};
}

std::unique_ptr<client::Connection> openClient(std::uint16_t port) {
  client::Endpoint e;
  e.port = port;
  auto c = client::Connection::connect(e);
  if (!c) {
    std::printf("connect: %s\n", c.error().message.c_str());
    std::exit(1);
  }
  auto id = (*c)->send({std::nullopt, protocol::Open{"demo", {}, {}, {}}});
  auto m = (*c)->waitFor(*id, std::chrono::minutes(5));
  if (!m || client::isError(*m)) {
    std::printf("open: %s\n", m ? client::describe(*m).c_str() : m.error().message.c_str());
    std::exit(1);
  }
  return std::move(*c);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10.0;
  int width = 640, height = 480;
  grid::DemoParams demo;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true, seconds = 2.0;
    if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = std::atof(argv[++i]);
    if (!std::strcmp(argv[i], "--size") && i + 1 < argc && std::sscanf(argv[++i], "%dx%d", &width, &height) != 2) {
      std::printf("--size expects WxH\n");
      return 2;
    }
    if (!std::strcmp(argv[i], "--dims") && i + 1 < argc &&
        std::sscanf(argv[++i], "%ldx%ldx%ld", &demo.dims.ni, &demo.dims.nj, &demo.dims.nk) != 3) {
      std::printf("--dims expects NIxNJxNK\n");
      return 2;
    }
  }
  if (quick) demo.dims = {48, 32, 24}, demo.steps = 4;
  const auto folder = std::filesystem::temp_directory_path() / ("warpvis-bench-daemon-" + std::to_string(getpid()));
  auto descriptor = grid::ensureDemoDataset(folder / "demo", demo);
  if (!descriptor) {
    std::printf("demo: %s\n", descriptor.error().message.c_str());
    return 1;
  }

  daemon::DaemonOptions o;
  o.server.port = 0;
  o.server.ioThreads = 1;
  o.dataset = *descriptor;
  o.datasetName = "demo";
  o.store.warpCacheDir = folder / "cache";
  auto d = daemon::Daemon::start(o);
  if (!d) {
    std::printf("daemon: %s\n", d.error().message.c_str());
    return 1;
  }
  const std::uint16_t port = (*d)->port();
  std::printf("# warpvisd on loopback: %s, demo %s x %d steps, %dx%d JPEG q80 4:2:0\n\n",
              (*d)->renderer().glRenderer.c_str(), demo.dims.toString().c_str(), demo.steps, width, height);

  // Render-only is measured where the work happens: the daemon's render thread times upload,
  // draw and readback of every frame (the frame header's render_ms + readback_ms), which is the
  // renderer alone on the daemon's own context and scene.
  auto c = openClient(port);
  std::vector<double> latency, renderReadback, encode, overhead, bytes, queue;
  const int frames = quick ? 8 : 40;
  for (int i = 0; i < frames + 2; ++i) {
    auto t0 = Clock::now();
    auto id = c->send(sceneRequest(7.0 * i, width, height));
    auto m = c->waitFor(*id);
    const double t = since(t0);
    if (!m || !std::holds_alternative<client::Frame>(*m)) {
      std::printf("frame: %s\n", m ? client::describe(*m).c_str() : m.error().message.c_str());
      return 1;
    }
    if (i < 2) continue;  // warm-up: shader compile, first upload
    const auto& h = std::get<client::Frame>(*m).header;
    latency.push_back(t * 1e3);
    renderReadback.push_back(double(h.renderMs) + double(h.readbackMs));
    queue.push_back(double(h.queueMs));
    encode.push_back(double(h.encodeMs));
    overhead.push_back(t * 1e3 - double(h.renderMs) - double(h.readbackMs) - double(h.encodeMs));
    bytes.push_back(double(std::get<client::Frame>(*m).payload.size()));
  }
  const double renderOnlyFps = 1e3 / median(renderReadback);
  std::printf("## Request-to-frame latency, one client, one request at a time (median of %d)\n\n", frames);
  std::printf(
      "| request→frame ms | queue ms | render+readback ms | JPEG encode ms | daemon+network overhead ms | JPEG bytes "
      "|\n");
  std::printf("|---|---|---|---|---|---|\n");
  std::printf("| %.2f | %.2f | %.2f | %.2f | %.2f | %.0f |\n\n", median(latency), median(queue), median(renderReadback),
              median(encode), median(overhead), median(bytes));

  std::printf("## Delivered frames/s with concurrent clients (%.0f s each, a new camera per frame)\n\n", seconds);
  std::printf("| clients | delivered frames/s | fraction of render-only (%.2f frames/s) | median request→frame ms |\n",
              renderOnlyFps);
  std::printf("|---|---|---|---|\n");
  c.reset();
  for (int clients : {1, 4, 16}) {
    std::vector<std::unique_ptr<client::Connection>> conns;
    for (int k = 0; k < clients; ++k) conns.push_back(openClient(port));
    std::atomic<int> delivered{0};
    std::vector<std::vector<double>> lat(static_cast<std::size_t>(clients));
    std::atomic<bool> stop{false};
    std::vector<std::thread> threads;
    const auto t0 = Clock::now();
    for (int k = 0; k < clients; ++k) {
      threads.emplace_back([&, k] {
        auto& conn = *conns[static_cast<std::size_t>(k)];
        for (int i = 0; !stop; ++i) {
          const auto s0 = Clock::now();
          auto id = conn.send(sceneRequest(11.0 * k + 5.0 * i, width, height));
          auto m = conn.waitFor(*id, std::chrono::minutes(2));
          if (!m) return;
          if (std::holds_alternative<client::Frame>(*m)) {
            if (since(t0) <= seconds) ++delivered, lat[static_cast<std::size_t>(k)].push_back(since(s0) * 1e3);
          }
        }
      });
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    stop = true;
    for (auto& t : threads) t.join();
    std::vector<double> all;
    for (auto& l : lat) all.insert(all.end(), l.begin(), l.end());
    const double fps = delivered / seconds;
    std::printf("| %d | %.2f | %.2f | %.1f |\n", clients, fps, fps / renderOnlyFps, median(all));
  }
  std::printf(
      "\nrender-only frames/s = 1000 / median(render + readback ms) of the latency run: the render thread's "
      "work per frame with nothing else.\n");
  (*d)->stop();
  std::error_code ec;
  std::filesystem::remove_all(folder, ec);
  return 0;
}
