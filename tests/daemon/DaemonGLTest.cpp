// The daemon end to end over loopback: a real WebSocket client (client/lib) against a Daemon
// running in this process on a free port, its render thread on its own EGL context. Frames are
// compared against direct renders of the same scene on the test's own context.

#include <warpvis/client/Connection.h>
#include <warpvis/daemon/Daemon.h>
#include <warpvis/grid/DemoDataset.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/grid/ZonePiece.h>
#include <warpvis/image/Compare.h>
#include <warpvis/pipeline/ZoneRender.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/stream/MovingShell.h>
#include <warpvis/warp/Warp.h>

#include "CgnsSeriesWrite.h"
#include "GlTestContext.h"
#include "TempDir.h"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <thread>

namespace warpvis::daemon {
namespace {

using client::Connection;
using client::Frame;
using client::Message;
using nlohmann::json;
using namespace std::chrono_literals;

constexpr std::int64_t kWarpVoxels = 24 * 24 * 24;  // small: the tests build several

// Two small time-varying datasets under one data root.
struct TestData {
  test::TempDir dir;
  std::filesystem::path root() const { return dir.path() / "data"; }
  TestData() {
    grid::DemoParams a;
    a.dims = {24, 20, 16};
    a.steps = 4;
    EXPECT_TRUE(grid::ensureDemoDataset(root() / "shell", a));
    grid::DemoParams b;
    b.dims = {16, 16, 12};
    b.steps = 3;
    b.timeStep = 1.0;
    EXPECT_TRUE(grid::ensureDemoDataset(root() / "small", b));
  }
};

DaemonOptions testOptions(const TestData& data) {
  DaemonOptions o;
  o.server.port = 0;
  o.dataRoot = data.root();
  o.store.warpCacheDir = data.dir.path() / "cache";
  o.store.defaultWarpVoxels = kWarpVoxels;
  o.render.encoderThreads = 2;
  o.maxMessageBytes = 4096;
  return o;
}

std::unique_ptr<Connection> connectTo(const Daemon& d, const std::string& token = {}) {
  client::Endpoint e;
  e.port = d.port();
  e.token = token;
  auto c = Connection::connect(e);
  EXPECT_TRUE(c) << (c ? "" : c.error().message);
  return c ? std::move(*c) : nullptr;
}

// GET `path` from the daemon on `port` (Host 127.0.0.1, no token).
boost::beast::http::response<boost::beast::http::string_body> httpGet(std::uint16_t port, const std::string& path) {
  namespace beast = boost::beast;
  boost::asio::io_context ioc;
  beast::tcp_stream s(ioc);
  s.connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
  beast::http::request<beast::http::string_body> r{beast::http::verb::get, path, 11};
  r.set(beast::http::field::host, "127.0.0.1");
  beast::http::write(s, r);
  beast::flat_buffer b;
  beast::http::response<beast::http::string_body> res;
  beast::http::read(s, b, res);
  return res;
}

json answerJson(Connection& c, protocol::Request r, std::chrono::milliseconds timeout = 120s) {
  auto id = c.send(std::move(r));
  EXPECT_TRUE(id);
  auto m = c.waitFor(*id, timeout);
  EXPECT_TRUE(m) << (m ? "" : m.error().message);
  if (!m) return json();
  if (const auto* j = std::get_if<json>(&*m)) return *j;
  ADD_FAILURE() << "expected JSON, got " << client::describe(*m);
  return json();
}

Frame answerFrame(Connection& c, protocol::Request r, std::chrono::milliseconds timeout = 60s) {
  auto id = c.send(std::move(r));
  EXPECT_TRUE(id);
  auto m = c.waitFor(*id, timeout);
  EXPECT_TRUE(m) << (m ? "" : m.error().message);
  if (m) {
    if (auto* f = std::get_if<Frame>(&*m)) return std::move(*f);
    ADD_FAILURE() << "expected a frame, got " << client::describe(*m);
  }
  return {};
}

protocol::SceneUpdate pngScene(int w, int h) {
  protocol::SceneUpdate u;
  u.size = std::array<std::int64_t, 2>{w, h};
  u.quality = protocol::Quality{"png", std::nullopt, std::nullopt};
  return u;
}

// The scene message of `opened` back into a render::Scene, the way the daemon reads it.
ViewState viewFrom(const json& sceneJson, const ViewContext& context) {
  json j = sceneJson;
  j["type"] = "scene";
  auto parsed = protocol::parseRequest(j.dump(), 1 << 20);
  EXPECT_TRUE(std::holds_alternative<protocol::Request>(parsed));
  ViewState base = defaultView(context, 0, render::summariseValues(std::vector<float>{0.0f, 1.0f}));
  auto v = applyUpdate(std::get<protocol::SceneUpdate>(std::get<protocol::Request>(parsed).body), base, context);
  EXPECT_TRUE(v) << (v ? "" : v.error().message);
  return v ? *v : base;
}

// Renders a dataset's scene on the test's own context, independently of the daemon: the same
// pipeline (seam splits, one shared warp budget) from the files.
image::Image directRender(const std::filesystem::path& descriptor, const ViewState& view) {
  auto ds = dataset::openDataset(descriptor);
  EXPECT_TRUE(ds);
  pipeline::ZoneSetOptions o;
  o.zones = view.scene.zones;
  o.warpVoxels = kWarpVoxels;
  auto set = pipeline::prepareZoneSet((*ds)->zones(), o);
  EXPECT_TRUE(set) << (set ? "" : set.error().message);
  auto values = pipeline::readPieceScalars(**ds, view.field, view.scene.step, *set);
  EXPECT_TRUE(values);
  auto renderer = render::VolumeRenderer::create();
  EXPECT_TRUE(renderer);
  EXPECT_TRUE(pipeline::loadZoneSet(**renderer, *set, *values, 1));
  render::Scene scene = view.scene;
  scene.zones.clear();  // the pipeline prepared just the visible zones
  auto frame = (*renderer)->render(scene);
  EXPECT_TRUE(frame) << (frame ? "" : frame.error().message);
  return frame ? frame->image : image::Image{};
}

ViewContext contextOf(const std::filesystem::path& descriptor) {
  auto ds = dataset::openDataset(descriptor);
  ViewContext c;
  for (const auto& z : (*ds)->zones()) {
    c.zoneBoxes.push_back(z.bounds());
    c.zoneDims.push_back(z.dims());
  }
  for (const auto& f : (*ds)->fields()) c.fields.push_back(f.name);
  c.steps = (*ds)->steps().size();
  return c;
}

std::filesystem::path descriptorOf(const TestData& data, const std::string& name) {
  return data.root() / name / "demo-shell.json";
}

protocol::Request req(protocol::RequestBody body) {
  return protocol::Request{std::nullopt, std::move(body)};
}

class DaemonGLTest : public ::testing::Test {
 protected:
  void SetUp() override {
    WARPVIS_REQUIRE_GL_CONTEXT();
    data = std::make_unique<TestData>();
    auto d = Daemon::start(testOptions(*data));
    ASSERT_TRUE(d) << d.error().message;
    daemon = std::move(*d);
  }
  std::unique_ptr<TestData> data;
  std::unique_ptr<Daemon> daemon;
};

TEST_F(DaemonGLTest, HelloListOpenSceneGivesTheFrameOfADirectRender) {
  auto c = connectTo(*daemon);
  ASSERT_TRUE(c);
  const json hello = answerJson(*c, req(protocol::Hello{protocol::kVersion, "test"}));
  auto h = protocol::helloFromJson(hello);
  ASSERT_TRUE(h) << hello.dump();
  EXPECT_EQ(h->version, protocol::kVersion);
  EXPECT_EQ(h->limits.maxMessageBytes, 4096);
  // Debian's FFmpeg has both encoders (install-deps.sh): the daemon offers both streams.
  for (const char* codec : {"h264", "vp9"}) {
    EXPECT_NE(std::find(h->capabilities.begin(), h->capabilities.end(), codec), h->capabilities.end()) << codec;
  }

  auto list = protocol::datasetsFromJson(answerJson(*c, req(protocol::ListDatasets{})));
  ASSERT_TRUE(list);
  std::vector<std::string> names;
  for (const auto& d : *list) names.push_back(d.name);
  EXPECT_EQ(names, (std::vector<std::string>{"shell/demo-shell", "small/demo-shell"}));

  std::vector<json> progress;
  auto id = c->send(req(protocol::Open{"shell/demo-shell", std::nullopt, std::nullopt, std::nullopt}));
  ASSERT_TRUE(id);
  auto m = c->waitFor(*id, 120s, [&](const Message& other) {
    if (auto* j = std::get_if<json>(&other)) progress.push_back(*j);
  });
  ASSERT_TRUE(m) << m.error().message;
  auto opened = protocol::openedFromJson(std::get<json>(*m));
  ASSERT_TRUE(opened) << std::get<json>(*m).dump();
  EXPECT_EQ(opened->times.size(), 4u);
  ASSERT_EQ(opened->warps.size(), 1u);
  EXPECT_FALSE(opened->warps[0].cached);  // first open builds
  EXPECT_GT(opened->warps[0].errorMaxPct, 0.0);
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.back().value("type", ""), "progress");
  EXPECT_DOUBLE_EQ(progress.back().value("fraction", 0.0), 1.0);

