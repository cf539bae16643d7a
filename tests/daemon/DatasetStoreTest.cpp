// Opens nobody waits for any more (DatasetStore::open's tickets): dropping the last ticket stops
// the warp build within a task and frees the builder for the next open; another holder keeps it
// running; an open abandoned while queued never starts; cancelOpens (shutdown) stops them all.
// No GPU: the store reads and builds warps only.

#include <warpvis/daemon/DatasetStore.h>
#include <warpvis/grid/DemoDataset.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/grid/ZonePiece.h>
#include <warpvis/stream/MovingShell.h>

#include "TempDir.h"

#include <gtest/gtest.h>

#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <future>
#include <mutex>
#include <thread>

namespace warpvis::daemon {
namespace {

struct Fixture {
  test::TempDir dir;
  Metrics metrics;
  std::unique_ptr<DatasetStore> store;
  explicit Fixture(int steps = 1, StoreOptions o = {}) {  // default: no warp cache, every open builds
    grid::DemoParams p;
    p.dims = {24, 20, 16};
    p.steps = steps;
    EXPECT_TRUE(grid::ensureDemoDataset(dir.path() / "data" / "shell", p));
    auto c = catalog::Catalog::scan(dir.path() / "data");
    EXPECT_TRUE(c) << (c ? "" : c.error().message);
    store = std::make_unique<DatasetStore>(std::move(*c), o, render::SceneLimits{}, metrics);
  }
  std::shared_ptr<const OpenedDataset> openNow() {
    std::promise<Result<std::shared_ptr<const OpenedDataset>>> done;
    auto ticket = store->open(
        name(), WarpRequest{16 * 16 * 16, warp::Method::Trilinear}, [](const protocol::Progress&) {},
        [&](Result<std::shared_ptr<const OpenedDataset>> r) { done.set_value(std::move(r)); });
    auto r = done.get_future().get();
    EXPECT_TRUE(r) << (r ? "" : r.error().message);
    return r ? *r : nullptr;
  }
  // Returns once the reader thread has done everything queued before this call (it is FIFO).
  void drainReader() {
    std::promise<void> done;
    store->onReader([&] { done.set_value(); });
    done.get_future().wait();
  }
  std::string name() const { return store->catalog().entries().front().name; }
};

using Opened = Result<std::shared_ptr<const OpenedDataset>>;

// A warp build big enough to have many tasks (2 cores: each a small share).
constexpr WarpRequest kBig{std::int64_t{160} * 160 * 160, warp::Method::Trilinear};
constexpr WarpRequest kSmall{std::int64_t{16} * 16 * 16, warp::Method::Trilinear};

bool buildingWarp(const protocol::Progress& p) {
  return p.stage == "warp" && p.message.rfind("warp ", 0) == 0;
}

TEST(DatasetStoreTest, DroppingTheLastTicketStopsTheBuildAndFreesTheBuilder) {
  Fixture f;
  std::mutex gate;  // held until the ticket is stored, so the progress callback finds it
  DatasetStore::OpenTicket ticket;
  double furthest = 0.0;
  std::promise<Opened> done;
  {
    std::lock_guard hold(gate);
    ticket = f.store->open(
        f.name(), kBig,
        [&](const protocol::Progress& p) {
          if (!buildingWarp(p)) return;
          furthest = std::max(furthest, p.fraction);
          std::lock_guard g(gate);
          ticket.reset();  // the session closed while its warp builds
        },
        [&](Opened r) { done.set_value(std::move(r)); });
  }
  Opened r = done.get_future().get();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::Cancelled) << r.error().message;
  EXPECT_LT(furthest, 0.5) << "the build went on after its ticket was dropped";
  EXPECT_EQ(f.metrics.warpBuildsCancelled.load(), 1u);
  // The builder is free: the next open is served, in full.
  std::promise<Opened> next;
  auto t2 = f.store->open(
      f.name(), kSmall, [](const protocol::Progress&) {}, [&](Opened o) { next.set_value(std::move(o)); });
  Opened o = next.get_future().get();
  ASSERT_TRUE(o) << o.error().message;
  EXPECT_FALSE((*o)->warps.empty());
}

// Read-ahead (the scheduler's hint during playback) stays within half the step cache: the k-th
// step ahead is read only while k steps fit there, so it never evicts what it read before it
// is shown; steps cached or being read are not read again.
TEST(DatasetStoreTest, ReadAheadStaysWithinHalfTheStepCache) {
  const std::size_t floatStep = 24 * 20 * 16 * sizeof(float);
  StoreOptions o;
  o.stepCacheBytes = 5 * floatStep;  // half: 2.5 float32 steps, 10 unorm8 steps
  Fixture f(6, o);
  auto ds = f.openNow();
  ASSERT_TRUE(ds);
  f.store->readAhead(ds, 0, {1, 2, 3}, {0}, ScalarFormat::Float32);
  f.drainReader();
  EXPECT_EQ(f.metrics.stepReads.load(), 2u) << "steps 1 and 2 fit in half the cache, 3 would not";
  // Asked again: 1 and 2 are in, 3 is still beyond the window.
  f.store->readAhead(ds, 0, {1, 2, 3}, {0}, ScalarFormat::Float32);
  f.drainReader();
  EXPECT_EQ(f.metrics.stepReads.load(), 2u);
  auto in = f.store->fetch(ds, 0, 2, {0}, ScalarFormat::Float32, nullptr);
  ASSERT_TRUE(in.ready()) << "a step read ahead is served from the cache";
  EXPECT_EQ(in.step->step, 2u);
  EXPECT_EQ(in.step->bytes.size(), floatStep);
  // A quarter of the bytes: four times the steps ahead.
  f.store->readAhead(ds, 0, {1, 2, 3, 4, 5}, {0}, ScalarFormat::Unorm8);
  f.drainReader();
  EXPECT_EQ(f.metrics.stepReads.load(), 7u);
  auto q = f.store->fetch(ds, 0, 5, {0}, ScalarFormat::Unorm8, nullptr);
  ASSERT_TRUE(q.ready());
  EXPECT_EQ(q.step->bytes.size(), floatStep / 4);
  EXPECT_GT(q.step->error.bound, 0.0);
  EXPECT_LE(f.store->cachedStepBytes(), o.stepCacheBytes);
}

// A step somebody waits for (a scrub, the first frame) is read before the read-ahead queued
// earlier: it does not wait behind the steps playback would have shown next.
TEST(DatasetStoreTest, AWaitedForStepIsReadBeforeQueuedReadAhead) {
  Fixture f(6);
  auto ds = f.openNow();
  ASSERT_TRUE(ds);
  std::promise<void> release;
  std::shared_future<void> gate = release.get_future().share();
  f.store->onReader([gate] { gate.wait(); });  // the reader is busy while the reads queue up
  f.store->readAhead(ds, 0, {1, 2, 3}, {0}, ScalarFormat::Float32);
  std::promise<std::uint64_t> readsWhenIn;
  auto first =
      f.store->fetch(ds, 0, 5, {0}, ScalarFormat::Float32, [&] { readsWhenIn.set_value(f.metrics.stepReads.load()); });
  EXPECT_FALSE(first.ready());
  release.set_value();
  EXPECT_EQ(readsWhenIn.get_future().get(), 1u) << "step 5 was read first";
  f.drainReader();
  EXPECT_EQ(f.metrics.stepReads.load(), 4u) << "then the read-ahead";
  EXPECT_TRUE(f.store->fetch(ds, 0, 5, {0}, ScalarFormat::Float32, nullptr).ready());
}

TEST(DatasetStoreTest, AnotherHolderKeepsTheBuildGoing) {
  Fixture f;
  std::mutex gate;
  DatasetStore::OpenTicket first, second;
  std::promise<Opened> a, b;
  {
    std::lock_guard hold(gate);
    first = f.store->open(
        f.name(), kSmall,
        [&](const protocol::Progress& p) {
          if (!buildingWarp(p)) return;
          std::lock_guard g(gate);
          first.reset();  // one session leaves; the other still waits for the same warp
        },
        [&](Opened r) { a.set_value(std::move(r)); });
    second = f.store->open(
        f.name(), kSmall, [](const protocol::Progress&) {}, [&](Opened r) { b.set_value(std::move(r)); });
  }
  Opened ra = a.get_future().get(), rb = b.get_future().get();
  ASSERT_TRUE(ra) << ra.error().message;
  ASSERT_TRUE(rb) << rb.error().message;
  EXPECT_EQ((*ra)->id, (*rb)->id) << "the second open reuses the first's dataset";
  EXPECT_EQ(f.metrics.warpBuildsCancelled.load(), 0u);
}

TEST(DatasetStoreTest, AnOpenAbandonedInTheQueueNeverStarts) {
  Fixture f;
  std::mutex gate;
  std::promise<Opened> a, b;
  bool queuedSawProgress = false;
  DatasetStore::OpenTicket running, queued;
  {
    std::lock_guard hold(gate);
    running = f.store->open(
        f.name(), kSmall,
        [&](const protocol::Progress&) { std::lock_guard g(gate); },  // waits until the second is dropped
        [&](Opened r) { a.set_value(std::move(r)); });
    queued = f.store->open(
        f.name(), WarpRequest{kSmall.voxels * 2, warp::Method::Trilinear},
        [&](const protocol::Progress&) { queuedSawProgress = true; }, [&](Opened r) { b.set_value(std::move(r)); });
    queued.reset();  // the session asked for something else before this one started
  }
  ASSERT_TRUE(a.get_future().get());
  Opened rb = b.get_future().get();
  ASSERT_FALSE(rb);
  EXPECT_EQ(rb.error().code, ErrorCode::Cancelled);
  EXPECT_FALSE(queuedSawProgress) << "an abandoned open must not read or build";
}

TEST(DatasetStoreTest, CancelOpensStopsEveryBuildAndEveryLaterOpen) {
  Fixture f;
  std::promise<Opened> a, b;
  auto t = f.store->open(
      f.name(), kBig,
      [&](const protocol::Progress& p) {
        if (buildingWarp(p)) f.store->cancelOpens();  // a shutdown while the warp builds
      },
      [&](Opened r) { a.set_value(std::move(r)); });
  Opened ra = a.get_future().get();
  ASSERT_FALSE(ra);
  EXPECT_EQ(ra.error().code, ErrorCode::Cancelled);
  auto later = f.store->open(
      f.name(), kSmall, [](const protocol::Progress&) {}, [&](Opened r) { b.set_value(std::move(r)); });
  Opened rb = b.get_future().get();
  ASSERT_FALSE(rb);
  EXPECT_EQ(rb.error().code, ErrorCode::Cancelled);
  f.store->stop();
}

}  // namespace
}  // namespace warpvis::daemon

