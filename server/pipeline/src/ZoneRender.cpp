#include <warpvis/pipeline/ZoneRender.h>
#include <warpvis/warp/ZoneRule.h>

#include <algorithm>
#include <cmath>

namespace warpvis::pipeline {

std::vector<render::ZoneVolume> volumesOf(const ZoneSet& set) {
  std::vector<render::ZoneVolume> volumes;
  for (const ZonePiece& p : set.pieces) volumes.push_back({p.zone, p.warp, render::ZoneOrigin{p.datasetZone, p.range}});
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

ZoneSetError measureZoneSetError(const ZoneSet& set, warp::Storage storage, std::int64_t samples, int threads) {
  ZoneSetError out;
  double totalVolume = 0.0;
  for (const ZonePiece& p : set.pieces) {
    const glm::dvec3 e = p.zone->bounds().size();
    totalVolume += e.x * e.y * e.z;
  }
  const double diagonal = set.box.diagonal();
  double n = 0.0, sum = 0.0, sq = 0.0;
  for (const ZonePiece& p : set.pieces) {
    const glm::dvec3 e = p.zone->bounds().size();
    const double share = totalVolume > 0.0 ? e.x * e.y * e.z / totalVolume : 1.0 / double(set.pieces.size());
    const auto k = std::max<std::int64_t>(std::llround(double(samples) * share), 4'000);
    const warp::WarpTexture texture = warp::pack(*p.warp, storage);
    out.textureBytes += texture.bytes();
    warp::WarpError err = warp::measureError(*p.zone, *p.warp, texture, {k, 1, threads});
    // Piece % → set %: the same absolute error over the set's diagonal.
    const double scale = err.diagonal / diagonal;
    const warp::ErrorStats& a = err.all;
    const double m = a.mean * scale, sd = a.stddev * scale, w = double(a.samples);
    n += w;
    sum += m * w;
    sq += (sd * sd + m * m) * w;
    out.all.samples += a.samples;
    out.all.p99 = std::max(out.all.p99, a.p99 * scale);
    out.all.max = std::max(out.all.max, a.max * scale);
    out.pieces.push_back(std::move(err));
  }
  if (n > 0.0) {
    out.all.mean = sum / n;
    out.all.stddev = std::sqrt(std::max(sq / n - out.all.mean * out.all.mean, 0.0));
  }
  return out;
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
  for (const ZonePiece& p : set.pieces) {
    auto locator = render::PointLocator::build(*p.zone, options.threads);
    if (!locator) return locator.error();
    r.mLocators.push_back(std::move(*locator));
    r.mRanks.push_back(warp::cellRanks(*p.zone, diagonal));
  }
  if (options.withBound) {
    r.mErrors = measureZoneSetError(set, options.storage, options.errorSamples, options.threads).pieces;
    for (std::size_t z = 0; z < n; ++z) {
      const warp::Warp& w = *set.pieces[z].warp;
      r.mFields.push_back({w.box, w.res.nx, w.res.ny, w.res.nz, r.mErrors[z].localMax});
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
