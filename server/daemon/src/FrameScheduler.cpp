#include <warpvis/daemon/DatasetStore.h>
#include <warpvis/daemon/FrameScheduler.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace warpvis::daemon {

// The last frame delivered, for an unchanged scene (and a video frame's still).
struct LastFrame {
  std::uint64_t dataset = 0;
  std::size_t field = 0;
  render::Scene scene;
  encode::EncodeOptions encode;
  std::shared_ptr<const std::vector<std::uint8_t>> payload;
  protocol::FrameHeader header;
  std::shared_ptr<const image::Image> image;  // a video frame's picture: encoded again, not resent

  bool same(std::uint64_t otherDataset, const ViewState& view) const {
    return dataset == otherDataset && field == view.field && scene == view.scene && encode == view.encode;
  }
};

struct FrameScheduler::Slot {
  std::weak_ptr<RenderClient> client;
  std::shared_ptr<const OpenedDataset> dataset;
  ViewState view;
  bool pending = false;
  std::optional<std::int64_t> requestId;
  TimePoint received;

  bool playing = false;
  PlayRequest play;
  std::size_t playStep = 0;
  std::optional<std::int64_t> playRequestId;
  TimePoint nextDue;

  bool fromTick = false;                      // the pending job is a playback step
  std::optional<std::uint64_t> waitingEpoch;  // its step is being read (as of that data epoch)
  std::atomic<int> encoding{0};               // frames of this slot in the encoder
  std::atomic<std::uint32_t> sequence{0};     // frames produced
  std::atomic<std::uint32_t> delivered{0};    // highest sequence handed to the client (+1)
  std::optional<LastFrame> last;              // under the scheduler's mutex
  std::unique_ptr<Banded> banded;             // a frame drawn in bands, between its turns

  // Video (the view's format h264 or vp9); under the scheduler's mutex unless atomic.
  std::shared_ptr<encode::VideoStream> video;  // created with the slot's first video frame
  std::atomic<int> unsent{0};                  // video frames handed to the client, not written yet
  bool keyframeWanted = false;                 // the next video frame: asked for
  std::uint64_t videoDataset = 0;              // the dataset of the last video frame
  std::optional<TimePoint> stillDue;           // when the last video frame's still falls due

  bool isVideoView() const { return isVideo(view.encode.format); }
  int inFlight() const { return encoding.load() + (isVideoView() ? unsent.load() : 0); }
};

struct FrameScheduler::Waker {
  std::mutex mutex;
  FrameScheduler* scheduler = nullptr;  // null once the scheduler is gone
  void wake() {
    std::lock_guard lock(mutex);
    if (scheduler) scheduler->bumpWork();
  }
};

// A slot's pending request, taken for serving (a request arriving meanwhile waits for the next round).
struct FrameScheduler::Job {
  std::shared_ptr<Slot> slot;
  std::shared_ptr<const OpenedDataset> dataset;
  ViewState view;
  std::optional<std::int64_t> requestId;
  TimePoint received;
  bool fromTick = false;
  std::uint64_t epoch = 0;  // the data epoch when taken
  std::vector<std::size_t> visible;
  bool continuing = false;  // the slot's banded frame's next band
  bool still = false;       // the still of the slot's last video frame
};

// A frame drawn a band per turn: what it needs between turns. Its job holds no slot (the slot
// holds this).
struct FrameScheduler::Banded {
  Job job;
  StepFetch step;
  image::Image image;  // filled band by band
  int nextRow = 0, rowsPerBand = 0;
  RenderedFrame totals;  // draw and readback seconds summed, a grid change
  TimePoint started;
};

