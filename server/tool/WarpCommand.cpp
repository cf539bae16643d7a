// `warpvis warp FILE --res NXxNYxNZ`: builds the warp texture of every zone of a grid file and
// prints its build time and the §4 error table (the paper's Figure 4 columns, plus p99/max and
// the boundary neighbourhoods separately).

#include <warpvis/warp/Warp.h>
#include <warpvis/warp/WarpError.h>
#include <warpvis/warp/WarpFile.h>
#include <warpvis/warp/WarpVti.h>

#include "Commands.h"
#include "LoadGrid.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <unistd.h>

namespace warpvis::tool {
namespace {

struct WarpOptions {
  std::string file;
  std::string resolution;
  std::int64_t budget = 0;
  std::string method = "trilinear";
  std::string format = "rgba16";
  std::int64_t samples = 1'000'000;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string output;  // warp file (one zone) or folder (several zones)
  std::string vti;     // VTK ImageData export (one zone) or folder
  Plot3dFlags plot3d;
};

void printRow(const char* name, const warp::ErrorStats& s, double diagonal, double voxel) {
  const double toVoxels = diagonal / 100.0 / voxel;
  std::printf("  %-9s %10lld  %11.6f  %11.6f  %11.6f  %11.6f   %9.5f  %9.5f\n", name, static_cast<long long>(s.samples),
              s.mean, s.stddev, s.p99, s.max, s.mean * toVoxels, s.max * toVoxels);
}

int run(const WarpOptions& o) {
  warp::Method method = warp::Method::Trilinear;
  if (o.method == "tetra") {
    method = warp::Method::Tetra;
  } else if (o.method != "trilinear") {
    std::cerr << "warpvis warp: --method '" << o.method << "' is not trilinear or tetra\n";
    return 2;
  }
  warp::Storage storage = warp::Storage::Unorm16;
  if (o.format == "rgba32f") {
    storage = warp::Storage::Float32;
  } else if (o.format != "rgba16") {
    std::cerr << "warpvis warp: --format '" << o.format << "' is not rgba16 or rgba32f\n";
    return 2;
  }
  if (o.resolution.empty() == (o.budget == 0)) {
    std::cerr << "warpvis warp: give exactly one of --res NXxNYxNZ and --voxels N\n";
    return 2;
  }
  if (o.samples < 0 || o.samples > 1'000'000'000) {
    std::cerr << "warpvis warp: --samples must be 0..1e9\n";
    return 2;
  }
  auto hints = o.plot3d.hints();
  if (!hints) {
    std::cerr << "warpvis warp: " << hints.error().message << '\n';
    return 2;
  }
  auto zones = loadGrid(o.file, *hints);
  if (!zones) {
    std::cerr << "warpvis warp: " << zones.error().message << '\n';
    return 1;
  }
  int status = 0;
  for (const grid::Zone& zone : *zones) {
    warp::Resolution res;
    if (!o.resolution.empty()) {
      auto r = warp::Resolution::parse(o.resolution);
      if (!r) {
        std::cerr << "warpvis warp: " << r.error().message << '\n';
        return 2;
      }
      res = *r;
    } else {
      res = warp::resolutionForBudget(zone.bounds(), o.budget);
    }
    // A progress bar on a terminal only: scripts and logs get the summary lines alone.
    warp::Progress progress;
    if (isatty(STDERR_FILENO)) {
      progress = [](double f) {
        const int filled = static_cast<int>(f * 40.0);
        std::fprintf(stderr, "\r  building [%-40.*s] %3d%%", filled, "########################################",
                     static_cast<int>(f * 100.0));
        if (f >= 1.0) std::fprintf(stderr, "\n");
      };
    }
    auto w = warp::buildWarp(zone, {res, method, o.threads}, std::int64_t{8} << 30, progress);
    if (!w) {
      std::cerr << "warpvis warp: zone '" << zone.name() << "': " << w.error().message << '\n';
      status = 1;
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const warp::WarpTexture texture = warp::pack(*w, storage);
    const warp::WarpError e = warp::measureError(zone, *w, texture, {o.samples, o.seed, o.threads});
    const double errorSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("zone '%s' %s: warp %s, %s, %s (%.1f MiB)\n", zone.name().c_str(), zone.dims().toString().c_str(),
                res.toString().c_str(), warp::toString(method), warp::toString(storage),
                static_cast<double>(texture.bytes()) / (1024.0 * 1024.0));
    std::printf(
        "  build %.3f s; voxels: %lld interior, %lld boundary, %lld exterior; %lld extrapolations clamped, "
        "%lld Newton failures\n",
        w->stats.seconds, static_cast<long long>(w->stats.interior), static_cast<long long>(w->stats.boundary),
        static_cast<long long>(w->stats.exterior), static_cast<long long>(w->stats.extrapolationsClamped),
        static_cast<long long>(w->stats.newtonNotConverged));
    std::printf(
        "  grid: %lld inverted cells (skipped), %lld iblank-hole cells (skipped), %lld degenerate cells, "
        "%lld seam crossings%s\n",
        static_cast<long long>(w->stats.invertedCells), static_cast<long long>(w->stats.blankedCells),
        static_cast<long long>(w->stats.degenerateCells), static_cast<long long>(w->stats.seamCrossings),
        w->stats.seamCrossings > 0 ? " (the zone closes on itself: split it at the seam)" : "");
    std::printf("  error (%.3f s, seed %llu; %% of the diagonal %.6g, and in voxel widths of %.6g):\n", errorSeconds,
                static_cast<unsigned long long>(o.seed), e.diagonal, e.voxelWidth);
    std::printf("  %-9s %10s  %11s  %11s  %11s  %11s   %9s  %9s\n", "points", "samples", "mean %", "std %", "p99 %",
                "max %", "mean vox", "max vox");
    printRow("all", e.all, e.diagonal, e.voxelWidth);
    printRow("interior", e.interior, e.diagonal, e.voxelWidth);
    printRow("boundary", e.boundary, e.diagonal, e.voxelWidth);
    if (!o.output.empty()) {
      const std::filesystem::path out = zones->size() == 1 ? std::filesystem::path(o.output)
                                                           : std::filesystem::path(o.output) / (zone.name() + ".warp");
      if (auto ok = warp::writeWarpFile(out, warp::toStored(zone, *w, texture, e.all, e.localMax)); !ok) {
        std::cerr << "warpvis warp: " << ok.error().message << '\n';
        return 1;
      }
      std::printf("  wrote %s\n", out.string().c_str());
    }
    if (!o.vti.empty()) {
      const std::filesystem::path out =
          zones->size() == 1 ? std::filesystem::path(o.vti) : std::filesystem::path(o.vti) / (zone.name() + ".vti");
      if (auto ok = warp::writeVti(out, *w, texture, &e.localMax); !ok) {
        std::cerr << "warpvis warp: " << ok.error().message << '\n';
        return 1;
      }
      std::printf("  wrote %s\n", out.string().c_str());
    }
  }
  return status;
}

}  // namespace

Runner addWarpCommand(CLI::App& app) {
  auto options = std::make_shared<WarpOptions>();
  CLI::App* cmd = app.add_subcommand("warp", "Build a warp texture and report its build time and error");
  cmd->add_option("file", options->file, "Grid file (PLOT3D grid, warpvis-raw .json, .p3d)")->required();
  cmd->add_option("--res", options->resolution, "Warp resolution NXxNYxNZ (or N for N^3)");
  cmd->add_option("--voxels", options->budget, "Voxel budget; per-axis resolution follows the box's aspect");
  cmd->add_option("--method", options->method, "trilinear (exact inverse, default) or tetra (the paper's)");
  cmd->add_option("--format", options->format, "rgba16 (default) or rgba32f: the storage the error is measured on");
  cmd->add_option("--samples", options->samples, "Monte Carlo points for the error (default 1e6)");
  cmd->add_option("--seed", options->seed, "Seed of the Monte Carlo points");
  cmd->add_option("--threads", options->threads, "Threads (default: all)");
  cmd->add_option("-o,--output", options->output, "Write the warp file here (a folder for multi-zone grids)");
  cmd->add_option("--vti", options->vti, "Export the warp as VTK ImageData (.vti) for ParaView");
  options->plot3d.addTo(*cmd);
  return [options] { return run(*options); };
}

}  // namespace warpvis::tool
