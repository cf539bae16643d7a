// In-situ publishing end to end: the example simulation (client/insitu/examples) publishes
// through the insitu library to a daemon while a client follows the live dataset; a daemon
// killed mid-run (a warpvisd process) neither stops nor slows the simulation, which reconnects
// when it is back; and the simulation's time per step with the library attached is measured
// against the same run without it.

#include <warpvis/client/Client.h>
#include <warpvis/daemon/Daemon.h>
#include <warpvis/image/Compare.h>
#include <warpvis/insitu/Publisher.h>
#include <warpvis/insitu/insitu.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/warp/Warp.h>

#include "AdvectionDiffusion.h"
#include "GlTestContext.h"
#include "TempDir.h"

#include <boost/asio/ip/tcp.hpp>
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace warpvis {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using insitu::example::AnnulusAdvectionDiffusion;
using insitu::example::AnnulusParams;
using nlohmann::json;

constexpr std::int64_t kLiveWarpVoxels = 24 * 24 * 24;

daemon::DaemonOptions liveOptions() {
  daemon::DaemonOptions o;
  o.server.port = 0;
  o.dataset = "";
  o.maxPublishBytes = 64 << 20;
  o.store.live.warpVoxels = kLiveWarpVoxels;
  o.store.live.ringSteps = 8;
  return o;
}

// A daemon with an empty catalog (a data root without datasets) that accepts publishing.
struct LiveDaemon {
  test::TempDir dir;
  std::unique_ptr<daemon::Daemon> daemon;
  explicit LiveDaemon(daemon::DaemonOptions o = liveOptions()) {
    std::filesystem::create_directories(dir.path() / "data");
    o.dataRoot = dir.path() / "data";
    auto d = daemon::Daemon::start(o);
    EXPECT_TRUE(d) << d.error().message;
    if (d) daemon = std::move(*d);
  }
  std::string url() const { return "ws://127.0.0.1:" + std::to_string(daemon->port()); }
};

insitu::PublisherOptions publisherOptions(const std::string& url) {
  insitu::PublisherOptions o;
  o.url = url;
  o.dataset = "annulus";
  o.reconnectInterval = 100ms;
  o.report = [](const std::string&) {};
  return o;
}

// Opens live/annulus once its warp is built and a step is in.
Result<protocol::Opened> openWhenReady(client::Client& c, const std::string& name = "live/annulus") {
  Result<protocol::Opened> last = makeError(ErrorCode::Unavailable, "not tried");
  for (int i = 0; i < 300; ++i) {
    last = c.open({name, std::nullopt, std::nullopt, std::nullopt});
    if (last) return last;
    std::this_thread::sleep_for(100ms);
  }
  return last;
}

TEST(InsituGLTest, AFollowingClientGetsFramesOfTheNewestStepWithTheDirectRendersPixels) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  LiveDaemon live;
  ASSERT_TRUE(live.daemon);
  AnnulusParams params;
  params.dims = {24, 16, 10};
  AnnulusAdvectionDiffusion sim(params);
  auto po = publisherOptions(live.url());
  po.coordsFloat32 = false;  // the daemon's grid is then exactly the simulation's
  po.queueSteps = 16;        // room for every step: none is dropped while the first connection opens
  auto pub = insitu::Publisher::create(po);
  ASSERT_TRUE(pub);
  ASSERT_TRUE((*pub)->publishGrid({{"annulus", params.dims, sim.coordinates()}}));
  for (int s = 0; s < 5; ++s) {
    for (int k = 0; k < 20; ++k) sim.step();
    ASSERT_TRUE((*pub)->publishStep(sim.time(), "temperature", sim.temperature()));
  }
  ASSERT_TRUE((*pub)->flush(30s));

  auto c = client::Client::connect(live.url());
  ASSERT_TRUE(c);
  auto list = (*c)->list();
  ASSERT_TRUE(list);
  ASSERT_EQ(list->size(), 1u);
  EXPECT_EQ((*list)[0].name, "live/annulus");
  auto opened = openWhenReady(**c);
  ASSERT_TRUE(opened) << opened.error().message;
  EXPECT_EQ(opened->fields, std::vector<std::string>{"temperature"});
  ASSERT_EQ(opened->times.size(), 5u);
  EXPECT_EQ(opened->scene["step"], 4);
  ASSERT_EQ(opened->zones.size(), 1u);
  EXPECT_EQ(opened->zones[0].dims, (std::array<std::int64_t, 3>{24, 16, 10}));

  protocol::SceneUpdate follow;
  follow.follow = true;
  follow.size = std::array<std::int64_t, 2>{64, 48};
  follow.quality = protocol::Quality{"png", std::nullopt, std::nullopt};
  auto first = (*c)->scene(follow);
  ASSERT_TRUE(first) << first.error().message;
  EXPECT_EQ(first->header.step, 4u);
  const std::int64_t followId = first->header.requestId;

  // Three more steps: frames of them arrive unasked, under the follow request's id.
  for (int s = 0; s < 3; ++s) {
    for (int k = 0; k < 20; ++k) sim.step();
    ASSERT_TRUE((*pub)->publishStep(sim.time(), "temperature", sim.temperature()));
  }
  ASSERT_TRUE((*pub)->flush(30s));
  client::Frame newest;
  std::uint32_t lastStep = 4;
  for (auto deadline = Clock::now() + 60s; lastStep < 7 && Clock::now() < deadline;) {
    auto f = (*c)->nextFrame(30s);
    ASSERT_TRUE(f) << f.error().message;
    EXPECT_EQ(f->header.requestId, followId);
    EXPECT_GE(f->header.step, lastStep) << "frames go forward in time";
    lastStep = f->header.step;
    EXPECT_NEAR(f->header.time, sim.time() - double(7 - lastStep) * 20 * sim.dt(), 1e-9) << "step " << lastStep;
    newest = std::move(*f);
  }
  ASSERT_EQ(lastStep, 7u);

  // The newest frame is the direct render of the simulation's last field on its grid.
  auto zone = std::make_shared<const grid::Zone>(sim.zone());
  daemon::ViewContext ctx;
  ctx.fields = {"temperature"};
  ctx.zoneBoxes = {zone->bounds()};
  ctx.steps = 8;
  json j = opened->scene;
  j["type"] = "scene";
  auto parsed = protocol::parseRequest(j.dump(), 1 << 20);
  auto view =
      daemon::applyUpdate(std::get<protocol::SceneUpdate>(std::get<protocol::Request>(parsed).body),
                          daemon::defaultView(ctx, 0, render::summariseValues(std::vector<float>{0.0f, 1.0f})), ctx);
  ASSERT_TRUE(view);
  view = daemon::applyUpdate(follow, *view, ctx);
  ASSERT_TRUE(view);
  EXPECT_EQ(view->scene.step, 7u);
  warp::BuildParams bp;
  bp.resolution = warp::resolutionForBudget(zone->bounds(), kLiveWarpVoxels);
  auto w = warp::buildWarp(*zone, bp);
  ASSERT_TRUE(w);
  auto r = render::VolumeRenderer::create();
  ASSERT_TRUE(r);
  ASSERT_TRUE((*r)->setVolume(zone, std::make_shared<const warp::Warp>(std::move(*w))));
  ASSERT_TRUE((*r)->setScalars(sim.temperature(), 1));
  auto expected = (*r)->render(view->scene);
  ASSERT_TRUE(expected);
  auto got = newest.decode();
  ASSERT_TRUE(got);
  auto cmp = image::compareImages(*got, expected->image);
  ASSERT_TRUE(cmp);
  EXPECT_EQ(cmp->maxError, 0) << "RMSE " << cmp->rmse;
  std::int64_t lit = 0;
  for (std::size_t p = 0; p < got->rgba.size(); p += 4) lit += got->rgba[p] + got->rgba[p + 1] + got->rgba[p + 2] > 0;
  EXPECT_GT(lit, 50) << "the plume should show";

  const auto st = (*pub)->stats();
  EXPECT_EQ(st.published, 8u);
  EXPECT_EQ(st.sent, 8u);
  EXPECT_EQ(st.droppedOldest + st.droppedTimeout + st.refused, 0u);
}

