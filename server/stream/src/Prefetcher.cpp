#include <warpvis/stream/Prefetcher.h>

#include <glm/vec3.hpp>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

namespace warpvis::stream {

namespace {

using Clock = std::chrono::steady_clock;

// The bytes of live PreparedSteps. Shared with the deleters of the steps handed out, which may
// outlive the prefetcher and run on any thread (they must not take the prefetcher's lock: the
// last reference is often dropped while it is held, when the ring evicts).
struct Ledger {
  std::atomic<std::size_t> live{0};
};

}  // namespace

struct Prefetcher::State {
  std::shared_ptr<const StepSource> source;
  PrefetchOptions options;
  std::vector<std::size_t> zones;  // options.zones, or every zone
  bool readGrids = false;
  std::size_t footprint = 0;  // one ready step
  std::size_t reserve = 0;    // one read in flight
  std::shared_ptr<Ledger> ledger = std::make_shared<Ledger>();

  mutable std::mutex mutex;
  std::condition_variable wake;   // the thread: new playhead, stop
  std::condition_variable ready;  // waiters of get()
  std::map<std::size_t, StepPtr> ring;
  std::map<std::size_t, Error> failed;
  std::size_t playhead = 0;
  std::ptrdiff_t stride = 1;
  std::optional<std::size_t> inFlight;
  bool inFlightCancelled = false;
  std::size_t inFlightBytes = 0;
  bool stop = false;
  std::function<void(std::size_t)> callback;
  PrefetchStats stats;
  std::thread thread;

  // How many steps of the progression the budget lets the ring hold ahead (at least one).
  std::size_t window() const {
    const std::size_t room = options.memoryBudget > reserve ? options.memoryBudget - reserve : 0;
    return std::max<std::size_t>(1, footprint > 0 ? room / footprint : 1);
  }

  // The position of `step` in the progression from the playhead, if it is within the window.
  std::optional<std::size_t> positionOf(std::size_t step) const {
    const auto d = static_cast<std::ptrdiff_t>(step) - static_cast<std::ptrdiff_t>(playhead);
    if (d % stride != 0 || d / stride < 0) return std::nullopt;
    const auto pos = static_cast<std::size_t>(d / stride);
    if (pos >= window()) return std::nullopt;
    return pos;
  }

  std::optional<std::size_t> stepAt(std::size_t pos, std::size_t count) const {
    const std::ptrdiff_t s = static_cast<std::ptrdiff_t>(playhead) + static_cast<std::ptrdiff_t>(pos) * stride;
    if (s < 0 || s >= static_cast<std::ptrdiff_t>(count)) return std::nullopt;
    return static_cast<std::size_t>(s);
  }

  void movePlayhead(std::size_t step, std::ptrdiff_t newStride) {
    playhead = step;
    stride = newStride == 0 ? 1 : newStride;
    if (inFlight && !positionOf(*inFlight)) inFlightCancelled = true;
    wake.notify_all();
  }

  void noteBytes() { stats.peakBytes = std::max(stats.peakBytes, ledger->live.load() + inFlightBytes); }

  // The first wanted step to read, evicting what is outside the wanted prefix when the budget
  // needs it. nullopt: nothing to do, or no room yet (`blocked`).
  std::optional<std::size_t> nextRead(bool& blocked) {
    blocked = false;
    const std::size_t count = source->stepCount();
    std::optional<std::size_t> candidate;
    std::size_t candidatePos = 0;
    for (std::size_t pos = 0; pos < window(); ++pos) {
      const auto s = stepAt(pos, count);
      if (!s) break;
      if (ring.count(*s) || failed.count(*s)) continue;
      candidate = s;
      candidatePos = pos;
      break;
    }
    if (!candidate) return std::nullopt;
    // Evict the ready steps outside the progression before the candidate, furthest first.
    while (ledger->live.load() + reserve > options.memoryBudget) {
      auto victim = ring.end();
      std::size_t worst = 0;
      for (auto it = ring.begin(); it != ring.end(); ++it) {
        const auto pos = positionOf(it->first);
        if (pos && *pos < candidatePos) continue;  // wanted before the candidate: keep
        const auto d = static_cast<std::size_t>(
            std::abs(static_cast<std::ptrdiff_t>(it->first) - static_cast<std::ptrdiff_t>(playhead)));
        if (victim == ring.end() || d >= worst) victim = it, worst = d;
      }
      if (victim == ring.end()) break;
      ring.erase(victim);  // the deleter gives its bytes back, unless a holder keeps it
      ++stats.evictions;
    }
    if (ledger->live.load() + reserve > options.memoryBudget) {
      blocked = true;  // the steps held elsewhere (a renderer) leave no room yet
      return std::nullopt;
    }
    return candidate;
  }

