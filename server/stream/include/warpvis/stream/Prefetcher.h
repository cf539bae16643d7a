#pragma once
// Reads the next time steps on a background thread so the render thread never touches the disk.
//
// Policy. The wanted steps are the playhead's progression: playhead, playhead + stride, … within
// the series, as far ahead as the memory budget allows. The thread reads the first wanted step
// that is neither ready nor failed, converts it to the upload format (Quantize.h) and keeps it in
// a ring keyed by step. Taking a step that lies on the progression moves the playhead there, so
// the steps behind it become evictable; request(step) (scrubbing) moves the playhead to `step`,
// drops the read in flight when it is no longer wanted (counted in `cancellations`; a read cannot
// be interrupted, so its result is discarded and the conversion skipped) and evicts ready steps
// outside the new window when their memory is needed.
//
// Memory budget. Every PreparedStep the prefetcher created and somebody still holds (the ring, or
// a renderer that took it) counts, plus the read in flight, reserved before it starts at its
// worst case (the float values as read, the converted bytes and, for moving grids, the grid).
// A read starts only when that sum stays within the budget, so it is never exceeded; when the
// holders keep too much, the thread waits. create() refuses a budget without room for one step
// held and one in flight.
//
// Failed reads (a missing or truncated step file, a step of the wrong size) are kept as that
// step's error: get() returns it, failure() tells it, and they are not retried.

#include <warpvis/stream/Quantize.h>
#include <warpvis/stream/StepSource.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace warpvis::stream {

struct PrefetchOptions {
  // The source's zones each step holds, ascending and distinct (empty: every zone). A step is
  // read zone by zone and converted with one range over all of them (PreparedStep).
  std::vector<std::size_t> zones;
  ScalarFormat format = ScalarFormat::Float32;
  RangeMode rangeMode = RangeMode::PerStep;
  ValueRange globalRange;  // the quantisation range for RangeMode::Global (see scanGlobalRange)
  std::size_t memoryBudget = std::size_t{512} << 20;
  // The playhead the thread starts from (setPlayhead later would race with the first reads).
  std::size_t firstStep = 0;
  std::ptrdiff_t stride = 1;
  // Also read each step's grid (Lagrangian data); default: when the source says movingGrid().
  std::optional<bool> readGrids;
};

struct PrefetchStats {
  std::uint64_t reads = 0;          // steps read (including failed and cancelled ones)
  std::uint64_t failures = 0;       // steps whose read or conversion failed
  std::uint64_t cancellations = 0;  // reads discarded because the playhead moved away
  std::uint64_t evictions = 0;      // ready steps dropped to make room
  std::uint64_t bytesRead = 0;      // float values (and grids) as read
  double readSeconds = 0.0, prepareSeconds = 0.0;
  std::size_t peakBytes = 0;  // the most ever held + in flight
};

class Prefetcher {
 public:
  using StepPtr = std::shared_ptr<const PreparedStep>;

  static Result<std::unique_ptr<Prefetcher>> create(std::shared_ptr<const StepSource> source,
                                                    const PrefetchOptions& options);
  ~Prefetcher();  // stops and joins the thread (waits for a read in flight)
  Prefetcher(const Prefetcher&) = delete;
  Prefetcher& operator=(const Prefetcher&) = delete;

  // In-order read-ahead from `step` by `stride` (negative: backwards; 0 counts as 1).
  void setPlayhead(std::size_t step, std::ptrdiff_t stride = 1);
  // Scrubbing: the playhead jumps to `step` with the current stride; stale reads are cancelled.
  void request(std::size_t step);

  // The step when it is ready, else nullptr (also for a failed step: see failure()); a step off
  // the wanted window is requested. Never blocks on a read.
  StepPtr tryGet(std::size_t step);
  // Waits up to `timeout` for the step; its read error, or Unavailable on timeout.
  Result<StepPtr> get(std::size_t step, std::chrono::milliseconds timeout = std::chrono::seconds(60));
  std::optional<Error> failure(std::size_t step) const;

  // Called on the prefetch thread after each step is ready or failed (not for cancelled reads).
  // Set it before the steps it should hear about; it must not call back into this object.
  void onReady(std::function<void(std::size_t step)> callback);

  PrefetchStats stats() const;
  std::size_t bytesHeld() const;      // live PreparedSteps + the read in flight, now
  std::size_t budget() const;         // options.memoryBudget
  std::size_t stepFootprint() const;  // what one ready step holds
  std::size_t readReserve() const;    // what one read in flight reserves

 private:
  struct State;
  explicit Prefetcher(std::unique_ptr<State> state);
  std::unique_ptr<State> mState;
};

}  // namespace warpvis::stream
