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
  {
    std::lock_guard lock(mMutex);
    mQueue.push_back(Job{std::move(image), options, std::move(done)});
  }
  mWake.notify_one();
}

std::size_t EncoderPool::pending() const {
  std::lock_guard lock(mMutex);
  return mQueue.size() + mRunning;
}

void EncoderPool::run() {
  std::unique_lock lock(mMutex);
  for (;;) {
    mWake.wait(lock, [this] { return mStopping || !mQueue.empty(); });
    // Workers leave only once the queue is empty, so a job queued during shutdown (by a
    // callback) still gets its cancellation callback.
    if (mQueue.empty()) return;
    Job job = std::move(mQueue.front());
    mQueue.pop_front();
    const bool cancelled = mStopping;
    ++mRunning;
    lock.unlock();
    {
      Result<Encoded> result =
          cancelled ? Result<Encoded>(
                          makeError(ErrorCode::Unavailable, "encoding cancelled: the encoder pool is shutting down"))
          : !job.image ? Result<Encoded>(makeError(ErrorCode::InvalidArgument, "no image to encode"))
                       : encode(*job.image, job.options);
      if (job.done) job.done(std::move(result));
      job = Job{};  // release the image and the callback's captures before counting the job done
    }
    lock.lock();
    --mRunning;
  }
}

}  // namespace warpvis::encode
