#pragma once
// The daemon's FrameRenderer: one VolumeRenderer per opened dataset (every zone of it in one
// volume), kept on the GPU under a byte budget (least recently used evicted, uploaded again when
// next used), with the shader variants shared by all of them. Render thread only: it needs the
// thread's current EGL context.

#include <warpvis/daemon/ByteBudgetLru.h>
#include <warpvis/daemon/FrameScheduler.h>
#include <warpvis/render/VolumeRenderer.h>

namespace warpvis::daemon {

class GlFrameRenderer final : public FrameRenderer {
 public:
  GlFrameRenderer(std::size_t gpuBudgetBytes, Metrics& metrics);
  Result<RenderedFrame> render(const OpenedDataset& dataset, const ViewState& view,
                               const stream::PreparedStep& step) override;

 private:
  Result<render::VolumeRenderer*> volumeOf(const OpenedDataset& dataset);

  Metrics& mMetrics;
  ByteBudgetLru<render::VolumeRenderer> mVolumes;
  std::shared_ptr<render::ProgramCache> mPrograms = std::make_shared<render::ProgramCache>();
};

}  // namespace warpvis::daemon
