#pragma once
// Which session's frame is rendered next, and what happens to it: the render service's policy,
// apart from the GPU, the disk and the clock it drives, so unit tests run it on a fake clock,
// steps they release by hand, a renderer that draws nothing and an encoder they complete in any
// order — no EGL, no sockets, no threads.
//
// Policy. Each session has one slot holding its latest view; a new request replaces what is
// waiting (latest wins: 100 camera updates in a burst render a few frames, the last with the
// last camera). Slots are served round-robin, one frame at a time. A slot is skipped while its
// time step is still being read (a finished read makes it ready again) and while
// maxEncodesInFlightPerSession of its frames are being encoded, so no session builds a queue.
// A request whose dataset, field, scene and encoding equal the last delivered frame's is
// answered with that frame again (new request id), not re-rendered. Frames finish encoding out
// of order on several threads: one older than a frame already delivered is dropped.
//
// Playback is a slot state: at 1/fps intervals of the clock the slot's step advances and it
// becomes due. The next step is due one period after the last due time, or at once when that
// has passed: playback slower than its fps runs as fast as frames render, and a frame late by
// many periods does not bring the missed ones in a burst. A camera change
// during playback applies to the next played frame. Before a played step renders, the next
// readAheadSteps steps of its progression (stride, wrap-around) are asked of the step feed, so
// their reads overlap this render.
//
// Video (a view whose quality format is h264 or vp9). The session has one stream (an encoder
// with its references); its frames are encoded one at a time in order and every packet encoded
// is delivered: a video frame is never dropped after encoding, so the decoder never lacks a
// reference. Latest wins before rendering instead — a video slot is not served while
// maxEncodesInFlightPerSession of its frames are being encoded or not yet written to the socket
// (FrameReport::sent), so a slow link renders fewer frames rather than queueing or dropping
// them. The next frame is a keyframe when the client asks (requestKeyframe), on a new dataset,
// and whenever the stream's encoder opens (its first frame: a new session, a reconnect; a new
// size or rate control). An unchanged scene is encoded again (a tiny delta), not resent. Once
// no frame has followed a video frame for stillAfter and the slot is not playing, that frame is
// sent again as a still (JPEG q90 or PNG, the header's `still` flag), so compression artefacts
// never stay on screen.
//
// Costly frames are drawn in bands. A frame whose cost (render::frameSamples) exceeds
// bandSamples is drawn a band of rows per turn, each band costing about bandSamples, and the
// round-robin serves the other slots between its bands: a small frame beside the heaviest
// allowed one waits for one band, not for the whole frame. A new request of the slot drops the
// frame being banded (latest wins); a playing slot's next step waits for it.

#include <warpvis/core/Result.h>
#include <warpvis/daemon/Metrics.h>
#include <warpvis/daemon/ViewState.h>
#include <warpvis/encode/Encode.h>
#include <warpvis/encode/Video.h>
#include <warpvis/image/Image.h>
#include <warpvis/protocol/Protocol.h>
#include <warpvis/stream/Quantize.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace warpvis::daemon {

struct OpenedDataset;
struct GridGeneration;

using SteadyClock = std::chrono::steady_clock;
using TimePoint = SteadyClock::time_point;
// The time the scheduler reads: steady_clock::now in the daemon, a fake clock in tests.
using ClockFn = std::function<TimePoint()>;

struct FrameReport {
  std::optional<std::int64_t> requestId;
  std::size_t step = 0;
  double renderSeconds = 0, encodeSeconds = 0, queueSeconds = 0;
  std::size_t bytes = 0;
  bool reused = false;  // an unchanged scene: the last frame sent again
  float warpErrorPx = 0;
  // A video session's frame: the client must deliver it (never replace it by a newer one) and
  // call this once it is written, or will never be (the connection closed). Empty otherwise.
  std::function<void()> sent = {};
};

// What the scheduler talks to: the session. Called from the render or encoder threads.
class RenderClient {
 public:
  virtual ~RenderClient() = default;
  virtual void frameReady(std::shared_ptr<const std::vector<std::uint8_t>> message, const FrameReport& report) = 0;
  virtual void renderFailed(std::optional<std::int64_t> requestId, const protocol::ProtocolError& error) = 0;
  virtual void playStateChanged(std::optional<std::int64_t> requestId, const protocol::PlayState& state) = 0;
};

struct PlayRequest {
  double fps = 10.0;
  std::size_t first = 0, last = 0;  // inclusive
  std::size_t stride = 1;
  bool loop = true;
};

// One step of some rendered zones, prepared for the GPU: in, still being read, or failed. A
// moving grid's step is in when its grid generation (zones and warps) is built too.
struct StepFetch {
  std::shared_ptr<const stream::PreparedStep> step;  // the zones asked, in that order, one range
  std::shared_ptr<const GridGeneration> grid;        // a moving grid's generation of the step; else null
  std::optional<Error> error;                        // the read (or the grid's build) failed
  bool ready() const { return step != nullptr; }
};