  protocol::SceneUpdate u = pngScene(96, 72);
  u.step = 2;
  Frame f = answerFrame(*c, req(u));
  EXPECT_EQ(f.header.width, 96);
  EXPECT_EQ(f.header.height, 72);
  EXPECT_EQ(f.header.step, 2u);
  EXPECT_EQ(f.header.encoding, ImageEncoding::Png);
  EXPECT_DOUBLE_EQ(f.header.time, 0.5);
  EXPECT_GT(f.header.warpErrorPx, 0.0f);
  auto got = f.decode();
  ASSERT_TRUE(got) << got.error().message;

  // The same scene rendered here: the same pixels (PNG is lossless, both run the same shaders).
  const ViewContext ctx = contextOf(descriptorOf(*data, "shell"));
  ViewState view = viewFrom(opened->scene, ctx);
  view.scene.width = 96;
  view.scene.height = 72;
  view.scene.step = 2;
  const image::Image expected = directRender(descriptorOf(*data, "shell"), view);
  auto cmp = image::compareImages(*got, expected);
  ASSERT_TRUE(cmp);
  EXPECT_EQ(cmp->maxError, 0) << "RMSE " << cmp->rmse;
  std::int64_t lit = 0;
  for (std::size_t i = 0; i < got->rgba.size(); i += 4) lit += got->rgba[i] + got->rgba[i + 1] + got->rgba[i + 2] > 0;
  EXPECT_GT(lit, 300) << "the frame should show the shell";

