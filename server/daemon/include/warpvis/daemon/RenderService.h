#pragma once
// The render thread: it alone owns the EGL context and the GPU-resident volumes
// (GlFrameRenderer), and serves the sessions' requests as the FrameScheduler decides
// (FrameScheduler.h: latest wins, round-robin, playback, reused and dropped frames), with the
// dataset store as its step feed and an encoder pool beside it.

#include <warpvis/daemon/DatasetStore.h>
#include <warpvis/daemon/FrameScheduler.h>
#include <warpvis/daemon/Metrics.h>
#include <warpvis/egl/EglContext.h>
#include <warpvis/encode/EncoderPool.h>

#include <future>
#include <memory>
#include <thread>

namespace warpvis::daemon {

struct RenderServiceOptions {
  egl::ContextOptions context;
  int encoderThreads = 2;
  std::size_t gpuBudgetBytes = std::size_t{4} << 30;
  int maxEncodesInFlightPerSession = 2;
  std::int64_t bandSamples = SchedulerOptions{}.bandSamples;  // a costlier frame is drawn in bands
};

class RenderService {
 public:
  // Starts the render thread, creates the context on it and proves it with the GL self-test.
  static Result<std::unique_ptr<RenderService>> start(const RenderServiceOptions& options, DatasetStore& store,
                                                      Metrics& metrics);
  ~RenderService();  // stop()
  // Stops the render thread and the encoders (pending work is dropped). The object stays valid
  // (readers that finish later may still notify it). Idempotent.
  void stop();
  RenderService(const RenderService&) = delete;
  RenderService& operator=(const RenderService&) = delete;

  const egl::ContextInfo& contextInfo() const { return mContextInfo; }

  // The sessions' requests (FrameScheduler's).
  FrameScheduler& scheduler() { return *mScheduler; }

 private:
  RenderService(const RenderServiceOptions& options, DatasetStore& store, Metrics& metrics);
  void run(std::promise<Result<egl::ContextInfo>>& started);

  class PoolEncoder;
  RenderServiceOptions mOptions;
  Metrics& mMetrics;
  egl::ContextInfo mContextInfo;
  std::unique_ptr<PoolEncoder> mEncoder;
  std::unique_ptr<FrameScheduler> mScheduler;  // before the thread, after the encoder it calls
  std::thread mThread;
};

}  // namespace warpvis::daemon
