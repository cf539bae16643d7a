#include "Jobs.h"

#include <warpvis/encode/Video.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <set>

namespace warpvis::cli {

using nlohmann::json;

namespace {

Error invalid(std::string message) {
  return makeError(ErrorCode::InvalidArgument, std::move(message));
}

Result<protocol::SceneUpdate> sceneOf(const FrameJob& job, const std::string& where) {
  if (!job.scene.is_object()) return invalid(where + ".scene: expected a JSON object of scene keys");
  json j = job.scene;
  j["type"] = "scene";
  auto parsed = protocol::parseRequest(j.dump(), std::size_t{1} << 24);
  if (auto* f = std::get_if<protocol::ParseFailure>(&parsed)) return invalid(where + ": " + f->error.message);
  return std::get<protocol::SceneUpdate>(std::get<protocol::Request>(parsed).body);
}

}  // namespace

Result<std::string> outputPath(const std::string& pattern, std::int64_t frame) {
  static const std::regex spec("%(0?)([0-9]*)d");
  std::smatch m;
  if (!std::regex_search(pattern, m, spec)) return pattern;
  std::string number = std::to_string(frame);
  const std::size_t width = m[2].length() ? static_cast<std::size_t>(std::stoi(m[2].str())) : 0;
  if (number.size() < width) number = std::string(width - number.size(), m[1].length() ? '0' : ' ') + number;
  return m.prefix().str() + number + m.suffix().str();
}

Result<std::vector<std::int64_t>> parseSteps(const std::string& text, std::int64_t stepCount) {
  std::vector<std::int64_t> out;
  if (stepCount <= 0) return invalid("the dataset has no steps");
  if (text.empty()) {
    for (std::int64_t s = 0; s < stepCount; ++s) out.push_back(s);
    return out;
  }
  static const std::regex range("^([0-9]+)(?::([0-9]+)(?::([0-9]+))?)?$");
  std::smatch m;
  if (!std::regex_match(text, m, range)) return invalid("steps '" + text + "': expected A, A:B or A:B:STRIDE");
  const std::int64_t a = std::stoll(m[1].str());
  const std::int64_t b = m[2].matched ? std::stoll(m[2].str()) : a;
  const std::int64_t stride = m[3].matched ? std::stoll(m[3].str()) : 1;
  if (stride < 1) return invalid("steps '" + text + "': the stride must be at least 1");
  if (b < a) return invalid("steps '" + text + "': the last step is before the first");
  if (b >= stepCount) {
    return makeError(ErrorCode::NotFound,
                     "steps '" + text + "': the dataset has steps 0.." + std::to_string(stepCount - 1));
  }
  for (std::int64_t s = a; s <= b; s += stride) out.push_back(s);
  return out;
}

Result<void> checkJob(const FrameJob& job, std::size_t index) {
  const std::string where = "job " + std::to_string(index + 1);
  if (job.dataset.empty()) return invalid(where + ": no dataset");
  if (job.output.empty()) return invalid(where + ": no output pattern (-o out/%05d.png)");
  if (job.format != "png" && job.format != "jpeg" && !isVideoJob(job))
    return invalid(where + ".format: '" + job.format + "' is not png, jpeg, mp4 or webm");
  if (job.frames && *job.frames < 1) return invalid(where + ".frames: must be at least 1");
  if (isVideoJob(job)) {
    if (job.output.find('%') != std::string::npos) {
      return invalid(where + ": the output '" + job.output + "' is one " + job.format + " file: no %d");
    }
    if (job.fps < 1 || job.fps > 240) return invalid(where + ".fps: " + std::to_string(job.fps) + " is outside 1..240");
    if (job.jpegQuality) return invalid(where + ".jpeg_quality: not for " + job.format + " (crf, bitrate_kbps)");
  } else if (job.crf || job.bitrateKbps) {
    return invalid(where + ": crf and bitrate_kbps are for mp4 and webm, not " + job.format);
  }
  if (!job.steps.empty()) {
    if (auto s = parseSteps(job.steps, std::int64_t{1} << 40); !s)
      return makeError(s.error().code, where + ": " + s.error().message);
  }
  const bool several = job.frames ? *job.frames > 1 : job.steps.empty() || job.steps.find(':') != std::string::npos;
  if (several && !isVideoJob(job) && job.output.find('%') == std::string::npos) {
    return invalid(where + ": the output '" + job.output + "' has no %d for the frame number");
  }
  if (auto s = sceneOf(job, where); !s) return s.error();
  return {};
}

Result<Batch> parseBatch(const json& j) {
  if (!j.is_object()) return invalid("batch: expected a JSON object with \"jobs\"");
  Batch b;
  static const std::set<std::string> top{"url", "token", "jobs"};
  static const std::set<std::string> keys{"dataset",   "field", "steps",  "frames",       "orbit", "azimuth",
                                          "elevation", "size",  "format", "jpeg_quality", "crf",   "bitrate_kbps",
                                          "fps",       "scene", "output", "warp_voxels"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!top.count(it.key())) return invalid("batch." + it.key() + ": unknown key");
  try {
    b.url = j.value("url", "");
    b.token = j.value("token", "");
    if (!j.contains("jobs") || !j["jobs"].is_array() || j["jobs"].empty()) {
      return invalid("batch.jobs: required, a non-empty array");
    }
    for (const json& item : j["jobs"]) {
      const std::string where = "job " + std::to_string(b.jobs.size() + 1);
      if (!item.is_object()) return invalid(where + ": expected a JSON object");
      for (auto it = item.begin(); it != item.end(); ++it)
        if (!keys.count(it.key())) return invalid(where + "." + it.key() + ": unknown key");
      FrameJob job;
      job.dataset = item.value("dataset", "");
      if (item.contains("field")) job.field = item["field"].get<std::string>();
      if (item.contains("steps")) {
        job.steps = item["steps"].is_number_integer() ? std::to_string(item["steps"].get<std::int64_t>())
                                                      : item["steps"].get<std::string>();
      }
      if (item.contains("frames")) job.frames = item["frames"].get<std::int64_t>();
      job.orbit = item.value("orbit", 0.0);
      if (item.contains("azimuth")) job.azimuth = item["azimuth"].get<double>();
      if (item.contains("elevation")) job.elevation = item["elevation"].get<double>();
      if (item.contains("size")) {
        const json& s = item["size"];
        if (s.is_string()) {
          const std::string t = s.get<std::string>();
          const auto x = t.find('x');
          if (x == std::string::npos) return invalid(where + ".size: '" + t + "' is not WxH");
          job.size = std::array<std::int64_t, 2>{std::stoll(t.substr(0, x)), std::stoll(t.substr(x + 1))};
        } else {
          job.size = s.get<std::array<std::int64_t, 2>>();
        }
      }
      job.format = item.value("format", "png");
      if (item.contains("jpeg_quality")) job.jpegQuality = item["jpeg_quality"].get<int>();
      if (item.contains("crf")) job.crf = item["crf"].get<int>();
      if (item.contains("bitrate_kbps")) job.bitrateKbps = item["bitrate_kbps"].get<int>();
      if (item.contains("fps")) job.fps = item["fps"].get<int>();
      if (item.contains("scene")) job.scene = item["scene"];
      job.output = item.value("output", "");
      if (item.contains("warp_voxels")) job.warpVoxels = item["warp_voxels"].get<std::int64_t>();
      if (auto ok = checkJob(job, b.jobs.size()); !ok) return ok.error();
      b.jobs.push_back(std::move(job));
    }
  } catch (const std::exception& e) {
    return invalid(std::string("batch: ") + e.what());
  }
  return b;
}

namespace {

void drawProgress(std::int64_t done, std::int64_t total, double seconds) {
  const int width = 30;
  const int filled = total > 0 ? static_cast<int>(double(width) * double(done) / double(total)) : width;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar += std::string(static_cast<std::size_t>(width - filled), ' ');
  char line[160];
  std::snprintf(line, sizeof line, "\r[%s] %lld/%lld frames  %.1f fps", bar.c_str(), static_cast<long long>(done),
                static_cast<long long>(total), seconds > 0 ? double(done) / seconds : 0.0);
  std::cerr << line << std::flush;
}

// Where a job's frames go: a file each, or packets into one video file.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Frame i is in already (a file a frame, resuming): skip it.
  virtual bool have(std::int64_t i) = 0;
  virtual Result<void> put(std::int64_t i, const client::Frame& frame) = 0;
  virtual Result<void> finish() { return {}; }
};

// Writes through a temporary and renames, so an existing file is a whole one.
Result<void> writeWhole(const std::filesystem::path& out, std::span<const std::uint8_t> bytes,
                        const std::string& where) {
  std::error_code ec;
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path(), ec);
  const std::filesystem::path tmp = out.string() + ".part";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!f) return makeError(ErrorCode::Unavailable, where + ": cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, out, ec);
  if (ec) return makeError(ErrorCode::Unavailable, where + ": cannot rename to " + out.string() + ": " + ec.message());
  return {};
}

