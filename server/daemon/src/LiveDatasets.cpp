#include <warpvis/core/Log.h>
#include <warpvis/daemon/DatasetStore.h>
#include <warpvis/daemon/LiveDatasets.h>
#include <warpvis/grid/CellQuality.h>
#include <warpvis/stream/StepSource.h>
#include <warpvis/warp/Seams.h>
#include <warpvis/warp/Warp.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <optional>

namespace warpvis::daemon {

namespace {

// Live datasets' ids are apart from the catalog's (DatasetStore counts from 1).
constexpr std::uint64_t kLiveIdBase = std::uint64_t{1} << 62;

std::int64_t nodesOf(const protocol::PublishZone& z) {
  return z.dims[0] * z.dims[1] * z.dims[2];
}

// The same zones with the same dims: what a moved grid must keep.
bool sameLayout(const std::vector<protocol::PublishZone>& a, const std::vector<protocol::PublishZone>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const protocol::PublishZone& x, const protocol::PublishZone& y) { return x.dims == y.dims; });
}

// Node for node the same coordinates (a reconnecting publisher sends its grid again).
bool sameCoordinates(const std::vector<std::shared_ptr<const grid::Zone>>& a,
                     const std::vector<std::shared_ptr<const grid::Zone>>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const auto& x, const auto& y) { return x->coords() == y->coords(); });
}

}  // namespace

// Each field of a live dataset is an in-memory series (stream::MemoryStepSource) that keeps
// its newest steps; step indices are the dataset's (a field may skip a step). Snapshots read
// them through this Dataset view, and the step cache through OpenedDataset::fieldSteps. Its
// zones are not held here (the OpenedDataset has them, shared between snapshots):
// readScalars checks the indices itself.
class LiveSnapshot final : public dataset::Dataset {
 public:
  LiveSnapshot(const std::string& name, std::vector<std::string> fields, const std::vector<double>& times,
               std::size_t zones, std::vector<std::shared_ptr<const stream::MemoryStepSource>> series)
      : Dataset(contents(name, std::move(fields), times)), mZones(zones), mSeries(std::move(series)) {}

  Result<std::vector<float>> readScalars(std::size_t field, std::size_t step, std::size_t zone) const override {
    if (field >= fields().size() || step >= steps().size() || zone >= mZones) {
      return makeError(ErrorCode::InvalidArgument, name() + ": field " + std::to_string(field) + ", step " +
                                                       std::to_string(step) + ", zone " + std::to_string(zone) +
                                                       " is out of range");
    }
    if (step >= mSeries[field]->stepCount()) {
      return makeError(ErrorCode::NotFound, name() + ": field '" + fields()[field].name +
                                                "' was not published at step " + std::to_string(step));
    }
    return mSeries[field]->read(step, zone);
  }

 private:
  static Contents contents(const std::string& name, std::vector<std::string> fields, const std::vector<double>& times) {
    Contents c;
    c.name = name;
    c.format = dataset::GridFormat::Raw;
    for (auto& f : fields) c.fields.push_back({std::move(f)});
    for (double t : times) c.steps.push_back({t});
    return c;
  }
  std::size_t mZones;
  std::vector<std::shared_ptr<const stream::MemoryStepSource>> mSeries;
};

struct LiveRegistry::Live {
  std::string name;  // "live/NAME"
  std::vector<protocol::PublishZone> zones;
  std::vector<std::shared_ptr<const grid::Zone>> latestGrid;  // the last published coordinates
  std::uint64_t generation = 0;                               // of latestGrid
  // Set when a newer grid is published: the build of latestGrid's generation stops.
  std::shared_ptr<std::atomic<bool>> buildCancel = std::make_shared<std::atomic<bool>>(false);
  // The grid generation with a warp: what snapshots render with.
  std::uint64_t readyGeneration = 0, readyId = 0;
  std::vector<std::shared_ptr<const grid::Zone>> readyZones;
  std::vector<ZoneWarp> readyWarps;
  // The node volumes of readyZones (field summaries' weights), computed once per generation
  // with its warps: a snapshot per step shares them instead of integrating the grid again.
  std::vector<std::shared_ptr<const std::vector<float>>> readyWeights;

