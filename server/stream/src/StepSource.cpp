#include <warpvis/dataset/Dataset.h>
#include <warpvis/stream/Quantize.h>
#include <warpvis/stream/StepSource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

namespace warpvis::stream {

StepSource::~StepSource() = default;

std::vector<double> StepSource::stepTimes() const {
  std::vector<double> t(stepCount());
  for (std::size_t s = 0; s < t.size(); ++s) t[s] = stepTime(s);
  return t;
}

Result<void> StepSource::checkIndices(std::size_t step, std::size_t zone) const {
  if (step >= stepCount()) {
    return makeError(ErrorCode::InvalidArgument, name() + ": step " + std::to_string(step) + " is out of range 0.." +
                                                     std::to_string(stepCount()) + " (exclusive)");
  }
  if (zone >= zoneCount()) {
    return makeError(ErrorCode::InvalidArgument, name() + ": zone " + std::to_string(zone) + " is out of range 0.." +
                                                     std::to_string(zoneCount()) + " (exclusive)");
  }
  return {};
}

Result<std::vector<float>> StepSource::read(std::size_t step, std::size_t zone) const {
  if (auto ok = checkIndices(step, zone); !ok) return ok.error();
  auto values = readValues(step, zone);
  if (!values) {
    // A source over another one (PieceStepSource) gets the message already prefixed.
    const std::string prefix = "step " + std::to_string(step) + ": ";
    const std::string& m = values.error().message;
    return makeError(values.error().code, m.rfind(prefix, 0) == 0 ? m : prefix + m);
  }
  const std::int64_t nodes = nodeCount(zone);
  if (static_cast<std::int64_t>(values->size()) != nodes) {
    return makeError(ErrorCode::BadData, "step " + std::to_string(step) + " of zone " + std::to_string(zone) +
                                             " holds " + std::to_string(values->size()) + " values, the grid has " +
                                             std::to_string(nodes) + " nodes");
  }
  return values;
}

Result<grid::Zone> StepSource::readGrid(std::size_t step, std::size_t zone) const {
  if (auto ok = checkIndices(step, zone); !ok) return ok.error();
  auto z = readZone(step, zone);
  if (!z) return makeError(z.error().code, "grid of step " + std::to_string(step) + ": " + z.error().message);
  if (!(z->dims() == dims(zone))) {
    return makeError(ErrorCode::BadData, "the grid of step " + std::to_string(step) + " has dims " +
                                             z->dims().toString() + ", the series " + dims(zone).toString() +
                                             ": a series whose grid changes dimensions is not supported");
  }
  return z;
}

// --- DatasetStepSource ---------------------------------------------------------------------------

DatasetStepSource::DatasetStepSource(std::shared_ptr<const dataset::Dataset> data, std::size_t field)
    : mData(std::move(data)), mField(field) {}

Result<std::unique_ptr<DatasetStepSource>> DatasetStepSource::create(std::shared_ptr<const dataset::Dataset> data,
                                                                     std::size_t field) {
  if (!data) return makeError(ErrorCode::InvalidArgument, "DatasetStepSource: no dataset");
  if (field >= data->fields().size()) {
    return makeError(ErrorCode::InvalidArgument, data->name() + ": field " + std::to_string(field) +
                                                     " is out of range (" + std::to_string(data->fields().size()) +
                                                     " fields)");
  }
  if (data->steps().empty()) return makeError(ErrorCode::BadData, data->name() + ": the dataset has no time steps");
  return std::unique_ptr<DatasetStepSource>(new DatasetStepSource(std::move(data), field));
}

std::string DatasetStepSource::name() const {
  return mData->name() + " '" + mData->fields()[mField].name + "'";
}
std::size_t DatasetStepSource::zoneCount() const {
  return mData->zones().size();
}
grid::Dims DatasetStepSource::dims(std::size_t zone) const {
  return mData->zones().at(zone).dims();
}
std::size_t DatasetStepSource::stepCount() const {
  return mData->steps().size();
}
double DatasetStepSource::stepTime(std::size_t step) const {
  return mData->steps().at(step).time;
}
Result<std::vector<float>> DatasetStepSource::readValues(std::size_t step, std::size_t zone) const {
  return mData->readScalars(mField, step, zone);
}
Result<grid::Zone> DatasetStepSource::readZone(std::size_t step, std::size_t zone) const {
  const std::size_t generation = mData->gridGeneration(step);
  if (generation == 0) return mData->zones()[zone];
  // Every zone of the generation is read for one: moving PLOT3D grids are one file.
  auto zones = mData->readGrid(generation);
  if (!zones) return zones.error();
  return std::move((*zones)[zone]);
}
bool DatasetStepSource::movingGrid() const {
  return mData->movingGrid();
}

// --- MemoryStepSource ----------------------------------------------------------------------------

namespace {

std::vector<std::shared_ptr<const grid::Zone>> shareZones(std::vector<grid::Zone> zones) {
  std::vector<std::shared_ptr<const grid::Zone>> out;
  for (grid::Zone& z : zones) out.push_back(std::make_shared<const grid::Zone>(std::move(z)));
  return out;
}

}  // namespace

MemoryStepSource::MemoryStepSource(std::string name, std::vector<grid::Zone> zones, std::size_t keepSteps)
    : MemoryStepSource(std::move(name), shareZones(std::move(zones)), keepSteps) {}

MemoryStepSource::MemoryStepSource(std::string name, std::vector<std::shared_ptr<const grid::Zone>> zones,
                                   std::size_t keepSteps)
    : mName(std::move(name)), mZones(std::move(zones)), mKeepSteps(keepSteps) {}

grid::Dims MemoryStepSource::dims(std::size_t zone) const {
  return mZones.at(zone)->dims();
}

std::size_t MemoryStepSource::stepCount() const {
  std::shared_lock lock(mMutex);
  return mFirst + mSteps.size();
}

double MemoryStepSource::stepTime(std::size_t step) const {
  std::shared_lock lock(mMutex);
  if (step < mFirst) return std::numeric_limits<double>::quiet_NaN();
  return mSteps.at(step - mFirst).time;
}

bool MemoryStepSource::movingGrid() const {
  std::shared_lock lock(mMutex);
  return mMoving;
}

Result<std::size_t> MemoryStepSource::publish(double time, std::vector<std::vector<float>> valuesPerZone) {
  return append(std::nullopt, time, std::move(valuesPerZone), {});
}

Result<std::size_t> MemoryStepSource::publish(double time, std::vector<std::vector<float>> valuesPerZone,
                                              std::vector<grid::Zone> grids) {
  if (grids.size() != mZones.size()) {
    return makeError(ErrorCode::InvalidArgument, mName + ": publish with " + std::to_string(grids.size()) +
                                                     " grids for " + std::to_string(mZones.size()) + " zones");
  }
  return append(std::nullopt, time, std::move(valuesPerZone), std::move(grids));
}

Result<std::size_t> MemoryStepSource::publishAt(std::size_t step, double time,
                                                std::vector<std::vector<float>> valuesPerZone) {
  return append(step, time, std::move(valuesPerZone), {});
}

Result<std::size_t> MemoryStepSource::append(std::optional<std::size_t> at, double time,
                                             std::vector<std::vector<float>> values, std::vector<grid::Zone> grids) {
  // Everything is checked before the lock: a refused step leaves the series as it was.
  if (values.size() != mZones.size()) {
    return makeError(ErrorCode::InvalidArgument, mName + ": publish with values for " + std::to_string(values.size()) +
                                                     " zones, the source has " + std::to_string(mZones.size()));
  }
  Step step;
  step.time = time;
  for (std::size_t z = 0; z < values.size(); ++z) {
    const std::int64_t nodes = mZones[z]->dims().nodes();
    if (static_cast<std::int64_t>(values[z].size()) != nodes) {
      return makeError(ErrorCode::BadData, mName + ": a step of " + std::to_string(values[z].size()) +
                                               " values for zone " + std::to_string(z) + " of " +
                                               std::to_string(nodes) + " nodes is refused");
    }
    if (!grids.empty() && !(grids[z].dims() == mZones[z]->dims())) {
      return makeError(ErrorCode::BadData, mName + ": a step's grid of dims " + grids[z].dims().toString() +
                                               " for zone " + std::to_string(z) + " of dims " +
                                               mZones[z]->dims().toString() +
                                               " is refused (a series whose grid changes dimensions)");
    }
    step.values.push_back(std::make_shared<const std::vector<float>>(std::move(values[z])));
    if (!grids.empty()) step.grids.push_back(std::make_shared<const grid::Zone>(std::move(grids[z])));
  }
  std::unique_lock lock(mMutex);
  if (mLastTime && !(time > *mLastTime)) {
    return makeError(ErrorCode::InvalidArgument, mName + ": step time " + std::to_string(time) +
                                                     " does not follow the last step's " + std::to_string(*mLastTime));
  }
  const std::size_t count = mFirst + mSteps.size();
  const std::size_t index = at.value_or(count);
  if (index < count) {
    return makeError(ErrorCode::InvalidArgument, mName + ": step " + std::to_string(index) +
                                                     " is not after the last one (" + std::to_string(count - 1) + ")");
  }
  Step leftOut;
  leftOut.time = std::numeric_limits<double>::quiet_NaN();
  leftOut.leftOut = true;
  mSteps.resize(index - mFirst, leftOut);
  if (!step.grids.empty()) mMoving = true;
  mSteps.push_back(std::move(step));
  mLastTime = time;
  ++mHeld;
  // Past the ring: the oldest held step goes, with the steps left out around it.
  bool dropped = false;
  while (mKeepSteps > 0 && mHeld > mKeepSteps) {
    if (!mSteps.front().leftOut) --mHeld;
    mSteps.pop_front();
    ++mFirst;
    dropped = true;
  }
  while (dropped && mSteps.front().leftOut) {
    mSteps.pop_front();
    ++mFirst;
  }
  return index;
}

Result<void> MemoryStepSource::checkHeld(std::size_t step) const {
  if (step < mFirst) {
    return makeError(ErrorCode::Unavailable, mName + ": step " + std::to_string(step) +
                                                 " is no longer kept (the newest " + std::to_string(mKeepSteps) +
                                                 " steps are)");
  }
  if (mSteps[step - mFirst].leftOut) {
    return makeError(ErrorCode::NotFound, mName + ": nothing was published at step " + std::to_string(step));
  }
  return {};
}

Result<std::vector<float>> MemoryStepSource::readValues(std::size_t step, std::size_t zone) const {
  std::shared_ptr<const std::vector<float>> v;
  {
    std::shared_lock lock(mMutex);
    if (auto ok = checkHeld(step); !ok) return ok.error();
    v = mSteps[step - mFirst].values[zone];
  }
  return *v;  // the copy outside the lock: publishers are not held up by a reader
}

Result<grid::Zone> MemoryStepSource::readZone(std::size_t step, std::size_t zone) const {
  std::shared_ptr<const grid::Zone> g;
  {
    std::shared_lock lock(mMutex);
    if (auto ok = checkHeld(step); !ok) return ok.error();
    if (!mSteps[step - mFirst].grids.empty()) g = mSteps[step - mFirst].grids[zone];
  }
  return g ? *g : *mZones[zone];
}

// --- PieceStepSource -----------------------------------------------------------------------------

PieceStepSource::PieceStepSource(std::shared_ptr<const StepSource> inner, std::vector<Piece> pieces)
    : mInner(std::move(inner)), mPieces(std::move(pieces)) {}

Result<std::unique_ptr<PieceStepSource>> PieceStepSource::create(std::shared_ptr<const StepSource> inner,
                                                                 std::vector<Piece> pieces) {
  if (!inner) return makeError(ErrorCode::InvalidArgument, "PieceStepSource: no source");
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const Piece& p = pieces[k];
    const std::string what = "PieceStepSource: piece " + std::to_string(k);
    if (p.zone >= inner->zoneCount()) {
      return makeError(ErrorCode::InvalidArgument,
                       what + " names zone " + std::to_string(p.zone) + " of " + std::to_string(inner->zoneCount()));
    }
    const grid::Dims d = inner->dims(p.zone);
    const std::int64_t n[3] = {d.ni, d.nj, d.nk};
    for (int a = 0; a < 3; ++a) {
      if (p.range.lo[a] < 0 || p.range.hi[a] >= n[a] || p.range.hi[a] <= p.range.lo[a]) {
        return makeError(ErrorCode::InvalidArgument, what + ": its node range is not inside zone " +
                                                         std::to_string(p.zone) + " (" + d.toString() +
                                                         ") with two nodes per axis");
      }
    }
    if (p.grid && !(p.grid->dims() == p.range.dims())) {
      return makeError(ErrorCode::InvalidArgument, what + ": its grid does not have its range's dims");
    }
  }
  return std::unique_ptr<PieceStepSource>(new PieceStepSource(std::move(inner), std::move(pieces)));
}

