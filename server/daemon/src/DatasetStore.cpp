#include <warpvis/core/Log.h>
#include <warpvis/daemon/DatasetStore.h>
#include <warpvis/grid/CellQuality.h>
#include <warpvis/pipeline/ZoneSet.h>
#include <warpvis/warp/Seams.h>
#include <warpvis/warp/WarpFile.h>

#include <glm/geometric.hpp>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

namespace warpvis::daemon {

WorkQueue::WorkQueue(std::string name) : mName(std::move(name)), mThread([this] { run(); }) {}

WorkQueue::~WorkQueue() {
  stop();
}

void WorkQueue::stop() {
  {
    std::lock_guard lock(mMutex);
    mStopping = true;
  }
  mWake.notify_all();
  if (mThread.joinable()) mThread.join();
}

void WorkQueue::post(std::function<void()> job, Priority priority, Lane lane) {
  {
    std::lock_guard lock(mMutex);
    if (mStopping) return;  // stopped: nothing runs any more
    if (priority == Priority::Urgent) {
      mUrgent.push_back(std::move(job));
    } else {
      auto& jobs = mLanes[lane];
      if (jobs.empty() && mRunning != lane) mTurns.push_back(lane);  // a running lane rejoins when done
      jobs.push_back(std::move(job));
    }
    ++mPending;
  }
  mWake.notify_one();
}

std::size_t WorkQueue::pending() const {
  std::lock_guard lock(mMutex);
  return mPending;
}

void WorkQueue::run() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mMutex);
      mWake.wait(lock, [&] { return mStopping || mPending > 0; });
      if (mPending == 0) return;  // stopping and drained
      if (!mUrgent.empty()) {
        job = std::move(mUrgent.front());
        mUrgent.pop_front();
      } else {
        mRunning = mTurns.front();
        mTurns.pop_front();
        auto& jobs = mLanes.at(*mRunning);
        job = std::move(jobs.front());
        jobs.pop_front();
      }
      --mPending;
    }
    try {
      job();
    } catch (const std::exception& e) {
      log::error(mName + ": job failed: " + e.what());
    }
    job = nullptr;  // what it holds goes before the next job starts
    std::lock_guard lock(mMutex);
    if (mRunning) {
      // The lane's next job, if it has one, goes behind the lanes that asked meanwhile.
      auto it = mLanes.find(*mRunning);
      if (it->second.empty()) {
        mLanes.erase(it);
      } else {
        mTurns.push_back(*mRunning);
      }
      mRunning.reset();
    }
  }
}

namespace {

// A warp error over this much of a mean cell is a warning: a feature can be drawn in the next cell.
constexpr double kWarnCells = 0.5;

std::string number(double v) {
  std::ostringstream o;
  o << std::setprecision(3) << v;
  return o.str();
}

}  // namespace

