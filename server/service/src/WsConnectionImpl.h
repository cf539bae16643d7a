#pragma once
// One accepted WebSocket connection: the read loop that feeds the application's WsSession, and
// the bounded write side (text queue + latest-wins frame slot). Everything that touches the
// stream runs on the connection's strand; the public send functions post onto it.

#include <warpvis/service/WebSocket.h>

#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <atomic>
#include <deque>

namespace warpvis::service::detail {

class WsConnectionImpl : public WsConnection, public std::enable_shared_from_this<WsConnectionImpl> {
 public:
  WsConnectionImpl(boost::beast::tcp_stream stream, const WsEndpoint& endpoint, std::string remote);
  ~WsConnectionImpl() override;

  // Completes the handshake for `request` and starts reading; `info` is handed to accept().
  void start(boost::beast::http::request<boost::beast::http::string_body> request, WsRequestInfo info);

  void sendText(std::string text) override;
  void sendFrame(std::shared_ptr<const std::vector<std::uint8_t>> bytes, std::function<void()> sent) override;
  void close() override;
  const std::string& remote() const override { return mRemote; }
  std::uint64_t droppedFrames() const override { return mDropped.load(); }
  std::uint64_t bytesSent() const override { return mBytesSent.load(); }

 private:
  void onAccept(boost::beast::error_code ec);
  void doRead();
  void onRead(boost::beast::error_code ec, std::size_t bytes);
  void pump();  // starts the next write when none is running
  void onWrite(boost::beast::error_code ec, std::size_t bytes);
  void finish();  // once: tells the session, drops it

  boost::beast::websocket::stream<boost::beast::tcp_stream> mWs;
  const WsEndpoint& mEndpoint;
  std::string mRemote;
  WsRequestInfo mInfo;
  boost::beast::flat_buffer mBuffer;
  bool mOversizeText = false;  // the text being read is over textMessageLimit: dropped as it comes
  std::string mOversizeHead;   // its first textMessageLimit + 1 bytes, for the session's refusal
  std::shared_ptr<WsSession> mSession;

  // Strand-only state.
  std::deque<std::string> mTexts;
  std::size_t mTextBytes = 0;
  std::shared_ptr<const std::vector<std::uint8_t>> mPendingFrame;
  // Frames with a sent notice, in order; the notice fires when the frame (and with it the
  // notice) is released: written, or dropped with the connection.
  struct OrderedFrame;
  std::deque<std::shared_ptr<OrderedFrame>> mOrderedFrames;
  std::shared_ptr<const void> mWriting;  // keeps the buffer being written alive
  bool mClosing = false, mFinished = false, mOpen = false;

  std::atomic<std::uint64_t> mDropped{0}, mBytesSent{0};
};

}  // namespace warpvis::service::detail