  // A parallel simulation (publish_grid's `ranks` > 1): each rank's own zones, its last grid and
  // how many grids it sent (a moved grid is built when every rank has sent its part of it), and
  // the steps whose parts are still coming in, oldest first.
  std::int64_t ranks = 1;
  struct RankGrid {
    std::vector<protocol::PublishZone> zones;
    std::vector<std::shared_ptr<const grid::Zone>> grid;
    std::uint64_t sent = 0;
  };
  std::vector<RankGrid> rankGrids;
  struct PendingStep {
    double time = 0.0;
    std::string field;
    std::vector<std::optional<std::vector<std::vector<float>>>> parts;  // per rank, per zone
    std::int64_t arrived = 0;
    bool lateReported = false;
    std::vector<std::int64_t> missing() const {
      std::vector<std::int64_t> m;
      for (std::size_t r = 0; r < parts.size(); ++r)
        if (!parts[r]) m.push_back(static_cast<std::int64_t>(r));
      return m;
    }
  };
  std::deque<PendingStep> pending;

  std::vector<std::string> fields;
  std::vector<double> times;                                      // every step published
  std::vector<std::shared_ptr<stream::MemoryStepSource>> series;  // per field
  std::shared_ptr<const OpenedDataset> snapshot;
  std::uint64_t version = 0;
};

LiveRegistry::LiveRegistry(LiveOptions options, render::SceneLimits limits, Metrics& metrics, Post post)
    : mOptions(options), mLimits(limits), mMetrics(metrics), mPost(std::move(post)) {}

LiveRegistry::~LiveRegistry() = default;

void LiveRegistry::stop() {
  std::lock_guard lock(mMutex);
  mStopping = true;
  for (auto& [name, live] : mLive) *live->buildCancel = true;
}

bool LiveRegistry::isLive(const std::string& name) {
  return name.rfind(kPrefix, 0) == 0;
}