std::optional<std::string> warpWarning(const grid::Zone& zone, const warp::Warp& warp, double maxErrorWorld,
                                       double& errorCells) {
  errorCells = 0.0;
  if (!(maxErrorWorld > 0.0)) return std::nullopt;  // not measured
  const std::vector<float> volumes = grid::nodeVolumes(zone);
  const grid::Dims& d = zone.dims();
  // The shortest grid edge that is not collapsed: how thin the thinnest cells are.
  double total = 0.0, thinnest = std::numeric_limits<double>::infinity();
  for (std::int64_t k = 0; k < d.nk; ++k)
    for (std::int64_t j = 0; j < d.nj; ++j)
      for (std::int64_t i = 0; i < d.ni; ++i) {
        const glm::dvec3& p = zone.node(i, j, k);
        for (const glm::dvec3* q :
             {i + 1 < d.ni ? &zone.node(i + 1, j, k) : nullptr, j + 1 < d.nj ? &zone.node(i, j + 1, k) : nullptr,
              k + 1 < d.nk ? &zone.node(i, j, k + 1) : nullptr}) {
          if (!q) continue;
          const double edge = glm::length(*q - p);
          if (edge > 0.0) thinnest = std::min(thinnest, edge);
        }
      }
  for (float v : volumes) total += double(v);
  if (!(total > 0.0) || d.cells() == 0) return std::nullopt;
  const double cell = std::cbrt(total / double(d.cells()));
  errorCells = maxErrorWorld / cell;
  if (errorCells <= kWarnCells) return std::nullopt;
  const glm::dvec3 e = warp.box.size();
  const double voxel = std::cbrt(e.x * e.y * e.z / double(warp.res.voxels()));
  std::string why;
  if (std::isfinite(thinnest) && voxel > 2.0 * thinnest) {
    why = "; its thinnest cells are " + number(voxel / thinnest) +
          "x thinner than the warp's voxels, which cannot follow them";
  }
  const grid::CellQuality q = grid::measureCells(zone);
  if (q.degenerate > 0)
    why += "; " + std::to_string(q.degenerate) + " degenerate cells (collapsed edges) have no inverse";
  if (q.inverted > 0) why += "; " + std::to_string(q.inverted) + " cells are folded (inverted)";
  // Doubling the voxels per axis (8× the budget) narrows a thin cell's share of a voxel by 2:
  // past a factor 8 no budget the daemon allows resolves it, and saying so is the honest advice.
  const bool unreachable = std::isfinite(thinnest) && voxel > 8.0 * thinnest;
  return "zone '" + zone.name() + "': the warp misplaces samples by up to " + number(errorCells) + " of a cell (" +
         number(maxErrorWorld) + " units)" + why +
         ". Features can be drawn in a neighbouring cell there: raise the warp voxels (Rendering, Warp voxels)" +
         (unreachable ? " to narrow it; cells this thin need a warp refined near them, which is not built yet" : "");
}

// One (dataset, warp) request's wanting: its tickets, and the flag its builds watch. A request
// nobody wants any more is cancelled and forgotten; a later open of it starts afresh.
struct DatasetStore::Demands {
  struct Demand {
    std::atomic<bool> cancel{false};
    int holders = 0;  // guarded by Demands::mutex
  };
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<Demand>> byKey;
  bool stopped = false;  // after stop(): every open is cancelled at once

  std::shared_ptr<Demand> take(const std::string& key) {
    std::lock_guard lock(mutex);
    auto& d = byKey[key];
    if (!d) d = std::make_shared<Demand>();
    if (stopped) d->cancel = true;
    ++d->holders;
    return d;
  }
  void release(const std::string& key, const std::shared_ptr<Demand>& d) {
    std::lock_guard lock(mutex);
    if (--d->holders > 0) return;
    d->cancel = true;
    if (auto it = byKey.find(key); it != byKey.end() && it->second == d) byKey.erase(it);
  }
  void cancelAll() {
    std::lock_guard lock(mutex);
    stopped = true;
    for (auto& [key, d] : byKey) d->cancel = true;
  }
};

namespace {
// The key of an open request in the open-dataset cache and the demand registry.
std::string openKey(const std::string& name, const WarpRequest& warp) {
  return name + "|" + std::to_string(warp.voxels) + "|" + warp::toString(warp.method);
}
}  // namespace

DatasetStore::DatasetStore(catalog::Catalog catalog, StoreOptions options, render::SceneLimits limits, Metrics& metrics)
    : mCatalog(std::move(catalog)),
      mOptions(std::move(options)),
      mLimits(limits),
      mMetrics(metrics),
      mDemands(std::make_shared<Demands>()),
      mLive(mOptions.live, limits, metrics, [this](std::function<void()> job, std::uint64_t lane) {
        mBuilder.post(std::move(job), WorkQueue::Priority::Normal, lane);
      }) {
  if (!mOptions.warpCacheDir.empty()) {
    // Writes a killed daemon left half done would stay forever.
    const warp::WarpCache cache(mOptions.warpCacheDir, mOptions.warpCacheBytes);
    if (const std::size_t stale = cache.removeStaleTemporaries(); stale > 0) {
      log::info("warp cache: removed " + std::to_string(stale) + " unfinished write(s) of processes that are gone");
    }
    // The bound may be lower than the last run's.
    if (const std::size_t evicted = cache.evictToLimit(); evicted > 0) {
      mMetrics.warpCacheEvictions += evicted;
      log::info("warp cache: removed " + std::to_string(evicted) + " least recently used warp(s) to stay within " +
                std::to_string(mOptions.warpCacheBytes >> 20) + " MiB");
    }
  }
}

