// The render service's policy (FrameScheduler.h) on a fake clock, steps released by hand, a
// renderer that draws nothing and an encoder completed in any order: latest wins, round-robin,
// the encode limit, unchanged scenes, out-of-order encodes, waiting and failed steps, playback
// timing and read-ahead, and the GPU volume cache's eviction order. No EGL, no sockets, no
// threads: every outcome follows from the calls, so nothing here depends on timing.

#include <warpvis/daemon/ByteBudgetLru.h>
#include <warpvis/daemon/ClientSession.h>
#include <warpvis/daemon/DatasetStore.h>
#include <warpvis/daemon/FrameScheduler.h>
#include <warpvis/dataset/Dataset.h>
#include <warpvis/encode/Video.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/image/Compare.h>

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <set>

namespace warpvis::daemon {
namespace {

using namespace std::chrono_literals;

struct FakeClock {
  TimePoint now{};
  void advance(SteadyClock::duration d) { now += d; }
};

// A dataset of `steps` steps at t = 0.5 · step (no values: the steps come from the feed).
class TimesOnly final : public dataset::Dataset {
 public:
  explicit TimesOnly(std::size_t steps) : Dataset(contents(steps)) {}
  Result<std::vector<float>> readScalars(std::size_t, std::size_t, std::size_t) const override {
    return makeError(ErrorCode::Internal, "the test's steps come from its feed");
  }