// Where the steps come from (DatasetStore in the daemon).
class StepFeed {
 public:
  virtual ~StepFeed() = default;
  // The step of `zones` (rendered zones of `dataset`, ascending) at (field, step) in `format`
  // when it is in (with its grid generation, for a moving grid). Else the read (or build) is
  // queued and `ready` is called (on any thread) when it finishes; `error` says it failed
  // (once: asking again retries).
  virtual StepFetch fetch(const std::shared_ptr<const OpenedDataset>& dataset, std::size_t field, std::size_t step,
                          const std::vector<std::size_t>& zones, ScalarFormat format,
                          const std::function<void()>& ready) = 0;
  // The steps playback reaches next, in the order it reaches them: queue the reads of those
  // neither in nor being read (and a moving grid's next generations), as far as the feed's
  // memory allows (a hint; nobody waits).
  virtual void readAhead(const std::shared_ptr<const OpenedDataset>& dataset, std::size_t field,
                         const std::vector<std::size_t>& steps, const std::vector<std::size_t>& zones,
                         ScalarFormat format) = 0;
};

// The format a view's steps are prepared in: the scene's scalar precision, except float32 for
// resampled mode (it resamples float values on the CPU).
ScalarFormat stepFormat(const ViewState& view);

struct RenderedFrame {
  image::Image image;
  double drawSeconds = 0.0;      // uploads and the draw
  double readbackSeconds = 0.0;  // the image back from the GPU
  // A moving grid: the frame changed the GPU's grid generation, in gridUploadSeconds.
  bool gridChanged = false;
  double gridUploadSeconds = 0.0;
};

// Draws a frame on the render thread (GlFrameRenderer in the daemon).
class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // `step` holds the scalars of the rendered zones to draw (those of the view's visible dataset
  // zones) at the view's step, in stepFormat(view); `grid`, a moving grid's generation of that
  // step (null: the dataset's own zones and warps).
  // With `band`, only those rows (RenderedFrame::image is band->rows high), each pixel as in
  // the whole frame.
  virtual Result<RenderedFrame> render(const OpenedDataset& dataset, const ViewState& view,
                                       const stream::PreparedStep& step, const GridGeneration* grid,
                                       std::optional<render::RowBand> band) = 0;
  // What is drawn over the whole frame once all of it is in (the scalar bar).
  virtual Result<void> finish(const OpenedDataset& /*dataset*/, const ViewState& /*view*/, image::Image& /*frame*/) {
    return {};
  }
};

// Encodes frames off the render thread (the EncoderPool in the daemon). `done` is called once
// per frame, on any thread.
class FrameEncoder {
 public:
  virtual ~FrameEncoder() = default;
  using Done = std::function<void(Result<encode::Encoded>)>;
  virtual void submit(std::shared_ptr<const image::Image> image, const encode::EncodeOptions& options, Done done) = 0;
  // A frame of a video session: encoded by `stream` (VideoStream::encode with `keyframe`) after
  // the stream's frames submitted before it, one at a time.
  virtual void submit(std::shared_ptr<encode::VideoStream> stream, std::shared_ptr<const image::Image> image,
                      const encode::EncodeOptions& options, bool keyframe, Done done) = 0;
};

struct SchedulerOptions {
  int maxEncodesInFlightPerSession = 2;
  // Playback asks the feed for this many steps beyond the one it renders, before rendering it,
  // so reading and converting them overlaps the render (the feed bounds it by its memory).
  int readAheadSteps = 3;
  // A frame of more samples than this is drawn in bands of about this many (0: never). 2^27 is
  // ~0.4 s of llvmpipe on 2 cores (3.6·10^8 samples/s) and a few ms of a GPU.
  std::int64_t bandSamples = std::int64_t{1} << 27;
  // A video session's last frame is sent again as a still once nothing has followed it for this
  // long: longer than the gaps between the frames of a drag (a few tens of ms), short enough to
  // read as the picture settling.
  std::chrono::milliseconds stillAfter{250};
};

// The rendered zones whose dataset zone is listed in `zones` (ascending; empty: all).
std::vector<std::size_t> visibleZones(const OpenedDataset& dataset, const std::vector<std::size_t>& zones);

class FrameScheduler {
 public:
  // The feed and the encoder must outlive the scheduler (encodes still running call back into it).
  FrameScheduler(StepFeed& steps, FrameEncoder& encoder, Metrics& metrics, ClockFn clock,
                 SchedulerOptions options = {});
  ~FrameScheduler();
  FrameScheduler(const FrameScheduler&) = delete;
  FrameScheduler& operator=(const FrameScheduler&) = delete;