// Each field of a live dataset keeps its newest steps (--live-steps, 8 here) at the dataset's
// step indices; a field may skip steps. Older steps and skipped ones are errors that say so.
TEST(InsituGLTest, EachFieldKeepsItsNewestStepsAndSkippedStepsSaySo) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  LiveDaemon live;
  ASSERT_TRUE(live.daemon);
  AnnulusParams params;
  params.dims = {16, 12, 8};
  AnnulusAdvectionDiffusion sim(params);
  auto po = publisherOptions(live.url());
  po.queueSteps = 32;
  auto pub = insitu::Publisher::create(po);
  ASSERT_TRUE(pub);
  ASSERT_TRUE((*pub)->publishGrid({{"annulus", params.dims, sim.coordinates()}}));
  for (int s = 0; s < 10; ++s) {
    sim.step();
    ASSERT_TRUE((*pub)->publishStep(sim.time(), "temperature", sim.temperature()));
    if (s == 3 || s == 9) {
      ASSERT_TRUE((*pub)->publishStep(sim.time(), "pressure", sim.temperature()));
    }
  }
  ASSERT_TRUE((*pub)->flush(30s));
  auto c = client::Client::connect(live.url());
  ASSERT_TRUE(c);
  Result<protocol::Opened> opened = makeError(ErrorCode::Unavailable, "not tried");
  for (int i = 0; i < 300; ++i) {
    opened = openWhenReady(**c);
    if (opened && opened->times.size() == 10u && opened->fields.size() == 2u) break;
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(opened) << opened.error().message;
  ASSERT_EQ(opened->times.size(), 10u);
  const auto frameOf = [&](const std::string& field, std::int64_t step) {
    protocol::SceneUpdate u;
    u.field = field;
    u.step = step;
    u.size = std::array<std::int64_t, 2>{32, 24};
    return (*c)->scene(u);
  };
  for (std::int64_t s : {0, 1}) {
    auto gone = frameOf("temperature", s);
    ASSERT_FALSE(gone) << "step " << s;
    EXPECT_NE(gone.error().message.find("step " + std::to_string(s) + " is no longer kept (the newest 8 steps are)"),
              std::string::npos)
        << gone.error().message;
    const std::string once = "step " + std::to_string(s) + ": live/annulus 'temperature': step ";
    EXPECT_NE(gone.error().message.find(once), std::string::npos) << gone.error().message;
    EXPECT_EQ(gone.error().message.find("step " + std::to_string(s) + ": step"), std::string::npos)
        << "said once: " << gone.error().message;
  }
  for (std::int64_t s : {2, 9}) EXPECT_TRUE(frameOf("temperature", s)) << "step " << s;
  auto skipped = frameOf("pressure", 5);
  ASSERT_FALSE(skipped);
  EXPECT_NE(skipped.error().message.find("nothing was published at step 5"), std::string::npos)
      << skipped.error().message;
  for (std::int64_t s : {3, 9}) EXPECT_TRUE(frameOf("pressure", s)) << "pressure, step " << s;
}