 private:
  static Contents contents(std::size_t steps) {
    Contents c;
    c.name = "times";
    c.fields = {{"f"}};
    for (std::size_t s = 0; s < steps; ++s) c.steps.push_back({0.5 * double(s)});
    return c;
  }
};

std::shared_ptr<const OpenedDataset> makeDataset(std::uint64_t id, std::size_t steps = 8) {
  auto ds = std::make_shared<OpenedDataset>();
  ds->id = id;
  ds->name = "times";
  ds->data = std::make_shared<TimesOnly>(steps);
  grid::ShearedBoxParams p;
  p.dims = {4, 4, 4};
  ds->zones.push_back(std::make_shared<const grid::Zone>(*grid::makeShearedBox(p)));
  ZoneWarp w;
  w.maxErrorWorld = 0.0;
  ds->warps.push_back(w);
  ds->sources.push_back({0, grid::NodeRange::whole(p.dims), true});
  ds->context.fields = {"f"};
  ds->context.steps = steps;
  return ds;
}

// Steps are ready once released; failed ones say so once.
class ManualSteps final : public StepFeed {
 public:
  StepFetch fetch(const std::shared_ptr<const OpenedDataset>&, std::size_t, std::size_t step,
                  const std::vector<std::size_t>& zones, ScalarFormat format,
                  const std::function<void()>& ready) override {
    asked.push_back(step);
    formats.push_back(format);
    StepFetch out;
    if (auto f = failures.find(step); f != failures.end()) {
      out.error = makeError(ErrorCode::NotFound, f->second);
      failures.erase(f);
      return out;
    }
    if (!released.count(step)) {
      if (ready) waiting.push_back(ready);
      return out;
    }
    // One value per zone, 0 and 1 alternating: the unorm formats' step is 1 / levels.
    std::vector<float> values;
    for (std::size_t n = 0; n < zones.size() + 1; ++n) values.push_back(float(n % 2));
    auto prepared = stream::prepareStep(values, format, {0.0, 1.0});
    EXPECT_TRUE(prepared);
    prepared->step = step;
    prepared->zones = zones;
    out.step = std::make_shared<const stream::PreparedStep>(std::move(*prepared));
    return out;
  }
  void readAhead(const std::shared_ptr<const OpenedDataset>&, std::size_t, const std::vector<std::size_t>& steps,
                 const std::vector<std::size_t>&, ScalarFormat) override {
    ahead.push_back(steps);
  }
  void release(std::size_t step) {
    released.insert(step);
    auto callbacks = std::move(waiting);
    waiting.clear();
    for (auto& cb : callbacks) cb();
  }
  std::set<std::size_t> released;
  std::map<std::size_t, std::string> failures;
  std::vector<std::function<void()>> waiting;
  std::vector<std::size_t> asked;
  std::vector<ScalarFormat> formats;
  std::vector<std::vector<std::size_t>> ahead;  // each read-ahead asked
};

struct Drawn {
  std::size_t step = 0;
  double cameraX = 0.0;
};

// Draws nothing: a 2×2 image (a band: the scene's width × its rows, red = the row number),
// and a record of what it was asked.
class NullRenderer final : public FrameRenderer {
 public:
  Result<RenderedFrame> render(const OpenedDataset&, const ViewState& view, const stream::PreparedStep& step,
                               const GridGeneration*, std::optional<render::RowBand> band) override {
    EXPECT_EQ(step.step, view.scene.step);
    drawn.push_back({view.scene.step, view.scene.camera.position.x});
    bands.push_back(band);
    if (failNext) {
      failNext = false;
      return makeError(ErrorCode::Internal, "the GPU fell over");
    }
    RenderedFrame f;
    if (pictureSide > 0 && !band) {
      // A picture that moves with the camera, for video tests: a smooth blob at x = cameraX.
      f.image = image::Image::blank(pictureSide, pictureSide);
      const double cx = view.scene.camera.position.x, r = pictureSide / 5.0;
      for (int y = 0; y < pictureSide; ++y) {
        for (int x = 0; x < pictureSide; ++x) {
          const double d2 = ((x - cx) * (x - cx) + (y - pictureSide / 2.0) * (y - pictureSide / 2.0)) / (r * r);
          std::uint8_t* p = f.image.pixel(x, y);
          p[0] = image::toUnorm8(0.1 + 0.8 * std::exp(-d2));
          p[1] = image::toUnorm8(0.2 + 0.5 * double(y) / pictureSide);
          p[2] = image::toUnorm8(0.4);
          p[3] = 255;
        }
      }
      pictures.push_back(f.image);
      return f;
    }
    if (band) {
      f.image = image::Image::blank(view.scene.width, band->rows);
      for (int y = 0; y < band->rows; ++y)
        for (int x = 0; x < view.scene.width; ++x) f.image.pixel(x, y)[0] = std::uint8_t(band->top + y);
    } else {
      f.image = image::Image::blank(2, 2);
    }
    return f;
  }
  Result<void> finish(const OpenedDataset&, const ViewState&, image::Image& frame) override {
    finished.push_back(frame.height);
    return {};
  }
  std::vector<Drawn> drawn;
  std::vector<std::optional<render::RowBand>> bands;
  std::vector<int> finished;  // the height of each frame finish() was given
  bool failNext = false;
  int pictureSide = 0;                 // > 0: whole frames are pictures of this side (video tests)
  std::vector<image::Image> pictures;  // those drawn
};

// Holds every frame until the test completes it.
class ManualEncoder final : public FrameEncoder {
 public:
  void submit(std::shared_ptr<const image::Image> image, const encode::EncodeOptions&, Done done) override {
    images.push_back(std::move(image));
    jobs.push_back(std::move(done));
  }
  // Video frames are encoded for real (the stream's state is the point), in submission order.
  void submit(std::shared_ptr<encode::VideoStream> stream, std::shared_ptr<const image::Image> image,
              const encode::EncodeOptions& options, bool keyframe, Done done) override {
    videoJobs.push_back({std::move(stream), std::move(image), options, keyframe, std::move(done)});
  }
  // Encodes and completes the oldest waiting video frame; false when none waits.
  bool completeVideo() {
    if (videoJobs.empty()) return false;
    VideoJob job = std::move(videoJobs.front());
    videoJobs.pop_front();
    job.done(job.stream->encode(*job.image, job.options, job.keyframe));
    return true;
  }
  struct VideoJob {
    std::shared_ptr<encode::VideoStream> stream;
    std::shared_ptr<const image::Image> image;
    encode::EncodeOptions options;
    bool keyframe = false;
    Done done;
  };
  std::deque<VideoJob> videoJobs;
  void complete(std::size_t index) {
    encode::Encoded e;
    e.bytes = {0xff, 0xd8, std::uint8_t(index)};
    e.seconds = 0.001;
    auto done = std::move(jobs.at(index));
    jobs.at(index) = nullptr;
    done(std::move(e));
  }
  void completeAll() {
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (jobs[i]) complete(i);
  }
  std::size_t open() const {
    std::size_t n = 0;
    for (const auto& j : jobs) n += j != nullptr;
    return n;
  }
  std::vector<Done> jobs;
  std::vector<std::shared_ptr<const image::Image>> images;
};

struct Received {
  std::optional<std::int64_t> requestId;
  std::size_t step = 0;
  bool reused = false;
  bool playing = false;
  std::uint32_t sequence = 0;
  float scalarError = 0;
};

class RecordingClient final : public RenderClient {
 public:
  void frameReady(std::shared_ptr<const std::vector<std::uint8_t>> message, const FrameReport& r) override {
    auto header = protocol::readFrameHeader(*message);
    ASSERT_TRUE(header) << header.error().message;
    frames.push_back({r.requestId, r.step, r.reused, header->playing, header->sequence, header->scalarError});
    events.push_back("frame " + std::to_string(r.step));
    headers.push_back(*header);
    payloads.emplace_back(message->begin() + protocol::kFrameHeaderBytes, message->end());
    if (r.sent) {
      if (holdVideo) {
        held.push_back(r.sent);
      } else {
        r.sent();
      }
    }
  }
  // The socket writes the oldest held video frame.
  void write() {
    ASSERT_FALSE(held.empty());
    auto sent = held.front();
    held.erase(held.begin());
    sent();
  }
  void renderFailed(std::optional<std::int64_t>, const protocol::ProtocolError& error) override {
    failures.push_back(error.message);
    events.push_back("failed");
  }
  void playStateChanged(std::optional<std::int64_t>, const protocol::PlayState& state) override {
    playStates.push_back(state);
    events.push_back(state.playing ? "playing" : "stopped at " + std::to_string(state.step));
  }
  std::vector<Received> frames;
  std::vector<protocol::FrameHeader> headers;
  std::vector<std::vector<std::uint8_t>> payloads;
  bool holdVideo = false;                   // a slow socket: video frames wait for write()
  std::vector<std::function<void()>> held;  // their sent notices
  std::vector<std::string> failures;
  std::vector<protocol::PlayState> playStates;
  std::vector<std::string> events;
};

// Whole frames unless a test asks for bands.
SchedulerOptions unbanded() {
  SchedulerOptions o;
  o.bandSamples = 0;
  return o;
}

struct Fixture {
  FakeClock clock;
  ManualSteps steps;
  NullRenderer renderer;
  ManualEncoder encoder;
  Metrics metrics;
  FrameScheduler scheduler;
  std::shared_ptr<const OpenedDataset> dataset = makeDataset(1);

