#include <warpvis/core/Log.h>
#include <warpvis/service/HttpServer.h>

#include "WsConnectionImpl.h"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <cctype>
#include <thread>
#include <vector>

namespace warpvis::service {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

std::string mimeTypeFor(std::string_view path) {
  const auto dot = path.rfind('.');
  const std::string_view ext = dot == std::string_view::npos ? std::string_view{} : path.substr(dot + 1);
  if (ext == "html" || ext == "htm") return "text/html; charset=utf-8";
  if (ext == "js" || ext == "mjs") return "text/javascript; charset=utf-8";
  if (ext == "css") return "text/css; charset=utf-8";
  if (ext == "json") return "application/json";
  if (ext == "svg") return "image/svg+xml";
  if (ext == "png") return "image/png";
  if (ext == "jpg" || ext == "jpeg") return "image/jpeg";
  if (ext == "ico") return "image/x-icon";
  if (ext == "wasm") return "application/wasm";
  if (ext == "txt" || ext == "md") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

namespace {

// The value of query parameter `name` in a request target ("" when absent). Tokens are
// URL-safe by construction (the daemon generates hex), so no percent-decoding is needed.
std::string_view queryParameter(std::string_view target, std::string_view name) {
  const auto q = target.find('?');
  if (q == std::string_view::npos) return {};
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view pair = rest.substr(0, amp);
    const auto eq = pair.find('=');
    if (pair.substr(0, eq) == name) return eq == std::string_view::npos ? std::string_view{} : pair.substr(eq + 1);
    if (amp == std::string_view::npos) break;
    rest.remove_prefix(amp + 1);
  }
  return {};
}

// Constant time in the length of `expected`, so response timing does not reveal a prefix.
bool sameSecret(const std::string& expected, std::string_view given) {
  unsigned diff = expected.size() == given.size() ? 0u : 1u;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const char g = i < given.size() ? given[i] : '\0';
    diff |= static_cast<unsigned>(static_cast<unsigned char>(expected[i]) ^ static_cast<unsigned char>(g));
  }
  return diff == 0;
}

}  // namespace

bool tokenMatches(const std::string& expected, std::string_view authorization, std::string_view target) {
  if (expected.empty()) return true;
  constexpr std::string_view bearer = "Bearer ";
  if (authorization.substr(0, bearer.size()) == bearer && sameSecret(expected, authorization.substr(bearer.size()))) {
    return true;
  }
  return sameSecret(expected, queryParameter(target, "token"));
}

bool hostAllowed(std::string_view host, const std::vector<std::string>& allowed) {
  if (host.empty()) return true;
  std::string name(host);
  if (name.front() == '[') {
    // [v6]:port
    const auto close = name.find(']');
    if (close == std::string::npos) return false;
    beast::error_code ec;
    net::ip::make_address_v6(name.substr(1, close - 1), ec);
    return !ec && (close + 1 == name.size() || name[close + 1] == ':');
  }
  if (const auto colon = name.rfind(':'); colon != std::string::npos) name.resize(colon);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (name == "localhost") return true;
  beast::error_code ec;
  net::ip::make_address_v4(name, ec);
  if (!ec) return true;
  for (std::string a : allowed) {
    for (char& c : a) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (name == a) return true;
  }
  return false;
}

bool originAllowed(std::string_view origin, std::string_view host, const std::vector<std::string>& allowed) {
  if (origin.empty()) return true;  // not a browser: the token (off loopback) is the guard
  if (origin == "http://" + std::string(host) || origin == "https://" + std::string(host)) return true;
  for (const std::string& a : allowed)
    if (origin == a) return true;
  return false;
}

struct HttpServer::Impl {
  ServerOptions options;
  std::optional<WsEndpoint> webSocket;
  std::map<std::string, Handler> routes;
  std::span<const EmbeddedFile> staticFiles;
  net::io_context ioc;
  tcp::acceptor acceptor{ioc};
  std::vector<std::thread> threads;
  std::uint16_t boundPort = 0;

  HttpResponse answer(std::string_view target) const {
    // Drop the query string; routes and files are matched on the path alone.
    const std::string_view path = target.substr(0, target.find('?'));
    if (auto it = routes.find(std::string(path)); it != routes.end()) return it->second();
    std::string_view file = path;
    while (!file.empty() && file.front() == '/') file.remove_prefix(1);
    if (file.empty()) file = "index.html";
    if (auto data = findEmbedded(staticFiles, file)) return {200, mimeTypeFor(file), std::string(*data)};
    return {404, "text/plain; charset=utf-8", "not found: " + std::string(path) + "\n"};
  }
};