namespace warpvis::daemon {
namespace {

// A moving grid in the store: a .p3d of 6 steps with a grid file each, the grid of step 3 a copy
// of step 1's (a periodic motion coming back). No GPU: generations are grids and warps.
struct MovingFixture {
  test::TempDir dir;
  Metrics metrics;
  std::unique_ptr<DatasetStore> store;
  std::shared_ptr<const OpenedDataset> ds;
  explicit MovingFixture(StoreOptions o = {}) {
    stream::MovingShellParams p;
    p.shell.dims = {20, 16, 12};
    p.steps = 6;
    auto written = stream::writeMovingShellPlot3d(dir.path() / "data" / "moving", "shell", p);
    EXPECT_TRUE(written) << (written ? "" : written.error().message);
    std::filesystem::copy_file(dir.path() / "data" / "moving" / "shell-grid1.xyz",
                               dir.path() / "data" / "moving" / "shell-grid3.xyz",
                               std::filesystem::copy_options::overwrite_existing);
    auto c = catalog::Catalog::scan(dir.path() / "data");
    EXPECT_TRUE(c) << (c ? "" : c.error().message);
    store = std::make_unique<DatasetStore>(std::move(*c), o, render::SceneLimits{}, metrics);
    std::promise<Result<std::shared_ptr<const OpenedDataset>>> done;
    auto ticket = store->open(
        "moving/shell", kSmall, [](const protocol::Progress&) {},
        [&](Result<std::shared_ptr<const OpenedDataset>> r) { done.set_value(std::move(r)); });
    auto r = done.get_future().get();
    EXPECT_TRUE(r) << (r ? "" : r.error().message);
    if (r) ds = *r;
  }
  // The step with its generation, waiting for the reads and builds it queues (each `ready`
  // call is a chance to be in; no timing involved).
  StepFetch fetchWhenIn(std::size_t step) {
    // Shared with the callbacks: a read or build still queued when this returns calls it later.
    struct Calls {
      std::mutex m;
      std::condition_variable cv;
      std::uint64_t n = 0;
    };
    auto calls = std::make_shared<Calls>();
    for (;;) {
      std::uint64_t seen;
      {
        std::lock_guard g(calls->m);
        seen = calls->n;
      }
      StepFetch f = store->fetch(ds, 0, step, {0}, ScalarFormat::Float32, [calls] {
        std::lock_guard g(calls->m);
        ++calls->n;
        calls->cv.notify_all();
      });
      if (f.ready() || f.error) return f;
      std::unique_lock lock(calls->m);
      calls->cv.wait(lock, [&] { return calls->n != seen; });
    }
  }
};

TEST(DatasetStoreTest, AMovingGridsStepComesWithItsOwnGenerationBuiltOnce) {
  MovingFixture f;
  ASSERT_TRUE(f.ds);
  ASSERT_TRUE(f.ds->firstGrid);
  StepFetch s1 = f.fetchWhenIn(1);
  ASSERT_TRUE(s1.ready()) << (s1.error ? s1.error->message : "");
  ASSERT_TRUE(s1.grid);
  EXPECT_EQ(s1.grid->generation, 1u);
  auto own = f.ds->data->readGrid(1);
  ASSERT_TRUE(own);
  EXPECT_EQ(s1.grid->zones[0]->coords(), (*own)[0].coords());
  EXPECT_NE(s1.grid->zones[0]->coords(), f.ds->zones[0]->coords());
  EXPECT_EQ(s1.grid->warps[0].warp->res.toString(), f.ds->warps[0].warp->res.toString())
      << "every generation at generation 0's resolution";
  EXPECT_GT(s1.grid->buildSeconds, 0.0);
  EXPECT_EQ(f.metrics.gridBuilds.load(), 1u);
  // Step 0 is the open's generation: nothing built.
  StepFetch s0 = f.fetchWhenIn(0);
  ASSERT_TRUE(s0.ready());
  EXPECT_EQ(s0.grid, f.ds->firstGrid);
  EXPECT_EQ(f.metrics.gridBuilds.load(), 1u);

  // Step 3's grid is step 1's again (another file, the same nodes): its warps, not a build.
  StepFetch s3 = f.fetchWhenIn(3);
  ASSERT_TRUE(s3.ready());
  EXPECT_EQ(s3.grid->generation, 3u);
  EXPECT_TRUE(s3.grid->reused);
  EXPECT_EQ(s3.grid->warps[0].warp, s1.grid->warps[0].warp);
  EXPECT_EQ(f.metrics.gridBuilds.load(), 1u);
  EXPECT_EQ(f.metrics.gridReuses.load(), 1u);
}

TEST(DatasetStoreTest, ReadAheadBuildsTheNextGenerationsWithinTheCache) {
  StoreOptions o;
  o.gridGenerations = 3;  // room to read ahead: one generation (the shown one and the one before stay)
  MovingFixture f(o);
  ASSERT_TRUE(f.ds);
  ASSERT_TRUE(f.fetchWhenIn(1).ready());
  EXPECT_EQ(f.metrics.gridBuilds.load(), 1u);
  f.store->readAhead(f.ds, 0, {2, 4, 5}, {0}, ScalarFormat::Float32);
  StepFetch s2 = f.fetchWhenIn(2);  // queued behind (or as) the read-ahead's build
  ASSERT_TRUE(s2.ready());
  EXPECT_EQ(f.metrics.gridBuilds.load(), 2u) << "generation 2 built once, generation 4 not yet";
  EXPECT_LE(f.store->cachedGrids(), 3u);
  for (std::size_t step : {4u, 5u, 1u}) ASSERT_TRUE(f.fetchWhenIn(step).ready()) << step;
  EXPECT_EQ(f.metrics.gridBuilds.load(), 5u) << "generation 1 was evicted and is built again";
  EXPECT_EQ(f.store->cachedGrids(), 3u);

  o.gridReadAhead = false;
  MovingFixture inLine(o);
  ASSERT_TRUE(inLine.ds);
  inLine.store->readAhead(inLine.ds, 0, {1, 2}, {0}, ScalarFormat::Float32);
  ASSERT_TRUE(inLine.fetchWhenIn(1).ready());
  EXPECT_EQ(inLine.metrics.gridBuilds.load(), 1u) << "without grid read-ahead only the step asked for is built";
}

TEST(DatasetStoreTest, AGenerationThatCannotBeReadIsAnErrorForItsSteps) {
  MovingFixture f;
  ASSERT_TRUE(f.ds);
  std::filesystem::remove(f.dir.path() / "data" / "moving" / "shell-grid4.xyz");
  StepFetch s4 = f.fetchWhenIn(4);
  ASSERT_FALSE(s4.ready());
  ASSERT_TRUE(s4.error);
  EXPECT_NE(s4.error->message.find("grid generation 4"), std::string::npos) << s4.error->message;
  EXPECT_NE(s4.error->message.find("shell-grid4.xyz"), std::string::npos) << s4.error->message;
  EXPECT_TRUE(f.fetchWhenIn(5).ready()) << "the other generations play on";
}

// Files a dataset names are checked at every read, not only when it opens (issue 18): a step's
// function file or a later grid file swapped for a link out of the data root after the open is
// refused for its step, naming only the file; the other steps play on.
TEST(DatasetStoreTest, AStepFileSwappedForALinkOutOfTheRootIsRefusedWhenRead) {
  MovingFixture f;
  ASSERT_TRUE(f.ds);
  test::TempDir outside;
  const std::filesystem::path folder = f.dir.path() / "data" / "moving";
  for (const char* name : {"shell-5.f", "shell-grid4.xyz"}) {
    std::filesystem::copy_file(folder / name, outside.path() / name);
    std::filesystem::remove(folder / name);
    std::filesystem::create_symlink(outside.path() / name, folder / name);  // the same bytes, outside
  }
  StepFetch s5 = f.fetchWhenIn(5);
  ASSERT_FALSE(s5.ready());
  ASSERT_TRUE(s5.error);
  EXPECT_NE(s5.error->message.find("shell-5.f now resolves outside the data root"), std::string::npos)
      << s5.error->message;
  EXPECT_EQ(s5.error->message.find(outside.path().string()), std::string::npos) << "where the link points is not said";
  StepFetch s4 = f.fetchWhenIn(4);
  ASSERT_TRUE(s4.error);
  EXPECT_NE(s4.error->message.find("shell-grid4.xyz now resolves outside the data root"), std::string::npos)
      << s4.error->message;
  EXPECT_TRUE(f.fetchWhenIn(2).ready()) << "the other steps play on";
}

}  // namespace
}  // namespace warpvis::daemon