  void run() {
    std::unique_lock lock(mutex);
    while (!stop) {
      bool blocked = false;
      const auto step = nextRead(blocked);
      if (!step) {
        // Holders release steps without the lock (Ledger): poll briefly while blocked on them.
        wake.wait_for(lock, blocked ? std::chrono::milliseconds(2) : std::chrono::milliseconds(50));
        continue;
      }
      inFlight = step;
      inFlightCancelled = false;
      inFlightBytes = reserve;
      noteBytes();
      ++stats.reads;
      lock.unlock();

      std::uint64_t bytesRead = 0;
      StepRead what{zones, options.format, std::nullopt, readGrids};
      if (options.rangeMode == RangeMode::Global) what.range = options.globalRange;
      Result<PreparedStep> prepared = readPreparedStep(*source, *step, what, bytesRead, [this] {
        std::lock_guard peek(mutex);
        return inFlightCancelled;
      });
      const double readSeconds = prepared ? prepared->readSeconds : 0.0;
      const double prepareSeconds = prepared ? prepared->prepareSeconds : 0.0;

      StepPtr done;
      std::size_t bytes = 0;
      if (prepared) {
        bytes = prepared->footprint();
        auto ledgerRef = ledger;
        done = StepPtr(new PreparedStep(std::move(*prepared)), [ledgerRef, bytes](const PreparedStep* p) {
          ledgerRef->live -= bytes;
          delete p;
        });
      }
      lock.lock();
      // The step's bytes replace its reservation (bytes <= reserve) in one locked moment, so
      // bytesHeld() never sees both.
      ledger->live += bytes;
      inFlight.reset();
      inFlightBytes = 0;
      stats.readSeconds += readSeconds;
      stats.prepareSeconds += prepareSeconds;
      stats.bytesRead += bytesRead;
      if (inFlightCancelled) {
        ++stats.cancellations;
        done.reset();
        continue;
      }
      noteBytes();
      if (done) {
        ring.emplace(*step, std::move(done));
      } else {
        ++stats.failures;
        failed.emplace(*step, prepared.error());
      }
      ready.notify_all();
      if (callback) {
        auto cb = callback;
        lock.unlock();
        cb(*step);
        lock.lock();
      }
    }
  }

