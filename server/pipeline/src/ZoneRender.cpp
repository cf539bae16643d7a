#include <warpvis/pipeline/ZoneRender.h>
#include <warpvis/warp/ZoneRule.h>

#include <algorithm>
#include <cmath>

namespace warpvis::pipeline {

std::vector<render::ZoneVolume> volumesOf(const ZoneSet& set) {
  std::vector<render::ZoneVolume> volumes;
  for (const ZonePiece& p : set.pieces) volumes.push_back({p.zone, p.warp});
  return volumes;
}

Result<void> loadZoneSet(render::VolumeRenderer& renderer, const ZoneSet& set,
                         const std::vector<std::vector<float>>& values, std::uint64_t step) {
  if (values.size() != set.pieces.size()) {
    return makeError(ErrorCode::InvalidArgument, std::to_string(values.size()) + " scalar arrays for " +
                                                     std::to_string(set.pieces.size()) + " zones");
  }
  if (auto ok = renderer.setVolumes(volumesOf(set)); !ok) return ok;
  for (std::size_t z = 0; z < values.size(); ++z) {
    if (auto ok = renderer.setScalars(z, values[z], step); !ok) return ok;
  }
  return {};
}

Result<ZoneReference> ZoneReference::build(const ZoneSet& set, const std::vector<std::vector<float>>& values,
                                           const Options& options) {
  if (values.size() != set.pieces.size()) {
    return makeError(ErrorCode::InvalidArgument, std::to_string(values.size()) + " scalar arrays for " +
                                                     std::to_string(set.pieces.size()) + " zones");
  }
  ZoneReference r;
  const std::size_t n = set.pieces.size();
  r.mLocators.reserve(n);
  r.mFields.reserve(n);
  const double diagonal = set.box.diagonal();
  const std::int64_t samples = std::max<std::int64_t>(options.errorSamples / std::int64_t(n), 4'000);
  for (const ZonePiece& p : set.pieces) {
    auto locator = render::PointLocator::build(*p.zone, options.threads);
    if (!locator) return locator.error();
    r.mLocators.push_back(std::move(*locator));
    r.mRanks.push_back(warp::cellRanks(*p.zone, diagonal));
    if (options.withBound) {
      warp::WarpError e =
          warp::measureError(*p.zone, *p.warp, warp::pack(*p.warp, options.storage), {samples, 1, options.threads});
      r.mFields.push_back({p.warp->box, p.warp->res.nx, p.warp->res.ny, p.warp->res.nz, e.localMax});
      r.mErrors.push_back(std::move(e));
    }
  }
  for (std::size_t z = 0; z < n; ++z) {
    r.mZones.push_back({&r.mLocators[z], values[z], r.mRanks[z], options.withBound ? &r.mFields[z] : nullptr});
  }
  return r;
}

Result<render::ReferenceImage> ZoneReference::render(const render::Scene& scene, int threads) const {
  return render::renderReference(scene, std::span<const render::ReferenceZone>(mZones), {threads, nullptr});
}

double predictedRmse(const render::ReferenceImage& reference) {
  double sq = 0.0;
  for (float b : reference.bound) sq += double(b) * double(b);
  return 255.0 * std::sqrt(sq / double(std::max<std::size_t>(reference.bound.size(), 1)));
}

}  // namespace warpvis::pipeline