Result<protocol::Published> LiveRegistry::publishGrid(const protocol::PublishGrid& request,
                                                      std::span<const std::uint8_t> payload, std::uint64_t lane) {
  const std::string full = kPrefix + request.dataset;
  const bool f32 = request.coords == "float32";
  // The zones from the payload (x y z per node, i fastest).
  std::vector<std::shared_ptr<const grid::Zone>> zones;
  std::size_t offset = 0;
  for (const protocol::PublishZone& z : request.zones) {
    const grid::Dims dims{z.dims[0], z.dims[1], z.dims[2]};
    if (auto ok = grid::validateDims(dims, 24, std::int64_t{1} << 40, full + " zone '" + z.name + "'"); !ok) {
      return ok.error();
    }
    std::vector<glm::dvec3> coords(static_cast<std::size_t>(dims.nodes()));
    const std::uint8_t* p = payload.data() + offset;
    if (f32) {
      for (std::size_t n = 0; n < coords.size(); ++n) {
        float xyz[3];
        std::memcpy(xyz, p + n * 12, 12);
        coords[n] = {xyz[0], xyz[1], xyz[2]};
      }
      offset += coords.size() * 12;
    } else {
      std::memcpy(coords.data(), p, coords.size() * 24);  // glm::dvec3 is three packed doubles
      offset += coords.size() * 24;
    }
    auto zone = grid::Zone::create(z.name, dims, std::move(coords));
    if (!zone) return makeError(ErrorCode::InvalidArgument, "publish_grid: " + zone.error().message);
    // A grid without volume has no warp: say so now, not when its warp fails on the builder.
    const glm::dvec3 extent = zone->bounds().size();
    if (!(extent.x > 0.0 && extent.y > 0.0 && extent.z > 0.0) || !std::isfinite(extent.x + extent.y + extent.z)) {
      return makeError(ErrorCode::InvalidArgument,
                       "publish_grid: " + full + " zone '" + z.name + "' spans " + std::to_string(extent.x) + " x " +
                           std::to_string(extent.y) + " x " + std::to_string(extent.z) +
                           ": a volume needs a finite, non-zero extent on every axis (a flat or 2D grid cannot be "
                           "ray cast)");
    }
    zones.push_back(std::make_shared<const grid::Zone>(std::move(*zone)));
  }

  std::shared_ptr<Live> live;
  std::uint64_t generation = 0;
  std::shared_ptr<std::atomic<bool>> cancel;
  {
    std::lock_guard lock(mMutex);
    auto it = mLive.find(full);
    const std::int64_t ranks = request.ranks.value_or(1);
    if (it != mLive.end() && it->second->ranks != ranks) {
      return makeError(ErrorCode::InvalidArgument, "publish_grid: " + full + " is published by " +
                                                       std::to_string(it->second->ranks) + " rank(s); this says " +
                                                       std::to_string(ranks) + " (publish under a new name)");
    }
    if (it == mLive.end()) {
      if (mLive.size() >= mOptions.maxDatasets) {
        return makeError(ErrorCode::LimitExceeded, "publish_grid: the daemon holds at most " +
                                                       std::to_string(mOptions.maxDatasets) + " live datasets");
      }
      live = std::make_shared<Live>();
      live->name = full;
      live->ranks = ranks;
      if (ranks == 1) live->zones = request.zones;
      live->rankGrids.resize(ranks > 1 ? static_cast<std::size_t>(ranks) : 0);
      mLive[full] = live;
    } else {
      live = it->second;
    }
    if (ranks > 1) {
      // One rank's part: the dataset's grid is every rank's, in rank order, once all are in.
      Live::RankGrid& mine = live->rankGrids[static_cast<std::size_t>(*request.rank)];
      if (mine.sent > 0) {
        if (!sameLayout(mine.zones, request.zones)) {
          return makeError(ErrorCode::InvalidArgument, "publish_grid: rank " + std::to_string(*request.rank) + " of " +
                                                           full + " published other zones or dims before");
        }
        if (sameCoordinates(zones, mine.grid)) {
          return protocol::Published{full, "grid", std::nullopt, 0.0, static_cast<std::int64_t>(live->generation),
                                     true};
        }
      } else {
        mine.zones = request.zones;
      }
      mine.grid = zones;
      ++mine.sent;
      std::uint64_t most = 0;
      for (const auto& g : live->rankGrids) most = std::max(most, g.sent);
      std::vector<std::int64_t> waiting;
      for (std::size_t r = 0; r < live->rankGrids.size(); ++r)
        if (live->rankGrids[r].sent < most) waiting.push_back(static_cast<std::int64_t>(r));
      if (!waiting.empty()) {
        protocol::Published p{full, "grid", std::nullopt, 0.0, static_cast<std::int64_t>(live->generation), false};
        p.waitingFor = std::move(waiting);
        return p;
      }
      zones.clear();
      std::vector<protocol::PublishZone> all;
      for (const auto& g : live->rankGrids) {
        zones.insert(zones.end(), g.grid.begin(), g.grid.end());
        all.insert(all.end(), g.zones.begin(), g.zones.end());
      }
      live->zones = std::move(all);
    } else if (!live->latestGrid.empty()) {
      if (!sameLayout(live->zones, request.zones)) {
        return makeError(
            ErrorCode::InvalidArgument,
            "publish_grid: " + full + " has other zones or dims; a moved grid keeps them (publish under a new name)");
      }
      if (sameCoordinates(zones, live->latestGrid)) {
        protocol::Published p{full, "grid", std::nullopt, 0.0, static_cast<std::int64_t>(live->generation), true};
        return p;
      }
    }
    live->latestGrid = zones;
    generation = ++live->generation;
    *live->buildCancel = true;  // the older grid's warps are not wanted any more
    live->buildCancel = std::make_shared<std::atomic<bool>>(mStopping);
    cancel = live->buildCancel;
  }
  mPost([this, live, generation, zones, cancel] { buildWarps(live, generation, zones, *cancel); }, lane);
  return protocol::Published{full, "grid", std::nullopt, 0.0, static_cast<std::int64_t>(generation), false};
}

