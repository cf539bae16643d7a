// warpvis-client end to end over loopback: the CLI (a separate process) against a Daemon in this
// process. PNG frames written by the CLI must hold exactly the pixels of direct renders of the
// same scenes on the test's own context; a rerun skips what is there; bad jobs fail clearly.

#include <warpvis/client/Client.h>
#include <warpvis/daemon/Daemon.h>
#include <warpvis/encode/Video.h>
#include <warpvis/grid/DemoDataset.h>
#include <warpvis/image/Compare.h>
#include <warpvis/image/Png.h>
#include <warpvis/render/ScalarBar.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/warp/Warp.h>

#include "GlTestContext.h"
#include "TempDir.h"

#include <gtest/gtest.h>

#include <fstream>
#include <optional>
#include <sys/wait.h>

namespace warpvis {
namespace {

using nlohmann::json;
constexpr std::int64_t kWarpVoxels = 20 * 20 * 20;

struct CliRun {
  int code = -1;
  std::string out, err;
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CliRun runCli(const std::filesystem::path& dir, const std::string& args) {
  const auto out = dir / "cli.out", err = dir / "cli.err";
  const std::string cmd = std::string(WARPVIS_CLIENT_BIN) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

class ClientCliGLTest : public ::testing::Test {
 protected:
  void SetUp() override {
    WARPVIS_REQUIRE_GL_CONTEXT();
    grid::DemoParams a;
    a.dims = {20, 18, 14};
    a.steps = 4;
    ASSERT_TRUE(grid::ensureDemoDataset(dir.path() / "data" / "shell", a));
    daemon::DaemonOptions o;
    o.server.port = 0;
    o.dataRoot = dir.path() / "data";
    o.store.defaultWarpVoxels = kWarpVoxels;  // no warp cache: the daemon builds as the test does
    auto d = daemon::Daemon::start(o);
    ASSERT_TRUE(d) << d.error().message;
    daemon = std::move(*d);
    url = "ws://127.0.0.1:" + std::to_string(daemon->port());
  }
  std::filesystem::path descriptor() const { return dir.path() / "data" / "shell" / "demo-shell.json"; }

  test::TempDir dir;
  std::unique_ptr<daemon::Daemon> daemon;
  std::string url;
};

// The scene the CLI asked for, built as the daemon builds it: the opened scene with the delta.
daemon::ViewState viewOf(const protocol::Opened& opened, const daemon::ViewContext& ctx,
                         const protocol::SceneUpdate& delta) {
  json j = opened.scene;
  j["type"] = "scene";
  auto parsed = protocol::parseRequest(j.dump(), 1 << 20);
  auto base =
      daemon::applyUpdate(std::get<protocol::SceneUpdate>(std::get<protocol::Request>(parsed).body),
                          daemon::defaultView(ctx, 0, render::summariseValues(std::vector<float>{0.0f, 1.0f})), ctx);
  EXPECT_TRUE(base);
  auto v = daemon::applyUpdate(delta, *base, ctx);
  EXPECT_TRUE(v) << (v ? "" : v.error().message);
  return *v;
}

// What the daemon opened for the CLI (the scene it started from) and the dataset read here, with
// the view context built from it as the daemon builds its own.
struct OpenedDemo {
  protocol::Opened opened;
  std::unique_ptr<dataset::Dataset> data;
  daemon::ViewContext ctx;
};
std::optional<OpenedDemo> openDemo(const std::string& url, const std::filesystem::path& descriptor) {
  auto c = client::Client::connect(url);
  EXPECT_TRUE(c);
  if (!c) return std::nullopt;
  auto opened = (*c)->open({"shell/demo-shell", std::nullopt, std::nullopt, std::nullopt});
  EXPECT_TRUE(opened) << (opened ? "" : opened.error().message);
  auto ds = dataset::openDataset(descriptor);
  EXPECT_TRUE(ds);
  if (!opened || !ds) return std::nullopt;
  OpenedDemo out{std::move(*opened), std::move(*ds), {}};
  out.ctx.zoneBoxes.push_back(out.data->zones()[0].bounds());
  for (const auto& f : out.data->fields()) out.ctx.fields.push_back(f.name);
  out.ctx.steps = out.data->steps().size();
  return out;
}

image::Image directRender(const dataset::Dataset& ds, const daemon::ViewState& view) {
  auto zone = std::make_shared<const grid::Zone>(ds.zones()[0]);
  warp::BuildParams p;
  p.resolution = warp::resolutionForBudget(zone->bounds(), kWarpVoxels);
  auto w = warp::buildWarp(*zone, p);
  EXPECT_TRUE(w);
  auto r = render::VolumeRenderer::create();
  EXPECT_TRUE(r);
  EXPECT_TRUE((*r)->setVolume(zone, std::make_shared<const warp::Warp>(std::move(*w))));
  auto values = ds.readScalars(view.field, view.scene.step, 0);
  EXPECT_TRUE(values);
  EXPECT_TRUE((*r)->setScalars(*values, 1));
  auto frame = (*r)->render(view.scene);
  EXPECT_TRUE(frame) << (frame ? "" : frame.error().message);
  return frame ? frame->image : image::Image{};
}

// Issue 19: the dataset a session is for travels in the upgrade URL (a fleet's proxy hashes
// it), URL-encoded, and a URL carrying it reads back to the same endpoint.
TEST(ClientUrlTest, TheDatasetTravelsInTheUpgradeUrlEncoded) {
  client::Endpoint e;
  EXPECT_EQ(client::upgradeTarget(e), "/ws");
  e.dataset = "live/annulus";
  EXPECT_EQ(client::upgradeTarget(e), "/ws?dataset=live/annulus");
  e.dataset = "runs/a b&c=d%";
  EXPECT_EQ(client::upgradeTarget(e), "/ws?dataset=runs/a%20b%26c%3Dd%25");
  auto back = client::parseUrl("ws://10.0.0.7:8080/ws?dataset=runs/a%20b%26c%3Dd%25&token=abc");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->dataset, "runs/a b&c=d%");
  EXPECT_EQ(back->token, "abc");
  EXPECT_EQ(back->host, "10.0.0.7");
  auto other = client::parseUrl("ws://[::1]:9000?token=t&dataset=x");
  ASSERT_TRUE(other);
  EXPECT_EQ(other->dataset, "x");
  EXPECT_EQ(other->token, "t");
  EXPECT_EQ(other->host, "::1");
}

TEST_F(ClientCliGLTest, FramesMatchDirectRendersAndARerunResumes) {
  const auto out = dir.path() / "out";
  const std::string args = "frames --url " + url +
                           " --dataset shell/demo-shell --steps 1:3 --orbit 90 --size 64x48 --format png -o " +
                           (out / "f%03d.png").string();
  CliRun r = runCli(dir.path(), args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("3 frames written, 0 already there"), std::string::npos) << r.err;

  // The opened scene (as the CLI got it) to rebuild each frame's scene.
  auto demo = openDemo(url, descriptor());
  ASSERT_TRUE(demo);
  for (int i = 0; i < 3; ++i) {
    const auto file = out / ("f00" + std::to_string(i) + ".png");
    const std::string bytes = slurp(file);
    ASSERT_FALSE(bytes.empty()) << file;
    auto got = image::decodePng(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), file.string());
    ASSERT_TRUE(got) << got.error().message;
    protocol::SceneUpdate u;
    u.step = 1 + i;
    u.view = std::array<double, 2>{30.0 + 90.0 * i / 3.0, 20.0};
    u.size = std::array<std::int64_t, 2>{64, 48};
    const image::Image expected = directRender(*demo->data, viewOf(demo->opened, demo->ctx, u));
    auto cmp = image::compareImages(*got, expected);
    ASSERT_TRUE(cmp);
    EXPECT_EQ(cmp->maxError, 0) << "frame " << i << " RMSE " << cmp->rmse;
    std::int64_t lit = 0;
    for (std::size_t p = 0; p < got->rgba.size(); p += 4) lit += got->rgba[p] + got->rgba[p + 1] + got->rgba[p + 2] > 0;
    EXPECT_GT(lit, 100) << "frame " << i << " should show the shell";
  }
  // Frames that differ by orbit and step are different pictures.
  EXPECT_NE(slurp(out / "f000.png"), slurp(out / "f002.png"));

