#include <warpvis/encode/EncoderPool.h>

#include <algorithm>
#include <utility>

namespace warpvis::encode {

EncoderPool::EncoderPool(int threads) {
  int n = threads;
  if (n <= 0) n = static_cast<int>(std::thread::hardware_concurrency());
  n = std::max(n, 1);
  mWorkers.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) mWorkers.emplace_back([this] { run(); });
}

EncoderPool::~EncoderPool() {
  {
    std::lock_guard lock(mMutex);
    mStopping = true;
  }
  mWake.notify_all();
  for (std::thread& t : mWorkers) t.join();
}

void EncoderPool::submit(std::shared_ptr<const image::Image> image, EncodeOptions options, Callback done) {
  enqueue(Job{std::move(image), options, std::move(done), nullptr, false, false});
}

void EncoderPool::submit(std::shared_ptr<VideoStream> stream, std::shared_ptr<const image::Image> image,
                         EncodeOptions options, bool keyframe, Callback done) {
  enqueue(Job{std::move(image), options, std::move(done), std::move(stream), keyframe, true});
}

void EncoderPool::enqueue(Job job) {
  {
    std::lock_guard lock(mMutex);
    mQueue.push_back(std::move(job));
  }
  // Every worker may need to look: the first one woken can find only a busy stream's job.
  mWake.notify_all();
}

std::deque<EncoderPool::Job>::iterator EncoderPool::nextRunnable() {
  std::vector<const VideoStream*> passed;  // streams whose earlier job waits in the queue
  for (auto it = mQueue.begin(); it != mQueue.end(); ++it) {
    const VideoStream* s = it->stream.get();
    if (!s) return it;
    const bool busy = std::find(mBusyStreams.begin(), mBusyStreams.end(), s) != mBusyStreams.end() ||
                      std::find(passed.begin(), passed.end(), s) != passed.end();
    if (!busy) return it;
    passed.push_back(s);
  }
  return mQueue.end();
}

std::size_t EncoderPool::pending() const {
  std::lock_guard lock(mMutex);
  return mQueue.size() + mRunning;
}

void EncoderPool::run() {
  std::unique_lock lock(mMutex);
  for (;;) {
    auto next = mQueue.end();
    mWake.wait(lock, [&] {
      next = nextRunnable();
      return next != mQueue.end() || (mStopping && mQueue.empty());
    });
    // Workers leave only once the queue is empty, so a job queued during shutdown (by a
    // callback) still gets its cancellation callback.
    if (next == mQueue.end()) return;
    Job job = std::move(*next);
    mQueue.erase(next);
    const bool cancelled = mStopping;
    const VideoStream* stream = job.stream.get();
    if (stream) mBusyStreams.push_back(stream);
    ++mRunning;
    lock.unlock();
    {
      auto error = [](ErrorCode code, const char* message) { return Result<Encoded>(makeError(code, message)); };
      Result<Encoded> result =
          cancelled    ? error(ErrorCode::Unavailable, "encoding cancelled: the encoder pool is shutting down")
          : !job.image ? error(ErrorCode::InvalidArgument, "no image to encode")
          : job.serial ? (job.stream ? job.stream->encode(*job.image, job.options, job.keyframe)
                                     : error(ErrorCode::InvalidArgument, "no video stream to encode the frame in"))
                       : encode(*job.image, job.options);
      if (job.done) job.done(std::move(result));
      job = Job{};  // release the image and the callback's captures before counting the job done
    }
    lock.lock();
    if (stream) mBusyStreams.erase(std::find(mBusyStreams.begin(), mBusyStreams.end(), stream));
    --mRunning;
    // A job of this stream may have been waiting for this one.
    if (stream) mWake.notify_all();
  }
}

}  // namespace warpvis::encode
