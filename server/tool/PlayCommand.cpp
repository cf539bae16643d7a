// `warpvis play DATA --steps A:B[:stride]`: time-varying playback. A prefetch thread reads and
// converts the steps ahead (server/stream), the render thread uploads each one and renders it
// with a fixed or orbiting camera; optionally every frame is written as a PNG. Every zone plays
// (--zones picks some), split at its seams and with warps from one shared budget, as `warpvis
// render` prepares them (server/pipeline). A step that fails to read is reported and playback
// goes on with the next one.

#include <warpvis/dataset/Dataset.h>
#include <warpvis/egl/EglContext.h>
#include <warpvis/encode/Encode.h>
#include <warpvis/image/Png.h>
#include <warpvis/pipeline/FieldChoice.h>
#include <warpvis/pipeline/ZoneRender.h>
#include <warpvis/render/DefaultScene.h>
#include <warpvis/stream/Playback.h>

#include "Commands.h"
#include "LoadGrid.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace warpvis::tool {
namespace {

struct PlayOptions {
  std::string data, q, function, field;
  std::string zones = "all";
  bool keepSeams = false;
  std::string steps;
  double fps = 0.0;
  double orbit = 0.0;
  std::string view = "30,20", size = "640x480", tf = "viridis", range;
  std::optional<double> maxOpacity;  // given: exactly this at the top; else the default, scaled
  std::string format = "float32", rangeMode = "per-step";
  std::int64_t warpVoxels = 128 * 128 * 128;
  std::size_t budgetMiB = 512;
  std::string output;
  int threads = 0;
  std::string device = "auto";
  bool quiet = false;
  Plot3dFlags plot3d;
};

struct StepRange {
  std::size_t first = 0, end = 0;  // [first, end)
  std::size_t stride = 1;
};

// "A:B[:stride]": steps A, A + stride, … below B (B empty: to the last step).
Result<StepRange> parseSteps(const std::string& text, std::size_t count) {
  StepRange r{0, count, 1};
  if (text.empty()) return r;
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ':')) parts.push_back(item);
  if (!text.empty() && text.back() == ':') parts.emplace_back();
  auto number = [&](const std::string& s, std::size_t& out) -> bool {
    if (s.empty()) return true;
    if (s.find_first_not_of("0123456789") != std::string::npos) return false;
    out = std::stoull(s);
    return true;
  };
  if (parts.size() < 2 || parts.size() > 3 || !number(parts[0], r.first) || !number(parts[1], r.end) ||
      (parts.size() == 3 && (!number(parts[2], r.stride) || r.stride == 0))) {
    return makeError(ErrorCode::InvalidArgument,
                     "--steps: expected A:B[:STRIDE] (steps A, A+STRIDE, ... below B), got '" + text + "'");
  }
  if (r.end > count || r.first >= r.end) {
    return makeError(ErrorCode::InvalidArgument,
                     "--steps " + text + ": the dataset has steps 0.." + std::to_string(count) + " (exclusive)");
  }
  return r;
}

// The output pattern must hold exactly one integer conversion (%d, %05d, …) for the step.
Result<void> checkPattern(const std::string& pattern) {
  if (pattern.empty()) return {};
  if (!pattern.ends_with(".png") && !pattern.ends_with(".jpg") && !pattern.ends_with(".jpeg")) {
    return makeError(ErrorCode::InvalidArgument, "-o: end the pattern in .png (lossless) or .jpg (JPEG quality 90)");
  }
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < pattern.size() && (std::isdigit(static_cast<unsigned char>(pattern[j])) != 0 || pattern[j] == '0')) ++j;
    if (j >= pattern.size() || pattern[j] != 'd') {
      return makeError(ErrorCode::InvalidArgument,
                       "-o: only %d conversions (e.g. %05d) are allowed in '" + pattern + "'");
    }
    ++conversions;
    i = j;
  }
  if (conversions != 1) {
    return makeError(ErrorCode::InvalidArgument,
                     "-o: the pattern needs one %d for the step number, e.g. frames/%05d.png");
  }
  return {};
}

