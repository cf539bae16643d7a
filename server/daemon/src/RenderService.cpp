#include <warpvis/daemon/RenderService.h>
#include <warpvis/selftest/TestPattern.h>

#include "GlFrameRenderer.h"

namespace warpvis::daemon {

// The encoder pool as the scheduler's encoder. Stopping it cancels queued encodes, whose
// callbacks call into the scheduler: it stops after the render thread (which submits to it)
// and before the scheduler goes.
class RenderService::PoolEncoder final : public FrameEncoder {
 public:
  explicit PoolEncoder(int threads) : mPool(std::make_unique<encode::EncoderPool>(threads)) {}
  void submit(std::shared_ptr<const image::Image> image, const encode::EncodeOptions& options, Done done) override {
    if (mPool) mPool->submit(std::move(image), options, std::move(done));
  }
  void submit(std::shared_ptr<encode::VideoStream> stream, std::shared_ptr<const image::Image> image,
              const encode::EncodeOptions& options, bool keyframe, Done done) override {
    if (mPool) mPool->submit(std::move(stream), std::move(image), options, keyframe, std::move(done));
  }
  void stop() { mPool.reset(); }  // render thread joined: nothing submits any more

 private:
  std::unique_ptr<encode::EncoderPool> mPool;
};

RenderService::RenderService(const RenderServiceOptions& options, DatasetStore& store, Metrics& metrics)
    : mOptions(options), mMetrics(metrics) {
  mEncoder = std::make_unique<PoolEncoder>(options.encoderThreads);
  SchedulerOptions so;
  so.maxEncodesInFlightPerSession = options.maxEncodesInFlightPerSession;
  so.bandSamples = options.bandSamples;
  mScheduler = std::make_unique<FrameScheduler>(
      store, *mEncoder, metrics, [] { return SteadyClock::now(); }, so);
}

Result<std::unique_ptr<RenderService>> RenderService::start(const RenderServiceOptions& options, DatasetStore& store,
                                                            Metrics& metrics) {
  std::unique_ptr<RenderService> service(new RenderService(options, store, metrics));
  std::promise<Result<egl::ContextInfo>> started;
  auto future = started.get_future();
  RenderService* self = service.get();
  service->mThread = std::thread([self, &started] { self->run(started); });
  auto info = future.get();
  if (!info) {
    service->mThread.join();
    return info.error();
  }
  service->mContextInfo = *info;
  return service;
}

RenderService::~RenderService() {
  stop();
}

void RenderService::stop() {
  mScheduler->stop();
  if (mThread.joinable()) mThread.join();
  mEncoder->stop();  // cancels queued encodes (their callbacks see an error and report it)
}

void RenderService::run(std::promise<Result<egl::ContextInfo>>& started) {
  auto context = egl::Context::create(mOptions.context);
  if (!context) {
    started.set_value(context.error());
    return;
  }
  auto pattern = selftest::renderTestPattern(256, 256);
  if (!pattern || pattern->mismatches != 0) {
    started.set_value(makeError(
        ErrorCode::Unavailable,
        "the GL self-test failed: " +
            (pattern ? std::to_string(pattern->mismatches) + " of 65536 pixels differ" : pattern.error().message)));
    return;
  }
  started.set_value(context->info());

  auto renderer = std::make_unique<GlFrameRenderer>(mOptions.gpuBudgetBytes, mMetrics);
  for (;;) {
    const std::uint64_t seen = mScheduler->workEpoch();
    if (mScheduler->stopped()) break;
    std::optional<TimePoint> nextDue;
    if (mScheduler->serveOne(*renderer, &nextDue)) continue;
    // Woken by requests, finished reads or encodes; at the latest when a playback is due.
    mScheduler->waitForWork(seen, nextDue, std::chrono::milliseconds(200));
  }
  renderer.reset();  // GL objects go while the context is still current
}

}  // namespace warpvis::daemon