class FileSink final : public FrameSink {
 public:
  FileSink(const FrameJob& job, std::string where, bool force) : mJob(job), mWhere(std::move(where)), mForce(force) {}
  bool have(std::int64_t i) override {
    auto path = outputPath(mJob.output, i);
    std::error_code ec;
    return path && !mForce && std::filesystem::file_size(*path, ec) > 0 && !ec;
  }
  Result<void> put(std::int64_t i, const client::Frame& frame) override {
    auto path = outputPath(mJob.output, i);
    if (!path) return path.error();
    return writeWhole(*path, frame.payload, mWhere);
  }

 private:
  const FrameJob& mJob;
  std::string mWhere;
  bool mForce;
};

// The daemon's packets into one file (written as FILE.part, renamed when finished). The stream
// after a reconnect starts with a keyframe of the new session: the file stays decodable.
class VideoSink final : public FrameSink {
 public:
  VideoSink(const FrameJob& job, std::string where) : mJob(job), mWhere(std::move(where)) {}
  bool have(std::int64_t) override { return false; }
  Result<void> put(std::int64_t i, const client::Frame& frame) override {
    const protocol::FrameHeader& h = frame.header;
    if (!isVideo(h.encoding)) {
      return makeError(ErrorCode::Internal, mWhere + ", frame " + std::to_string(i) + ": the daemon sent " +
                                                toString(h.encoding) + ", not video");
    }
    if (!mWriter) {
      std::error_code ec;
      const std::filesystem::path out(mJob.output);
      if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path(), ec);
      auto writer = encode::VideoFileWriter::create(mJob.output + ".part", h.encoding, h.width, h.height, mJob.fps);
      if (!writer) return makeError(writer.error().code, mWhere + ": " + writer.error().message);
      mWriter = std::move(*writer);
      mWidth = h.width;
      mHeight = h.height;
    }
    if (h.width != mWidth || h.height != mHeight) {
      return makeError(ErrorCode::InvalidArgument, mWhere + ", frame " + std::to_string(i) + ": " +
                                                       std::to_string(h.width) + "x" + std::to_string(h.height) +
                                                       " differs from the file's " + std::to_string(mWidth) + "x" +
                                                       std::to_string(mHeight) + " (a video has one size)");
    }
    if (auto ok = mWriter->write(frame.payload, h.keyframe); !ok) {
      return makeError(ok.error().code, mWhere + ", frame " + std::to_string(i) + ": " + ok.error().message);
    }
    return {};
  }
  Result<void> finish() override {
    if (!mWriter) return {};
    if (auto ok = mWriter->finish(); !ok) return makeError(ok.error().code, mWhere + ": " + ok.error().message);
    std::error_code ec;
    std::filesystem::rename(mJob.output + ".part", mJob.output, ec);
    if (ec)
      return makeError(ErrorCode::Unavailable, mWhere + ": cannot rename to " + mJob.output + ": " + ec.message());
    return {};
  }

 private:
  const FrameJob& mJob;
  std::string mWhere;
  std::unique_ptr<encode::VideoFileWriter> mWriter;
  int mWidth = 0, mHeight = 0;
};

}  // namespace

