#include <warpvis/client/Client.h>

#include <algorithm>
#include <thread>

namespace warpvis::client {

using nlohmann::json;

Error errorOf(const json& message) {
  auto e = protocol::errorFromJson(message);
  if (!e) return makeError(ErrorCode::BadData, "the daemon sent a malformed error: " + message.dump());
  ErrorCode code = ErrorCode::InvalidArgument;
  switch (e->code) {
    case protocol::ErrorCode::NotFound: code = ErrorCode::NotFound; break;
    case protocol::ErrorCode::LimitExceeded: code = ErrorCode::LimitExceeded; break;
    case protocol::ErrorCode::Unavailable: code = ErrorCode::Unavailable; break;
    case protocol::ErrorCode::Internal: code = ErrorCode::Internal; break;
    default: break;
  }
  return makeError(code, std::string("[") + protocol::toString(e->code) + "] " + e->message);
}

Result<std::unique_ptr<Client>> Client::connect(const Endpoint& endpoint, std::chrono::milliseconds timeout) {
  auto c = Connection::connect(endpoint, timeout);
  if (!c) return c.error();
  return std::unique_ptr<Client>(new Client(std::move(*c), endpoint));
}

namespace {

// Scene keys whose value is all there is to them: a later update that sets one makes the earlier
// ones moot. The others (zones, size, camera, view, fit) feed the camera's fitting, which depends
// on the order they came in, so they are replayed as they were.
void dropSuperseded(protocol::SceneUpdate& e, const protocol::SceneUpdate& u) {
  const auto drop = [](auto& earlier, const auto& later) {
    if (later) earlier.reset();
  };
  drop(e.field, u.field), drop(e.step, u.step), drop(e.transfer, u.transfer), drop(e.mode, u.mode);
  drop(e.filter, u.filter), drop(e.scalarPrecision, u.scalarPrecision), drop(e.sampleDistance, u.sampleDistance);
  drop(e.opacityUnitDistance, u.opacityUnitDistance), drop(e.slices, u.slices), drop(e.resampled, u.resampled);
  drop(e.background, u.background), drop(e.surfaces, u.surfaces), drop(e.outline, u.outline);
  drop(e.shading, u.shading), drop(e.scalarBar, u.scalarBar), drop(e.quality, u.quality), drop(e.follow, u.follow);
}

bool isEmpty(const protocol::SceneUpdate& e) {
  return !e.field && !e.zones && !e.step && !e.camera && !e.view && !e.fit && !e.transfer && !e.size && !e.mode &&
         !e.filter && !e.scalarPrecision && !e.sampleDistance && !e.opacityUnitDistance && !e.slices && !e.resampled &&
         !e.background && !e.surfaces && !e.outline && !e.shading && !e.scalarBar && !e.quality && !e.follow;
}

bool isReconnectNotice(const Message& m) {
  const auto* j = std::get_if<json>(&m);
  return j && j->value("type", "") == "reconnect";
}

}  // namespace

void Client::logScene(const protocol::SceneUpdate& update) {
  for (protocol::SceneUpdate& e : mSceneLog) dropSuperseded(e, update);
  std::erase_if(mSceneLog, isEmpty);
  mSceneLog.push_back(update);
}

Result<Message> Client::readOrMove(std::chrono::milliseconds timeout) {
  auto m = mConnection->read(timeout);
  if (m && isReconnectNotice(*m) && mReconnectWithin.count() > 0) {
    return makeError(ErrorCode::Unavailable, "the daemon asked to reconnect");
  }
  return m;
}

void Client::noteMessage(const Message& m) {
  if (isReconnectNotice(m)) mReconnectAsked = true;
}

bool Client::shouldRestore() const {
  return mReconnectWithin.count() > 0 && (mReconnectAsked || !mConnection->isOpen());
}

Result<void> Client::connectAgain(const std::string& dataset, const std::string& why) {
  Endpoint e = mEndpoint;
  e.dataset = dataset;
  mConnection->close();
  const auto deadline = std::chrono::steady_clock::now() + mReconnectWithin;
  auto wait = std::chrono::milliseconds(50);
  for (;;) {
    // A draining daemon (or a proxy that has not seen it go) refuses with 503: try again.
    auto c = Connection::connect(e, std::chrono::seconds(5));
    if (c) {
      mConnection = std::move(*c);
      mEndpoint = e;
      mReconnectAsked = false;
      return {};
    }
    if (mReconnectWithin.count() == 0 || std::chrono::steady_clock::now() + wait > deadline) {
      return makeError(c.error().code, "reconnecting (" + why + "): " + c.error().message);
    }
    std::this_thread::sleep_for(wait);
    wait = std::min(wait * 2, std::chrono::milliseconds(1000));
  }
}

Result<std::optional<std::int64_t>> Client::restore(const std::string& why) {
  if (auto ok = connectAgain(mLastOpen ? mLastOpen->dataset : mEndpoint.dataset, why); !ok) return ok.error();
  ++mReconnects;
  if (!mLastOpen) return std::optional<std::int64_t>();
  auto id = mConnection->send({std::nullopt, *mLastOpen});
  if (!id) return id.error();
  auto opened = mConnection->waitFor(*id, mTimeout);
  if (!opened) return opened.error();
  if (isError(*opened)) return errorOf(std::get<json>(*opened));
  std::optional<std::int64_t> last;
  for (const protocol::SceneUpdate& u : mSceneLog) {
    auto sent = mConnection->send({std::nullopt, u});
    if (!sent) return sent.error();
    last = *sent;
  }
  return last;
}

Result<std::unique_ptr<Client>> Client::connect(const std::string& url, const std::string& token) {
  auto e = parseUrl(url);
  if (!e) return e.error();
  if (!token.empty()) e->token = token;
  return connect(*e);
}

Result<json> Client::answerJson(protocol::RequestBody body, const std::function<void(const Message&)>& other) {
  const std::string type = protocol::typeName(body);
  auto id = mConnection->send({std::nullopt, std::move(body)});
  if (!id) return id.error();
  auto m = mConnection->waitFor(*id, mTimeout, other);
  if (!m) return m.error();
  const auto* j = std::get_if<json>(&*m);
  if (!j) return makeError(ErrorCode::BadData, type + ": expected a JSON answer, got " + describe(*m));
  if (isError(*m)) return errorOf(*j);
  return *j;
}

Result<protocol::HelloReply> Client::hello(const std::string& clientName) {
  auto j = answerJson(protocol::Hello{protocol::kVersion, clientName});
  if (!j) return j.error();
  return protocol::helloFromJson(*j);
}

Result<std::vector<protocol::DatasetSummary>> Client::list() {
  auto j = answerJson(protocol::ListDatasets{});
  if (!j) return j.error();
  return protocol::datasetsFromJson(*j);
}

Result<protocol::Opened> Client::open(const protocol::Open& request, const ProgressFn& progress) {
  // Routed: a connection for another dataset (or none named) moves to one for this dataset, so a
  // fleet's proxy sends it to the daemon of this dataset. One daemon: a new handshake, ~1 ms.
  if (request.dataset != mEndpoint.dataset) {
    if (auto ok = connectAgain(request.dataset, "routing to " + request.dataset); !ok) return ok.error();
  }
  mLastOpen = request;
  mSceneLog.clear();
  auto j = answerJson(request, [&](const Message& m) {
    const auto* pj = std::get_if<json>(&m);
    if (!progress || !pj || pj->value("type", "") != "progress") return;
    if (auto p = protocol::progressFromJson(*pj)) progress(*p);
  });
  if (!j) return j.error();
  return protocol::openedFromJson(*j);
}

Result<Frame> Client::scene(const protocol::SceneUpdate& update) {
  logScene(update);
  std::optional<std::int64_t> id;
  if (shouldRestore()) {
    auto last = restore("the daemon asked");
    if (!last) return last.error();
    id = *last;
  } else if (auto sent = mConnection->send({std::nullopt, update})) {
    id = *sent;
  } else if (mReconnectWithin.count() == 0) {
    return sent.error();
  }
  auto m = id ? mConnection->waitFor(*id, mTimeout, [&](const Message& o) { noteMessage(o); })
              : Result<Message>(makeError(ErrorCode::Unavailable, "the connection is closed"));
  // Lost before the frame came (the daemon was killed, or closed after its drain): the frame of
  // the restored view on a new connection answers instead.
  if (!m && mReconnectWithin.count() > 0) {
    auto last = restore(m.error().message);
    if (!last) return last.error();
    if (!*last) return makeError(ErrorCode::Internal, "scene: nothing to replay after reconnecting");
    m = mConnection->waitFor(**last, mTimeout, [&](const Message& o) { noteMessage(o); });
  }
  if (!m) return m.error();
  if (auto* f = std::get_if<Frame>(&*m)) return std::move(*f);
  if (isError(*m)) return errorOf(std::get<json>(*m));
  return makeError(ErrorCode::BadData, "scene: expected a frame, got " + describe(*m));
}

Result<std::size_t> Client::play(const protocol::Play& request, const std::function<bool(const Frame&)>& onFrame) {
  if (shouldRestore()) {
    if (auto r = restore("the daemon asked"); !r) return r.error();
  }
  auto id = mConnection->send({std::nullopt, request});
  if (!id && mReconnectWithin.count() == 0) return id.error();
  std::size_t frames = 0;
  std::optional<std::int64_t> lastStep;
  protocol::Play resumed = request;
  for (;;) {
    // Asked to move (a drain): at once, not when the daemon closes — playback frames never end.
    auto m = id ? readOrMove(mTimeout) : Result<Message>(id.error());
    if (!m && mReconnectWithin.count() > 0) {
      // Lost mid-playback: the view back on a new connection, playback from the next step.
      if (auto r = restore(m.error().message); !r) return r.error();
      if (lastStep) {
        const std::int64_t next = *lastStep + resumed.stride;
        const bool past = resumed.last && (resumed.stride > 0 ? next > *resumed.last : next < *resumed.last);
        if (past && !resumed.loop) return frames;
        if (!past) resumed.first = next;
      }
      id = mConnection->send({std::nullopt, resumed});
      if (!id) return id.error();
      continue;
    }
    if (!m) return m.error();
    noteMessage(*m);
    if (auto* f = std::get_if<Frame>(&*m)) {
      if (f->header.requestId != *id) continue;
      lastStep = f->header.step;
      ++frames;
      if (!onFrame(*f)) {
        if (auto p = pause(); !p) return p.error();
        return frames;
      }
      continue;
    }
    const json& j = std::get<json>(*m);
    if (j.value("id", json()) != json(*id)) continue;
    if (isError(*m)) {
      if (frames == 0) return errorOf(j);
      continue;  // a step that could not be read: playback goes on
    }
    if (j.value("type", "") == "play_state" && !j.value("playing", true)) return frames;
  }
}

Result<protocol::PlayState> Client::pause() {
  auto j = answerJson(protocol::Pause{});
  if (!j) return j.error();
  return protocol::playStateFromJson(*j);
}

Result<Frame> Client::nextFrame(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return makeError(ErrorCode::Unavailable, "no frame in time");
    auto m = readOrMove(left);
    // A follower that lost its daemon: the view (and its `follow`) back on a new connection. Not
    // on the caller's own timeout (the read used up what was left): that is "no frame in time".
    if (!m && mReconnectWithin.count() > 0 && std::chrono::steady_clock::now() < deadline) {
      if (auto r = restore(m.error().message); !r) return r.error();
      continue;
    }
    if (!m) return m.error();
    noteMessage(*m);
    if (auto* f = std::get_if<Frame>(&*m)) return std::move(*f);
    if (isError(*m)) return errorOf(std::get<json>(*m));
  }
}

