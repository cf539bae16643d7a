#pragma once
// A synchronous client of the daemon's WebSocket protocol (Boost.Beast): connect, send requests,
// read what comes back — JSON messages and binary frames — with a timeout on every wait. The
// scripted client, the tests and the benchmarks use it; it is not thread-safe (one thread per
// Connection).

#include <warpvis/core/Result.h>
#include <warpvis/image/Image.h>
#include <warpvis/protocol/Protocol.h>

#include <chrono>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace warpvis::client {

struct Endpoint {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;
  std::string token;   // sent as "Authorization: Bearer"
  std::string origin;  // sent as the Origin header when not empty (browser-like)
  std::string path = "/ws";
  // The dataset this connection is for, sent as "?dataset=NAME" (URL-encoded): a fleet's proxy
  // routes on it so a dataset's sessions share one daemon (deploy/README.md). Empty: none.
  std::string dataset;
};

// The request target of the upgrade: the path, then "?dataset=…" when the endpoint has one.
std::string upgradeTarget(const Endpoint& endpoint);

// "ws://HOST:PORT[/PATH][?token=T][&dataset=NAME]" into an Endpoint (query keys in any order).
Result<Endpoint> parseUrl(const std::string& url);

struct Frame {
  protocol::FrameHeader header;
  std::vector<std::uint8_t> payload;  // JPEG or PNG bytes, or a video packet (header.encoding)
  Result<image::Image> decode() const;
};

// One message from the daemon: a JSON text message or a frame.
using Message = std::variant<nlohmann::json, Frame>;

class Connection {
 public:
  static Result<std::unique_ptr<Connection>> connect(const Endpoint& endpoint,
                                                     std::chrono::milliseconds timeout = std::chrono::seconds(10));
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Sends a request; the id is assigned (increasing from 1) when the request has none.
  Result<std::int64_t> send(protocol::Request request);
  Result<void> sendText(const std::string& text);  // raw text (tests of malformed messages)
  Result<void> sendBinary(const std::vector<std::uint8_t>& bytes);
  // One binary message of two parts (a header and a payload) without joining them first.
  Result<void> sendBinary(std::span<const std::uint8_t> head, std::span<const std::uint8_t> payload);

  // The next message, or a timeout / connection error.
  Result<Message> read(std::chrono::milliseconds timeout = std::chrono::seconds(30));

  // Reads until a message answers `id` (a JSON message with that id, or a frame with that
  // request id); messages in between (progress, frames of other requests) go to `other` if given.
  // An `error` answer is returned as a message like any other.
  Result<Message> waitFor(std::int64_t id, std::chrono::milliseconds timeout = std::chrono::seconds(60),
                          const std::function<void(const Message&)>& other = {});

  void close();
  bool isOpen() const;

  struct Impl;

 private:
  explicit Connection(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> mImpl;
  std::int64_t mNextId = 1;
};

// Helpers for the common answers.
bool isError(const Message& m);
std::string describe(const Message& m);  // one line for logs and failures

}  // namespace warpvis::client
