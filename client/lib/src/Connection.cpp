#include <warpvis/client/Connection.h>
#include <warpvis/encode/Encode.h>
#include <warpvis/image/Png.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <cctype>

namespace warpvis::client {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

std::string urlDecode(const std::string& in) {
  std::string out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in[i] == '%' && i + 2 < in.size() && std::isxdigit(static_cast<unsigned char>(in[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(in[i + 2]))) {
      out += static_cast<char>(std::stoi(in.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += in[i] == '+' ? ' ' : in[i];
    }
  }
  return out;
}

}  // namespace

Result<Endpoint> parseUrl(const std::string& url) {
  Endpoint e;
  std::string rest = url;
  const std::string scheme = "ws://";
  if (rest.rfind(scheme, 0) != 0)
    return makeError(ErrorCode::InvalidArgument, "url '" + url + "': expected ws://HOST:PORT");
  rest = rest.substr(scheme.size());
  const auto q = rest.find('?');
  std::string query = q == std::string::npos ? "" : rest.substr(q + 1);
  rest = rest.substr(0, q);
  const auto slash = rest.find('/');
  if (slash != std::string::npos) {
    e.path = rest.substr(slash);
    rest = rest.substr(0, slash);
  }
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon + 1 == rest.size()) {
    return makeError(ErrorCode::InvalidArgument, "url '" + url + "': no port");
  }
  e.host = rest.substr(0, colon);
  if (e.host.size() > 2 && e.host.front() == '[' && e.host.back() == ']') e.host = e.host.substr(1, e.host.size() - 2);
  try {
    const int port = std::stoi(rest.substr(colon + 1));
    if (port < 1 || port > 65535) throw std::out_of_range("port");
    e.port = static_cast<std::uint16_t>(port);
  } catch (const std::exception&) {
    return makeError(ErrorCode::InvalidArgument, "url '" + url + "': bad port");
  }
  for (std::size_t at = 0; at <= query.size();) {
    const std::size_t end = std::min(query.find('&', at), query.size());
    const std::string pair = query.substr(at, end - at);
    if (pair.rfind("token=", 0) == 0) e.token = pair.substr(6);
    if (pair.rfind("dataset=", 0) == 0) e.dataset = urlDecode(pair.substr(8));
    at = end + 1;
  }
  return e;
}

std::string upgradeTarget(const Endpoint& e) {
  if (e.dataset.empty()) return e.path;
  std::string out = e.path + "?dataset=";
  static const char* hex = "0123456789ABCDEF";
  for (unsigned char c : e.dataset) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

Result<image::Image> Frame::decode() const {
  if (isVideo(header.encoding)) {
    return makeError(ErrorCode::InvalidArgument, std::string("a ") + toString(header.encoding) +
                                                     " frame is a packet of a stream: decode it with the stream "
                                                     "(encode::VideoDecoder)");
  }
  if (header.encoding == ImageEncoding::Png) return image::decodePng(payload, "frame");
  return encode::decodeJpeg(payload);
}

struct Connection::Impl {
  net::io_context ioc;
  websocket::stream<beast::tcp_stream> ws{ioc};
  beast::flat_buffer buffer;
  bool open = false;

  // Runs the io_context until `done` or the timeout; on timeout the socket is closed.
  bool runFor(bool& done, std::chrono::milliseconds timeout) {
    ioc.restart();
    ioc.run_for(timeout);
    if (done) return true;
    beast::error_code ignored;
    beast::get_lowest_layer(ws).socket().close(ignored);
    ioc.restart();
    ioc.run();  // lets the cancelled operation complete
    open = false;
    return false;
  }
};

Connection::Connection(std::unique_ptr<Impl> impl) : mImpl(std::move(impl)) {}
Connection::~Connection() {
  close();
}

Result<std::unique_ptr<Connection>> Connection::connect(const Endpoint& e, std::chrono::milliseconds timeout) {
  auto impl = std::make_unique<Impl>();
  const std::string where = e.host + ":" + std::to_string(e.port);
  beast::error_code ec;
  tcp::resolver resolver(impl->ioc);
  const auto results = resolver.resolve(e.host, std::to_string(e.port), ec);
  if (ec) return makeError(ErrorCode::Unavailable, "cannot resolve " + e.host + ": " + ec.message());
  auto& tcpStream = beast::get_lowest_layer(impl->ws);
  tcpStream.expires_after(timeout);
  tcpStream.connect(results, ec);
  if (ec) return makeError(ErrorCode::Unavailable, "cannot connect to " + where + ": " + ec.message());
  tcpStream.expires_never();
  tcpStream.socket().set_option(tcp::no_delay(true), ec);  // requests leave at once (no Nagle wait)
  impl->ws.set_option(websocket::stream_base::decorator([e](websocket::request_type& req) {
    if (!e.token.empty()) req.set(beast::http::field::authorization, "Bearer " + e.token);
    if (!e.origin.empty()) req.set(beast::http::field::origin, e.origin);
    req.set(beast::http::field::user_agent, "warpvis-client");
  }));
  impl->ws.read_message_max(std::size_t{1} << 30);
  websocket::response_type response;
  bool done = false;
  impl->ws.async_handshake(response, e.host + ":" + std::to_string(e.port), upgradeTarget(e), [&](beast::error_code c) {
    ec = c;
    done = true;
  });
  if (!impl->runFor(done, timeout)) return makeError(ErrorCode::Unavailable, "handshake with " + where + " timed out");
  if (ec) {
    std::string why = ec.message();
    if (response.result_int() != 0 && response.result_int() != 101) {
      why = "HTTP " + std::to_string(response.result_int()) + " " + response.body();
      while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    }
    const ErrorCode code = response.result_int() == 401 || response.result_int() == 403 ? ErrorCode::InvalidArgument
                                                                                        : ErrorCode::Unavailable;
    return makeError(code, "WebSocket handshake with " + where + " failed: " + why);
  }
  impl->open = true;
  return std::unique_ptr<Connection>(new Connection(std::move(impl)));
}

bool Connection::isOpen() const {
  return mImpl->open;
}

Result<std::int64_t> Connection::send(protocol::Request request) {
  if (!request.id) request.id = mNextId++;
  if (auto ok = sendText(protocol::toJson(request).dump()); !ok) return ok.error();
  return *request.id;
}

Result<void> Connection::sendText(const std::string& text) {
  if (!mImpl->open) return makeError(ErrorCode::Unavailable, "connection is closed");
  beast::error_code ec;
  mImpl->ws.text(true);
  mImpl->ws.write(net::buffer(text), ec);
  if (ec) {
    mImpl->open = false;
    return makeError(ErrorCode::Unavailable, "send failed: " + ec.message());
  }
  return {};
}

Result<void> Connection::sendBinary(const std::vector<std::uint8_t>& bytes) {
  if (!mImpl->open) return makeError(ErrorCode::Unavailable, "connection is closed");
  beast::error_code ec;
  mImpl->ws.binary(true);
  mImpl->ws.write(net::buffer(bytes), ec);
  if (ec) {
    mImpl->open = false;
    return makeError(ErrorCode::Unavailable, "send failed: " + ec.message());
  }
  return {};
}

Result<void> Connection::sendBinary(std::span<const std::uint8_t> head, std::span<const std::uint8_t> payload) {
  if (!mImpl->open) return makeError(ErrorCode::Unavailable, "connection is closed");
  beast::error_code ec;
  mImpl->ws.binary(true);
  const std::array<net::const_buffer, 2> parts{net::buffer(head.data(), head.size()),
                                               net::buffer(payload.data(), payload.size())};
  mImpl->ws.write(parts, ec);
  if (ec) {
    mImpl->open = false;
    return makeError(ErrorCode::Unavailable, "send failed: " + ec.message());
  }
  return {};
}

Result<Message> Connection::read(std::chrono::milliseconds timeout) {
  if (!mImpl->open) return makeError(ErrorCode::Unavailable, "connection is closed");
  beast::error_code ec;
  bool done = false;
  mImpl->buffer.clear();
  mImpl->ws.async_read(mImpl->buffer, [&](beast::error_code c, std::size_t) {
    ec = c;
    done = true;
  });
  if (!mImpl->runFor(done, timeout)) {
    return makeError(ErrorCode::Unavailable,
                     "no message from the daemon within " + std::to_string(timeout.count()) + " ms");
  }
  if (ec) {
    mImpl->open = false;
    std::string why = ec.message();
    if (ec == websocket::error::closed)
      why = "closed by the daemon (" + std::string(mImpl->ws.reason().reason.data(), mImpl->ws.reason().reason.size()) +
            ")";
    return makeError(ErrorCode::Unavailable, "connection: " + why);
  }
  const auto data = mImpl->buffer.cdata();
  const auto* bytes = static_cast<const std::uint8_t*>(data.data());
  if (mImpl->ws.got_binary()) {
    std::span<const std::uint8_t> message(bytes, data.size());
    auto header = protocol::readFrameHeader(message);
    if (!header) return header.error();
    Frame f{*header, std::vector<std::uint8_t>(message.begin() + protocol::kFrameHeaderBytes, message.end())};
    return Message(std::move(f));
  }
  const std::string_view text(reinterpret_cast<const char*>(bytes), data.size());
  if (protocol::jsonNestingOver(text, protocol::kMaxJsonDepth)) {
    return makeError(ErrorCode::BadData, "the daemon sent JSON nested deeper than any message of the protocol");
  }
  auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) return makeError(ErrorCode::BadData, "the daemon sent text that is not JSON");
  return Message(std::move(j));
}

namespace {
std::optional<std::int64_t> answerId(const Message& m) {
  if (const auto* f = std::get_if<Frame>(&m)) return f->header.requestId;
  const auto& j = std::get<nlohmann::json>(m);
  if (j.contains("id") && j["id"].is_number_integer()) return j["id"].get<std::int64_t>();
  return std::nullopt;
}
bool isProgress(const Message& m) {
  const auto* j = std::get_if<nlohmann::json>(&m);
  return j && j->value("type", "") == "progress";
}
}  // namespace

Result<Message> Connection::waitFor(std::int64_t id, std::chrono::milliseconds timeout,
                                    const std::function<void(const Message&)>& other) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      return makeError(ErrorCode::Unavailable, "no answer to request " + std::to_string(id) + " in time");
    }
    auto m = read(left);
    if (!m) return m.error();
    if (answerId(*m) == id && !isProgress(*m)) return m;
    if (other) other(*m);
  }
}

void Connection::close() {
  if (!mImpl || !mImpl->open) return;
  mImpl->open = false;
  beast::error_code ec;
  bool done = false;
  mImpl->ws.async_close(websocket::close_code::normal, [&](beast::error_code c) {
    ec = c;
    done = true;
  });
  mImpl->runFor(done, std::chrono::seconds(2));
}

bool isError(const Message& m) {
  const auto* j = std::get_if<nlohmann::json>(&m);
  return j && j->value("type", "") == "error";
}

std::string describe(const Message& m) {
  if (const auto* f = std::get_if<Frame>(&m)) {
    return "frame (request " + std::to_string(f->header.requestId) + ", step " + std::to_string(f->header.step) + ", " +
           std::to_string(f->header.width) + "x" + std::to_string(f->header.height) + ", " +
           std::to_string(f->payload.size()) + " bytes)";
  }
  return std::get<nlohmann::json>(m).dump();
}

}  // namespace warpvis::client