bool isVideoJob(const FrameJob& job) {
  return job.format == "mp4" || job.format == "webm";
}

Result<RunReport> runJob(client::Client& client, const FrameJob& job, std::size_t index, const RunOptions& options) {
  const std::string where = "job " + std::to_string(index + 1);
  auto base = sceneOf(job, where);
  if (!base) return base.error();
  auto opened = client.open({job.dataset, job.field, job.warpVoxels, std::nullopt});
  if (!opened) return makeError(opened.error().code, where + ": open " + job.dataset + ": " + opened.error().message);
  auto steps = parseSteps(job.steps, static_cast<std::int64_t>(opened->times.size()));
  if (!steps) return makeError(steps.error().code, where + ": " + steps.error().message);
  const std::int64_t frames = job.frames.value_or(static_cast<std::int64_t>(steps->size()));
  const bool orbiting = job.orbit != 0.0 || job.azimuth || job.elevation;
  const double az0 = job.azimuth.value_or(30.0), el = job.elevation.value_or(20.0);

  RunReport report;
  const bool video = isVideoJob(job);
  if (video) {
    std::error_code ec;
    if (!options.force && std::filesystem::file_size(job.output, ec) > 0 && !ec) {
      report.skipped = frames;  // the whole file is there (it is renamed into place once finished)
      return report;
    }
  }
  std::unique_ptr<FrameSink> sink;
  if (video) {
    sink = std::make_unique<VideoSink>(job, where);
  } else {
    sink = std::make_unique<FileSink>(job, where, options.force);
  }
  protocol::Quality quality{job.format, job.jpegQuality, std::nullopt};
  if (video) {
    // No still: the file holds the stream, and the stills would only be skipped.
    quality = protocol::Quality{job.format == "mp4" ? "h264" : "vp9",
                                std::nullopt,
                                std::nullopt,
                                job.bitrateKbps,
                                job.crf,
                                "none",
                                std::nullopt};
  }
  const auto t0 = std::chrono::steady_clock::now();
  bool first = true;
  for (std::int64_t i = 0; i < frames; ++i) {
    if (sink->have(i)) {
      ++report.skipped;
      continue;
    }
    protocol::SceneUpdate u = first ? *base : protocol::SceneUpdate{};
    first = false;
    const std::size_t stepIndex = static_cast<std::size_t>(i * static_cast<std::int64_t>(steps->size()) / frames);
    u.step = (*steps)[stepIndex];
    if (orbiting) u.view = std::array<double, 2>{az0 + job.orbit * double(i) / double(frames), el};
    if (job.size) u.size = job.size;
    u.quality = quality;
    auto frame = client.scene(u);
    if (!frame) {
      return makeError(frame.error().code, where + ", frame " + std::to_string(i) + " (step " +
                                               std::to_string(*u.step) + "): " + frame.error().message);
    }
    if (auto ok = sink->put(i, *frame); !ok) return ok.error();
    ++report.written;
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (options.progress) drawProgress(report.written + report.skipped, frames, report.seconds);
  }
  if (options.progress) std::cerr << '\n';
  if (auto ok = sink->finish(); !ok) return ok.error();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace warpvis::cli