void LiveRegistry::buildWarps(const std::shared_ptr<Live>& live, std::uint64_t generation,
                              std::vector<std::shared_ptr<const grid::Zone>> zones, const std::atomic<bool>& cancel) {
  {
    std::lock_guard lock(mMutex);
    if (generation != live->generation) return;  // a newer grid is already published
  }

  std::vector<ZoneWarp> warps;
  std::vector<grid::Aabb> boxes;
  for (const auto& zone : zones) boxes.push_back(zone->bounds());
  const std::vector<warp::Resolution> resolutions = warp::resolutionsForBudget(boxes, mOptions.warpVoxels);
  for (std::size_t z = 0; z < zones.size(); ++z) {
    const auto& zone = zones[z];
    warp::BuildParams params;
    params.resolution = resolutions[z];
    params.cancel = &cancel;  // a newer grid, or the daemon stopping
    const auto t0 = std::chrono::steady_clock::now();
    mMetrics.warpBuildsRunning++;
    auto w = warp::buildWarp(*zone, params);
    mMetrics.warpBuildsRunning--;
    if (!w) {
      if (w.error().code == ErrorCode::Cancelled) {
        mMetrics.warpBuildsCancelled++;
        log::info(live->name + ": warp of grid " + std::to_string(generation) +
                  " stopped (a newer grid was published, or the daemon stops)");
      } else {
        log::error(live->name + ": warp of the published grid failed: " + w.error().message);
      }
      return;
    }
    ZoneWarp zw;
    zw.warp = std::make_shared<const warp::Warp>(std::move(*w));
    zw.summary.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    zw.summary.resolution = {params.resolution.nx, params.resolution.ny, params.resolution.nz};
    zw.summary.method = warp::toString(params.method);
    warps.push_back(std::move(zw));
    mMetrics.warpCacheMisses++;
  }
  std::vector<std::shared_ptr<const std::vector<float>>> weights;
  for (const auto& zone : zones)
    weights.push_back(std::make_shared<const std::vector<float>>(grid::nodeVolumes(*zone)));
  std::vector<Listener> listeners;
  std::shared_ptr<const OpenedDataset> snapshot;
  {
    std::lock_guard lock(mMutex);
    if (generation <= live->readyGeneration) return;
    live->readyGeneration = generation;
    live->readyId = kLiveIdBase + mNextId++;
    live->readyZones = std::move(zones);
    live->readyWarps = std::move(warps);
    live->readyWeights = std::move(weights);
    listeners = refresh(*live);
    snapshot = live->snapshot;
  }
  log::info(live->name + ": grid generation " + std::to_string(generation) + " ready");
  notify(listeners, snapshot);
}

namespace {

// The values of `zones` from a step's payload, zone after zone (its size was checked).
std::vector<std::vector<float>> zoneValues(const std::vector<protocol::PublishZone>& zones,
                                           std::span<const std::uint8_t> payload) {
  std::vector<std::vector<float>> values;
  std::size_t offset = 0;
  for (const protocol::PublishZone& z : zones) {
    std::vector<float> v(static_cast<std::size_t>(nodesOf(z)));
    std::memcpy(v.data(), payload.data() + offset, v.size() * sizeof(float));
    offset += v.size() * sizeof(float);
    values.push_back(std::move(v));
  }
  return values;
}

std::string rankList(const std::vector<std::int64_t>& ranks) {
  std::string out;
  for (std::int64_t r : ranks) out += (out.empty() ? "" : ", ") + std::to_string(r);
  return out;
}

}  // namespace

Result<std::size_t> LiveRegistry::stepIndex(const Live& live, const protocol::PublishStep& request) const {
  const std::string& full = live.name;
  std::size_t step = 0;
  if (live.times.empty() || request.time > live.times.back()) {
    step = live.times.size();
  } else if (request.time == live.times.back()) {
    step = live.times.size() - 1;
  } else {
    return makeError(ErrorCode::InvalidArgument, "publish_step.time: " + std::to_string(request.time) +
                                                     " is before the last step's time " +
                                                     std::to_string(live.times.back()));
  }
  auto f = std::find(live.fields.begin(), live.fields.end(), request.field);
  if (f == live.fields.end() && live.fields.size() >= mOptions.maxFields) {
    // Each field holds a ring of steps: without a bound one publisher's new names grow memory.
    return makeError(ErrorCode::LimitExceeded, "publish_step.field: " + full + " has " +
                                                   std::to_string(live.fields.size()) +
                                                   " fields, the most a live dataset keeps (--live-fields); '" +
                                                   request.field + "' would be one more");
  }
  if (f != live.fields.end() && live.series[static_cast<std::size_t>(f - live.fields.begin())]->stepCount() > step) {
    return makeError(ErrorCode::InvalidArgument, "publish_step: field '" + request.field +
                                                     "' was already published at time " + std::to_string(request.time));
  }
  return step;
}

Result<std::size_t> LiveRegistry::commitStep(Live& live, const protocol::PublishStep& request,
                                             std::vector<std::vector<float>> values) {
  auto step = stepIndex(live, request);
  if (!step) return step.error();
  auto f = std::find(live.fields.begin(), live.fields.end(), request.field);
  const std::size_t field = static_cast<std::size_t>(f - live.fields.begin());
  std::shared_ptr<stream::MemoryStepSource> series =
      f != live.fields.end() ? live.series[field]
                             : std::make_shared<stream::MemoryStepSource>(live.name + " '" + request.field + "'",
                                                                          live.latestGrid, mOptions.ringSteps);
  auto index = series->publishAt(*step, request.time, std::move(values));
  if (!index) return makeError(index.error().code, "publish_step: " + index.error().message);
  if (*step == live.times.size()) live.times.push_back(request.time);
  if (f == live.fields.end()) {
    live.series.push_back(std::move(series));
    live.fields.push_back(request.field);
  }
  return *step;
}

