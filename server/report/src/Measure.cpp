// measureVolume: the report's measurements of one volume (Report.h).

#include <warpvis/core/Parallel.h>
#include <warpvis/grid/CellQuality.h>
#include <warpvis/image/Compare.h>
#include <warpvis/pipeline/ZoneRender.h>
#include <warpvis/render/DefaultScene.h>
#include <warpvis/render/PointLocator.h>
#include <warpvis/render/ReferenceRenderer.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/render/WarpProbe.h>
#include <warpvis/report/Report.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

namespace warpvis::report {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

constexpr double kMiB = 1024.0 * 1024.0;

// Statistics of absolute errors in % of `diagonal` (p99: the value below which 99 % lie).
ErrorSummary summarise(std::vector<double> errors, double diagonal) {
  ErrorSummary s;
  s.samples = static_cast<std::int64_t>(errors.size());
  if (errors.empty()) return s;
  const double toPercent = 100.0 / diagonal;
  double sum = 0.0;
  for (double& e : errors) {
    e *= toPercent;
    sum += e;
  }
  const double n = double(errors.size());
  s.mean = sum / n;
  double sq = 0.0;
  for (double e : errors) sq += (e - s.mean) * (e - s.mean);
  s.stddev = std::sqrt(sq / n);
  std::sort(errors.begin(), errors.end());
  s.max = errors.back();
  s.p99 = errors[std::min(errors.size() - 1, static_cast<std::size_t>(std::floor(0.99 * (n - 1))))];
  return s;
}

ErrorSummary fromStats(const warp::ErrorStats& e) {
  return {e.samples, e.mean, e.stddev, e.p99, e.max};
}

// The report's scene: the default one (render/DefaultScene.h) of `box` from the given view.
render::Scene makeScene(const grid::Aabb& box, const render::ValueSummary& summary, glm::dvec2 view, int width,
                        int height) {
  render::DefaultView dv;
  dv.azimuth = view.x;
  dv.elevation = view.y;
  const render::Scene s = render::defaultScene(box, width, height, summary, dv);
  return render::resolveScene(s, box);
}

// The camera turned by `degrees` about its view-up axis through the focal point.
void orbit(render::Camera& c, double degrees) {
  const double a = glm::radians(degrees);
  const glm::dvec3 up = glm::normalize(c.viewUp), r = c.position - c.focalPoint;
  const glm::dvec3 along = up * glm::dot(up, r), across = r - along;
  const glm::dvec3 side = glm::cross(up, across);
  c.position = c.focalPoint + along + across * std::cos(a) + side * std::sin(a);
}

const char* precisionName(warp::Storage s) {
  return s == warp::Storage::Unorm16 ? "rgba16" : "rgba32f";
}

// Node values per rendered zone (one, or the pieces of several).
using PieceValues = std::vector<std::vector<float>>;

struct Context {
  const Settings& settings;
  const Log& log;
  grid::Aabb box;                         // of every rendered zone
  PieceValues values;                     // step 0
  std::array<PieceValues, 2> stepFields;  // steps 1 and 2, alternated by the timed frames
  std::vector<image::Image> references;
  std::vector<glm::dvec3> probePoints;
  render::ValueSummary summary;  // of step 0, by node volume: the scenes' transfer function
};

Result<void> setStep(render::VolumeRenderer& r, const PieceValues& values, std::uint64_t step) {
  for (std::size_t z = 0; z < values.size(); ++z) {
    if (auto ok = r.setScalars(z, values[z], step); !ok) return ok;
  }
  return {};
}

// Image error over all views and the time-varying frame time of one renderer configuration.
void renderMeasurements(Context& c, render::VolumeRenderer& r, render::Scene base, Row& row) {
  const Settings& st = c.settings;
  // Image error: step 0 at each view, against the reference.
  if (auto ok = setStep(r, c.values, 0); !ok) {
    c.log("  " + row.label() + ": " + ok.error().message);
    return;
  }
  double sq = 0.0;
  int compared = 0;
  for (std::size_t v = 0; v < st.views.size(); ++v) {
    render::Scene s = base;
    const render::Scene framed = makeScene(c.box, c.summary, st.views[v], st.imageWidth, st.imageHeight);
    s.camera = framed.camera;
    s.width = st.imageWidth;
    s.height = st.imageHeight;
    auto f = r.render(s);
    if (!f) {
      c.log("  " + row.label() + ": " + f.error().message);
      return;
    }
    auto cmp = image::compareImages(f->image, c.references[v]);
    if (!cmp) {
      c.log("  " + row.label() + ": " + cmp.error().message);
      return;
    }
    sq += cmp->rmse * cmp->rmse;
    ++compared;
  }
  row.rmse = std::sqrt(sq / std::max(compared, 1));
  row.psnr = row.rmse > 0.0 ? 20.0 * std::log10(255.0 / row.rmse) : std::numeric_limits<double>::infinity();

  // Frame time: rotating, a new step uploaded before each frame.
  render::Scene s = base;
  const render::Scene framed = makeScene(c.box, c.summary, st.views.front(), st.frameWidth, st.frameHeight);
  s.camera = framed.camera;
  s.width = st.frameWidth;
  s.height = st.frameHeight;
  if (auto f = r.render(s); !f) {  // compile and allocate the frame size's targets untimed
    c.log("  " + row.label() + ": " + f.error().message);
    return;
  }
  std::vector<double> frames, draws;
  r.resetCounters();
  std::uint64_t step = 1;
  for (int i = 0; i < st.warmupFrames + st.frames; ++i) {
    if (i == st.warmupFrames) r.resetCounters();
    orbit(s.camera, st.orbitDegrees);
    const auto t0 = Clock::now();
    if (auto ok = setStep(r, c.stepFields[step % 2], step); !ok) {
      c.log("  " + row.label() + ": " + ok.error().message);
      return;
    }
    auto f = r.render(s);
    const double seconds = since(t0);
    if (!f) {
      c.log("  " + row.label() + ": " + f.error().message);
      return;
    }
    ++step;
    if (i < st.warmupFrames) continue;
    frames.push_back(seconds);
    draws.push_back(f->stats.drawSeconds);
  }
  row.frameSeconds = median(frames);
  row.drawSeconds = median(draws);
  const render::UploadCounters& u = r.counters();
  row.bytesPerStep = double(u.scalarBytes + u.resampledBytes) / double(std::max(st.frames, 1));
}

// The rows of one warp configuration (`base`, its error measured in `errorSeconds`): raycast,
// and slice when `sliced`, each a renderer of `volumes` (one zone or several) measured by
// renderMeasurements and logged.
Result<void> measureModes(Context& c, const Row& base, std::vector<render::ZoneVolume> volumes, warp::Storage storage,
                          bool sliced, double errorSeconds, std::vector<Row>& rows) {
  const Settings& st = c.settings;
  std::vector<render::RenderMode> modes{render::RenderMode::Raycast};
  if (sliced) modes.push_back(render::RenderMode::Slice);
  for (render::RenderMode mode : modes) {
    Row row = base;
    row.mode = render::toString(mode);
    const auto tr = Clock::now();
    auto r = render::VolumeRenderer::create({4096, false, st.threads});
    if (!r) return r.error();
    if (auto ok = (*r)->setVolumes(volumes); !ok) return ok.error();
    render::Scene s = makeScene(c.box, c.summary, st.views.front(), st.frameWidth, st.frameHeight);
    s.mode = mode;
    s.slices = st.slices;
    s.warpPrecision = storage;
    renderMeasurements(c, **r, s, row);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "  %-8s %-12s %-9s %-7s build %.2f s, error %.5f%% (%.1f s), rmse %.3f, frame %.3f s (%.1f s)",
                  row.mode.c_str(), row.warpRes.c_str(), row.method.c_str(), row.precision.c_str(), row.buildSeconds,
                  row.cpu.mean, errorSeconds, row.rmse, row.frameSeconds, since(tr));
    c.log(buf);
    rows.push_back(std::move(row));
  }
  return {};
}