DatasetStore::~DatasetStore() = default;

void DatasetStore::stop() {
  cancelOpens();  // builds stop within a task: joining the builder is bounded
  mLive.stop();
  mGridCancel = true;
  mBuilder.stop();
  mReader.stop();
}

void DatasetStore::cancelOpens() {
  mDemands->cancelAll();
}

DatasetStore::OpenTicket DatasetStore::open(const std::string& name, const WarpRequest& warp, ProgressFn progress,
                                            OpenedFn done, WorkQueue::Lane lane) {
  if (LiveRegistry::isLive(name)) {
    // After the warps queued before it: a grid published just now is ready by then.
    mBuilder.post(
        [this, name, progress = std::move(progress), done = std::move(done)] {
          auto snapshot = mLive.current(name);
          if (!snapshot) {
            const bool known = mLive.exists(name);
            return done(makeError(ErrorCode::NotFound,
                                  known ? name + ": no step published yet (or its warp failed)"
                                        : "no live dataset '" + name + "' (nothing was published under that name)"));
          }
          progress({"warp", 1.0, "ready"});
          done(std::move(snapshot));
        },
        WorkQueue::Priority::Normal, lane);
    return nullptr;  // a live dataset's warps are the registry's, built for every viewer
  }
  const std::string key = openKey(name, warp);
  auto demand = mDemands->take(key);
  mBuilder.post([this, name, warp, demand, progress = std::move(progress),
                 done = std::move(done)] { done(openNow(name, warp, progress, demand->cancel)); },
                WorkQueue::Priority::Normal, lane);
  // The ticket releases the demand when its last copy goes, wherever that is.
  return std::shared_ptr<const void>(new char(0), [demands = mDemands, key, demand](const void* p) {
    delete static_cast<const char*>(p);
    demands->release(key, demand);
  });
}

