// `warpvis render DATA -o out.png`: one frame of a dataset, by any render mode, on the EGL
// device (raycast, slice, resampled) or the CPU (reference), with its timings, and for GPU
// modes optionally the image error against the exact reference (--compare-reference).

#include <warpvis/dataset/Dataset.h>
#include <warpvis/egl/EglContext.h>
#include <warpvis/image/Compare.h>
#include <warpvis/image/Png.h>
#include <warpvis/pipeline/FieldChoice.h>
#include <warpvis/pipeline/ZoneRender.h>
#include <warpvis/render/DefaultScene.h>
#include <warpvis/render/ReferenceRenderer.h>
#include <warpvis/render/ScalarBar.h>
#include <warpvis/render/SceneJson.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/warp/WarpError.h>

#include "Commands.h"
#include "LoadGrid.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace warpvis::tool {
namespace {

struct RenderOptions {
  std::string data, q, function;
  std::string field;
  std::size_t step = 0;
  std::string zones = "all";
  bool keepSeams = false;
  std::string camera, view = "30,20", projection = "perspective";
  double viewAngle = 30.0;
  std::string tf = "viridis";
  std::string range;
  std::optional<double> maxOpacity;  // given: exactly this at the top; else the default, scaled
  bool log = false;
  bool invert = false;  // the preset's colours end for end
  std::string size = "640x480";
  std::string mode = "raycast";
  std::string warpRes;
  std::int64_t warpVoxels = 128 * 128 * 128;
  std::string warpPrecision = "unorm16", scalarPrecision = "float32", filter = "auto";
  int slices = 800;
  double sampleDistance = 0.0, unitDistance = 0.0;
  int resampled = 256;
  std::string background = "0,0,0";
  std::vector<std::string> surfaces;
  bool outline = false;
  bool scalarBar = false;  // burned into the written image
  bool shading = false;
  std::string output;
  bool compareReference = false;
  std::string diff;
  int threads = 0;
  std::string device = "auto";
  Plot3dFlags plot3d;
};

// Text that is JSON, or the name of a file holding JSON.
Result<nlohmann::json> jsonArgument(const std::string& text, const std::string& what) {
  const std::size_t start = text.find_first_not_of(" \t\n");
  if (start != std::string::npos && (text[start] == '{' || text[start] == '[')) {
    return render::parseJsonText(text, what);
  }
  std::ifstream in(text);
  if (!in) return makeError(ErrorCode::NotFound, what + ": '" + text + "' is neither JSON nor a readable file");
  std::stringstream ss;
  ss << in.rdbuf();
  return render::parseJsonText(ss.str(), what + " file '" + text + "'");
}

Result<std::vector<double>> numbers(const std::string& text, std::size_t count, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument(item);
      out.push_back(v);
    } catch (const std::exception&) {
      return makeError(ErrorCode::InvalidArgument, what + ": '" + item + "' is not a finite number");
    }
  }
  if (out.size() != count) {
    return makeError(ErrorCode::InvalidArgument,
                     what + ": expected " + std::to_string(count) + " comma-separated numbers, got '" + text + "'");
  }
  return out;
}