// The probe points: seeded uniform points of the box that the exact locator puts inside the grid.
std::vector<glm::dvec3> probePoints(const render::PointLocator& locator, const grid::Aabb& box, std::int64_t count,
                                    int threads) {
  constexpr std::int64_t kChunk = 4096;
  const std::int64_t chunks = (4 * count + kChunk - 1) / kChunk;  // enough for a grid filling 1/4 of its box
  std::vector<std::vector<glm::dvec3>> perChunk(static_cast<std::size_t>(chunks));
  parallelFor(chunks, threads, [&](std::int64_t chunk) {
    std::mt19937_64 rng(0x5EEDull * 1000003ull + static_cast<std::uint64_t>(chunk));
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    auto& out = perChunk[static_cast<std::size_t>(chunk)];
    render::PointLocator::Hint hint;
    for (std::int64_t s = 0; s < kChunk; ++s) {
      const glm::dvec3 p = box.lo + glm::dvec3(u01(rng), u01(rng), u01(rng)) * box.size();
      if (locator.locate(p, hint).inside) out.push_back(p);
    }
  });
  std::vector<glm::dvec3> points;
  for (const auto& c : perChunk) {
    for (const glm::dvec3& p : c) {
      if (static_cast<std::int64_t>(points.size()) == count) return points;
      points.push_back(p);
    }
  }
  return points;
}