// PNG, or JPEG (quality 90, 4:4:4: frames for movies and reports) by the name's extension.
Result<void> writeFrame(const std::string& name, const image::Image& frame) {
  if (name.ends_with(".png")) return image::writePng(name, frame);
  auto jpeg = encode::encode(frame, {ImageEncoding::Jpeg, 90, encode::Subsampling::S444});
  if (!jpeg) return jpeg.error();
  std::ofstream out(name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(jpeg->bytes.data()), static_cast<std::streamsize>(jpeg->bytes.size()));
  if (!out) return makeError(ErrorCode::Unavailable, "cannot write " + name);
  return {};
}

std::string frameName(const std::string& pattern, std::size_t step) {
  std::vector<char> buf(pattern.size() + 32);
  // The pattern was checked to hold exactly one integer conversion.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
  std::snprintf(buf.data(), buf.size(), pattern.c_str(), static_cast<int>(step));
#pragma GCC diagnostic pop
  return buf.data();
}

Result<std::vector<double>> numberList(const std::string& text, std::size_t count, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v)) {
      return makeError(ErrorCode::InvalidArgument, what + ": '" + item + "' is not a finite number");
    }
    out.push_back(v);
  }
  if (out.size() != count) {
    return makeError(ErrorCode::InvalidArgument,
                     what + ": expected " + std::to_string(count) + " numbers, got '" + text + "'");
  }
  return out;
}

// "step N: message", without doubling the prefix the step source already put there.
std::string stepMessage(std::size_t step, const std::string& message) {
  const std::string prefix = "step " + std::to_string(step) + ": ";
  return message.rfind(prefix, 0) == 0 ? message : prefix + message;
}

void progress(std::size_t done, std::size_t total, double seconds) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? static_cast<int>(double(kWidth) * double(done) / double(total)) : kWidth;
  std::fprintf(stderr, "\r[%s%s] %zu/%zu steps, %.1f steps/s ",
               std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), done, total,
               seconds > 0.0 ? double(done) / seconds : 0.0);
  std::fflush(stderr);
}