  // JPEG at quality 95: close to the direct render, not equal.
  protocol::SceneUpdate j;
  j.quality = protocol::Quality{"jpeg", 95, "444"};
  Frame jf = answerFrame(*c, req(j));
  EXPECT_EQ(jf.header.encoding, ImageEncoding::Jpeg);
  auto jpeg = jf.decode();
  ASSERT_TRUE(jpeg);
  auto jcmp = image::compareImages(*jpeg, expected);
  ASSERT_TRUE(jcmp);
  EXPECT_GT(jcmp->psnr, 35.0);
  EXPECT_LT(jf.payload.size(), f.payload.size());
}

TEST_F(DaemonGLTest, SecondOpenOfADatasetUsesTheWarpCache) {
  auto c = connectTo(*daemon);
  ASSERT_TRUE(c);
  auto first = protocol::openedFromJson(answerJson(*c, req(protocol::Open{"small/demo-shell", {}, {}, {}})));
  ASSERT_TRUE(first);
  EXPECT_FALSE(first->warps[0].cached);
  daemon.reset();  // a new daemon: only the disk cache remains
  auto d = Daemon::start(testOptions(*data));
  ASSERT_TRUE(d);
  daemon = std::move(*d);
  auto c2 = connectTo(*daemon);
  auto second = protocol::openedFromJson(answerJson(*c2, req(protocol::Open{"small/demo-shell", {}, {}, {}})));
  ASSERT_TRUE(second);
  EXPECT_TRUE(second->warps[0].cached);
  EXPECT_EQ(second->warps[0].errorMaxPct, first->warps[0].errorMaxPct);
  EXPECT_EQ(daemon->metrics().warpCacheHits.load(), 1u);
}

TEST_F(DaemonGLTest, ConcurrentSessionsWithDifferentDatasetsGetTheirOwnFrames) {
  constexpr int kClients = 4;
  std::vector<image::Image> images(kClients);
  std::vector<std::string> failures(kClients);
  std::vector<std::thread> threads;
  for (int i = 0; i < kClients; ++i) {
    threads.emplace_back([&, i] {
      client::Endpoint e;
      e.port = daemon->port();
      auto c = Connection::connect(e);
      if (!c) return void(failures[i] = c.error().message);
      const std::string name = i % 2 == 0 ? "shell/demo-shell" : "small/demo-shell";
      auto id = (*c)->send(req(protocol::Open{name, {}, {}, {}}));
      auto o = (*c)->waitFor(*id, 120s);
      if (!o || client::isError(*o)) return void(failures[i] = o ? client::describe(*o) : o.error().message);
      for (int k = 0; k < 3; ++k) {
        protocol::SceneUpdate u = pngScene(64, 48);
        u.view = std::array<double, 2>{30.0 * k, 10.0};
        auto fid = (*c)->send(req(u));
        auto m = (*c)->waitFor(*fid, 60s);
        if (!m || !std::holds_alternative<Frame>(*m)) {
          return void(failures[i] = m ? client::describe(*m) : m.error().message);
        }
        if (k == 2) images[i] = *std::get<Frame>(*m).decode();
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int i = 0; i < kClients; ++i) EXPECT_EQ(failures[i], "") << "client " << i;
  // Same dataset and view: identical; different datasets: different.
  EXPECT_EQ(images[0].rgba, images[2].rgba);
  EXPECT_EQ(images[1].rgba, images[3].rgba);
  EXPECT_NE(images[0].rgba, images[1].rgba);
}

TEST_F(DaemonGLTest, ABurstOfCameraUpdatesCoalescesToTheLastCamera) {
  auto c = connectTo(*daemon);
  ASSERT_TRUE(c);
  ASSERT_FALSE(client::isError(Message(answerJson(*c, req(protocol::Open{"shell/demo-shell", {}, {}, {}})))));
  constexpr int kUpdates = 100;
  std::int64_t lastId = 0;
  for (int i = 0; i < kUpdates; ++i) {
    protocol::SceneUpdate u = pngScene(160, 120);
    u.view = std::array<double, 2>{3.6 * i, 15.0};
    auto id = c->send(req(u));
    ASSERT_TRUE(id);
    lastId = *id;
  }
  int frames = 0;
  auto last = c->waitFor(lastId, 120s, [&](const Message& m) { frames += std::holds_alternative<Frame>(m); });
  ASSERT_TRUE(last) << last.error().message;
  ASSERT_TRUE(std::holds_alternative<Frame>(*last)) << client::describe(*last);
  ++frames;
  EXPECT_LT(frames, 20) << "latest wins: a burst must not render every update";
  EXPECT_GE(daemon->metrics().requestsCoalesced.load(), std::uint64_t(kUpdates - 20));

  // The last frame is the last camera: equal to a fresh request of that view on a new session.
  auto c2 = connectTo(*daemon);
  answerJson(*c2, req(protocol::Open{"shell/demo-shell", {}, {}, {}}));
  protocol::SceneUpdate u = pngScene(160, 120);
  u.view = std::array<double, 2>{3.6 * (kUpdates - 1), 15.0};
  Frame fresh = answerFrame(*c2, req(u));
  EXPECT_EQ(std::get<Frame>(*last).decode()->rgba, fresh.decode()->rgba);
}

// scene.scalar_precision: the daemon's steps quantised by the one quantiser render the pixels of
// a direct render at that precision, stay close to the float32 frame, and the header carries
// the bound, half a step over the step's own range (read here from the files).
TEST_F(DaemonGLTest, QuantisedStepsRenderWithinTheirBoundAndTheHeaderCarriesIt) {
  auto c = connectTo(*daemon);
  const json opened = answerJson(*c, req(protocol::Open{"shell/demo-shell", {}, {}, {}}));
  auto o = protocol::openedFromJson(opened);
  ASSERT_TRUE(o) << opened.dump();
  const ViewContext ctx = contextOf(descriptorOf(*data, "shell"));
  ViewState view = viewFrom(o->scene, ctx);
  view.scene.width = 96;
  view.scene.height = 72;
  view.scene.step = 1;
  const image::Image exact = directRender(descriptorOf(*data, "shell"), view);

  auto ds = dataset::openDataset(descriptorOf(*data, "shell"));
  ASSERT_TRUE(ds);
  auto values = (*ds)->readScalars(0, 1, 0);
  ASSERT_TRUE(values);
  const auto [lo, hi] = std::minmax_element(values->begin(), values->end());

  protocol::SceneUpdate u = pngScene(96, 72);
  u.step = 1;
  u.scalarPrecision = "float32";
  Frame f32 = answerFrame(*c, req(u));
  EXPECT_EQ(f32.header.scalarError, 0.0f);
  for (const auto& [name, levels, worst] : {std::tuple{"unorm16", 65535.0, 1}, std::tuple{"unorm8", 255.0, 6}}) {
    u.scalarPrecision = name;
    Frame f = answerFrame(*c, req(u));
    EXPECT_FLOAT_EQ(f.header.scalarError, float((double(*hi) - double(*lo)) / (2.0 * levels))) << name;
    auto got = f.decode();
    ASSERT_TRUE(got) << got.error().message;
    ViewState q = view;
    q.scene.scalarPrecision = *parseScalarFormat(name);
    auto same = image::compareImages(*got, directRender(descriptorOf(*data, "shell"), q));
    ASSERT_TRUE(same);
    EXPECT_EQ(same->maxError, 0) << name << ": the codes and decode of a direct render at that precision";
    auto close = image::compareImages(*got, exact);
    ASSERT_TRUE(close);
    EXPECT_LE(close->maxError, worst) << name << " against float32, RMSE " << close->rmse;
  }
  u.scalarPrecision = "unorm4";
  ASSERT_TRUE(c->send(req(u)));
  auto m = c->read(30s);
  ASSERT_TRUE(m && client::isError(*m));
  EXPECT_NE(std::get<json>(*m)["message"].get<std::string>().find("scalar_precision"), std::string::npos);
}

TEST_F(DaemonGLTest, AnUnchangedSceneIsNotRenderedAgain) {
  auto c = connectTo(*daemon);
  answerJson(*c, req(protocol::Open{"small/demo-shell", {}, {}, {}}));
  Frame a = answerFrame(*c, req(pngScene(80, 60)));
  const auto rendered = daemon->metrics().renderSeconds.count();
  Frame b = answerFrame(*c, req(protocol::SceneUpdate{}));
  EXPECT_EQ(daemon->metrics().renderSeconds.count(), rendered);
  EXPECT_EQ(daemon->metrics().framesReused.load(), 1u);
  EXPECT_EQ(a.payload, b.payload);
  EXPECT_EQ(b.header.renderMs, 0.0f);
  EXPECT_GT(b.header.sequence, a.header.sequence);
}

TEST_F(DaemonGLTest, BadRequestsGetAnErrorAndTheSessionStaysUsable) {
  auto c = connectTo(*daemon);
  auto expectError = [&](const std::string& text, const std::string& code, const std::string& words) {
    ASSERT_TRUE(c->sendText(text));
    auto m = c->read(30s);
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_TRUE(client::isError(*m)) << client::describe(*m);
    const json& j = std::get<json>(*m);
    EXPECT_EQ(j["code"], code) << j.dump();
    EXPECT_NE(j["message"].get<std::string>().find(words), std::string::npos) << j.dump();
  };
  expectError("{not json", "bad_message", "not valid JSON");
  expectError("[1,2]", "bad_message", "not a JSON object");
  expectError(R"({"type":"fly","id":3})", "unknown_type", "fly");
  expectError(R"({"type":"open","id":4,"dataset":"small/demo-shell","warp_voxel":9})", "bad_message", "warp_voxel");
  expectError(R"({"type":"scene","id":5})", "not_open", "open a dataset first");
  expectError(R"({"type":"keyframe","id":50})", "not_open", "keyframe: open a dataset first");
  expectError(R"({"type":"open","id":6,"dataset":"../../etc/passwd"})", "invalid_argument", "..");
  expectError(R"({"type":"open","id":7,"dataset":"/etc/passwd"})", "invalid_argument", "");
  expectError(R"({"type":"open","id":8,"dataset":"nope"})", "not_found", "nope");
  expectError(R"({"type":"open","id":11,"dataset":"small/demo-shell","warp_voxels":1000000000})", "limit_exceeded",
              "warp_voxels");
  expectError(R"({"type":"open","id":12,"dataset":"small/demo-shell","warp_method":"spline"})", "invalid_argument",
              "spline");
  expectError(R"({"type":"hello","id":9,"padding":")" + std::string(5000, 'x') + "\"}", "limit_exceeded",
              "over the limit");
  expectError(R"({"type":"hello","id":10,"version":99})", "version_mismatch", "99");
  // Nesting past any message's need: refused before it is parsed (deeper, it crashed the daemon).
  expectError(R"({"type":"scene","id":13,"transfer":)" + std::string(1500, '[') + std::string(1500, ']') + "}",
              "bad_message", "nests deeper than 32 levels");
  ASSERT_TRUE(c->sendBinary({1, 2, 3}));
  auto bin = c->read(30s);
  ASSERT_TRUE(bin);
  EXPECT_TRUE(client::isError(*bin));

  // Still usable: open, then a bad scene (named key), then a good one.
  answerJson(*c, req(protocol::Open{"small/demo-shell", {}, {}, {}}));
  expectError(R"({"type":"scene","id":20,"size":[0,10]})", "bad_message", "scene.size");
  expectError(R"({"type":"scene","id":21,"step":99})", "not_found", "scene.step: 99 is outside 0..2");
  expectError(R"({"type":"scene","id":22,"size":[9000,10]})", "limit_exceeded", "scene.width: 9000");
  expectError(R"({"type":"scene","id":23,"mode":"reference"})", "invalid_argument", "reference");
  expectError(R"({"type":"scene","id":24,"quality":{"jpeg_quality":0}})", "bad_message", "jpeg_quality");
  expectError(R"({"type":"scene","id":25,"quality":{"format":"av1"}})", "invalid_argument",
              "scene.quality.format: 'av1' is not jpeg, png, h264 or vp9");
  expectError(R"({"type":"scene","id":26,"quality":{"format":"h264","crf":55}})", "invalid_argument",
              "scene.quality: crf 55 is outside 0..51 (h264)");
  expectError(R"({"type":"scene","id":27,"quality":{"still":"h264"}})", "invalid_argument",
              "scene.quality.still: 'h264' is not jpeg, png or none");
  Frame f = answerFrame(*c, req(pngScene(40, 30)));
  EXPECT_EQ(f.header.width, 40);
}

// Sends raw text; the answer must be an error whose message holds `words`.
void expectErrorOn(Connection& c, const std::string& text, const std::string& words) {
  ASSERT_TRUE(c.sendText(text));
  auto m = c.read(30s);
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_TRUE(client::isError(*m)) << client::describe(*m);
  const json& j = std::get<json>(*m);
  EXPECT_NE(j["message"].get<std::string>().find(words), std::string::npos) << j.dump();
}

TEST_F(DaemonGLTest, SurfacesOutlineAndShadingAreDrawnAsADirectRenderDrawsThem) {
  auto c = connectTo(*daemon);
  const json openedJson = answerJson(*c, req(protocol::Open{"shell/demo-shell", {}, {}, {}}));
  auto opened = protocol::openedFromJson(openedJson);
  ASSERT_TRUE(opened) << openedJson.dump();
  protocol::SceneUpdate u = pngScene(96, 72);
  u.surfaces = std::vector<std::string>{"k=0", "i=-1:0.8,0.7,0.6"};
  u.outline = true;
  u.shading = true;
  Frame f = answerFrame(*c, req(u));
  auto got = f.decode();
  ASSERT_TRUE(got) << got.error().message;
  // The state the daemon echoes carries them, in the text form.
  json state = opened->scene;
  state["surfaces"] = json::array({"k=0", "i=-1:0.8,0.7,0.6"});
  state["outline"] = true;
  state["shading"] = true;
  const ViewContext ctx = contextOf(descriptorOf(*data, "shell"));
  ViewState view = viewFrom(state, ctx);
  view.scene.width = 96;
  view.scene.height = 72;
  ASSERT_EQ(view.scene.surfaces.size(), 2u);
  const image::Image expected = directRender(descriptorOf(*data, "shell"), view);
  auto cmp = image::compareImages(*got, expected);
  ASSERT_TRUE(cmp);
  EXPECT_EQ(cmp->maxError, 0) << "RMSE " << cmp->rmse;
  ViewState bare = view;
  bare.scene.surfaces.clear();
  bare.scene.outline = false;
  bare.scene.shading = false;
  EXPECT_GT(image::compareImages(*got, directRender(descriptorOf(*data, "shell"), bare))->maxError, 50)
      << "the surfaces must show";
  EXPECT_EQ(toJson(view, ctx)["surfaces"], state["surfaces"]);

  expectErrorOn(*c, R"({"type":"scene","id":30,"surfaces":["k=99"]})", "scene.surfaces[0] 'k=99': zone 0");
  expectErrorOn(*c, R"({"type":"scene","id":31,"surfaces":["x=0"]})", "scene.surfaces[0]: surface 'x=0'");
  expectErrorOn(*c, R"({"type":"scene","id":32,"surfaces":"k=0"})", "scene.surfaces: expected an array");
  expectErrorOn(*c, R"({"type":"scene","id":33,"surfaces":["k=0@4"]})", "zone 4 is outside 0..0");
  expectErrorOn(*c, R"({"type":"scene","id":34,"mode":"resampled"})", "scene.shading: resampled mode is not shaded");
}

TEST_F(DaemonGLTest, AMessageOverTheHardLimitClosesOnlyThatConnection) {
  auto c = connectTo(*daemon);
  // The daemon closes as soon as it reads the frame's length, so the rest of the write may be
  // refused (connection reset): a failed send is as good as a sent one, but a reply is not.
  if (auto sent = c->sendText(std::string(2 << 20, ' ')); !sent) {
    EXPECT_NE(sent.error().message.find("send failed"), std::string::npos) << sent.error().message;
  }
  auto m = c->read(30s);
  EXPECT_FALSE(m);  // closed by the daemon (1009)
  auto c2 = connectTo(*daemon);
  EXPECT_TRUE(protocol::helloFromJson(answerJson(*c2, req(protocol::Hello{}))));
}

TEST_F(DaemonGLTest, AClientThatDisconnectsMidRenderLeavesTheDaemonServing) {
  for (int i = 0; i < 3; ++i) {
    auto c = connectTo(*daemon);
    answerJson(*c, req(protocol::Open{"shell/demo-shell", {}, {}, {}}));
    protocol::SceneUpdate u = pngScene(320, 240);
    u.view = std::array<double, 2>{10.0 * i, 0.0};
    ASSERT_TRUE(c->send(req(u)));
    c.reset();  // gone before its frame
  }
  for (int i = 0; i < 200 && daemon->metrics().sessions.load() > 0; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(daemon->metrics().sessions.load(), 0);
  auto c = connectTo(*daemon);
  answerJson(*c, req(protocol::Open{"shell/demo-shell", {}, {}, {}}));
  Frame f = answerFrame(*c, req(pngScene(64, 48)));
  EXPECT_EQ(f.header.width, 64);
}

// A frame drawn in bands (36 bands of 2 rows: --band-samples 2^16 for a 96×72 frame) is the
// frame a direct render draws whole, pixel for pixel.
TEST(BandedFrameDaemonGLTest, AFrameDrawnInBandsIsTheDirectRendersPixels) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  TestData data;
  DaemonOptions o = testOptions(data);
  o.render.bandSamples = std::int64_t{1} << 16;
  auto d = Daemon::start(o);
  ASSERT_TRUE(d) << d.error().message;
  auto c = connectTo(**d);
  ASSERT_TRUE(c);
  const json openedJson = answerJson(*c, req(protocol::Open{"shell/demo-shell", {}, {}, {}}));
  Frame f = answerFrame(*c, req(pngScene(96, 72)));
  EXPECT_GT((*d)->metrics().frameBands.load(), 10u);
  auto got = f.decode();
  ASSERT_TRUE(got) << got.error().message;
  ViewState view = viewFrom(openedJson["scene"], contextOf(descriptorOf(data, "shell")));
  view.scene.width = 96;
  view.scene.height = 72;
  auto same = image::compareImages(*got, directRender(descriptorOf(data, "shell"), view));
  ASSERT_TRUE(same);
  EXPECT_EQ(same->maxError, 0) << "RMSE " << same->rmse;
}

// The fair share: beside the heaviest frame the limits allow (2^35 samples: 1024×1024 at 32 000
// samples a ray, about a minute and a half of llvmpipe), another session's small frame is drawn
// after one band of it (2^27 samples), not after the whole frame. Its wait is printed.
TEST_F(DaemonGLTest, ASmallFrameIsDrawnBetweenTheBandsOfTheHeaviestAllowedOne) {
  auto heavy = connectTo(*daemon);
  ASSERT_TRUE(heavy);
  answerJson(*heavy, req(protocol::Open{"shell/demo-shell", {}, {}, {}}));
  const double diagonal = contextOf(descriptorOf(*data, "shell")).zoneBoxes[0].diagonal();
  protocol::SceneUpdate big = pngScene(1024, 1024);
  big.sampleDistance = diagonal / 32000.0;
  ASSERT_TRUE(heavy->send(req(big)));
  const std::uint64_t bands = (std::uint64_t{1} << 35) / (std::uint64_t{1} << 27);  // 256: one per 4 rows
  for (int i = 0; i < 6000 && daemon->metrics().frameBands.load() == 0; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_GT(daemon->metrics().frameBands.load(), 0u) << "the heavy frame's first band never came";

  auto small = connectTo(*daemon);
  ASSERT_TRUE(small);
  answerJson(*small, req(protocol::Open{"shell/demo-shell", {}, {}, {}}));
  const auto t0 = std::chrono::steady_clock::now();
  Frame f = answerFrame(*small, req(pngScene(64, 48)), 120s);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(f.header.width, 64);
  const std::uint64_t drawn = daemon->metrics().frameBands.load();
  EXPECT_LT(drawn, bands) << "the heavy frame was finished before the small one";
  std::printf("small frame beside the heaviest allowed one: %.3f s (its %llu of %llu bands drawn by then)\n", waited,
              static_cast<unsigned long long>(drawn), static_cast<unsigned long long>(bands));
  heavy.reset();  // its session closes: the rest of its frame is dropped
}

TEST_F(DaemonGLTest, PlaybackSendsEveryStepInOrderThenStops) {
  auto c = connectTo(*daemon);
  answerJson(*c, req(protocol::Open{"shell/demo-shell", {}, {}, {}}));
  answerFrame(*c, req(pngScene(48, 36)));
  protocol::Play p;
  p.fps = 50;
  p.loop = false;
  auto id = c->send(req(p));
  ASSERT_TRUE(id);
  std::vector<std::uint32_t> steps;
  bool stopped = false;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!stopped && std::chrono::steady_clock::now() < deadline) {
    auto m = c->read(30s);
    ASSERT_TRUE(m) << m.error().message;
    if (auto* f = std::get_if<Frame>(&*m)) {
      EXPECT_TRUE(f->header.playing);
      EXPECT_EQ(f->header.requestId, *id);
      steps.push_back(f->header.step);
    } else {
      const json& j = std::get<json>(*m);
      ASSERT_EQ(j["type"], "play_state") << j.dump();
      stopped = !j["playing"].get<bool>();
      if (stopped) {
        EXPECT_EQ(j["step"], 3);
      }
    }
  }
  EXPECT_TRUE(stopped);
  EXPECT_EQ(steps, (std::vector<std::uint32_t>{0, 1, 2, 3}));
}

TEST_F(DaemonGLTest, AMissingStepFileIsAnErrorForThatStepOnly) {
  // Remove step 1's file of the small dataset (files named by step in the descriptor).
  std::ifstream in(descriptorOf(*data, "small"));
  const json d = json::parse(in);
  const std::string file = d["fields"][0]["steps"][1]["files"][0].get<std::string>();
  std::filesystem::remove(data->root() / "small" / file);
  auto c = connectTo(*daemon);
  answerJson(*c, req(protocol::Open{"small/demo-shell", {}, {}, {}}));
  protocol::SceneUpdate u = pngScene(32, 24);
  u.step = 1;
  auto id = c->send(req(u));
  auto m = c->waitFor(*id, 60s);
  ASSERT_TRUE(m);
  ASSERT_TRUE(client::isError(*m)) << client::describe(*m);
  const std::string message = std::get<json>(*m)["message"].get<std::string>();
  EXPECT_EQ(message.rfind("step 1: ", 0), 0u) << message;
  EXPECT_EQ(message.find("step 1: step 1"), std::string::npos) << "said once: " << message;
  // The file named as the client knows it (inside the data root), not by the server's path.
  EXPECT_NE(message.find("small/" + file), std::string::npos) << message;
  EXPECT_EQ(message.find(data->dir.path().string()), std::string::npos) << message;
  u.step = 2;
  Frame f = answerFrame(*c, req(u));
  EXPECT_EQ(f.header.step, 2u);
}

TEST_F(DaemonGLTest, HistogramCountsEveryFiniteNode) {
  auto c = connectTo(*daemon);
  answerJson(*c, req(protocol::Open{"small/demo-shell", {}, {}, {}}));
  protocol::HistogramRequest h;
  h.bins = 16;
  auto hist = protocol::histogramFromJson(answerJson(*c, req(h)));
  ASSERT_TRUE(hist);
  ASSERT_EQ(hist->counts.size(), 16u);
  std::int64_t total = hist->nonFinite;
  for (auto n : hist->counts) total += n;
  EXPECT_EQ(total, 16 * 16 * 12);
  EXPECT_LT(hist->lo, hist->hi);
}

TEST_F(DaemonGLTest, MetricsReportFramesAndLatencies) {
  auto c = connectTo(*daemon);
  answerJson(*c, req(protocol::Open{"small/demo-shell", {}, {}, {}}));
  answerFrame(*c, req(pngScene(32, 24)));
  const auto res = httpGet(daemon->port(), "/metrics");
  EXPECT_EQ(res.result_int(), 200u);
  EXPECT_NE(res.body().find("warpvis_frames_sent_total 1\n"), std::string::npos) << res.body();
  EXPECT_NE(res.body().find("warpvis_render_seconds_count 1\n"), std::string::npos);
  EXPECT_NE(res.body().find("warpvis_sessions 1\n"), std::string::npos);
}

// Issue 19: the drain (SIGTERM in warpvisd) tells open sessions to reconnect and keeps serving
// them until they leave; new sessions and /readyz get 503 from the moment it begins.
TEST_F(DaemonGLTest, ADrainTellsSessionsToReconnectAndRefusesNewOnes) {
  const auto ready = httpGet(daemon->port(), "/readyz");
  EXPECT_EQ(ready.result_int(), 200u);
  const json before = json::parse(ready.body());
  EXPECT_EQ(before["ready"], true);
  EXPECT_EQ(before["draining"], false);
  EXPECT_EQ(before["max_sessions"], 64);
  for (const char* key : {"sessions", "gpu_memory_bytes", "gpu_budget_bytes", "render_queue"}) {
    EXPECT_TRUE(before[key].is_number_integer()) << key;
  }
  auto a = connectTo(*daemon);
  answerJson(*a, req(protocol::Open{"small/demo-shell", {}, {}, {}}));
  answerFrame(*a, req(pngScene(32, 24)));
  const json open = json::parse(httpGet(daemon->port(), "/readyz").body());
  EXPECT_EQ(open["sessions"], 1);
  EXPECT_GT(open["gpu_memory_bytes"].get<std::int64_t>(), 0) << "the opened dataset's volume is on the GPU";

  std::size_t left = 99;
  std::thread drain([&] { left = daemon->drain(30s); });
  // The notice, unasked, with no id.
  Result<Message> m = a->read(10s);
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_TRUE(std::holds_alternative<json>(*m)) << client::describe(*m);
  auto notice = protocol::reconnectFromJson(std::get<json>(*m));
  ASSERT_TRUE(notice) << std::get<json>(*m).dump();
  EXPECT_EQ(notice->reason, "draining");
  EXPECT_EQ(notice->closeInMs, 30000);
  EXPECT_TRUE(std::get<json>(*m)["id"].is_null());
  // Draining: not ready, and a new session is refused before the upgrade (a proxy retries it).
  const auto draining = httpGet(daemon->port(), "/readyz");
  EXPECT_EQ(draining.result_int(), 503u);
  EXPECT_EQ(json::parse(draining.body())["draining"], true);
  client::Endpoint e;
  e.port = daemon->port();
  auto refused = Connection::connect(e);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("503"), std::string::npos) << refused.error().message;
  // The session still being served gets its frame, then leaves: the drain ends with none left.
  answerFrame(*a, req(pngScene(40, 30)));
  a->close();
  drain.join();
  EXPECT_EQ(left, 0u);
  EXPECT_TRUE(daemon->draining());
}

TEST_F(DaemonGLTest, ShutdownWithSessionsOpenClosesThemCleanly) {
  auto a = connectTo(*daemon);
  auto b = connectTo(*daemon);
  answerJson(*a, req(protocol::Open{"shell/demo-shell", {}, {}, {}}));
  ASSERT_TRUE(a->send(req(pngScene(200, 150))));
  const auto t0 = std::chrono::steady_clock::now();
  daemon->stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 10s);
  // Both clients see the connection end (after whatever was already on its way).
  for (auto* c : {a.get(), b.get()}) {
    Result<Message> m = c->read(10s);
    while (m) m = c->read(10s);
    EXPECT_NE(m.error().message.find("connection"), std::string::npos) << m.error().message;
  }
}

TEST_F(DaemonGLTest, VolumesOverTheGpuBudgetAreEvictedAndUploadedAgain) {
  daemon.reset();
  DaemonOptions o = testOptions(*data);
  o.render.gpuBudgetBytes = 1;  // every volume is over it: only the last one used stays
  auto d = Daemon::start(o);
  ASSERT_TRUE(d);
  daemon = std::move(*d);
  auto a = connectTo(*daemon);
  auto b = connectTo(*daemon);
  answerJson(*a, req(protocol::Open{"shell/demo-shell", {}, {}, {}}));
  answerJson(*b, req(protocol::Open{"small/demo-shell", {}, {}, {}}));
  std::vector<std::uint8_t> first;
  for (int round = 0; round < 2; ++round) {
    protocol::SceneUpdate u = pngScene(48, 36);
    u.view = std::array<double, 2>{10.0 + round, 5.0};  // a new camera: rendered, not reused
    Frame fa = answerFrame(*a, req(u));
    answerFrame(*b, req(u));
    if (round == 0) first = fa.payload;
  }
  EXPECT_EQ(daemon->metrics().gpuCacheMisses.load(), 4u);  // each volume uploaded twice
  EXPECT_EQ(daemon->metrics().gpuEvictions.load(), 3u);
  // The re-uploaded volume renders as before: the first view again gives the first frame.
  protocol::SceneUpdate u = pngScene(48, 36);
  u.view = std::array<double, 2>{10.0, 5.0};
  EXPECT_EQ(answerFrame(*a, req(u)).payload, first);
}

TEST_F(DaemonGLTest, ASessionOverTheLimitIsRefusedAndAnIdleOneIsClosed) {
  daemon.reset();
  DaemonOptions o = testOptions(*data);
  o.maxSessions = 1;
  o.sessionIdle = std::chrono::seconds(1);
  auto d = Daemon::start(o);
  ASSERT_TRUE(d);
  daemon = std::move(*d);
  auto a = connectTo(*daemon);
  ASSERT_TRUE(protocol::helloFromJson(answerJson(*a, req(protocol::Hello{}))));
  client::Endpoint e;
  e.port = daemon->port();
  auto b = Connection::connect(e);
  ASSERT_TRUE(b);  // the upgrade succeeds, then the daemon closes with "try again later"
  auto m = (*b)->read(10s);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("at most 1 sessions"), std::string::npos) << m.error().message;
  // `a` says nothing for over a second: closed.
  std::this_thread::sleep_for(2500ms);
  auto late = a->read(5s);
  EXPECT_FALSE(late);
  for (int i = 0; i < 200 && daemon->metrics().sessions.load() > 0; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(daemon->metrics().sessions.load(), 0);
  auto c = connectTo(*daemon);  // room again
  EXPECT_TRUE(protocol::helloFromJson(answerJson(*c, req(protocol::Hello{}))));
}

// Issue 18: a client sending hello more often than the idle time kept its slot forever. Hellos
// every 0.3 s with a 2 s idle time: the session is closed at the first hello after 2 s without
// work, with an error that says why.
TEST_F(DaemonGLTest, HellosAloneDoNotKeepASessionOpen) {
  daemon.reset();
  DaemonOptions o = testOptions(*data);
  o.sessionIdle = std::chrono::seconds(2);
  auto d = Daemon::start(o);
  ASSERT_TRUE(d);
  daemon = std::move(*d);
  auto a = connectTo(*daemon);
  bool closed = false;
  std::string said;
  for (int i = 0; i < 40 && !closed; ++i) {
    if (!a->send(req(protocol::Hello{}))) break;
    while (true) {  // the hello's answer, or the refusal and the close
      auto m = a->read(5s);
      if (!m) {
        closed = true;
        break;
      }
      const auto& j = std::get<nlohmann::json>(*m);
      if (j.value("type", "") == "error") said = j.value("message", "");
      if (j.value("type", "") == "hello" || !said.empty()) break;
    }
    std::this_thread::sleep_for(300ms);
  }
  EXPECT_TRUE(closed) << "12 s of hellos, each under the 2 s idle time, kept the session";
  EXPECT_NE(said.find("no work asked for over 2 s"), std::string::npos) << said;
}

class DaemonTokenGLTest : public ::testing::Test {};

TEST_F(DaemonTokenGLTest, ATokenIsRequiredWhenSetAndTheOriginIsChecked) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  TestData data;
  DaemonOptions o = testOptions(data);
  o.server.token = "0123456789abcdef";
  auto d = Daemon::start(o);
  ASSERT_TRUE(d) << d.error().message;
  client::Endpoint e;
  e.port = (*d)->port();
  auto none = Connection::connect(e);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("401"), std::string::npos) << none.error().message;
  e.token = "0123456789abcdeX";
  EXPECT_FALSE(Connection::connect(e));
  e.token = "0123456789abcdef";
  auto ok = Connection::connect(e);
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_TRUE(protocol::helloFromJson(answerJson(**ok, req(protocol::Hello{}))));
  // The browser form: ?token= in the URL.
  auto url = client::parseUrl("ws://127.0.0.1:" + std::to_string((*d)->port()) + "/ws?token=0123456789abcdef");
  ASSERT_TRUE(url);
  EXPECT_TRUE(Connection::connect(*url));
  // Another web site's page in the user's browser is refused, the daemon's own origin is not.
  e.origin = "http://evil.example";
  auto evil = Connection::connect(e);
  ASSERT_FALSE(evil);
  EXPECT_NE(evil.error().message.find("403"), std::string::npos) << evil.error().message;
  e.origin = "http://127.0.0.1:" + std::to_string((*d)->port());
  EXPECT_TRUE(Connection::connect(e));
  // Probes carry no token: /healthz and /readyz answer without one, other routes do not.
  EXPECT_EQ(httpGet((*d)->port(), "/healthz").result_int(), 200u);
  EXPECT_EQ(httpGet((*d)->port(), "/readyz").result_int(), 200u);
  EXPECT_EQ(httpGet((*d)->port(), "/metrics").result_int(), 401u);
}

