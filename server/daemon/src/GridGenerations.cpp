// Moving grids in the daemon: each grid generation's zones and warps, built on the builder
// thread when a step of it is due (urgent) or read ahead of playback (normal), kept for a few
// generations and found again by content.
//
// A generation's rendered zones are cut from its grid by the ranges of generation 0's pieces
// (OpenedDataset::sources), so the step cache, the scene's zones and the GPU's atlas layout are
// the same for every generation; the seams found in generation 0 stay where they are, which is
// right for rigid and deforming motion that keeps the grid's topology (a moving O-grid stays
// closed at the same nodes).

#include <warpvis/core/Log.h>
#include <warpvis/daemon/DatasetStore.h>
#include <warpvis/grid/ZonePiece.h>
#include <warpvis/warp/WarpFile.h>

#include <chrono>

namespace warpvis::daemon {

namespace {

// Mixes `v` into `h` (splitmix64's finaliser on the sum): a generation's key over its zones'
// grid hashes and the warp request.
std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  std::uint64_t z = h + 0x9e3779b97f4a7c15ull + v;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t gridContentHash(const std::vector<std::shared_ptr<const grid::Zone>>& zones,
                              const std::vector<warp::Resolution>& resolutions, warp::Method method) {
  std::uint64_t h = mix(0, static_cast<std::uint64_t>(method));
  for (std::size_t z = 0; z < zones.size(); ++z) {
    const warp::Resolution& r = resolutions[z];
    h = mix(mix(h, warp::gridHash(*zones[z])), static_cast<std::uint64_t>(r.nx) << 40 ^
                                                   static_cast<std::uint64_t>(r.ny) << 20 ^
                                                   static_cast<std::uint64_t>(r.nz));
  }
  return h;
}

DatasetStore::GridFetch DatasetStore::fetchGrid(const std::shared_ptr<const OpenedDataset>& ds, std::size_t generation,
                                                std::function<void()> ready, WorkQueue::Priority priority) {
  if (generation == 0) return {ds->firstGrid, std::nullopt};
  const GridKey key{ds->id, generation};
  std::lock_guard lock(mGridMutex);
  for (auto it = mGrids.begin(); it != mGrids.end(); ++it) {
    if (it->first == key) {
      mGrids.splice(mGrids.begin(), mGrids, it);
      return {mGrids.front().second, std::nullopt};
    }
  }
  if (auto e = mGridErrors.find(key); e != mGridErrors.end()) {
    GridFetch out{nullptr, std::move(e->second)};
    mGridErrors.erase(e);
    return out;
  }
  auto& waiting = mGridsInFlight[key];
  const bool first = waiting.empty();
  waiting.push_back(ready ? std::move(ready) : [] {});
  if (first) {
    mBuilder.post(
        [this, ds, key, generation] {
          auto built = buildGrid(*ds, generation);
          std::vector<std::function<void()>> callbacks;
          {
            std::lock_guard g(mGridMutex);
            callbacks = std::move(mGridsInFlight[key]);
            mGridsInFlight.erase(key);
            if (built) {
              mGrids.emplace_front(key, *built);
              mGridsByContent[(*built)->contentHash] = *built;
              while (mGrids.size() > std::max<std::size_t>(1, mOptions.gridGenerations)) mGrids.pop_back();
              // Forget contents nobody holds any more.
              for (auto it = mGridsByContent.begin(); it != mGridsByContent.end();) {
                it = it->second.expired() ? mGridsByContent.erase(it) : std::next(it);
              }
            } else {
              log::warn(ds->name + ": " + built.error().message);
              mGridErrors[key] = built.error();
            }
          }
          for (auto& cb : callbacks) cb();
        },
        priority);
  }
  return {};
}

Result<std::shared_ptr<const GridGeneration>> DatasetStore::buildGrid(const OpenedDataset& ds, std::size_t generation) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string what = "grid generation " + std::to_string(generation);
  if (mGridCancel) return makeError(ErrorCode::Cancelled, what + ": the daemon is stopping");
  auto grid = ds.data->readGrid(generation);
  if (!grid) return makeError(grid.error().code, what + ": " + grid.error().message);
  auto out = std::make_shared<GridGeneration>();
  out->generation = generation;
  std::vector<warp::Resolution> resolutions;
  for (std::size_t z = 0; z < ds.zones.size(); ++z) {
    const ZoneSource& source = ds.sources[z];
    const grid::Zone& whole = (*grid)[source.datasetZone];
    std::shared_ptr<const grid::Zone> zone;
    if (source.whole) {
      zone = std::make_shared<const grid::Zone>(whole);
    } else {
      auto piece = grid::subZone(whole, source.range, ds.zones[z]->name());
      if (!piece) return makeError(piece.error().code, what + ": " + piece.error().message);
      zone = std::make_shared<const grid::Zone>(std::move(*piece));
    }
    const warp::Resolution& res = ds.warps[z].warp->res;
    out->contentHash = mix(mix(out->contentHash, warp::gridHash(*zone)), static_cast<std::uint64_t>(res.nx) << 40 ^
                                                                             static_cast<std::uint64_t>(res.ny) << 20 ^
                                                                             static_cast<std::uint64_t>(res.nz));
    out->zones.push_back(std::move(zone));
  }
  {
    // The same nodes and warp request as a generation still held: its warps (a periodic motion
    // coming back, a scrub to a generation evicted while a frame still held it).
    std::lock_guard lock(mGridMutex);
    if (auto it = mGridsByContent.find(out->contentHash); it != mGridsByContent.end()) {
      if (auto same = it->second.lock()) out->warps = same->warps;
    }
    out->id = mNextGridId++;
  }
  out->reused = !out->warps.empty();
  if (out->reused) {
    mMetrics.gridReuses++;
  } else {
    for (std::size_t z = 0; z < out->zones.size(); ++z) {
      warp::BuildParams params;
      params.resolution = ds.warps[z].warp->res;
      params.method = ds.warpMethod;
      params.cancel = &mGridCancel;
      auto zw = zoneWarp(*out->zones[z], params, {});
      if (!zw) return makeError(zw.error().code, what + " zone " + std::to_string(z) + ": " + zw.error().message);
      out->warps.push_back(std::move(*zw));
    }
    mMetrics.gridBuilds++;
  }
  out->buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  mMetrics.gridBuildSeconds.observe(out->buildSeconds);
  return std::shared_ptr<const GridGeneration>(std::move(out));
}

std::size_t DatasetStore::cachedGrids() {
  std::lock_guard lock(mGridMutex);
  return mGrids.size();
}

}  // namespace warpvis::daemon
