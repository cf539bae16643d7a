#pragma once
// A fixed set of encoder threads fed from one FIFO queue, so that encoding frames runs beside the
// render thread instead of after it. Each worker owns its TurboJPEG handles (encode() keeps them
// per thread). Images are shared immutable buffers: submit never copies pixels.
//
// A video stream's frames (submit with its VideoStream) run one at a time in the order they were
// submitted: a worker takes a stream's job only when none of that stream's is running, so the
// stream's encoder sees its frames in order while other sessions' jobs keep the workers busy.
//
// The queue is not bounded here: the scheduler above it keeps at most a frame or two per session
// in flight (latest wins), and only it knows which frames are stale.

#include <warpvis/core/Result.h>
#include <warpvis/encode/Encode.h>
#include <warpvis/encode/Video.h>
#include <warpvis/image/Image.h>

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace warpvis::encode {

class EncoderPool {
 public:
  // `threads` workers; 0 (or less) means std::thread::hardware_concurrency(), at least 1.
  explicit EncoderPool(int threads);
  // Jobs already running finish; jobs still queued are cancelled: their callback is called (on a
  // worker thread) with an Unavailable error, so every submitted job gets exactly one callback.
  // Then the workers are joined. Must not be called from a callback.
  ~EncoderPool();
  EncoderPool(const EncoderPool&) = delete;
  EncoderPool& operator=(const EncoderPool&) = delete;

  // Called once per job on a worker thread, with the encoded frame or the error. It must not
  // throw (an exception would end the process) and should be quick: it holds up that worker.
  using Callback = std::function<void(Result<Encoded>)>;

  // Queues `image` for encoding with `options`; thread-safe. A null image or bad options reach
  // `done` as an InvalidArgument error, from a worker like any other result.
  void submit(std::shared_ptr<const image::Image> image, EncodeOptions options, Callback done);
  // A frame of `stream` (VideoStream::encode with `keyframe`), after the stream's frames
  // submitted before it. A null stream: InvalidArgument, from a worker.
  void submit(std::shared_ptr<VideoStream> stream, std::shared_ptr<const image::Image> image, EncodeOptions options,
              bool keyframe, Callback done);

  // Jobs submitted whose callback has not returned yet (queued plus running).
  std::size_t pending() const;
  int threads() const { return static_cast<int>(mWorkers.size()); }

 private:
  struct Job {
    std::shared_ptr<const image::Image> image;
    EncodeOptions options;
    Callback done;
    std::shared_ptr<VideoStream> stream;  // null: a frame of its own
    bool keyframe = false;
    bool serial = false;  // submitted with a stream (null or not)
  };
  void run();
  void enqueue(Job job);
  // The first job a worker may take (none of its stream's running); end() when none. Lock held.
  std::deque<Job>::iterator nextRunnable();

  mutable std::mutex mMutex;
  std::condition_variable mWake;
  std::deque<Job> mQueue;
  std::size_t mRunning = 0;
  std::vector<const VideoStream*> mBusyStreams;  // streams with a job running
  bool mStopping = false;
  std::vector<std::thread> mWorkers;
};

}  // namespace warpvis::encode
