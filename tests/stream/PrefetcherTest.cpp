// Prefetcher: in-order delivery under playback, the right step under random scrubbing, stale
// reads cancelled, failed steps reported per step, and the memory budget never exceeded (the
// peak it records and an independent sampler), also while a consumer holds steps.

#include <warpvis/dataset/Dataset.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/stream/Prefetcher.h>

#include "StreamTestData.h"
#include "TempDir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <random>
#include <thread>

namespace warpvis::stream {
namespace {

using namespace std::chrono_literals;

std::shared_ptr<MemoryStepSource> memorySeries(std::size_t steps) {
  auto m = std::make_shared<MemoryStepSource>("series", std::vector<grid::Zone>{test::smallZone()});
  for (std::size_t s = 0; s < steps; ++s) EXPECT_TRUE(m->publish(double(s), {test::seriesValues(s)}));
  return m;
}

// A source whose reads take a while, so that reads are in flight when the playhead moves.
class SlowSource final : public StepSource {
 public:
  SlowSource(std::shared_ptr<const StepSource> inner, std::chrono::milliseconds delay)
      : mInner(std::move(inner)), mDelay(delay) {}
  std::string name() const override { return "slow"; }
  std::size_t zoneCount() const override { return mInner->zoneCount(); }
  grid::Dims dims(std::size_t z) const override { return mInner->dims(z); }
  std::size_t stepCount() const override { return mInner->stepCount(); }
  double stepTime(std::size_t s) const override { return mInner->stepTime(s); }

 protected:
  Result<std::vector<float>> readValues(std::size_t s, std::size_t z) const override {
    std::this_thread::sleep_for(mDelay);
    return mInner->read(s, z);
  }
  Result<grid::Zone> readZone(std::size_t s, std::size_t z) const override { return mInner->readGrid(s, z); }

 private:
  std::shared_ptr<const StepSource> mInner;
  std::chrono::milliseconds mDelay;
};

// Watches bytesHeld() on its own thread for the whole test.
class BudgetSampler {
 public:
  explicit BudgetSampler(const Prefetcher& p)
      : mP(p), mThread([this] {
          while (!mStop) {
            mPeak = std::max<std::size_t>(mPeak, mP.bytesHeld());
            std::this_thread::sleep_for(100us);
          }
        }) {}
  ~BudgetSampler() { stop(); }
  std::size_t stop() {
    mStop = true;
    if (mThread.joinable()) mThread.join();
    return mPeak;
  }

