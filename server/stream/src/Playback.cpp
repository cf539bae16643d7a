#include <warpvis/stream/Playback.h>
#include <warpvis/stream/RenderUpload.h>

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
  p->mMoving = options.prefetch.readGrids.value_or(source->movingGrid());
  PrefetchOptions prefetch = options.prefetch;
  prefetch.readGrids = p->mMoving;
  auto prefetcher = Prefetcher::create(source, prefetch);
  if (!prefetcher) return prefetcher.error();
  p->mPrefetcher = std::move(*prefetcher);
  if (!p->mMoving) {
    // Eulerian: one zone, one warp, for the whole playback.
    auto zone = source->readGrid(options.prefetch.firstStep, options.prefetch.zone);
    if (!zone) return zone.error();
    p->mZone = std::make_shared<const grid::Zone>(std::move(*zone));
    const auto t0 = std::chrono::steady_clock::now();
    auto w = warp::buildWarp(*p->mZone, options.warp);
    if (!w) return w.error();
    p->mStats.warpBuilds = 1;
    p->mStats.warpBuildSeconds = secondsSince(t0);
    if (auto ok = renderer.setVolume(p->mZone, std::make_shared<const warp::Warp>(std::move(*w))); !ok) {
      return ok.error();
    }
  }
  return p;
}

Result<void> Playback::showGrid(const PreparedStep& step) {
  if (!step.grid) return makeError(ErrorCode::Internal, "Playback: a moving-grid step without its grid");
  std::shared_ptr<const warp::Warp> w;
  auto hit = std::find_if(mWarpCache.begin(), mWarpCache.end(), [&](const auto& e) { return e.first == step.step; });
  if (hit != mWarpCache.end()) {
    w = hit->second;
    ++mStats.warpCacheHits;
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    auto built = warp::buildWarp(*step.grid, mOptions.warp);
    if (!built) return built.error();
    ++mStats.warpBuilds;
    mStats.warpBuildSeconds += secondsSince(t0);
    w = std::make_shared<const warp::Warp>(std::move(*built));
    mWarpCache.emplace_back(step.step, w);
    while (mWarpCache.size() > std::max<std::size_t>(1, mOptions.warpCacheSteps)) mWarpCache.pop_front();
  }
  mZone = step.grid;
  return mRenderer->setVolume(step.grid, w);
}

Result<render::Frame> Playback::renderStep(std::size_t step, const render::Scene& sceneIn) {
  const auto t0 = std::chrono::steady_clock::now();
  auto prepared = mPrefetcher->get(step, mOptions.timeout);
  mStats.waitSeconds += secondsSince(t0);
  if (!prepared) {
    mStats.failed.emplace_back(step, prepared.error());
    return prepared.error();
  }
  const PreparedStep& p = **prepared;
  if (mMoving) {
    if (auto ok = showGrid(p); !ok) {
      mStats.failed.emplace_back(step, ok.error());
      return ok.error();
    }
  }
  if (auto ok = mRenderer->setScalars(toUpload(p)); !ok) {
    mStats.failed.emplace_back(step, ok.error());
    return ok.error();
  }
  render::Scene scene = sceneIn;
  scene.step = step;
  scene.zone = mOptions.prefetch.zone;
  auto frame = mRenderer->render(scene);
  if (!frame) {
    mStats.failed.emplace_back(step, frame.error());
    return frame.error();
  }
  ++mStats.steps;
  return frame;
}

}  // namespace warpvis::stream
