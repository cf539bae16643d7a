#include <warpvis/core/Log.h>

#include "WsConnectionImpl.h"

#include <boost/asio/post.hpp>

namespace warpvis::service::detail {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;

WsConnectionImpl::WsConnectionImpl(beast::tcp_stream stream, const WsEndpoint& endpoint, std::string remote)
    : mWs(std::move(stream)), mEndpoint(endpoint), mRemote(std::move(remote)) {}

WsConnectionImpl::~WsConnectionImpl() = default;

void WsConnectionImpl::start(beast::http::request<beast::http::string_body> request, WsRequestInfo info) {
  mInfo = std::move(info);
  // The HTTP timeout no longer applies: the WebSocket has its own (handshake, idle).
  beast::get_lowest_layer(mWs).expires_never();
  // A small kernel send buffer keeps latest-wins meaningful: frames that cannot leave wait in
  // our one-frame slot (where a newer one replaces them), not by the megabyte in the kernel.
  beast::error_code ignored;
  beast::get_lowest_layer(mWs).socket().set_option(net::socket_base::send_buffer_size(256 * 1024), ignored);
  websocket::stream_base::timeout timeouts = websocket::stream_base::timeout::suggested(beast::role_type::server);
  timeouts.idle_timeout = mEndpoint.idleTimeout;
  timeouts.keep_alive_pings = false;  // idle means "the client sent nothing", not "the TCP peer is alive"
  mWs.set_option(timeouts);
  mWs.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& res) { res.set(beast::http::field::server, "warpvisd"); }));
  mWs.read_message_max(mEndpoint.hardMessageLimit);
  mWs.async_accept(request, beast::bind_front_handler(&WsConnectionImpl::onAccept, shared_from_this()));
}

void WsConnectionImpl::onAccept(beast::error_code ec) {
  if (ec) {
    log::debug("ws " + mRemote + ": handshake failed: " + ec.message());
    return;
  }
  std::string refusal;
  mSession = mEndpoint.accept ? mEndpoint.accept(shared_from_this(), mInfo, refusal) : nullptr;
  if (!mSession) {
    // Refused after the handshake (the limit is checked here so it can say why): a policy close.
    log::info("ws " + mRemote + ": refused: " + refusal);
    mClosing = true;
    websocket::close_reason reason(websocket::close_code::try_again_later, refusal.substr(0, 120));
    mWs.async_close(reason, [self = shared_from_this()](beast::error_code) {});
    return;
  }
  mOpen = true;
  doRead();
  pump();  // anything the session queued while it was being created
}

void WsConnectionImpl::doRead() {
  // In pieces, not whole messages: a text over the text limit is dropped as it arrives (below).
  constexpr std::size_t kReadPiece = 256 << 10;
  mWs.async_read_some(mBuffer, kReadPiece, beast::bind_front_handler(&WsConnectionImpl::onRead, shared_from_this()));
}

void WsConnectionImpl::onRead(beast::error_code ec, std::size_t) {
  if (ec) {
    if (ec == websocket::error::message_too_big) {
      log::info("ws " + mRemote + ": message over " + std::to_string(mEndpoint.hardMessageLimit) + " bytes; closed");
    } else if (ec != websocket::error::closed && ec != net::error::operation_aborted) {
      log::debug("ws " + mRemote + ": " + ec.message());
    }
    return finish();
  }
  const std::size_t textLimit = mEndpoint.textMessageLimit;
  if (textLimit > 0 && mWs.got_text() && !mOversizeText && mBuffer.size() > textLimit) {
    // Keep what the session's limit check needs to refuse it (one byte over), drop the rest.
    const auto data = mBuffer.cdata();
    mOversizeHead.assign(static_cast<const char*>(data.data()), textLimit + 1);
    mOversizeText = true;
  }
  if (mOversizeText) mBuffer.consume(mBuffer.size());
  if (!mWs.is_message_done()) return doRead();
  if (mOversizeText) {
    if (mSession) mSession->onMessage(mOversizeHead, false);
    mOversizeText = false;
    std::string().swap(mOversizeHead);
  } else {
    const auto data = mBuffer.cdata();
    const std::string_view text(static_cast<const char*>(data.data()), data.size());
    if (mSession) mSession->onMessage(text, mWs.got_binary());
  }
  mBuffer.consume(mBuffer.size());
  doRead();
}