TEST(InsituGLTest, PublishRequestsAreCheckedStrictly) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  LiveDaemon live;
  ASSERT_TRUE(live.daemon);
  auto c = client::Client::connect(live.url());
  ASSERT_TRUE(c);
  std::vector<float> values(8, 1.0f);
  auto early = (*c)->publishStep({"annulus", 0.0, "t"}, values);
  ASSERT_FALSE(early);
  EXPECT_NE(early.error().message.find("[not_found]"), std::string::npos) << early.error().message;
  protocol::PublishGrid g{"annulus", {{"z", {2, 2, 2}}}, "float64"};
  std::vector<double> xyz;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) xyz.insert(xyz.end(), {double(i), double(j), double(k)});
  auto shortGrid = (*c)->publishGrid(g, {reinterpret_cast<const std::uint8_t*>(xyz.data()), 8 * 23});
  ASSERT_FALSE(shortGrid);
  EXPECT_NE(shortGrid.error().message.find("184 bytes of data, the request needs 192"), std::string::npos)
      << shortGrid.error().message;
  // A flat grid (every node at z = 0) is refused when published, not when its warp fails later.
  std::vector<double> flat = xyz;
  for (std::size_t n = 2; n < flat.size(); n += 3) flat[n] = 0.0;
  auto flatGrid = (*c)->publishGrid(g, {reinterpret_cast<const std::uint8_t*>(flat.data()), 8 * 24});
  ASSERT_FALSE(flatGrid);
  EXPECT_NE(flatGrid.error().message.find("a volume needs a finite, non-zero extent on every axis"), std::string::npos)
      << flatGrid.error().message;
  auto ok = (*c)->publishGrid(g, {reinterpret_cast<const std::uint8_t*>(xyz.data()), 8 * 24});
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ok->generation, 1);
  auto again = (*c)->publishGrid(g, {reinterpret_cast<const std::uint8_t*>(xyz.data()), 8 * 24});
  ASSERT_TRUE(again);
  EXPECT_TRUE(again->unchanged);
  auto s0 = (*c)->publishStep({"annulus", 1.0, "t"}, values);
  ASSERT_TRUE(s0) << s0.error().message;
  EXPECT_EQ(s0->step, 0);
  auto twice = (*c)->publishStep({"annulus", 1.0, "t"}, values);
  ASSERT_FALSE(twice);
  EXPECT_NE(twice.error().message.find("already published"), std::string::npos);
  auto back = (*c)->publishStep({"annulus", 0.5, "t"}, values);
  ASSERT_FALSE(back);
  EXPECT_NE(back.error().message.find("before the last step"), std::string::npos);
  // Binary data without its request, and a name outside the allowed characters.
  ASSERT_TRUE((*c)->connection().sendBinary({1, 2, 3}));
  auto m = (*c)->connection().read(10s);
  ASSERT_TRUE(m);
  EXPECT_TRUE(client::isError(*m));
  auto bad = (*c)->publishStep({"../x", 2.0, "t"}, values);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("publish_step.dataset"), std::string::npos) << bad.error().message;
  // The session is still usable.
  auto s1 = (*c)->publishStep({"annulus", 2.0, "t"}, values);
  ASSERT_TRUE(s1) << s1.error().message;
  EXPECT_EQ(s1->step, 1);
  // New field names are bounded (each keeps a ring of steps): the 17th is refused.
  for (int f = 1; f < 16; ++f) ASSERT_TRUE((*c)->publishStep({"annulus", 2.0, "f" + std::to_string(f)}, values)) << f;
  auto extra = (*c)->publishStep({"annulus", 2.0, "f16"}, values);
  ASSERT_FALSE(extra);
  EXPECT_NE(extra.error().message.find("has 16 fields, the most a live dataset keeps (--live-fields)"),
            std::string::npos)
      << extra.error().message;
  EXPECT_TRUE((*c)->publishStep({"annulus", 3.0, "f15"}, values)) << "a known field goes on";

  // Publishing off: refused with the flag to turn it on.
  auto off = liveOptions();
  off.maxPublishBytes = 0;
  LiveDaemon closed(off);
  auto c2 = client::Client::connect(closed.url());
  ASSERT_TRUE(c2);
  auto refused = (*c2)->publishGrid(g, {reinterpret_cast<const std::uint8_t*>(xyz.data()), 8 * 24});
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("--max-publish-bytes"), std::string::npos);
  EXPECT_TRUE((*c2)->hello());
}