Result<protocol::Published> LiveRegistry::publishStep(const protocol::PublishStep& request,
                                                      std::span<const std::uint8_t> payload) {
  const std::string full = kPrefix + request.dataset;
  std::vector<Listener> listeners;
  std::shared_ptr<const OpenedDataset> snapshot;
  protocol::Published published{full, "step", std::nullopt, request.time, 0, false};
  {
    std::lock_guard lock(mMutex);
    auto it = mLive.find(full);
    if (it == mLive.end()) {
      return makeError(ErrorCode::NotFound, "publish_step: " + full + " has no grid: send publish_grid first");
    }
    Live& live = *it->second;
    published.generation = static_cast<std::int64_t>(live.generation);
    std::vector<std::vector<float>> values;
    if (live.ranks > 1) {
      // A rank's part: held until every rank's part of (time, field) is in.
      auto rank = checkRank(live, request.rank, "publish_step");
      if (!rank) return rank.error();
      if (auto ok = stepIndex(live, request); !ok) return ok.error();
      auto part = std::find_if(live.pending.begin(), live.pending.end(), [&](const Live::PendingStep& p) {
        return p.time == request.time && p.field == request.field;
      });
      if (part == live.pending.end()) {
        if (live.pending.size() >= mOptions.ringSteps) {
          const Live::PendingStep& old = live.pending.front();
          log::warn(full + ": step at time " + std::to_string(old.time) + " of '" + old.field +
                    "' dropped unassembled: ranks " + rankList(old.missing()) + " never sent their parts (" +
                    std::to_string(live.pending.size()) + " steps waiting, --live-steps)");
          mMetrics.liveStepsDropped++;
          live.pending.pop_front();
        }
        live.pending.push_back({request.time, request.field, {}, 0, false});
        live.pending.back().parts.resize(static_cast<std::size_t>(live.ranks));
        part = std::prev(live.pending.end());
      }
      auto& slot = part->parts[static_cast<std::size_t>(*rank)];
      if (slot) {
        return makeError(ErrorCode::InvalidArgument, "publish_step: rank " + std::to_string(*rank) +
                                                         " already sent its part of '" + request.field + "' at time " +
                                                         std::to_string(request.time));
      }
      slot = zoneValues(live.rankGrids[static_cast<std::size_t>(*rank)].zones, payload);
      ++part->arrived;
      mMetrics.liveParts++;
      // Older steps still waiting when a later one's part comes: their missing ranks are late.
      for (auto older = live.pending.begin(); older != part; ++older) {
        if (older->lateReported) continue;
        older->lateReported = true;
        log::warn(full + ": step at time " + std::to_string(older->time) + " of '" + older->field +
                  "' waits for ranks " + rankList(older->missing()) + " (rank " + std::to_string(*rank) +
                  " is at time " + std::to_string(request.time) + ")");
      }
      if (part->arrived < live.ranks) {
        published.waitingFor = part->missing();
        return published;
      }
      for (auto& p : part->parts)
        for (auto& zone : *p) values.push_back(std::move(zone));
      live.pending.erase(part);
    } else {
      if (request.rank) {
        return makeError(ErrorCode::InvalidArgument,
                         "publish_step.rank: " + full + " is published by one publisher (its grid had no ranks)");
      }
      values = zoneValues(live.zones, payload);
    }
    auto step = commitStep(live, request, std::move(values));
    if (!step) return step.error();
    published.step = static_cast<std::int64_t>(*step);
    listeners = refresh(live);
    snapshot = live.snapshot;
  }
  notify(listeners, snapshot);
  return published;
}

Result<std::int64_t> LiveRegistry::checkRank(const Live& live, std::optional<std::int64_t> rank,
                                             const char* what) const {
  if (!rank) {
    return makeError(ErrorCode::InvalidArgument, std::string(what) + ".rank: required: " + live.name +
                                                     " is published by " + std::to_string(live.ranks) + " ranks");
  }
  if (*rank >= live.ranks) {
    return makeError(ErrorCode::InvalidArgument, std::string(what) + ".rank: " + std::to_string(*rank) +
                                                     " is not below the " + std::to_string(live.ranks) + " ranks of " +
                                                     live.name);
  }
  if (live.rankGrids[static_cast<std::size_t>(*rank)].sent == 0) {
    return makeError(ErrorCode::NotFound, std::string(what) + ": rank " + std::to_string(*rank) + " of " + live.name +
                                              " has sent no grid: send publish_grid first");
  }
  return *rank;
}