bool PieceStepSource::isWhole(std::size_t piece) const {
  const Piece& p = mPieces[piece];
  return p.range == grid::NodeRange::whole(mInner->dims(p.zone));
}

std::uint64_t PieceStepSource::innerReads() const {
  std::lock_guard lock(mMutex);
  return mInnerReads;
}

Result<std::vector<float>> PieceStepSource::readValues(std::size_t step, std::size_t piece) const {
  const Piece& p = mPieces[piece];
  const bool shared =
      std::count_if(mPieces.begin(), mPieces.end(), [&](const Piece& q) { return q.zone == p.zone; }) > 1;
  if (!shared) {
    // The zone's only piece: read and sliced (or handed on) without keeping a copy.
    auto v = mInner->read(step, p.zone);
    if (!v) return v.error();
    {
      std::lock_guard lock(mMutex);
      ++mInnerReads;
    }
    if (isWhole(piece)) return v;
    return grid::slicePieceScalars(mInner->dims(p.zone), *v, p.range);
  }
  std::shared_ptr<const std::vector<float>> values;
  {
    std::lock_guard lock(mMutex);
    if (mLast && mLastStep == step && mLastZone == p.zone) values = mLast;
  }
  if (!values) {
    auto v = mInner->read(step, p.zone);
    if (!v) return v.error();
    values = std::make_shared<const std::vector<float>>(std::move(*v));
    std::lock_guard lock(mMutex);
    ++mInnerReads;
    mLast = values;
    mLastStep = step;
    mLastZone = p.zone;
  }
  // After the zone's last piece nothing more of it is asked in the usual order: the copy goes,
  // so a read between steps holds no zone outside its caller's budget.
  const bool lastOfZone = std::none_of(mPieces.begin() + static_cast<std::ptrdiff_t>(piece) + 1, mPieces.end(),
                                       [&](const Piece& q) { return q.zone == p.zone; });
  if (lastOfZone) {
    std::lock_guard lock(mMutex);
    if (mLast == values) mLast.reset();
  }
  if (isWhole(piece)) return *values;
  return grid::slicePieceScalars(mInner->dims(p.zone), *values, p.range);
}