 private:
  const Prefetcher& mP;
  std::atomic<bool> mStop{false};
  std::atomic<std::size_t> mPeak{0};
  std::thread mThread;
};

void expectStep(const PreparedStep& p, std::size_t step) {
  ASSERT_EQ(p.step, step);
  const auto v = test::seriesValues(step);
  ASSERT_EQ(p.values(), v.size());
  for (std::size_t i = 0; i < v.size(); i += 7) {
    ASSERT_NEAR(p.decode(i), double(v[i]), p.error.bound * (1.0 + 1e-9) + 1e-12) << "step " << step << " node " << i;
  }
}

PrefetchOptions optionsFor(std::size_t stepsInBudget, ScalarFormat format = ScalarFormat::Unorm8) {
  PrefetchOptions o;
  o.format = format;
  const std::size_t nodes = static_cast<std::size_t>(test::smallZone().dims().nodes());
  const std::size_t footprint = nodes * bytesPerValue(format);
  o.memoryBudget = nodes * sizeof(float) + footprint + stepsInBudget * footprint;
  return o;
}

TEST(Prefetcher, DeliversStepsInOrderUnderPlayback) {
  auto src = std::make_shared<SlowSource>(memorySeries(40), 1ms);
  auto p = Prefetcher::create(src, optionsFor(4));
  ASSERT_TRUE(p) << p.error().message;
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::size_t> readyOrder;
  (*p)->onReady([&](std::size_t s) {
    std::lock_guard lock(m);
    readyOrder.push_back(s);
    cv.notify_all();
  });
  BudgetSampler sampler(**p);
  (*p)->setPlayhead(0, 1);
  for (std::size_t s = 0; s < 40; ++s) {
    auto step = (*p)->get(s, 5s);
    ASSERT_TRUE(step) << step.error().message;
    expectStep(**step, s);
  }
  const std::size_t sampled = sampler.stop();
  const PrefetchStats st = (*p)->stats();
  EXPECT_LE(st.peakBytes, (*p)->budget());
  EXPECT_LE(sampled, (*p)->budget());
  EXPECT_GT(st.peakBytes, (*p)->readReserve()) << "the ring held steps ahead";
  // The callback runs after a step is in, so the last one may still be on its way when get()
  // has returned it: wait for it (it comes; the bound only keeps a broken prefetcher from hanging).
  std::unique_lock lock(m);
  cv.wait_for(lock, 10s, [&] { return readyOrder.size() >= 40; });
  ASSERT_GE(readyOrder.size(), 40u);
  EXPECT_TRUE(std::is_sorted(readyOrder.begin(), readyOrder.end())) << "read ahead in playback order";
  EXPECT_EQ(st.cancellations, 0u);
  EXPECT_EQ(st.reads, 40u) << "each step read once";
}

TEST(Prefetcher, StridedAndBackwardPlayback) {
  PrefetchOptions o = optionsFor(3, ScalarFormat::Float32);
  o.firstStep = 29;
  o.stride = -3;
  auto p = Prefetcher::create(memorySeries(30), o);
  ASSERT_TRUE(p);
  for (int s = 29; s >= 0; s -= 3) {
    auto step = (*p)->get(static_cast<std::size_t>(s), 5s);
    ASSERT_TRUE(step) << step.error().message;
    expectStep(**step, static_cast<std::size_t>(s));
  }
  EXPECT_EQ((*p)->stats().reads, 10u);
}

TEST(Prefetcher, RandomScrubbingGetsTheRightStep) {
  auto src = std::make_shared<SlowSource>(memorySeries(60), 1ms);
  auto p = Prefetcher::create(src, optionsFor(5, ScalarFormat::Unorm16));
  ASSERT_TRUE(p);
  BudgetSampler sampler(**p);
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, 59);
  for (int i = 0; i < 80; ++i) {
    const std::size_t s = pick(rng);
    if (i % 3 == 0) {
      // Scrub without waiting, as a slider does; the next jump makes this read stale.
      (*p)->request(s);
      EXPECT_TRUE((*p)->tryGet(s) == nullptr || (*p)->tryGet(s)->step == s);
      continue;
    }
    auto step = (*p)->get(s, 5s);
    ASSERT_TRUE(step) << step.error().message;
    expectStep(**step, s);
  }
  EXPECT_LE(sampler.stop(), (*p)->budget());
  EXPECT_LE((*p)->stats().peakBytes, (*p)->budget());
}

TEST(Prefetcher, ScrubbingCancelsTheStaleRead) {
  auto src = std::make_shared<SlowSource>(memorySeries(40), 60ms);
  auto p = Prefetcher::create(src, optionsFor(2));
  ASSERT_TRUE(p);
  (*p)->request(10);
  while ((*p)->stats().reads == 0) std::this_thread::sleep_for(1ms);
  (*p)->request(30);  // step 10's read is in flight and no longer wanted
  auto step = (*p)->get(30, 5s);
  ASSERT_TRUE(step) << step.error().message;
  expectStep(**step, 30);
  EXPECT_GE((*p)->stats().cancellations, 1u);
  EXPECT_EQ((*p)->tryGet(40 - 1), nullptr) << "not read yet: scheduled";
}

TEST(Prefetcher, NeverExceedsTheBudgetWhileAConsumerHoldsSteps) {
  auto p = Prefetcher::create(memorySeries(10), optionsFor(3));
  ASSERT_TRUE(p);
  std::vector<Prefetcher::StepPtr> held;
  for (std::size_t s = 0; s < 3; ++s) {
    auto step = (*p)->get(s, 5s);
    ASSERT_TRUE(step) << step.error().message;
    held.push_back(*step);
  }
  // Three steps held plus one read in flight is the whole budget: the fourth must wait...
  auto blocked = (*p)->get(4, 150ms);
  EXPECT_LE((*p)->bytesHeld(), (*p)->budget());
  (*p)->setPlayhead(3, 1);
  auto wait = (*p)->get(3, 150ms);
  ASSERT_FALSE(wait) << "read although the held steps fill the budget";
  EXPECT_EQ(wait.error().code, ErrorCode::Unavailable);
  // ...until the consumer lets one go.
  held.erase(held.begin());
  auto step = (*p)->get(3, 5s);
  ASSERT_TRUE(step) << step.error().message;
  expectStep(**step, 3);
  EXPECT_LE((*p)->stats().peakBytes, (*p)->budget());
  (void)blocked;
}

TEST(Prefetcher, RefusesABudgetWithoutRoomForTwoSteps) {
  PrefetchOptions o = optionsFor(0);
  o.memoryBudget -= 1;
  auto p = Prefetcher::create(memorySeries(2), o);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().code, ErrorCode::LimitExceeded);
}