int run(const PlayOptions& o) {
  const char* cmd = "warpvis play";
  auto fail = [&](int status, const std::string& message) {
    std::cerr << cmd << ": " << message << '\n';
    return status;
  };
  if (auto ok = checkPattern(o.output); !ok) return fail(2, ok.error().message);
  auto format = parseScalarFormat(o.format);
  if (!format) return fail(2, "--format: " + format.error().message);
  auto rangeMode = stream::parseRangeMode(o.rangeMode);
  if (!rangeMode) return fail(2, "--range-mode: " + rangeMode.error().message);
  if (!(o.fps >= 0.0)) return fail(2, "--fps must be 0 (as fast as possible) or positive");
  auto hints = o.plot3d.hints();
  if (!hints) return fail(2, hints.error().message);
  dataset::OpenOptions open;
  open.hints = *hints;
  if (!o.q.empty()) open.q = o.q;
  if (!o.function.empty()) open.function = o.function;
  auto ds = dataset::openDataset(o.data, open);
  if (!ds) return fail(1, ds.error().message);
  std::shared_ptr<const dataset::Dataset> data(std::move(*ds));
  auto zoneList = pipeline::parseZoneList(o.zones, data->zones().size());
  if (!zoneList) return fail(2, zoneList.error().message);
  std::size_t field = 0;
  if (!o.field.empty()) {
    auto f = data->fieldIndex(o.field);
    if (!f) return fail(2, f.error().message);
    field = *f;
  }
  auto steps = parseSteps(o.steps, data->steps().size());
  if (!steps) return fail(2, steps.error().message);
  // No --field: the first field that is not constant at the first step (pipeline/FieldChoice.h).
  std::vector<std::string> fieldNotes;
  if (o.field.empty()) {
    auto choice = pipeline::chooseField(*data, steps->first, *zoneList);
    if (!choice) return fail(1, choice.error().message);
    field = choice->field;
    fieldNotes = std::move(choice->notes);
  }

  int w = 0, h = 0;
  char x = 0;
  std::istringstream size(o.size);
  if (!(size >> w >> x >> h) || x != 'x' || !size.eof() || w < 1 || h < 1) {
    return fail(2, "--size: expected WIDTHxHEIGHT, got '" + o.size + "'");
  }
  auto view = numberList(o.view, 2, "--view");
  if (!view) return fail(2, view.error().message);

  // The zones shown as `warpvis render` prepares them: seam pieces, one warp budget.
  pipeline::ZoneSetOptions zo;
  zo.zones = *zoneList;
  zo.splitSeams = !o.keepSeams;
  zo.warpVoxels = o.warpVoxels;
  zo.threads = o.threads;
  const auto tWarp = std::chrono::steady_clock::now();
  auto setOr = pipeline::prepareZoneSet(data->zones(), zo);
  if (!setOr) return fail(1, setOr.error().message);
  const pipeline::ZoneSet& set = *setOr;
  const double warpSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tWarp).count();

  auto datasetSource = stream::DatasetStepSource::create(data, field);
  if (!datasetSource) return fail(1, datasetSource.error().message);
  auto pieces = pipeline::pieceSteps(std::shared_ptr<const stream::StepSource>(std::move(*datasetSource)), set);
  if (!pieces) return fail(1, pieces.error().message);
  std::shared_ptr<const stream::StepSource> source(std::move(*pieces));

  stream::PlaybackOptions po;
  po.prefetch.format = *format;  // several zones: one range over all of them (Prefetcher.h)
  po.prefetch.rangeMode = *rangeMode;
  po.prefetch.memoryBudget = o.budgetMiB << 20;
  po.prefetch.firstStep = steps->first;
  po.prefetch.stride = static_cast<std::ptrdiff_t>(steps->stride);
  po.warp.threads = o.threads;
  if (source->movingGrid()) {
    // A moving grid: Playback builds each grid generation's warps, at the first one's voxels.
    std::int64_t voxels = 0;
    for (const pipeline::ZonePiece& p : set.pieces) voxels += p.warp->res.voxels();
    if (set.pieces.size() == 1) {
      po.warp.resolution = set.pieces.front().warp->res;
    } else {
      const int side = std::max(2, static_cast<int>(std::lround(std::cbrt(double(voxels)))));
      po.warp.resolution = {side, side, side};
    }
    po.warp.method = zo.method;
  } else {
    po.volumes = pipeline::volumesOf(set);
  }
  if (*rangeMode == stream::RangeMode::Global) {
    const stream::RangeScan scan = stream::scanGlobalRange(*source);
    po.prefetch.globalRange = scan.range;
    std::printf("  global range [%g, %g] from one pass over %zu steps (%.2f s)\n", scan.range.lo, scan.range.hi,
                source->stepCount(), scan.seconds);
  }

  // The transfer function: the default one (render/DefaultScene.h) for the first readable step
  // with this preset, over --range when given.
  std::optional<render::DisplayRange> range;
  if (!o.range.empty()) {
    auto r = numberList(o.range, 2, "--range");
    if (!r) return fail(2, r.error().message);
    range = render::DisplayRange{(*r)[0], (*r)[1]};
  }
  render::ValueSummary summary;
  for (std::size_t s = steps->first; s < steps->end; s += steps->stride) {
    auto v = pipeline::readPieceScalars(*data, field, s, set);
    if (!v) continue;
    summary = render::summariseValues(*v, pipeline::pieceWeights(set));
    break;
  }
  auto tf =
      render::defaultTransfer(summary, o.tf, o.maxOpacity.value_or(render::kDefaultMaxOpacity), render::Mapping::Linear,
                              range, o.maxOpacity ? 0.0 : render::typicalPathUnits(set.box, summary));
  if (!tf) return fail(2, tf.error().message);

  auto ctxOptions = egl::optionsForDeviceFlag(o.device);
  if (!ctxOptions) return fail(2, ctxOptions.error().message);
  auto context = egl::Context::create(*ctxOptions);
  if (!context) return fail(1, context.error().message);
  render::RendererOptions ro;
  ro.threads = o.threads;
  auto renderer = render::VolumeRenderer::create(ro);
  if (!renderer) return fail(1, renderer.error().message);
  auto playback = stream::Playback::create(source, **renderer, po);
  if (!playback) return fail(1, playback.error().message);
  stream::Playback& play = **playback;

  render::Scene scene;
  scene.width = w;
  scene.height = h;
  scene.transfer = *tf;
  render::DefaultView dv;
  dv.elevation = (*view)[1];
  const std::size_t total = (steps->end - steps->first + steps->stride - 1) / steps->stride;
  const std::size_t shown = zoneList->empty() ? data->zones().size() : zoneList->size();
  std::int64_t warpVoxels = 0;
  for (const pipeline::ZonePiece& p : set.pieces) warpVoxels += p.warp->res.voxels();
  std::printf(
      "%s: %zu of %zu zone(s) as %zu piece(s), field '%s', %zu steps (%zu:%zu:%zu), %s scalars (%s range), "
      "warps %lld voxels (%.2f s)\n",
      data->name().c_str(), shown, data->zones().size(), set.pieces.size(), data->fields()[field].name.c_str(), total,
      steps->first, steps->end, steps->stride, toString(*format), stream::toString(*rangeMode),
      static_cast<long long>(warpVoxels), warpSeconds);
  for (const std::string& note : set.notes) std::printf("  %s\n", note.c_str());
  for (const std::string& note : fieldNotes) std::printf("  %s\n", note.c_str());

  const bool tty = isatty(STDERR_FILENO) != 0 && !o.quiet;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  double maxQuantError = 0.0, quantBound = 0.0;
  std::size_t done = 0;
  for (std::size_t s = steps->first; s < steps->end; s += steps->stride, ++done) {
    if (o.fps > 0.0) {
      // Pace to the requested rate: frame `done` is due at done / fps.
      const double due = double(done) / o.fps;
      if (due > elapsed()) std::this_thread::sleep_for(std::chrono::duration<double>(due - elapsed()));
    }
    dv.azimuth = (*view)[0] + o.orbit * double(done);
    scene.camera = render::defaultCamera(set.box, w, h, dv);
    auto frame = play.renderStep(s, scene);
    if (!frame) {
      if (tty) std::fputc('\n', stderr);
      std::cerr << cmd << ": " << stepMessage(s, frame.error().message) << " (skipped)\n";
    } else {
      if (auto prepared = play.prefetcher().tryGet(s)) {
        maxQuantError = std::max(maxQuantError, prepared->error.maxAbs);
        quantBound = std::max(quantBound, prepared->error.bound);
      }
      if (!o.output.empty()) {
        const std::string name = frameName(o.output, s);
        if (auto ok = writeFrame(name, frame->image); !ok) return fail(1, ok.error().message);
      }
    }
    if (tty) progress(done + 1, total, elapsed());
  }
  const double seconds = elapsed();
  if (tty) std::fputc('\n', stderr);

  const stream::PlaybackStats& st = play.stats();
  const render::UploadCounters& up = (*renderer)->counters();
  const stream::PrefetchStats pf = play.prefetcher().stats();
  std::printf(
      "  played %zu of %zu steps in %.2f s: %.2f steps/s; %.0f bytes uploaded per step (scalars %llu uploads)\n",
      st.steps, total, seconds, seconds > 0.0 ? double(st.steps) / seconds : 0.0,
      st.steps > 0 ? double(up.scalarBytes) / double(st.steps) : 0.0,
      static_cast<unsigned long long>(up.scalarUploads));
  if (source->movingGrid()) {
    // The first grid's pieces (built above, for the view) and one build per grid shown after.
    std::printf("  moving grid: %zu grid(s) built in playback (%.3f s), %zu step(s) on the grid shown before\n",
                st.warpBuilds, st.warpBuildSeconds, st.gridsUnchanged);
  }
  std::printf(
      "  warp: %zu built (%.3f s), %llu upload(s) (%llu bytes); prefetch: %llu reads, %.3f s reading, "
      "%llu cancelled, peak %zu of %zu bytes; render thread waited %.3f s\n",
      set.pieces.size(), warpSeconds, static_cast<unsigned long long>(up.warpUploads),
      static_cast<unsigned long long>(up.warpBytes), static_cast<unsigned long long>(pf.reads), pf.readSeconds,
      static_cast<unsigned long long>(pf.cancellations), pf.peakBytes, play.prefetcher().budget(), st.waitSeconds);
  if (*format != ScalarFormat::Float32) {
    std::printf("  quantisation (%s): max error %g in field units (half a step: %g)\n", toString(*format),
                maxQuantError, quantBound);
  }
  if (!st.failed.empty()) {
    std::printf("  %zu step(s) failed:", st.failed.size());
    for (const auto& [step, error] : st.failed) std::printf(" %zu", step);
    std::printf("\n");
    for (const auto& [step, error] : st.failed) std::printf("    %s\n", stepMessage(step, error.message).c_str());
    return 1;
  }
  return 0;
}

}  // namespace

