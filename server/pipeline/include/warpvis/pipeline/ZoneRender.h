#pragma once
// The renderers fed from a ZoneSet: its pieces and their scalars into a GPU VolumeRenderer (one
// zone: setVolume; several: setVolumes), and the multi-zone exact reference with each piece's
// locator, cell ranks and, for the image-error bound, its measured warp error.

#include <warpvis/pipeline/ZoneSet.h>
#include <warpvis/render/ReferenceRenderer.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/warp/WarpError.h>
#include <warpvis/warp/WarpTexture.h>

#include <vector>

namespace warpvis::pipeline {

// The pieces as the renderer's volumes (zone and warp), in order.
std::vector<render::ZoneVolume> volumesOf(const ZoneSet& set);

// setVolume(s) and the step's scalars of every piece.
Result<void> loadZoneSet(render::VolumeRenderer& renderer, const ZoneSet& set,
                         const std::vector<std::vector<float>>& values, std::uint64_t step);

// The §4 error of every piece's warp and of the set as a whole. Monte Carlo points are shared
// out by the pieces' box volumes (at least 4000 a piece), so the pooled figures weigh each part
// of the dataset by its size, as one warp's would; they are in % of the set's box diagonal.
// Pooled p99 is the largest piece's p99: an upper bound of the pooled one (no piece has more
// than 1 % of its points above it).
struct ZoneSetError {
  std::vector<warp::WarpError> pieces;
  warp::ErrorStats all;
  std::size_t textureBytes = 0;  // of the packed warps the error was measured on
};
ZoneSetError measureZoneSetError(const ZoneSet& set, warp::Storage storage, std::int64_t samples, int threads = 0);

class ZoneReference {
 public:
  struct Options {
    bool withBound = false;                          // measure each piece's warp error for the bound
    warp::Storage storage = warp::Storage::Unorm16;  // the texture whose error is measured
    std::int64_t errorSamples = 200'000;             // Monte Carlo points, shared by the pieces
    int threads = 0;
  };
  // `set` and `values` must outlive the reference.
  static Result<ZoneReference> build(const ZoneSet& set, const std::vector<std::vector<float>>& values,
                                     const Options& options);
  Result<render::ReferenceImage> render(const render::Scene& scene, int threads = 0) const;
  // Per piece with Options::withBound: the §4 error of its warp.
  const std::vector<warp::WarpError>& errors() const { return mErrors; }

 private:
  std::vector<render::PointLocator> mLocators;
  std::vector<std::vector<float>> mRanks;
  std::vector<warp::WarpError> mErrors;
  std::vector<render::WarpErrorField> mFields;
  std::vector<render::ReferenceZone> mZones;
};

// RMS of a reference image's per-pixel bound, in 8-bit units (the P of VolumeAccuracyGLTest).
double predictedRmse(const render::ReferenceImage& reference);

}  // namespace warpvis::pipeline
