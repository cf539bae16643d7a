#include <warpvis/daemon/Metrics.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace warpvis::daemon {

namespace {

// 0.5 ms to 10 s: frame latencies on llvmpipe span this whole range.
std::vector<double> latencyBuckets() {
  return {0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0};
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

}  // namespace

Histogram::Histogram(std::vector<double> upperBounds) : mBounds(std::move(upperBounds)), mCounts(mBounds.size() + 1) {}

void Histogram::observe(double seconds) {
  std::size_t i = 0;
  while (i < mBounds.size() && seconds > mBounds[i]) ++i;
  std::lock_guard lock(mMutex);
  ++mCounts[i];
  mSum += seconds;
  ++mTotal;
}

std::uint64_t Histogram::count() const {
  std::lock_guard lock(mMutex);
  return mTotal;
}

double Histogram::quantile(double q) const {
  std::lock_guard lock(mMutex);
  if (mTotal == 0) return 0.0;
  const double target = q * double(mTotal);
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < mCounts.size(); ++i) {
    cumulative += mCounts[i];
    if (double(cumulative) >= target) return i < mBounds.size() ? mBounds[i] : std::numeric_limits<double>::infinity();
  }
  return std::numeric_limits<double>::infinity();
}

std::string Histogram::text(const std::string& name, const std::string& help) const {
  std::lock_guard lock(mMutex);
  std::ostringstream s;
  s << "# HELP " << name << ' ' << help << "\n# TYPE " << name << " histogram\n";
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < mBounds.size(); ++i) {
    cumulative += mCounts[i];
    s << name << "_bucket{le=\"" << number(mBounds[i]) << "\"} " << cumulative << '\n';
  }
  s << name << "_bucket{le=\"+Inf\"} " << mTotal << '\n'
    << name << "_sum " << number(mSum) << '\n'
    << name << "_count " << mTotal << '\n';
  return s.str();
}

Metrics::Metrics()
    : renderSeconds(latencyBuckets()),
      encodeSeconds(latencyBuckets()),
      queueSeconds(latencyBuckets()),
      requestToFrameSeconds(latencyBuckets()),
      gridBuildSeconds(latencyBuckets()),
      gridUploadSeconds(latencyBuckets()) {}

std::string Metrics::prometheusText() const {
  std::ostringstream s;
  auto counter = [&](const char* name, const char* help, std::uint64_t v) {
    s << "# HELP " << name << ' ' << help << "\n# TYPE " << name << " counter\n" << name << ' ' << v << '\n';
  };
  counter("warpvis_frames_sent_total", "Frames sent to clients.", framesSent);
  counter("warpvis_frames_dropped_total", "Frames replaced by a newer one before a slow client took them.",
          framesDropped);
  counter("warpvis_frames_reused_total", "Requests for an unchanged scene answered with the last frame.", framesReused);
  counter("warpvis_video_keyframes_total", "Video frames sent as keyframes (a stream's start, a new size, asked).",
          videoKeyframes);
  counter("warpvis_video_stills_total", "Stills (JPEG or PNG) sent once a video session's frames stopped.",
          videoStills);
  counter("warpvis_requests_coalesced_total", "Scene requests superseded by a newer one before rendering.",
          requestsCoalesced);
  counter("warpvis_bytes_sent_total", "Frame bytes sent (headers included).", bytesSent);
  counter("warpvis_warp_cache_hits_total", "Warps loaded from the disk cache.", warpCacheHits);
  counter("warpvis_warp_cache_misses_total", "Warps built.", warpCacheMisses);
  counter("warpvis_warp_cache_waits_total",
          "Warps another process sharing the cache was building: waited for and read, not built again.",
          warpCacheWaits);
  counter("warpvis_warp_cache_evictions_total", "Least recently used warp files removed to keep the cache bound.",
          warpCacheEvictions);
  counter("warpvis_warp_builds_cancelled_total", "Opens stopped because nobody waited for them.", warpBuildsCancelled);
  counter("warpvis_gpu_cache_hits_total", "Frames whose volume was already resident on the GPU.", gpuCacheHits);
  counter("warpvis_gpu_cache_misses_total", "Volumes uploaded to the GPU.", gpuCacheMisses);
  counter("warpvis_gpu_evictions_total", "Volumes evicted from the GPU to stay under the memory budget.", gpuEvictions);
  counter("warpvis_step_reads_total", "Scalar time steps read from disk.", stepReads);
  counter("warpvis_step_read_failures_total", "Scalar time steps that could not be read.", stepReadFailures);
  counter("warpvis_step_bytes_read_total", "Bytes of scalar values read (float32 as the readers give them).",
          stepBytesRead);
  counter("warpvis_step_bytes_prepared_total", "Bytes of prepared steps (float32, unorm16 or unorm8 texels).",
          stepBytesPrepared);
  counter("warpvis_scalar_bytes_uploaded_total", "Bytes of scalar texels uploaded to the GPU.", scalarBytesUploaded);
  counter("warpvis_grid_builds_total", "Moving grids: grid generations read and given warps.", gridBuilds);
  counter("warpvis_grid_reuses_total", "Moving grids: generations whose warps a generation of the same content had.",
          gridReuses);
  counter("warpvis_grid_uploads_total", "Moving grids: generations uploaded to the GPU.", gridUploads);
  counter("warpvis_errors_sent_total", "Error messages sent to clients.", errorsSent);
  counter("warpvis_live_parts_total", "Parallel in-situ publishing: ranks' parts of steps received.", liveParts);
  counter("warpvis_live_steps_dropped_total",
          "Parallel in-situ publishing: steps dropped unassembled (a rank's part never came).", liveStepsDropped);
  counter("warpvis_frame_bands_total",
          "Bands drawn of costly frames drawn a band of rows per turn, other sessions' frames in between.", frameBands);
  counter("warpvis_sessions_total", "Sessions accepted since start.", sessionsTotal);
  s << "# HELP warpvis_frames_rendering Frames being drawn now (the render thread: 0 or 1).\n"
       "# TYPE warpvis_frames_rendering gauge\nwarpvis_frames_rendering "
    << framesRendering.load() << '\n';
  s << "# HELP warpvis_warp_builds_running Warps the builder thread is building or loading from the disk cache now (0 "
       "or 1).\n"
       "# TYPE warpvis_warp_builds_running gauge\nwarpvis_warp_builds_running "
    << warpBuildsRunning.load() << '\n';
  s << "# HELP warpvis_sessions Open sessions.\n# TYPE warpvis_sessions gauge\nwarpvis_sessions " << sessions.load()
    << '\n';
  s << "# HELP warpvis_gpu_resident_bytes Volumes (warps and scalars) held on the GPU.\n"
       "# TYPE warpvis_gpu_resident_bytes gauge\nwarpvis_gpu_resident_bytes "
    << gpuResidentBytes.load() << '\n';
  s << renderSeconds.text("warpvis_render_seconds", "GPU render time per frame (upload, draw, readback).")
    << encodeSeconds.text("warpvis_encode_seconds", "Image encode time per frame.")
    << queueSeconds.text("warpvis_queue_seconds", "Time a request waited for the render thread.")
    << requestToFrameSeconds.text("warpvis_request_to_frame_seconds",
                                  "From a scene request's arrival to its frame handed to the network.")
    << gridBuildSeconds.text("warpvis_grid_build_seconds",
                             "Moving grids: reading a grid generation and building its warps (builder thread).")
    << gridUploadSeconds.text("warpvis_grid_upload_seconds",
                              "Moving grids: uploading a generation's grid and warps (render thread).");
  return s.str();
}

}  // namespace warpvis::daemon
