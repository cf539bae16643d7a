#include "GlFrameRenderer.h"

#include <warpvis/daemon/DatasetStore.h>
#include <warpvis/render/ScalarBar.h>

#include <chrono>

namespace warpvis::daemon {

namespace {

// What a dataset's volume holds on the GPU at most.
std::size_t estimateBytes(const OpenedDataset& ds) {
  std::size_t bytes = 0;
  for (std::size_t z = 0; z < ds.zones.size(); ++z) {
    const auto& w = *ds.warps[z].warp;
    const auto& d = ds.zones[z]->dims();
    // RGBA32F warp at worst, the scalar texture and the step kept for precision changes.
    bytes += static_cast<std::size_t>(w.res.voxels()) * 16 + static_cast<std::size_t>(d.ni) * d.nj * d.nk * 8;
  }
  return bytes;
}

// Every zone of a dataset (or of a moving grid's generation) as one volume, rendered in one pass.
std::vector<render::ZoneVolume> volumesOf(const OpenedDataset& ds,
                                          const std::vector<std::shared_ptr<const grid::Zone>>& zones,
                                          const std::vector<ZoneWarp>& warps) {
  std::vector<render::ZoneVolume> out;
  for (std::size_t z = 0; z < zones.size(); ++z) {
    out.push_back({zones[z], warps[z].warp, render::ZoneOrigin{ds.sources[z].datasetZone, ds.sources[z].range}});
  }
  return out;
}

}  // namespace

GlFrameRenderer::GlFrameRenderer(std::size_t gpuBudgetBytes, Metrics& metrics)
    : mMetrics(metrics), mVolumes(gpuBudgetBytes) {}

Result<GlFrameRenderer::Volume*> GlFrameRenderer::volumeOf(const OpenedDataset& dataset) {
  if (Volume* found = mVolumes.find(dataset.id)) {
    mMetrics.gpuCacheHits++;
    return found;
  }
  mMetrics.gpuCacheMisses++;
  render::RendererOptions ro;
  ro.programs = mPrograms;  // variants compiled once for every dataset
  auto renderer = render::VolumeRenderer::create(ro);
  if (!renderer) return renderer.error();
  if (auto ok = (*renderer)->setVolumes(volumesOf(dataset, dataset.zones, dataset.warps)); !ok) return ok.error();
  auto volume = std::make_unique<Volume>(Volume{std::move(*renderer), 0});
  Volume* held = volume.get();
  mMetrics.gpuEvictions += mVolumes.insert(dataset.id, std::move(volume), estimateBytes(dataset));
  mMetrics.gpuResidentBytes = static_cast<std::int64_t>(mVolumes.bytes());
  return held;
}

Result<RenderedFrame> GlFrameRenderer::render(const OpenedDataset& dataset, const ViewState& view,
                                              const stream::PreparedStep& step, const GridGeneration* grid,
                                              std::optional<render::RowBand> band) {
  auto volume = volumeOf(dataset);
  if (!volume) return volume.error();
  render::VolumeRenderer& renderer = *(*volume)->renderer;
  // A moving grid's step on another generation than the volume holds: that generation's zones
  // and warps replace them (the scalars follow below, as for any step).
  const std::uint64_t wanted = grid ? grid->id : 0;
  bool gridChanged = false;
  double gridUploadSeconds = 0.0;
  if ((*volume)->grid != wanted) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto& zones = grid ? grid->zones : dataset.zones;
    const auto& warps = grid ? grid->warps : dataset.warps;
    if (auto ok = renderer.setVolumes(volumesOf(dataset, zones, warps)); !ok) return ok.error();
    (*volume)->grid = wanted;
    gridChanged = true;
    gridUploadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    mMetrics.gridUploads++;
    mMetrics.gridUploadSeconds.observe(gridUploadSeconds);
  }
  const std::uint64_t uploadedBefore = renderer.counters().scalarBytes;
  const std::vector<std::size_t>& zones = step.zones;
  const std::uint64_t stepId = (static_cast<std::uint64_t>(view.field) << 32) | view.scene.step;
  const bool resampled = view.scene.mode == render::RenderMode::Resampled;
  for (std::size_t k = 0; k < zones.size(); ++k) {
    // The prepared texels go to the GPU as they are (no float copy kept); resampled mode
    // resamples the float values on the CPU.
    Result<void> ok;
    if (resampled) {
      ok = renderer.setScalars(zones[k], step.zoneValues(k), stepId);
    } else {
      render::ScalarUpload upload;
      upload.format = step.format;
      upload.texels = step.zoneBytes(k);
      upload.decodeScale = step.decodeScale();
      upload.decodeBias = step.decodeBias();
      upload.missingCode = step.nanCode;
      upload.step = stepId;
      ok = renderer.setScalars(zones[k], upload);
    }
    if (!ok) return ok.error();
  }
  // The renderer's zones are the rendered ones: the visible dataset zones' pieces.
  render::Scene scene = view.scene;
  scene.scalarPrecision = step.format;
  scene.zones = zones.size() == dataset.zones.size() ? std::vector<std::size_t>{} : zones;
  auto frame = renderer.render(scene, dataset.context.limits, band);
  mMetrics.scalarBytesUploaded += renderer.counters().scalarBytes - uploadedBefore;
  if (!frame) return frame.error();
  return RenderedFrame{std::move(frame->image), frame->stats.uploadSeconds + frame->stats.drawSeconds,
                       frame->stats.readbackSeconds, gridChanged, gridUploadSeconds};
}

Result<void> GlFrameRenderer::finish(const OpenedDataset& dataset, const ViewState& view, image::Image& frame) {
  if (!view.scene.scalarBar) return {};
  auto bar = render::drawScalarBar(frame, view.scene.transfer, dataset.context.fields[view.field]);
  if (!bar) return bar.error();
  return {};
}

}  // namespace warpvis::daemon
