#pragma once
// Playback of a step source through the GPU renderer: the prefetcher reads ahead on its thread,
// the render thread takes each step, uploads it and renders. Eulerian data keeps its warps: one
// build (or the caller's volumes), one upload for the whole playback. Lagrangian data (the
// source's movingGrid()) brings grids per step: their warps are built on the render thread (or
// taken from a small cache of recent steps, for scrubbing back and forth) and the renderer gets
// the new zones and warps; the build and re-upload are timed per step.
//
// Zones. One zone plays through a pixel-unpack upload of the prepared step in any format
// (ScalarUpload). Several zones are one multi-zone volume (VolumeRenderer::setVolumes): each
// zone's texels of the prepared step (one range over all of them) go into its atlas region as
// they are, one setScalars(zone, ScalarUpload) per zone, in any format.
//
// Failed steps (read errors) are an error for that step; the caller reports and goes on.

#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/stream/Prefetcher.h>
#include <warpvis/warp/Warp.h>

#include <chrono>
#include <deque>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace warpvis::stream {

struct PlaybackOptions {
  PrefetchOptions prefetch;
  // The warp of one zone (and of every step of a moving grid); several zones share its voxel
  // count as one budget, at one voxel spacing (warp::resolutionsForBudget).
  warp::BuildParams warp;
  // A fixed grid's volumes, already built (the pipeline's zone pieces), one per prefetched zone in
  // order; empty: built here from `warp`.
  std::vector<render::ZoneVolume> volumes;
  std::size_t warpCacheSteps = 4;             // moving grids: warps of recent grids kept
  std::chrono::milliseconds timeout{60'000};  // the longest wait for one step's read
};

struct PlaybackStats {
  std::size_t steps = 0;                              // frames rendered
  std::vector<std::pair<std::size_t, Error>> failed;  // steps that could not be shown
  std::size_t warpBuilds = 0, warpCacheHits = 0;
  std::size_t gridsUnchanged = 0;  // moving grids: steps on the grid already shown
  double warpBuildSeconds = 0.0;   // all builds
  double waitSeconds = 0.0;        // render thread waiting for reads
};

class Playback {
 public:
  // The renderer must outlive the playback; the warp of a fixed grid is built here.
  static Result<std::unique_ptr<Playback>> create(std::shared_ptr<const StepSource> source,
                                                  render::VolumeRenderer& renderer, const PlaybackOptions& options);

  // Shows `step` with `scene` (its step is set here, and one zone's `zone`; several zones keep
  // the scene's `zones`, indices of the prefetched zones). The prefetcher's playhead follows; an
  // out-of-order step is a scrub. A failed read is returned and recorded.
  Result<render::Frame> renderStep(std::size_t step, const render::Scene& scene);

  const PlaybackStats& stats() const { return mStats; }
  Prefetcher& prefetcher() { return *mPrefetcher; }
  const StepSource& source() const { return *mSource; }
  // The zones being shown, in prefetch order (for a moving grid, the last step's).
  const std::vector<std::shared_ptr<const grid::Zone>>& zones() const { return mZones; }
  grid::Aabb box() const;  // of every zone shown

 private:
  Playback() = default;
  Result<std::vector<std::shared_ptr<const warp::Warp>>> buildWarps(
      const std::vector<std::shared_ptr<const grid::Zone>>& zones);
  Result<void> showVolumes(const std::vector<std::shared_ptr<const grid::Zone>>& zones,
                           const std::vector<std::shared_ptr<const warp::Warp>>& warps);
  Result<void> showGrids(const PreparedStep& step);

  std::shared_ptr<const StepSource> mSource;
  render::VolumeRenderer* mRenderer = nullptr;
  PlaybackOptions mOptions;
  std::unique_ptr<Prefetcher> mPrefetcher;
  std::vector<std::size_t> mZoneIndices;  // of the source, as the prefetcher reads them
  std::vector<std::shared_ptr<const grid::Zone>> mZones;
  // Keyed by the grids' content (warp::gridHash of each zone).
  std::deque<std::pair<std::uint64_t, std::vector<std::shared_ptr<const warp::Warp>>>> mWarpCache;
  std::optional<std::uint64_t> mShownContent;  // the grids the renderer holds
  bool mMoving = false;
  PlaybackStats mStats;
};

}  // namespace warpvis::stream
