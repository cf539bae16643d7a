// warpvis-client: scripted requests to a warpvisd.
//   warpvis-client list   --url ws://HOST:PORT
//   warpvis-client frames --url ws://HOST:PORT --dataset NAME --steps 0:399 --orbit 360
//                         --size 1280x720 --format png -o out/%05d.png [--scene scene.json]
//   warpvis-client frames ... --format webm -o orbit.webm   (mp4: H.264, webm: VP9, one file)
//   warpvis-client batch  job.json [--url ws://HOST:PORT]
// Frames whose file exists are skipped (resume a job by running it again; --force renders all).
// Exit status: 0 done, 1 a failure (connection, daemon error, file), 2 a bad command line or
// batch file. Failures print one line naming the job, frame and step.

#include "Jobs.h"

#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>
#include <unistd.h>

namespace {

using namespace warpvis;

int fail(int code, const std::string& message) {
  std::cerr << "warpvis-client: " << message << '\n';
  return code;
}

Result<std::unique_ptr<client::Client>> connect(const std::string& url, const std::string& token,
                                                std::chrono::seconds reconnect) {
  auto c = client::Client::connect(url, token);
  if (!c) return c.error();
  (*c)->setReconnect(reconnect);
  if (auto h = (*c)->hello(); !h) return h.error();
  return c;
}

int runJobs(const cli::Batch& batch, const cli::RunOptions& options) {
  for (std::size_t i = 0; i < batch.jobs.size(); ++i) {
    if (auto ok = cli::checkJob(batch.jobs[i], i); !ok) return fail(2, ok.error().message);
  }
  if (batch.url.empty()) return fail(2, "no --url (ws://HOST:PORT)");
  auto c = connect(batch.url, batch.token, options.reconnect);
  if (!c) return fail(1, c.error().message);
  for (std::size_t i = 0; i < batch.jobs.size(); ++i) {
    auto r = cli::runJob(**c, batch.jobs[i], i, options);
    if (!r) return fail(1, r.error().message);
    std::cerr << "warpvis-client: job " << i + 1 << ": " << r->written << " frames written, " << r->skipped
              << " already there, " << r->seconds << " s\n";
  }
  if ((*c)->reconnects() > 0) {
    std::cerr << "warpvis-client: reconnected " << (*c)->reconnects() << " time(s), the view restored each time\n";
  }
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{"warpvis-client: scripted frame requests to warpvisd"};
  app.require_subcommand(1);
  std::string url, token;
  bool progress = false, noProgress = false, force = false;
  int reconnectSeconds = 30;
  auto common = [&](CLI::App* sub) {
    sub->add_option("--url", url, "The daemon: ws://HOST:PORT[?token=T]");
    sub->add_option("--token", token, "Access token (or in the URL)");
    sub->add_option("--reconnect", reconnectSeconds,
                    "Seconds to keep reconnecting to a lost daemon (killed, or draining behind a fleet's proxy), "
                    "restoring the view and carrying on (0: a lost daemon ends the run)")
        ->check(CLI::Range(0, 3600));
  };

  auto* list = app.add_subcommand("list", "List the daemon's datasets");
  common(list);

  cli::FrameJob job;
  std::string size, sceneFile;
  auto* frames = app.add_subcommand("frames", "Render a frame sequence (steps × orbit) to files");
  common(frames);
  frames->add_option("--dataset", job.dataset, "Dataset name (as listed)")->required();
  frames->add_option("--field", job.field, "Field (default: the daemon's choice, the first that is not constant)");
  frames->add_option("--steps", job.steps, "Steps A:B[:STRIDE] or A (default: all)");
  frames->add_option("--frames", job.frames, "Frames (default: one per step)");
  frames->add_option("--orbit", job.orbit, "Degrees of azimuth over the sequence");
  frames->add_option("--azimuth", job.azimuth, "Azimuth of frame 0 (30)");
  frames->add_option("--elevation", job.elevation, "Elevation (20)");
  frames->add_option("--size", size, "WIDTHxHEIGHT");
  frames->add_option("--format", job.format,
                     "png (lossless) or jpeg: a file a frame; mp4 (H.264) or webm (VP9): one video file (-o FILE)");
  frames->add_option("--jpeg-quality", job.jpegQuality, "1..100");
  frames->add_option("--crf", job.crf, "mp4/webm: constant quality (h264 0..51, vp9 0..63; default 26)");
  frames->add_option("--bitrate-kbps", job.bitrateKbps, "mp4/webm: target bitrate instead of constant quality");
  frames->add_option("--fps", job.fps, "mp4/webm: frames per second of the file (24)");
  frames->add_option("--warp-voxels", job.warpVoxels, "Warp budget for the open");
  frames->add_option("--scene", sceneFile, "JSON file of scene keys (transfer, mode, camera, ...)");
  frames->add_option("-o,--output", job.output, "Output pattern, %05d is the frame number")->required();
  bool scalarBar = false;
  frames->add_flag("--scalar-bar", scalarBar, "Burn a scalar bar into the frames (scene key scalar_bar)");
  std::string scalarPrecision;
  frames
      ->add_option("--scalar-precision", scalarPrecision,
                   "float32 (default), unorm16 or unorm8: the scalars' storage on the GPU, half or a quarter of "
                   "the bytes per step (scene key scalar_precision)")
      ->check(CLI::IsMember({"float32", "unorm16", "unorm8"}));
  for (auto* sub : {frames}) {
    sub->add_flag("--progress", progress, "Progress bar even when stderr is not a terminal");
    sub->add_flag("--no-progress", noProgress, "No progress bar");
    sub->add_flag("--force", force, "Render frames whose file exists too");
  }

  std::string batchFile;
  auto* batch = app.add_subcommand("batch", "Run the jobs of a JSON batch file");
  common(batch);
  batch->add_option("file", batchFile, "Batch file: {\"url\": ..., \"jobs\": [{...}]}")->required();
  batch->add_flag("--progress", progress, "Progress bar even when stderr is not a terminal");
  batch->add_flag("--no-progress", noProgress, "No progress bar");
  batch->add_flag("--force", force, "Render frames whose file exists too");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  cli::RunOptions options;
  options.progress = !noProgress && (progress || isatty(2));
  options.force = force;
  options.reconnect = std::chrono::seconds(reconnectSeconds);

  if (list->parsed()) {
    if (url.empty()) return fail(2, "no --url (ws://HOST:PORT)");
    auto c = connect(url, token, std::chrono::seconds(0));
    if (!c) return fail(1, c.error().message);
    auto l = (*c)->list();
    if (!l) return fail(1, l.error().message);
    // NAME, TAB, what it is; the same data under other names, or why it cannot open.
    for (const auto& d : *l) {
      std::cout << d.name << "\t" << d.description;
      for (std::size_t n = 0; n < d.also.size(); ++n) std::cout << (n ? ", " : "; also as ") << d.also[n];
      if (!d.openable) std::cout << ": " << d.reason;
      std::cout << "\n";
    }
    return 0;
  }

  cli::Batch b;
  if (frames->parsed()) {
    if (!size.empty()) {
      const auto x = size.find('x');
      try {
        if (x == std::string::npos) throw std::invalid_argument(size);
        job.size = std::array<std::int64_t, 2>{std::stoll(size.substr(0, x)), std::stoll(size.substr(x + 1))};
      } catch (const std::exception&) {
        return fail(2, "--size '" + size + "': expected WIDTHxHEIGHT");
      }
    }
    if (!sceneFile.empty()) {
      std::ifstream in(sceneFile);
      if (!in) return fail(2, "--scene: cannot read " + sceneFile);
      job.scene = nlohmann::json::parse(in, nullptr, false);
      if (job.scene.is_discarded()) return fail(2, "--scene " + sceneFile + ": not valid JSON");
    }
    if (scalarBar && job.scene.is_object()) job.scene["scalar_bar"] = true;
    if (!scalarPrecision.empty() && job.scene.is_object()) job.scene["scalar_precision"] = scalarPrecision;
    b.jobs.push_back(job);
  } else {
    std::ifstream in(batchFile);
    if (!in) return fail(2, "cannot read the batch file " + batchFile);
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded()) return fail(2, batchFile + ": not valid JSON");
    auto parsed = cli::parseBatch(j);
    if (!parsed) return fail(2, batchFile + ": " + parsed.error().message);
    b = std::move(*parsed);
  }
  if (!url.empty()) b.url = url;
  if (!token.empty()) b.token = token;
  return runJobs(b, options);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "warpvis-client: unexpected error: " << e.what() << '\n';
    return 1;
  }
}
