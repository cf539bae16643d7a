#pragma once
// The daemon's counters and latency histograms, exposed at /metrics in Prometheus' text format
// (version 0.0.4). Lock-free counters; histograms take a short mutex per observation.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace warpvis::daemon {

class Histogram {
 public:
  explicit Histogram(std::vector<double> upperBounds);  // seconds, increasing; +Inf is implied
  void observe(double seconds);
  // The Prometheus lines of this histogram named `name` with `help`.
  std::string text(const std::string& name, const std::string& help) const;
  std::uint64_t count() const;
  double quantile(double q) const;  // from the buckets (upper bound of the bucket holding q)

 private:
  std::vector<double> mBounds;
  mutable std::mutex mMutex;
  std::vector<std::uint64_t> mCounts;  // per bucket, +Inf last
  double mSum = 0.0;
  std::uint64_t mTotal = 0;
};

struct Metrics {
  Metrics();
  std::atomic<std::uint64_t> framesSent{0};
  std::atomic<std::uint64_t> framesDropped{0};      // replaced in a slow client's latest-wins slot
  std::atomic<std::uint64_t> framesReused{0};       // unchanged scene: last frame sent again
  std::atomic<std::uint64_t> videoKeyframes{0};     // video frames sent as keyframes
  std::atomic<std::uint64_t> videoStills{0};        // stills sent after a video session's frames stopped
  std::atomic<std::uint64_t> requestsCoalesced{0};  // scene requests superseded before rendering
  std::atomic<std::uint64_t> bytesSent{0};
  std::atomic<std::uint64_t> warpCacheHits{0}, warpCacheMisses{0}, warpCacheEvictions{0};
  std::atomic<std::uint64_t> warpCacheWaits{0};  // hits built by another daemon sharing the cache while this one waited
  std::atomic<std::uint64_t> warpBuildsCancelled{0};  // opens nobody waited for any more
  std::atomic<std::uint64_t> gpuCacheHits{0}, gpuCacheMisses{0}, gpuEvictions{0};
  std::atomic<std::uint64_t> stepReads{0}, stepReadFailures{0};
  // Per step: the float values read, what the one quantiser made of them (the cache's unit) and
  // what went to the GPU (scalar texels; a step the texture holds already uploads nothing).
  std::atomic<std::uint64_t> stepBytesRead{0}, stepBytesPrepared{0}, scalarBytesUploaded{0};
  // Moving grids: generations whose warps were built, those found by their content hash (a grid
  // that comes back), and generations uploaded to the GPU.
  std::atomic<std::uint64_t> gridBuilds{0}, gridReuses{0}, gridUploads{0};
  std::atomic<std::uint64_t> errorsSent{0};
  // Parallel in-situ publishing: ranks' parts of steps received, and steps dropped unassembled
  // (a rank never sent its part while --live-steps later ones waited).
  std::atomic<std::uint64_t> liveParts{0}, liveStepsDropped{0};
  std::atomic<std::uint64_t> frameBands{0};  // bands drawn of frames drawn in bands (FrameScheduler.h)
  std::atomic<std::int64_t> sessions{0};
  std::atomic<std::int64_t> gpuResidentBytes{0};   // volumes held on the GPU (under --gpu-memory-mb)
  std::atomic<std::int64_t> framesRendering{0};    // 1 while the render thread draws a frame
  std::atomic<std::int64_t> warpBuildsRunning{0};  // a warp being built or loaded now (the builder: 0 or 1)
  std::atomic<std::uint64_t> sessionsTotal{0};
  Histogram renderSeconds, encodeSeconds, queueSeconds, requestToFrameSeconds;
  Histogram gridBuildSeconds, gridUploadSeconds;  // per generation built / uploaded

  std::string prometheusText() const;
};

}  // namespace warpvis::daemon