// The probe's three error measurements of one packed warp.
void probeErrors(Context& c, const grid::Zone& zone, render::WarpProbe& probe, const warp::Warp& w,
                 const warp::WarpTexture& tex, Row& row) {
  const double diagonal = w.box.diagonal();
  const auto& pts = c.probePoints;
  std::vector<glm::dvec3> cpuQ(pts.size());
  std::vector<double> e(pts.size());
  parallelFor(static_cast<std::int64_t>(pts.size()), c.settings.threads, [&](std::int64_t i) {
    const auto k = static_cast<std::size_t>(i);
    cpuQ[k] = warp::sampleWarp(w, tex, pts[k]);
    e[k] = glm::length(zone.map(cpuQ[k]) - pts[k]);
  });
  row.probeCpu = summarise(e, diagonal);
  if (auto ok = probe.setWarp(w, tex.storage); !ok) {
    c.log("  probe: " + ok.error().message);
    return;
  }
  for (render::Filter filter : {render::Filter::Hardware, render::Filter::Manual}) {
    auto q = probe.probe(pts, filter);
    if (!q) {
      c.log("  probe: " + q.error().message);
      return;
    }
    double delta = 0.0;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const glm::dvec3 g((*q)[k]);
      e[k] = glm::length(zone.map(g) - pts[k]);
      delta = std::max(delta, glm::length(g - cpuQ[k]));
    }
    (filter == render::Filter::Manual ? row.probeManual : row.probeHw) = summarise(e, diagonal);
    (filter == render::Filter::Manual ? row.probeManualDelta : row.probeHwDelta) = delta;
  }
}

