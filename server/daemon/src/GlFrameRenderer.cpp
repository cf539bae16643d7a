#include "GlFrameRenderer.h"

#include <warpvis/daemon/DatasetStore.h>
#include <warpvis/render/ScalarBar.h>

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

}  // namespace

GlFrameRenderer::GlFrameRenderer(std::size_t gpuBudgetBytes, Metrics& metrics)
    : mMetrics(metrics), mVolumes(gpuBudgetBytes) {}

Result<render::VolumeRenderer*> GlFrameRenderer::volumeOf(const OpenedDataset& dataset) {
  if (render::VolumeRenderer* found = mVolumes.find(dataset.id)) {
    mMetrics.gpuCacheHits++;
    return found;
  }
  mMetrics.gpuCacheMisses++;
  render::RendererOptions ro;
  ro.programs = mPrograms;  // variants compiled once for every dataset
  auto renderer = render::VolumeRenderer::create(ro);
  if (!renderer) return renderer.error();
  // Every zone of the dataset is one volume, rendered in one pass.
  std::vector<render::ZoneVolume> zones;
  for (std::size_t z = 0; z < dataset.zones.size(); ++z) {
    zones.push_back({dataset.zones[z], dataset.warps[z].warp,
                     render::ZoneOrigin{dataset.sources[z].datasetZone, dataset.sources[z].range}});
  }
  if (auto ok = (*renderer)->setVolumes(std::move(zones)); !ok) return ok.error();
  render::VolumeRenderer* volume = renderer->get();
  mMetrics.gpuEvictions += mVolumes.insert(dataset.id, std::move(*renderer), estimateBytes(dataset));
  return volume;
}

Result<RenderedFrame> GlFrameRenderer::render(const OpenedDataset& dataset, const ViewState& view,
                                              const stream::PreparedStep& step) {
  auto volume = volumeOf(dataset);
  if (!volume) return volume.error();
  render::VolumeRenderer& renderer = **volume;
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
  auto frame = renderer.render(scene, dataset.context.limits);
  mMetrics.scalarBytesUploaded += renderer.counters().scalarBytes - uploadedBefore;
  if (!frame) return frame.error();
  if (scene.scalarBar) {
    auto bar = render::drawScalarBar(frame->image, scene.transfer, dataset.context.fields[view.field]);
    if (!bar) return bar.error();
  }
  return RenderedFrame{std::move(frame->image), frame->stats.uploadSeconds + frame->stats.drawSeconds,
                       frame->stats.readbackSeconds};
}

}  // namespace warpvis::daemon
