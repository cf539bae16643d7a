#include <warpvis/core/Log.h>
#include <warpvis/daemon/ClientSession.h>
#include <warpvis/pipeline/FieldChoice.h>

#include <cmath>
#include <utility>

namespace warpvis::daemon {

using nlohmann::json;

std::shared_ptr<ClientSession> ClientSession::create(SessionContext& context,
                                                     std::weak_ptr<service::WsConnection> connection) {
  std::shared_ptr<ClientSession> s(new ClientSession(context, std::move(connection)));
  s->mSlot = context.scheduler.addSession(s);
  context.metrics.sessions++;
  context.metrics.sessionsTotal++;
  return s;
}

ClientSession::ClientSession(SessionContext& context, std::weak_ptr<service::WsConnection> connection)
    : mContext(context), mConnection(std::move(connection)) {}

ClientSession::~ClientSession() {
  if (!mClosed) onClose();
}

void ClientSession::onClose() {
  if (mClosed) return;
  mClosed = true;
  DatasetStore::OpenTicket wanted;  // released after the lock: nobody here waits for the open any more
  {
    std::lock_guard lock(mMutex);
    wanted = std::move(mOpenTicket);
  }
  wanted.reset();
  if (mLiveToken) mContext.store.live().unsubscribe(mLiveToken);
  mContext.scheduler.removeSession(mSlot);
  mContext.metrics.sessions--;
}

void ClientSession::send(const json& message) {
  if (auto c = mConnection.lock()) c->sendText(message.dump());
}

namespace {
// Removes `prefix` + '/' from `message` wherever it occurs, writing `as` instead.
void replaceAll(std::string& message, const std::string& prefix, const std::string& as) {
  if (prefix.empty() || prefix == "/") return;
  const std::string needle = prefix.back() == '/' ? prefix : prefix + "/";
  for (auto at = message.find(needle); at != std::string::npos; at = message.find(needle, at + as.size())) {
    message.replace(at, needle.size(), as);
  }
}
}  // namespace

std::string clientSafeMessage(std::string message, const std::filesystem::path& dataRoot,
                              const std::filesystem::path& warpCache) {
  // The server's layout is not the client's business: paths inside the data root read as the
  // dataset-relative names a client opens, the warp cache as "<warp cache>/".
  replaceAll(message, warpCache.string(), "<warp cache>/");
  replaceAll(message, dataRoot.string(), "");
  return message;
}

void ClientSession::sendError(std::optional<std::int64_t> id, protocol::ErrorCode code, std::string message) {
  message =
      clientSafeMessage(std::move(message), mContext.store.catalog().root(), mContext.store.options().warpCacheDir);
  mContext.metrics.errorsSent++;
  {
    std::lock_guard lock(mMutex);
    ++mErrors;
  }
  send(protocol::errorJson(id, {code, std::move(message)}));
}

void ClientSession::onMessage(std::string_view data, bool binary) {
  if (binary) {
    if (!mPending) {
      return sendError(std::nullopt, protocol::ErrorCode::BadMessage,
                       "binary messages are not requests: send JSON text (protocol version " +
                           std::to_string(protocol::kVersion) +
                           "); binary data follows only a publish_grid or publish_step request");
    }
    return onPublishData({reinterpret_cast<const std::uint8_t*>(data.data()), data.size()});
  }
  if (mPending) {
    auto pending = std::move(*mPending);
    mPending.reset();
    if (!pending.refused) {
      sendError(pending.id, protocol::ErrorCode::BadMessage,
                std::string(protocol::typeName(pending.request)) +
                    ": its binary data must follow it at once (a text message came first)");
    }
  }
  auto parsed = protocol::parseRequest(data, mContext.maxMessageBytes);
  if (auto* failure = std::get_if<protocol::ParseFailure>(&parsed)) {
    return sendError(failure->id, failure->error.code, failure->error.message);
  }
  const protocol::Request& request = std::get<protocol::Request>(parsed);
  const auto id = request.id;
  const bool work = !std::holds_alternative<protocol::Hello>(request.body) &&
                    !std::holds_alternative<protocol::ListDatasets>(request.body) &&
                    !std::holds_alternative<protocol::StatsRequest>(request.body);
  const auto now = std::chrono::steady_clock::now();
  if (work) {
    mLastWork = now;
  } else if (now - mLastWork > mContext.idle) {
    // Issue 18: a client sending hello more often than the idle time kept its slot forever.
    log::info("session " + std::to_string(mSlot) + ": no work asked for " + std::to_string(mContext.idle.count()) +
              " s; closed");
    sendError(id, protocol::ErrorCode::LimitExceeded,
              "no work asked for over " + std::to_string(mContext.idle.count()) +
                  " s (hello, list_datasets and stats do not count): the session is closed");
    if (auto c = mConnection.lock()) c->close();
    return;
  }
  std::visit(
      [&](const auto& body) {
        using T = std::decay_t<decltype(body)>;
        if constexpr (std::is_same_v<T, protocol::Hello>) {
          if (body.version != protocol::kVersion) {
            return sendError(id, protocol::ErrorCode::VersionMismatch,
                             "this daemon speaks protocol version " + std::to_string(protocol::kVersion) +
                                 ", the client " + std::to_string(body.version));
          }
          if (!body.client.empty()) log::debug("session " + std::to_string(mSlot) + ": client " + body.client);
          send(protocol::helloJson(id, mContext.hello));
        } else if constexpr (std::is_same_v<T, protocol::ListDatasets>) {
          std::vector<protocol::DatasetSummary> list;
          for (const catalog::ListedDataset& e : mContext.listing.datasets()) {
            list.push_back({e.name, e.description, e.also, e.openable, e.reason});
          }
          for (auto& e : mContext.store.live().list()) list.push_back(std::move(e));
          send(protocol::datasetsJson(id, list));
        } else if constexpr (std::is_same_v<T, protocol::Open> || std::is_same_v<T, protocol::SceneUpdate> ||
                             std::is_same_v<T, protocol::Play> || std::is_same_v<T, protocol::HistogramRequest>) {
          handle(id, body);
        } else if constexpr (std::is_same_v<T, protocol::Pause>) {
          const auto step = mContext.scheduler.pause(mSlot);
          std::lock_guard lock(mMutex);
          if (step) mView.scene.step = *step;
          send(protocol::playStateJson(id, {false, 0.0, static_cast<std::int64_t>(mView.scene.step)}));
        } else if constexpr (std::is_same_v<T, protocol::StatsRequest>) {
          send(protocol::statsJson(id, statsJson()));
        } else if constexpr (std::is_same_v<T, protocol::KeyframeRequest>) {
          handle(id, body);
        } else if constexpr (std::is_same_v<T, protocol::PublishGrid> || std::is_same_v<T, protocol::PublishStep>) {
          handlePublish(id, body);
        }
      },
      request.body);
}

void ClientSession::handle(std::optional<std::int64_t> id, const protocol::Open& open) {
  // Which daemon of a fleet serves which dataset is read off this line (tests/deploy/fleet.sh).
  log::info("session " + std::to_string(mSlot) + " opens '" + open.dataset + "'");
  WarpRequest warp;
  warp.voxels = open.warpVoxels.value_or(mContext.store.options().defaultWarpVoxels);
  if (open.warpMethod) {
    auto m = warp::parseMethod(*open.warpMethod);
    if (!m) return sendError(id, protocol::ErrorCode::InvalidArgument, "open.warp_method: " + m.error().message);
    warp.method = *m;
  }
  // Checked before queueing, so a bad name is refused at once even while a warp builds.
  if (LiveRegistry::isLive(open.dataset)) {
    if (!mContext.store.live().exists(open.dataset)) {
      return sendError(id, protocol::ErrorCode::NotFound,
                       "no live dataset '" + open.dataset + "' (nothing was published under that name)");
    }
  } else if (auto entry = mContext.store.catalog().find(open.dataset); !entry) {
    return sendError(id, protocol::fromCoreError(entry.error().code), entry.error().message);
  }
  std::uint64_t generation = 0;
  {
    std::lock_guard lock(mMutex);
    generation = ++mOpenGeneration;
  }
  std::weak_ptr<ClientSession> weak = weak_from_this();
  auto field = open.field;
  DatasetStore::OpenTicket ticket = mContext.store.open(
      open.dataset, warp,
      [weak, id](const protocol::Progress& p) {
        if (auto self = weak.lock()) self->send(protocol::progressJson(id, p));
      },
      [weak, id, generation, field](Result<std::shared_ptr<const OpenedDataset>> ds) {
        auto self = weak.lock();
        if (!self) return;
        {
          std::lock_guard lock(self->mMutex);
          if (generation != self->mOpenGeneration) return;  // superseded by a later open
        }
        if (!ds) return self->sendError(id, protocol::fromCoreError(ds.error().code), ds.error().message);
        self->opened(id, std::move(*ds), field);
      },
      mSlot);  // the builder takes sessions in turns
  // This session wants that open until it asks for another or closes: the previous ticket goes
  // now (its build stops when no other session wants it), this one with the session.
  DatasetStore::OpenTicket previous;
  {
    std::lock_guard lock(mMutex);
    previous = std::exchange(mOpenTicket, std::move(ticket));
  }
}

// On the builder thread: the dataset is open; make the starting view and tell the client.
void ClientSession::opened(std::optional<std::int64_t> id, std::shared_ptr<const OpenedDataset> ds,
                           std::optional<std::string> fieldName) {
  std::optional<std::size_t> requested;
  if (fieldName) {
    auto f = ds->data->fieldIndex(*fieldName);
    if (!f) return sendError(id, protocol::ErrorCode::NotFound, "open.field: " + f.error().message);
    requested = *f;
  }
  // A live dataset starts at its newest step (older ones may have left its ring).
  const std::size_t firstStep = ds->live ? ds->context.steps - 1 : 0;
  // The field (the first that is not constant, unless one was asked for) and its display range
  // over every zone shown (the first picture shows them all; flat zones have no pieces).
  std::vector<std::size_t> shown;
  for (const ZoneSource& source : ds->sources) {
    if (shown.empty() || shown.back() != source.datasetZone) shown.push_back(source.datasetZone);
  }
  std::vector<std::vector<float>> weights;
  for (std::size_t z : shown) weights.push_back(*ds->nodeWeights[z]);
  auto choice = pipeline::chooseField(*ds->data, firstStep, shown, requested, weights);
  if (!choice) return sendError(id, protocol::fromCoreError(choice.error().code), choice.error().message);
  const std::size_t field = choice->field;
  ViewState view = defaultView(ds->context, field, choice->summary);
  view.scene.step = firstStep;
  // A catalog entry may carry its own starting scene (scene-message keys).
  if (auto entry = ds->live ? Result<const catalog::Entry*>(makeError(ErrorCode::NotFound, ""))
                            : mContext.store.catalog().find(ds->name);
      entry && (*entry)->defaultScene.is_object()) {
    json j = (*entry)->defaultScene;
    j["type"] = "scene";
    auto parsed = protocol::parseRequest(j.dump(), std::size_t{1} << 20);
    if (auto* r = std::get_if<protocol::Request>(&parsed)) {
      auto v = applyUpdate(std::get<protocol::SceneUpdate>(r->body), view, ds->context);
      if (v) {
        view = *v;
      } else {
        log::warn("catalog entry " + ds->name + ": default scene ignored: " + v.error().message);
      }
    } else {
      log::warn("catalog entry " + ds->name +
                ": default scene ignored: " + std::get<protocol::ParseFailure>(parsed).error.message);
    }
  }
  protocol::Opened o;
  o.dataset = ds->name;
  o.fields = ds->context.fields;
  for (const auto& s : ds->data->steps()) o.times.push_back(s.time);
  // The dataset's zones: a whole rendered zone is one, the pieces of a split one come from it.
  for (std::size_t r = 0; r < ds->zones.size(); ++r) {
    const ZoneSource& source = ds->sources[r];
    if (r > 0 && ds->sources[r - 1].datasetZone == source.datasetZone) continue;  // a later seam piece
    const grid::Zone& z = source.whole ? *ds->zones[r] : ds->data->zones()[source.datasetZone];
    const auto& b = z.bounds();
    o.zones.push_back(
        {z.name(), {z.dims().ni, z.dims().nj, z.dims().nk}, {b.lo.x, b.lo.y, b.lo.z}, {b.hi.x, b.hi.y, b.hi.z}});
  }
  for (const auto& w : ds->warps) o.warps.push_back(w.summary);
  o.scene = toJson(view, ds->context);
  o.notes = ds->notes;
  o.warnings = ds->warnings;
  o.notes.insert(o.notes.end(), choice->notes.begin(), choice->notes.end());
  o.summary = fieldSummary(choice->summary, boxOfZones(ds->context, {}));
  std::uint64_t oldToken = 0, newToken = 0;
  if (ds->live) {
    std::weak_ptr<ClientSession> weak = weak_from_this();
    newToken = mContext.store.live().subscribe(ds->name, [weak](const std::shared_ptr<const OpenedDataset>& snap) {
      if (auto self = weak.lock()) self->liveUpdated(snap);
    });
  }
  {
    std::lock_guard lock(mMutex);
    mContext.scheduler.pause(mSlot);            // a new dataset ends playback of the old one
    mContext.scheduler.requestKeyframe(mSlot);  // and starts a video stream's picture anew
    mDataset = std::move(ds);
    mView = view;
    mFollowId.reset();
    oldToken = mLiveToken;
    mLiveToken = newToken;
  }
  if (oldToken) mContext.store.live().unsubscribe(oldToken);
  send(protocol::openedJson(id, o));
}

void ClientSession::liveUpdated(const std::shared_ptr<const OpenedDataset>& snap) {
  ViewState view;
  std::optional<std::int64_t> followId;
  {
    std::lock_guard lock(mMutex);
    if (!mDataset || mDataset->name != snap->name || mDataset->liveVersion >= snap->liveVersion) return;
    mDataset = snap;
    if (!mView.follow) return;
    mView.scene.step = snap->context.steps - 1;
    view = mView;
    followId = mFollowId;
  }
  mContext.scheduler.submit(mSlot, snap, view, followId);
}

void ClientSession::handlePublish(std::optional<std::int64_t> id, protocol::RequestBody request) {
  PendingPublish pending{id, request, 0, false};
  auto refuse = [&](protocol::ErrorCode code, std::string message) {
    pending.refused = true;
    mPending = std::move(pending);
    sendError(id, code, std::move(message));
  };
  const std::string type = protocol::typeName(request);
  if (mContext.maxPublishBytes == 0) {
    return refuse(protocol::ErrorCode::Unavailable,
                  type + ": publishing is off on this daemon (start warpvisd with --max-publish-bytes)");
  }
  if (const auto* grid = std::get_if<protocol::PublishGrid>(&request)) {
    pending.bytes = protocol::publishPayloadBytes(*grid);
  } else {
    const auto& step = std::get<protocol::PublishStep>(request);
    auto zones = mContext.store.live().zonesOf(step.dataset, step.rank);
    if (!zones) return refuse(protocol::fromCoreError(zones.error().code), zones.error().message);
    pending.bytes = protocol::publishPayloadBytes(step, *zones);
  }
  if (pending.bytes > mContext.maxPublishBytes) {
    return refuse(protocol::ErrorCode::LimitExceeded,
                  type + ": " + std::to_string(pending.bytes) + " bytes of data are over the daemon's limit of " +
                      std::to_string(mContext.maxPublishBytes) + " (--max-publish-bytes)");
  }
  mPending = std::move(pending);
}

void ClientSession::onPublishData(std::span<const std::uint8_t> data) {
  PendingPublish pending = std::move(*mPending);
  mPending.reset();
  if (pending.refused) return;
  const std::string type = protocol::typeName(pending.request);
  auto header = protocol::readPublishHeader(data);
  if (!header) return sendError(pending.id, protocol::ErrorCode::BadMessage, type + ": " + header.error().message);
  if (header->requestId != pending.id.value_or(-1)) {
    return sendError(pending.id, protocol::ErrorCode::BadMessage,
                     type + ": the data is for request " + std::to_string(header->requestId) + ", not " +
                         std::to_string(pending.id.value_or(-1)));
  }
  if (header->payloadBytes != pending.bytes) {
    return sendError(pending.id, protocol::ErrorCode::InvalidArgument,
                     type + ": " + std::to_string(header->payloadBytes) + " bytes of data, the request needs " +
                         std::to_string(pending.bytes));
  }
  const auto payload = data.subspan(protocol::kPublishHeaderBytes);
  auto published =
      std::holds_alternative<protocol::PublishGrid>(pending.request)
          ? mContext.store.live().publishGrid(std::get<protocol::PublishGrid>(pending.request), payload, mSlot)
          : mContext.store.live().publishStep(std::get<protocol::PublishStep>(pending.request), payload);
  if (!published) {
    return sendError(pending.id, protocol::fromCoreError(published.error().code), published.error().message);
  }
  send(protocol::publishedJson(pending.id, *published));
}

std::pair<std::shared_ptr<const OpenedDataset>, ViewState> ClientSession::openView() {
  std::lock_guard lock(mMutex);
  return {mDataset, mView};
}

void ClientSession::handle(std::optional<std::int64_t> id, const protocol::SceneUpdate& update) {
  auto [ds, view] = openView();
  if (!ds) return sendError(id, protocol::ErrorCode::NotOpen, "scene: open a dataset first");
  auto next = applyUpdate(update, view, ds->context);
  if (!next) return sendError(id, protocol::fromCoreError(next.error().code), next.error().message);
  {
    std::lock_guard lock(mMutex);
    if (!mDataset || mDataset->name != ds->name || (!ds->live && mDataset != ds)) return;  // another was opened
    if (mDataset->live) {
      // A live step may have arrived meanwhile: steps only grow, so the delta holds for it.
      ds = mDataset;
      if (next->follow) next->scene.step = ds->context.steps - 1;
    }
    mView = *next;
    if (update.follow || update.step) mFollowId = next->follow ? id : std::nullopt;
  }
  mContext.scheduler.submit(mSlot, ds, *next, id);
}

void ClientSession::handle(std::optional<std::int64_t> id, const protocol::KeyframeRequest&) {
  auto [ds, view] = openView();
  if (!ds) return sendError(id, protocol::ErrorCode::NotOpen, "keyframe: open a dataset first");
  mContext.scheduler.requestKeyframe(mSlot);
  mContext.scheduler.submit(mSlot, ds, view, id);  // unchanged: the last picture, encoded as a keyframe
}

void ClientSession::handle(std::optional<std::int64_t> id, const protocol::Play& play) {
  auto [ds, view] = openView();
  if (!ds) return sendError(id, protocol::ErrorCode::NotOpen, "play: open a dataset first");
  const auto steps = static_cast<std::int64_t>(ds->context.steps);
  PlayRequest p;
  p.fps = play.fps;
  p.first = static_cast<std::size_t>(play.first.value_or(0));
  p.last = static_cast<std::size_t>(play.last.value_or(steps - 1));
  p.stride = static_cast<std::size_t>(play.stride);
  p.loop = play.loop;
  if (static_cast<std::int64_t>(p.last) >= steps || p.first > p.last) {
    return sendError(id, protocol::ErrorCode::InvalidArgument,
                     "play: steps " + std::to_string(p.first) + ".." + std::to_string(p.last) +
                         " are not a range within 0.." + std::to_string(steps - 1));
  }
  mContext.scheduler.play(mSlot, ds, view, p, id);
  send(protocol::playStateJson(id, {true, p.fps, static_cast<std::int64_t>(view.scene.step)}));
}

void ClientSession::handle(std::optional<std::int64_t> id, const protocol::HistogramRequest& request) {
  auto [ds, view] = openView();
  if (!ds) return sendError(id, protocol::ErrorCode::NotOpen, "histogram: open a dataset first");
  std::size_t field = view.field;
  if (request.field) {
    auto f = ds->data->fieldIndex(*request.field);
    if (!f) return sendError(id, protocol::ErrorCode::NotFound, "histogram.field: " + f.error().message);
    field = *f;
  }
  const std::size_t step = request.step ? static_cast<std::size_t>(*request.step) : view.scene.step;
  if (step >= ds->context.steps) {
    return sendError(
        id, protocol::ErrorCode::NotFound,
        "histogram.step: " + std::to_string(step) + " is outside 0.." + std::to_string(ds->context.steps - 1));
  }
  // Over the visible zones.
  std::vector<std::size_t> zones = view.scene.zones;
  if (zones.empty()) {
    for (std::size_t z = 0; z < ds->context.zoneBoxes.size(); ++z) zones.push_back(z);
  }
  std::weak_ptr<ClientSession> weak = weak_from_this();
  mContext.store.onReader([weak, ds, field, step, zones, id, request] {
    auto self = weak.lock();
    if (!self) return;
    std::vector<std::vector<float>> zoneValues;
    for (std::size_t z : zones) {
      auto v = ds->data->readScalars(field, step, z);
      if (!v) return self->sendError(id, protocol::fromCoreError(v.error().code), v.error().message);
      zoneValues.push_back(std::move(*v));
    }
    protocol::Histogram h;
    if (!request.log) {  // the summary is of the values, not of their logs: once, with the linear one
      std::vector<std::vector<float>> weights;
      for (std::size_t z : zones) weights.push_back(*ds->nodeWeights[z]);
      h.summary = fieldSummary(render::summariseValues(zoneValues, weights), boxOfZones(ds->context, zones));
    }
    h.field = ds->context.fields[field];
    h.step = static_cast<std::int64_t>(step);
    h.log = request.log;
    double lo = INFINITY, hi = -INFINITY;
    for (const std::vector<float>& zv : zoneValues)
      for (float v : zv) {
        if (!std::isfinite(v) || (request.log && v <= 0.0f)) continue;
        const double x = request.log ? std::log10(double(v)) : double(v);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    if (!(lo <= hi)) lo = 0.0, hi = 1.0;
    h.lo = request.log ? std::pow(10.0, lo) : lo;
    h.hi = request.log ? std::pow(10.0, hi) : hi;
    h.counts.assign(static_cast<std::size_t>(request.bins), 0);
    const double width = hi > lo ? (hi - lo) / double(request.bins) : 1.0;
    for (const std::vector<float>& zv : zoneValues)
      for (float v : zv) {
        if (!std::isfinite(v) || (request.log && v <= 0.0f)) {
          ++h.nonFinite;
          continue;
        }
        const double x = request.log ? std::log10(double(v)) : double(v);
        auto bin = static_cast<std::int64_t>((x - lo) / width);
        bin = std::clamp<std::int64_t>(bin, 0, request.bins - 1);
        ++h.counts[static_cast<std::size_t>(bin)];
      }
    self->send(protocol::histogramJson(id, h));
  });
}

json ClientSession::statsJson() {
  const auto c = mContext.scheduler.counters();
  auto conn = mConnection.lock();
  std::lock_guard lock(mMutex);
  return {{"session",
           {{"frames", mFrames},
            {"frame_bytes", mFrameBytes},
            {"reused", mReused},
            {"errors", mErrors},
            {"dropped", conn ? conn->droppedFrames() : 0},
            {"last_render_ms", mLastRenderMs},
            {"last_encode_ms", mLastEncodeMs},
            {"last_queue_ms", mLastQueueMs}}},
          {"daemon",
           {{"rendered", c.rendered},
            {"reused", c.reused},
            {"coalesced", c.coalesced},
            {"sessions", mContext.metrics.sessions.load()},
            {"render_p50_ms", mContext.metrics.renderSeconds.quantile(0.5) * 1e3},
            {"renderer", mContext.hello.renderer}}}};
}

void ClientSession::frameReady(std::shared_ptr<const std::vector<std::uint8_t>> message, const FrameReport& r) {
  mContext.metrics.framesSent++;
  mContext.metrics.bytesSent += message->size();
  {
    std::lock_guard lock(mMutex);
    ++mFrames;
    mFrameBytes += message->size();
    if (r.reused) {
      ++mReused;
    } else {
      mLastRenderMs = r.renderSeconds * 1e3;
      mLastEncodeMs = r.encodeSeconds * 1e3;
    }
    mLastQueueMs = r.queueSeconds * 1e3;
  }
  if (auto c = mConnection.lock()) {
    c->sendFrame(std::move(message), r.sent);
  } else if (r.sent) {
    r.sent();  // nobody to write it to: it will never be written
  }
}

void ClientSession::renderFailed(std::optional<std::int64_t> id, const protocol::ProtocolError& error) {
  sendError(id, error.code, error.message);
}

void ClientSession::playStateChanged(std::optional<std::int64_t> id, const protocol::PlayState& state) {
  {
    std::lock_guard lock(mMutex);
    mView.scene.step = static_cast<std::size_t>(state.step);
  }
  send(protocol::playStateJson(id, state));
}

}  // namespace warpvis::daemon