namespace warpvis::daemon {
namespace {

// A closed O-grid is rendered as two pieces split at its seam; a step of both reads the zone
// once (the pieces are slices of one read), and the slices are the zone's values at their nodes.
TEST(DatasetStoreTest, PiecesOfOneZoneShareOneReadOfIt) {
  test::TempDir dir;
  grid::TaperedCylinderParams c;
  c.dims = {32, 16, 8};
  auto ring = grid::makeTaperedCylinder(c);
  ASSERT_TRUE(ring);
  const std::vector<float> values = grid::OrbitingBlobs::demo().sample(*ring, 0.0);
  ASSERT_TRUE(grid::writeRawDataset(dir.path() / "data" / "ring" / "ring.json", "ring", {*ring}, {"density"}, {0.0},
                                    {{{values}}}));
  auto catalog = catalog::Catalog::scan(dir.path() / "data");
  ASSERT_TRUE(catalog);
  Metrics metrics;
  DatasetStore store(std::move(*catalog), {}, render::SceneLimits{}, metrics);
  std::promise<Opened> done;
  auto ticket = store.open(
      "ring/ring", kSmall, [](const protocol::Progress&) {}, [&](Opened r) { done.set_value(std::move(r)); });
  Opened ds = done.get_future().get();
  ASSERT_TRUE(ds) << ds.error().message;
  ASSERT_EQ((*ds)->zones.size(), 2u) << "split at its seam";
  std::promise<void> in;
  auto first = store.fetch(*ds, 0, 0, {0, 1}, ScalarFormat::Float32, [&] { in.set_value(); });
  ASSERT_FALSE(first.ready());
  in.get_future().wait();
  auto step = store.fetch(*ds, 0, 0, {0, 1}, ScalarFormat::Float32, nullptr);
  ASSERT_TRUE(step.ready());
  // The file's zone was read once for both pieces (the step cache reads through a
  // stream::PieceStepSource); the bytes counted are the pieces' values.
  const auto* pieces = dynamic_cast<const stream::PieceStepSource*>((*ds)->fieldSteps[0].get());
  ASSERT_NE(pieces, nullptr);
  EXPECT_EQ(pieces->innerReads(), 1u) << "one read of the zone";
  EXPECT_EQ(metrics.stepBytesRead.load(),
            ((*ds)->sources[0].range.dims().nodes() + (*ds)->sources[1].range.dims().nodes()) * sizeof(float));
  for (std::size_t k = 0; k < 2; ++k) {
    const ZoneSource& source = (*ds)->sources[k];
    EXPECT_FALSE(source.whole);
    const std::vector<float> expected = grid::slicePieceScalars(ring->dims(), values, source.range);
    const auto got = step.step->zoneValues(k);
    ASSERT_EQ(got.size(), expected.size());
    EXPECT_TRUE(std::equal(got.begin(), got.end(), expected.begin())) << "piece " << k;
  }
}

}  // namespace
}  // namespace warpvis::daemon

