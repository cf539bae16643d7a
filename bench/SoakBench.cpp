// The soak (issue 18): many clients on loopback for minutes, doing what users and careless
// scripts do, while the daemon's memory and each kind of client's latency are recorded.
//   orbit      a new camera as soon as the last frame came (request→frame latency recorded)
//   play       plays the steps at 10 fps for 4 s, pauses, again
//   open-close connects, opens, takes one frame, closes; again
//   slow       asks for frames but reads one only every 2 s (the daemon must not queue for it)
//   reconnect  connects, opens, asks for a frame and drops the socket without a close; again
//   stats      orbits at most once a second and asks for stats between
// Clients take the kinds in turn (client k: kind k mod 6). A client whose connection fails
// without it having asked for that is a lost session.
//
//   build/dev/bench/warpvis_bench_soak [--clients N] [--seconds S] [--size WxH]
//
// The daemon runs in this process on the project's demo dataset (its RSS is the process's: the
// clients hold at most a frame each). llvmpipe on 2 cores renders a few frames a second: what
// every client gets is its share of that, so the latencies are the render thread's queue.

#include <warpvis/client/Connection.h>
#include <warpvis/daemon/Daemon.h>
#include <warpvis/grid/DemoDataset.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>

namespace {

using namespace warpvis;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
}

double rssMiB() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      double kb = 0;
      in >> kb;
      return kb / 1024.0;
    }
    in.ignore(1 << 12, '\n');
  }
  return 0.0;
}

enum Kind { Orbit, Play, OpenClose, Slow, Reconnect, Stats, kKinds };
const char* kKindNames[kKinds] = {"orbit", "play", "open-close", "slow", "reconnect", "stats"};

struct Tally {
  std::mutex mutex;
  std::vector<double> latencyMs;  // request→frame, orbit and stats clients
  std::uint64_t operations = 0, frames = 0, lost = 0;
  std::string lastLoss;
};

struct Soak {
  std::uint16_t port = 0;
  int width = 320, height = 240;
  std::atomic<bool> stop{false};
  Tally tally[kKinds];

  std::unique_ptr<client::Connection> connectAndOpen(Kind kind) {
    client::Endpoint e;
    e.port = port;
    auto c = client::Connection::connect(e);
    if (!c) return lose(kind, "connect: " + c.error().message);
    auto id = (*c)->send({std::nullopt, protocol::Open{"demo", {}, {}, {}}});
    auto m = id ? (*c)->waitFor(*id, 5min) : Result<client::Message>(id.error());
    if (!m || client::isError(*m)) return lose(kind, "open: " + (m ? client::describe(*m) : m.error().message));
    return std::move(*c);
  }
  std::nullptr_t lose(Kind kind, const std::string& why) {
    if (stop) return nullptr;  // the end of the soak, not a loss
    std::lock_guard lock(tally[kind].mutex);
    ++tally[kind].lost;
    tally[kind].lastLoss = why;
    return nullptr;
  }
  protocol::Request scene(double azimuth) const {
    protocol::SceneUpdate u;
    u.view = std::array<double, 2>{azimuth, 20.0};
    u.size = std::array<std::int64_t, 2>{width, height};
    return {std::nullopt, u};
  }
  void count(Kind kind, std::uint64_t frames, std::optional<double> latencyMs = {}) {
    std::lock_guard lock(tally[kind].mutex);
    ++tally[kind].operations;
    tally[kind].frames += frames;
    if (latencyMs) tally[kind].latencyMs.push_back(*latencyMs);
  }