Result<protocol::Published> Client::publish(protocol::RequestBody body, std::span<const std::uint8_t> payload) {
  const std::string type = protocol::typeName(body);
  auto id = mConnection->send({std::nullopt, std::move(body)});
  if (!id) return id.error();
  const auto head = protocol::makePublishHeader({*id, payload.size()});
  if (auto ok = mConnection->sendBinary(head, payload); !ok) return ok.error();
  auto m = mConnection->waitFor(*id, mTimeout);
  if (!m) return m.error();
  const auto* j = std::get_if<json>(&*m);
  if (!j) return makeError(ErrorCode::BadData, type + ": expected `published`, got " + describe(*m));
  if (isError(*m)) return errorOf(*j);
  return protocol::publishedFromJson(*j);
}

Result<protocol::Published> Client::publishGrid(const protocol::PublishGrid& request,
                                                std::span<const std::uint8_t> payload) {
  return publish(request, payload);
}

Result<protocol::Published> Client::publishStep(const protocol::PublishStep& request, std::span<const float> values) {
  return publish(request, {reinterpret_cast<const std::uint8_t*>(values.data()), values.size_bytes()});
}

// ---------------------------------------------------------------------------------------------

Result<std::unique_ptr<AsyncClient>> AsyncClient::connect(const Endpoint& endpoint) {
  auto c = Client::connect(endpoint);
  if (!c) return c.error();
  return std::unique_ptr<AsyncClient>(new AsyncClient(std::move(*c)));
}

