#pragma once
// The daemon's FrameRenderer: one VolumeRenderer per opened dataset (every zone of it in one
// volume), kept on the GPU under a byte budget (least recently used evicted, uploaded again when
// next used), with the shader variants shared by all of them. A moving grid's volume holds one
// grid generation at a time: a frame of another generation uploads that one's zones and warps
// (timed: FrameHeader::gridMs). Render thread only: it needs the thread's current EGL context.

#include <warpvis/daemon/ByteBudgetLru.h>
#include <warpvis/daemon/FrameScheduler.h>
#include <warpvis/render/VolumeRenderer.h>

namespace warpvis::daemon {

class GlFrameRenderer final : public FrameRenderer {
 public:
  GlFrameRenderer(std::size_t gpuBudgetBytes, Metrics& metrics);
  Result<RenderedFrame> render(const OpenedDataset& dataset, const ViewState& view, const stream::PreparedStep& step,
                               const GridGeneration* grid, std::optional<render::RowBand> band) override;
  // The scalar bar, over the whole frame.
  Result<void> finish(const OpenedDataset& dataset, const ViewState& view, image::Image& frame) override;

 private:
  struct Volume {
    std::unique_ptr<render::VolumeRenderer> renderer;
    std::uint64_t grid = 0;  // the GridGeneration::id it holds (0: the dataset's own zones)
  };
  Result<Volume*> volumeOf(const OpenedDataset& dataset);

  Metrics& mMetrics;
  ByteBudgetLru<Volume> mVolumes;
  std::shared_ptr<render::ProgramCache> mPrograms = std::make_shared<render::ProgramCache>();
};

}  // namespace warpvis::daemon