  explicit Fixture(SchedulerOptions options = unbanded())
      : scheduler(
            steps, encoder, metrics, [this] { return clock.now; }, options) {
    for (std::size_t s = 0; s < 8; ++s) steps.release(s);
  }
  std::pair<std::uint64_t, std::shared_ptr<RecordingClient>> session() {
    auto client = std::make_shared<RecordingClient>();
    return {scheduler.addSession(client), client};
  }
  static ViewState view(double cameraX = 0.0, std::size_t step = 0) {
    ViewState v;
    v.scene.camera.position = {cameraX, 0.0, 10.0};
    v.scene.step = step;
    return v;
  }
  // Serves until nothing is ready, completing every encode as it goes.
  int drain() {
    int served = 0;
    while (scheduler.serveOne(renderer)) {
      ++served;
      encoder.completeAll();
      while (encoder.completeVideo()) {
      }
    }
    return served;
  }
};

TEST(FrameSchedulerTest, ABurstOfRequestsRendersOnceWithTheLatestView) {
  Fixture f;
  auto [id, client] = f.session();
  for (int n = 1; n <= 100; ++n) f.scheduler.submit(id, f.dataset, Fixture::view(double(n)), n);
  EXPECT_EQ(f.drain(), 1);
  ASSERT_EQ(f.renderer.drawn.size(), 1u);
  EXPECT_EQ(f.renderer.drawn[0].cameraX, 100.0);
  ASSERT_EQ(client->frames.size(), 1u);
  EXPECT_EQ(client->frames[0].requestId, 100);
  EXPECT_EQ(f.scheduler.counters().coalesced, 99u);
  EXPECT_EQ(f.metrics.requestsCoalesced.load(), 99u);
}

// A costly view (64×48 at the automatic sample distance) and the band budget that makes it
// exactly four bands of 12 rows.
ViewState costlyView(double cameraX = 0.0) {
  ViewState v = Fixture::view(cameraX);
  v.scene.width = 64;
  v.scene.height = 48;
  return v;
}
SchedulerOptions fourBands(const OpenedDataset& ds) {
  SchedulerOptions o;
  const double samples = render::frameSamples(costlyView().scene, ds.zones[0]->bounds());
  o.bandSamples = static_cast<std::int64_t>(std::ceil(samples / 4.0));
  return o;
}

TEST(FrameSchedulerTest, OtherSessionsFramesAreDrawnBetweenTheBandsOfACostlyFrame) {
  Fixture f(fourBands(*makeDataset(1)));
  auto heavy = f.session(), light = f.session();
  f.scheduler.submit(heavy.first, f.dataset, costlyView(1.0), 1);
  ViewState small = Fixture::view(2.0);
  small.scene.width = 8;
  small.scene.height = 6;
  f.scheduler.submit(light.first, f.dataset, small, 2);
  f.drain();
  // Band 1 of the costly frame, the small frame whole, then the costly frame's other bands.
  ASSERT_EQ(f.renderer.bands.size(), 5u);
  EXPECT_EQ(f.renderer.bands[0]->top, 0);
  EXPECT_EQ(f.renderer.bands[0]->rows, 12);
  EXPECT_FALSE(f.renderer.bands[1].has_value());
  EXPECT_EQ(f.renderer.drawn[1].cameraX, 2.0);
  for (int k = 2; k < 5; ++k) {
    ASSERT_TRUE(f.renderer.bands[std::size_t(k)]);
    EXPECT_EQ(f.renderer.bands[std::size_t(k)]->top, 12 * (k - 1));
    EXPECT_EQ(f.renderer.bands[std::size_t(k)]->rows, 12);
  }
  EXPECT_EQ(f.metrics.frameBands.load(), 4u);
  // The small frame was delivered first; the costly one is its bands in place, finished once whole.
  ASSERT_EQ(light.second->frames.size(), 1u);
  ASSERT_EQ(heavy.second->frames.size(), 1u);
  EXPECT_EQ(heavy.second->frames[0].requestId, 1);
  ASSERT_EQ(f.encoder.images.size(), 2u);
  const image::Image& whole = *f.encoder.images[1];
  ASSERT_EQ(whole.width, 64);
  ASSERT_EQ(whole.height, 48);
  for (int y = 0; y < 48; ++y) EXPECT_EQ(whole.pixel(5, y)[0], y) << "row " << y;
  EXPECT_EQ(f.renderer.finished, (std::vector<int>{2, 48}));
}

TEST(FrameSchedulerTest, ANewRequestDropsTheFrameBeingDrawnInBands) {
  Fixture f(fourBands(*makeDataset(1)));
  auto [id, client] = f.session();
  f.scheduler.submit(id, f.dataset, costlyView(1.0), 1);
  ASSERT_TRUE(f.scheduler.serveOne(f.renderer));  // band 1 of 4
  ViewState small = Fixture::view(3.0);
  small.scene.width = 8;
  small.scene.height = 6;
  f.scheduler.submit(id, f.dataset, small, 2);
  f.drain();
  ASSERT_EQ(f.renderer.bands.size(), 2u) << "the old view's other bands are not drawn";
  EXPECT_FALSE(f.renderer.bands[1].has_value());
  ASSERT_EQ(client->frames.size(), 1u);
  EXPECT_EQ(client->frames[0].requestId, 2);
}

TEST(FrameSchedulerTest, PlaybackWaitsForItsFrameDrawnInBands) {
  Fixture f(fourBands(*makeDataset(1)));
  auto [id, client] = f.session();
  PlayRequest p;
  p.fps = 10.0;
  p.first = 0;
  p.last = 1;
  p.loop = false;
  f.scheduler.play(id, f.dataset, costlyView(), p, 7);
  for (int band = 0; band < 4; ++band) {
    ASSERT_TRUE(f.scheduler.serveOne(f.renderer)) << "band " << band;
    f.clock.advance(1s);  // far past the next step's time: it still waits for this frame
  }
  f.encoder.completeAll();
  ASSERT_EQ(client->frames.size(), 1u);
  EXPECT_EQ(client->frames[0].step, 0u);
  f.drain();
  std::vector<std::size_t> steps;
  for (const Drawn& d : f.renderer.drawn) steps.push_back(d.step);
  EXPECT_EQ(steps, (std::vector<std::size_t>{0, 0, 0, 0, 1, 1, 1, 1}));
  ASSERT_EQ(client->frames.size(), 2u);
  EXPECT_EQ(client->frames[1].step, 1u);
}

TEST(FrameSchedulerTest, SessionsAreServedRoundRobin) {
  Fixture f;
  auto a = f.session(), b = f.session(), c = f.session();
  for (auto* s : {&a, &b, &c}) f.scheduler.submit(s->first, f.dataset, Fixture::view(double(s->first)), 1);
  ASSERT_TRUE(f.scheduler.serveOne(f.renderer));  // a
  // a asks again at once: b and c come first.
  f.scheduler.submit(a.first, f.dataset, Fixture::view(10.0 + double(a.first)), 2);
  f.drain();
  std::vector<double> order;
  for (const Drawn& d : f.renderer.drawn) order.push_back(d.cameraX);
  EXPECT_EQ(order, (std::vector<double>{double(a.first), double(b.first), double(c.first), 10.0 + double(a.first)}));
}

TEST(FrameSchedulerTest, ASessionWithTwoFramesEncodingWaitsForOne) {
  Fixture f;
  auto [id, client] = f.session();
  f.scheduler.submit(id, f.dataset, Fixture::view(1.0), 1);
  ASSERT_TRUE(f.scheduler.serveOne(f.renderer));
  f.scheduler.submit(id, f.dataset, Fixture::view(2.0), 2);
  ASSERT_TRUE(f.scheduler.serveOne(f.renderer));
  f.scheduler.submit(id, f.dataset, Fixture::view(3.0), 3);
  EXPECT_FALSE(f.scheduler.serveOne(f.renderer)) << "a third frame in flight";
  // Another session is not held up by it.
  auto [other, otherClient] = f.session();
  f.scheduler.submit(other, f.dataset, Fixture::view(9.0), 9);
  EXPECT_TRUE(f.scheduler.serveOne(f.renderer));
  const std::uint64_t before = f.scheduler.workEpoch();
  f.encoder.complete(0);
  EXPECT_NE(f.scheduler.workEpoch(), before) << "a finished encode wakes the render thread";
  EXPECT_TRUE(f.scheduler.serveOne(f.renderer));
  EXPECT_EQ(f.renderer.drawn.back().cameraX, 3.0);
}

TEST(FrameSchedulerTest, AnUnchangedSceneGetsTheLastFrameAgainAndAChangeRendersAnew) {
  Fixture f;
  auto [id, client] = f.session();
  ViewState v = Fixture::view(1.0);
  f.scheduler.submit(id, f.dataset, v, 1);
  f.drain();
  f.scheduler.submit(id, f.dataset, v, 2);
  f.drain();
  ASSERT_EQ(client->frames.size(), 2u);
  EXPECT_TRUE(client->frames[1].reused);
  EXPECT_EQ(client->frames[1].requestId, 2);
  EXPECT_EQ(f.renderer.drawn.size(), 1u);
  // Any change of scene, field, encoding or dataset renders.
  ViewState tf = v;
  tf.scene.transfer.opacity.push_back({1.0, 0.5});
  ViewState quality = v;
  quality.encode.quality = 50;
  for (const ViewState& changed : {tf, quality}) {
    f.scheduler.submit(id, f.dataset, changed, 3);
    f.drain();
  }
  f.scheduler.submit(id, makeDataset(2), v, 4);
  f.drain();
  EXPECT_EQ(f.renderer.drawn.size(), 4u);
  EXPECT_EQ(f.scheduler.counters().reused, 1u);
  EXPECT_EQ(f.scheduler.counters().rendered, 4u);
}

TEST(FrameSchedulerTest, AFrameEncodedAfterANewerOneIsDropped) {
  Fixture f;
  auto [id, client] = f.session();
  f.scheduler.submit(id, f.dataset, Fixture::view(1.0), 1);
  ASSERT_TRUE(f.scheduler.serveOne(f.renderer));
  f.scheduler.submit(id, f.dataset, Fixture::view(2.0), 2);
  ASSERT_TRUE(f.scheduler.serveOne(f.renderer));
  f.encoder.complete(1);
  f.encoder.complete(0);
  ASSERT_EQ(client->frames.size(), 1u);
  EXPECT_EQ(client->frames[0].requestId, 2);
  EXPECT_EQ(f.metrics.framesDropped.load(), 1u);
  // The delivered frame is what an unchanged request reuses, not the dropped one.
  f.scheduler.submit(id, f.dataset, Fixture::view(2.0), 3);
  f.drain();
  ASSERT_EQ(client->frames.size(), 2u);
  EXPECT_TRUE(client->frames[1].reused);
}

TEST(FrameSchedulerTest, AStepBeingReadWaitsAndAFailedStepIsReported) {
  Fixture f;
  f.steps.released.erase(5);
  auto [id, client] = f.session();
  f.scheduler.submit(id, f.dataset, Fixture::view(0.0, 5), 1);
  EXPECT_TRUE(f.scheduler.serveOne(f.renderer)) << "served: put back until the read is in";
  EXPECT_FALSE(f.scheduler.serveOne(f.renderer)) << "waits for its step";
  EXPECT_TRUE(f.renderer.drawn.empty());
  f.steps.release(5);
  EXPECT_EQ(f.drain(), 1);
  ASSERT_EQ(client->frames.size(), 1u);
  EXPECT_EQ(client->frames[0].step, 5u);

  f.steps.failures[6] = "step file missing";
  f.scheduler.submit(id, f.dataset, Fixture::view(0.0, 6), 2);
  f.drain();
  ASSERT_EQ(client->failures.size(), 1u);
  EXPECT_EQ(client->failures[0], "step 6: step file missing");
  EXPECT_EQ(f.renderer.drawn.size(), 1u);
  // A render error reaches the client too, and the session goes on.
  f.renderer.failNext = true;
  f.scheduler.submit(id, f.dataset, Fixture::view(0.0, 7), 3);
  f.drain();
  ASSERT_EQ(client->failures.size(), 2u);
  EXPECT_EQ(client->failures[1], "the GPU fell over");
}

TEST(FrameSchedulerTest, PlaybackAdvancesOnThePeriodReadsAheadAndEndsAfterItsLastFrame) {
  Fixture f;
  auto [id, client] = f.session();
  PlayRequest p;
  p.fps = 10.0;
  p.first = 1;
  p.last = 3;
  p.loop = false;
  f.scheduler.play(id, f.dataset, Fixture::view(0.0, 0), p, 7);
  std::optional<TimePoint> due;
  ASSERT_TRUE(f.scheduler.serveOne(f.renderer, &due));  // step 1 (0 is outside the range)
  f.encoder.completeAll();
  ASSERT_FALSE(f.steps.ahead.empty());
  EXPECT_EQ(f.steps.ahead.front(), (std::vector<std::size_t>{2, 3})) << "read ahead to the last step, no further";
  EXPECT_FALSE(f.scheduler.serveOne(f.renderer, &due));
  ASSERT_TRUE(due);
  EXPECT_EQ(*due - f.clock.now, 100ms);
  f.clock.advance(99ms);
  EXPECT_FALSE(f.scheduler.serveOne(f.renderer));
  f.clock.advance(1ms);
  EXPECT_EQ(f.drain(), 1);
  f.clock.advance(100ms);
  EXPECT_EQ(f.drain(), 1);
  f.clock.advance(100ms);
  EXPECT_EQ(f.drain(), 0) << "no frame after the last step";
  std::vector<std::size_t> played;
  for (const Received& r : client->frames) {
    played.push_back(r.step);
    EXPECT_TRUE(r.playing);
    EXPECT_EQ(r.requestId, 7);
  }
  EXPECT_EQ(played, (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_EQ(client->events.back(), "stopped at 3") << "the end comes after the last frame";
  EXPECT_EQ(client->events[client->events.size() - 2], "frame 3");
  EXPECT_FALSE(f.scheduler.pause(id)) << "no longer playing";
}

TEST(FrameSchedulerTest, ALateFrameDoesNotMakeTheNextOnesComeInABurst) {
  Fixture f;
  auto [id, client] = f.session();
  PlayRequest p;
  p.fps = 10.0;
  p.last = 7;
  f.scheduler.play(id, f.dataset, Fixture::view(), p, 1);
  EXPECT_EQ(f.drain(), 1);
  f.clock.advance(1s);  // the render thread was busy for ten periods
  // The late step and the one after it (due at once: playback as fast as frames render), not
  // the ten missed ones; then the period again.
  EXPECT_EQ(f.drain(), 2);
  std::optional<TimePoint> due;
  EXPECT_FALSE(f.scheduler.serveOne(f.renderer, &due));
  ASSERT_TRUE(due);
  EXPECT_EQ(*due - f.clock.now, 100ms);
  EXPECT_EQ(client->frames.size(), 3u);
}

TEST(FrameSchedulerTest, ACameraChangeDuringPlaybackAppliesToTheNextPlayedStep) {
  Fixture f;
  auto [id, client] = f.session();
  PlayRequest p;
  p.fps = 4.0;
  p.last = 7;
  f.scheduler.play(id, f.dataset, Fixture::view(1.0, 0), p, 1);
  f.drain();                                                    // step 0
  f.scheduler.submit(id, f.dataset, Fixture::view(2.0, 6), 2);  // asks for step 6: playback owns the step
  f.drain();
  EXPECT_EQ(f.renderer.drawn.back().step, 1u);
  EXPECT_EQ(f.renderer.drawn.back().cameraX, 2.0);
  // The tick's step 1 is the frame just rendered with that camera: sent again, not rendered.
  f.clock.advance(250ms);
  f.drain();
  EXPECT_EQ(f.renderer.drawn.size(), 2u);
  ASSERT_EQ(client->frames.size(), 3u);
  EXPECT_TRUE(client->frames[2].reused);
  EXPECT_TRUE(client->frames[2].playing);
  f.clock.advance(250ms);
  f.drain();
  EXPECT_EQ(f.renderer.drawn.back().step, 2u);
  EXPECT_EQ(f.renderer.drawn.back().cameraX, 2.0);
  ASSERT_EQ(f.scheduler.pause(id), std::optional<std::size_t>(3));
}

TEST(FrameSchedulerTest, ALoopingPlaybackWrapsAroundAndPlaysTheStride) {
  Fixture f;
  auto [id, client] = f.session();
  PlayRequest p;
  p.fps = 1.0;
  p.first = 2;
  p.last = 7;
  p.stride = 2;
  f.scheduler.play(id, f.dataset, Fixture::view(0.0, 2), p, 1);
  for (int n = 0; n < 5; ++n) {
    f.drain();
    f.clock.advance(1s);
  }
  std::vector<std::size_t> played;
  for (const Received& r : client->frames) played.push_back(r.step);
  EXPECT_EQ(played, (std::vector<std::size_t>{2, 4, 6, 2, 4}));
  // Read-ahead follows the stride and wraps, and stops where the progression comes back.
  ASSERT_GE(f.steps.ahead.size(), 3u);
  EXPECT_EQ(f.steps.ahead[0], (std::vector<std::size_t>{4, 6}));
  EXPECT_EQ(f.steps.ahead[2], (std::vector<std::size_t>{2, 4}));
  // A camera request (not a played step) reads nothing ahead.
  const std::size_t before = f.steps.ahead.size();
  f.scheduler.pause(id);
  f.scheduler.submit(id, f.dataset, Fixture::view(5.0, 3), 2);
  f.drain();
  EXPECT_EQ(f.steps.ahead.size(), before);
}

TEST(FrameSchedulerTest, AClosedSessionsFrameStillEncodingGoesNowhere) {
  Fixture f;
  auto [id, client] = f.session();
  f.scheduler.submit(id, f.dataset, Fixture::view(1.0), 1);
  ASSERT_TRUE(f.scheduler.serveOne(f.renderer));
  f.scheduler.removeSession(id);
  client.reset();
  f.encoder.completeAll();  // no client to tell: nothing happens
  f.scheduler.submit(id, f.dataset, Fixture::view(2.0), 2);
  EXPECT_FALSE(f.scheduler.serveOne(f.renderer)) << "a request for a closed session is ignored";
}

TEST(FrameSchedulerTest, StopWakesTheRenderThreadsWait) {
  Fixture f;
  const std::uint64_t seen = f.scheduler.workEpoch();
  f.scheduler.stop();
  EXPECT_TRUE(f.scheduler.stopped());
  // Returns at once (the cap would be an hour).
  f.scheduler.waitForWork(seen, std::nullopt, std::chrono::hours(1));
}

TEST(FrameSchedulerTest, StepsComeInTheScenesPrecisionAndFramesCarryTheirQuantisationBound) {
  Fixture f;
  auto [id, client] = f.session();
  const std::vector<std::pair<ScalarFormat, double>> cases{
      {ScalarFormat::Float32, 0.0}, {ScalarFormat::Unorm16, 0.5 / 65535.0}, {ScalarFormat::Unorm8, 0.5 / 255.0}};
  for (const auto& [format, bound] : cases) {
    ViewState v = Fixture::view();
    v.scene.scalarPrecision = format;
    f.scheduler.submit(id, f.dataset, v, 1);
    f.drain();
    EXPECT_EQ(f.steps.formats.back(), format);
    ASSERT_FALSE(client->frames.empty());
    EXPECT_FLOAT_EQ(client->frames.back().scalarError, float(bound)) << toString(format);
    EXPECT_FALSE(client->frames.back().reused) << "another precision is another scene";
  }
  // Resampled mode resamples float values: its steps are float32 whatever the scene says.
  ViewState r = Fixture::view();
  r.scene.mode = render::RenderMode::Resampled;
  r.scene.scalarPrecision = ScalarFormat::Unorm8;
  f.scheduler.submit(id, f.dataset, r, 2);
  f.drain();
  EXPECT_EQ(f.steps.formats.back(), ScalarFormat::Float32);
  EXPECT_EQ(client->frames.back().scalarError, 0.0f);
}

// The GPU volume cache's order: least recently used first out, the newest always kept.
TEST(ByteBudgetLruTest, EvictsTheLeastRecentlyUsedAndKeepsTheNewest) {
  ByteBudgetLru<int> lru(100);
  EXPECT_EQ(lru.insert(1, std::make_unique<int>(1), 60), 0u);
  EXPECT_EQ(lru.insert(2, std::make_unique<int>(2), 30), 0u);
  ASSERT_NE(lru.find(1), nullptr);  // 1 is now the most recent
  EXPECT_EQ(lru.insert(3, std::make_unique<int>(3), 30), 1u);
  EXPECT_TRUE(lru.contains(1));
  EXPECT_FALSE(lru.contains(2));
  EXPECT_TRUE(lru.contains(3));
  EXPECT_EQ(lru.bytes(), 90u);
  EXPECT_EQ(lru.insert(4, std::make_unique<int>(4), 500), 2u) << "alone over budget, the newest stays";
  EXPECT_EQ(lru.size(), 1u);
  EXPECT_EQ(*lru.find(4), 4);
  EXPECT_EQ(lru.find(1), nullptr);
  EXPECT_EQ(lru.insert(4, std::make_unique<int>(5), 10), 0u) << "replaces the same key";
  EXPECT_EQ(lru.bytes(), 10u);
}

}  // namespace
}  // namespace warpvis::daemon

namespace warpvis::daemon {
namespace {

TEST(ClientSafeMessageTest, ServerPathsBecomeTheNamesAClientKnows) {
  EXPECT_EQ(clientSafeMessage("/srv/data/run1/q.00002.f32: no such file; /srv/data/run1/q.00003.f32 too", "/srv/data",
                              "/home/u/.cache/warpvis/warps"),
            "run1/q.00002.f32: no such file; run1/q.00003.f32 too");
  EXPECT_EQ(clientSafeMessage("/home/u/.cache/warpvis/warps/ab12.warp: checksum", "/srv/data",
                              "/home/u/.cache/warpvis/warps"),
            "<warp cache>/ab12.warp: checksum");
  EXPECT_EQ(clientSafeMessage("/srv/database/x: bad", "/srv/data", ""), "/srv/database/x: bad") << "a prefix of a name";
  EXPECT_EQ(clientSafeMessage("/a/b", "/", ""), "/a/b");
}

// ---------------------------------------------------------------------------------------------
// Video sessions: one stream, every encoded packet delivered, keyframes where a decoder needs one.

ViewState videoView(double cameraX, ImageEncoding codec = ImageEncoding::H264) {
  ViewState v = Fixture::view(cameraX);
  v.encode.format = codec;
  return v;
}

struct VideoFixture : Fixture {
  VideoFixture() { renderer.pictureSide = 64; }
};

// Decodes every frame the client got in order, from a decoder that started with the first:
// each video frame must decode to the picture drawn for it — the next one drawn, or the one
// before again (an unchanged scene is encoded again, not drawn) — within 30 dB.
void expectEveryFrameDecodes(const RecordingClient& client, const std::vector<image::Image>& pictures,
                             ImageEncoding codec) {
  auto decoder = encode::VideoDecoder::open(codec);
  ASSERT_TRUE(decoder);
  std::size_t next = 0;  // the next picture not yet matched
  for (std::size_t k = 0; k < client.headers.size(); ++k) {
    const protocol::FrameHeader& h = client.headers[k];
    if (h.still) continue;
    ASSERT_EQ(h.encoding, codec) << "frame " << k;
    auto back = (*decoder)->decode(client.payloads[k], h.width, h.height);
    ASSERT_TRUE(back) << "frame " << k << ": " << back.error().message;
    auto quality = [&](std::size_t p) { return image::compareImages(*back, pictures.at(p))->psnr; };
    if (next < pictures.size() && quality(next) >= 30.0) {
      ++next;
    } else {
      ASSERT_GT(next, 0u) << "frame " << k;
      EXPECT_GE(quality(next - 1), 30.0) << "frame " << k << " is neither the next picture nor the last again";
    }
  }
  EXPECT_EQ(next, pictures.size()) << "a picture drawn never reached the client";
}

TEST(FrameSchedulerVideoTest, FramesAreOneStreamThatDecodesInOrder) {
  for (ImageEncoding codec : {ImageEncoding::H264, ImageEncoding::Vp9}) {
    VideoFixture f;
    auto [id, client] = f.session();
    for (int n = 0; n < 6; ++n) {
      f.scheduler.submit(id, f.dataset, videoView(10.0 + 6 * n, codec), n);
      f.drain();
    }
    ASSERT_EQ(client->headers.size(), 6u);
    for (std::size_t k = 0; k < 6; ++k) {
      EXPECT_EQ(client->headers[k].keyframe, k == 0) << toString(codec) << " frame " << k;
      EXPECT_EQ(client->frames[k].requestId, std::int64_t(k));
    }
    expectEveryFrameDecodes(*client, f.renderer.pictures, codec);
    EXPECT_EQ(f.scheduler.counters().keyframes, 1u);
  }
}

// A slow socket: frames not yet written hold the next render back (latest wins before
// rendering), and no encoded frame is dropped — what the client receives decodes frame by frame.
TEST(FrameSchedulerVideoTest, ASlowSocketRendersFewerFramesAndDropsNoneEncoded) {
  VideoFixture f;
  auto [id, client] = f.session();
  client->holdVideo = true;
  f.scheduler.submit(id, f.dataset, videoView(10), 1);
  f.drain();
  f.scheduler.submit(id, f.dataset, videoView(14), 2);
  f.drain();
  ASSERT_EQ(client->headers.size(), 2u);  // two in flight: the per-session limit
  for (int n = 3; n <= 9; ++n) f.scheduler.submit(id, f.dataset, videoView(10 + 4 * n), n);
  EXPECT_EQ(f.drain(), 0) << "rendered while two frames wait for the socket";
  client->write();
  EXPECT_EQ(f.drain(), 1);
  ASSERT_EQ(client->headers.size(), 3u);
  EXPECT_EQ(client->frames[2].requestId, 9);  // the newest view; 3..8 were never rendered
  EXPECT_EQ(f.scheduler.counters().coalesced, 6u);
  EXPECT_EQ(f.metrics.framesDropped.load(), 0u);
  expectEveryFrameDecodes(*client, f.renderer.pictures, ImageEncoding::H264);
}

TEST(FrameSchedulerVideoTest, KeyframesOnRequestAndOnANewDataset) {
  VideoFixture f;
  auto [id, client] = f.session();
  f.scheduler.submit(id, f.dataset, videoView(10), 1);
  f.drain();
  f.scheduler.submit(id, f.dataset, videoView(20), 2);
  f.drain();
  // Asked for: the unchanged scene's picture again, as a keyframe a fresh decoder starts from.
  f.scheduler.requestKeyframe(id);
  f.scheduler.submit(id, f.dataset, videoView(20), 3);
  f.drain();
  ASSERT_EQ(client->headers.size(), 3u);
  EXPECT_FALSE(client->headers[1].keyframe);
  EXPECT_TRUE(client->headers[2].keyframe);
  EXPECT_EQ(f.renderer.pictures.size(), 2u) << "an unchanged scene is encoded again, not rendered";
  auto fresh = encode::VideoDecoder::open(ImageEncoding::H264);
  ASSERT_TRUE(fresh);
  auto again = (*fresh)->decode(client->payloads[2]);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_GE(image::compareImages(*again, f.renderer.pictures[1])->psnr, 30.0);
  // Another dataset: its first frame is a keyframe.
  f.scheduler.submit(id, makeDataset(2), videoView(30), 4);
  f.drain();
  ASSERT_EQ(client->headers.size(), 4u);
  EXPECT_TRUE(client->headers[3].keyframe);
  EXPECT_EQ(f.scheduler.counters().keyframes, 3u);
  EXPECT_EQ(f.metrics.videoKeyframes.load(), 3u);
}

// Once frames stop, the last one comes again as a JPEG still (q90, full chroma) under its
// request's id; not while playing, and not when the view asks for none.
TEST(FrameSchedulerVideoTest, AStillFollowsOnceFramesStop) {
  VideoFixture f;
  auto [id, client] = f.session();
  f.scheduler.submit(id, f.dataset, videoView(20), 7);
  f.drain();
  ASSERT_EQ(client->headers.size(), 1u);
  std::optional<TimePoint> due;
  EXPECT_FALSE(f.scheduler.serveOne(f.renderer, &due));
  ASSERT_TRUE(due);
  EXPECT_EQ(*due, f.clock.now + SchedulerOptions{}.stillAfter);
  f.clock.advance(SchedulerOptions{}.stillAfter - 1ms);
  EXPECT_EQ(f.drain(), 0);
  f.clock.advance(1ms);
  EXPECT_EQ(f.drain(), 1);
  ASSERT_EQ(client->headers.size(), 2u);
  const protocol::FrameHeader& still = client->headers[1];
  EXPECT_TRUE(still.still);
  EXPECT_EQ(still.encoding, ImageEncoding::Jpeg);
  EXPECT_EQ(still.requestId, 7);
  EXPECT_GT(still.sequence, client->headers[0].sequence);
  auto jpeg = encode::decodeJpeg(client->payloads[1]);
  ASSERT_TRUE(jpeg);
  EXPECT_GE(image::compareImages(*jpeg, f.renderer.pictures[0])->psnr, 38.0);  // q90 4:4:4
  EXPECT_EQ(f.renderer.pictures.size(), 1u) << "the still is the frame encoded again, not rendered";
  f.clock.advance(10s);
  EXPECT_EQ(f.drain(), 0) << "one still per frame";
  EXPECT_EQ(f.scheduler.counters().stills, 1u);
  EXPECT_EQ(f.metrics.videoStills.load(), 1u);

  // Playback: no still between played frames; the last one gets its still after the pause.
  PlayRequest play;
  play.fps = 1.0;  // slower than stillAfter: a still between frames would come if allowed
  play.last = 7;
  f.scheduler.play(id, f.dataset, videoView(20), play, 8);
  f.drain();
  f.clock.advance(900ms);
  EXPECT_EQ(f.drain(), 0);
  f.clock.advance(100ms);
  EXPECT_EQ(f.drain(), 1);
  const std::size_t played = client->headers.size();
  for (std::size_t k = 2; k < played; ++k) EXPECT_FALSE(client->headers[k].still) << "frame " << k;
  f.scheduler.pause(id);
  f.clock.advance(SchedulerOptions{}.stillAfter);
  EXPECT_EQ(f.drain(), 1);
  ASSERT_EQ(client->headers.size(), played + 1);
  EXPECT_TRUE(client->headers.back().still);

  // still: none
  ViewState none = videoView(40);
  none.encode.video.still.reset();
  f.scheduler.submit(id, f.dataset, none, 9);
  f.drain();
  f.clock.advance(10s);
  EXPECT_EQ(f.drain(), 0);
  EXPECT_FALSE(client->headers.back().still);
  expectEveryFrameDecodes(*client, f.renderer.pictures, ImageEncoding::H264);
}

}  // namespace
}  // namespace warpvis::daemon
