#pragma once
// Playback of a step source through the GPU renderer: the prefetcher reads ahead on its thread,
// the render thread takes each step, uploads it (ScalarUpload through a pixel-unpack buffer)
// and renders. Eulerian data keeps its warp: one build, one upload for the whole playback.
// Lagrangian data (the source's movingGrid()) brings a grid per step: its warp is built on the
// render thread (or taken from a small cache of recent steps, for scrubbing back and forth) and
// the renderer gets the new zone and warp; the build and re-upload are timed per step.
//
// Failed steps (read errors) are an error for that step; the caller reports and goes on.

#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/stream/Prefetcher.h>
#include <warpvis/warp/Warp.h>

#include <chrono>
#include <deque>
#include <memory>
#include <utility>
#include <vector>

namespace warpvis::stream {

struct PlaybackOptions {
  PrefetchOptions prefetch;
  warp::BuildParams warp;                     // the warp of the zone (and of every step of a moving grid)
  std::size_t warpCacheSteps = 4;             // moving grids: warps of recent steps kept
  std::chrono::milliseconds timeout{60'000};  // the longest wait for one step's read
};

struct PlaybackStats {
  std::size_t steps = 0;                              // frames rendered
  std::vector<std::pair<std::size_t, Error>> failed;  // steps that could not be shown
  std::size_t warpBuilds = 0, warpCacheHits = 0;
  double warpBuildSeconds = 0.0;  // all builds
  double waitSeconds = 0.0;       // render thread waiting for reads
};

class Playback {
 public:
  // The renderer must outlive the playback; the warp of a fixed grid is built here.
  static Result<std::unique_ptr<Playback>> create(std::shared_ptr<const StepSource> source,
                                                  render::VolumeRenderer& renderer, const PlaybackOptions& options);

  // Shows `step` with `scene` (its step and zone fields are set here). The prefetcher's playhead
  // follows; an out-of-order step is a scrub. A failed read is returned and recorded.
  Result<render::Frame> renderStep(std::size_t step, const render::Scene& scene);

  const PlaybackStats& stats() const { return mStats; }
  Prefetcher& prefetcher() { return *mPrefetcher; }
  const StepSource& source() const { return *mSource; }
  // The zone being shown (for a moving grid, the last step's).
  const grid::Zone& zone() const { return *mZone; }

 private:
  Playback() = default;
  Result<void> showGrid(const PreparedStep& step);

  std::shared_ptr<const StepSource> mSource;
  render::VolumeRenderer* mRenderer = nullptr;
  PlaybackOptions mOptions;
  std::unique_ptr<Prefetcher> mPrefetcher;
  std::shared_ptr<const grid::Zone> mZone;
  std::deque<std::pair<std::size_t, std::shared_ptr<const warp::Warp>>> mWarpCache;
  bool mMoving = false;
  PlaybackStats mStats;
};

}  // namespace warpvis::stream