Result<grid::Zone> PieceStepSource::readZone(std::size_t step, std::size_t piece) const {
  const Piece& p = mPieces[piece];
  if (p.grid && !mInner->movingGrid()) return *p.grid;
  auto z = mInner->readGrid(step, p.zone);
  if (!z) return z.error();
  if (isWhole(piece)) return z;
  return grid::subZone(*z, p.range, z->name() + " (piece " + std::to_string(piece) + ")");
}

RangeScan scanGlobalRange(const StepSource& source, std::optional<std::size_t> zone) {
  const auto t0 = std::chrono::steady_clock::now();
  RangeScan scan;
  double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
  for (std::size_t s = 0; s < source.stepCount(); ++s) {
    for (std::size_t z = 0; z < source.zoneCount(); ++z) {
      if (zone && *zone != z) continue;
      auto v = source.read(s, z);
      if (!v) {
        if (scan.failedSteps.empty() || scan.failedSteps.back() != s) scan.failedSteps.push_back(s);
        continue;
      }
      for (float x : *v) {
        if (!std::isfinite(x)) continue;
        lo = std::min(lo, double(x));
        hi = std::max(hi, double(x));
      }
    }
  }
  if (lo <= hi) scan.range = {lo, hi};
  scan.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return scan;
}

// --- readPreparedStep -------------------------------------------------------------------------