Result<render::Scene> buildScene(const RenderOptions& o, const grid::Aabb& box, const render::ValueSummary& summary) {
  render::Scene s;
  s.step = o.step;
  int w = 0, h = 0;
  char x = 0;
  std::istringstream size(o.size);
  if (!(size >> w >> x >> h) || x != 'x' || !size.eof()) {
    return makeError(ErrorCode::InvalidArgument, "--size: expected WIDTHxHEIGHT, got '" + o.size + "'");
  }
  s.width = w;
  s.height = h;
  auto mode = render::parseRenderMode(o.mode);
  if (!mode) return mode.error();
  s.mode = *mode;
  auto wp = render::parseWarpPrecision(o.warpPrecision);
  if (!wp) return wp.error();
  s.warpPrecision = *wp;
  auto sp = parseScalarFormat(o.scalarPrecision);
  if (!sp) return sp.error();
  s.scalarPrecision = *sp;
  auto f = render::parseFilter(o.filter);
  if (!f) return f.error();
  s.filter = *f;
  s.slices = o.slices;
  s.sampleDistance = o.sampleDistance;
  s.opacityUnitDistance = o.unitDistance;
  s.resampledResolution = o.resampled;
  // R,G,B or BOTTOM:TOP (each R,G,B): one colour or a vertical gradient.
  const std::size_t colon = o.background.find(':');
  auto bg = numbers(o.background.substr(0, colon), 3, "--background");
  if (!bg) return bg.error();
  s.background = {(*bg)[0], (*bg)[1], (*bg)[2], 1.0};
  if (colon != std::string::npos) {
    auto top = numbers(o.background.substr(colon + 1), 3, "--background (the top colour, after ':')");
    if (!top) return top.error();
    s.backgroundTop = glm::dvec4((*top)[0], (*top)[1], (*top)[2], 1.0);
  }
  for (const std::string& text : o.surfaces) {
    auto surface = render::parseSurface(text);
    if (!surface) return makeError(surface.error().code, "--surface: " + surface.error().message);
    s.surfaces.push_back(*surface);
  }
  s.outline = o.outline;
  s.shading = o.shading;

  // Camera: explicit JSON, else fitted to the box from --view azimuth,elevation.
  render::Projection projection = render::Projection::Perspective;
  if (o.projection == "orthographic") {
    projection = render::Projection::Orthographic;
  } else if (o.projection != "perspective") {
    return makeError(ErrorCode::InvalidArgument,
                     "--projection: '" + o.projection + "' is not perspective or orthographic");
  }
  auto view = numbers(o.view, 2, "--view");
  if (!view) return view.error();
  render::DefaultView dv;
  dv.azimuth = (*view)[0];
  dv.elevation = (*view)[1];
  dv.projection = projection;
  dv.viewAngle = o.viewAngle;
  s.camera = render::defaultCamera(box, w, h, dv);
  if (!o.camera.empty()) {
    auto j = jsonArgument(o.camera, "--camera");
    if (!j) return j.error();
    auto cam = render::cameraFromJson(*j, s.camera);
    if (!cam) return cam.error();
    s.camera = *cam;
  }

  // Transfer function: JSON (inline or a file) or a preset name over --range or the data's range.
  if (o.tf.find_first_of("{[") != std::string::npos || o.tf.find(".json") != std::string::npos) {
    if (!o.range.empty() || o.log || o.invert) {
      // A JSON function states its own points and mapping; silently ignoring these would mislead.
      return makeError(ErrorCode::InvalidArgument,
                       "--range, --log and --invert apply to a preset; a JSON transfer function states its points, "
                       "\"mapping\" and \"invert\"");
    }
    auto j = jsonArgument(o.tf, "--tf");
    if (!j) return j.error();
    auto tf = render::transferFunctionFromJson(*j);
    if (!tf) return tf.error();
    s.transfer = *tf;
  } else {
    // The default transfer function (render/DefaultScene.h) with this preset, over --range when
    // given; under --log the positive values' robust range.
    std::optional<render::DisplayRange> range;
    if (!o.range.empty()) {
      auto r = numbers(o.range, 2, "--range");
      if (!r) return r.error();
      range = render::DisplayRange{(*r)[0], (*r)[1]};
      if (o.log && !(range->lo > 0.0)) return makeError(ErrorCode::InvalidArgument, "--log needs a --range above 0");
    } else if (o.log && summary.positiveCount == 0) {
      return makeError(ErrorCode::InvalidArgument, "--log: the field has no positive values");
    }
    auto tf = render::defaultTransfer(summary, o.tf, o.maxOpacity.value_or(render::kDefaultMaxOpacity),
                                      o.log ? render::Mapping::Log : render::Mapping::Linear, range,
                                      o.maxOpacity ? 0.0 : render::typicalPathUnits(box, summary));
    if (!tf) return tf.error();
    s.transfer = *tf;
    if (o.invert) render::reverseColors(s.transfer);
  }
  return s;
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run(const RenderOptions& o) {
  const char* cmd = "warpvis render";
  if (o.output.empty()) {
    std::cerr << cmd << ": -o FILE.png is required\n";
    return 2;
  }
  auto hints = o.plot3d.hints();
  if (!hints) {
    std::cerr << cmd << ": " << hints.error().message << '\n';
    return 2;
  }
  dataset::OpenOptions open;
  open.hints = *hints;
  if (!o.q.empty()) open.q = o.q;
  if (!o.function.empty()) open.function = o.function;
  auto ds = dataset::openDataset(o.data, open);
  if (!ds) {
    std::cerr << cmd << ": " << ds.error().message << '\n';
    return 1;
  }
  const dataset::Dataset& data = **ds;
  auto zoneList = pipeline::parseZoneList(o.zones, data.zones().size());
  if (!zoneList) {
    std::cerr << cmd << ": " << zoneList.error().message << '\n';
    return 2;
  }
  std::size_t field = 0;
  if (!o.field.empty()) {
    auto f = data.fieldIndex(o.field);
    if (!f) {
      std::cerr << cmd << ": " << f.error().message << '\n';
      return 2;
    }
    field = *f;
  }
  if (o.step >= data.steps().size()) {
    std::cerr << cmd << ": --step " << o.step << " is out of range: the dataset has " << data.steps().size()
              << " step(s)\n";
    return 2;
  }
  // No --field: the first field that is not constant at the step (pipeline/FieldChoice.h).
  std::vector<std::string> fieldNotes;
  if (o.field.empty()) {
    auto choice = pipeline::chooseField(data, o.step, *zoneList);
    if (!choice) {
      std::cerr << cmd << ": " << choice.error().message << '\n';
      return 1;
    }
    field = choice->field;
    fieldNotes = std::move(choice->notes);
  }
  if (o.compareReference && o.mode == "reference") {
    std::cerr << cmd << ": --compare-reference compares a GPU mode with the reference; --mode is already reference\n";
    return 2;
  }
  if (!o.diff.empty() && !o.compareReference) {
    std::cerr << cmd << ": --diff needs --compare-reference\n";
    return 2;
  }
  if ((!o.surfaces.empty() || o.outline) && (o.compareReference || o.mode == "reference")) {
    std::cerr << cmd << ": --surface and --outline are drawn by the GPU modes; the reference renders the volume only\n";
    return 2;
  }
  // The zones shown, split at their seams, with warps from one shared budget.
  pipeline::ZoneSetOptions zo;
  zo.zones = *zoneList;
  zo.splitSeams = !o.keepSeams;
  zo.warpVoxels = o.warpVoxels;
  zo.threads = o.threads;
  zo.buildWarps = o.mode != "reference";
  if (!o.warpRes.empty()) {
    auto r = warp::Resolution::parse(o.warpRes);
    if (!r) {
      std::cerr << cmd << ": --warp-res: " << r.error().message << '\n';
      return 2;
    }
    zo.resolution = *r;
  }
  const auto tWarp = std::chrono::steady_clock::now();
  // A moving grid's step is drawn on its own generation's grid, with the warp resolution the
  // budget gives the first grid (as `play` and the daemon build every generation), so that the
  // frames of a series rendered step by step match theirs.
  if (data.movingGrid() && !zo.resolution && data.zones().size() == 1) {
    zo.resolution = warp::resolutionForBudget(data.zones().front().bounds(), o.warpVoxels);
  }
  auto gridOr = data.readGrid(data.gridGeneration(o.step));
  if (!gridOr) {
    std::cerr << cmd << ": step " << o.step << ": " << gridOr.error().message << '\n';
    return 1;
  }
  auto setOr = pipeline::prepareZoneSet(*gridOr, zo);
  if (!setOr) {
    std::cerr << cmd << ": " << setOr.error().message << '\n';
    return 1;
  }
  const pipeline::ZoneSet& set = *setOr;
  auto valuesOr = pipeline::readPieceScalars(data, field, o.step, set);
  if (!valuesOr) {
    std::cerr << cmd << ": " << valuesOr.error().message << '\n';
    return 1;
  }
  const std::vector<std::vector<float>>& values = *valuesOr;
  const render::ValueSummary summary = render::summariseValues(values, pipeline::pieceWeights(set));
  // A moving grid's camera frames its first grid, as `play` and the daemon do: the frames of a
  // series rendered step by step keep one view.
  grid::Aabb viewBox = set.box;
  if (data.movingGrid()) {
    viewBox = grid::Aabb::none();
    for (std::size_t z = 0; z < data.zones().size(); ++z) {
      if (zoneList->empty() || std::find(zoneList->begin(), zoneList->end(), z) != zoneList->end()) {
        viewBox.extend(data.zones()[z].bounds());
      }
    }
  }
  auto sceneOr = buildScene(o, viewBox, summary);
  if (!sceneOr) {
    std::cerr << cmd << ": " << sceneOr.error().message << '\n';
    return 2;
  }
  render::Scene scene = *sceneOr;
  std::vector<grid::Dims> zoneDims;
  for (const grid::Zone& z : data.zones()) zoneDims.push_back(z.dims());
  if (auto ok = render::checkSurfaces(scene.surfaces, zoneDims); !ok) {
    std::cerr << cmd << ": --surface: " << ok.error().message << '\n';
    return 2;
  }
  if (auto ok = render::validateScene(scene, {}, set.box, 1, data.steps().size()); !ok) {
    std::cerr << cmd << ": " << ok.error().message << '\n';
    return 2;
  }
  scene = render::resolveScene(scene, set.box);
  const std::size_t datasetZones = zoneList->empty() ? data.zones().size() : zoneList->size();
  std::printf("%s: %zu of %zu zone(s) as %zu piece(s), field '%s', step %zu (t = %g)\n", data.name().c_str(),
              datasetZones, data.zones().size(), set.pieces.size(), data.fields()[field].name.c_str(), o.step,
              data.steps()[o.step].time);
  for (const std::string& note : set.notes) std::printf("  %s\n", note.c_str());
  for (const std::string& note : fieldNotes) std::printf("  %s\n", note.c_str());
  {
    const render::ValueSummary& v = summary;
    std::printf("  values [%g, %g], display range [%g, %g] (%lld below, %lld above: outliers), %s%s\n", v.min, v.max,
                v.range.lo, v.range.hi, static_cast<long long>(v.below), static_cast<long long>(v.above),
                v.dominated() ? ("background " + std::to_string(v.mode) + " holds " +
                                 std::to_string(int(std::lround(100.0 * v.modeShare))) + " % (made transparent)")
                                    .c_str()
                              : "no dominant value",
                v.suggestLog() ? "; spans decades: try --log" : "");
  }
  for (const pipeline::ZonePiece& p : set.pieces) {
    if (p.whole) continue;
    std::printf("    zone %zu piece: nodes i %lld..%lld, j %lld..%lld, k %lld..%lld\n", p.datasetZone,
                static_cast<long long>(p.range.lo[0]), static_cast<long long>(p.range.hi[0]),
                static_cast<long long>(p.range.lo[1]), static_cast<long long>(p.range.hi[1]),
                static_cast<long long>(p.range.lo[2]), static_cast<long long>(p.range.hi[2]));
  }
  if (zo.buildWarps) {
    std::int64_t voxels = 0, interior = 0, boundary = 0, exterior = 0;
    for (const pipeline::ZonePiece& p : set.pieces) {
      voxels += p.warp->res.voxels();
      interior += p.warp->stats.interior;
      boundary += p.warp->stats.boundary;
      exterior += p.warp->stats.exterior;
    }
    std::printf("  warps of %lld voxels built in %.3f s (%lld interior, %lld boundary, %lld exterior)\n",
                static_cast<long long>(voxels), since(tWarp), static_cast<long long>(interior),
                static_cast<long long>(boundary), static_cast<long long>(exterior));
  }

  image::Image out;
  if (scene.mode == render::RenderMode::Reference) {
    const auto t0 = std::chrono::steady_clock::now();
    auto reference = pipeline::ZoneReference::build(set, values, {false, warp::Storage::Unorm16, 0, o.threads});
    if (!reference) {
      std::cerr << cmd << ": " << reference.error().message << '\n';
      return 1;
    }
    auto ref = reference->render(scene, o.threads);
    if (!ref) {
      std::cerr << cmd << ": " << ref.error().message << '\n';
      return 1;
    }
    std::printf("  reference: %.3f s, %lld samples (%lld inside the grid)\n", since(t0),
                static_cast<long long>(ref->stats.samples), static_cast<long long>(ref->stats.insideSamples));
    out = std::move(ref->image);
  } else {
    auto ctxOptions = egl::optionsForDeviceFlag(o.device);
    if (!ctxOptions) {
      std::cerr << cmd << ": " << ctxOptions.error().message << '\n';
      return 2;
    }
    auto context = egl::Context::create(*ctxOptions);
    if (!context) {
      std::cerr << cmd << ": " << context.error().message << '\n';
      return 1;
    }
    render::RendererOptions ro;
    ro.threads = o.threads;
    auto renderer = render::VolumeRenderer::create(ro);
    if (!renderer) {
      std::cerr << cmd << ": " << renderer.error().message << '\n';
      return 1;
    }
    render::VolumeRenderer& r = **renderer;
    if (auto ok = pipeline::loadZoneSet(r, set, values, o.step); !ok) {
      std::cerr << cmd << ": " << ok.error().message << '\n';
      return 1;
    }
    auto first = r.render(scene);
    if (!first) {
      std::cerr << cmd << ": " << first.error().message << '\n';
      return 1;
    }
    // The second frame has nothing to compile or upload: the still-frame time.
    auto frame = r.render(scene);
    if (!frame) {
      std::cerr << cmd << ": " << frame.error().message << '\n';
      return 1;
    }
    std::printf("  %s on %s: first frame %.3f s (upload %.3f s), frame %.3f s (draw %.3f s, readback %.4f s)\n",
                frame->stats.variant.c_str(), context->info().glRenderer.c_str(),
                first->stats.uploadSeconds + first->stats.drawSeconds + first->stats.readbackSeconds,
                first->stats.uploadSeconds, frame->stats.drawSeconds + frame->stats.readbackSeconds,
                frame->stats.drawSeconds, frame->stats.readbackSeconds);
    out = std::move(frame->image);
  }

  if (o.compareReference && scene.mode != render::RenderMode::Reference) {
    const auto t0 = std::chrono::steady_clock::now();
    const warp::Storage storage = scene.warpPrecision;
    auto reference = pipeline::ZoneReference::build(set, values, {true, storage, 200'000, o.threads});
    if (!reference) {
      std::cerr << cmd << ": " << reference.error().message << '\n';
      return 1;
    }
    auto ref = reference->render(scene, o.threads);
    if (!ref) {
      std::cerr << cmd << ": " << ref.error().message << '\n';
      return 1;
    }
    // The §4 mean error over the pieces, weighted by their Monte Carlo samples.
    double meanError = 0.0, weight = 0.0;
    for (const warp::WarpError& e : reference->errors()) {
      meanError += e.all.mean * double(e.all.samples);
      weight += double(e.all.samples);
    }
    meanError = weight > 0.0 ? meanError / weight : 0.0;
    auto c = image::compareImages(out, ref->image);
    if (!c) {
      std::cerr << cmd << ": " << c.error().message << '\n';
      return 1;
    }
    const double predicted = pipeline::predictedRmse(*ref);
    std::printf(
        "  against the reference (%.2f s): rmse %.3f, psnr %.2f dB, max %d; predicted rmse from the warp error "
        "%.3f (warp mean error %.5f %% of the diagonal)\n",
        since(t0), c->rmse, c->psnr, c->maxError, predicted, meanError);
    if (!o.diff.empty()) {
      if (auto ok = image::writePng(o.diff, image::differenceImage(out, ref->image, 8.0)); !ok) {
        std::cerr << cmd << ": " << ok.error().message << '\n';
        return 1;
      }
    }
  }
  // After the comparison: the reference has no bar, and the bar is not the renderer's error.
  if (o.scalarBar) {
    if (auto bar = render::drawScalarBar(out, scene.transfer, data.fields()[field].name); !bar) {
      std::cerr << cmd << ": " << bar.error().message << '\n';
      return bar.error().code == ErrorCode::InvalidArgument ? 2 : 1;  // a size too small for it: an option error
    }
  }
  if (auto ok = image::writePng(o.output, out); !ok) {
    std::cerr << cmd << ": " << ok.error().message << '\n';
    return 1;
  }
  std::printf("  wrote %s (%dx%d)\n", o.output.c_str(), out.width, out.height);
  return 0;
}

}  // namespace

Runner addRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render one frame of a dataset to a PNG");
  cmd->add_option("data", o->data, "Dataset (warpvis-raw .json, PLOT3D grid, .p3d, .vts/.pvd, .cgns)")->required();
  cmd->add_option("-o,--output", o->output, "Output PNG");
  cmd->add_option("--q", o->q, "PLOT3D solution (Q) file for a bare PLOT3D grid");
  cmd->add_option("--function", o->function, "PLOT3D function file for a bare PLOT3D grid");
  cmd->add_option("--field", o->field, "Scalar field (default: the first that is not constant)");
  cmd->add_option("--step", o->step, "Time step index (default 0)");
  cmd->add_option("--zones", o->zones, "Zones to show: all (default) or a list such as 0,2,5-7");
  cmd->add_flag("--keep-seams", o->keepSeams,
                "Do not split zones that close on themselves (O- and C-grids) at their seams (diagnostics)");
  cmd->add_option("--camera", o->camera,
                  "Camera JSON or file: {position, focal_point, view_up, view_angle, projection, parallel_scale}");
  cmd->add_option("--view", o->view, "AZIMUTH,ELEVATION in degrees of a camera fitted to the box (default 30,20)");
  cmd->add_option("--projection", o->projection, "perspective (default) or orthographic, for the fitted camera");
  cmd->add_option("--view-angle", o->viewAngle, "Vertical view angle in degrees (default 30)");
  cmd->add_option("--tf", o->tf,
                  "Transfer function: a preset (viridis, cool-warm, grey, hue, jet, hot, blue-white-red) or JSON "
                  "{color, opacity, mapping} / {preset, range, invert, ...}");
  cmd->add_flag("--invert", o->invert, "The preset's colours end for end (ParaView's Invert)");
  cmd->add_option("--range", o->range, "LO,HI of a preset (default: the field's range)");
  cmd->add_option("--max-opacity", o->maxOpacity,
                  "A preset's largest opacity, exactly (default: 0.8, scaled down so a typical ray stays see-through)");
  cmd->add_flag("--log", o->log, "Logarithmic mapping for a preset");
  cmd->add_option("--size", o->size, "WIDTHxHEIGHT (default 640x480)");
  cmd->add_option("--mode", o->mode, "raycast (default), slice, resampled or reference (CPU, exact)");
  cmd->add_option("--warp-res", o->warpRes, "Warp resolution NXxNYxNZ or N of every zone (instead of a budget)");
  cmd->add_option("--warp-voxels", o->warpVoxels,
                  "Warp voxel budget shared by the zones (default 128^3), the same voxel spacing in each");
  cmd->add_option("--warp-precision", o->warpPrecision, "unorm16 (default) or float32");
  cmd->add_option("--scalar-precision", o->scalarPrecision, "float32 (default), unorm16 or unorm8");
  cmd->add_option("--filter", o->filter, "auto (default), hardware or manual warp filtering");
  cmd->add_option("--slices", o->slices, "Slices for --mode slice (default 800, the paper's)");
  cmd->add_option("--sample-distance", o->sampleDistance, "World units between ray samples (default diagonal/500)");
  cmd->add_option("--unit-distance", o->unitDistance, "Opacity unit distance (default diagonal/60)");
  cmd->add_option("--resampled", o->resampled, "Resampled grid points along the longest side (default 256)");
  cmd->add_option("--background", o->background,
                  "R,G,B in 0..1 (default 0,0,0), or BOTTOM:TOP (R,G,B:R,G,B) for a vertical gradient");
  cmd->add_option("--surface", o->surfaces,
                  "An opaque surface, repeatable: WHERE[@ZONE][:COLOR], WHERE boundary or i=N, j=N, k=N (node "
                  "index, -1 the last), COLOR scalar or R,G,B (e.g. k=0, boundary@2:0.8,0.8,0.8)");
  cmd->add_flag("--outline", o->outline, "Draw the visible zones' edges");
  cmd->add_flag("--scalar-bar", o->scalarBar, "Burn a scalar bar (field, colours, range, ticks) into the image");
  cmd->add_flag("--shading", o->shading,
                "Light the volume with a headlight, normals from the scalar's gradient (raycast, slice, reference)");
  cmd->add_flag("--compare-reference", o->compareReference,
                "Also render the exact CPU reference and print the image error and its prediction");
  cmd->add_option("--diff", o->diff, "With --compare-reference: write the difference image (x8) here");
  cmd->add_option("--threads", o->threads, "CPU threads (default: all)");
  cmd->add_option("--egl-device", o->device, "auto, hardware, software or a device index");
  o->plot3d.addTo(*cmd);
  return [o] { return run(*o); };
}

}  // namespace warpvis::tool
