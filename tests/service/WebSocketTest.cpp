// The WebSocket side of HttpServer with a scripted application session: outgoing bounds (text
// queue, latest-wins frame slot), message limits and close handling, independent of rendering.

#include <warpvis/client/Connection.h>
#include <warpvis/service/HttpServer.h>

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace warpvis::service {
namespace {

using namespace std::chrono_literals;

// Echoes text; on "burst N" sends N frames of 1 MiB each as fast as it can.
class ScriptedSession : public WsSession {
 public:
  explicit ScriptedSession(std::weak_ptr<WsConnection> c, std::atomic<int>& closed)
      : mConn(std::move(c)), mClosed(closed) {}
  void onMessage(std::string_view data, bool binary) override {
    auto c = mConn.lock();
    if (!c) return;
    if (binary) return c->sendText(nlohmann::json("binary " + std::to_string(data.size())).dump());
    if (data.rfind("burst ", 0) == 0) {
      const int n = std::stoi(std::string(data.substr(6)));
      for (int i = 0; i < n; ++i) {
        protocol::FrameHeader h;
        h.sequence = static_cast<std::uint32_t>(i);
        std::vector<std::uint8_t> payload(1 << 20, static_cast<std::uint8_t>(i));
        c->sendFrame(std::make_shared<const std::vector<std::uint8_t>>(protocol::makeFrameMessage(h, payload)));
      }
      return c->sendText(nlohmann::json("sent " + std::to_string(n)).dump());
    }
    if (data.rfind("stream ", 0) == 0) {  // N frames with sent notices: a video stream's packets
      const int n = std::stoi(std::string(data.substr(7)));
      for (int i = 0; i < n; ++i) {
        protocol::FrameHeader h;
        h.sequence = static_cast<std::uint32_t>(i);
        std::vector<std::uint8_t> payload(1 << 18, static_cast<std::uint8_t>(i));
        c->sendFrame(std::make_shared<const std::vector<std::uint8_t>>(protocol::makeFrameMessage(h, payload)),
                     [this] { ++notices; });
      }
      return c->sendText(nlohmann::json("sent " + std::to_string(n)).dump());
    }
    c->sendText(nlohmann::json(std::string(data)).dump());
  }
  void onClose() override { ++mClosed; }
  static inline std::atomic<int> notices{0};

 private:
  std::weak_ptr<WsConnection> mConn;
  std::atomic<int>& mClosed;
};

class WebSocketTest : public ::testing::Test {
 protected:
  void SetUp() override {
    WsEndpoint ws;
    ws.hardMessageLimit = 4096;
    ws.accept = [this](std::shared_ptr<WsConnection> c, const WsRequestInfo&, std::string&) {
      lastConnection = c;
      return std::make_shared<ScriptedSession>(c, closed);
    };
    ServerOptions o;
    o.port = 0;
    auto s = HttpServer::start(o, {}, {}, ws);
    ASSERT_TRUE(s) << s.error().message;
    server = std::move(*s);
  }
  std::unique_ptr<client::Connection> connect() {
    client::Endpoint e;
    e.port = server->port();
    auto c = client::Connection::connect(e);
    EXPECT_TRUE(c) << (c ? "" : c.error().message);
    return c ? std::move(*c) : nullptr;
  }
  std::string readText(client::Connection& c) {
    auto m = c.read(30s);
    EXPECT_TRUE(m) << (m ? "" : m.error().message);
    if (!m || !std::holds_alternative<nlohmann::json>(*m)) return "";
    return std::get<nlohmann::json>(*m).dump();
  }
  std::atomic<int> closed{0};
  std::weak_ptr<WsConnection> lastConnection;
  std::unique_ptr<HttpServer> server;
};

TEST_F(WebSocketTest, TextIsEchoedInOrder) {
  auto c = connect();
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(c->sendText(std::to_string(i)));
  for (int i = 0; i < 20; ++i) EXPECT_EQ(readText(*c), "\"" + std::to_string(i) + "\"");
}

TEST_F(WebSocketTest, FramesForAClientThatDoesNotReadAreReplacedNotQueued) {
  auto c = connect();
  constexpr int kFrames = 200;  // 200 MiB if they were all kept
  ASSERT_TRUE(c->sendText("burst " + std::to_string(kFrames)));
  std::this_thread::sleep_for(1s);  // not reading
  int frames = 0;
  std::uint32_t lastSequence = 0;
  std::string summary;
  while (summary.empty()) {
    auto m = c->read(30s);
    ASSERT_TRUE(m) << m.error().message;
    if (auto* f = std::get_if<client::Frame>(&*m)) {
      ++frames;
      if (frames > 1) {
        EXPECT_GT(f->header.sequence, lastSequence) << "frames keep their order";
      }
      lastSequence = f->header.sequence;
    } else {
      summary = std::get<nlohmann::json>(*m).dump();
    }
  }
  // What is still on its way after the summary: at most the frame being written and the slot.
  auto conn = lastConnection.lock();
  ASSERT_TRUE(conn);
  const std::uint64_t dropped = conn->droppedFrames();
  ASSERT_LE(std::uint64_t(frames) + dropped, std::uint64_t(kFrames));
  const std::uint64_t pending = kFrames - frames - dropped;
  EXPECT_LE(pending, 2u) << summary;
  for (std::uint64_t i = 0; i < pending; ++i) {
    auto m = c->read(30s);
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_TRUE(std::holds_alternative<client::Frame>(*m));
    ++frames;
    lastSequence = std::get<client::Frame>(*m).header.sequence;
  }
  EXPECT_LT(frames, 20) << "the slow client got " << frames << " of " << kFrames << " frames";
  EXPECT_EQ(lastSequence, std::uint32_t(kFrames - 1)) << "the newest frame is always delivered";
}

// Waits (up to 30 s) until `value` reaches `target`; the value then.
int waitFor(const std::atomic<int>& value, int target) {
  for (int i = 0; i < 3000 && value.load() < target; ++i) std::this_thread::sleep_for(10ms);
  return value.load();
}

// Frames with a sent notice (a video stream's packets) are never replaced: a client that does
// not read still gets every one, in order, and each notice fires once.
TEST_F(WebSocketTest, FramesWithASentNoticeAreAllDeliveredInOrder) {
  ScriptedSession::notices = 0;
  auto c = connect();
  constexpr int kFrames = 40;
  ASSERT_TRUE(c->sendText("stream " + std::to_string(kFrames)));
  std::this_thread::sleep_for(300ms);  // not reading: what the socket holds back must wait
  int frames = 0;
  for (int expected = 0; expected < kFrames;) {
    auto m = c->read(30s);
    ASSERT_TRUE(m) << m.error().message;
    if (auto* f = std::get_if<client::Frame>(&*m)) {
      ASSERT_EQ(f->header.sequence, std::uint32_t(expected)) << "every frame, in order";
      ++expected;
      ++frames;
    }
  }
  EXPECT_EQ(frames, kFrames);
  EXPECT_EQ(waitFor(ScriptedSession::notices, kFrames), kFrames);
  auto conn = lastConnection.lock();
  ASSERT_TRUE(conn);
  EXPECT_EQ(conn->droppedFrames(), 0u);
}

// A connection that ends with such frames still queued fires their notices (the sender would
// otherwise wait for them for ever).
TEST_F(WebSocketTest, AClosedConnectionFiresTheNoticesOfFramesItNeverWrote) {
  ScriptedSession::notices = 0;
  {
    auto c = connect();
    ASSERT_TRUE(c->sendText("stream 60"));  // 15 MiB: more than the socket buffers take
    auto first = c->read(30s);              // the session has them: then the client goes
    ASSERT_TRUE(first) << first.error().message;
  }
  EXPECT_EQ(waitFor(ScriptedSession::notices, 60), 60);
}

TEST_F(WebSocketTest, AMessageOverTheHardLimitClosesTheConnection) {
  auto c = connect();
  ASSERT_TRUE(c->sendText(std::string(4000, 'a')));
  EXPECT_EQ(readText(*c).size(), 4002u);  // quoted JSON string
  ASSERT_TRUE(c->sendText(std::string(5000, 'a')));
  auto m = c->read(10s);
  EXPECT_FALSE(m);
  for (int i = 0; i < 200 && closed.load() == 0; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(closed.load(), 1);
}

// Issue 18: a text message up to the hard (publish) limit was read in full before the protocol's
// own limit refused it (8 texts of 60 MiB: +490 MB RSS). Now a text over the text limit reaches
// the session cut to the limit and one byte (so its check refuses it), the rest dropped as it
// arrives; binary messages keep the hard limit; the connection stays open.
TEST(WebSocketTextLimitTest, ATextOverTheTextLimitReachesTheSessionCut) {
  std::atomic<int> closed{0};
  WsEndpoint ws;
  ws.hardMessageLimit = 8 << 20;
  ws.textMessageLimit = 1000;
  ws.accept = [&closed](std::shared_ptr<WsConnection> c, const WsRequestInfo&, std::string&) {
    return std::make_shared<ScriptedSession>(c, closed);
  };
  ServerOptions o;
  o.port = 0;
  auto server = HttpServer::start(o, {}, {}, ws);
  ASSERT_TRUE(server) << server.error().message;
  client::Endpoint e;
  e.port = (*server)->port();
  auto c = client::Connection::connect(e);
  ASSERT_TRUE(c) << c.error().message;
  auto readText = [&] {
    auto m = (*c)->read(30s);
    EXPECT_TRUE(m) << (m ? "" : m.error().message);
    return m && std::holds_alternative<nlohmann::json>(*m) ? std::get<nlohmann::json>(*m).get<std::string>() : "";
  };
  ASSERT_TRUE((*c)->sendText(std::string(1000, 'a')));
  EXPECT_EQ(readText().size(), 1000u);  // at the limit: whole
  ASSERT_TRUE((*c)->sendText(std::string(6 << 20, 'b')));
  EXPECT_EQ(readText(), std::string(1001, 'b'));
  ASSERT_TRUE((*c)->sendBinary(std::vector<std::uint8_t>(6 << 20, 7)));
  EXPECT_EQ(readText(), "binary " + std::to_string(6 << 20));
  ASSERT_TRUE((*c)->sendText("after"));
  EXPECT_EQ(readText(), "after");
  EXPECT_EQ(closed.load(), 0);
}

TEST_F(WebSocketTest, StoppingWithOpenConnectionsIsClean) {
  auto a = connect();
  auto b = connect();
  ASSERT_TRUE(a->sendText("x"));
  EXPECT_EQ(readText(*a), "\"x\"");
  server->stop();
  server.reset();  // sessions are destroyed with the connections; no onClose needed, no leak
  EXPECT_FALSE(a->read(5s));
}

}  // namespace
}  // namespace warpvis::service