Result<PreparedStep> readPreparedStep(const StepSource& source, std::size_t step, const StepRead& what,
                                      std::uint64_t& bytesRead, const std::function<bool()>& stale) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<float> values;
  std::vector<std::size_t> offsets{0};
  std::vector<std::shared_ptr<const grid::Zone>> grids;
  for (std::size_t z : what.zones) {
    auto v = source.read(step, z);
    if (!v) return v.error();
    bytesRead += v->size() * sizeof(float);
    if (what.zones.size() == 1) {
      values = std::move(*v);
    } else {
      values.insert(values.end(), v->begin(), v->end());
    }
    offsets.push_back(values.size());
    if (what.withGrids) {
      auto g = source.readGrid(step, z);
      if (!g) return g.error();
      grids.push_back(std::make_shared<const grid::Zone>(std::move(*g)));
      bytesRead += grids.back()->coords().size() * sizeof(glm::dvec3);
    }
  }
  const double readSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stale && stale()) {
    return makeError(ErrorCode::Cancelled, source.name() + ": step " + std::to_string(step) + " is no longer wanted");
  }
  auto prepared = prepareStep(values, what.format, what.range ? *what.range : finiteRange(values));
  if (!prepared) return prepared.error();
  prepared->step = step;
  prepared->zones = what.zones;
  prepared->offsets = std::move(offsets);
  prepared->time = source.stepTime(step);
  prepared->grids = std::move(grids);
  prepared->readSeconds = readSeconds;
  return prepared;
}

}  // namespace warpvis::stream