TEST(Prefetcher, AFailedStepIsAnErrorForThatStepAndPlaybackGoesOn) {
  test::TempDir dir;
  const auto descriptor = test::writeSeries(dir.path(), 6);
  std::filesystem::remove(dir.path() / test::stepFile(2));
  std::filesystem::resize_file(dir.path() / test::stepFile(4), 10);
  auto ds = dataset::openDataset(descriptor);
  ASSERT_TRUE(ds) << ds.error().message;
  auto src = DatasetStepSource::create(std::shared_ptr<const dataset::Dataset>(std::move(*ds)), 0);
  ASSERT_TRUE(src);
  auto p = Prefetcher::create(std::shared_ptr<const StepSource>(std::move(*src)), optionsFor(3));
  ASSERT_TRUE(p);
  std::vector<std::size_t> failed;
  for (std::size_t s = 0; s < 6; ++s) {
    auto step = (*p)->get(s, 5s);
    if (!step) {
      EXPECT_NE(step.error().code, ErrorCode::Unavailable) << step.error().message;
      EXPECT_NE(step.error().message.find("step " + std::to_string(s)), std::string::npos) << step.error().message;
      failed.push_back(s);
      continue;
    }
    expectStep(**step, s);
  }
  EXPECT_EQ(failed, (std::vector<std::size_t>{2, 4}));
  EXPECT_TRUE((*p)->failure(2));
  EXPECT_FALSE((*p)->failure(3));
  EXPECT_EQ((*p)->stats().failures, 2u);
}

// A step of several zones: each zone's values one after another, one range over all of them
// (a code means the same value in every zone), the budget counting every zone.
TEST(Prefetcher, AStepOfSeveralZonesSharesOneRange) {
  grid::ShearedBoxParams other;
  other.dims = {5, 4, 3};
  const grid::Zone second = *grid::makeShearedBox(other);
  auto m = std::make_shared<MemoryStepSource>("two", std::vector<grid::Zone>{test::smallZone(), second});
  const std::size_t n0 = static_cast<std::size_t>(test::smallZone().dims().nodes());
  const std::size_t n1 = static_cast<std::size_t>(second.dims().nodes());
  // The second zone holds values 10 above the first's, so one range spans both.
  std::vector<float> high(n1);
  for (std::size_t i = 0; i < n1; ++i) high[i] = 10.0f + 0.01f * float(i);
  ASSERT_TRUE(m->publish(0.0, {test::seriesValues(0), high}));
  PrefetchOptions o;
  o.format = ScalarFormat::Unorm16;
  auto p = Prefetcher::create(m, o);
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_EQ((*p)->stepFootprint(), (n0 + n1) * 2);
  auto step = (*p)->get(0, 5s);
  ASSERT_TRUE(step) << step.error().message;
  const PreparedStep& st = **step;
  ASSERT_EQ(st.zones, (std::vector<std::size_t>{0, 1}));
  ASSERT_EQ(st.offsets, (std::vector<std::size_t>{0, n0, n0 + n1}));
  EXPECT_EQ(st.zoneBytes(1).size(), n1 * 2);
  const std::vector<float> low = test::seriesValues(0);
  EXPECT_EQ(st.lo, double(*std::min_element(low.begin(), low.end())));
  EXPECT_DOUBLE_EQ(st.hi, double(high.back()));
  for (std::size_t i = 0; i < n0; ++i) ASSERT_NEAR(st.decode(i), low[i], st.error.bound * 1.0001);
  for (std::size_t i = 0; i < n1; ++i) ASSERT_NEAR(st.decode(n0 + i), high[i], st.error.bound * 1.0001);

  o.zones = {1};
  o.format = ScalarFormat::Float32;
  auto one = Prefetcher::create(m, o);
  ASSERT_TRUE(one);
  auto only = (*one)->get(0, 5s);
  ASSERT_TRUE(only);
  const std::span<const float> v = (*only)->zoneValues(0);
  EXPECT_EQ(std::vector<float>(v.begin(), v.end()), high);
  o.zones = {1, 0};
  EXPECT_FALSE(Prefetcher::create(m, o)) << "zones must be ascending";
  o.zones = {2};
  EXPECT_FALSE(Prefetcher::create(m, o)) << "zone 2 does not exist";
}

}  // namespace
}  // namespace warpvis::stream
