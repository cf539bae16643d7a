#include <warpvis/stream/Playback.h>
#include <warpvis/stream/RenderUpload.h>
#include <warpvis/warp/Seams.h>
#include <warpvis/warp/WarpFile.h>

#include <algorithm>

namespace warpvis::stream {

namespace {
double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

Result<std::unique_ptr<Playback>> Playback::create(std::shared_ptr<const StepSource> source,
                                                   render::VolumeRenderer& renderer, const PlaybackOptions& options) {
  if (!source) return makeError(ErrorCode::InvalidArgument, "Playback: no step source");
  std::unique_ptr<Playback> p(new Playback());
  p->mSource = source;
  p->mRenderer = &renderer;
  p->mOptions = options;
  p->mZoneIndices = options.prefetch.zones;
  if (p->mZoneIndices.empty()) {
    for (std::size_t z = 0; z < source->zoneCount(); ++z) p->mZoneIndices.push_back(z);
  }
  const bool moving = options.prefetch.readGrids.value_or(source->movingGrid());
  if (moving && !options.volumes.empty()) {
    return makeError(ErrorCode::InvalidArgument,
                     "Playback: a moving grid builds its volumes per step; none can be given");
  }
  if (!options.volumes.empty() && options.volumes.size() != p->mZoneIndices.size()) {
    return makeError(ErrorCode::InvalidArgument, "Playback: " + std::to_string(options.volumes.size()) +
                                                     " volumes for " + std::to_string(p->mZoneIndices.size()) +
                                                     " zones");
  }
  PrefetchOptions prefetch = options.prefetch;
  prefetch.readGrids = moving;
  auto prefetcher = Prefetcher::create(source, prefetch);
  if (!prefetcher) return prefetcher.error();
  p->mPrefetcher = std::move(*prefetcher);
  if (moving) return p;

  // Eulerian: the zones and their warps, once for the whole playback.
  std::vector<std::shared_ptr<const warp::Warp>> warps;
  if (!options.volumes.empty()) {
    for (const render::ZoneVolume& v : options.volumes) {
      if (!v.zone || !v.warp)
        return makeError(ErrorCode::InvalidArgument, "Playback: a volume without its zone or warp");
      p->mZones.push_back(v.zone);
      warps.push_back(v.warp);
    }
  } else {
    for (std::size_t z : p->mZoneIndices) {
      auto zone = source->readGrid(options.prefetch.firstStep, z);
      if (!zone) return zone.error();
      p->mZones.push_back(std::make_shared<const grid::Zone>(std::move(*zone)));
    }
    auto built = p->buildWarps(p->mZones);
    if (!built) return built.error();
    warps = std::move(*built);
  }
  if (auto ok = p->showVolumes(p->mZones, warps); !ok) return ok.error();
  return p;
}

grid::Aabb Playback::box() const {
  grid::Aabb box = grid::Aabb::none();
  for (const auto& z : mZones) box.extend(z->bounds());
  return box;
}

Result<std::vector<std::shared_ptr<const warp::Warp>>> Playback::buildWarps(
    const std::vector<std::shared_ptr<const grid::Zone>>& zones) {
  std::vector<warp::Resolution> resolutions{mOptions.warp.resolution};
  if (zones.size() > 1) {
    std::vector<grid::Aabb> boxes;
    for (const auto& z : zones) boxes.push_back(z->bounds());
    resolutions = warp::resolutionsForBudget(boxes, mOptions.warp.resolution.voxels());
  }
  std::vector<std::shared_ptr<const warp::Warp>> warps;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < zones.size(); ++k) {
    warp::BuildParams params = mOptions.warp;
    params.resolution = resolutions[k];
    auto w = warp::buildWarp(*zones[k], params);
    if (!w) {
      if (zones.size() == 1) return w.error();
      return makeError(w.error().code, "zone " + std::to_string(mZoneIndices[k]) + ": " + w.error().message);
    }
    warps.push_back(std::make_shared<const warp::Warp>(std::move(*w)));
  }
  ++mStats.warpBuilds;
  mStats.warpBuildSeconds += secondsSince(t0);
  return warps;
}

Result<void> Playback::showVolumes(const std::vector<std::shared_ptr<const grid::Zone>>& zones,
                                   const std::vector<std::shared_ptr<const warp::Warp>>& warps) {
  if (zones.size() == 1) return mRenderer->setVolume(zones[0], warps[0]);
  std::vector<render::ZoneVolume> volumes;
  for (std::size_t k = 0; k < zones.size(); ++k) {
    // A moving grid's zones are whole dataset zones (seam splits are of fixed grids).
    volumes.push_back(
        {zones[k], warps[k], render::ZoneOrigin{mZoneIndices[k], grid::NodeRange::whole(zones[k]->dims())}});
  }
  return mRenderer->setVolumes(std::move(volumes));
}

namespace {
// The nodes of a step's zones: steps of one grid generation (a solver that writes a grid every
// few steps) have the same, and share one warp and one upload.
std::uint64_t contentOf(const std::vector<std::shared_ptr<const grid::Zone>>& zones) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& z : zones) h = (h ^ warp::gridHash(*z)) * 1099511628211ull;
  return h;
}
}  // namespace