// DNS rebinding (issue 18): a token-less loopback daemon, reached from a page of evil.example
// whose name resolves to 127.0.0.1, sees Host and Origin evil.example. Refused: the Host is not
// a name a local user types, so the Origin cannot pass as the daemon's own.
TEST_F(DaemonGLTest, ARebindingPageCannotOpenTheWebSocket) {
  namespace beast = boost::beast;
  namespace websocket = beast::websocket;
  boost::asio::io_context ioc;
  auto handshake = [&](const std::string& host, const std::string& origin) {
    websocket::stream<beast::tcp_stream> ws(ioc);
    ws.next_layer().connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), daemon->port()));
    ws.set_option(websocket::stream_base::decorator(
        [origin](websocket::request_type& r) { r.set(beast::http::field::origin, origin); }));
    websocket::response_type res;
    beast::error_code ec;
    ws.handshake(res, host, "/ws", ec);
    return res.result_int();
  };
  const std::string port = std::to_string(daemon->port());
  EXPECT_EQ(handshake("evil.example:" + port, "http://evil.example:" + port), 403u);
  EXPECT_EQ(handshake("127.0.0.1:" + port, "http://127.0.0.1:" + port), 101u);
  EXPECT_EQ(handshake("localhost:" + port, "http://localhost:" + port), 101u);
}

}  // namespace
}  // namespace warpvis::daemon