std::vector<LiveRegistry::Listener> LiveRegistry::refresh(Live& live) {
  if (live.readyGeneration == 0 || live.times.empty() || live.fields.empty()) return {};
  auto ds = std::make_shared<OpenedDataset>();
  ds->id = live.readyId;
  ds->name = live.name;
  ds->live = true;
  ds->liveVersion = ++live.version;
  ds->zones = live.readyZones;
  ds->warps = live.readyWarps;
  // Published zones are rendered as published (one block per rank, say): no seam splitting.
  for (const auto& z : live.readyZones)
    ds->sources.push_back({ds->sources.size(), grid::NodeRange::whole(z->dims()), true});
  std::vector<std::shared_ptr<const stream::MemoryStepSource>> series(live.series.begin(), live.series.end());
  ds->fieldSteps.assign(live.series.begin(), live.series.end());
  ds->data = std::make_shared<const LiveSnapshot>(live.name, live.fields, live.times, live.readyZones.size(),
                                                  std::move(series));
  ds->context.fields = live.fields;
  for (const auto& z : live.readyZones) {
    ds->context.zoneBoxes.push_back(z->bounds());
    ds->context.zoneDims.push_back(z->dims());
  }
  ds->nodeWeights = live.readyWeights;
  ds->context.steps = live.times.size();
  ds->context.limits = mLimits;
  ds->notes.push_back("live dataset: the newest " + std::to_string(mOptions.ringSteps) +
                      " steps of each field are kept");
  live.snapshot = ds;
  std::vector<Listener> out;
  for (const auto& [token, entry] : mListeners)
    if (entry.first == live.name) out.push_back(entry.second);
  return out;
}

void LiveRegistry::notify(const std::vector<Listener>& listeners,
                          const std::shared_ptr<const OpenedDataset>& snapshot) {
  if (!snapshot) return;
  for (const Listener& l : listeners) l(snapshot);
}

Result<std::vector<protocol::PublishZone>> LiveRegistry::zonesOf(const std::string& shortName,
                                                                 std::optional<std::int64_t> rank) const {
  std::lock_guard lock(mMutex);
  auto it = mLive.find(kPrefix + shortName);
  if (it == mLive.end()) {
    return makeError(ErrorCode::NotFound,
                     "publish_step: " + std::string(kPrefix) + shortName + " has no grid: send publish_grid first");
  }
  const Live& live = *it->second;
  if (live.ranks == 1) return live.zones;  // a rank given here is refused by publishStep, naming it
  auto r = checkRank(live, rank, "publish_step");
  if (!r) return r.error();
  return live.rankGrids[static_cast<std::size_t>(*r)].zones;
}

bool LiveRegistry::exists(const std::string& fullName) const {
  std::lock_guard lock(mMutex);
  return mLive.count(fullName) != 0;
}

std::shared_ptr<const OpenedDataset> LiveRegistry::current(const std::string& fullName) const {
  std::lock_guard lock(mMutex);
  auto it = mLive.find(fullName);
  return it == mLive.end() ? nullptr : it->second->snapshot;
}

std::vector<protocol::DatasetSummary> LiveRegistry::list() const {
  std::lock_guard lock(mMutex);
  std::vector<protocol::DatasetSummary> out;
  for (const auto& [name, live] : mLive) {
    std::string fields;
    for (const auto& f : live->fields) fields += (fields.empty() ? "" : ", ") + f;
    protocol::DatasetSummary d;
    d.name = name;
    d.description = "live: " + std::to_string(live->times.size()) + " steps" + (fields.empty() ? "" : " of " + fields) +
                    (live->readyGeneration ? "" : " (warp building)");
    out.push_back(std::move(d));
  }
  return out;
}

std::uint64_t LiveRegistry::subscribe(const std::string& fullName, Listener listener) {
  std::lock_guard lock(mMutex);
  const std::uint64_t token = mNextToken++;
  mListeners[token] = {fullName, std::move(listener)};
  return token;
}

void LiveRegistry::unsubscribe(std::uint64_t token) {
  std::lock_guard lock(mMutex);
  mListeners.erase(token);
}

}  // namespace warpvis::daemon
