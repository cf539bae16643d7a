// Daemon playback from files, per scalar precision (issue 17's benchmark), side by side in one run:
//   delivered steps/s  frames of a `play` at 240 fps (the protocol's most, far above the render rate), over the wall
//   time from the
//                      request to the last frame, read from disk with the page cache dropped;
//   render-only        the same frames' upload + draw + readback alone (their headers), the
//                      render thread's ceiling: delivered / render-only says how much of the
//                      reading, converting and encoding the pipeline hides behind rendering;
//   bytes per step     read (float32 values), prepared (the cache's unit) and uploaded (scalar
//                      texels), from the daemon's counters.
//
//   build/dev/bench/warpvis_bench_daemon_playback [--quick] [--dims NIxNJxNK] [--steps N] [--size WxH]
//       [--moving [--steps-per-grid K]] [--clients N]
//
// --clients N: N clients play the same steps of the same dataset at once (float32), against one
// client, side by side: the steps read from disk and their bytes per step played. The daemon's
// step cache is shared by its sessions (docs/daemon.md, "One step cache for every session"), so
// a step is read once however many play it; one prefetcher per session would read it N times.
//
// --moving: the moving shell (stream/MovingShell.h) written as a .p3d whose steps name their own
// grid files (a new grid every K steps, default 1), played twice at float32: with the daemon's
// grid read-ahead (the next generations' warps built on the builder thread while the current
// one renders) and without it (each generation built when its first step is due: in line).
// No warp disk cache, so both runs build every generation; grid_ms per step is the frames' own
// figure (upload + build the first time shown).
//
// Dataset: the project's demo shell (default 192x192x64 x 100 steps, 9.4 MB a step), generated
// into a temporary folder. The page cache is dropped for its step files before each run with
// posix_fadvise(POSIX_FADV_DONTNEED) (no root needed; `echo 3 > /proc/sys/vm/drop_caches` does
// the whole machine as root).

#include <warpvis/client/Connection.h>
#include <warpvis/daemon/Daemon.h>
#include <warpvis/grid/DemoDataset.h>
#include <warpvis/stream/MovingShell.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <thread>
#include <unistd.h>

