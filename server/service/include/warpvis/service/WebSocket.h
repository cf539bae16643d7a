#pragma once
// The WebSocket endpoint of the HTTP server (same port): what the application implements
// (WsSession, one per connection) and what it gets (WsConnection, a thread-safe handle).
//
// Outgoing data is bounded per connection, so a slow client never makes the server buffer
// without limit: text messages (small, each one matters) queue up to maxQueuedTextBytes, past
// which the connection is closed; frames use a single latest-wins slot — a frame that arrives
// while another is still waiting replaces it (the stale one is dropped and counted), so a slow
// reader sees fewer, newer frames instead of an ever older backlog. A frame sent with a `sent`
// notice is a packet of a stream and is never replaced: such frames go out in order, and each
// notice is called once the frame is written or can no longer be (the connection ended), so the
// sender paces itself by them.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace warpvis::service {

class WsConnection {
 public:
  virtual ~WsConnection() = default;
  virtual void sendText(std::string text) = 0;
  virtual void sendFrame(std::shared_ptr<const std::vector<std::uint8_t>> bytes, std::function<void()> sent = {}) = 0;
  // Closes with a normal close frame after what is queued; the session's onClose follows.
  virtual void close() = 0;
  virtual const std::string& remote() const = 0;  // "127.0.0.1:53422"
  virtual std::uint64_t droppedFrames() const = 0;
  virtual std::uint64_t bytesSent() const = 0;
};

// Callbacks come from the network thread of this connection, one at a time, never after onClose.
class WsSession {
 public:
  virtual ~WsSession() = default;
  virtual void onMessage(std::string_view data, bool binary) = 0;
  virtual void onClose() = 0;
};

struct WsRequestInfo {
  std::string remote;  // peer address:port
  std::string target;  // the request target, query string included
};

struct WsEndpoint {
  std::string path = "/ws";
  // Called before the upgrade, after the origin and token checks: a non-empty answer refuses it
  // with HTTP 503 and that text, so a proxy can retry the request on another server (a
  // draining daemon). Empty function: always admitted.
  std::function<std::string()> refuseBeforeUpgrade;
  // Called on the network thread after the handshake. Return nullptr and set `refusal` to close
  // the new connection with 1013 "try again later" and that reason (e.g. the session limit).
  std::function<std::shared_ptr<WsSession>(std::shared_ptr<WsConnection>, const WsRequestInfo&, std::string& refusal)>
      accept;
  // A message over this closes the connection (close code 1009); the protocol's own, smaller
  // message limit answers with an error and keeps the session.
  std::size_t hardMessageLimit = 1 << 20;
  // Text messages (requests) are smaller than binary ones (publish data): one over this is cut
  // to its first textMessageLimit + 1 bytes while it is read and the rest dropped, so the
  // session refuses it (the protocol's limit check) without its whole length ever being held in
  // memory (0: text is bounded by hardMessageLimit only).
  std::size_t textMessageLimit = 0;
  std::size_t maxQueuedTextBytes = 8 << 20;
  std::chrono::seconds idleTimeout{3600};  // nothing received for this long: closed
};

}  // namespace warpvis::service
