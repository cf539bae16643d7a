#pragma once
// The convenience layer of the C++ client: one call per protocol exchange (hello, list, open
// with progress, scene → frame, play, publishing), answers read back through the protocol's
// parsers and `error` answers turned into errors. Client is synchronous and, like Connection,
// used from one thread; AsyncClient runs a Client on its own thread and returns futures.

#include <warpvis/client/Connection.h>

#include <condition_variable>
#include <deque>
#include <future>
#include <mutex>
#include <optional>
#include <thread>

namespace warpvis::client {

// An `error` message as an Error: "[code] message", the core code closest to the wire code.
Error errorOf(const nlohmann::json& message);

class Client {
 public:
  static Result<std::unique_ptr<Client>> connect(const Endpoint& endpoint,
                                                 std::chrono::milliseconds timeout = std::chrono::seconds(10));
  // "ws://HOST:PORT[/ws][?token=T]"; a token given here wins over the URL's.
  static Result<std::unique_ptr<Client>> connect(const std::string& url, const std::string& token = {});

  // The wait for any one answer (a warp build can take minutes on a big grid).
  void setTimeout(std::chrono::milliseconds timeout) { mTimeout = timeout; }

  // Reconnection (a fleet: the daemon was killed, or drains and sends `reconnect`): when the
  // connection is lost, or the daemon asked, scene(), play() and nextFrame() connect again
  // (backing off from 50 ms to 1 s, for at most `within`), restore the view — the last open,
  // then the scene updates since, replayed in order — and carry on: scene() returns the frame of
  // the restored view, play() resumes at the step after the last one it had. 0 (the default): off,
  // a lost connection is an error. reconnects() counts them.
  void setReconnect(std::chrono::milliseconds within) { mReconnectWithin = within; }
  std::size_t reconnects() const { return mReconnects; }

  Result<protocol::HelloReply> hello(const std::string& clientName = "warpvis-client");
  Result<std::vector<protocol::DatasetSummary>> list();
  using ProgressFn = std::function<void(const protocol::Progress&)>;
  Result<protocol::Opened> open(const protocol::Open& request, const ProgressFn& progress = {});
  // The frame answering this scene delta (JPEG/PNG bytes and metadata; Frame::decode for pixels).
  Result<Frame> scene(const protocol::SceneUpdate& update);
  // Plays and calls onFrame per played frame until playback ends or onFrame returns false
  // (then pauses). Returns the number of frames.
  Result<std::size_t> play(const protocol::Play& request, const std::function<bool(const Frame&)>& onFrame);
  Result<protocol::PlayState> pause();
  // The next frame of any request (a following session's frames of new steps).
  Result<Frame> nextFrame(std::chrono::milliseconds timeout);

  // In-situ publishing: the request, then its binary data; waits for `published`.
  Result<protocol::Published> publishGrid(const protocol::PublishGrid& request, std::span<const std::uint8_t> payload);
  Result<protocol::Published> publishStep(const protocol::PublishStep& request, std::span<const float> values);

  Connection& connection() { return *mConnection; }

 private:
  Client(std::unique_ptr<Connection> connection, Endpoint endpoint)
      : mConnection(std::move(connection)), mEndpoint(std::move(endpoint)) {}
  // A new connection to the endpoint (routed by `dataset`), retried within the reconnect bound.
  Result<void> connectAgain(const std::string& dataset, const std::string& why);
  // connectAgain, then the last open and the scene log; returns the id of the last replayed scene
  // (nullopt: none).
  Result<std::optional<std::int64_t>> restore(const std::string& why);
  // Whether a failed exchange should reconnect: reconnection on, and the connection is gone or
  // the daemon asked.
  bool shouldRestore() const;
  void noteMessage(const Message& m);  // remembers a `reconnect` notice
  // The next message; with reconnection on, a `reconnect` notice reads as a lost connection.
  Result<Message> readOrMove(std::chrono::milliseconds timeout);
  void logScene(const protocol::SceneUpdate& update);
  Result<nlohmann::json> answerJson(protocol::RequestBody body, const std::function<void(const Message&)>& other = {});
  Result<protocol::Published> publish(protocol::RequestBody body, std::span<const std::uint8_t> payload);
  std::unique_ptr<Connection> mConnection;
  Endpoint mEndpoint;
  std::chrono::milliseconds mTimeout{std::chrono::minutes(10)};
  std::chrono::milliseconds mReconnectWithin{0};
  std::size_t mReconnects = 0;
  bool mReconnectAsked = false;
  std::optional<protocol::Open> mLastOpen;
  std::vector<protocol::SceneUpdate> mSceneLog;  // since the last open, compacted (logScene)
};

// A Client on a background thread: every call queues and returns a future; calls run in order.
// Progress callbacks run on that thread.
class AsyncClient {
 public:
  static Result<std::unique_ptr<AsyncClient>> connect(const Endpoint& endpoint);
  ~AsyncClient();  // finishes queued calls, then closes
  AsyncClient(const AsyncClient&) = delete;
  AsyncClient& operator=(const AsyncClient&) = delete;

  std::future<Result<protocol::HelloReply>> hello();
  std::future<Result<std::vector<protocol::DatasetSummary>>> list();
  std::future<Result<protocol::Opened>> open(protocol::Open request, Client::ProgressFn progress = {});
  std::future<Result<Frame>> scene(protocol::SceneUpdate update);
  std::future<Result<std::size_t>> play(protocol::Play request, std::function<bool(const Frame&)> onFrame);
  std::future<Result<protocol::Published>> publishStep(protocol::PublishStep request, std::vector<float> values);

 private:
  explicit AsyncClient(std::unique_ptr<Client> client);
  template <class T>
  std::future<T> enqueue(std::function<T(Client&)> call);
  void run();

  std::unique_ptr<Client> mClient;
  std::mutex mMutex;
  std::condition_variable mWake;
  std::deque<std::function<void()>> mCalls;
  bool mStopping = false;
  std::thread mThread;
};

}  // namespace warpvis::client
