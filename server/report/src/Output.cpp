// The report's outputs: CSV, Markdown, the SVG plot of image error against frame time with
// each volume's Pareto front, and the README section.

#include <warpvis/report/Report.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/utsname.h>
#include <thread>

namespace warpvis::report {

namespace {

// Numbers for the tables: "–" for NaN; fixed decimals, significant digits or scientific.
std::string fixed(double v, int decimals) {
  if (std::isnan(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
std::string general(double v, int digits) {
  if (std::isnan(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}
std::string sci(double v, int digits) {
  if (std::isnan(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", digits, v);
  return buf;
}

// CSV numbers: empty for NaN, full precision otherwise.
std::string num(double v) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The paper's Figure 4 (Chen, Fujishiro and Nakajima's hardware: GeForce 6800 GT, 800 slices,
// 640×480): model, grid, warp resolution, mean and std error in % of the diagonal, frames/s.
struct PaperRow {
  const char* model;
  const char* grid;
  const char* warp;
  double mean, stddev, fps;
};
constexpr PaperRow kPaper[] = {
    {"KDPhrd", "192x192x64", "128x128x256", .002389, .0006710, 31.7},
    {"KDPhrd", "192x192x64", "256x128x256", .002341, .0006433, 25.5},
    {"KDPhrd", "192x192x64", "256x256x256", .002247, .0006955, 21.0},
    {"BluntFin", "40x32x32", "64x64x64", .02095, .01853, 75.2},
    {"BluntFin", "40x32x32", "128x128x128", .008506, .01062, 74.1},
    {"BluntFin", "40x32x32", "256x128x128", .006773, .01103, 62.5},
    {"Cylinder", "64x64x32", "128x128x64", .01938, .2106, 35.3},
    {"Cylinder", "64x64x32", "128x128x128", .01893, .02106, 35.2},
    {"Cylinder", "64x64x32", "256x256x128", .01502, .005253, 25.1},
};

const Row* findRow(const std::vector<Row>& rows, const std::string& model, const std::string& warpRes,
                   const std::string& mode, const std::string& method, const std::string& precision) {
  for (const Row& r : rows) {
    if (r.paperModel == model && r.warpRes == warpRes && r.mode == mode && r.method == method &&
        r.precision == precision) {
      return &r;
    }
  }
  return nullptr;
}

std::string mib(double v) {
  return fixed(v, v < 10.0 ? 2 : 1);
}

std::string bytesText(double v) {
  if (std::isnan(v)) return "–";
  if (v >= 1024.0 * 1024.0) return fixed(v / (1024.0 * 1024.0), 2) + " MiB";
  if (v >= 1024.0) return fixed(v / 1024.0, 1) + " KiB";
  return fixed(v, 0) + " B";
}

std::string configText(const Row& r) {
  if (r.mode == "resampled") return "resampled " + r.lattice;
  return r.mode + " " + r.warpRes + " " + r.method + " " + r.precision;
}

void settingsText(std::ostringstream& o, const Report& rep) {
  const Settings& s = rep.settings;
  o << "- Frame time: " << s.frameWidth << "×" << s.frameHeight << ", median of " << s.frames << " rotating frames ("
    << s.orbitDegrees << "° of azimuth each) after " << s.warmupFrames
    << " warm-up frame(s); each frame uploads a new time step first (the paper's time-varying frame rate), so "
       "the time is upload + draw + readback. Slice mode: "
    << s.slices << (s.slices == 800 ? " slices (the paper's)" : " slices (the paper: 800)")
    << ". Sample distance: diagonal / 500 (raycast, resampled).\n";
  o << "- Image error: RMSE (8-bit units, RGB) and PSNR against the exact CPU reference renderer over "
    << s.views.size() << " views (azimuth, elevation:";
  for (const glm::dvec2& v : s.views) o << " (" << v.x << "°, " << v.y << "°)";
  o << ") at " << s.imageWidth << "×" << s.imageHeight
    << " (small because the reference is slow), step 0, camera fitted to the box (bounding sphere 95 % of the view), "
       "viridis transfer function with an opacity ramp 0 → 0.8 over the field's range, black background.\n";
  o << "- Geometric error (§4): " << s.errorSamples
    << " Monte Carlo points of the box inside the grid (exact location) plus every interior voxel centre; "
       "|p − X(W(p))| in % of the box diagonal.\n";
  o << "- Device error: " << s.probePoints
    << " seeded probe points inside the grid (exact location); W(p) fetched by the device (`shaders/warp_probe.frag`, "
       "the renderer's own `latticeCoord`/`fetchLattice`) into an RGBA32F target, hardware trilinear or the "
       "MANUAL_FILTER fp32 path, compared with the CPU emulation of the fetch (`warp::sampleWarp`) at the same "
       "points.\n";
  o << "- Build memory: the builder's voxel arrays ((s,t,r) float3, class byte, cell int32 = 17 B/voxel); texture: "
       "what stays on the GPU (warp RGBA16 8 B/voxel, RGBA32F 16 B/voxel; resampled: the RG32F lattice). Bytes per "
       "step: the renderer's upload counters over the timed frames (float32 scalars for warp modes; the resampled "
       "lattice for resampled mode, which also resamples on the CPU per step).\n";
  o << "- Resampled rows use the finest trilinear warp for the lattice's grid coordinates; their build time is the "
       "lattice's.\n";
}

}  // namespace

std::string Row::label() const {
  if (mode == "resampled") return "resampled " + std::to_string(resampled);
  return mode + " " + warpRes + " " + (method == "trilinear" ? "tri" : "tet") + "/" +
         (precision == "rgba16" ? "16" : "32f");
}

std::vector<std::size_t> paretoFront(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) idx.push_back(i);
  std::sort(idx.begin(), idx.end(),
            [&](std::size_t a, std::size_t b) { return x[a] < x[b] || (x[a] == x[b] && y[a] < y[b]); });
  std::vector<std::size_t> front;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i : idx) {
    if (y[i] < best) {
      front.push_back(i);
      best = y[i];
    }
  }
  return front;
}

void markPareto(std::vector<Row>& rows) {
  std::map<std::string, std::vector<std::size_t>> byVolume;
  for (std::size_t i = 0; i < rows.size(); ++i) byVolume[rows[i].volume].push_back(i);
  for (auto& [name, members] : byVolume) {
    std::vector<double> x, y;
    for (std::size_t i : members) {
      x.push_back(rows[i].frameSeconds);
      y.push_back(rows[i].rmse);
      rows[i].pareto = false;
    }
    for (std::size_t k : paretoFront(x, y)) rows[members[k]].pareto = true;
  }
}

std::string csv(const Report& rep) {
  std::ostringstream o;
  o << "volume,paper_model,grid,pieces,mode,warp_res,method,precision,resampled,lattice,build_s,build_mib,texture_mib,"
       "bytes_per_step,err_mean_pct,err_std_pct,err_p99_pct,err_max_pct,err_samples,probe_cpu_mean_pct,"
       "probe_cpu_max_pct,probe_hw_mean_pct,probe_hw_p99_pct,probe_hw_max_pct,probe_manual_mean_pct,"
       "probe_manual_max_pct,probe_hw_max_dq,probe_manual_max_dq,probe_points,rmse,psnr_db,frame_s,draw_s,fps,"
       "pareto\n";
  for (const Row& r : rep.rows) {
    o << csvField(r.volume) << ',' << csvField(r.paperModel) << ',' << r.grid << ',' << r.pieces << ',' << r.mode << ','
      << r.warpRes << ',' << r.method << ',' << r.precision << ',' << (r.resampled ? std::to_string(r.resampled) : "")
      << ',' << r.lattice << ',' << num(r.buildSeconds) << ',' << num(r.buildMiB) << ',' << num(r.textureMiB) << ','
      << num(r.bytesPerStep) << ',' << num(r.cpu.mean) << ',' << num(r.cpu.stddev) << ',' << num(r.cpu.p99) << ','
      << num(r.cpu.max) << ',' << (r.cpu.samples ? std::to_string(r.cpu.samples) : "") << ',' << num(r.probeCpu.mean)
      << ',' << num(r.probeCpu.max) << ',' << num(r.probeHw.mean) << ',' << num(r.probeHw.p99) << ','
      << num(r.probeHw.max) << ',' << num(r.probeManual.mean) << ',' << num(r.probeManual.max) << ','
      << num(r.probeHwDelta) << ',' << num(r.probeManualDelta) << ','
      << (r.probeCpu.samples ? std::to_string(r.probeCpu.samples) : "") << ',' << num(r.rmse) << ','
      << num(std::isfinite(r.psnr) ? r.psnr : kNaN) << ',' << num(r.frameSeconds) << ',' << num(r.drawSeconds) << ','
      << num(r.frameSeconds > 0 ? 1.0 / r.frameSeconds : kNaN) << ',' << (r.pareto ? 1 : 0) << '\n';
  }
  return o.str();
}

std::string markdown(const Report& rep) {
  std::ostringstream o;
  o << "# warpvis report\n\n";
  o << "- Command: `" << rep.environment.command << "` (wall time " << fixed(rep.environment.wallSeconds, 0) << " s)\n";
  o << "- Machine: " << rep.environment.machine << "\n";
  o << "- Renderer (EGL): " << rep.environment.renderer << "\n";
  settingsText(o, rep);
  for (const std::string& n : rep.environment.notes) o << "- Note: " << n << "\n";
  o << "\nPlot: image error against frame time per volume, Pareto front marked: [report.svg](report.svg). "
       "All numbers: [report.csv](report.csv).\n";

  o << "\n## Pareto front per volume (frame time vs image error)\n\n";
  o << "| volume | configuration | frame s | frames/s | RMSE | PSNR dB | geometric mean / max % | bytes/step |\n";
  o << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Row& r : rep.rows) {
    if (!r.pareto) continue;
    o << "| " << r.volume << " | " << configText(r) << " | " << fixed(r.frameSeconds, 3) << " | "
      << fixed(1.0 / r.frameSeconds, 2) << " | " << fixed(r.rmse, 3) << " | " << fixed(r.psnr, 1) << " | "
      << fixed(r.cpu.mean, 5) << " / " << fixed(r.cpu.max, 4) << " | " << bytesText(r.bytesPerStep) << " |\n";
  }

  o << "\n## Against the paper's Figure 4\n\n";
  o << "Paper: GeForce 6800 GT, view-aligned slicing with 800 slices, 640×480. Ours: " << rep.environment.renderer
    << "; error of the trilinear-method RGBA16 warp (the paper's 16-bit storage; §4 measure), frames/s of slicing "
       "with "
    << rep.settings.slices
    << " slices and of ray casting, both time-varying at 640×480. The synthetic shell stands in for KDPhrd (same grid "
       "size, not the same data or box), the synthetic tapered cylinder for NASA's.\n\n";
  o << "| model | grid | warp | paper mean / std % | ours mean / std % | ours tetra mean % | paper frames/s | ours "
       "slice frames/s | ours raycast frames/s |\n";
  o << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const PaperRow& p : kPaper) {
    const Row* tri = findRow(rep.rows, p.model, p.warp, "raycast", "trilinear", "rgba16");
    const Row* tet = findRow(rep.rows, p.model, p.warp, "raycast", "tetra", "rgba16");
    const Row* sl = findRow(rep.rows, p.model, p.warp, "slice", "trilinear", "rgba16");
    if (!tri && !tet && !sl) continue;
    o << "| " << p.model << " | " << (tri ? tri->volume : std::string(p.grid)) << " | " << p.warp << " | "
      << general(p.mean, 6) << " / " << general(p.stddev, 6) << " | "
      << (tri ? fixed(tri->cpu.mean, 6) + " / " + fixed(tri->cpu.stddev, 6) : "–") << " | "
      << (tet ? fixed(tet->cpu.mean, 6) : "–") << " | " << fixed(p.fps, 1) << " | "
      << (sl ? fixed(1.0 / sl->frameSeconds, 2) : "–") << " | " << (tri ? fixed(1.0 / tri->frameSeconds, 2) : "–")
      << " |\n";
  }

  o << "\n## Device interpolation error (probe points)\n\n";
  o << "Mean / max error in % of the diagonal at the probe points: CPU §4 (all points) for reference, the CPU's "
       "emulation of the fetch, the device's hardware-filtered fetch and the device's manual (fp32) fetch; and "
       "the largest difference |q_device − q_cpu| of the fetched grid coordinates, in grid-node units.\n\n";
  o << "| volume | warp | method | precision | §4 mean / max | CPU fetch mean / max | device hw mean / p99 / max | "
       "device manual mean / max | max Δq hw | max Δq manual |\n";
  o << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Row& r : rep.rows) {
    if (r.mode != "raycast") continue;
    o << "| " << r.volume << " | " << r.warpRes << " | " << r.method << " | " << r.precision << " | "
      << fixed(r.cpu.mean, 5) << " / " << fixed(r.cpu.max, 4) << " | " << fixed(r.probeCpu.mean, 5) << " / "
      << fixed(r.probeCpu.max, 4) << " | " << fixed(r.probeHw.mean, 5) << " / " << fixed(r.probeHw.p99, 4) << " / "
      << fixed(r.probeHw.max, 4) << " | " << fixed(r.probeManual.mean, 5) << " / " << fixed(r.probeManual.max, 4)
      << " | " << sci(r.probeHwDelta, 2) << " | " << sci(r.probeManualDelta, 2) << " |\n";
  }

  for (const std::string& v : rep.volumes) {
    o << "\n## " << v << "\n\n";
    o << "| mode | warp / lattice | method | precision | build s | build MiB | texture MiB | bytes/step | mean % | "
         "std % | p99 % | max % | RMSE | PSNR dB | frame s | draw s | Pareto |\n";
    o << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (const Row& r : rep.rows) {
      if (r.volume != v) continue;
      o << "| " << r.mode << " | " << (r.mode == "resampled" ? r.lattice : r.warpRes) << " | " << r.method << " | "
        << r.precision << " | " << fixed(r.buildSeconds, 2) << " | " << mib(r.buildMiB) << " | " << mib(r.textureMiB)
        << " | " << bytesText(r.bytesPerStep) << " | " << fixed(r.cpu.mean, 5) << " | " << fixed(r.cpu.stddev, 5)
        << " | " << fixed(r.cpu.p99, 4) << " | " << fixed(r.cpu.max, 4) << " | " << fixed(r.rmse, 3) << " | "
        << fixed(r.psnr, 1) << " | " << fixed(r.frameSeconds, 3) << " | " << fixed(r.drawSeconds, 3) << " | "
        << (r.pareto ? "**yes**" : "") << " |\n";
    }
  }
  return o.str();
}

std::string svg(const Report& rep) {
  constexpr double kW = 760, kPanelH = 400, kLeft = 70, kRight = 250, kTop = 40, kBottom = 50;
  const double plotW = kW - kLeft - kRight, plotH = kPanelH - kTop - kBottom;
  std::ostringstream o;
  const double height = kPanelH * double(std::max<std::size_t>(rep.volumes.size(), 1));
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << height << "\" viewBox=\"0 0 "
    << kW << ' ' << height << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  auto colour = [](const Row& r) {
    if (r.mode == "slice") return "#e07b00";
    if (r.mode == "resampled") return "#2a9d3a";
    return "#1f5fbf";
  };
  for (std::size_t vi = 0; vi < rep.volumes.size(); ++vi) {
    const std::string& v = rep.volumes[vi];
    std::vector<const Row*> rows;
    for (const Row& r : rep.rows)
      if (r.volume == v && std::isfinite(r.frameSeconds) && std::isfinite(r.rmse)) rows.push_back(&r);
    const double y0 = kPanelH * double(vi);
    o << "<g id=\"panel-" << vi << "\">\n";
    o << "<text x=\"" << kLeft << "\" y=\"" << y0 + 22 << "\" font-size=\"14\" font-weight=\"bold\">" << xmlEscape(v)
      << ": image error against frame time</text>\n";
    if (rows.empty()) {
      o << "<text x=\"" << kLeft << "\" y=\"" << y0 + kTop + 20 << "\">no measurements</text>\n</g>\n";
      continue;
    }
    // Log-scale frame time (decades around the data), linear RMSE from 0.
    double xmin = 1e300, xmax = 0, ymax = 0;
    for (const Row* r : rows) {
      xmin = std::min(xmin, r->frameSeconds);
      xmax = std::max(xmax, r->frameSeconds);
      ymax = std::max(ymax, r->rmse);
    }
    double lx0 = std::floor(std::log10(xmin) * 2.0) / 2.0, lx1 = std::ceil(std::log10(xmax) * 2.0) / 2.0;
    if (lx1 - lx0 < 0.5) lx1 = lx0 + 0.5;
    ymax = ymax > 0 ? ymax * 1.1 : 1.0;
    auto px = [&](double t) { return kLeft + (std::log10(t) - lx0) / (lx1 - lx0) * plotW; };
    auto py = [&](double e) { return y0 + kTop + plotH - e / ymax * plotH; };
    o << "<rect x=\"" << kLeft << "\" y=\"" << y0 + kTop << "\" width=\"" << plotW << "\" height=\"" << plotH
      << "\" fill=\"none\" stroke=\"#444\"/>\n";
    // x ticks at 1, 2, 5 × 10^k.
    for (int k = static_cast<int>(std::floor(lx0)) - 1; k <= static_cast<int>(std::ceil(lx1)); ++k) {
      for (double m : {1.0, 2.0, 5.0}) {
        const double t = m * std::pow(10.0, k);
        const double l = std::log10(t);
        if (l < lx0 - 1e-9 || l > lx1 + 1e-9) continue;
        const double x = px(t);
        o << "<line x1=\"" << x << "\" y1=\"" << y0 + kTop << "\" x2=\"" << x << "\" y2=\"" << y0 + kTop + plotH
          << "\" stroke=\"#ddd\"/>\n";
        o << "<text x=\"" << x << "\" y=\"" << y0 + kTop + plotH + 15 << "\" text-anchor=\"middle\">" << general(t, 6)
          << "</text>\n";
      }
    }
    for (int i = 0; i <= 5; ++i) {
      const double e = ymax * i / 5.0, y = py(e);
      o << "<line x1=\"" << kLeft << "\" y1=\"" << y << "\" x2=\"" << kLeft + plotW << "\" y2=\"" << y
        << "\" stroke=\"#ddd\"/>\n";
      o << "<text x=\"" << kLeft - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << general(e, 3) << "</text>\n";
    }
    o << "<text x=\"" << kLeft + plotW / 2 << "\" y=\"" << y0 + kPanelH - 12
      << "\" text-anchor=\"middle\">frame time, s (log scale; " << rep.settings.frameWidth << "×"
      << rep.settings.frameHeight << ", time-varying)</text>\n";
    o << "<text transform=\"translate(" << 18 << ',' << y0 + kTop + plotH / 2
      << ") rotate(-90)\" text-anchor=\"middle\">image RMSE vs reference (8-bit units)</text>\n";
    // Pareto front as a staircase-free polyline through its points, in ascending frame time.
    std::vector<const Row*> front;
    for (const Row* r : rows)
      if (r->pareto) front.push_back(r);
    std::sort(front.begin(), front.end(), [](const Row* a, const Row* b) { return a->frameSeconds < b->frameSeconds; });
    if (!front.empty()) {
      o << "<polyline class=\"pareto-front\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\" points=\"";
      for (const Row* r : front) o << px(r->frameSeconds) << ',' << py(r->rmse) << ' ';
      o << "\"/>\n";
    }
    for (const Row* r : rows) {
      const double x = px(r->frameSeconds), y = py(r->rmse);
      const std::string title = "<title>" + xmlEscape(r->label()) + ": " + fixed(r->frameSeconds, 3) + " s, RMSE " +
                                fixed(r->rmse, 3) + "</title>";
      const bool hollow = r->precision == "rgba32f";
      const std::string fill = hollow ? "white" : colour(*r);
      if (r->method == "tetra") {
        o << "<polygon points=\"" << x << ',' << y - 5 << ' ' << x - 4.5 << ',' << y + 4 << ' ' << x + 4.5 << ','
          << y + 4 << "\" fill=\"" << fill << "\" stroke=\"" << colour(*r) << "\">" << title << "</polygon>\n";
      } else if (r->mode == "resampled") {
        o << "<rect x=\"" << x - 4 << "\" y=\"" << y - 4 << "\" width=\"8\" height=\"8\" fill=\"" << fill
          << "\" stroke=\"" << colour(*r) << "\">" << title << "</rect>\n";
      } else {
        o << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"4\" fill=\"" << fill << "\" stroke=\"" << colour(*r)
          << "\">" << title << "</circle>\n";
      }
      if (r->pareto) {
        o << "<circle class=\"pareto-point\" cx=\"" << x << "\" cy=\"" << y
          << "\" r=\"7\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.5\"/>\n";
      }
    }
    // Legend and the front's labels.
    double ly = y0 + kTop + 4;
    const double lx = kLeft + plotW + 16;
    auto legend = [&](const std::string& shape, const std::string& text) {
      o << shape << "<text x=\"" << lx + 14 << "\" y=\"" << ly + 4 << "\">" << xmlEscape(text) << "</text>\n";
      ly += 16;
    };
    legend("<circle cx=\"" + fixed(lx + 4, 1) + "\" cy=\"" + fixed(ly, 1) + "\" r=\"4\" fill=\"#1f5fbf\"/>",
           "raycast (trilinear warp)");
    legend("<circle cx=\"" + fixed(lx + 4, 1) + "\" cy=\"" + fixed(ly, 1) + "\" r=\"4\" fill=\"#e07b00\"/>", "slice");
    legend("<polygon points=\"" + fixed(lx + 4, 1) + "," + fixed(ly - 5, 1) + " " + fixed(lx - 0.5, 1) + "," +
               fixed(ly + 4, 1) + " " + fixed(lx + 8.5, 1) + "," + fixed(ly + 4, 1) + "\" fill=\"#1f5fbf\"/>",
           "tetra warp");
    legend(
        "<rect x=\"" + fixed(lx, 1) + "\" y=\"" + fixed(ly - 4, 1) + "\" width=\"8\" height=\"8\" fill=\"#2a9d3a\"/>",
        "resampled");
    legend("<circle cx=\"" + fixed(lx + 4, 1) + "\" cy=\"" + fixed(ly, 1) +
               "\" r=\"4\" fill=\"white\" stroke=\"#1f5fbf\"/>",
           "hollow: RGBA32F warp");
    legend("<line x1=\"" + fixed(lx - 2, 1) + "\" y1=\"" + fixed(ly, 1) + "\" x2=\"" + fixed(lx + 10, 1) + "\" y2=\"" +
               fixed(ly, 1) + "\" stroke=\"#d62728\" stroke-width=\"2\"/>",
           "Pareto front");
    ly += 8;
    o << "<text x=\"" << lx << "\" y=\"" << ly << "\" font-weight=\"bold\">front:</text>\n";
    ly += 14;
    for (const Row* r : front) {
      o << "<text x=\"" << lx << "\" y=\"" << ly << "\" font-size=\"10\">" << xmlEscape(r->label()) << "</text>\n";
      ly += 13;
    }
    o << "</g>\n";
  }
  o << "</svg>\n";
  return o.str();
}

std::string readmeSection(const Report& rep) {
  std::ostringstream o;
  o << "## Results\n\n";
  o << "`warpvis report` measures every warp resolution, method (trilinear, tetra), precision (RGBA16, RGBA32F) and "
       "render mode (raycast, slice, resampled) on the KDPhrd-sized shell, the tapered cylinder and the Blunt Fin: "
       "warp build time and memory, bytes uploaded per step, the §4 geometric error (CPU and as the device "
       "interpolates it), the image error against the exact CPU reference and the frame time. A dataset file "
       "(`warpvis report DATA [--zones ...]`) is measured as the renderers show it: several zones, or a zone that "
       "closes on itself, as one multi-zone volume of seam pieces with each warp budget shared by them, against the "
       "multi-zone exact reference, the §4 error pooled over the pieces. The latest full run "
       "is in [docs/results/report.md](docs/results/report.md) ("
    << rep.environment.renderer << "; " << rep.environment.machine << "; `" << rep.environment.command << "`, "
    << fixed(rep.environment.wallSeconds, 0) << " s).\n\n";
  o << "Against the paper's Figure 4 (paper: GeForce 6800 GT, 800 slices; ours: llvmpipe as above, RGBA16 "
       "trilinear-method warp, time-varying 640×480 frames):\n\n";
  o << "| model | warp | paper mean / std % | ours mean / std % | paper frames/s | ours slice / raycast frames/s |\n";
  o << "| --- | --- | --- | --- | --- | --- |\n";
  for (const PaperRow& p : kPaper) {
    const Row* tri = findRow(rep.rows, p.model, p.warp, "raycast", "trilinear", "rgba16");
    const Row* sl = findRow(rep.rows, p.model, p.warp, "slice", "trilinear", "rgba16");
    if (!tri) continue;
    o << "| " << p.model << (p.model == std::string("KDPhrd") ? " (synthetic shell)" : "")
      << (p.model == std::string("Cylinder") ? " (synthetic)" : "") << " | " << p.warp << " | " << general(p.mean, 6)
      << " / " << general(p.stddev, 6) << " | " << fixed(tri->cpu.mean, 6) << " / " << fixed(tri->cpu.stddev, 6)
      << " | " << fixed(p.fps, 1) << " | " << (sl ? fixed(1.0 / sl->frameSeconds, 2) : "–") << " / "
      << fixed(1.0 / tri->frameSeconds, 2) << " |\n";
  }
  o << "\nThe Pareto front of image error against frame time per dataset:\n\n";
  o << "| dataset | configuration | frame s | RMSE | PSNR dB |\n| --- | --- | --- | --- | --- |\n";
  for (const Row& r : rep.rows) {
    if (!r.pareto) continue;
    o << "| " << r.volume << " | " << configText(r) << " | " << fixed(r.frameSeconds, 3) << " | " << fixed(r.rmse, 3)
      << " | " << fixed(r.psnr, 1) << " |\n";
  }
  o << "\n![Image error against frame time, Pareto front in red](docs/results/report.svg)\n";
  return o.str();
}

std::string describeMachine() {
  std::string model;
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(line.find_first_not_of(" \t", colon + 1));
      break;
    }
  }
  if (model.empty()) model = "unknown CPU";
  std::string os;
  utsname u{};
  if (uname(&u) == 0) os = std::string(u.sysname) + " " + u.release + " " + u.machine;
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads, " + os;
}

}  // namespace warpvis::report