  // tryGet/get's bookkeeping: schedule the step and move the playhead onto it when it is on the
  // progression. Returns the ready step, if any.
  StepPtr take(std::size_t step) {
    if (positionOf(step)) {
      if (step != playhead) movePlayhead(step, stride);
    } else if (step < source->stepCount()) {
      movePlayhead(step, stride);
    }
    auto it = ring.find(step);
    return it == ring.end() ? nullptr : it->second;
  }
};

Prefetcher::Prefetcher(std::unique_ptr<State> state) : mState(std::move(state)) {}

Result<std::unique_ptr<Prefetcher>> Prefetcher::create(std::shared_ptr<const StepSource> source,
                                                       const PrefetchOptions& options) {
  if (!source) return makeError(ErrorCode::InvalidArgument, "Prefetcher: no step source");
  std::vector<std::size_t> zones = options.zones;
  if (zones.empty()) {
    for (std::size_t z = 0; z < source->zoneCount(); ++z) zones.push_back(z);
  }
  for (std::size_t k = 0; k < zones.size(); ++k) {
    if (zones[k] >= source->zoneCount()) {
      return makeError(ErrorCode::InvalidArgument, "Prefetcher: zone " + std::to_string(zones[k]) +
                                                       " is out of range (" + std::to_string(source->zoneCount()) +
                                                       " zones)");
    }
    if (k > 0 && zones[k] <= zones[k - 1]) {
      return makeError(ErrorCode::InvalidArgument, "Prefetcher: zones must be ascending and distinct");
    }
  }
  if (zones.empty()) return makeError(ErrorCode::InvalidArgument, "Prefetcher: the source has no zones");
  if (options.rangeMode == RangeMode::Global && options.format != ScalarFormat::Float32 &&
      !(options.globalRange.hi >= options.globalRange.lo)) {
    return makeError(ErrorCode::InvalidArgument, "Prefetcher: the global range is not an interval");
  }
  auto state = std::make_unique<State>();
  state->source = std::move(source);
  state->options = options;
  state->zones = std::move(zones);
  state->playhead = options.firstStep;
  state->stride = options.stride == 0 ? 1 : options.stride;
  state->readGrids = options.readGrids.value_or(state->source->movingGrid());
  std::size_t nodes = 0, largest = 0;
  for (std::size_t z : state->zones) {
    const auto n = static_cast<std::size_t>(state->source->nodeCount(z));
    nodes += n;
    largest = std::max(largest, n);
  }
  const std::size_t gridBytes = state->readGrids ? nodes * sizeof(glm::dvec3) : 0;
  state->footprint = nodes * bytesPerValue(options.format) + gridBytes;
  // The values as read (several zones: also the zone being appended) and the converted step.
  state->reserve = (nodes + (state->zones.size() > 1 ? largest : 0)) * sizeof(float) + state->footprint;
  if (options.memoryBudget < state->reserve + state->footprint) {
    return makeError(ErrorCode::LimitExceeded,
                     "Prefetcher: a memory budget of " + std::to_string(options.memoryBudget) +
                         " bytes has no room for one step held (" + std::to_string(state->footprint) +
                         " bytes) and one being read (" + std::to_string(state->reserve) + " bytes)");
  }
  State* s = state.get();
  s->thread = std::thread([s] { s->run(); });
  return std::unique_ptr<Prefetcher>(new Prefetcher(std::move(state)));
}

Prefetcher::~Prefetcher() {
  {
    std::lock_guard lock(mState->mutex);
    mState->stop = true;
    mState->wake.notify_all();
  }
  mState->thread.join();
}

void Prefetcher::setPlayhead(std::size_t step, std::ptrdiff_t stride) {
  std::lock_guard lock(mState->mutex);
  mState->movePlayhead(step, stride);
}

void Prefetcher::request(std::size_t step) {
  std::lock_guard lock(mState->mutex);
  mState->movePlayhead(step, mState->stride);
}

Prefetcher::StepPtr Prefetcher::tryGet(std::size_t step) {
  std::lock_guard lock(mState->mutex);
  return mState->take(step);
}

Result<Prefetcher::StepPtr> Prefetcher::get(std::size_t step, std::chrono::milliseconds timeout) {
  State& s = *mState;
  if (step >= s.source->stepCount()) {
    return makeError(ErrorCode::InvalidArgument, "Prefetcher: step " + std::to_string(step) + " is out of range (" +
                                                     std::to_string(s.source->stepCount()) + " steps)");
  }
  std::unique_lock lock(s.mutex);
  const auto deadline = Clock::now() + timeout;
  while (true) {
    if (auto p = s.take(step)) return p;
    if (auto it = s.failed.find(step); it != s.failed.end()) return it->second;
    if (s.ready.wait_until(lock, deadline) == std::cv_status::timeout) {
      if (auto p = s.take(step)) return p;
      if (auto it = s.failed.find(step); it != s.failed.end()) return it->second;
      return makeError(ErrorCode::Unavailable, "Prefetcher: step " + std::to_string(step) + " not ready after " +
                                                   std::to_string(timeout.count()) + " ms");
    }
  }
}

std::optional<Error> Prefetcher::failure(std::size_t step) const {
  std::lock_guard lock(mState->mutex);
  auto it = mState->failed.find(step);
  if (it == mState->failed.end()) return std::nullopt;
  return it->second;
}

void Prefetcher::onReady(std::function<void(std::size_t)> callback) {
  std::lock_guard lock(mState->mutex);
  mState->callback = std::move(callback);
}

PrefetchStats Prefetcher::stats() const {
  std::lock_guard lock(mState->mutex);
  return mState->stats;
}

std::size_t Prefetcher::bytesHeld() const {
  std::lock_guard lock(mState->mutex);
  return mState->ledger->live.load() + mState->inFlightBytes;
}

std::size_t Prefetcher::budget() const {
  return mState->options.memoryBudget;
}
std::size_t Prefetcher::stepFootprint() const {
  return mState->footprint;
}
std::size_t Prefetcher::readReserve() const {
  return mState->reserve;
}

}  // namespace warpvis::stream