  // Any thread.
  std::uint64_t addSession(std::weak_ptr<RenderClient> client);
  void removeSession(std::uint64_t session);
  // The latest view of a session (replaces one still waiting).
  void submit(std::uint64_t session, std::shared_ptr<const OpenedDataset> dataset, const ViewState& view,
              std::optional<std::int64_t> requestId);
  // Starts playback from the view's step (or `first` when outside the range); due at once.
  void play(std::uint64_t session, std::shared_ptr<const OpenedDataset> dataset, const ViewState& view,
            const PlayRequest& request, std::optional<std::int64_t> requestId);
  // Stops playback; returns the step it stopped at (nullopt when not playing).
  std::optional<std::size_t> pause(std::uint64_t session);
  // The session's next video frame is a keyframe.
  void requestKeyframe(std::uint64_t session);

  // Frames asked for and not yet delivered: slots with a view waiting (or a band between its
  // turns) plus frames in the encoder. The load a fleet's readiness probe reports.
  std::size_t queued() const;

  struct Counters {
    std::uint64_t rendered = 0, reused = 0, coalesced = 0;
    std::uint64_t keyframes = 0, stills = 0;  // video frames encoded as keyframes, stills sent
  };
  Counters counters() const;

  // The render thread. Serves the next ready slot — renders its frame (handing it to the
  // encoder), sends the last frame again, reports its failure, or puts it back to wait for its
  // step — and returns true; false when no slot is ready, with the time the next playback falls
  // due in `nextDue` (nullopt: none).
  bool serveOne(FrameRenderer& renderer, std::optional<TimePoint>* nextDue = nullptr);

  // How the render thread idles. Changes whenever a slot may have become ready (a request, a
  // finished read or encode, stop).
  std::uint64_t workEpoch() const;
  // Returns once workEpoch() differs from `seen`, or at `deadline` (steady clock), or after `cap`.
  void waitForWork(std::uint64_t seen, std::optional<TimePoint> deadline, std::chrono::milliseconds cap);
  // Wakes waitForWork for good (the render thread is stopping).
  void stop();
  bool stopped() const;

  struct Slot;

 private:
  struct Job;
  struct Waker;
  struct Banded;
  std::optional<Job> takeJob(std::optional<TimePoint>* nextDue);  // lock held
  void serve(Job& job, FrameRenderer& renderer);
  // The bands a frame is drawn in (1: whole).
  int bandsFor(const Job& job) const;
  // Draws the banded frame's next band; puts it back in its slot, or delivers it after the last.
  void drawBand(Job& job, std::unique_ptr<Banded> banded, FrameRenderer& renderer);
  // A whole frame drawn: its header, the encoder, the playback's next step.
  void deliver(Job& job, const StepFetch& step, RenderedFrame frame, TimePoint started);
  void failJob(const Job& job, const Error& error);
  // After a played frame: the slot's next step, or the end of playback (told to the client
  // unless announceEnd is false: then the caller tells it after the frame). Lock held.
  void advancePlayback(const Job& job, std::unique_lock<std::mutex>& lock, bool announceEnd = true);
  void resend(Job& job, TimePoint started);
  // A video slot: `image` into the slot's stream (after its earlier frames); the still too.
  void submitVideo(Job& job, std::shared_ptr<const image::Image> image, const encode::EncodeOptions& options,
                   bool keyframe, protocol::FrameHeader header, TimePoint started, double renderSeconds,
                   std::optional<protocol::PlayState> endState);
  // The still of a video slot's last frame (its stillDue passed).
  void sendStill(Job& job);
  // `image`: a video session's frame (kept for its still and for an unchanged scene); else null.
  void encoded(const std::shared_ptr<Slot>& slot, Result<encode::Encoded> result, protocol::FrameHeader header,
               const Job& job, TimePoint started, double renderSeconds, std::shared_ptr<const image::Image> image);
  void bumpWork();  // a slot may be ready; lock not held
  void stepRead();  // a step read finished; lock not held

  StepFeed& mSteps;
  FrameEncoder& mEncoder;
  Metrics& mMetrics;
  ClockFn mClock;
  SchedulerOptions mOptions;

  mutable std::mutex mMutex;
  std::condition_variable mWake;
  std::map<std::uint64_t, std::shared_ptr<Slot>> mSlots;
  std::uint64_t mNextSession = 1, mLastServed = 0;
  std::uint64_t mDataEpoch = 0;  // bumped whenever a step read finishes
  std::uint64_t mWorkEpoch = 0;
  bool mStopping = false;
  Counters mCounters;
  // What a written video frame's callback wakes: this scheduler while it lives (a connection may
  // call back after it is gone).
  std::shared_ptr<Waker> mWaker;
};

}  // namespace warpvis::daemon