namespace {

double seconds(SteadyClock::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

ScalarFormat stepFormat(const ViewState& view) {
  return view.scene.mode == render::RenderMode::Resampled ? ScalarFormat::Float32 : view.scene.scalarPrecision;
}

std::vector<std::size_t> visibleZones(const OpenedDataset& ds, const std::vector<std::size_t>& zones) {
  std::vector<std::size_t> out;
  for (std::size_t z = 0; z < ds.zones.size(); ++z) {
    if (zones.empty() || std::binary_search(zones.begin(), zones.end(), ds.sources[z].datasetZone)) out.push_back(z);
  }
  return out;
}

FrameScheduler::FrameScheduler(StepFeed& steps, FrameEncoder& encoder, Metrics& metrics, ClockFn clock,
                               SchedulerOptions options)
    : mSteps(steps),
      mEncoder(encoder),
      mMetrics(metrics),
      mClock(std::move(clock)),
      mOptions(options),
      mWaker(std::make_shared<Waker>()) {
  mWaker->scheduler = this;
}

FrameScheduler::~FrameScheduler() {
  std::lock_guard lock(mWaker->mutex);
  mWaker->scheduler = nullptr;
}

std::uint64_t FrameScheduler::addSession(std::weak_ptr<RenderClient> client) {
  std::lock_guard lock(mMutex);
  const std::uint64_t id = mNextSession++;
  auto slot = std::make_shared<Slot>();
  slot->client = std::move(client);
  mSlots[id] = std::move(slot);
  return id;
}

void FrameScheduler::removeSession(std::uint64_t session) {
  std::lock_guard lock(mMutex);
  mSlots.erase(session);  // a frame being rendered or encoded for it keeps its own reference
}

void FrameScheduler::bumpWork() {
  {
    std::lock_guard lock(mMutex);
    ++mWorkEpoch;
  }
  mWake.notify_all();
}

void FrameScheduler::stepRead() {
  {
    std::lock_guard lock(mMutex);
    ++mDataEpoch;
    ++mWorkEpoch;
  }
  mWake.notify_all();
}

void FrameScheduler::submit(std::uint64_t session, std::shared_ptr<const OpenedDataset> dataset, const ViewState& view,
                            std::optional<std::int64_t> requestId) {
  {
    std::lock_guard lock(mMutex);
    auto it = mSlots.find(session);
    if (it == mSlots.end()) return;
    Slot& s = *it->second;
    if (s.pending) {
      mMetrics.requestsCoalesced++;
      mCounters.coalesced++;
    }
    s.dataset = std::move(dataset);
    s.view = view;
    s.banded.reset();                               // latest wins, also over a frame drawn in bands
    if (s.playing) s.view.scene.step = s.playStep;  // playback owns the step
    s.pending = true;
    s.fromTick = false;
    s.waitingEpoch.reset();
    s.requestId = requestId;
    s.received = mClock();
  }
  bumpWork();
}

void FrameScheduler::play(std::uint64_t session, std::shared_ptr<const OpenedDataset> dataset, const ViewState& view,
                          const PlayRequest& request, std::optional<std::int64_t> requestId) {
  {
    std::lock_guard lock(mMutex);
    auto it = mSlots.find(session);
    if (it == mSlots.end()) return;
    Slot& s = *it->second;
    s.dataset = std::move(dataset);
    s.view = view;
    s.banded.reset();
    s.play = request;
    s.playing = true;
    s.playRequestId = requestId;
    s.playStep = view.scene.step >= request.first && view.scene.step <= request.last ? view.scene.step : request.first;
    s.nextDue = mClock();
  }
  bumpWork();
}

std::optional<std::size_t> FrameScheduler::pause(std::uint64_t session) {
  std::optional<std::size_t> step;
  {
    std::lock_guard lock(mMutex);
    auto it = mSlots.find(session);
    if (it == mSlots.end() || !it->second->playing) return std::nullopt;
    it->second->playing = false;
    step = it->second->playStep;
  }
  bumpWork();  // the last played video frame's still may be due now
  return step;
}

void FrameScheduler::requestKeyframe(std::uint64_t session) {
  std::lock_guard lock(mMutex);
  if (auto it = mSlots.find(session); it != mSlots.end()) it->second->keyframeWanted = true;
}

std::size_t FrameScheduler::queued() const {
  std::lock_guard lock(mMutex);
  std::size_t n = 0;
  for (const auto& [id, slot] : mSlots) {
    n += (slot->pending || slot->banded ? 1 : 0) + static_cast<std::size_t>(slot->encoding.load());
  }
  return n;
}

FrameScheduler::Counters FrameScheduler::counters() const {
  std::lock_guard lock(mMutex);
  return mCounters;
}

std::uint64_t FrameScheduler::workEpoch() const {
  std::lock_guard lock(mMutex);
  return mWorkEpoch;
}

void FrameScheduler::waitForWork(std::uint64_t seen, std::optional<TimePoint> deadline, std::chrono::milliseconds cap) {
  std::unique_lock lock(mMutex);
  const TimePoint until = std::min(deadline.value_or(TimePoint::max()), SteadyClock::now() + cap);
  mWake.wait_until(lock, until, [&] { return mStopping || mWorkEpoch != seen; });
}

void FrameScheduler::stop() {
  {
    std::lock_guard lock(mMutex);
    mStopping = true;
    ++mWorkEpoch;
  }
  mWake.notify_all();
}

bool FrameScheduler::stopped() const {
  std::lock_guard lock(mMutex);
  return mStopping;
}

std::optional<FrameScheduler::Job> FrameScheduler::takeJob(std::optional<TimePoint>* nextDue) {
  const TimePoint now = mClock();
  std::optional<TimePoint> due;
  // Playing slots that are due become pending with their next step.
  for (auto& [id, slot] : mSlots) {
    Slot& s = *slot;
    if (!s.playing || s.pending || s.banded) continue;  // a step waits for the frame drawn in bands
    if (s.nextDue <= now) {
      s.view.scene.step = s.playStep;
      s.pending = true;
      s.requestId = s.playRequestId;
      s.received = now;
      s.fromTick = true;
      s.waitingEpoch.reset();
    } else if (!due || s.nextDue < *due) {
      due = s.nextDue;
    }
  }
  // A still waits for playback to end and for the slot's frames to be out.
  auto stillReady = [&](const Slot& s) {
    return s.stillDue && *s.stillDue <= now && !s.playing && !s.pending && !s.banded &&
           s.encoding.load() + s.unsent.load() == 0;
  };
  for (auto& [id, slot] : mSlots) {
    const Slot& s = *slot;
    if (s.stillDue && *s.stillDue > now && !s.playing && (!due || *s.stillDue < *due)) due = s.stillDue;
  }
  if (nextDue) *nextDue = due;
  // Round-robin: the first ready slot after the one served last.
  auto ready = [&](const Slot& s) {
    return ((s.banded || (s.pending && (!s.waitingEpoch || *s.waitingEpoch != mDataEpoch))) &&
            s.inFlight() < mOptions.maxEncodesInFlightPerSession) ||
           stillReady(s);
  };
  std::uint64_t chosen = 0;
  for (auto it = mSlots.upper_bound(mLastServed); it != mSlots.end() && !chosen; ++it)
    if (ready(*it->second)) chosen = it->first;
  for (auto it = mSlots.begin(); it != mSlots.end() && !chosen && it->first <= mLastServed; ++it)
    if (ready(*it->second)) chosen = it->first;
  if (!chosen) return std::nullopt;
  mLastServed = chosen;
  if (!mSlots[chosen]->pending && !mSlots[chosen]->banded) {
    Job job;
    job.slot = mSlots[chosen];
    job.slot->stillDue.reset();
    job.dataset = job.slot->dataset;
    job.view = job.slot->view;
    job.still = true;
    return job;
  }
  if (!mSlots[chosen]->pending) {
    Job job = mSlots[chosen]->banded->job;
    job.slot = mSlots[chosen];
    job.continuing = true;
    return job;
  }
  Job job;
  job.slot = mSlots[chosen];
  Slot& s = *job.slot;
  job.dataset = s.dataset;
  job.view = s.view;
  job.requestId = s.requestId;
  job.received = s.received;
  job.fromTick = s.fromTick;
  job.epoch = mDataEpoch;
  s.pending = false;
  s.waitingEpoch.reset();
  return job;
}

bool FrameScheduler::serveOne(FrameRenderer& renderer, std::optional<TimePoint>* nextDue) {
  std::optional<Job> job;
  {
    std::lock_guard lock(mMutex);
    job = takeJob(nextDue);
  }
  if (!job) return false;
  serve(*job, renderer);
  return true;
}

void FrameScheduler::advancePlayback(const Job& job, std::unique_lock<std::mutex>& lock, bool announceEnd) {
  Slot& s = *job.slot;
  if (!job.fromTick || !s.playing) return;
  const PlayRequest& p = s.play;
  std::size_t next = s.playStep + p.stride;
  if (next > p.last) {
    if (!p.loop) {
      s.playing = false;
      const protocol::PlayState state{false, p.fps, static_cast<std::int64_t>(s.playStep)};
      if (!announceEnd) return;
      const auto id = s.playRequestId;
      lock.unlock();
      if (auto c = s.client.lock()) c->playStateChanged(id, state);
      lock.lock();
      return;
    }
    next = p.first;
  }
  s.playStep = next;
  const auto period = std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(1.0 / p.fps));
  s.nextDue = std::max(mClock(), s.nextDue + period);
}

void FrameScheduler::serve(Job& job, FrameRenderer& renderer) {
  Slot& s = *job.slot;
  if (job.still) return sendStill(job);
  if (job.continuing) {
    std::unique_ptr<Banded> banded;
    {
      std::lock_guard g(mMutex);
      banded = std::move(s.banded);
    }
    if (banded) drawBand(job, std::move(banded), renderer);
    return;
  }
  const TimePoint started = mClock();
  const std::size_t stepIndex = job.view.scene.step;
  std::unique_lock lock(mMutex, std::defer_lock);
  auto fail = [&](const Error& e) { failJob(job, e); };

  // The rendered zones (seam pieces included) of the visible dataset zones, and their values.
  job.visible = visibleZones(*job.dataset, job.view.scene.zones);
  if (job.visible.empty()) {
    if (auto c = s.client.lock()) {
      c->renderFailed(job.requestId, {protocol::ErrorCode::InvalidArgument,
                                      "scene.zones: the visible zones are flat (zero volume): nothing to render"});
    }
    return;
  }
  StepFetch step =
      mSteps.fetch(job.dataset, job.view.field, stepIndex, job.visible, stepFormat(job.view), [this] { stepRead(); });
  if (job.fromTick) {
    // The steps after this one, read while it renders (or while its own read finishes).
    std::vector<std::size_t> ahead;
    {
      std::lock_guard g(mMutex);
      if (s.playing) {
        const PlayRequest& p = s.play;
        std::size_t next = stepIndex;
        for (int k = 0; k < mOptions.readAheadSteps; ++k) {
          next += p.stride;
          if (next > p.last) {
            if (!p.loop) break;
            next = p.first;
          }
          if (next == stepIndex) break;  // a progression shorter than the read-ahead
          ahead.push_back(next);
        }
      }
    }
    if (!ahead.empty()) mSteps.readAhead(job.dataset, job.view.field, ahead, job.visible, stepFormat(job.view));
  }
  if (step.error) {
    // The step cannot be read: say so for this step; playback goes on with the next.
    // Step sources' messages start with "step N: " already; others get it.
    const std::string prefix = "step " + std::to_string(stepIndex) + ": ";
    const std::string& m = step.error->message;
    return fail(makeError(ErrorCode::Unavailable, m.rfind(prefix, 0) == 0 ? m : prefix + m));
  }
  if (!step.ready()) {
    lock.lock();
    if (!s.pending) {
      // Put the job back until the read is in (unless a newer request has replaced it).
      s.pending = true;
      s.fromTick = job.fromTick;
      s.waitingEpoch = job.epoch;
    }
    return;
  }

  lock.lock();
  if (s.last && s.last->same(job.dataset->id, job.view)) {
    lock.unlock();
    return resend(job, started);
  }
  lock.unlock();

  if (const int bands = bandsFor(job); bands > 1) {
    auto banded = std::make_unique<Banded>();
    banded->job = job;
    banded->job.slot.reset();
    banded->step = step;
    banded->image = image::Image::blank(job.view.scene.width, job.view.scene.height);
    banded->rowsPerBand = (job.view.scene.height + bands - 1) / bands;
    banded->started = started;
    return drawBand(job, std::move(banded), renderer);
  }
  mMetrics.framesRendering++;
  auto frame = renderer.render(*job.dataset, job.view, *step.step, step.grid.get(), std::nullopt);
  mMetrics.framesRendering--;
  if (!frame) return fail(frame.error());
  if (auto ok = renderer.finish(*job.dataset, job.view, frame->image); !ok) return fail(ok.error());
  deliver(job, step, std::move(*frame), started);
}

int FrameScheduler::bandsFor(const Job& job) const {
  if (mOptions.bandSamples <= 0) return 1;
  grid::Aabb box = grid::Aabb::none();
  for (std::size_t z : job.visible) box.extend(job.dataset->zones[z]->bounds());
  const double samples = render::frameSamples(job.view.scene, box);
  if (!(samples > double(mOptions.bandSamples))) return 1;
  const double bands = std::ceil(samples / double(mOptions.bandSamples));
  return static_cast<int>(std::min(bands, double(job.view.scene.height)));
}

void FrameScheduler::drawBand(Job& job, std::unique_ptr<Banded> banded, FrameRenderer& renderer) {
  Banded& b = *banded;
  const int height = job.view.scene.height;
  const render::RowBand band{b.nextRow, std::min(b.rowsPerBand, height - b.nextRow)};
  mMetrics.framesRendering++;
  auto part = renderer.render(*job.dataset, job.view, *b.step.step, b.step.grid.get(), band);
  mMetrics.framesRendering--;
  if (!part) return failJob(job, part.error());
  const std::size_t rowBytes = std::size_t(job.view.scene.width) * 4;
  for (int y = 0; y < band.rows; ++y) std::memcpy(b.image.pixel(0, band.top + y), part->image.pixel(0, y), rowBytes);
  b.totals.drawSeconds += part->drawSeconds;
  b.totals.readbackSeconds += part->readbackSeconds;
  if (part->gridChanged) {
    b.totals.gridChanged = true;
    b.totals.gridUploadSeconds += part->gridUploadSeconds;
  }
  b.nextRow += band.rows;
  mMetrics.frameBands++;
  if (b.nextRow < height) {
    {
      std::lock_guard lock(mMutex);
      Slot& s = *job.slot;
      if (!s.pending) s.banded = std::move(banded);  // else a newer request replaces the frame
      ++mWorkEpoch;
    }
    mWake.notify_all();
    return;
  }
  RenderedFrame frame = std::move(b.totals);
  frame.image = std::move(b.image);
  if (auto ok = renderer.finish(*job.dataset, job.view, frame.image); !ok) return failJob(job, ok.error());
  deliver(job, b.step, std::move(frame), b.started);
}

void FrameScheduler::failJob(const Job& job, const Error& error) {
  if (auto c = job.slot->client.lock()) c->renderFailed(job.requestId, protocol::fromCore(error));
  std::unique_lock lock(mMutex);
  advancePlayback(job, lock);
}

void FrameScheduler::deliver(Job& job, const StepFetch& step, RenderedFrame frame, TimePoint started) {
  Slot& s = *job.slot;
  const std::size_t stepIndex = job.view.scene.step;
  std::unique_lock lock(mMutex, std::defer_lock);
  const double renderSeconds = frame.drawSeconds + frame.readbackSeconds;
  mMetrics.renderSeconds.observe(renderSeconds);
  mMetrics.queueSeconds.observe(seconds(started - job.received));

  const ViewState& view = job.view;
  protocol::FrameHeader header;
  header.requestId = job.requestId.value_or(-1);
  header.step = static_cast<std::uint32_t>(stepIndex);
  header.width = static_cast<std::uint16_t>(view.scene.width);
  header.height = static_cast<std::uint16_t>(view.scene.height);
  header.encoding = view.encode.format;
  header.playing = job.fromTick;
  header.time = job.dataset->data->steps()[stepIndex].time;
  header.queueMs = static_cast<float>(seconds(started - job.received) * 1e3);
  header.renderMs = static_cast<float>(frame.drawSeconds * 1e3);
  header.readbackMs = static_cast<float>(frame.readbackSeconds * 1e3);
  // The zones and warps drawn: the dataset's, or a moving grid's generation of this step.
  const auto& zones = step.grid ? step.grid->zones : job.dataset->zones;
  const auto& warps = step.grid ? step.grid->warps : job.dataset->warps;
  double warpErrorPx = 0.0;  // the worst of the visible zones
  for (std::size_t z : job.visible) {
    warpErrorPx = std::max(warpErrorPx, errorInPixels(view.scene, zones[z]->bounds(), warps[z].maxErrorWorld));
  }
  header.warpErrorPx = static_cast<float>(warpErrorPx);
  if (frame.gridChanged) {
    // What showing this generation cost: its upload, and its build the first time it is shown.
    const bool firstShown = step.grid && !step.grid->costReported.exchange(true);
    header.gridMs = static_cast<float>((frame.gridUploadSeconds + (firstShown ? step.grid->buildSeconds : 0.0)) * 1e3);
  }
  header.scalarError = static_cast<float>(step.step->error.bound);
  header.sequence = s.sequence++;

  // The last frame of a playback without loop: the final play_state follows the frame.
  std::optional<protocol::PlayState> endState;
  lock.lock();
  if (job.fromTick && s.playing && !s.play.loop && s.playStep + s.play.stride > s.play.last) {
    endState = protocol::PlayState{false, s.play.fps, static_cast<std::int64_t>(s.playStep)};
  }
  const auto playId = s.playRequestId;
  mCounters.rendered++;
  const bool video = isVideo(view.encode.format);
  bool keyframe = false;
  if (video) {
    // A new dataset starts a new picture: its first frame needs nothing before it.
    keyframe = s.keyframeWanted || s.videoDataset != job.dataset->id;
    s.keyframeWanted = false;
    s.videoDataset = job.dataset->id;
  }
  lock.unlock();

  auto image = std::make_shared<const image::Image>(std::move(frame.image));
  if (video) {
    submitVideo(job, image, view.encode, keyframe, header, started, renderSeconds, endState);
  } else {
    std::shared_ptr<Slot> slot = job.slot;
    slot->encoding++;
    mEncoder.submit(
        image, view.encode,
        [this, slot, header, job, started, renderSeconds, endState, playId](Result<encode::Encoded> result) {
          encoded(slot, std::move(result), header, job, started, renderSeconds, nullptr);
          if (endState) {
            if (auto c = slot->client.lock()) c->playStateChanged(playId, *endState);
          }
          slot->encoding--;
          bumpWork();
        });
  }
  lock.lock();
  advancePlayback(job, lock, /*announceEnd=*/!endState);
}

void FrameScheduler::submitVideo(Job& job, std::shared_ptr<const image::Image> image,
                                 const encode::EncodeOptions& options, bool keyframe, protocol::FrameHeader header,
                                 TimePoint started, double renderSeconds, std::optional<protocol::PlayState> endState) {
  std::shared_ptr<Slot> slot = job.slot;
  std::shared_ptr<encode::VideoStream> stream;
  std::optional<std::int64_t> playId;
  {
    std::lock_guard lock(mMutex);
    if (!slot->video) slot->video = std::make_shared<encode::VideoStream>();
    stream = slot->video;
    slot->stillDue.reset();  // a newer frame is coming: its own still follows it
    playId = slot->playRequestId;
  }
  slot->encoding++;
  mEncoder.submit(
      std::move(stream), image, options, keyframe,
      [this, slot, header, job, started, renderSeconds, endState, playId, image](Result<encode::Encoded> result) {
        encoded(slot, std::move(result), header, job, started, renderSeconds, image);
        if (endState) {
          if (auto c = slot->client.lock()) c->playStateChanged(playId, *endState);
        }
        slot->encoding--;
        bumpWork();
      });
}

void FrameScheduler::sendStill(Job& job) {
  Slot& s = *job.slot;
  std::optional<LastFrame> last;
  {
    std::lock_guard lock(mMutex);
    last = s.last;
  }
  if (!last || !last->image) return;
  const auto options = encode::stillOptions(last->encode);
  if (!options) return;
  protocol::FrameHeader header = last->header;
  header.still = true;
  header.keyframe = false;
  header.playing = false;
  header.queueMs = header.renderMs = header.readbackMs = 0.0f;
  header.sequence = s.sequence++;
  job.view.encode = last->encode;  // the frame's own settings, whatever the slot waits with
  job.requestId = header.requestId >= 0 ? std::optional<std::int64_t>(header.requestId) : std::nullopt;
  job.received = mClock();
  submitVideo(job, last->image, *options, false, header, job.received, 0.0, std::nullopt);
}

void FrameScheduler::resend(Job& job, TimePoint started) {
  // Unchanged scene: the last frame again, under this request's id.
  Slot& s = *job.slot;
  protocol::FrameHeader header;
  std::shared_ptr<const std::vector<std::uint8_t>> payload;
  std::shared_ptr<const image::Image> image;
  bool keyframe = false;
  {
    std::lock_guard lock(mMutex);
    header = s.last->header;
    payload = s.last->payload;
    image = s.last->image;
    if (image && isVideo(job.view.encode.format)) keyframe = std::exchange(s.keyframeWanted, false);
  }
  if (image && isVideo(job.view.encode.format)) {
    // A video packet cannot be sent twice (the decoder would apply its change again): the
    // picture goes through the stream once more, a delta of almost nothing.
    header.requestId = job.requestId.value_or(-1);
    header.sequence = s.sequence++;
    header.queueMs = static_cast<float>(seconds(started - job.received) * 1e3);
    header.renderMs = header.readbackMs = 0.0f;
    header.playing = job.fromTick;
    mMetrics.framesReused++;
    submitVideo(job, image, job.view.encode, keyframe, header, started, 0.0, std::nullopt);
    std::unique_lock lock(mMutex);
    mCounters.reused++;
    advancePlayback(job, lock);
    return;
  }
  header.requestId = job.requestId.value_or(-1);
  header.sequence = s.sequence++;
  header.queueMs = static_cast<float>(seconds(started - job.received) * 1e3);
  header.renderMs = header.readbackMs = header.encodeMs = 0.0f;
  header.playing = job.fromTick;
  auto message = std::make_shared<const std::vector<std::uint8_t>>(protocol::makeFrameMessage(header, *payload));
  s.delivered = std::max(s.delivered.load(), header.sequence + 1);
  mMetrics.framesReused++;
  mMetrics.requestToFrameSeconds.observe(seconds(mClock() - job.received));
  if (auto c = s.client.lock()) {
    FrameReport r{job.requestId, job.view.scene.step, 0, 0, seconds(started - job.received), message->size(),
                  true,          header.warpErrorPx};
    c->frameReady(std::move(message), r);
  }
  std::unique_lock lock(mMutex);
  mCounters.reused++;
  advancePlayback(job, lock);
}

void FrameScheduler::encoded(const std::shared_ptr<Slot>& slot, Result<encode::Encoded> result,
                             protocol::FrameHeader header, const Job& job, TimePoint started, double renderSeconds,
                             std::shared_ptr<const image::Image> image) {
  Slot& s = *slot;
  const bool video = image != nullptr;  // a frame of a video session (its still included)
  if (!result) {
    if (video && !header.still) {
      std::lock_guard lock(mMutex);
      s.keyframeWanted = true;  // the stream may have lost its state: start again from a keyframe
    }
    if (auto c = s.client.lock()) c->renderFailed(job.requestId, protocol::fromCore(result.error()));
    return;
  }
  mMetrics.encodeSeconds.observe(result->seconds);
  header.encodeMs = static_cast<float>(result->seconds * 1e3);
  header.encoding = result->format;
  header.keyframe = isVideo(result->format) && result->keyframe;
  auto payload = std::make_shared<const std::vector<std::uint8_t>>(std::move(result->bytes));
  auto message = std::make_shared<const std::vector<std::uint8_t>>(protocol::makeFrameMessage(header, *payload));
  // Never show an older frame after a newer one.
  std::uint32_t seen = s.delivered.load();
  bool newest = false;
  while (header.sequence + 1 > seen) {
    if (s.delivered.compare_exchange_weak(seen, header.sequence + 1)) {
      newest = true;
      break;
    }
  }
  if (!newest) {
    mMetrics.framesDropped++;
    if (video && !header.still) {
      // Cannot happen (a stream's frames are encoded and delivered in order); were it to, the
      // packets after this one would lack their reference.
      std::lock_guard lock(mMutex);
      s.keyframeWanted = true;
    }
    return;
  }
  std::function<void()> sent;
  {
    std::lock_guard lock(mMutex);
    if (header.still) {
      mCounters.stills++;
      mMetrics.videoStills++;
    } else {
      s.last = LastFrame{job.dataset->id, job.view.field, job.view.scene, job.view.encode, payload, header, image};
      if (header.keyframe) {
        mCounters.keyframes++;
        mMetrics.videoKeyframes++;
      }
      if (video && encode::stillOptions(job.view.encode)) s.stillDue = mClock() + mOptions.stillAfter;
    }
  }
  if (video) {
    s.unsent++;
    sent = [waker = mWaker, slot] {
      slot->unsent--;
      waker->wake();
    };
  }
  mMetrics.requestToFrameSeconds.observe(seconds(mClock() - job.received));
  if (auto c = s.client.lock()) {
    FrameReport r{job.requestId,
                  job.view.scene.step,
                  renderSeconds,
                  result->seconds,
                  seconds(started - job.received),
                  message->size(),
                  false,
                  header.warpErrorPx,
                  std::move(sent)};
    c->frameReady(std::move(message), r);
  } else if (sent) {
    sent();
  }
}

}  // namespace warpvis::daemon