Result<std::shared_ptr<const OpenedDataset>> DatasetStore::openNow(const std::string& name, const WarpRequest& warp,
                                                                   const ProgressFn& progress,
                                                                   const std::atomic<bool>& cancel) {
  if (warp.voxels > mOptions.maxWarpVoxels) {
    return makeError(ErrorCode::LimitExceeded, "open.warp_voxels: " + std::to_string(warp.voxels) +
                                                   " is over the daemon's limit of " +
                                                   std::to_string(mOptions.maxWarpVoxels));
  }
  const std::string key = openKey(name, warp);
  {
    std::lock_guard lock(mOpenMutex);
    for (auto it = mOpen.begin(); it != mOpen.end(); ++it) {
      if (it->first == key) {
        mOpen.splice(mOpen.begin(), mOpen, it);  // most recently used first
        return mOpen.front().second;
      }
    }
  }
  const auto cancelled = [&] {
    mMetrics.warpBuildsCancelled++;
    return makeError(ErrorCode::Cancelled, name + ": the open was cancelled (nobody waits for it)");
  };
  if (cancel) return cancelled();  // abandoned while it waited in the queue
  auto entry = mCatalog.find(name);
  if (!entry) return entry.error();
  progress({"reading", 0.0, "reading " + (*entry)->path.filename().string()});
  dataset::OpenOptions openOptions = (*entry)->open;
  openOptions.maxBytes = mOptions.maxFileBytes;
  openOptions.guard = mCatalog.guard();  // every file the dataset names, at open and at every read
  auto data = dataset::openDataset((*entry)->path, openOptions);
  if (!data) return data.error();
  if ((*data)->fields().empty() || (*data)->steps().empty() || (*data)->zones().empty()) {
    return makeError(ErrorCode::BadData, name + ": the dataset has no field, step or zone to show");
  }

  auto ds = std::make_shared<OpenedDataset>();
  ds->name = name;
  ds->notes = (*data)->notes();
  const auto& zones = (*data)->zones();
  // The pipeline's pieces (zones that close on themselves split at their seams, flat zones left
  // out with a note); their warps come from one budget shared by all, through the cache below.
  for (const grid::Zone& zone : zones) {
    ds->context.zoneBoxes.push_back(zone.bounds());
    ds->context.zoneDims.push_back(zone.dims());
    ds->nodeWeights.push_back(std::make_shared<const std::vector<float>>(grid::nodeVolumes(zone)));
  }
  progress({"warp", 0.0, "looking for seams in " + std::to_string(zones.size()) + " zone(s)"});
  pipeline::ZoneSetOptions pieceOptions;
  pieceOptions.buildWarps = false;
  auto set = pipeline::prepareZoneSet(zones, pieceOptions);
  if (!set) return makeError(set.error().code, name + ": " + set.error().message);
  ds->notes.insert(ds->notes.end(), set->notes.begin(), set->notes.end());
  for (const pipeline::ZonePiece& p : set->pieces) {
    ds->zones.push_back(p.zone);
    ds->sources.push_back({p.datasetZone, p.range, p.whole});
  }
  std::shared_ptr<const dataset::Dataset> shared = std::move(*data);
  for (std::size_t f = 0; f < shared->fields().size(); ++f) {
    auto field = stream::DatasetStepSource::create(shared, f);
    if (!field) return field.error();
    std::vector<stream::PieceStepSource::Piece> pieces;
    // A moving grid's pieces are cut from each generation's grid, never from the first one.
    for (const pipeline::ZonePiece& p : set->pieces) {
      pieces.push_back({p.datasetZone, p.range, shared->movingGrid() ? nullptr : p.zone});
    }
    auto cut = stream::PieceStepSource::create(std::move(*field), std::move(pieces));
    if (!cut) return makeError(cut.error().code, name + ": " + cut.error().message);
    ds->fieldSteps.push_back(std::move(*cut));
  }
  std::vector<grid::Aabb> boxes;
  for (const auto& zone : ds->zones) boxes.push_back(zone->bounds());
  const std::vector<warp::Resolution> resolutions = warp::resolutionsForBudget(boxes, warp.voxels);
  for (std::size_t z = 0; z < ds->zones.size(); ++z) {
    const std::shared_ptr<const grid::Zone>& zone = ds->zones[z];
    warp::BuildParams params;
    params.resolution = resolutions[z];
    params.method = warp.method;
    params.cancel = &cancel;
    const double zoneShare = 1.0 / double(ds->zones.size());
    auto report = [&, z](double f) {
      progress({"warp", (double(z) + f) * zoneShare,
                "warp " + params.resolution.toString() + " of zone " + std::to_string(z + 1) + "/" +
                    std::to_string(ds->zones.size())});
    };
    auto zw = zoneWarp(*zone, params, report);
    if (!zw && zw.error().code == ErrorCode::Cancelled) return cancelled();
    if (!zw) return zw.error();
    if (auto warning = warpWarning(*zone, *zw->warp, zw->maxErrorWorld, zw->summary.errorMaxCells)) {
      ds->warnings.push_back(*warning);
    }
    ds->warps.push_back(std::move(*zw));
  }
  ds->warpMethod = warp.method;
  if (shared->movingGrid()) {
    auto first = std::make_shared<GridGeneration>();
    first->zones = ds->zones;
    first->warps = ds->warps;
    first->costReported = true;  // the open reported it
    std::vector<warp::Resolution> res;
    for (const ZoneWarp& w : ds->warps) res.push_back(w.warp->res);
    first->contentHash = gridContentHash(first->zones, res, warp.method);
    ds->firstGrid = std::move(first);
    std::lock_guard lock(mGridMutex);  // a later generation back at the first grid finds its warps
    mGridsByContent[ds->firstGrid->contentHash] = ds->firstGrid;
    ds->notes.push_back("a moving grid of " + std::to_string(shared->gridGenerations()) +
                        " generations: each one's warps are built when playback nears it (kept: " +
                        std::to_string(mOptions.gridGenerations) + ")");
  }
  for (const dataset::FieldInfo& f : shared->fields()) ds->context.fields.push_back(f.name);
  ds->context.steps = shared->steps().size();
  ds->context.limits = mLimits;
  ds->data = shared;
  progress({"warp", 1.0, "ready"});

  std::lock_guard lock(mOpenMutex);
  ds->id = mNextId++;
  mOpen.emplace_front(key, ds);
  while (mOpen.size() > mOptions.openDatasets) mOpen.pop_back();  // sessions holding one keep it alive
  return std::shared_ptr<const OpenedDataset>(ds);
}

