// warpvisd: the rendering daemon. Flags (or a config file with the same names, --config) go
// into DaemonOptions; the daemon serves the browser client, /healthz, /metrics, /api/status and
// the WebSocket protocol at /ws until SIGINT or SIGTERM.

#include <warpvis/core/Log.h>
#include <warpvis/core/Version.h>
#include <warpvis/daemon/Daemon.h>
#include <warpvis/grid/DemoDataset.h>

#include <CLI/CLI.hpp>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <random>
#include <thread>

namespace {

using namespace warpvis;

bool isLoopback(const std::string& address) {
  return address == "::1" || address.rfind("127.", 0) == 0;
}

// 128 random bits as hex: URL-safe, so it can travel as ?token= without escaping.
std::string randomToken() {
  std::random_device rd;
  std::string t;
  const char* hex = "0123456789abcdef";
  for (int i = 0; i < 32; ++i) t += hex[rd() % 16];
  return t;
}

std::filesystem::path defaultWarpCache() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::filesystem::path(x) / "warpvis" / "warps";
  if (const char* h = std::getenv("HOME"); h && *h) return std::filesystem::path(h) / ".cache" / "warpvis" / "warps";
  return "warpvis-cache";
}

int run(int argc, char** argv) {
  CLI::App app{"warpvisd: remote volume rendering of time-varying curvilinear grids"};
  daemon::DaemonOptions o;
  std::string dataRoot, datasetFile, demoDir = "warpvis-demo", warpCache, eglDevice = "auto", logLevel;
  bool insecure = false, glDebug = false;
  std::size_t gpuMiB = 4096, stepCacheMiB = 1024, warpCacheMiB = 4096;
  int sessionIdle = 3600, stopTimeout = 5, drainSeconds = 10;
  app.set_config("--config", "", "Read options from a TOML/INI file (same names as the flags)");
  app.add_option("--data-root", dataRoot, "Serve every dataset found under this folder");
  app.add_option("--dataset", datasetFile, "Serve this one dataset file instead (any format warpvis reads)");
  app.add_option("--demo", demoDir, "Folder for the generated demo dataset (used without --data-root/--dataset)");
  app.add_option("--bind", o.server.bindAddress, "Address to listen on (default 127.0.0.1)");
  app.add_option("--port", o.server.port, "TCP port (0 picks a free one)");
  app.add_option("--io-threads", o.server.ioThreads, "Network threads");
  app.add_option("--token", o.server.token, "Access token (required off loopback; generated when not given)");
  app.add_flag("--insecure", insecure, "Serve off loopback without a token (only on a trusted network)");
  app.add_option("--allow-origin", o.server.allowedOrigins, "Extra web origin allowed to open the WebSocket");
  app.add_option("--allow-host", o.server.allowedHosts,
                 "Host name the daemon answers without a token, besides localhost and IP addresses (a DNS-rebinding "
                 "guard), e.g. the name of an SSH-forwarded or proxied address");
  app.add_option("--warp-cache", warpCache, "Folder for cached warps (default ~/.cache/warpvis/warps; 'none': off)");
  app.add_option("--warp-cache-mb", warpCacheMiB,
                 "Disk bound of the warp cache: least recently used warps go past it (MiB; 0: unbounded)");
  app.add_option("--warp-voxels", o.store.defaultWarpVoxels, "Default warp voxel budget per zone (128^3)");
  app.add_option("--max-warp-voxels", o.store.maxWarpVoxels, "Largest warp a client may ask for (256^3)");
  app.add_option("--gpu-memory-mb", gpuMiB, "GPU memory budget for resident volumes (MiB)");
  app.add_option("--step-cache-mb", stepCacheMiB, "Memory for cached time steps (MiB)");
  app.add_option("--max-sessions", o.maxSessions, "Concurrent sessions");
  app.add_option("--max-message-bytes", o.maxMessageBytes, "Largest request message");
  o.maxPublishBytes = std::size_t{64} << 20;  // a 192x192x64 grid in float32 is 28 MiB
  app.add_option("--max-publish-bytes", o.maxPublishBytes,
                 "Largest in-situ publish payload (grid or step; 0: publishing off; default 64 MiB)");
  app.add_option("--live-steps", o.store.live.ringSteps, "Newest steps kept per live dataset (16)");
  app.add_option("--live-fields", o.store.live.maxFields, "Fields a live dataset may have (16)");
  app.add_option("--live-warp-voxels", o.store.live.warpVoxels, "Warp voxel budget for live grids (128^3)");
  app.add_option("--max-width", o.sceneLimits.maxWidth, "Largest frame width");
  app.add_option("--max-height", o.sceneLimits.maxHeight, "Largest frame height");
  app.add_option("--max-frame-samples", o.sceneLimits.maxSamplesPerFrame,
                 "Most samples one frame may take (pixels x samples a ray, or x slices): one request cannot hold the "
                 "render thread for minutes (default 2^35)");
  app.add_option("--band-samples", o.render.bandSamples,
                 "A frame of more samples is drawn a band of rows per turn of the render thread, other sessions' "
                 "frames in between (default 2^27, ~0.4 s of llvmpipe; 0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-resampled-points", o.sceneLimits.maxResampledPoints,
                 "Most lattice points of resampled mode (default 2^25, ~270 MB)");
  app.add_option("--session-idle", sessionIdle, "Seconds without a message before a session is closed");
  app.add_option("--stop-timeout", stopTimeout,
                 "Seconds SIGTERM/SIGINT waits for a frame or warp build in progress before the process exits "
                 "anyway (sessions are told first; a second signal exits at once)")
      ->check(CLI::Range(0, 3600));
  app.add_option("--drain-seconds", drainSeconds,
                 "Seconds SIGTERM/SIGINT gives connected clients to move to another daemon before the stop: they "
                 "are told to reconnect, frames in flight still arrive, new sessions and /readyz get 503 (0: none)")
      ->check(CLI::Range(0, 3600));
  app.add_option("--encoder-threads", o.render.encoderThreads, "JPEG encoder threads");
  app.add_option("--egl-device", eglDevice, "EGL device: auto, hardware, software or an index");
  app.add_option("--log-level", logLevel, "trace, debug, info, warn, error or off");
  app.add_flag("--gl-debug", glDebug, "Create a debug GL context and log GL debug messages");
  app.set_version_flag("--version", std::string("warpvisd ") + kVersion);
  CLI11_PARSE(app, argc, argv);

  if (!logLevel.empty()) {
    log::Level l;
    if (!log::parseLevel(logLevel, l)) {
      std::cerr << "warpvisd: --log-level '" << logLevel << "' is not trace, debug, info, warn, error or off\n";
      return 2;
    }
    log::setLevel(l);
  }
  if (!dataRoot.empty() && !datasetFile.empty()) {
    std::cerr << "warpvisd: give --data-root or --dataset, not both\n";
    return 2;
  }
  bool generatedToken = false;
  if (!isLoopback(o.server.bindAddress) && o.server.token.empty() && !insecure) {
    o.server.token = randomToken();
    generatedToken = true;
  }
  auto device = egl::optionsForDeviceFlag(eglDevice);
  if (!device) {
    std::cerr << "warpvisd: " << device.error().message << '\n';
    return 2;
  }
  o.render.context = *device;
  o.render.context.debug = glDebug;
  o.render.gpuBudgetBytes = gpuMiB << 20;
  o.store.stepCacheBytes = stepCacheMiB << 20;
  o.store.warpCacheBytes = std::uint64_t{warpCacheMiB} << 20;
  o.sessionIdle = std::chrono::seconds(sessionIdle);
  if (warpCache != "none")
    o.store.warpCacheDir = warpCache.empty() ? defaultWarpCache() : std::filesystem::path(warpCache);

  if (!dataRoot.empty()) {
    o.dataRoot = dataRoot;
  } else if (!datasetFile.empty()) {
    o.dataset = datasetFile;
  } else {
    auto demo = grid::ensureDemoDataset(demoDir);
    if (!demo) {
      std::cerr << "warpvisd: cannot create the demo dataset: " << demo.error().message << '\n';
      return 1;
    }
    o.dataset = *demo;
    o.datasetName = "demo";
  }

  // Block the stop signals before any thread starts, so only sigwait below receives them.
  sigset_t stopSignals;
  sigemptyset(&stopSignals);
  sigaddset(&stopSignals, SIGINT);
  sigaddset(&stopSignals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stopSignals, nullptr);

  auto d = daemon::Daemon::start(o);
  if (!d) {
    std::cerr << "warpvisd: " << d.error().message << '\n';
    return 1;
  }
  const std::string host =
      o.server.bindAddress.find(':') != std::string::npos ? "[" + o.server.bindAddress + "]" : o.server.bindAddress;
  const std::string query = o.server.token.empty() ? "" : "?token=" + o.server.token;
  std::cout << "warpvisd " << kVersion << " serving " << (*d)->catalog().entries().size() << " dataset(s) on "
            << (*d)->renderer().glRenderer << "\n"
            << "open http://" << host << ":" << (*d)->port() << "/" << query << std::endl;
  if (generatedToken) std::cout << "(generated access token; pass --token to choose one)" << std::endl;
  if (insecure && !isLoopback(o.server.bindAddress)) {
    std::cout << "warning: --insecure: anyone who can reach " << host << " can use this daemon" << std::endl;
  }

  int sig = 0;
  sigwait(&stopSignals, &sig);
  log::info(std::string("stopping on signal ") + std::to_string(sig));
  // First the drain (Daemon::drain): clients are told to reconnect — behind a fleet's proxy they
  // move to another daemon — and leave, usually long before --drain-seconds. Then the stop.
  // Shutdown in bounded time: a frame being drawn or a warp task cannot be cut midway, and one
  // may run for minutes, so a watchdog ends the process when stop() has not returned within
  // --stop-timeout, or at once on a second signal. Nothing is lost by that: sessions were told
  // (stop() closes them first) and warp-cache writes are atomic (a temporary file, renamed; the
  // next start removes the leftover).
  std::thread([stopSignals, stopTimeout, drainSeconds] {
    // sigtimedwait returns early (EINTR) when another signal interrupts it (the sanitizers'
    // runtimes send some): wait again for what is left, so only a timeout or a second stop
    // signal ends the process early.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(drainSeconds + stopTimeout);
    siginfo_t info;
    int again = -1;
    for (;;) {
      const auto left =
          std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      timespec wait{static_cast<time_t>(left.count() / 1000000000), static_cast<long>(left.count() % 1000000000)};
      again = sigtimedwait(&stopSignals, &info, &wait);
      if (again > 0 || errno != EINTR) break;
    }
    log::warn(again > 0 ? std::string("second stop signal: exiting now")
                        : "stop did not finish within --drain-seconds " + std::to_string(drainSeconds) +
                              " + --stop-timeout " + std::to_string(stopTimeout) +
                              " s (a frame or warp build still running): exiting now");
    std::_Exit(0);
  }).detach();
  if (drainSeconds > 0) {
    const std::size_t left = (*d)->drain(std::chrono::seconds(drainSeconds));
    if (left > 0) log::warn("drained: " + std::to_string(left) + " sessions still open are closed now");
  }
  (*d)->stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "warpvisd: unexpected error: " << e.what() << '\n';
    return 1;
  }
}