namespace warpvis::daemon {
namespace {

// A dataset of two abutting zones (a shell sector cut in two) and a closed O-grid (one zone the
// daemon splits at its seam), two steps each.
struct ZoneData {
  test::TempDir dir;
  std::filesystem::path root() const { return dir.path() / "data"; }
  ZoneData() {
    auto shell = grid::makeShellSector({grid::Dims{24, 20, 12}});
    EXPECT_TRUE(shell);
    std::vector<grid::Zone> blocks;
    for (const grid::NodeRange& r : grid::cutRange(grid::NodeRange::whole(shell->dims()), {2, 1, 1})) {
      auto piece = grid::subZone(*shell, r, "block" + std::to_string(blocks.size()));
      EXPECT_TRUE(piece);
      blocks.push_back(std::move(*piece));
    }
    write(root() / "blocks" / "blocks.json", "blocks", blocks);
    grid::TaperedCylinderParams c;
    c.dims = {32, 16, 8};
    auto ring = grid::makeTaperedCylinder(c);
    EXPECT_TRUE(ring);
    write(root() / "ring" / "ring.json", "ring", {*ring});
  }
  static void write(const std::filesystem::path& descriptor, const std::string& name,
                    const std::vector<grid::Zone>& zones) {
    std::vector<std::vector<std::vector<float>>> steps(2);  // [step][zone]
    for (int s = 0; s < 2; ++s)
      for (const grid::Zone& z : zones) steps[std::size_t(s)].push_back(grid::OrbitingBlobs::demo().sample(z, 0.5 * s));
    std::filesystem::create_directories(descriptor.parent_path());
    auto ok = grid::writeRawDataset(descriptor, name, zones, {"density"}, {0.0, 0.5}, {steps});
    EXPECT_TRUE(ok) << (ok ? "" : ok.error().message);
  }
};

// A daemon serving the data root `Data` writes (its root() in its dir), warp cache beside it.
template <class Data>
class DaemonOnGLTest : public ::testing::Test {
 protected:
  void SetUp() override {
    WARPVIS_REQUIRE_GL_CONTEXT();
    data = std::make_unique<Data>();
    DaemonOptions o;
    o.server.port = 0;
    o.dataRoot = data->root();
    o.store.warpCacheDir = data->dir.path() / "cache";
    o.store.defaultWarpVoxels = kWarpVoxels;
    o.render.encoderThreads = 2;
    auto d = Daemon::start(o);
    ASSERT_TRUE(d) << d.error().message;
    daemon = std::move(*d);
  }
  std::unique_ptr<Data> data;
  std::unique_ptr<Daemon> daemon;
};

using MultiZoneDaemonGLTest = DaemonOnGLTest<ZoneData>;

TEST_F(MultiZoneDaemonGLTest, EveryZoneIsInTheFrameAndTheSceneChoosesTheVisibleOnes) {
  auto c = connectTo(*daemon);
  ASSERT_TRUE(c);
  const json openedJson = answerJson(*c, req(protocol::Open{"blocks/blocks", {}, {}, {}}));
  auto opened = protocol::openedFromJson(openedJson);
  ASSERT_TRUE(opened) << openedJson.dump();
  ASSERT_EQ(opened->zones.size(), 2u);
  EXPECT_EQ(opened->warps.size(), 2u);
  EXPECT_EQ(openedJson["scene"]["zones"], json::array({0, 1}));
  const std::filesystem::path descriptor = data->root() / "blocks" / "blocks.json";
  const ViewContext context = contextOf(descriptor);

  Frame both = answerFrame(*c, req(pngScene(96, 72)));
  auto bothImage = both.decode();
  ASSERT_TRUE(bothImage);
  ViewState view = viewFrom(openedJson["scene"], context);
  view.scene.width = 96;
  view.scene.height = 72;
  auto same = image::compareImages(*bothImage, directRender(descriptor, view));
  ASSERT_TRUE(same);
  EXPECT_LE(same->rmse, 0.5) << "the daemon's two-zone frame differs from a direct render of both zones";

  protocol::SceneUpdate one;
  one.zones = std::vector<std::int64_t>{1};
  Frame second = answerFrame(*c, req(one));
  auto secondImage = second.decode();
  ASSERT_TRUE(secondImage);
  view.scene.zones = {1};
  auto alone = image::compareImages(*secondImage, directRender(descriptor, view));
  ASSERT_TRUE(alone);
  EXPECT_LE(alone->rmse, 1.0) << "zone 1 alone differs from a direct render of zone 1";
  auto differs = image::compareImages(*secondImage, *bothImage);
  ASSERT_TRUE(differs);
  EXPECT_GT(differs->rmse, 2.0) << "hiding zone 0 changed nothing";

  // The histogram covers the visible zones.
  protocol::HistogramRequest h;
  h.bins = 8;
  auto hist = protocol::histogramFromJson(answerJson(*c, req(h)));
  ASSERT_TRUE(hist);
  std::int64_t total = hist->nonFinite;
  for (auto n : hist->counts) total += n;
  EXPECT_EQ(total, opened->zones[1].dims[0] * opened->zones[1].dims[1] * opened->zones[1].dims[2]);

  // A zone the dataset does not have: an error naming it, and the session goes on.
  protocol::SceneUpdate bad;
  bad.zones = std::vector<std::int64_t>{5};
  const json error = answerJson(*c, req(bad));
  EXPECT_EQ(error.value("type", ""), "error");
  EXPECT_NE(error.value("message", "").find("scene.zones: 5 is outside 0..1"), std::string::npos) << error.dump();
  protocol::SceneUpdate all;
  all.zones = std::vector<std::int64_t>{};
  Frame again = answerFrame(*c, req(all));
  auto againImage = again.decode();
  ASSERT_TRUE(againImage);
  auto back = image::compareImages(*againImage, *bothImage);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->rmse, 0.0);
}

TEST_F(MultiZoneDaemonGLTest, AClosedOGridIsSplitAtItsSeamAndSaysSo) {
  auto c = connectTo(*daemon);
  ASSERT_TRUE(c);
  const json openedJson = answerJson(*c, req(protocol::Open{"ring/ring", {}, {}, {}}));
  auto opened = protocol::openedFromJson(openedJson);
  ASSERT_TRUE(opened) << openedJson.dump();
  EXPECT_EQ(opened->zones.size(), 1u);
  EXPECT_EQ(opened->warps.size(), 2u);
  bool noted = false;
  for (const std::string& n : opened->notes) noted = noted || n.find("closes on itself") != std::string::npos;
  EXPECT_TRUE(noted) << openedJson.dump();
  protocol::SceneUpdate u = pngScene(96, 72);
  u.step = 1;
  Frame f = answerFrame(*c, req(u));
  auto image = f.decode();
  ASSERT_TRUE(image);
  ViewState view = viewFrom(openedJson["scene"], contextOf(data->root() / "ring" / "ring.json"));
  view.scene.width = 96;
  view.scene.height = 72;
  view.scene.step = 1;
  auto same = image::compareImages(*image, directRender(data->root() / "ring" / "ring.json", view));
  ASSERT_TRUE(same);
  EXPECT_LE(same->rmse, 0.5);
}

}  // namespace
}  // namespace warpvis::daemon