// ---------------------------------------------------------------------------------------------
// Parallel simulations (issue 19): ranks publish their own blocks; the daemon assembles them.

// The decomposed solver (slabs in k with halo planes) is the single run, bit for bit: the
// blocks a parallel run publishes hold exactly the values the whole annulus has there.
TEST(InsituParallelTest, SlabsWithHaloExchangeEqualTheSingleRunBitForBit) {
  AnnulusParams params;
  params.dims = {20, 12, 11};
  AnnulusAdvectionDiffusion whole(params);
  std::vector<AnnulusAdvectionDiffusion> slabs;
  for (int r = 0; r < 4; ++r) slabs.emplace_back(params, insitu::example::Slab{r, 4});
  for (int s = 0; s < 60; ++s) {
    whole.step();
    for (auto& slab : slabs) slab.step();
    insitu::example::exchangeHalos(slabs);
  }
  const std::int64_t plane = params.dims.ni * params.dims.nj;
  std::int64_t k0 = 0, planes = 0;
  double heat = 0.0;
  for (const auto& slab : slabs) {
    const grid::Dims d = slab.zoneDims();
    const auto t = slab.temperature();
    ASSERT_EQ(static_cast<std::int64_t>(t.size()), d.nodes());
    for (std::int64_t n = 0; n < d.nodes(); ++n) {
      ASSERT_EQ(t[static_cast<std::size_t>(n)], whole.temperature()[static_cast<std::size_t>(k0 * plane + n)])
          << "rank " << slab.slab().rank << " node " << n;
    }
    for (std::size_t c = 0; c < slab.coordinates().size(); ++c) {
      ASSERT_EQ(slab.coordinates()[c], whole.coordinates()[static_cast<std::size_t>(k0 * plane * 3) + c]);
    }
    k0 += d.nk - 1;  // the next block starts at this one's last (shared) plane
    planes += d.nk;
    heat += slab.heat();
  }
  EXPECT_EQ(planes, params.dims.nk + 3) << "four blocks share three planes";
  EXPECT_NEAR(heat, whole.heat(), 1e-9 * std::abs(whole.heat()));
  EXPECT_GT(whole.heat(), 0.0);
  EXPECT_THROW(AnnulusAdvectionDiffusion(params, insitu::example::Slab{0, 11}), std::invalid_argument);
}