  // Resume: a missing frame is rendered again, the others are left alone.
  const auto kept = std::filesystem::last_write_time(out / "f000.png");
  std::filesystem::remove(out / "f001.png");
  r = runCli(dir.path(), args + " --no-progress");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("1 frames written, 2 already there"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out / "f001.png"));
  EXPECT_EQ(std::filesystem::last_write_time(out / "f000.png"), kept);
}

// The view `frames --steps 1 --size WxH` renders (its default orbit: azimuth 30, elevation 20).
daemon::ViewState stepOneView(const OpenedDemo& demo, std::int64_t width, std::int64_t height) {
  protocol::SceneUpdate u;
  u.step = 1;
  u.view = std::array<double, 2>{30.0, 20.0};
  u.size = std::array<std::int64_t, 2>{width, height};
  return viewOf(demo.opened, demo.ctx, u);
}

Result<image::Image> readPng(const std::filesystem::path& file) {
  const std::string bytes = slurp(file);
  return image::decodePng(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), file.filename().string());
}

TEST_F(ClientCliGLTest, AScalarBarIsBurnedIntoTheFramesAsTheRendererDrawsIt) {
  const auto out = dir.path() / "bar";
  CliRun r =
      runCli(dir.path(), "frames --url " + url +
                             " --dataset shell/demo-shell --steps 1 --size 320x240 --format png --scalar-bar -o " +
                             (out / "f%03d.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  auto demo = openDemo(url, descriptor());
  ASSERT_TRUE(demo);
  const daemon::ViewState view = stepOneView(*demo, 320, 240);
  image::Image expected = directRender(*demo->data, view);
  const image::Image bare = expected;
  auto bar = render::drawScalarBar(expected, view.scene.transfer, demo->ctx.fields[view.field]);
  ASSERT_TRUE(bar) << bar.error().message;
  auto got = readPng(out / "f000.png");
  ASSERT_TRUE(got) << got.error().message;
  EXPECT_EQ(image::compareImages(*got, expected)->maxError, 0);
  EXPECT_GT(image::compareImages(*got, bare)->maxError, 100) << "the bar must show";
}

TEST_F(ClientCliGLTest, ScalarPrecisionPicksTheStepsStorage) {
  const auto out = dir.path() / "q8";
  CliRun r = runCli(dir.path(), "frames --url " + url +
                                    " --dataset shell/demo-shell --steps 1 --size 160x120 --format png "
                                    "--scalar-precision unorm8 --no-progress -o " +
                                    (out / "f%03d.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  auto demo = openDemo(url, descriptor());
  ASSERT_TRUE(demo);
  daemon::ViewState view = stepOneView(*demo, 160, 120);
  view.scene.scalarPrecision = ScalarFormat::Unorm8;
  auto got = readPng(out / "f000.png");
  ASSERT_TRUE(got) << got.error().message;
  EXPECT_EQ(image::compareImages(*got, directRender(*demo->data, view))->maxError, 0);
  view.scene.scalarPrecision = ScalarFormat::Float32;
  EXPECT_GT(image::compareImages(*got, directRender(*demo->data, view))->maxError, 0)
      << "8-bit steps are not the float32 picture";

  r = runCli(dir.path(), "frames --url " + url + " --dataset shell/demo-shell --scalar-precision unorm4 -o x.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unorm4"), std::string::npos) << r.err;
}

// Issue 20: an orbit of rendered frames as video, decoded by libavcodec's own decoders, against
// the direct (lossless) render of each frame's scene. At the default crf 26 these frames measured
// 40.2–41.2 dB (h264) and 42.0–43.7 dB (vp9); 34 dB leaves 6 dB for other encoder builds, and a
// broken stream (a wrong reference, colour matrix or crop) measures under 20.
TEST_F(ClientCliGLTest, VideoFramesDecodeToTheRenderedPictures) {
  auto demo = openDemo(url, descriptor());
  ASSERT_TRUE(demo);
  for (const char* codec : {"h264", "vp9"}) {
    auto c = client::Client::connect(url);
    ASSERT_TRUE(c);
    ASSERT_TRUE((*c)->open({"shell/demo-shell", std::nullopt, std::nullopt, std::nullopt}));
    auto decoder = encode::VideoDecoder::open(*parseImageEncoding(codec));
    ASSERT_TRUE(decoder);
    for (int i = 0; i < 6; ++i) {
      protocol::SceneUpdate u;
      u.step = 1;
      u.view = std::array<double, 2>{30.0 + 4.0 * i, 20.0};
      u.size = std::array<std::int64_t, 2>{161, 120};  // odd: H.264 pads, the client crops
      u.quality =
          protocol::Quality{codec, std::nullopt, std::nullopt, std::nullopt, std::nullopt, "none", std::nullopt};
      auto frame = (*c)->scene(u);
      ASSERT_TRUE(frame) << frame.error().message;
      EXPECT_EQ(toString(frame->header.encoding), std::string(codec));
      EXPECT_EQ(frame->header.keyframe, i == 0) << codec << " frame " << i;
      EXPECT_FALSE(frame->decode()) << "a packet alone is not a picture";
      auto got = (*decoder)->decode(frame->payload, frame->header.width, frame->header.height);
      ASSERT_TRUE(got) << got.error().message;
      u.quality.reset();
      const image::Image expected = directRender(*demo->data, viewOf(demo->opened, demo->ctx, u));
      auto cmp = image::compareImages(*got, expected);
      ASSERT_TRUE(cmp) << cmp.error().message;
      EXPECT_GE(cmp->psnr, 34.0) << codec << " frame " << i;
    }
  }
}

// A burst of camera updates to a video session, read only after all are sent: the daemon may
// render fewer frames than asked (latest wins), but every frame it sends is the next packet of
// one stream — each decodes, in order, from a decoder that started with the first — and the last
// request is answered.
TEST_F(ClientCliGLTest, ABurstToAVideoSessionDecodesFrameByFrame) {
  auto c = client::Client::connect(url);
  ASSERT_TRUE(c);
  ASSERT_TRUE((*c)->open({"shell/demo-shell", std::nullopt, std::nullopt, std::nullopt}));
  client::Connection& conn = (*c)->connection();
  constexpr int kRequests = 40;
  std::int64_t last = 0;
  for (int i = 0; i < kRequests; ++i) {
    protocol::SceneUpdate u;
    u.view = std::array<double, 2>{30.0 + 2.0 * i, 20.0};
    u.size = std::array<std::int64_t, 2>{160, 120};
    u.quality = protocol::Quality{"h264", std::nullopt, std::nullopt, std::nullopt, std::nullopt, "none", std::nullopt};
    auto id = conn.send({std::nullopt, u});
    ASSERT_TRUE(id) << id.error().message;
    last = *id;
  }
  auto decoder = encode::VideoDecoder::open(ImageEncoding::H264);
  ASSERT_TRUE(decoder);
  int frames = 0;
  for (bool done = false; !done;) {
    auto m = conn.read(std::chrono::seconds(60));
    ASSERT_TRUE(m) << m.error().message;
    const auto* f = std::get_if<client::Frame>(&*m);
    if (!f) continue;
    ASSERT_EQ(f->header.encoding, ImageEncoding::H264);
    EXPECT_EQ(f->header.keyframe, frames == 0) << "frame " << frames;
    auto picture = (*decoder)->decode(f->payload, f->header.width, f->header.height);
    ASSERT_TRUE(picture) << "frame " << frames << ": " << picture.error().message;
    ++frames;
    done = f->header.requestId == last;
  }
}

// `frames --format mp4|webm` writes one file of the daemon's packets; libavformat reads back
// every frame, the codec and the size; a rerun finds the file whole and skips it.
TEST_F(ClientCliGLTest, FramesAsAVideoFileHoldEveryFrame) {
  for (const char* format : {"webm", "mp4"}) {
    const auto file = dir.path() / "video" / (std::string("orbit.") + format);
    const std::string args = "frames --url " + url + " --dataset shell/demo-shell --steps 0:3 --frames 10 --orbit 60" +
                             " --size 96x64 --fps 12 --no-progress --format " + format + " -o " + file.string();
    CliRun r = runCli(dir.path(), args);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("10 frames written, 0 already there"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(file.string() + ".part"));
    auto info = encode::probeVideoFile(file.string());
    ASSERT_TRUE(info) << info.error().message;
    EXPECT_EQ(info->codec, std::string(format) == "mp4" ? "h264" : "vp9");
    EXPECT_EQ(info->width, 96);
    EXPECT_EQ(info->height, 64);
    EXPECT_EQ(info->frames, 10);
    EXPECT_EQ(info->keyframes, 1);
    EXPECT_NEAR(info->seconds, 10 / 12.0, 1.5 / 12.0);
    r = runCli(dir.path(), args);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("0 frames written, 10 already there"), std::string::npos) << r.err;
  }
  // One file, so no frame number in its name; and no JPEG settings for a video.
  CliRun bad = runCli(dir.path(), "frames --url " + url + " --dataset shell/demo-shell --format webm -o " +
                                      (dir.path() / "v%03d.webm").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("is one webm file: no %d"), std::string::npos) << bad.err;
  bad = runCli(dir.path(), "frames --url " + url + " --dataset shell/demo-shell --format png --crf 20 -o " +
                               (dir.path() / "p%03d.png").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("crf and bitrate_kbps are for mp4 and webm, not png"), std::string::npos) << bad.err;
}

TEST_F(ClientCliGLTest, ABatchRunsItsJobsAndABadSceneFailsWithAClearMessage) {
  const auto good = dir.path() / "good.json";
  std::ofstream(good) << json{{"url", url},
                              {"jobs",
                               {{{"dataset", "shell/demo-shell"},
                                 {"steps", "0:1"},
                                 {"size", "40x30"},
                                 {"scene", {{"transfer", {{"preset", "viridis"}, {"range", {0.0, 1.0}}}}}},
                                 {"output", (dir.path() / "batch" / "%02d.png").string()}}}}}
                             .dump();
  CliRun r = runCli(dir.path(), "batch " + good.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "batch" / "00.png"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "batch" / "01.png"));

  // A value the daemon refuses: exit 1, the job, frame and the daemon's reason.
  const auto bad = dir.path() / "bad.json";
  std::ofstream(bad) << json{{"url", url},
                             {"jobs",
                              {{{"dataset", "shell/demo-shell"},
                                {"steps", "0"},
                                {"scene", {{"mode", "hologram"}}},
                                {"output", (dir.path() / "bad" / "x.png").string()}}}}}
                            .dump();
  r = runCli(dir.path(), "batch " + bad.string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("job 1, frame 0 (step 0)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hologram"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad" / "x.png"));

  // A key the protocol does not know: refused before connecting, exit 2, naming the key.
  const auto typo = dir.path() / "typo.json";
  std::ofstream(typo)
      << json{{"url", "ws://127.0.0.1:1"},
              {"jobs",
               {{{"dataset", "shell/demo-shell"}, {"scene", {{"backgroud", {0, 0, 0}}}}, {"output", "t%d.png"}}}}}
             .dump();
  r = runCli(dir.path(), "batch " + typo.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("scene.backgroud: unknown key"), std::string::npos) << r.err;

  // A step outside the dataset: exit 1 naming the range.
  r = runCli(dir.path(),
             "frames --url " + url + " --dataset shell/demo-shell --steps 2:9 -o " + (dir.path() / "r%d.png").string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("steps 0..3"), std::string::npos) << r.err;

  // No daemon there: exit 1.
  r = runCli(dir.path(), "frames --url ws://127.0.0.1:1 --dataset x -o y%d.png");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot connect"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace warpvis