AsyncClient::AsyncClient(std::unique_ptr<Client> client) : mClient(std::move(client)), mThread([this] { run(); }) {}

AsyncClient::~AsyncClient() {
  {
    std::lock_guard lock(mMutex);
    mStopping = true;
  }
  mWake.notify_all();
  mThread.join();
}

void AsyncClient::run() {
  for (;;) {
    std::function<void()> call;
    {
      std::unique_lock lock(mMutex);
      mWake.wait(lock, [&] { return mStopping || !mCalls.empty(); });
      if (mCalls.empty()) return;
      call = std::move(mCalls.front());
      mCalls.pop_front();
    }
    call();
  }
}

template <class T>
std::future<T> AsyncClient::enqueue(std::function<T(Client&)> call) {
  auto task = std::make_shared<std::packaged_task<T()>>([this, call = std::move(call)] { return call(*mClient); });
  auto future = task->get_future();
  {
    std::lock_guard lock(mMutex);
    mCalls.push_back([task] { (*task)(); });
  }
  mWake.notify_one();
  return future;
}

std::future<Result<protocol::HelloReply>> AsyncClient::hello() {
  return enqueue<Result<protocol::HelloReply>>([](Client& c) { return c.hello(); });
}
std::future<Result<std::vector<protocol::DatasetSummary>>> AsyncClient::list() {
  return enqueue<Result<std::vector<protocol::DatasetSummary>>>([](Client& c) { return c.list(); });
}
std::future<Result<protocol::Opened>> AsyncClient::open(protocol::Open request, Client::ProgressFn progress) {
  return enqueue<Result<protocol::Opened>>(
      [request = std::move(request), progress = std::move(progress)](Client& c) { return c.open(request, progress); });
}
std::future<Result<Frame>> AsyncClient::scene(protocol::SceneUpdate update) {
  return enqueue<Result<Frame>>([update = std::move(update)](Client& c) { return c.scene(update); });
}
std::future<Result<std::size_t>> AsyncClient::play(protocol::Play request, std::function<bool(const Frame&)> onFrame) {
  return enqueue<Result<std::size_t>>(
      [request, onFrame = std::move(onFrame)](Client& c) { return c.play(request, onFrame); });
}
std::future<Result<protocol::Published>> AsyncClient::publishStep(protocol::PublishStep request,
                                                                  std::vector<float> values) {
  return enqueue<Result<protocol::Published>>(
      [request = std::move(request), values = std::move(values)](Client& c) { return c.publishStep(request, values); });
}

}  // namespace warpvis::client