namespace warpvis::daemon {
namespace {

// A moving grid written as a solver writes one: a .p3d whose steps name their own grid files,
// a new grid every two steps (6 steps, 3 generations), the shell turning and breathing.
struct MovingData {
  test::TempDir dir;
  std::filesystem::path root() const { return dir.path() / "data"; }
  std::filesystem::path descriptor;
  MovingData() {
    stream::MovingShellParams p;
    p.shell.dims = {24, 20, 16};
    p.steps = 6;
    p.timeStep = 0.25;
    p.angularVelocity = 0.6;  // 0.3 rad per generation: far more than a pixel at the rim
    auto written = stream::writeMovingShellPlot3d(root() / "moving", "shell", p, 2);
    EXPECT_TRUE(written) << (written ? "" : written.error().message);
    descriptor = written ? *written : std::filesystem::path{};
  }
};

// Renders `step` here on the grid of its own generation, cut into generation 0's pieces with
// each piece's generation-0 warp resolution (the daemon keeps the layout and resolutions of
// the first grid for every generation): what the daemon's frame must be.
image::Image directRenderOnOwnGrid(const std::filesystem::path& descriptor, const ViewState& view) {
  auto ds = dataset::openDataset(descriptor);
  EXPECT_TRUE(ds);
  pipeline::ZoneSetOptions o;
  o.warpVoxels = kWarpVoxels;
  auto set = pipeline::prepareZoneSet((*ds)->zones(), o);
  EXPECT_TRUE(set);
  auto grid = (*ds)->readGrid((*ds)->gridGeneration(view.scene.step));
  EXPECT_TRUE(grid) << (grid ? "" : grid.error().message);
  for (pipeline::ZonePiece& piece : set->pieces) {
    const grid::Zone& whole = (*grid)[piece.datasetZone];
    auto zone = piece.whole ? Result<grid::Zone>(whole) : grid::subZone(whole, piece.range, piece.zone->name());
    EXPECT_TRUE(zone);
    warp::BuildParams params;
    params.resolution = piece.warp->res;
    auto built = warp::buildWarp(*zone, params);
    EXPECT_TRUE(built) << (built ? "" : built.error().message);
    piece.zone = std::make_shared<const grid::Zone>(std::move(*zone));
    piece.warp = std::make_shared<const warp::Warp>(std::move(*built));
  }
  auto values = pipeline::readPieceScalars(**ds, view.field, view.scene.step, *set);
  EXPECT_TRUE(values);
  auto renderer = render::VolumeRenderer::create();
  EXPECT_TRUE(renderer);
  EXPECT_TRUE(pipeline::loadZoneSet(**renderer, *set, *values, 1));
  auto frame = (*renderer)->render(view.scene);
  EXPECT_TRUE(frame) << (frame ? "" : frame.error().message);
  return frame ? frame->image : image::Image{};
}

// A moving grid as a CGNS solver writes one, two zones of a new position every two steps (6
// steps, 3 generations): the turning, breathing shell stored per generation
// (GridCoordinatesPointers) and a block in the shell's gap turning with it as a rigid body
// (RigidGridMotionPointers: the same nodes, OriginLocation and RigidRotationAngle).
struct MovingCgnsData {
  test::TempDir dir;
  std::filesystem::path root() const { return dir.path() / "data"; }
  std::filesystem::path descriptor;
  MovingCgnsData() {
    stream::MovingShellParams p;
    p.shell.dims = {24, 20, 16};
    p.steps = 6;
    p.timeStep = 0.25;
    p.angularVelocity = 0.6;  // 0.3 rad per generation, the block's turn too
    const stream::MovingShellSource shell(p);
    test::CgnsSeries series;
    test::CgnsZoneSeries shellZone{*shell.readGrid(0, 0), {}, {}, {}};
    std::vector<glm::dvec3> blockNodes;
    const grid::Dims blockDims{8, 8, 6};
    for (std::int64_t k = 0; k < blockDims.nk; ++k)
      for (std::int64_t j = 0; j < blockDims.nj; ++j)
        for (std::int64_t i = 0; i < blockDims.ni; ++i)
          blockNodes.push_back(
              {1.0 + 2.0 * double(i) / 7.0, -3.0 + 2.0 * double(j) / 7.0, -1.0 + 2.0 * double(k) / 5.0});
    test::CgnsZoneSeries block{*grid::Zone::create("block", blockDims, blockNodes), {}, {}, {}};
    for (std::size_t g = 1; g < 3; ++g) {
      shellZone.grids.emplace_back("Grid#" + std::to_string(g), shell.readGrid(2 * g, 0)->coords());
      block.rigidMotions.emplace_back("Turn#" + std::to_string(g),
                                      grid::cgns::RigidMotion{{}, {}, {0.0, 0.0, 0.3 * double(g)}});
    }
    for (std::size_t s = 0; s < p.steps; ++s) {
      series.times.push_back(shell.stepTime(s));
      const std::size_t g = s / 2;
      test::CgnsZoneAt shellAt, blockAt;
      auto values = shell.read(s, 0);
      shellAt.density.assign(values->begin(), values->end());
      for (const glm::dvec3& n : blockNodes)
        blockAt.density.push_back(0.5 + 0.4 * std::sin(3.0 * n.x + n.z) + 0.02 * double(s));
      if (g > 0) {
        shellAt.grid = "Grid#" + std::to_string(g);
        blockAt.rigid = "Turn#" + std::to_string(g);
      }
      shellZone.steps.push_back(shellAt);
      block.steps.push_back(blockAt);
    }
    series.zones = {shellZone, block};
    std::filesystem::create_directories(root() / "cgns");
    descriptor = root() / "cgns" / "moving.cgns";
    auto written = test::writeCgnsSeries(descriptor, series);
    EXPECT_TRUE(written) << (written ? "" : written.error().message);
  }
};

// Plays a moving grid of 6 steps on 3 generations (a new one at steps 2 and 4) and checks
// one warp build per generation and every frame on its own grid.
void playsOnEachStepsOwnGrid(Daemon& daemon, const std::filesystem::path& descriptor, const std::string& name) {
  auto c = connectTo(daemon);
  ASSERT_TRUE(c);
  const json openedJson = answerJson(*c, req(protocol::Open{name, {}, {}, {}}));
  auto opened = protocol::openedFromJson(openedJson);
  ASSERT_TRUE(opened) << openedJson.dump();
  ASSERT_EQ(opened->times.size(), 6u);
  bool noted = false;
  for (const std::string& n : opened->notes) noted = noted || n.find("a moving grid of 3 generations") == 0;
  EXPECT_TRUE(noted) << openedJson.dump();
  const Frame first = answerFrame(*c, req(pngScene(80, 60)));
  EXPECT_EQ(first.header.gridMs, 0.0f);  // the grid the open uploaded

  protocol::Play p;
  p.fps = 50;
  p.loop = false;
  auto id = c->send(req(p));
  ASSERT_TRUE(id);
  std::map<std::uint32_t, Frame> frames;
  bool stopped = false;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  while (!stopped && std::chrono::steady_clock::now() < deadline) {
    auto m = c->read(60s);
    ASSERT_TRUE(m) << m.error().message;
    if (auto* f = std::get_if<Frame>(&*m)) {
      frames[f->header.step] = std::move(*f);
    } else {
      const json& j = std::get<json>(*m);
      ASSERT_EQ(j["type"], "play_state") << j.dump();
      stopped = !j["playing"].get<bool>();
    }
  }
  ASSERT_TRUE(stopped);
  ASSERT_EQ(frames.size(), 6u);
  // Generations 1 and 2 were built once each (generation 0 by the open) and uploaded once each,
  // at their first step; the frames of the steps after show no grid change.
  EXPECT_EQ(daemon.metrics().gridBuilds.load(), 2u);
  EXPECT_EQ(daemon.metrics().gridUploads.load(), 2u);
  for (std::uint32_t s : {1u, 3u, 5u}) EXPECT_EQ(frames[s].header.gridMs, 0.0f) << "step " << s;
  for (std::uint32_t s : {2u, 4u}) EXPECT_GT(frames[s].header.gridMs, 0.0f) << "step " << s;

  const ViewContext ctx = contextOf(descriptor);
  for (std::uint32_t s : {0u, 3u, 5u}) {
    ViewState view = viewFrom(opened->scene, ctx);
    view.scene.width = 80;
    view.scene.height = 60;
    view.scene.step = s;
    auto got = frames[s].decode();
    ASSERT_TRUE(got) << got.error().message;
    auto own = image::compareImages(*got, directRenderOnOwnGrid(descriptor, view));
    ASSERT_TRUE(own);
    EXPECT_EQ(own->maxError, 0) << "step " << s << " RMSE " << own->rmse;
    if (s > 0) {
      // The same values on generation 0's grid are another picture: the test can tell.
      auto firstGrid = image::compareImages(*got, directRender(descriptor, view));
      ASSERT_TRUE(firstGrid);
      EXPECT_GT(firstGrid->rmse, 2.0) << "step " << s;
    }
  }

  // Scrubbing back to a generation evicted or kept: the frame is still that step's own grid.
  protocol::SceneUpdate back = pngScene(80, 60);
  back.step = 2;
  Frame again = answerFrame(*c, req(back));
  EXPECT_GT(again.header.gridMs, 0.0f);               // generation 1 again, after generation 2
  EXPECT_EQ(daemon.metrics().gridBuilds.load(), 2u);  // kept: no new build
}

using MovingGridDaemonGLTest = DaemonOnGLTest<MovingData>;

TEST_F(MovingGridDaemonGLTest, PlaybackBuildsOneWarpPerGenerationAndEachFrameIsOnItsOwnGrid) {
  playsOnEachStepsOwnGrid(*daemon, data->descriptor, "moving/shell");
}

using MovingCgnsDaemonGLTest = DaemonOnGLTest<MovingCgnsData>;

TEST_F(MovingCgnsDaemonGLTest, DeformingAndRigidZonesPlayOnTheirOwnGridsWithOneBuildPerGeneration) {
  playsOnEachStepsOwnGrid(*daemon, data->descriptor, "cgns/moving");
}

}  // namespace
}  // namespace warpvis::daemon