Runner addPlayCommand(CLI::App& app) {
  auto o = std::make_shared<PlayOptions>();
  CLI::App* cmd = app.add_subcommand("play", "Play the time steps of a dataset (optionally writing PNG frames)");
  cmd->add_option("data", o->data, "Dataset (warpvis-raw .json, PLOT3D grid, .p3d, .vts/.pvd, .cgns)")->required();
  cmd->add_option("--steps", o->steps, "A:B[:STRIDE]: steps A, A+STRIDE, ... below B (default: all)");
  cmd->add_option("--fps", o->fps, "Pace playback to N frames per second (default 0: as fast as possible)");
  cmd->add_option("--orbit", o->orbit, "Turn the camera by DEG degrees of azimuth per step (default 0: fixed)");
  cmd->add_option("-o,--output", o->output,
                  "Frame pattern with one %d for the step: frames/%05d.png (lossless) or frames/%05d.jpg (JPEG q90)");
  cmd->add_option("--q", o->q, "PLOT3D solution (Q) file for a bare PLOT3D grid");
  cmd->add_option("--function", o->function, "PLOT3D function file for a bare PLOT3D grid");
  cmd->add_option("--field", o->field, "Scalar field (default: the first that is not constant)");
  cmd->add_option("--zones", o->zones, "Zones to play: all (default) or a list such as 0,2,5-7");
  cmd->add_flag("--keep-seams", o->keepSeams, "Do not split zones that close on themselves (O- and C-grids)");
  cmd->add_option("--view", o->view, "AZIMUTH,ELEVATION in degrees of the camera fitted to the box (default 30,20)");
  cmd->add_option("--size", o->size, "WIDTHxHEIGHT (default 640x480)");
  cmd->add_option("--tf", o->tf, "Transfer-function preset (viridis, cool-warm, grey, hue)");
  cmd->add_option("--range", o->range, "LO,HI of the transfer function (default: the first step's range)");
  cmd->add_option(
      "--max-opacity", o->maxOpacity,
      "The preset's largest opacity, exactly (default: 0.8, scaled down so a typical ray stays see-through)");
  cmd->add_option("--format", o->format, "Scalar upload format: float32 (default), unorm16 or unorm8");
  cmd->add_option("--range-mode", o->rangeMode,
                  "Quantisation range: per-step (default) or global (one pass over every step first; one zone)");
  cmd->add_option("--warp-voxels", o->warpVoxels, "Warp voxel budget (default 128^3)");
  cmd->add_option("--budget", o->budgetMiB, "Prefetch memory budget in MiB (default 512)");
  cmd->add_option("--threads", o->threads, "CPU threads for the warp build (default: all)");
  cmd->add_option("--egl-device", o->device, "auto, hardware, software or a device index");
  cmd->add_flag("--quiet", o->quiet, "No progress bar");
  o->plot3d.addTo(*cmd);
  return [o] { return run(*o); };
}

}  // namespace warpvis::tool