Result<void> Playback::showGrids(const PreparedStep& step) {
  if (step.grids.size() != mZoneIndices.size()) {
    return makeError(ErrorCode::Internal, "Playback: a moving-grid step without its grids");
  }
  const std::uint64_t content = contentOf(step.grids);
  if (mShownContent && *mShownContent == content) {
    ++mStats.gridsUnchanged;  // the GPU holds this grid and its warps already
    return {};
  }
  std::vector<std::shared_ptr<const warp::Warp>> warps;
  auto hit = std::find_if(mWarpCache.begin(), mWarpCache.end(), [&](const auto& e) { return e.first == content; });
  if (hit != mWarpCache.end()) {
    warps = hit->second;
    ++mStats.warpCacheHits;
  } else {
    auto built = buildWarps(step.grids);
    if (!built) return built.error();
    warps = std::move(*built);
    mWarpCache.emplace_back(content, warps);
    while (mWarpCache.size() > std::max<std::size_t>(1, mOptions.warpCacheSteps)) mWarpCache.pop_front();
  }
  mZones = step.grids;
  if (auto ok = showVolumes(mZones, warps); !ok) return ok;
  mShownContent = content;
  return {};
}

Result<render::Frame> Playback::renderStep(std::size_t step, const render::Scene& sceneIn) {
  const auto t0 = std::chrono::steady_clock::now();
  auto prepared = mPrefetcher->get(step, mOptions.timeout);
  mStats.waitSeconds += secondsSince(t0);
  auto failed = [&](const Error& e) {
    mStats.failed.emplace_back(step, e);
    return e;
  };
  if (!prepared) return failed(prepared.error());
  const PreparedStep& p = **prepared;
  if (!p.grids.empty()) {
    if (auto ok = showGrids(p); !ok) return failed(ok.error());
  }
  render::Scene scene = sceneIn;
  scene.step = step;
  if (p.zones.size() == 1) {
    if (auto ok = mRenderer->setScalars(toUpload(p)); !ok) return failed(ok.error());
    scene.zone = p.zones[0];
  } else {
    // Every zone's texels as prepared (one range over all of them), into the atlas as they are.
    for (std::size_t k = 0; k < p.zones.size(); ++k) {
      render::ScalarUpload u = toUpload(p);
      u.texels = p.zoneBytes(k);
      if (auto ok = mRenderer->setScalars(k, u); !ok) return failed(ok.error());
    }
  }
  auto frame = mRenderer->render(scene);
  if (!frame) return failed(frame.error());
  ++mStats.steps;
  return frame;
}

}  // namespace warpvis::stream