namespace {

// One HTTP connection: read a request, answer it, repeat while keep-alive. One strand per
// connection, exactly one outstanding read or write.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, const HttpServer::Impl& server) : mStream(std::move(socket)), mServer(server) {}

  void run() { doRead(); }

 private:
  void doRead() {
    mParser.emplace();
    // Requests with other methods are read whole (within the limit) so they can get a clean 405.
    mParser->header_limit(static_cast<std::uint32_t>(mServer.options.headerLimit));
    mParser->body_limit(mServer.options.bodyLimit);
    mStream.expires_after(mServer.options.idleTimeout);
    http::async_read(mStream, mBuffer, *mParser, beast::bind_front_handler(&Session::onRead, shared_from_this()));
  }

  void onRead(beast::error_code ec, std::size_t) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == net::error::operation_aborted) {
      return close();
    }
    if (ec) {
      // Oversized or malformed request: say so once, then close.
      log::debug(std::string("http: bad request: ") + ec.message());
      return send(makeResponse(400, "text/plain; charset=utf-8", "bad request: " + ec.message() + "\n", 11, false));
    }
    const auto& req = mParser->get();
    const std::string_view target = req.target();
    const std::string_view path = target.substr(0, target.find('?'));
    const bool isWebSocket = mServer.webSocket && path == mServer.webSocket->path;
    const bool isRoute = mServer.routes.count(std::string(path)) > 0;
    if ((isWebSocket || isRoute) && mServer.options.token.empty() &&
        !hostAllowed(req[http::field::host], mServer.options.allowedHosts)) {
      log::info("http " + remote() + ": refused Host '" + std::string(req[http::field::host]) + "'");
      return send(makeResponse(403, "text/plain; charset=utf-8",
                               "host '" + std::string(req[http::field::host]) +
                                   "' is not allowed: without a token the daemon answers localhost, IP addresses "
                                   "and the names given with --allow-host (a guard against DNS rebinding)\n",
                               req.version(), false));
    }
    if (isWebSocket) return upgrade();
    const auto& open = mServer.options.publicRoutes;
    if (isRoute && std::find(open.begin(), open.end(), path) == open.end() &&
        !tokenMatches(mServer.options.token, req[http::field::authorization], target)) {
      auto res = makeResponse(401, "text/plain; charset=utf-8",
                              "a token is required (Authorization: Bearer or ?token=)\n", req.version(), false);
      res.set(http::field::www_authenticate, "Bearer");
      return send(std::move(res));
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      auto res = makeResponse(405, "text/plain; charset=utf-8", "only GET and HEAD are served\n", req.version(), false);
      res.set(http::field::allow, "GET, HEAD");
      return send(std::move(res));
    }
    HttpResponse r = mServer.answer(req.target());
    auto res = makeResponse(r.status, r.contentType, std::move(r.body), req.version(), req.keep_alive());
    if (req.method() == http::verb::head) {
      const auto size = res.body().size();
      res.body().clear();
      res.content_length(size);
    }
    send(std::move(res));
  }

  // The WebSocket endpoint: checks first (a plain HTTP answer while we still speak HTTP), then the
  // stream moves to a WsConnectionImpl and this HTTP session ends.
  void upgrade() {
    auto req = mParser->release();
    auto refuse = [&](unsigned status, const std::string& why) {
      log::info("ws " + remote() + ": " + why);
      send(makeResponse(status, "text/plain; charset=utf-8", why + "\n", req.version(), false));
    };
    if (!websocket::is_upgrade(req)) return refuse(426, "this path is the WebSocket endpoint: upgrade required");
    if (!originAllowed(req[http::field::origin], req[http::field::host], mServer.options.allowedOrigins)) {
      return refuse(403, "origin '" + std::string(req[http::field::origin]) + "' is not allowed");
    }
    if (!tokenMatches(mServer.options.token, req[http::field::authorization], req.target())) {
      return refuse(401, "a token is required (Authorization: Bearer or ?token=)");
    }
    if (mServer.webSocket->refuseBeforeUpgrade) {
      if (std::string why = mServer.webSocket->refuseBeforeUpgrade(); !why.empty()) return refuse(503, why);
    }
    WsRequestInfo info{remote(), std::string(req.target())};
    auto connection = std::make_shared<detail::WsConnectionImpl>(std::move(mStream), *mServer.webSocket, info.remote);
    connection->start(std::move(req), std::move(info));
  }

  std::string remote() const {
    beast::error_code ec;
    const auto ep = mStream.socket().remote_endpoint(ec);
    return ec ? std::string("?") : ep.address().to_string() + ":" + std::to_string(ep.port());
  }

  static http::response<http::string_body> makeResponse(unsigned status, const std::string& type, std::string body,
                                                        unsigned version, bool keepAlive) {
    http::response<http::string_body> res{static_cast<http::status>(status), version};
    res.set(http::field::server, "warpvisd");
    res.set(http::field::content_type, type);
    res.set(http::field::cache_control, "no-store");
    res.set("X-Content-Type-Options", "nosniff");
    res.keep_alive(keepAlive);
    res.body() = std::move(body);
    res.prepare_payload();
    return res;
  }

  void send(http::response<http::string_body> res) {
    mResponse = std::move(res);
    http::async_write(mStream, mResponse, beast::bind_front_handler(&Session::onWrite, shared_from_this()));
  }

  void onWrite(beast::error_code ec, std::size_t) {
    if (ec) return close();
    if (!mResponse.keep_alive()) return close();
    doRead();
  }

  void close() {
    beast::error_code ignored;
    mStream.socket().shutdown(tcp::socket::shutdown_send, ignored);
  }

  beast::tcp_stream mStream;
  beast::flat_buffer mBuffer;
  std::optional<http::request_parser<http::string_body>> mParser;
  http::response<http::string_body> mResponse;
  const HttpServer::Impl& mServer;
};

