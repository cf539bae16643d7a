#pragma once
// warpvis-client's scripted jobs: a frame sequence (steps × orbit) of one dataset, rendered by
// a daemon and written as the daemon encoded it (PNG is lossless: the files hold the daemon's
// pixels). Jobs come from the command line or from a JSON batch file; both are checked in full
// (unknown keys, bad ranges, scene shape) before anything is rendered.

#include <warpvis/client/Client.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace warpvis::cli {

struct FrameJob {
  std::string dataset;
  std::optional<std::string> field;
  // Steps "A:B[:S]" (inclusive) or "A"; empty: every step of the dataset.
  std::string steps;
  std::optional<std::int64_t> frames;        // default: one frame per step
  double orbit = 0.0;                        // degrees of azimuth over the whole sequence
  std::optional<double> azimuth, elevation;  // the view of frame 0 (default 30, 20 when orbiting)
  std::optional<std::array<std::int64_t, 2>> size;
  // png | jpeg: a file a frame; mp4 | webm: one video file of every frame (H.264 / VP9, the
  // daemon's packets muxed as they come, not encoded again).
  std::string format = "png";
  std::optional<int> jpegQuality;
  std::optional<int> crf, bitrateKbps;              // mp4 | webm: the stream's rate control (the daemon's default crf)
  int fps = 24;                                     // mp4 | webm: frames per second of the file
  nlohmann::json scene = nlohmann::json::object();  // extra scene keys (a `scene` delta)
  std::string output;                               // "out/%05d.png": %d / %0Nd is the frame number; a video: its file
  std::optional<std::int64_t> warpVoxels;
};

struct Batch {
  std::string url;
  std::string token;
  std::vector<FrameJob> jobs;
};

// Parses and checks a batch file's JSON (strict: unknown keys are errors naming them).
Result<Batch> parseBatch(const nlohmann::json& j);
// Checks one job (the scene's keys against the protocol, the steps syntax, the output pattern).
Result<void> checkJob(const FrameJob& job, std::size_t index);

// Frame `frame` of `pattern`.
Result<std::string> outputPath(const std::string& pattern, std::int64_t frame);
// "A:B[:S]" or "A" → step indices, checked against `stepCount`.
Result<std::vector<std::int64_t>> parseSteps(const std::string& text, std::int64_t stepCount);

struct RunOptions {
  // A lost daemon (killed; draining: it says `reconnect`) is reconnected to for this long, the
  // view restored and the job carried on (Client::setReconnect); 0: a lost daemon ends the run.
  std::chrono::seconds reconnect{30};
  bool progress = false;  // draw a progress bar on stderr
  bool force = false;     // render frames whose file exists too
};

struct RunReport {
  std::int64_t written = 0, skipped = 0;
  double seconds = 0;
};

// Whether the job writes one video file (mp4, webm) rather than a file a frame.
bool isVideoJob(const FrameJob& job);

// Renders the job over `client`; files are written through a temporary and renamed, so an
// existing file is a complete frame (what resuming skips) — or, for a video, the whole file.
Result<RunReport> runJob(client::Client& client, const FrameJob& job, std::size_t index, const RunOptions& options);

}  // namespace warpvis::cli
