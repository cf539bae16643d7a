#include <warpvis/client/Client.h>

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
  return std::unique_ptr<Client>(new Client(std::move(*c)));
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
  auto j = answerJson(request, [&](const Message& m) {
    const auto* pj = std::get_if<json>(&m);
    if (!progress || !pj || pj->value("type", "") != "progress") return;
    if (auto p = protocol::progressFromJson(*pj)) progress(*p);
  });
  if (!j) return j.error();
  return protocol::openedFromJson(*j);
}

Result<Frame> Client::scene(const protocol::SceneUpdate& update) {
  auto id = mConnection->send({std::nullopt, update});
  if (!id) return id.error();
  auto m = mConnection->waitFor(*id, mTimeout);
  if (!m) return m.error();
  if (auto* f = std::get_if<Frame>(&*m)) return std::move(*f);
  if (isError(*m)) return errorOf(std::get<json>(*m));
  return makeError(ErrorCode::BadData, "scene: expected a frame, got " + describe(*m));
}

Result<std::size_t> Client::play(const protocol::Play& request, const std::function<bool(const Frame&)>& onFrame) {
  auto id = mConnection->send({std::nullopt, request});
  if (!id) return id.error();
  std::size_t frames = 0;
  for (;;) {
    auto m = mConnection->read(mTimeout);
    if (!m) return m.error();
    if (auto* f = std::get_if<Frame>(&*m)) {
      if (f->header.requestId != *id) continue;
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
    auto m = mConnection->read(left);
    if (!m) return m.error();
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