namespace warpvis::daemon {
namespace {

// Issue 18: three slow publish_grids of one client held the builder, and another client's open
// waited for all three (190 s). The builder takes lanes (sessions) in turns, and a lane's next
// job waits behind the lanes that asked while its previous one ran: B's and C's first jobs run
// right after A's running one, not after A's queue. Urgent jobs still go first.
TEST(WorkQueueTest, LanesTakeTurnsSoOneClientsQueueDelaysAnotherByOneJob) {
  WorkQueue q("test");
  std::mutex m;
  std::condition_variable cv;
  bool open = false;
  std::vector<std::string> order;
  auto note = [&](std::string what) {
    std::lock_guard lock(m);
    order.push_back(std::move(what));
  };
  // The first job runs and holds the thread until everything else is queued: the order is then
  // the queue's alone, whatever the timing.
  bool started = false;
  q.post(
      [&] {
        std::unique_lock lock(m);
        started = true;
        cv.notify_all();
        cv.wait(lock, [&] { return open; });
        order.push_back("A1");
      },
      WorkQueue::Priority::Normal, 1);
  {
    std::unique_lock lock(m);
    cv.wait(lock, [&] { return started; });
  }
  for (const char* a : {"A2", "A3", "A4"}) q.post([&, a] { note(a); }, WorkQueue::Priority::Normal, 1);
  q.post([&] { note("B1"); }, WorkQueue::Priority::Normal, 2);
  q.post([&] { note("B2"); }, WorkQueue::Priority::Normal, 2);
  q.post([&] { note("C1"); }, WorkQueue::Priority::Normal, 3);
  q.post([&] { note("U"); }, WorkQueue::Priority::Urgent, 2);
  EXPECT_EQ(q.pending(), 7u);  // A1 is running
  {
    std::lock_guard lock(m);
    open = true;
  }
  cv.notify_all();
  q.stop();  // runs what is queued, then joins
  EXPECT_EQ(order, (std::vector<std::string>{"A1", "U", "B1", "C1", "A2", "B2", "A3", "A4"}));
  EXPECT_EQ(q.pending(), 0u);
}

// A newer grid of a live dataset cancels the warp build of the older one, which nobody will see
// (it held the builder for its whole build): only the newest grid's warp is ever finished. The
// older build, running when the newer grid comes, stops midway.
TEST(LiveWarpTest, ANewerGridCancelsTheOlderGridsBuild) {
  StoreOptions o;
  o.live.warpVoxels = std::int64_t{192} * 192 * 192;  // seconds of work: G2 comes while G1 builds
  Fixture f(1, o);
  auto shell = grid::makeShellSector({grid::Dims{24, 20, 16}});
  ASSERT_TRUE(shell);
  auto payloadOf = [](const grid::Zone& z, double scale) {
    std::vector<std::uint8_t> bytes(z.coords().size() * 24);
    for (std::size_t n = 0; n < z.coords().size(); ++n) {
      const glm::dvec3 p = z.coords()[n] * scale;
      std::memcpy(bytes.data() + n * 24, &p, 24);
    }
    return bytes;
  };
  protocol::PublishGrid request{"sim", {{"shell", {24, 20, 16}}}, "float64"};
  const auto g1 = payloadOf(*shell, 1.0), g2 = payloadOf(*shell, 2.0);
  ASSERT_TRUE(f.store->live().publishGrid(request, g1, 7));
  // G2 once G1's build is running (else G1 is skipped before it starts, which proves nothing).
  while (f.metrics.warpBuildsRunning.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(f.store->live().publishGrid(request, g2, 7));
  // A step, then wait for the builder to finish everything (a job queued after both builds in
  // the same lane runs after them).
  std::vector<float> values(static_cast<std::size_t>(shell->dims().nodes()), 1.0f);
  ASSERT_TRUE(f.store->live().publishStep({"sim", 0.0, "t"},
                                          {reinterpret_cast<const std::uint8_t*>(values.data()), values.size() * 4}));
  std::promise<void> drained;
  auto ticket = f.store->open(
      "live/sim", kSmall, [](const protocol::Progress&) {},
      [&](Result<std::shared_ptr<const OpenedDataset>> r) {
        EXPECT_TRUE(r) << (r ? "" : r.error().message);
        if (r) {
          EXPECT_EQ((*r)->zones.front()->bounds().hi, shell->bounds().hi * 2.0);
        }
        drained.set_value();
      },
      7);
  drained.get_future().wait();
  EXPECT_EQ(f.metrics.warpCacheMisses.load(), 1u) << "the older grid's warp was built too";
  EXPECT_EQ(f.metrics.warpBuildsCancelled.load(), 1u);
}

}  // namespace
}  // namespace warpvis::daemon
