#include <warpvis/dataset/Dataset.h>
#include <warpvis/stream/StepSource.h>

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
    return makeError(values.error().code, "step " + std::to_string(step) + ": " + values.error().message);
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
Result<grid::Zone> DatasetStepSource::readZone(std::size_t, std::size_t zone) const {
  return mData->zones()[zone];
}

// --- MemoryStepSource ----------------------------------------------------------------------------

MemoryStepSource::MemoryStepSource(std::string name, std::vector<grid::Zone> zones)
    : mName(std::move(name)), mZones(std::move(zones)) {}

grid::Dims MemoryStepSource::dims(std::size_t zone) const {
  return mZones.at(zone).dims();
}

std::size_t MemoryStepSource::stepCount() const {
  std::shared_lock lock(mMutex);
  return mSteps.size();
}

double MemoryStepSource::stepTime(std::size_t step) const {
  std::shared_lock lock(mMutex);
  return mSteps.at(step).time;
}

bool MemoryStepSource::movingGrid() const {
  std::shared_lock lock(mMutex);
  return mMoving;
}

Result<std::size_t> MemoryStepSource::publish(double time, std::vector<std::vector<float>> valuesPerZone) {
  return append(time, std::move(valuesPerZone), {});
}

Result<std::size_t> MemoryStepSource::publish(double time, std::vector<std::vector<float>> valuesPerZone,
                                              std::vector<grid::Zone> grids) {
  if (grids.size() != mZones.size()) {
    return makeError(ErrorCode::InvalidArgument, mName + ": publish with " + std::to_string(grids.size()) +
                                                     " grids for " + std::to_string(mZones.size()) + " zones");
  }
  return append(time, std::move(valuesPerZone), std::move(grids));
}

Result<std::size_t> MemoryStepSource::append(double time, std::vector<std::vector<float>> values,
                                             std::vector<grid::Zone> grids) {
  // Everything is checked before the lock: a refused step leaves the series as it was.
  if (values.size() != mZones.size()) {
    return makeError(ErrorCode::InvalidArgument, mName + ": publish with values for " + std::to_string(values.size()) +
                                                     " zones, the source has " + std::to_string(mZones.size()));
  }
  Step step;
  step.time = time;
  for (std::size_t z = 0; z < values.size(); ++z) {
    const std::int64_t nodes = mZones[z].dims().nodes();
    if (static_cast<std::int64_t>(values[z].size()) != nodes) {
      return makeError(ErrorCode::BadData, mName + ": a step of " + std::to_string(values[z].size()) +
                                               " values for zone " + std::to_string(z) + " of " +
                                               std::to_string(nodes) + " nodes is refused");
    }
    if (!grids.empty() && !(grids[z].dims() == mZones[z].dims())) {
      return makeError(ErrorCode::BadData, mName + ": a step's grid of dims " + grids[z].dims().toString() +
                                               " for zone " + std::to_string(z) + " of dims " +
                                               mZones[z].dims().toString() +
                                               " is refused (a series whose grid changes dimensions)");
    }
    step.values.push_back(std::make_shared<const std::vector<float>>(std::move(values[z])));
    if (!grids.empty()) step.grids.push_back(std::make_shared<const grid::Zone>(std::move(grids[z])));
  }
  std::unique_lock lock(mMutex);
  if (!mSteps.empty() && !(time > mSteps.back().time)) {
    return makeError(ErrorCode::InvalidArgument, mName + ": step time " + std::to_string(time) +
                                                     " does not follow the last step's " +
                                                     std::to_string(mSteps.back().time));
  }
  if (!step.grids.empty()) mMoving = true;
  mSteps.push_back(std::move(step));
  return mSteps.size() - 1;
}

Result<std::vector<float>> MemoryStepSource::readValues(std::size_t step, std::size_t zone) const {
  std::shared_ptr<const std::vector<float>> v;
  {
    std::shared_lock lock(mMutex);
    v = mSteps[step].values[zone];
  }
  return *v;  // the copy outside the lock: publishers are not held up by a reader
}

Result<grid::Zone> MemoryStepSource::readZone(std::size_t step, std::size_t zone) const {
  std::shared_ptr<const grid::Zone> g;
  {
    std::shared_lock lock(mMutex);
    if (!mSteps[step].grids.empty()) g = mSteps[step].grids[zone];
  }
  return g ? *g : mZones[zone];
}

}  // namespace warpvis::stream