  void run(int k) {
    const Kind kind = static_cast<Kind>(k % kKinds);
    std::unique_ptr<client::Connection> c;
    for (int i = 0; !stop; ++i) {
      if (!c) c = connectAndOpen(kind);
      if (!c) {  // lost: counted; try again after a pause, as a user would
        std::this_thread::sleep_for(1s);
        continue;
      }
      const double azimuth = 13.0 * k + 7.0 * i;
      switch (kind) {
        case Orbit:
        case Stats: {
          const auto t0 = Clock::now();
          auto id = c->send(scene(azimuth));
          auto m = id ? c->waitFor(*id, 10min) : Result<client::Message>(id.error());
          if (!m || !std::holds_alternative<client::Frame>(*m)) {
            lose(kind, "frame: " + (m ? client::describe(*m) : m.error().message));
            c.reset();
            break;
          }
          count(kind, 1, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
          if (kind == Stats) {
            auto s = c->send({std::nullopt, protocol::StatsRequest{}});
            auto a = s ? c->waitFor(*s, 1min) : Result<client::Message>(s.error());
            if (!a || client::isError(*a)) lose(kind, "stats: " + (a ? client::describe(*a) : a.error().message));
            std::this_thread::sleep_for(1s);
          }
          break;
        }
        case Play: {
          protocol::Play p;
          p.fps = 10;
          p.loop = true;
          auto id = c->send({std::nullopt, p});
          std::uint64_t frames = 0;
          const auto until = Clock::now() + 4s;
          bool ok = static_cast<bool>(id);
          while (ok && Clock::now() < until && !stop) {
            auto m = c->read(30s);
            if (!m) {
              lose(kind, "play: " + m.error().message);
              ok = false;
            } else if (std::holds_alternative<client::Frame>(*m)) {
              ++frames;
            }
          }
          if (ok && c->send({std::nullopt, protocol::Pause{}})) {
            count(kind, frames);
          } else {
            c.reset();
          }
          if (c) {  // what is still on its way after the pause, then a fresh connection state
            while (c->read(200ms).hasValue()) {
            }
          }
          break;
        }
        case OpenClose: {
          auto id = c->send(scene(azimuth));
          auto m = id ? c->waitFor(*id, 10min) : Result<client::Message>(id.error());
          if (!m || !std::holds_alternative<client::Frame>(*m)) {
            lose(kind, "frame: " + (m ? client::describe(*m) : m.error().message));
          } else {
            count(kind, 1);
          }
          c.reset();  // a clean close
          break;
        }
        case Slow: {
          for (int r = 0; r < 5; ++r) (void)c->send(scene(azimuth + r));
          std::this_thread::sleep_for(2s);
          auto m = c->read(10min);  // one message every 2 s, whatever piles up
          if (!m) {
            lose(kind, "slow read: " + m.error().message);
            c.reset();
          } else {
            count(kind, std::holds_alternative<client::Frame>(*m) ? 1 : 0);
          }
          break;
        }
        case Reconnect: {
          (void)c->send(scene(azimuth));
          std::this_thread::sleep_for(300ms);
          count(kind, 0);
          c.reset();  // the destructor closes the socket; the request may still be rendering
          break;
        }
        case kKinds: break;
      }
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  int clients = 64;
  double seconds = 600;
  Soak soak;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--clients") && i + 1 < argc) clients = std::atoi(argv[++i]);
    if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = std::atof(argv[++i]);
    if (!std::strcmp(argv[i], "--size") && i + 1 < argc &&
        std::sscanf(argv[++i], "%dx%d", &soak.width, &soak.height) != 2) {
      std::printf("--size expects WxH\n");
      return 2;
    }
  }
  const auto folder = std::filesystem::temp_directory_path() / ("warpvis-bench-soak-" + std::to_string(getpid()));
  auto descriptor = grid::ensureDemoDataset(folder / "demo");
  if (!descriptor) {
    std::printf("demo: %s\n", descriptor.error().message.c_str());
    return 1;
  }
  daemon::DaemonOptions o;
  o.server.port = 0;
  o.dataset = *descriptor;
  o.datasetName = "demo";
  o.store.warpCacheDir = folder / "cache";
  o.maxSessions = static_cast<std::size_t>(clients) + 8;
  auto d = daemon::Daemon::start(o);
  if (!d) {
    std::printf("daemon: %s\n", d.error().message.c_str());
    return 1;
  }
  soak.port = (*d)->port();
  const double rssStart = rssMiB();
  std::printf("# Soak: %d clients for %.0f s on loopback, %s, demo dataset, %dx%d frames\n\n", clients, seconds,
              (*d)->renderer().glRenderer.c_str(), soak.width, soak.height);

  std::vector<std::thread> threads;
  for (int k = 0; k < clients; ++k) threads.emplace_back([&soak, k] { soak.run(k); });
  double rssPeak = rssStart;
  std::vector<double> rssSamples;
  const auto t0 = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - t0).count() < seconds) {
    std::this_thread::sleep_for(1s);
    const double r = rssMiB();
    rssPeak = std::max(rssPeak, r);
    rssSamples.push_back(r);
  }
  const double rssEnd = rssMiB();
  soak.stop = true;
  (*d)->stop();  // ends every client's wait
  for (auto& t : threads) t.join();

  std::printf("| kind | clients | operations | frames | lost sessions | request→frame ms median / p99 / max |\n");
  std::printf("|---|---|---|---|---|---|\n");
  std::uint64_t lost = 0;
  for (int k = 0; k < kKinds; ++k) {
    Tally& t = soak.tally[k];
    const int n = clients / kKinds + (k < clients % kKinds ? 1 : 0);
    lost += t.lost;
    std::printf("| %s | %d | %llu | %llu | %llu | ", kKindNames[k], n, static_cast<unsigned long long>(t.operations),
                static_cast<unsigned long long>(t.frames), static_cast<unsigned long long>(t.lost));
    if (t.latencyMs.empty()) {
      std::printf("– |\n");
    } else {
      std::printf("%.0f / %.0f / %.0f |\n", percentile(t.latencyMs, 0.5), percentile(t.latencyMs, 0.99),
                  percentile(t.latencyMs, 1.0));
    }
  }
  const double rssLastMinute =
      rssSamples.size() > 60 ? *std::max_element(rssSamples.end() - 60, rssSamples.end()) : rssEnd;
  std::printf(
      "\nRSS (daemon + clients, one process): %.0f MiB at start, peak %.0f MiB, %.0f MiB at the end "
      "(peak of the last minute %.0f MiB)\n",
      rssStart, rssPeak, rssEnd, rssLastMinute);
  for (int k = 0; k < kKinds; ++k)
    if (soak.tally[k].lost) std::printf("last loss of %s: %s\n", kKindNames[k], soak.tally[k].lastLoss.c_str());
  std::printf("frames sent %llu, dropped for slow readers %llu, sessions at the end %lld\n",
              static_cast<unsigned long long>((*d)->metrics().framesSent.load()),
              static_cast<unsigned long long>((*d)->metrics().framesDropped.load()),
              static_cast<long long>((*d)->metrics().sessions.load()));
  std::error_code ec;
  std::filesystem::remove_all(folder, ec);
  return lost == 0 ? 0 : 1;
}