// Four ranks, each on its own connection, send their blocks out of order: the grid is built
// when the last rank's part is in, each step when its last part is; answers say which ranks
// are missing. The assembled dataset renders exactly as one publisher sending the same blocks.
TEST(InsituParallelGLTest, RanksPartsAssembleIntoTheDatasetOnePublisherOfTheBlocksMakes) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  LiveDaemon live;
  ASSERT_TRUE(live.daemon);
  AnnulusParams params;
  params.dims = {24, 16, 13};
  std::vector<AnnulusAdvectionDiffusion> slabs;
  for (int r = 0; r < 4; ++r) slabs.emplace_back(params, insitu::example::Slab{r, 4});
  const auto bytesOf = [](const auto& v) {
    return std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(v.data()), v.size() * sizeof(v[0]));
  };

  // The reference: one publisher, the four blocks as four zones.
  auto one = client::Client::connect(live.url());
  ASSERT_TRUE(one);
  protocol::PublishGrid all{"blocks", {}, "float64"};
  std::vector<double> allXyz;
  for (int r = 0; r < 4; ++r) {
    const grid::Dims d = slabs[r].zoneDims();
    all.zones.push_back({"annulus." + std::to_string(r), {d.ni, d.nj, d.nk}});
    allXyz.insert(allXyz.end(), slabs[r].coordinates().begin(), slabs[r].coordinates().end());
  }
  ASSERT_TRUE((*one)->publishGrid(all, bytesOf(allXyz)));

  std::vector<std::unique_ptr<client::Client>> ranks;
  for (int r = 0; r < 4; ++r) {
    auto c = client::Client::connect(live.url());
    ASSERT_TRUE(c);
    ranks.push_back(std::move(*c));
  }
  const auto gridOf = [&](int r) {
    const grid::Dims d = slabs[r].zoneDims();
    return protocol::PublishGrid{"annulus", {{"annulus." + std::to_string(r), {d.ni, d.nj, d.nk}}}, "float64", r, 4};
  };
  const std::vector<int> order{2, 0, 3, 1};
  for (std::size_t n = 0; n < order.size(); ++n) {
    const int r = order[n];
    auto p = ranks[r]->publishGrid(gridOf(r), bytesOf(slabs[r].coordinates()));
    ASSERT_TRUE(p) << p.error().message;
    std::vector<std::int64_t> missing;
    for (int q = 0; q < 4; ++q)
      if (std::find(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n) + 1, q) ==
          order.begin() + static_cast<std::ptrdiff_t>(n) + 1)
        missing.push_back(q);
    EXPECT_EQ(p->waitingFor, missing) << "after rank " << r;
    EXPECT_EQ(p->generation, n + 1 == order.size() ? 1 : 0);
  }
  // Refused: no rank, a rank out of range, another rank count, a rank's part twice.
  std::vector<float> zeros(slabs[0].temperature().size(), 0.0f);
  auto noRank = ranks[0]->publishStep({"annulus", 0.5, "temperature"}, zeros);
  ASSERT_FALSE(noRank);
  EXPECT_NE(noRank.error().message.find("publish_step.rank: required: live/annulus is published by 4 ranks"),
            std::string::npos)
      << noRank.error().message;
  auto threeRanks = ranks[0]->publishGrid(protocol::PublishGrid{"annulus", gridOf(0).zones, "float64", 0, 3},
                                          bytesOf(slabs[0].coordinates()));
  ASSERT_FALSE(threeRanks);
  EXPECT_NE(threeRanks.error().message.find("is published by 4 rank(s); this says 3"), std::string::npos)
      << threeRanks.error().message;

  for (int s = 1; s <= 3; ++s) {
    for (int k = 0; k < 20; ++k) {
      for (auto& slab : slabs) slab.step();
      insitu::example::exchangeHalos(slabs);
    }
    std::vector<float> joined;
    for (const auto& slab : slabs) joined.insert(joined.end(), slab.temperature().begin(), slab.temperature().end());
    auto ref = (*one)->publishStep({"blocks", slabs[0].time(), "temperature"}, joined);
    ASSERT_TRUE(ref) << ref.error().message;
    for (std::size_t n = 0; n < order.size(); ++n) {
      const int r = order[(n + static_cast<std::size_t>(s)) % 4];  // another order each step
      const auto t = slabs[r].temperature();
      auto p = ranks[r]->publishStep({"annulus", slabs[0].time(), "temperature", r}, std::span<const float>(t));
      ASSERT_TRUE(p) << p.error().message;
      EXPECT_EQ(p->waitingFor.size(), 3 - n);
      if (n + 1 < order.size()) {
        EXPECT_FALSE(p->step) << "assembled before every rank's part";
        if (n == 0) {
          auto twice = ranks[r]->publishStep({"annulus", slabs[0].time(), "temperature", r}, std::span<const float>(t));
          ASSERT_FALSE(twice);
          EXPECT_NE(twice.error().message.find("rank " + std::to_string(r) + " already sent its part"),
                    std::string::npos)
              << twice.error().message;
        }
      } else {
        ASSERT_TRUE(p->step);
        EXPECT_EQ(*p->step, s - 1);
      }
    }
  }

  // Same scene, both datasets: the same pixels.
  auto viewer = client::Client::connect(live.url());
  ASSERT_TRUE(viewer);
  std::vector<std::vector<std::uint8_t>> frames;
  for (const char* name : {"live/blocks", "live/annulus"}) {
    auto opened = openWhenReady(**viewer, name);
    ASSERT_TRUE(opened) << name << ": " << opened.error().message;
    ASSERT_EQ(opened->zones.size(), 4u);
    EXPECT_EQ(opened->times.size(), 3u);
    protocol::SceneUpdate u;
    u.step = 2;
    u.size = std::array<std::int64_t, 2>{96, 72};
    u.view = std::array<double, 2>{30.0, 20.0};
    u.transfer = json{{"preset", "viridis"}, {"range", {0.0, 2.0}}};
    u.quality = protocol::Quality{"png", std::nullopt, std::nullopt};
    auto f = (*viewer)->scene(u);
    ASSERT_TRUE(f) << f.error().message;
    frames.push_back(f->payload);
  }
  EXPECT_EQ(frames[0], frames[1]) << "the assembled dataset renders differently from the same blocks sent whole";

  // A rank that never sends: later steps wait behind it, and past --live-steps (8) waiting steps
  // the oldest is dropped unassembled (counted), the daemon going on.
  const auto dropped = live.daemon->metrics().liveStepsDropped.load();
  for (int s = 0; s < 9; ++s) {
    for (int r = 0; r < 3; ++r) {
      const auto t = slabs[r].temperature();
      auto p = ranks[r]->publishStep({"annulus", 10.0 + s, "temperature", r}, std::span<const float>(t));
      ASSERT_TRUE(p) << p.error().message;
      if (r == 2) {
        EXPECT_EQ(p->waitingFor, std::vector<std::int64_t>{3});
      }
    }
  }
  EXPECT_EQ(live.daemon->metrics().liveStepsDropped.load(), dropped + 1);
}