// One zone: every configuration of Report.h.
Result<std::vector<Row>> measureZone(const Volume& volume, const Settings& st, const Log& log) {
  const std::shared_ptr<const grid::Zone>& zonePtr = volume.zones.front();
  const grid::Zone& zone = *zonePtr;
  Context c{st, log, zone.bounds(), volume.field(0), {volume.field(1), volume.field(2)}, {}, {}, {}};
  c.summary = render::summariseValues(c.values, std::vector<std::vector<float>>{grid::nodeVolumes(zone)});
  const std::string gridText = zone.dims().toString();

  auto t0 = Clock::now();
  auto locator = render::PointLocator::build(zone, st.threads);
  if (!locator) return locator.error();
  c.probePoints = probePoints(*locator, zone.bounds(), st.probePoints, st.threads);
  log("  " + std::to_string(c.probePoints.size()) + " probe points inside the grid");
  for (const glm::dvec2& view : st.views) {
    const render::Scene s = makeScene(c.box, c.summary, view, st.imageWidth, st.imageHeight);
    auto ref = render::renderReference(s, *locator, c.values[0], {st.threads, nullptr});
    if (!ref) return ref.error();
    c.references.push_back(std::move(ref->image));
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "  reference images: %zu views at %dx%d in %.1f s (locator and probe points included)",
                st.views.size(), st.imageWidth, st.imageHeight, since(t0));
  log(buf);

  auto probe = render::WarpProbe::create();
  if (!probe) return probe.error();
  std::vector<Row> rows;
  std::shared_ptr<const warp::Warp> finest;  // the finest trilinear warp: the resampled lattices' source
  for (std::size_t ri = 0; ri < volume.warpResolutions.size(); ++ri) {
    const warp::Resolution& res = volume.warpResolutions[ri];
    for (std::size_t mi = 0; mi < st.methods.size(); ++mi) {
      const warp::Method method = st.methods[mi];
      warp::BuildParams bp;
      bp.resolution = res;
      bp.method = method;
      bp.threads = st.threads;
      auto built = warp::buildWarp(zone, bp);
      if (!built) return built.error();
      auto w = std::make_shared<const warp::Warp>(std::move(*built));
      const double buildMiB =
          double(w->str.size() * sizeof(glm::vec3) + w->cls.size() + w->cell.size() * sizeof(std::int32_t)) / kMiB;
      if (method == warp::Method::Trilinear && (!finest || finest->res.voxels() <= res.voxels())) {
        finest = w;
      }
      for (std::size_t si = 0; si < st.storages.size(); ++si) {
        const warp::Storage storage = st.storages[si];
        Row base;
        base.volume = volume.name;
        base.paperModel = volume.paperModel;
        base.grid = gridText;
        base.warpRes = res.toString();
        base.method = warp::toString(method);
        base.precision = precisionName(storage);
        base.buildSeconds = w->stats.seconds;
        base.buildMiB = buildMiB;
        const auto te = Clock::now();
        const warp::WarpTexture tex = warp::pack(*w, storage);
        base.textureMiB = double(tex.bytes()) / kMiB;
        const warp::WarpError err = warp::measureError(zone, *w, tex, {st.errorSamples, 1, st.threads});
        base.cpu = fromStats(err.all);
        probeErrors(c, zone, **probe, *w, tex, base);
        const double errorSeconds = since(te);

        const bool sliced = st.sliceConfigs == "all" || (st.sliceConfigs == "first" && mi == 0 && si == 0);
        if (auto ok = measureModes(c, base, {{zonePtr, w}}, storage, sliced, errorSeconds, rows); !ok) {
          return ok.error();
        }
      }
    }
  }
  if (finest) {
    for (int side : st.resampled) {
      Row row;
      row.volume = volume.name;
      row.paperModel = volume.paperModel;
      row.grid = gridText;
      row.mode = "resampled";
      row.warpRes = finest->res.toString();
      row.method = "-";
      row.precision = "rg32f";
      row.resampled = side;
      const auto tr = Clock::now();
      auto r = render::VolumeRenderer::create({4096, false, st.threads});
      if (!r) return r.error();
      if (auto ok = (*r)->setVolume(zonePtr, finest); !ok) return ok.error();
      render::Scene s = makeScene(c.box, c.summary, st.views.front(), st.frameWidth, st.frameHeight);
      s.mode = render::RenderMode::Resampled;
      s.resampledResolution = side;
      const auto tb = Clock::now();
      auto lattice = render::ResampledLattice::build(zone, *finest, side, st.threads);
      if (!lattice) return lattice.error();
      row.buildSeconds = since(tb);  // the lattice's grid coordinates (the renderer builds its own)
      row.lattice = lattice->resolution().toString();
      row.buildMiB = double(lattice->resolution().voxels()) * double(sizeof(glm::vec3)) / kMiB;
      row.textureMiB = double(lattice->resolution().voxels()) * 8.0 / kMiB;
      renderMeasurements(c, **r, s, row);
      std::snprintf(buf, sizeof buf, "  %-8s %-12s lattice %s: rmse %.3f, frame %.3f s (%.1f s)", row.mode.c_str(),
                    std::to_string(side).c_str(), row.lattice.c_str(), row.rmse, row.frameSeconds, since(tr));
      log(buf);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

// Several rendered zones (Report.h's Volume): `pieces` is their set without warps.
Result<std::vector<Row>> measureZones(const Volume& volume, const std::vector<grid::Zone>& zones,
                                      const pipeline::ZoneSetOptions& po, const pipeline::ZoneSet& pieces,
                                      const Settings& st, const Log& log) {
  const auto t0 = Clock::now();
  const auto slice = [&](const PieceValues& perZone) {
    PieceValues out;
    for (const pipeline::ZonePiece& p : pieces.pieces) {
      const std::vector<float>& v = perZone[p.datasetZone];
      out.push_back(p.whole ? v : grid::slicePieceScalars(zones[p.datasetZone].dims(), v, p.range));
    }
    return out;
  };
  Context c{st, log, pieces.box, slice(volume.field(0)), {slice(volume.field(1)), slice(volume.field(2))}, {}, {}, {}};
  c.summary = render::summariseValues(c.values, pipeline::pieceWeights(pieces));
  pipeline::ZoneReference::Options ro;
  ro.threads = st.threads;
  auto reference = pipeline::ZoneReference::build(pieces, c.values, ro);
  if (!reference) return reference.error();
  for (const glm::dvec2& view : st.views) {
    auto ref = reference->render(makeScene(c.box, c.summary, view, st.imageWidth, st.imageHeight), st.threads);
    if (!ref) return ref.error();
    c.references.push_back(std::move(ref->image));
  }
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "  %zu zone(s) as %zu pieces; reference images: %zu views at %dx%d in %.1f s; probes and resampled mode "
      "are single-zone (left out)",
      zones.size(), pieces.pieces.size(), st.views.size(), st.imageWidth, st.imageHeight, since(t0));
  log(buf);
  const std::string gridText = zones.size() == 1 ? "1 zone" : std::to_string(zones.size()) + " zones";

  std::vector<Row> rows;
  for (const std::int64_t budget : volume.warpBudgets) {
    for (std::size_t mi = 0; mi < st.methods.size(); ++mi) {
      pipeline::ZoneSetOptions wo = po;
      wo.buildWarps = true;
      wo.warpVoxels = budget;
      wo.method = st.methods[mi];
      auto set = pipeline::prepareZoneSet(zones, wo);
      if (!set) return set.error();
      double buildSeconds = 0.0, buildMiB = 0.0;
      std::int64_t voxels = 0;
      for (const pipeline::ZonePiece& p : set->pieces) {
        const warp::Warp& w = *p.warp;
        buildSeconds += w.stats.seconds;
        buildMiB +=
            double(w.str.size() * sizeof(glm::vec3) + w.cls.size() + w.cell.size() * sizeof(std::int32_t)) / kMiB;
        voxels += w.res.voxels();
      }
      for (std::size_t si = 0; si < st.storages.size(); ++si) {
        const warp::Storage storage = st.storages[si];
        Row base;
        base.volume = volume.name;
        base.paperModel = volume.paperModel;
        base.grid = gridText;
        base.pieces = static_cast<int>(set->pieces.size());
        base.warpRes = std::to_string(voxels) + " voxels";
        base.method = warp::toString(wo.method);
        base.precision = precisionName(storage);
        base.buildSeconds = buildSeconds;
        base.buildMiB = buildMiB;
        const auto te = Clock::now();
        const pipeline::ZoneSetError err = pipeline::measureZoneSetError(*set, storage, st.errorSamples, st.threads);
        base.textureMiB = double(err.textureBytes) / kMiB;
        base.cpu = fromStats(err.all);
        const double errorSeconds = since(te);

        const bool sliced = st.sliceConfigs == "all" || (st.sliceConfigs == "first" && mi == 0 && si == 0);
        if (auto ok = measureModes(c, base, pipeline::volumesOf(*set), storage, sliced, errorSeconds, rows); !ok) {
          return ok.error();
        }
      }
    }
  }
  return rows;
}

}  // namespace

Result<std::vector<Row>> measureVolume(const Volume& volume, const Settings& settings, const Log& log) {
  if (volume.zones.empty()) return makeError(ErrorCode::InvalidArgument, volume.name + ": no zones");
  if (volume.zones.size() == 1 && !volume.splitSeams) return measureZone(volume, settings, log);
  // The rendered zones (seam pieces and flat zones do not depend on the warp budget).
  std::vector<grid::Zone> zones;
  for (const auto& z : volume.zones) zones.push_back(*z);
  pipeline::ZoneSetOptions po;
  po.buildWarps = false;
  po.splitSeams = volume.splitSeams;
  po.threads = settings.threads;
  auto pieces = pipeline::prepareZoneSet(zones, po);
  if (!pieces) return pieces.error();
  for (const std::string& note : pieces->notes) log("  " + note);
  if (pieces->pieces.size() == 1) {  // one zone with a volume (the others flat)
    const std::size_t z = pieces->pieces[0].datasetZone;
    Volume one = volume;
    one.zones = {volume.zones[z]};
    one.field = [field = volume.field, z](int step) { return PieceValues{field(step)[z]}; };
    if (one.warpResolutions.empty()) {
      for (std::int64_t b : volume.warpBudgets) {
        one.warpResolutions.push_back(warp::resolutionForBudget(one.zones[0]->bounds(), b));
      }
    }
    return measureZone(one, settings, log);
  }
  return measureZones(volume, zones, po, *pieces, settings, log);
}

}  // namespace warpvis::report
