#include <warpvis/service/HttpServer.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <gtest/gtest.h>

#include <atomic>

namespace warpvis::service {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

const EmbeddedFile kFiles[] = {
    {"index.html", "<!doctype html><title>t</title>"},
    {"app.js", "console.log(1);"},
};

struct Reply {
  unsigned status = 0;
  std::string contentType;
  std::string body;
  std::string contentLength;
};

Reply request(std::uint16_t port, http::verb verb, const std::string& target, const std::string& extraHeaderValue = {},
              const std::string& host = "127.0.0.1") {
  net::io_context ioc;
  tcp::resolver resolver(ioc);
  beast::tcp_stream stream(ioc);
  stream.connect(resolver.resolve("127.0.0.1", std::to_string(port)));
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, host);
  if (!extraHeaderValue.empty()) req.set("X-Padding", extraHeaderValue);
  if (verb == http::verb::post) {
    req.body() = "payload";
    req.prepare_payload();
  }
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.skip(verb == http::verb::head);
  http::read(stream, buffer, parser);
  const auto& res = parser.get();
  Reply r{res.result_int(), std::string(res[http::field::content_type]), res.body(),
          std::string(res[http::field::content_length])};
  beast::error_code ignored;
  stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
  return r;
}

class HttpServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ServerOptions o;
    o.port = 0;
    std::map<std::string, Handler> routes;
    routes["/healthz"] = [] { return HttpResponse{200, "text/plain; charset=utf-8", "ok\n"}; };
    routes["/count"] = [this] { return HttpResponse{200, "text/plain", std::to_string(++calls)}; };
    auto s = HttpServer::start(o, std::move(routes), kFiles);
    ASSERT_TRUE(s) << s.error().message;
    server = std::move(*s);
    ASSERT_NE(server->port(), 0);
  }
  std::unique_ptr<HttpServer> server;
  std::atomic<int> calls{0};
};

TEST_F(HttpServerTest, AnswersRoutes) {
  const Reply r = request(server->port(), http::verb::get, "/healthz");
  EXPECT_EQ(r.status, 200u);
  EXPECT_EQ(r.body, "ok\n");
  EXPECT_EQ(r.contentType, "text/plain; charset=utf-8");
}

TEST_F(HttpServerTest, IgnoresTheQueryStringWhenRouting) {
  EXPECT_EQ(request(server->port(), http::verb::get, "/count?x=1").body, "1");
  EXPECT_EQ(request(server->port(), http::verb::get, "/count").body, "2");
}

TEST_F(HttpServerTest, ServesStaticFilesWithTheirMimeTypes) {
  const Reply index = request(server->port(), http::verb::get, "/");
  EXPECT_EQ(index.status, 200u);
  EXPECT_EQ(index.contentType, "text/html; charset=utf-8");
  EXPECT_EQ(index.body, "<!doctype html><title>t</title>");
  const Reply js = request(server->port(), http::verb::get, "/app.js");
  EXPECT_EQ(js.contentType, "text/javascript; charset=utf-8");
  EXPECT_EQ(js.body, "console.log(1);");
}

TEST_F(HttpServerTest, HeadSendsTheLengthWithoutTheBody) {
  const Reply r = request(server->port(), http::verb::head, "/app.js");
  EXPECT_EQ(r.status, 200u);
  EXPECT_EQ(r.contentLength, "15");
  EXPECT_TRUE(r.body.empty());
}

TEST_F(HttpServerTest, UnknownPathIs404) {
  const Reply r = request(server->port(), http::verb::get, "/../../etc/passwd");
  EXPECT_EQ(r.status, 404u);
}

TEST_F(HttpServerTest, OtherMethodsAre405) {
  const Reply r = request(server->port(), http::verb::post, "/healthz");
  EXPECT_EQ(r.status, 405u);
  EXPECT_EQ(calls.load(), 0);
}

TEST_F(HttpServerTest, OversizedHeadersAre400) {
  const Reply r = request(server->port(), http::verb::get, "/healthz", std::string(20000, 'x'));
  EXPECT_EQ(r.status, 400u);
  EXPECT_NE(r.body.find("bad request"), std::string::npos);
}

// DNS rebinding (issue 18): a page of evil.example whose name now resolves to 127.0.0.1 reaches
// the token-less daemon with Host evil.example; only names a local user types are answered.
TEST_F(HttpServerTest, WithoutATokenOnlyLocalHostNamesAreAnswered) {
  EXPECT_EQ(request(server->port(), http::verb::get, "/count", {}, "evil.example").status, 403u);
  EXPECT_EQ(
      request(server->port(), http::verb::get, "/count", {}, "evil.example:" + std::to_string(server->port())).status,
      403u);
  EXPECT_EQ(calls.load(), 0) << "the route never ran";
  for (const std::string& host : {std::string("127.0.0.1"), "localhost:" + std::to_string(server->port()),
                                  std::string("LocalHost"), std::string("[::1]:8080")}) {
    EXPECT_EQ(request(server->port(), http::verb::get, "/count", {}, host).status, 200u) << host;
  }
  // Static files hold no data: answered whatever the Host.
  EXPECT_EQ(request(server->port(), http::verb::get, "/app.js", {}, "evil.example").status, 200u);
}

TEST(HostAllowedTest, LocalhostAddressesAndNamesGivenPass) {
  const std::vector<std::string> none;
  for (const char* ok : {"", "localhost", "localhost:8080", "127.0.0.1", "127.0.0.1:80", "10.1.2.3:8080", "[::1]",
                         "[::1]:8080", "[fe80::1]:1"}) {
    EXPECT_TRUE(hostAllowed(ok, none)) << ok;
  }
  for (const char* bad : {"evil.example", "evil.example:8080", "127.0.0.1.evil.example", "localhost.evil.example",
                          "[::1", "[evil]:80", "viewer.lab:8000"}) {
    EXPECT_FALSE(hostAllowed(bad, none)) << bad;
  }
  EXPECT_TRUE(hostAllowed("Viewer.Lab:8000", {"viewer.lab"}));
  EXPECT_FALSE(hostAllowed("viewer.lab.evil:8000", {"viewer.lab"}));
}

TEST(HttpServerStartTest, APortInUseFailsWithAClearError) {
  ServerOptions o;
  o.port = 0;
  auto first = HttpServer::start(o, {}, {});
  ASSERT_TRUE(first);
  o.port = (*first)->port();
  auto second = HttpServer::start(o, {}, {});
  ASSERT_FALSE(second);
  EXPECT_NE(second.error().message.find("cannot listen on 127.0.0.1:" + std::to_string(o.port)), std::string::npos)
      << second.error().message;
}

TEST(HttpServerStartTest, ABadAddressIsRejected) {
  ServerOptions o;
  o.bindAddress = "not-an-ip";
  auto s = HttpServer::start(o, {}, {});
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "bind address 'not-an-ip' is not an IP address");
}

TEST(MimeTypeTest, KnowsTheClientFileTypes) {
  EXPECT_EQ(mimeTypeFor("index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(mimeTypeFor("a/b/style.css"), "text/css; charset=utf-8");
  EXPECT_EQ(mimeTypeFor("x.svg"), "image/svg+xml");
  EXPECT_EQ(mimeTypeFor("frame.jpeg"), "image/jpeg");
  EXPECT_EQ(mimeTypeFor("noextension"), "application/octet-stream");
}

}  // namespace
}  // namespace warpvis::service