Result<ZoneWarp> DatasetStore::zoneWarp(const grid::Zone& zone, const warp::BuildParams& params,
                                        const std::function<void(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  ZoneWarp zw;
  if (!mOptions.warpCacheDir.empty()) {
    warp::WarpCache cache(mOptions.warpCacheDir, mOptions.warpCacheBytes);
    mMetrics.warpBuildsRunning++;
    auto lookup = cache.get(zone, params, warp::Storage::Float32, {100'000, 1, 0}, progress);
    mMetrics.warpBuildsRunning--;
    if (!lookup) return lookup.error();
    auto w = warp::warpFromStored(lookup->warp);
    if (!w) return w.error();
    zw.warp = std::make_shared<const warp::Warp>(std::move(*w));
    zw.summary.cached = lookup->hit;
    zw.summary.errorMeanPct = lookup->warp.error.mean;
    zw.summary.errorMaxPct = lookup->warp.error.max;
    (lookup->hit ? mMetrics.warpCacheHits : mMetrics.warpCacheMisses)++;
    if (lookup->waited) mMetrics.warpCacheWaits++;
    mMetrics.warpCacheEvictions += lookup->evicted;
  } else {
    mMetrics.warpBuildsRunning++;
    auto w = warp::buildWarp(zone, params, std::int64_t{8} << 30, progress);
    mMetrics.warpBuildsRunning--;
    if (!w) return w.error();
    zw.warp = std::make_shared<const warp::Warp>(std::move(*w));
    mMetrics.warpCacheMisses++;
  }
  zw.summary.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  zw.summary.resolution = {params.resolution.nx, params.resolution.ny, params.resolution.nz};
  zw.summary.method = warp::toString(params.method);
  zw.maxErrorWorld = zw.summary.errorMaxPct / 100.0 * glm::length(zone.bounds().size());
  return zw;
}

StepFetch DatasetStore::fetch(const std::shared_ptr<const OpenedDataset>& ds, std::size_t field, std::size_t stepIndex,
                              const std::vector<std::size_t>& zones, ScalarFormat format,
                              const std::function<void()>& ready) {
  StepFetch out = fetchScalars(ds, field, stepIndex, zones, format, ready);
  if (!ds->firstGrid || out.error) return out;
  // A moving grid's step is in when its generation is built too (asked for alongside the read).
  GridFetch grid = fetchGrid(ds, ds->data->gridGeneration(stepIndex), ready, WorkQueue::Priority::Urgent);
  if (grid.error) {
    out.step = nullptr;
    out.error = std::move(grid.error);
  } else if (!grid.grid) {
    out.step = nullptr;  // waiting for the build; `ready` comes when it is in
  }
  out.grid = std::move(grid.grid);
  return out;
}

StepFetch DatasetStore::fetchScalars(const std::shared_ptr<const OpenedDataset>& ds, std::size_t field,
                                     std::size_t stepIndex, const std::vector<std::size_t>& zones, ScalarFormat format,
                                     const std::function<void()>& ready) {
  StepKey key{ds->id, field, stepIndex, format, zones};
  StepFetch out;
  {
    std::lock_guard lock(mStepMutex);
    if (auto it = mSteps.find(key); it != mSteps.end()) {
      mStepLru.splice(mStepLru.begin(), mStepLru, it->second.lru);
      out.step = it->second.step;
      return out;
    }
    if (auto e = mStepErrors.find(key); e != mStepErrors.end()) {
      out.error = std::move(e->second);
      mStepErrors.erase(e);
      return out;
    }
    queueRead(ds, key, ready, WorkQueue::Priority::Urgent);
  }
  return out;
}

void DatasetStore::readAhead(const std::shared_ptr<const OpenedDataset>& ds, std::size_t field,
                             const std::vector<std::size_t>& steps, const std::vector<std::size_t>& zones,
                             ScalarFormat format) {
  std::size_t nodes = 0;
  for (std::size_t z : zones) nodes += static_cast<std::size_t>(ds->zones[z]->dims().nodes());
  const std::size_t footprint = nodes * bytesPerValue(format);
  {
    std::lock_guard lock(mStepMutex);
    for (std::size_t k = 0; k < steps.size(); ++k) {
      if ((k + 1) * footprint > mOptions.stepCacheBytes / 2) break;
      const StepKey key{ds->id, field, steps[k], format, zones};
      if (mSteps.count(key) || mStepErrors.count(key)) continue;
      queueRead(ds, key, nullptr, WorkQueue::Priority::Normal);
    }
  }
  if (!ds->firstGrid || !mOptions.gridReadAhead) return;
  // A moving grid's next generations, built while this one plays; as many as leave the shown
  // one and the one before it in the cache (gridGenerations - 2, at least one).
  const std::size_t room = std::max<std::size_t>(1, mOptions.gridGenerations > 2 ? mOptions.gridGenerations - 2 : 1);
  std::vector<std::size_t> generations;
  for (std::size_t step : steps) {
    const std::size_t g = ds->data->gridGeneration(step);
    if (g == 0 || std::find(generations.begin(), generations.end(), g) != generations.end()) continue;
    if (generations.size() == room) break;
    generations.push_back(g);
  }
  for (std::size_t g : generations) fetchGrid(ds, g, nullptr, WorkQueue::Priority::Normal);
}

void DatasetStore::queueRead(const std::shared_ptr<const OpenedDataset>& ds, const StepKey& key,
                             std::function<void()> ready, WorkQueue::Priority priority) {
  auto& waiting = mInFlight[key];
  const bool first = waiting.empty();
  waiting.push_back(ready ? std::move(ready) : [] {});
  if (!first) return;  // already being read
  const auto& [id, field, stepIndex, format, zones] = key;
  mReader.post(
      [this, ds, key, field = field, stepIndex = stepIndex, zones = zones, format = format] {
        // The rendered zones' values, one conversion with one range over all of them (a seam
        // piece's values are its dataset zone's, read once for all its pieces).
        std::uint64_t bytesRead = 0;
        Result<stream::PreparedStep> prepared =
            readPreparedStep(*ds->fieldSteps[field], stepIndex, stream::StepRead{zones, format, {}, false}, bytesRead);
        mMetrics.stepBytesRead += bytesRead;
        std::vector<std::function<void()>> callbacks;
        {
          std::lock_guard lock(mStepMutex);
          callbacks = std::move(mInFlight[key]);
          mInFlight.erase(key);
          if (prepared) {
            mMetrics.stepReads++;
            mMetrics.stepBytesPrepared += prepared->bytes.size();
            auto shared = std::make_shared<const stream::PreparedStep>(std::move(*prepared));
            mStepBytes += shared->footprint();
            mStepLru.push_front(key);
            mSteps[key] = CachedStep{shared, mStepLru.begin()};
            // Evict least recently used steps (renders hold their own reference while they use one).
            while (mStepBytes > mOptions.stepCacheBytes && mStepLru.size() > 1) {
              const StepKey old = mStepLru.back();
              mStepLru.pop_back();
              mStepBytes -= mSteps[old].step->footprint();
              mSteps.erase(old);
            }
          } else {
            mMetrics.stepReadFailures++;
            mStepErrors[key] = prepared.error();
          }
        }
        for (auto& cb : callbacks) cb();
      },
      priority);
}

std::size_t DatasetStore::cachedStepBytes() const {
  std::lock_guard lock(mStepMutex);
  return mStepBytes;
}

}  // namespace warpvis::daemon
