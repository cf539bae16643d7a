#pragma once
// The render thread: it alone owns the EGL context and the GPU-resident volumes, and serves the
// sessions' requests.
//
// Scheduling. Each session has one slot holding its latest view; a new request replaces what is
// waiting (latest wins: 100 camera updates in a burst render a few frames, the last with the
// last camera). Slots are served round-robin, one frame at a time. A slot is skipped while its
// time step is still being read (the reader thread wakes the loop when it is in) and while two
// of its frames are still being encoded, so no session builds a queue. A request whose scene,
// field and encoding equal the last rendered one is answered with that frame again (new request
// id), not re-rendered. Playback is a slot state: at 1/fps intervals the slot's step advances
// and it becomes due; a camera change during playback applies to the next played frame.
//
// GPU memory: one VolumeRenderer per (opened dataset, zone), kept in an LRU under a byte budget
// (warp + scalar textures); evicted volumes are uploaded again when next used.

#include <warpvis/daemon/DatasetStore.h>
#include <warpvis/daemon/Metrics.h>
#include <warpvis/daemon/ViewState.h>
#include <warpvis/egl/EglContext.h>
#include <warpvis/encode/EncoderPool.h>

#include <chrono>
#include <condition_variable>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

namespace warpvis::daemon {

struct FrameReport {
  std::optional<std::int64_t> requestId;
  std::size_t step = 0;
  double renderSeconds = 0, encodeSeconds = 0, queueSeconds = 0;
  std::size_t bytes = 0;
  bool reused = false;  // an unchanged scene: the last frame sent again
  float warpErrorPx = 0;
};

// What the render service talks to: the session. Called from the render or encoder threads.
class RenderClient {
 public:
  virtual ~RenderClient() = default;
  virtual void frameReady(std::shared_ptr<const std::vector<std::uint8_t>> message, const FrameReport& report) = 0;
  virtual void renderFailed(std::optional<std::int64_t> requestId, const protocol::ProtocolError& error) = 0;
  virtual void playStateChanged(std::optional<std::int64_t> requestId, const protocol::PlayState& state) = 0;
};

struct RenderServiceOptions {
  egl::ContextOptions context;
  int encoderThreads = 2;
  std::size_t gpuBudgetBytes = std::size_t{4} << 30;
  int maxEncodesInFlightPerSession = 2;
};

struct PlayRequest {
  double fps = 10.0;
  std::size_t first = 0, last = 0;  // inclusive
  std::size_t stride = 1;
  bool loop = true;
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

  std::uint64_t addSession(std::weak_ptr<RenderClient> client);
  void removeSession(std::uint64_t session);

  // The latest view of a session (replaces one still waiting).
  void submit(std::uint64_t session, std::shared_ptr<const OpenedDataset> dataset, const ViewState& view,
              std::optional<std::int64_t> requestId);
  // Starts playback from the view's step (or `first` when outside the range).
  void play(std::uint64_t session, std::shared_ptr<const OpenedDataset> dataset, const ViewState& view,
            const PlayRequest& request, std::optional<std::int64_t> requestId);
  // Stops playback; returns the step it stopped at (nullopt when not playing).
  std::optional<std::size_t> pause(std::uint64_t session, std::optional<std::int64_t> requestId);

  struct Counters {
    std::uint64_t rendered = 0, reused = 0, coalesced = 0, gpuResident = 0;
    std::size_t gpuBytes = 0;
  };
  Counters counters() const;

  struct Slot;

 private:
  RenderService(const RenderServiceOptions& options, DatasetStore& store, Metrics& metrics);
  void run(std::promise<Result<egl::ContextInfo>>& started);
  void serve(Slot& slot, std::unique_lock<std::mutex>& lock);
  struct Gpu;
  std::unique_ptr<Gpu> mGpu;  // render thread only

  RenderServiceOptions mOptions;
  DatasetStore& mStore;
  Metrics& mMetrics;
  egl::ContextInfo mContextInfo;

  mutable std::mutex mMutex;
  std::condition_variable mWake;
  std::map<std::uint64_t, std::shared_ptr<Slot>> mSlots;
  std::uint64_t mNextSession = 1, mLastServed = 0;
  std::uint64_t mDataEpoch = 0;  // bumped whenever a step read finishes
  bool mStopping = false;
  Counters mCounters;

  std::unique_ptr<encode::EncoderPool> mEncoders;
  std::thread mThread;
};

}  // namespace warpvis::daemon
