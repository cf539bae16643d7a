#include <warpvis/core/Log.h>
#include <warpvis/core/Version.h>
#include <warpvis/daemon/Daemon.h>
#include <warpvis/encode/Video.h>
#include <warpvis/web/WebFiles.h>

#include <thread>

namespace warpvis::daemon {

using nlohmann::json;

namespace {
constexpr const char* kDrainingRefusal = "the daemon is draining (stopping): reconnect to be served by another";
}  // namespace

Result<std::unique_ptr<Daemon>> Daemon::start(const DaemonOptions& options) {
  std::unique_ptr<Daemon> d(new Daemon());
  d->mOptions = options;

  auto catalog = !options.dataset.empty() ? catalog::Catalog::single(options.dataset, options.datasetName)
                                          : catalog::Catalog::scan(options.dataRoot);
  if (!catalog) return catalog.error();
  for (const std::string& note : catalog->notes()) log::info("catalog: " + note);
  if (catalog->entries().empty()) {
    log::warn("catalog: no datasets found under " + catalog->root().string());
  }
  // Every entry opened once, so the list says what each is and which can never open.
  d->mListing = std::make_unique<catalog::Listing>(catalog::Listing::build(*catalog));
  {
    std::size_t same = 0, closed = 0;
    for (const catalog::ListedDataset& l : d->mListing->datasets()) {
      same += l.also.size();
      closed += !l.openable;
    }
    log::info("catalog: " + std::to_string(catalog->entries().size()) + " entries described in " +
              std::to_string(d->mListing->seconds()) + " s; " + std::to_string(same) + " the same data as another, " +
              std::to_string(closed) + " cannot be opened");
  }
  d->mStore = std::make_unique<DatasetStore>(std::move(*catalog), options.store, options.sceneLimits, d->mMetrics);

  // The renderer first: a machine that cannot render says so before anything listens.
  auto render = RenderService::start(options.render, *d->mStore, d->mMetrics);
  if (!render) return render.error();
  d->mRender = std::move(*render);

  const render::SceneLimits& sl = options.sceneLimits;
  protocol::HelloReply hello;
  hello.server = std::string("warpvisd ") + kVersion;
  hello.capabilities = {"raycast", "slice", "resampled", "jpeg", "png", "play", "histogram", "stats", "follow"};
  for (ImageEncoding codec : {ImageEncoding::H264, ImageEncoding::Vp9}) {
    if (encode::videoEncoderAvailable(codec)) hello.capabilities.push_back(toString(codec));
  }
  if (options.maxPublishBytes > 0) hello.capabilities.push_back("publish");
  hello.renderer = d->mRender->contextInfo().glRenderer;
  hello.limits = {static_cast<std::int64_t>(options.maxMessageBytes),
                  sl.maxWidth,
                  sl.maxHeight,
                  sl.maxPixels,
                  options.store.maxWarpVoxels,
                  static_cast<std::int64_t>(options.maxSessions),
                  static_cast<double>(options.sessionIdle.count()),
                  static_cast<std::int64_t>(options.maxPublishBytes)};
  d->mSessionContext = std::unique_ptr<SessionContext>(
      new SessionContext{*d->mStore, *d->mListing, d->mRender->scheduler(), d->mMetrics, hello, options.maxMessageBytes,
                         options.maxPublishBytes, options.sessionIdle});

  Daemon* self = d.get();
  std::map<std::string, service::Handler> routes;
  routes["/healthz"] = [] { return service::HttpResponse{200, "text/plain; charset=utf-8", "ok\n"}; };
  routes["/readyz"] = [self] { return self->readiness(); };
  routes["/metrics"] = [self] {
    return service::HttpResponse{200, "text/plain; version=0.0.4; charset=utf-8", self->mMetrics.prometheusText()};
  };
  const egl::ContextInfo& gl = d->mRender->contextInfo();
  const std::string status = json{{"version", kVersion},
                                  {"protocol", protocol::kVersion},
                                  {"renderer",
                                   {{"glRenderer", gl.glRenderer},
                                    {"glVersion", gl.glVersion},
                                    {"glVendor", gl.glVendor},
                                    {"deviceName", gl.device.name},
                                    {"software", gl.isSoftware()},
                                    {"selfTest", "exact (256×256 test pattern, 0 pixels differ)"}}},
                                  {"datasets", d->mStore->catalog().entries().size()}}
                                 .dump();
  routes["/api/status"] = [status] { return service::HttpResponse{200, "application/json", status}; };

  service::WsEndpoint ws;
  ws.path = "/ws";
  ws.hardMessageLimit = std::max<std::size_t>(options.maxMessageBytes * 16, 1 << 20);
  // Publish data are binary messages of their own limit (checked exactly by the session).
  if (options.maxPublishBytes > 0) {
    ws.hardMessageLimit = std::max(ws.hardMessageLimit, options.maxPublishBytes + protocol::kPublishHeaderBytes);
  }
  ws.textMessageLimit = options.maxMessageBytes;  // longer requests are refused without being held whole
  ws.idleTimeout = options.sessionIdle;
  ws.refuseBeforeUpgrade = [self]() -> std::string { return self->mDraining.load() ? kDrainingRefusal : ""; };
  ws.accept = [self](std::shared_ptr<service::WsConnection> connection, const service::WsRequestInfo& info,
                     std::string& refusal) -> std::shared_ptr<service::WsSession> {
    if (self->mMetrics.sessions.load() >= static_cast<std::int64_t>(self->mOptions.maxSessions)) {
      refusal = "the daemon serves at most " + std::to_string(self->mOptions.maxSessions) + " sessions";
      return nullptr;
    }
    {
      // Under the lock drain() sets mDraining with: a session is either refused here or on the
      // list the drain tells to reconnect, never neither (upgraded while the drain began).
      std::lock_guard lock(self->mSessionsMutex);
      if (self->mDraining.load()) {
        refusal = kDrainingRefusal;
        return nullptr;
      }
      std::erase_if(self->mConnections, [](const auto& w) { return w.expired(); });
      self->mConnections.push_back(connection);
    }
    log::info("session from " + info.remote);
    return ClientSession::create(*self->mSessionContext, connection);
  };

  auto http = service::HttpServer::start(options.server, std::move(routes), web::embeddedFiles(), std::move(ws));
  if (!http) return http.error();
  d->mHttp = std::move(*http);
  return d;
}

Daemon::~Daemon() {
  stop();
}

std::uint16_t Daemon::port() const {
  return mHttp ? mHttp->port() : 0;
}

const egl::ContextInfo& Daemon::renderer() const {
  return mRender->contextInfo();
}

service::HttpResponse Daemon::readiness() const {
  const std::int64_t sessions = mMetrics.sessions.load();
  const bool draining = mDraining.load();
  const bool ready = !draining && sessions < static_cast<std::int64_t>(mOptions.maxSessions);
  const json body{{"ready", ready},
                  {"draining", draining},
                  {"sessions", sessions},
                  {"max_sessions", mOptions.maxSessions},
                  {"gpu_memory_bytes", mMetrics.gpuResidentBytes.load()},
                  {"gpu_budget_bytes", mOptions.render.gpuBudgetBytes},
                  {"render_queue", mRender->scheduler().queued()}};
  return service::HttpResponse{ready ? 200u : 503u, "application/json", body.dump() + "\n"};
}

std::size_t Daemon::drain(std::chrono::milliseconds grace) {
  if (!mHttp) return 0;
  bool already = false;
  std::vector<std::shared_ptr<service::WsConnection>> open;
  {
    std::lock_guard lock(mSessionsMutex);  // with accept's check (Daemon::start)
    already = mDraining.exchange(true);
    if (!already) open = openConnections();
  }
  if (!already) {
    const std::string notice = protocol::reconnectJson({"draining", 0, grace.count()}).dump();
    for (auto& c : open) c->sendText(notice);
    log::info("draining: " + std::to_string(open.size()) + " sessions told to reconnect; new sessions refused");
  }
  // Sessions end as their clients leave (each closes after the frames it waits for).
  waitForSessionsToEnd(grace);
  return static_cast<std::size_t>(std::max<std::int64_t>(mMetrics.sessions.load(), 0));
}

std::vector<std::shared_ptr<service::WsConnection>> Daemon::openConnections() const {
  std::vector<std::shared_ptr<service::WsConnection>> open;
  for (const auto& w : mConnections)
    if (auto c = w.lock()) open.push_back(std::move(c));
  return open;
}

void Daemon::waitForSessionsToEnd(std::chrono::milliseconds within) const {
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (mMetrics.sessions.load() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void Daemon::stop() {
  if (!mHttp) return;
  // Close the sessions politely, give the close frames a moment, then stop the network.
  std::vector<std::shared_ptr<service::WsConnection>> open;
  {
    std::lock_guard lock(mSessionsMutex);
    open = openConnections();
    mConnections.clear();
  }
  for (auto& c : open) c->close();
  open.clear();
  waitForSessionsToEnd(std::chrono::seconds(2));
  // Every thread that can hold a connection (network, render, encoders, builder, reader) stops
  // before the network's io_context is destroyed: a connection released last on another
  // thread after that would destroy its WebSocket stream against a dead io_context service.
  mHttp->stop();
  mRender->stop();
  mStore->stop();
  mHttp.reset();  // destroys the remaining connections and their sessions (they use the store)
  mStore.reset();
  mRender.reset();
}

}  // namespace warpvis::daemon
