#pragma once
// The daemon's HTTP front door (Boost.Beast): GET/HEAD routes by exact path, a static-file
// fallback, explicit limits on request size and idle time, and the WebSocket endpoint on the
// same port (WebSocket.h).
//
// Access: with a token set, routes (except the probes in publicRoutes) and the WebSocket need it, as
// "Authorization: Bearer TOKEN" or a "token=TOKEN" query parameter (browsers cannot set headers
// on a WebSocket); the static client files stay public (they hold no data). A WebSocket upgrade
// whose Origin header is present must come from the server's own origin (the Host header) or
// one of allowedOrigins, so another web site open in the user's browser cannot drive the daemon.
// Without a token, the Host header must name the server as only a local user can — localhost, an
// IP address, or one of allowedHosts — before any route or the WebSocket answers: a DNS-rebinding
// page (evil.example resolved to 127.0.0.1) sends Host and Origin evil.example, which would
// otherwise pass as "the server's own origin".

#include <warpvis/core/EmbeddedFile.h>
#include <warpvis/core/Result.h>
#include <warpvis/service/WebSocket.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace warpvis::service {

struct HttpResponse {
  unsigned status = 200;
  std::string contentType = "text/plain; charset=utf-8";
  std::string body;
};

// Called on a network thread; must be thread-safe and must not block for long.
using Handler = std::function<HttpResponse()>;

struct ServerOptions {
  std::string bindAddress = "127.0.0.1";  // loopback by default: nothing is exposed by accident
  std::uint16_t port = 8080;              // 0 picks a free port (tests)
  int ioThreads = 1;
  std::size_t headerLimit = 8 * 1024;       // bytes of request line + headers
  std::size_t bodyLimit = 16 * 1024;        // bytes of a request body (only read to answer 405)
  std::chrono::seconds idleTimeout{30};     // a silent connection is closed after this
  std::string token;                        // empty: no token needed (loopback only; the daemon checks)
  std::vector<std::string> allowedOrigins;  // besides the server's own, e.g. "http://viewer.lab:8000"
  std::vector<std::string> allowedHosts;    // names besides localhost and IP addresses (no token: see above)
  // Routes answered without a token: a proxy's or an orchestrator's health probes carry none.
  std::vector<std::string> publicRoutes = {"/healthz", "/readyz"};
};

// The token check: Bearer header or token query parameter, compared in constant time.
bool tokenMatches(const std::string& expected, std::string_view authorizationHeader, std::string_view target);
// The origin check for WebSocket upgrades (see above). An empty origin (not a browser) passes.
bool originAllowed(std::string_view origin, std::string_view host, const std::vector<std::string>& allowed);

// The Host check (see above): the header's name (its port dropped) is localhost, an IPv4 or
// bracketed IPv6 address, or one of `allowed` (case-insensitive). An empty Host (a client that
// is not a browser, HTTP/1.0) passes.
bool hostAllowed(std::string_view host, const std::vector<std::string>& allowed);

// MIME type for a file name by extension ("text/html; charset=utf-8" for .html, …).
std::string mimeTypeFor(std::string_view path);

class HttpServer {
 public:
  // Binds and starts serving on background threads. Fails (no half-running server) when the
  // address is invalid or the port is taken. `staticFiles` answers paths without a route;
  // "/" maps to index.html.
  static Result<std::unique_ptr<HttpServer>> start(const ServerOptions& options, std::map<std::string, Handler> routes,
                                                   std::span<const EmbeddedFile> staticFiles,
                                                   std::optional<WsEndpoint> webSocket = std::nullopt);
  ~HttpServer();  // stops and joins
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  std::uint16_t port() const;  // the bound port (useful when options.port was 0)
  void stop();

  struct Impl;

 private:
  explicit HttpServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> mImpl;
};

}  // namespace warpvis::service
