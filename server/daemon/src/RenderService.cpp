#include <warpvis/core/Log.h>
#include <warpvis/daemon/RenderService.h>
#include <warpvis/render/ScalarBar.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/selftest/TestPattern.h>

#include <algorithm>
#include <atomic>
#include <future>
#include <list>

namespace warpvis::daemon {

using Clock = std::chrono::steady_clock;

struct RenderService::Slot {
  std::weak_ptr<RenderClient> client;
  std::shared_ptr<const OpenedDataset> dataset;
  ViewState view;
  bool pending = false;
  std::optional<std::int64_t> requestId;
  Clock::time_point received;

  bool playing = false;
  PlayRequest play;
  std::size_t playStep = 0;
  std::optional<std::int64_t> playRequestId;
  Clock::time_point nextDue;

  bool fromTick = false;                      // the pending job is a playback step
  std::optional<std::uint64_t> waitingEpoch;  // its step is being read (as of that data epoch)
  std::atomic<int> encoding{0};               // frames of this slot in the encoder pool
  std::atomic<std::uint32_t> sequence{0};     // frames produced
  std::atomic<std::uint32_t> delivered{0};    // highest sequence handed to the client (+1)

  // The last rendered frame, for an unchanged scene (render thread only).
  std::string lastKey;
  std::shared_ptr<const std::vector<std::uint8_t>> lastPayload;
  protocol::FrameHeader lastHeader;
};

// The render thread's GPU state: one volume per dataset (all its zones), least recently used
// last, and the shader variants all of them share.
struct RenderService::Gpu {
  struct Volume {  // every zone of one dataset
    std::uint64_t dataset;
    std::unique_ptr<render::VolumeRenderer> renderer;
    std::size_t bytes;
  };
  std::list<Volume> volumes;
  std::size_t bytes = 0;
  std::shared_ptr<render::ProgramCache> programs = std::make_shared<render::ProgramCache>();
};

namespace {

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

// The rendered zones whose dataset zone is visible (`zones` ascending; empty: all).
std::vector<std::size_t> visibleZones(const OpenedDataset& ds, const std::vector<std::size_t>& zones) {
  std::vector<std::size_t> out;
  for (std::size_t z = 0; z < ds.zones.size(); ++z) {
    if (zones.empty() || std::binary_search(zones.begin(), zones.end(), ds.sources[z].datasetZone)) out.push_back(z);
  }
  return out;
}

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

RenderService::RenderService(const RenderServiceOptions& options, DatasetStore& store, Metrics& metrics)
    : mOptions(options), mStore(store), mMetrics(metrics) {}

Result<std::unique_ptr<RenderService>> RenderService::start(const RenderServiceOptions& options, DatasetStore& store,
                                                            Metrics& metrics) {
  std::unique_ptr<RenderService> service(new RenderService(options, store, metrics));
  service->mEncoders = std::make_unique<encode::EncoderPool>(options.encoderThreads);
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
  {
    std::lock_guard lock(mMutex);
    mStopping = true;
  }
  mWake.notify_all();
  if (mThread.joinable()) mThread.join();
  mEncoders.reset();  // cancels queued encodes (their callbacks see an error and drop it)
}

std::uint64_t RenderService::addSession(std::weak_ptr<RenderClient> client) {
  std::lock_guard lock(mMutex);
  const std::uint64_t id = mNextSession++;
  auto slot = std::make_shared<Slot>();
  slot->client = std::move(client);
  mSlots[id] = std::move(slot);
  return id;
}

void RenderService::removeSession(std::uint64_t session) {
  std::lock_guard lock(mMutex);
  mSlots.erase(session);  // a frame being rendered for it keeps its own reference
}

void RenderService::submit(std::uint64_t session, std::shared_ptr<const OpenedDataset> dataset, const ViewState& view,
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
    if (s.playing) s.view.scene.step = s.playStep;  // playback owns the step
    s.pending = true;
    s.fromTick = false;
    s.requestId = requestId;
    s.received = Clock::now();
  }
  mWake.notify_all();
}

void RenderService::play(std::uint64_t session, std::shared_ptr<const OpenedDataset> dataset, const ViewState& view,
                         const PlayRequest& request, std::optional<std::int64_t> requestId) {
  {
    std::lock_guard lock(mMutex);
    auto it = mSlots.find(session);
    if (it == mSlots.end()) return;
    Slot& s = *it->second;
    s.dataset = std::move(dataset);
    s.view = view;
    s.play = request;
    s.playing = true;
    s.playRequestId = requestId;
    s.playStep = view.scene.step >= request.first && view.scene.step <= request.last ? view.scene.step : request.first;
    s.nextDue = Clock::now();
  }
  mWake.notify_all();
}

std::optional<std::size_t> RenderService::pause(std::uint64_t session, std::optional<std::int64_t>) {
  std::lock_guard lock(mMutex);
  auto it = mSlots.find(session);
  if (it == mSlots.end() || !it->second->playing) return std::nullopt;
  it->second->playing = false;
  return it->second->playStep;
}

RenderService::Counters RenderService::counters() const {
  std::lock_guard lock(mMutex);
  return mCounters;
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

  mGpu = std::make_unique<Gpu>();
  std::unique_lock lock(mMutex);
  while (!mStopping) {
    const auto now = Clock::now();
    std::optional<Clock::time_point> nextDue;
    // Playing slots that are due become pending with their next step.
    for (auto& [id, slot] : mSlots) {
      Slot& s = *slot;
      if (!s.playing || s.pending) continue;
      if (s.nextDue <= now) {
        s.view.scene.step = s.playStep;
        s.pending = true;
        s.requestId = s.playRequestId;
        s.received = now;
        s.fromTick = true;
      } else if (!nextDue || s.nextDue < *nextDue) {
        nextDue = s.nextDue;
      }
    }
    // Round-robin: the first ready slot after the one served last.
    auto ready = [&](const Slot& s) {
      return s.pending && (!s.waitingEpoch || *s.waitingEpoch != mDataEpoch) &&
             s.encoding.load() < mOptions.maxEncodesInFlightPerSession;
    };
    std::uint64_t chosen = 0;
    for (auto it = mSlots.upper_bound(mLastServed); it != mSlots.end() && !chosen; ++it)
      if (ready(*it->second)) chosen = it->first;
    for (auto it = mSlots.begin(); it != mSlots.end() && !chosen && it->first <= mLastServed; ++it)
      if (ready(*it->second)) chosen = it->first;
    if (!chosen) {
      // Woken by requests, finished reads or encodes; at the latest when a playback is due.
      if (nextDue) {
        mWake.wait_until(lock, *nextDue);
      } else {
        mWake.wait_for(lock, std::chrono::milliseconds(200));
      }
      continue;
    }
    mLastServed = chosen;
    std::shared_ptr<Slot> slot = mSlots[chosen];
    serve(*slot, lock);
  }
  lock.unlock();
  mGpu.reset();  // GL objects go while the context is still current
}

void RenderService::serve(Slot& s, std::unique_lock<std::mutex>& lock) {
  // Take the job; a request arriving from now on replaces it for the next round.
  const auto dataset = s.dataset;
  const ViewState view = s.view;
  const auto requestId = s.requestId;
  const auto received = s.received;
  const bool fromTick = s.fromTick;
  const std::uint64_t epoch = mDataEpoch;
  s.pending = false;
  s.waitingEpoch.reset();
  std::weak_ptr<RenderClient> client = s.client;
  lock.unlock();

  const auto started = Clock::now();
  const std::size_t stepIndex = view.scene.step;
  auto notify = [this] {
    {
      std::lock_guard g(mMutex);
      ++mDataEpoch;
    }
    mWake.notify_all();
  };
  // The rendered zones (seam pieces included) of the visible dataset zones, and their values.
  const std::vector<std::size_t> visible = visibleZones(*dataset, view.scene.zones);
  if (visible.empty()) {
    if (auto c = client.lock()) {
      c->renderFailed(requestId, {protocol::ErrorCode::InvalidArgument,
                                  "scene.zones: the visible zones are flat (zero volume): nothing to render"});
    }
    lock.lock();
    return;
  }
  std::vector<std::shared_ptr<const std::vector<float>>> values;
  bool allRead = true;
  for (std::size_t z : visible) {
    values.push_back(mStore.step(dataset, view.field, stepIndex, z, notify));
    allRead = allRead && values.back();
  }
  // After a played frame: the next step, or the end of playback. `announceEnd` false: the
  // caller sends the final play_state itself after the frame (so it arrives after the frame).
  auto advancePlayback = [&](bool announceEnd = true) {  // lock held
    if (!fromTick || !s.playing) return;
    const PlayRequest& p = s.play;
    std::size_t next = s.playStep + p.stride;
    if (next > p.last) {
      if (!p.loop) {
        s.playing = false;
        const protocol::PlayState state{false, p.fps, static_cast<std::int64_t>(s.playStep)};
        if (!announceEnd) return;
        lock.unlock();
        if (auto c = client.lock()) c->playStateChanged(s.playRequestId, state);
        lock.lock();
        return;
      }
      next = p.first;
    }
    s.playStep = next;
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / p.fps));
    s.nextDue = std::max(Clock::now(), s.nextDue + period);
    lock.unlock();
    for (std::size_t z : visible) mStore.step(dataset, view.field, next, z, notify);  // read ahead while this encodes
    lock.lock();
  };

  if (!allRead) {
    std::optional<Error> failure;
    for (std::size_t n = 0; n < visible.size() && !failure; ++n) {
      if (!values[n]) failure = mStore.takeStepError({dataset->id, view.field, stepIndex, visible[n]});
    }
    lock.lock();
    if (failure) {
      // The step cannot be read: say so for this step; playback goes on with the next.
      advancePlayback();
      lock.unlock();
      if (auto c = client.lock()) {
        c->renderFailed(requestId, {protocol::ErrorCode::Unavailable,
                                    "step " + std::to_string(stepIndex) + ": " + failure->message});
      }
      lock.lock();
    } else if (!s.pending) {
      // Put the job back until the read is in (unless a newer request has replaced it).
      s.pending = true;
      s.fromTick = fromTick;
      s.waitingEpoch = epoch;
    }
    return;
  }

  const std::string key =
      std::to_string(dataset->id) + "|" + std::to_string(view.field) + "|" + toJson(view, dataset->context).dump();
  lock.lock();
  if (key == s.lastKey && s.lastPayload) {
    // Unchanged scene: the last frame again, under this request's id.
    protocol::FrameHeader header = s.lastHeader;
    auto payload = s.lastPayload;
    lock.unlock();
    header.requestId = requestId.value_or(-1);
    header.sequence = s.sequence++;
    header.queueMs = static_cast<float>(seconds(started - received) * 1e3);
    header.renderMs = header.readbackMs = header.encodeMs = 0.0f;
    header.playing = fromTick;
    auto message = std::make_shared<const std::vector<std::uint8_t>>(protocol::makeFrameMessage(header, *payload));
    s.delivered = std::max(s.delivered.load(), header.sequence + 1);
    mMetrics.framesReused++;
    mMetrics.requestToFrameSeconds.observe(seconds(Clock::now() - received));
    if (auto c = client.lock()) {
      FrameReport r{requestId, stepIndex, 0, 0, seconds(started - received), message->size(), true, header.warpErrorPx};
      c->frameReady(std::move(message), r);
    }
    lock.lock();
    mCounters.reused++;
    advancePlayback();
    return;
  }
  lock.unlock();

  // The volume on the GPU (uploaded on first use, least recently used evicted over budget).
  auto fail = [&](const Error& e) {
    if (auto c = client.lock()) c->renderFailed(requestId, protocol::fromCore(e));
    lock.lock();
    advancePlayback();
  };
  auto vol = std::find_if(mGpu->volumes.begin(), mGpu->volumes.end(),
                          [&](const Gpu::Volume& v) { return v.dataset == dataset->id; });
  if (vol == mGpu->volumes.end()) {
    mMetrics.gpuCacheMisses++;
    render::RendererOptions ro;
    ro.programs = mGpu->programs;  // variants compiled once for every dataset
    auto renderer = render::VolumeRenderer::create(ro);
    if (!renderer) return fail(renderer.error());
    // Every zone of the dataset is one volume, rendered in one pass.
    std::vector<render::ZoneVolume> zones;
    for (std::size_t z = 0; z < dataset->zones.size(); ++z)
      zones.push_back({dataset->zones[z], dataset->warps[z].warp,
                       render::ZoneOrigin{dataset->sources[z].datasetZone, dataset->sources[z].range}});
    if (auto ok = (*renderer)->setVolumes(std::move(zones)); !ok) return fail(ok.error());
    const std::size_t bytes = estimateBytes(*dataset);
    mGpu->volumes.push_front({dataset->id, std::move(*renderer), bytes});
    mGpu->bytes += bytes;
    while (mGpu->bytes > mOptions.gpuBudgetBytes && mGpu->volumes.size() > 1) {
      mGpu->bytes -= mGpu->volumes.back().bytes;
      mGpu->volumes.pop_back();
      mMetrics.gpuEvictions++;
    }
    vol = mGpu->volumes.begin();
  } else {
    mMetrics.gpuCacheHits++;
    mGpu->volumes.splice(mGpu->volumes.begin(), mGpu->volumes, vol);
    vol = mGpu->volumes.begin();
  }
  render::VolumeRenderer& renderer = *vol->renderer;
  const std::uint64_t stepId = (static_cast<std::uint64_t>(view.field) << 32) | stepIndex;
  for (std::size_t n = 0; n < visible.size(); ++n) {
    if (auto ok = renderer.setScalars(visible[n], *values[n], stepId); !ok) return fail(ok.error());
  }
  // The renderer's zones are the rendered ones: the visible dataset zones' pieces.
  render::Scene scene = view.scene;
  scene.zones = visible.size() == dataset->zones.size() ? std::vector<std::size_t>{} : visible;
  auto frame = renderer.render(scene, dataset->context.limits);
  if (!frame) return fail(frame.error());
  if (scene.scalarBar) {
    auto bar = render::drawScalarBar(frame->image, scene.transfer, dataset->data->fields()[view.field].name);
    if (!bar) return fail(bar.error());
  }
  const double renderSeconds = frame->stats.uploadSeconds + frame->stats.drawSeconds + frame->stats.readbackSeconds;
  mMetrics.renderSeconds.observe(renderSeconds);
  mMetrics.queueSeconds.observe(seconds(started - received));

  protocol::FrameHeader header;
  header.requestId = requestId.value_or(-1);
  header.step = static_cast<std::uint32_t>(stepIndex);
  header.width = static_cast<std::uint16_t>(view.scene.width);
  header.height = static_cast<std::uint16_t>(view.scene.height);
  header.encoding = view.encode.format == encode::Format::Png ? protocol::Encoding::Png : protocol::Encoding::Jpeg;
  header.playing = fromTick;
  header.time = dataset->data->steps()[stepIndex].time;
  header.queueMs = static_cast<float>(seconds(started - received) * 1e3);
  header.renderMs = static_cast<float>((frame->stats.uploadSeconds + frame->stats.drawSeconds) * 1e3);
  header.readbackMs = static_cast<float>(frame->stats.readbackSeconds * 1e3);
  double warpErrorPx = 0.0;  // the worst of the visible zones
  for (std::size_t z : visible) {
    warpErrorPx =
        std::max(warpErrorPx, errorInPixels(view.scene, dataset->zones[z]->bounds(), dataset->warps[z].maxErrorWorld));
  }
  header.warpErrorPx = static_cast<float>(warpErrorPx);

  // The last frame of a playback without loop: the final play_state follows the frame.
  std::optional<protocol::PlayState> endState;
  std::optional<std::int64_t> playId;
  {
    std::lock_guard g(mMutex);
    if (fromTick && s.playing && !s.play.loop && s.playStep + s.play.stride > s.play.last) {
      endState = protocol::PlayState{false, s.play.fps, static_cast<std::int64_t>(s.playStep)};
      playId = s.playRequestId;
    }
  }
  auto image = std::make_shared<const image::Image>(std::move(frame->image));
  const std::uint32_t sequence = s.sequence++;
  header.sequence = sequence;
  std::shared_ptr<Slot> keep = nullptr;
  {
    std::lock_guard g(mMutex);
    for (auto& [id, slot] : mSlots)
      if (slot.get() == &s) keep = slot;
    mCounters.rendered++;
  }
  s.encoding++;
  mEncoders->submit(
      image, view.encode,
      [this, keep, client, header, key, received, renderSeconds, started, requestId, stepIndex, endState,
       playId](Result<encode::Encoded> encoded) mutable {
        if (!keep) return;
        Slot& slot = *keep;
        auto done = [&] {
          slot.encoding--;
          mWake.notify_all();
        };
        if (!encoded) {
          if (auto c = client.lock()) {
            c->renderFailed(requestId, protocol::fromCore(encoded.error()));
            if (endState) c->playStateChanged(playId, *endState);
          }
          return done();
        }
        mMetrics.encodeSeconds.observe(encoded->seconds);
        header.encodeMs = static_cast<float>(encoded->seconds * 1e3);
        auto payload = std::make_shared<const std::vector<std::uint8_t>>(std::move(encoded->bytes));
        auto message = std::make_shared<const std::vector<std::uint8_t>>(protocol::makeFrameMessage(header, *payload));
        // Frames finish encoding out of order on several threads: never show an older one after a newer.
        std::uint32_t seen = slot.delivered.load();
        bool newest = false;
        while (header.sequence + 1 > seen) {
          if (slot.delivered.compare_exchange_weak(seen, header.sequence + 1)) {
            newest = true;
            break;
          }
        }
        {
          std::lock_guard g(mMutex);
          if (newest) {
            slot.lastKey = key;
            slot.lastPayload = payload;
            slot.lastHeader = header;
          }
        }
        if (!newest) {
          mMetrics.framesDropped++;
          if (endState) {
            if (auto c = client.lock()) c->playStateChanged(playId, *endState);
          }
          return done();
        }
        mMetrics.requestToFrameSeconds.observe(seconds(Clock::now() - received));
        if (auto c = client.lock()) {
          FrameReport r{requestId,       stepIndex, renderSeconds,     encoded->seconds, seconds(started - received),
                        message->size(), false,     header.warpErrorPx};
          c->frameReady(std::move(message), r);
        }
        if (endState) {
          if (auto c = client.lock()) c->playStateChanged(playId, *endState);
        }
        done();
      });
  lock.lock();
  advancePlayback(/*announceEnd=*/!endState);
}

}  // namespace warpvis::daemon