// ---------------------------------------------------------------------------------------------
// warpvisd as a process on a fixed port, killed and started again.

std::uint16_t freePort() {
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::acceptor a(ioc, {boost::asio::ip::make_address("127.0.0.1"), 0});
  return a.local_endpoint().port();
}

struct DaemonProcess {
  pid_t pid = -1;
  void start(std::uint16_t port, const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir / "data");
    const std::string portText = std::to_string(port), data = (dir / "data").string();
    pid = fork();
    if (pid == 0) {
      execl(WARPVIS_DAEMON_BIN, WARPVIS_DAEMON_BIN, "--port", portText.c_str(), "--data-root", data.c_str(),
            "--warp-cache", "none", "--live-warp-voxels", "8000", "--log-level", "warn", static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  void kill(int sig) {
    if (pid <= 0) return;
    ::kill(pid, sig);
    int status = 0;
    waitpid(pid, &status, 0);
    pid = -1;
  }
  ~DaemonProcess() { kill(SIGKILL); }
};

bool waitForDaemon(const std::string& url, std::chrono::seconds timeout) {
  for (auto deadline = Clock::now() + timeout; Clock::now() < deadline;) {
    if (auto c = client::Client::connect(url); c && (*c)->hello()) return true;
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

TEST(InsituGLTest, KillingTheDaemonMidRunNeitherStopsNorSlowsTheSimulationAndItReconnects) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  test::TempDir dir;
  const std::uint16_t port = freePort();
  const std::string url = "ws://127.0.0.1:" + std::to_string(port);
  DaemonProcess daemon;
  daemon.start(port, dir.path() / "first");
  ASSERT_TRUE(waitForDaemon(url, 60s));

  AnnulusParams params;
  params.dims = {32, 24, 12};
  AnnulusAdvectionDiffusion sim(params);
  auto po = publisherOptions(url);
  po.queueSteps = 2;
  auto pub = insitu::Publisher::create(po);
  ASSERT_TRUE(pub);
  ASSERT_TRUE((*pub)->publishGrid({{"annulus", params.dims, sim.coordinates()}}));

  constexpr int kSteps = 120;
  std::atomic<int> done{0};
  double worstPublishMs = 0;
  std::thread simulation([&] {
    for (int s = 1; s <= kSteps; ++s) {
      sim.step();
      const auto t0 = Clock::now();
      auto r = (*pub)->publishStep(sim.time(), "temperature", sim.temperature());
      worstPublishMs = std::max(worstPublishMs, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      EXPECT_TRUE(r);
      std::this_thread::sleep_for(25ms);
      done = s;
    }
  });
  while (done < 30) std::this_thread::sleep_for(5ms);
  daemon.kill(SIGKILL);  // mid-run, without a goodbye
  const int killedAt = done;
  while (done < 60) std::this_thread::sleep_for(5ms);
  EXPECT_GT(done.load(), killedAt) << "the simulation went on without the daemon";
  daemon.start(port, dir.path() / "second");
  simulation.join();
  ASSERT_TRUE(waitForDaemon(url, 60s));
  EXPECT_TRUE((*pub)->flush(30s));
  const auto st = (*pub)->stats();
  EXPECT_EQ(st.published, std::uint64_t{kSteps});
  EXPECT_GE(st.connects, 2u) << "reconnected to the restarted daemon";
  EXPECT_TRUE(st.connected);
  EXPECT_GT(st.droppedOldest, 0u) << "steps were dropped (oldest first) while the daemon was gone";
  // publishStep is a bounded copy, never a wait for the daemon: the simulation went on while
  // the daemon was dead (above) and DropOldest never waited. Its worst wall time is printed,
  // not asserted (machine- and load-dependent).
  EXPECT_EQ(st.droppedTimeout, 0u);
  std::cout << "[ kill ] worst publishStep " << worstPublishMs << " ms\n";

  // The restarted daemon serves the live dataset up to the simulation's last step.
  auto c = client::Client::connect(url);
  ASSERT_TRUE(c);
  auto opened = openWhenReady(**c);
  ASSERT_TRUE(opened) << opened.error().message;
  ASSERT_FALSE(opened->times.empty());
  EXPECT_DOUBLE_EQ(opened->times.back(), sim.time());
  std::cout << "[ daemon   ] killed at step " << killedAt << "; " << st.sent << " sent, " << st.droppedOldest
            << " dropped, " << st.connects << " connections, worst publishStep " << worstPublishMs << " ms\n";
  daemon.kill(SIGTERM);
}

TEST(InsituGLTest, TheCApiPublishesAndReportsWithoutADaemon) {
  // No daemon at all: calls return at once, steps are dropped oldest first and counted.
  warpvis_publisher* p = warpvis_publisher_create("ws://127.0.0.1:1", "c-api", 2, WARPVIS_DROP_OLDEST, 0);
  ASSERT_NE(p, nullptr);
  std::vector<double> x(8), y(8), z(8);
  for (int n = 0; n < 8; ++n) x[n] = n & 1, y[n] = (n >> 1) & 1, z[n] = (n >> 2) & 1;
  EXPECT_EQ(warpvis_publish_grid(p, "cube", 2, 2, 2, x.data(), y.data(), z.data()), 0);
  std::vector<float> v(8, 0.5f);
  EXPECT_EQ(warpvis_publish_step(p, 0.0, "f", v.data(), 8), WARPVIS_QUEUED);
  EXPECT_EQ(warpvis_publish_step(p, 1.0, "f", v.data(), 8), WARPVIS_QUEUED);
  EXPECT_EQ(warpvis_publish_step(p, 2.0, "f", v.data(), 8), WARPVIS_QUEUED_DROPPED_OLDEST);
  EXPECT_EQ(warpvis_publish_step(p, 3.0, "f", v.data(), 7), WARPVIS_ERROR);
  EXPECT_NE(std::string(warpvis_publisher_last_error(p)).find("7 values"), std::string::npos);
  warpvis_publisher_stats s{};
  warpvis_publisher_get_stats(p, &s);
  EXPECT_EQ(s.published, 3u);
  EXPECT_EQ(s.dropped_oldest, 1u);
  EXPECT_EQ(s.connected, 0);
  const auto t0 = Clock::now();
  warpvis_publisher_destroy(p);
  EXPECT_LT(Clock::now() - t0, 5s);

  // Block: with no room, publish waits block_timeout_ms and drops the new step.
  p = warpvis_publisher_create("ws://127.0.0.1:1", "c-api", 1, WARPVIS_BLOCK, 50);
  ASSERT_NE(p, nullptr);
  ASSERT_EQ(warpvis_publish_grid(p, "cube", 2, 2, 2, x.data(), y.data(), z.data()), 0);
  EXPECT_EQ(warpvis_publish_step(p, 0.0, "f", v.data(), 8), WARPVIS_QUEUED);
  const auto t1 = Clock::now();
  EXPECT_EQ(warpvis_publish_step(p, 1.0, "f", v.data(), 8), WARPVIS_DROPPED_TIMEOUT);
  EXPECT_GE(Clock::now() - t1, 45ms);
  EXPECT_LT(Clock::now() - t1, 2s);
  warpvis_publisher_destroy(p);
}

TEST(InsituGLTest, TimePerStepWithTheLibraryAttachedAgainstWithout) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  LiveDaemon live;
  ASSERT_TRUE(live.daemon);
  AnnulusParams params;
  params.dims = {64, 64, 32};
  constexpr int kSteps = 40;
  auto timeSteps = [&](insitu::Publisher* pub) {
    AnnulusAdvectionDiffusion sim(params);
    if (pub) {
      EXPECT_TRUE(pub->publishGrid({{"annulus", params.dims, sim.coordinates()}}));
    }
    const auto t0 = Clock::now();
    for (int s = 0; s < kSteps; ++s) {
      sim.step();
      if (pub) {
        EXPECT_TRUE(pub->publishStep(sim.time(), "temperature", sim.temperature()));
      }
    }
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / kSteps;
  };
  const double baseline = timeSteps(nullptr);
  auto pub = insitu::Publisher::create(publisherOptions(live.url()));
  ASSERT_TRUE(pub);
  const double attached = timeSteps(pub->get());
  (*pub)->flush(60s);
  const auto st = (*pub)->stats();
  const double copyUs = 1e6 * st.copySecondsTotal / double(st.published);
  std::cout << "[ overhead ] 64x64x32: " << baseline << " ms/step alone, " << attached
            << " ms/step attached; publishStep " << copyUs << " us (" << 100.0 * copyUs / (1e3 * baseline)
            << " % of a step); sent " << st.sent << ", dropped " << st.droppedOldest << "\n";
  // Wall times are measured and printed (bench/InsituBench.cpp has the figures), not asserted:
  // they depend on the machine and its load (under ASan on two busy cores they move 10x). What
  // must hold whatever the timing: every published step was either delivered or dropped by the
  // policy (none lost, none blocking), and steps did reach the daemon.
  EXPECT_EQ(st.published, std::uint64_t(kSteps));
  EXPECT_EQ(st.sent + st.droppedOldest + st.droppedTimeout + st.refused + st.queued, st.published);
  EXPECT_EQ(st.refused, 0u);
  EXPECT_EQ(st.droppedTimeout, 0u) << "DropOldest never waits";
  EXPECT_GT(st.sent, 0u);
  EXPECT_GT(attached, 0.0);
}

}  // namespace
}  // namespace warpvis