namespace {

using namespace warpvis;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Evicts the files' pages from the page cache (written back first, so they are clean).
void dropPageCache(const std::filesystem::path& folder) {
  for (const auto& e : std::filesystem::recursive_directory_iterator(folder)) {
    if (!e.is_regular_file()) continue;
    const int fd = ::open(e.path().c_str(), O_RDONLY);
    if (fd < 0) continue;
    ::fdatasync(fd);
    ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    ::close(fd);
  }
}

[[noreturn]] void die(const std::string& what) {
  std::printf("%s\n", what.c_str());
  std::exit(1);
}

struct Run {
  std::string format;
  int frames = 0;
  double seconds = 0, renderSeconds = 0;
  double readPerStep = 0, preparedPerStep = 0, uploadedPerStep = 0;
  float scalarError = 0;
  std::uint64_t gridBuilds = 0;
  double gridMs = 0;  // the frames' grid_ms, summed
};

// Moving runs: whether the daemon builds the next grid generations ahead of playback.
struct MovingRun {
  bool moving = false;
  bool gridReadAhead = true;
};

Run play(const std::filesystem::path& folder, const std::filesystem::path& descriptor, const std::string& format,
         int steps, int width, int height, MovingRun moving = {}) {
  daemon::DaemonOptions o;
  o.server.port = 0;
  o.dataset = descriptor;
  o.datasetName = "demo";
  // Fixed grids: the first run builds the warp, the others load it. Moving grids build every
  // generation in every run (no cache), which is what is measured.
  if (!moving.moving) o.store.warpCacheDir = folder / "cache";
  o.store.gridReadAhead = moving.gridReadAhead;
  auto d = daemon::Daemon::start(o);
  if (!d) die("daemon: " + d.error().message);
  client::Endpoint e;
  e.port = (*d)->port();
  auto c = client::Connection::connect(e);
  if (!c) die("connect: " + c.error().message);
  auto wait = [&](protocol::RequestBody body) {
    auto id = (*c)->send({std::nullopt, std::move(body)});
    if (!id) die("send: " + id.error().message);
    auto m = (*c)->waitFor(*id, std::chrono::minutes(5));
    if (!m || client::isError(*m)) die(m ? client::describe(*m) : m.error().message);
    return std::move(*m);
  };
  wait(protocol::Open{"demo", {}, {}, {}});
  // Step 0 first: shaders compiled, the volume on the GPU, the scene set.
  protocol::SceneUpdate u;
  u.size = std::array<std::int64_t, 2>{width, height};
  u.quality = protocol::Quality{"jpeg", 80, "420"};
  u.scalarPrecision = format;
  u.step = 0;
  wait(u);

  dropPageCache(descriptor.parent_path());
  const daemon::Metrics& m = (*d)->metrics();
  const std::uint64_t read0 = m.stepBytesRead, prepared0 = m.stepBytesPrepared, uploaded0 = m.scalarBytesUploaded,
                      reads0 = m.stepReads;
  Run run;
  run.format = format;
  protocol::Play p;
  p.fps = 240.0;  // the protocol's most: far above what these frames can reach
  p.first = 1;
  p.last = steps - 1;
  p.loop = false;
  const auto t0 = Clock::now();
  if (!(*c)->send({std::nullopt, p})) die("play");
  for (;;) {
    auto msg = (*c)->read(std::chrono::minutes(2));
    if (!msg) die("read: " + msg.error().message);
    if (auto* f = std::get_if<client::Frame>(&*msg)) {
      ++run.frames;
      run.renderSeconds += (double(f->header.renderMs) + double(f->header.readbackMs)) / 1e3;
      run.scalarError = f->header.scalarError;
      run.gridMs += double(f->header.gridMs);
      continue;
    }
    if (client::isError(*msg)) die(client::describe(*msg));
    const json& j = std::get<json>(*msg);
    if (j.value("type", "") == "play_state" && !j.value("playing", true)) break;
  }
  run.seconds = since(t0);
  const double reads = double(m.stepReads - reads0);
  run.readPerStep = reads > 0 ? double(m.stepBytesRead - read0) / reads : 0;
  run.preparedPerStep = reads > 0 ? double(m.stepBytesPrepared - prepared0) / reads : 0;
  run.uploadedPerStep = run.frames > 0 ? double(m.scalarBytesUploaded - uploaded0) / run.frames : 0;
  run.gridBuilds = m.gridBuilds;
  (*c)->close();
  (*d)->stop();
  return run;
}

struct SharedRun {
  int clients = 0, frames = 0;
  std::uint64_t stepReads = 0, bytesRead = 0;
  double seconds = 0;
};

// `clients` sessions open the dataset, show step 0, then all play steps 1 … steps-1 at once.
SharedRun playTogether(const std::filesystem::path& folder, const std::filesystem::path& descriptor, int steps,
                       int width, int height, int clients) {
  daemon::DaemonOptions o;
  o.server.port = 0;
  o.dataset = descriptor;
  o.datasetName = "demo";
  o.store.warpCacheDir = folder / "cache";
  auto d = daemon::Daemon::start(o);
  if (!d) die("daemon: " + d.error().message);
  client::Endpoint e;
  e.port = (*d)->port();
  std::vector<std::unique_ptr<client::Connection>> connections;
  for (int k = 0; k < clients; ++k) {
    auto c = client::Connection::connect(e);
    if (!c) die("connect: " + c.error().message);
    auto wait = [&](protocol::RequestBody body) {
      auto id = (*c)->send({std::nullopt, std::move(body)});
      if (!id) die("send: " + id.error().message);
      auto m = (*c)->waitFor(*id, std::chrono::minutes(5));
      if (!m || client::isError(*m)) die(m ? client::describe(*m) : m.error().message);
    };
    wait(protocol::Open{"demo", {}, {}, {}});
    protocol::SceneUpdate u;
    u.size = std::array<std::int64_t, 2>{width, height};
    u.quality = protocol::Quality{"jpeg", 80, "420"};
    u.step = 0;
    wait(u);
    connections.push_back(std::move(*c));
  }
  dropPageCache(descriptor.parent_path());
  const daemon::Metrics& m = (*d)->metrics();
  const std::uint64_t read0 = m.stepBytesRead, reads0 = m.stepReads;
  SharedRun run;
  run.clients = clients;
  std::vector<int> frames(std::size_t(clients), 0);
  const auto t0 = Clock::now();
  std::vector<std::thread> players;
  for (int k = 0; k < clients; ++k) {
    players.emplace_back([&, k] {
      client::Connection& c = *connections[std::size_t(k)];
      protocol::Play p;
      p.fps = 240.0;
      p.first = 1;
      p.last = steps - 1;
      p.loop = false;
      if (!c.send({std::nullopt, p})) die("play");
      for (;;) {
        auto msg = c.read(std::chrono::minutes(5));
        if (!msg) die("read: " + msg.error().message);
        if (std::get_if<client::Frame>(&*msg)) {
          ++frames[std::size_t(k)];
          continue;
        }
        if (client::isError(*msg)) die(client::describe(*msg));
        const json& j = std::get<json>(*msg);
        if (j.value("type", "") == "play_state" && !j.value("playing", true)) break;
      }
    });
  }
  for (auto& t : players) t.join();
  run.seconds = since(t0);
  for (int f : frames) run.frames += f;
  run.stepReads = m.stepReads - reads0;
  run.bytesRead = m.stepBytesRead - read0;
  for (auto& c : connections) c->close();
  (*d)->stop();
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  grid::DemoParams demo;
  demo.dims = {192, 192, 64};
  demo.steps = 100;
  int width = 640, height = 480;
  bool moving = false;
  std::size_t stepsPerGrid = 1;
  int clients = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) demo.dims = {64, 48, 32}, demo.steps = 12;
    if (!std::strcmp(argv[i], "--moving")) moving = true;
    if (!std::strcmp(argv[i], "--steps-per-grid") && i + 1 < argc) stepsPerGrid = std::size_t(std::atoi(argv[++i]));
    if (!std::strcmp(argv[i], "--steps") && i + 1 < argc) demo.steps = std::atoi(argv[++i]);
    if (!std::strcmp(argv[i], "--clients") && i + 1 < argc) clients = std::atoi(argv[++i]);
    if (!std::strcmp(argv[i], "--dims") && i + 1 < argc &&
        std::sscanf(argv[++i], "%ldx%ldx%ld", &demo.dims.ni, &demo.dims.nj, &demo.dims.nk) != 3) {
      std::printf("--dims expects NIxNJxNK\n");
      return 2;
    }
    if (!std::strcmp(argv[i], "--size") && i + 1 < argc && std::sscanf(argv[++i], "%dx%d", &width, &height) != 2) {
      std::printf("--size expects WxH\n");
      return 2;
    }
  }
  if (demo.steps < 2) die("--steps: at least 2");
  const auto folder =
      std::filesystem::temp_directory_path() / ("warpvis-bench-daemon-playback-" + std::to_string(getpid()));
  if (moving) {
    stream::MovingShellParams p;
    p.shell.dims = demo.dims;
    p.steps = std::size_t(demo.steps);
    auto series = stream::writeMovingShellPlot3d(folder / "moving", "shell", p, std::max<std::size_t>(1, stepsPerGrid));
    if (!series) die("moving shell: " + series.error().message);
    std::printf(
        "# Daemon playback of a moving grid from files: moving shell %s x %d steps, a grid every %zu step(s), "
        "%dx%d JPEG q80, float32, page cache dropped\n\n",
        demo.dims.toString().c_str(), demo.steps, stepsPerGrid, width, height);
    std::printf(
        "| grid builds | frames | delivered steps/s | render-only steps/s | generations built | mean grid_ms per "
        "step |\n|---|---|---|---|---|---|\n");
    for (bool ahead : {false, true}) {
      const Run r = play(folder, *series, "float32", demo.steps, width, height, {true, ahead});
      std::printf("| %s | %d | %.2f | %.2f | %llu | %.1f |\n", ahead ? "overlapped (read ahead)" : "in line", r.frames,
                  r.frames / r.seconds, r.frames / r.renderSeconds, static_cast<unsigned long long>(r.gridBuilds),
                  r.gridMs / std::max(1, r.frames));
      std::fflush(stdout);
    }
    std::filesystem::remove_all(folder);
    return 0;
  }
  auto descriptor = grid::ensureDemoDataset(folder / "demo", demo);
  if (!descriptor) die("demo: " + descriptor.error().message);

  if (clients > 0) {
    std::printf(
        "# Sessions sharing the step cache: demo shell %s x %d steps, %dx%d JPEG q80, float32, page cache "
        "dropped\n\n| clients | frames | steps read | bytes read per step played | frames/s, all clients |\n"
        "|---|---|---|---|---|\n",
        demo.dims.toString().c_str(), demo.steps, width, height);
    for (int n : {1, clients}) {
      const SharedRun r = playTogether(folder, *descriptor, demo.steps, width, height, n);
      std::printf("| %d | %d | %llu | %.0f | %.2f |\n", n, r.frames, static_cast<unsigned long long>(r.stepReads),
                  double(r.bytesRead) / double(demo.steps - 1), r.frames / r.seconds);
      std::fflush(stdout);
    }
    std::filesystem::remove_all(folder);
    return 0;
  }
  std::printf("# Daemon playback from files: demo shell %s x %d steps, %dx%d JPEG q80, page cache dropped\n\n",
              demo.dims.toString().c_str(), demo.steps, width, height);
  std::printf(
      "| scalars | frames | delivered steps/s | render-only steps/s | delivered / render-only | read B/step | "
      "prepared B/step | uploaded B/step | scalar error |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const char* format : {"float32", "unorm16", "unorm8"}) {
    const Run r = play(folder, *descriptor, format, demo.steps, width, height);
    const double delivered = r.frames / r.seconds, renderOnly = r.frames / r.renderSeconds;
    std::printf("| %s | %d | %.2f | %.2f | %.3f | %.0f | %.0f | %.0f | %.3g |\n", format, r.frames, delivered,
                renderOnly, delivered / renderOnly, r.readPerStep, r.preparedPerStep, r.uploadedPerStep,
                double(r.scalarError));
    std::fflush(stdout);
  }
  std::filesystem::remove_all(folder);
  return 0;
}