void WsConnectionImpl::sendText(std::string text) {
  net::post(mWs.get_executor(), [self = shared_from_this(), t = std::move(text)]() mutable {
    if (self->mFinished || self->mClosing) return;
    self->mTextBytes += t.size();
    if (self->mTextBytes > self->mEndpoint.maxQueuedTextBytes) {
      // The client has stopped reading: keep nothing more for it.
      log::warn("ws " + self->mRemote + ": over " + std::to_string(self->mEndpoint.maxQueuedTextBytes) +
                " bytes of messages queued; closing");
      self->mTexts.clear();
      self->mTextBytes = 0;
      self->mPendingFrame.reset();
      self->mOrderedFrames.clear();
      self->close();
      return;
    }
    self->mTexts.push_back(std::move(t));
    self->pump();
  });
}

struct WsConnectionImpl::OrderedFrame {
  std::shared_ptr<const std::vector<std::uint8_t>> bytes;
  std::function<void()> sent;
  OrderedFrame(std::shared_ptr<const std::vector<std::uint8_t>> b, std::function<void()> s)
      : bytes(std::move(b)), sent(std::move(s)) {}
  OrderedFrame(const OrderedFrame&) = delete;
  OrderedFrame& operator=(const OrderedFrame&) = delete;
  ~OrderedFrame() {
    if (sent) sent();
  }
};

void WsConnectionImpl::sendFrame(std::shared_ptr<const std::vector<std::uint8_t>> bytes, std::function<void()> sent) {
  if (sent) {
    // Owned by the posted handler until queued: a handler destroyed unrun still fires the notice.
    auto frame = std::make_shared<OrderedFrame>(std::move(bytes), std::move(sent));
    net::post(mWs.get_executor(), [self = shared_from_this(), f = std::move(frame)]() mutable {
      if (self->mFinished || self->mClosing) return;
      self->mOrderedFrames.push_back(std::move(f));
      self->pump();
    });
    return;
  }
  net::post(mWs.get_executor(), [self = shared_from_this(), b = std::move(bytes)]() mutable {
    if (self->mFinished || self->mClosing) return;
    if (self->mPendingFrame) ++self->mDropped;  // latest wins: the waiting frame is stale
    self->mPendingFrame = std::move(b);
    self->pump();
  });
}

void WsConnectionImpl::close() {
  net::post(mWs.get_executor(), [self = shared_from_this()] {
    if (self->mFinished || self->mClosing) return;
    self->mClosing = true;
    self->pump();
  });
}

void WsConnectionImpl::pump() {
  if (mWriting || mFinished || !mOpen) return;
  if (!mTexts.empty()) {
    auto text = std::make_shared<std::string>(std::move(mTexts.front()));
    mTexts.pop_front();
    mTextBytes -= text->size();
    mWriting = text;
    mWs.text(true);
    mWs.async_write(net::buffer(*text), beast::bind_front_handler(&WsConnectionImpl::onWrite, shared_from_this()));
    return;
  }
  if (!mOrderedFrames.empty()) {
    auto frame = std::move(mOrderedFrames.front());
    mOrderedFrames.pop_front();
    const auto& bytes = *frame->bytes;
    mWriting = frame;  // released (its notice fired) when the write completes
    mWs.binary(true);
    mWs.async_write(net::buffer(bytes), beast::bind_front_handler(&WsConnectionImpl::onWrite, shared_from_this()));
    return;
  }
  if (mPendingFrame) {
    auto frame = std::move(mPendingFrame);
    mPendingFrame.reset();
    mWriting = frame;
    mWs.binary(true);
    mWs.async_write(net::buffer(*frame), beast::bind_front_handler(&WsConnectionImpl::onWrite, shared_from_this()));
    return;
  }
  if (mClosing) {
    mWriting = std::make_shared<int>(0);  // no further writes while the close frame goes out
    mWs.async_close(websocket::close_code::normal, [self = shared_from_this()](beast::error_code) {
      // The read loop ends with `closed` and calls finish().
    });
  }
}

void WsConnectionImpl::onWrite(beast::error_code ec, std::size_t bytes) {
  mWriting.reset();
  if (ec) {
    log::debug("ws " + mRemote + ": write failed: " + ec.message());
    beast::get_lowest_layer(mWs).socket().close(ec);  // the read loop then ends and finishes
    return;
  }
  mBytesSent += bytes;
  pump();
}

void WsConnectionImpl::finish() {
  if (mFinished) return;
  mFinished = true;
  mTexts.clear();
  mPendingFrame.reset();
  mOrderedFrames.clear();
  if (auto session = std::move(mSession)) session->onClose();
}

}  // namespace warpvis::service::detail
