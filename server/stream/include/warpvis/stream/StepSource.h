#pragma once
// The time steps of one scalar field, from wherever they come: a dataset of the grid layer (a
// series of PLOT3D files, a .pvd collection, CGNS solutions, warpvis-raw step files) or memory
// (tests, in-situ publishers). Steps can be read in any order (scrubbing) and from any thread.
//
// The base class holds the checks every source needs, so a reader cannot forget them: indices
// in range, a step's value count equal to the grid's node count (a step file of the wrong size
// is refused), and for moving grids a step's grid of the same dims as step 0's (a series whose
// grid changes dimensions is refused: the scalar texture and the upload buffers are sized once).

#include <warpvis/core/Result.h>
#include <warpvis/grid/CurvilinearGrid.h>
#include <warpvis/grid/ZonePiece.h>
#include <warpvis/stream/Quantize.h>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

namespace warpvis::dataset {
class Dataset;
}

namespace warpvis::stream {

class StepSource {
 public:
  virtual ~StepSource();
  StepSource(const StepSource&) = delete;
  StepSource& operator=(const StepSource&) = delete;

  virtual std::string name() const = 0;
  virtual std::size_t zoneCount() const = 0;
  virtual grid::Dims dims(std::size_t zone) const = 0;  // the same for every step
  std::int64_t nodeCount(std::size_t zone) const { return dims(zone).nodes(); }
  virtual std::size_t stepCount() const = 0;
  virtual double stepTime(std::size_t step) const = 0;
  std::vector<double> stepTimes() const;

  // Lagrangian data: the coordinates change between steps (readGrid gives each step's grid).
  virtual bool movingGrid() const { return false; }

  // One value per node of `zone` at `step`, i fastest. Thread-safe. Errors name the step.
  Result<std::vector<float>> read(std::size_t step, std::size_t zone) const;
  // The grid of `zone` at `step` (for fixed grids the same for every step). Thread-safe.
  Result<grid::Zone> readGrid(std::size_t step, std::size_t zone) const;

 protected:
  StepSource() = default;
  // Implementations: indices are checked before these are called; sizes are checked after.
  virtual Result<std::vector<float>> readValues(std::size_t step, std::size_t zone) const = 0;
  virtual Result<grid::Zone> readZone(std::size_t step, std::size_t zone) const = 0;

 private:
  Result<void> checkIndices(std::size_t step, std::size_t zone) const;
};

// A field of a dataset. The dataset's readers re-read the step's file per call and keep no
// cache, which is what makes this thread-safe. A moving grid (Dataset::movingGrid) gives each
// step its generation's zones.
class DatasetStepSource final : public StepSource {
 public:
  static Result<std::unique_ptr<DatasetStepSource>> create(std::shared_ptr<const dataset::Dataset> data,
                                                           std::size_t field);
  std::string name() const override;
  std::size_t zoneCount() const override;
  grid::Dims dims(std::size_t zone) const override;
  std::size_t stepCount() const override;
  double stepTime(std::size_t step) const override;
  bool movingGrid() const override;

 protected:
  Result<std::vector<float>> readValues(std::size_t step, std::size_t zone) const override;
  Result<grid::Zone> readZone(std::size_t step, std::size_t zone) const override;

 private:
  DatasetStepSource(std::shared_ptr<const dataset::Dataset> data, std::size_t field);
  std::shared_ptr<const dataset::Dataset> mData;
  std::size_t mField;
};

// Steps held in memory, appended while others read (in-situ publishers, the daemon's live
// datasets, tests). A step holds its values per zone and, for a moving grid, its own zones.
// Readers get copies; publishing and reading may run on different threads.
//
// A live series keeps only its newest steps (`keepSteps`): older steps keep their index but
// read as Unavailable (their values and times are gone, so a series that runs for days holds
// only its window). Series that share step indices with others (the fields of one live
// dataset, where a step is one time of the simulation and a field may skip it) publish at a
// given index; steps left out read as NotFound.
class MemoryStepSource final : public StepSource {
 public:
  // `zones` fixes the zone count and dims (and is the grid of steps published without one).
  // `keepSteps` 0 keeps every step.
  MemoryStepSource(std::string name, std::vector<grid::Zone> zones, std::size_t keepSteps = 0);
  MemoryStepSource(std::string name, std::vector<std::shared_ptr<const grid::Zone>> zones, std::size_t keepSteps = 0);

  // Appends a step; its time must exceed the last one's and every zone's value count must match.
  // Returns the new step's index.
  Result<std::size_t> publish(double time, std::vector<std::vector<float>> valuesPerZone);
  // The same with the step's own grid (Lagrangian); its zones must have the dims of the first.
  Result<std::size_t> publish(double time, std::vector<std::vector<float>> valuesPerZone,
                              std::vector<grid::Zone> grids);
  // Publishes step `step`, which must come after every step so far (the ones between are left
  // out); its time must exceed the last published one's.
  Result<std::size_t> publishAt(std::size_t step, double time, std::vector<std::vector<float>> valuesPerZone);