void doAccept(HttpServer::Impl& impl) {
  impl.acceptor.async_accept(net::make_strand(impl.ioc), [&impl](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted) return;  // stopping
    if (!ec) {
      // Frames and answers are single writes that must leave at once: without TCP_NODELAY a
      // write after an unacknowledged one waits for the peer's delayed ACK (40 ms on Linux).
      beast::error_code ignored;
      socket.set_option(tcp::no_delay(true), ignored);
      std::make_shared<Session>(std::move(socket), impl)->run();
    }
    doAccept(impl);
  });
}

}  // namespace

HttpServer::HttpServer(std::unique_ptr<Impl> impl) : mImpl(std::move(impl)) {}

Result<std::unique_ptr<HttpServer>> HttpServer::start(const ServerOptions& options,
                                                      std::map<std::string, Handler> routes,
                                                      std::span<const EmbeddedFile> staticFiles,
                                                      std::optional<WsEndpoint> webSocket) {
  if (options.ioThreads < 1) return makeError(ErrorCode::InvalidArgument, "ioThreads must be at least 1");
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->routes = std::move(routes);
  impl->staticFiles = staticFiles;
  impl->webSocket = std::move(webSocket);

  beast::error_code ec;
  const auto address = net::ip::make_address(options.bindAddress, ec);
  if (ec)
    return makeError(ErrorCode::InvalidArgument, "bind address '" + options.bindAddress + "' is not an IP address");
  const tcp::endpoint endpoint(address, options.port);
  const std::string where = options.bindAddress + ":" + std::to_string(options.port);
  impl->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) impl->acceptor.bind(endpoint, ec);
  if (!ec) impl->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) return makeError(ErrorCode::Unavailable, "cannot listen on " + where + ": " + ec.message());
  impl->boundPort = impl->acceptor.local_endpoint().port();

  doAccept(*impl);
  for (int i = 0; i < options.ioThreads; ++i) {
    impl->threads.emplace_back([ioc = &impl->ioc] { ioc->run(); });
  }
  return std::unique_ptr<HttpServer>(new HttpServer(std::move(impl)));
}

HttpServer::~HttpServer() {
  stop();
}

std::uint16_t HttpServer::port() const {
  return mImpl->boundPort;
}

void HttpServer::stop() {
  if (mImpl->threads.empty()) return;
  mImpl->ioc.stop();  // open connections and the acceptor are closed when Impl is destroyed
  for (std::thread& t : mImpl->threads) t.join();
  mImpl->threads.clear();
}

}  // namespace warpvis::service
