#pragma once
// warpvisd as a library: the catalog, the dataset store, the render service and the HTTP +
// WebSocket server wired together. main() parses flags into DaemonOptions and waits for a
// signal; tests start a Daemon in-process on a free port.

#include <warpvis/catalog/Listing.h>
#include <warpvis/daemon/ClientSession.h>
#include <warpvis/daemon/DatasetStore.h>
#include <warpvis/daemon/Metrics.h>
#include <warpvis/daemon/RenderService.h>
#include <warpvis/service/HttpServer.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <vector>

namespace warpvis::daemon {

struct DaemonOptions {
  service::ServerOptions server;   // bind address, port, token, origins, HTTP limits
  std::filesystem::path dataRoot;  // datasets found under here (catalog::Catalog::scan)
  std::filesystem::path dataset;   // or: a single dataset file (tests, the demo)
  std::string datasetName;         // its name (default: the file's stem)
  StoreOptions store;
  RenderServiceOptions render;
  render::SceneLimits sceneLimits;
  std::size_t maxMessageBytes = 64 * 1024;
  // The largest publish_grid / publish_step payload (in-situ publishing); 0: publishing is off.
  // warpvisd's --max-publish-bytes defaults to 256 MiB (a 192×192×64 grid as float64 is 56 MB).
  std::size_t maxPublishBytes = 0;
  std::size_t maxSessions = 64;
  std::chrono::seconds sessionIdle{3600};
};

class Daemon {
 public:
  static Result<std::unique_ptr<Daemon>> start(const DaemonOptions& options);
  ~Daemon();  // stop()
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  std::uint16_t port() const;
  const egl::ContextInfo& renderer() const;
  const catalog::Catalog& catalog() const { return mStore->catalog(); }
  LiveRegistry& live() { return mStore->live(); }
  Metrics& metrics() { return mMetrics; }
  // The first half of a graceful stop (SIGTERM; a fleet's rolling restart): from now on new
  // sessions are refused (HTTP 503) and /readyz answers 503, so the proxy sends them elsewhere;
  // every open session is told to reconnect (protocol `reconnect`) and keeps being served —
  // frames in flight arrive — until its client leaves or `grace` has passed. Returns the
  // sessions still open then (stop() closes them). Idempotent.
  std::size_t drain(std::chrono::milliseconds grace);
  bool draining() const { return mDraining.load(); }

  // /readyz: 200 when it takes sessions, 503 when draining or full; the load as JSON.
  service::HttpResponse readiness() const;

  // Closes the sessions, stops serving, joins every thread. Idempotent.
  void stop();

 private:
  Daemon() = default;
  // The connections still open (mSessionsMutex held).
  std::vector<std::shared_ptr<service::WsConnection>> openConnections() const;
  // Returns when no session is left, or after `within`.
  void waitForSessionsToEnd(std::chrono::milliseconds within) const;
  DaemonOptions mOptions;
  Metrics mMetrics;
  std::unique_ptr<catalog::Listing> mListing;
  std::unique_ptr<DatasetStore> mStore;
  std::unique_ptr<RenderService> mRender;
  std::unique_ptr<SessionContext> mSessionContext;
  std::atomic<bool> mDraining{false};
  mutable std::mutex mSessionsMutex;
  std::vector<std::weak_ptr<service::WsConnection>> mConnections;
  std::unique_ptr<service::HttpServer> mHttp;  // last: stopped and destroyed first
};

}  // namespace warpvis::daemon