  std::string name() const override { return mName; }
  std::size_t zoneCount() const override { return mZones.size(); }
  grid::Dims dims(std::size_t zone) const override;
  std::size_t stepCount() const override;
  double stepTime(std::size_t step) const override;  // NaN for a step left out or no longer kept
  bool movingGrid() const override;
  std::size_t keepSteps() const { return mKeepSteps; }

 protected:
  Result<std::vector<float>> readValues(std::size_t step, std::size_t zone) const override;
  Result<grid::Zone> readZone(std::size_t step, std::size_t zone) const override;

 private:
  struct Step {
    double time = 0.0;
    bool leftOut = false;  // an index skipped by publishAt
    std::vector<std::shared_ptr<const std::vector<float>>> values;
    std::vector<std::shared_ptr<const grid::Zone>> grids;  // empty: the fixed zones
  };
  Result<std::size_t> append(std::optional<std::size_t> at, double time, std::vector<std::vector<float>> values,
                             std::vector<grid::Zone> grids);
  // Unavailable or NotFound for a step without values (lock held).
  Result<void> checkHeld(std::size_t step) const;

  std::string mName;
  std::vector<std::shared_ptr<const grid::Zone>> mZones;
  std::size_t mKeepSteps = 0;
  mutable std::shared_mutex mMutex;
  std::deque<Step> mSteps;  // steps mFirst, mFirst + 1, …; those before mFirst are no longer kept
  std::size_t mFirst = 0;
  std::size_t mHeld = 0;  // steps of mSteps with values
  std::optional<double> mLastTime;
  bool mMoving = false;
};

// Another source's zones as pieces (node boxes of them: seam splits, the pipeline's ZoneSet):
// piece k reads its zone's values and keeps those of its nodes; a moving grid's piece is cut
// from that step's grid. The pieces of one zone are usually read one after another, so the
// last zone read of those split into several pieces is kept until its last piece is read (one
// step of one zone, outside a prefetcher's budget, only while a step is being read) and its
// next pieces slice it without a re-read; a zone's only piece keeps nothing.
class PieceStepSource final : public StepSource {
 public:
  struct Piece {
    std::size_t zone = 0;  // of the inner source
    grid::NodeRange range;
    // A fixed grid's piece geometry (optional: cut from the inner grid when null).
    std::shared_ptr<const grid::Zone> grid;
  };
  // Fails naming the piece whose zone or range the inner source does not have.
  static Result<std::unique_ptr<PieceStepSource>> create(std::shared_ptr<const StepSource> inner,
                                                         std::vector<Piece> pieces);

  std::string name() const override { return mInner->name(); }
  std::size_t zoneCount() const override { return mPieces.size(); }
  grid::Dims dims(std::size_t piece) const override { return mPieces[piece].range.dims(); }
  std::size_t stepCount() const override { return mInner->stepCount(); }
  double stepTime(std::size_t step) const override { return mInner->stepTime(step); }
  bool movingGrid() const override { return mInner->movingGrid(); }
  std::uint64_t innerReads() const;  // zone reads of the inner source (tests: one per zone and step)

 protected:
  Result<std::vector<float>> readValues(std::size_t step, std::size_t piece) const override;
  Result<grid::Zone> readZone(std::size_t step, std::size_t piece) const override;

 private:
  PieceStepSource(std::shared_ptr<const StepSource> inner, std::vector<Piece> pieces);
  bool isWhole(std::size_t piece) const;

  std::shared_ptr<const StepSource> mInner;
  std::vector<Piece> mPieces;
  mutable std::mutex mMutex;
  mutable std::size_t mLastStep = 0, mLastZone = 0;
  mutable std::shared_ptr<const std::vector<float>> mLast;  // that step of that zone
  mutable std::uint64_t mInnerReads = 0;
};

// Min and max over every step of every zone (or of `zone` only when given): one full read of
// the series. Steps that fail to read are left out and listed (playback reports them again).
struct RangeScan {
  ValueRange range;
  std::vector<std::size_t> failedSteps;
  double seconds = 0.0;
};
RangeScan scanGlobalRange(const StepSource& source, std::optional<std::size_t> zone = std::nullopt);

// One step of some zones of a source, as the renderer takes it: the zones' values read one
// after another (and each zone's grid too when `withGrids`: a moving grid's playback), then one
// conversion to `format` over `range`, or over the values' own finite range when none is given.
// The Prefetcher (one playhead) and the daemon's step cache (shared by sessions) both read
// through here. `stale`, asked between the read and the conversion, lets a caller whose read is
// no longer wanted skip the conversion (the result is then a Cancelled error). The float values
// are freed before the step is returned. `bytesRead` gets what was read (values and grids).
struct StepRead {
  std::vector<std::size_t> zones;  // of the source, in order
  ScalarFormat format = ScalarFormat::Float32;
  std::optional<ValueRange> range;
  bool withGrids = false;
};
Result<PreparedStep> readPreparedStep(const StepSource& source, std::size_t step, const StepRead& what,
                                      std::uint64_t& bytesRead, const std::function<bool()>& stale = {});

}  // namespace warpvis::stream
