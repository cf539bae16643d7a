// `warpvis make-grid`: writes a synthetic dataset (grid + time-varying analytic scalar) in the
// warpvis-raw format, for tests, benchmarks and demos; `moving-shell` writes a moving grid as
// PLOT3D files with a VTK .p3d descriptor (a grid file every --steps-per-grid steps).

#include <warpvis/grid/DemoDataset.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/grid/ZonePiece.h>
#include <warpvis/stream/MovingShell.h>

#include "Commands.h"

#include <cstdio>
#include <iostream>
#include <memory>

namespace warpvis::tool {
namespace {

struct MakeGridOptions {
  std::string kind = "shell";
  std::string dims, blocks;
  int steps = 8;
  double timeStep = 0.25;
  int stepsPerGrid = 1;
  std::string output;
};

bool parseDims(const std::string& text, grid::Dims& out) {
  long long a = 0, b = 0, c = 0;
  char x1 = 0, x2 = 0;
  int consumed = 0;
  if (std::sscanf(text.c_str(), "%lld%c%lld%c%lld%n", &a, &x1, &b, &x2, &c, &consumed) != 5 || x1 != 'x' || x2 != 'x' ||
      static_cast<size_t>(consumed) != text.size()) {
    return false;
  }
  out = {a, b, c};
  return true;
}

int run(const MakeGridOptions& o) {
  grid::Dims dims;
  if (!o.dims.empty() && !parseDims(o.dims, dims)) {
    std::cerr << "warpvis make-grid: --dims '" << o.dims << "' is not NIxNJxNK (e.g. 192x192x64)\n";
    return 2;
  }
  grid::Dims blocks{1, 1, 1};
  if (!o.blocks.empty() &&
      (!parseDims(o.blocks, blocks) || blocks.ni < 1 || blocks.nj < 1 || blocks.nk < 1 || blocks.nodes() > 4096)) {
    std::cerr << "warpvis make-grid: --blocks '" << o.blocks
              << "' is not IxJxK blocks (each ≥ 1, at most 4096 in all)\n";
    return 2;
  }
  if (o.steps < 1 || o.steps > 100000) {
    std::cerr << "warpvis make-grid: --steps must be 1..100000\n";
    return 2;
  }
  if (o.kind == "moving-shell") {
    if (o.stepsPerGrid < 1) {
      std::cerr << "warpvis make-grid: --steps-per-grid must be at least 1\n";
      return 2;
    }
    if (!o.blocks.empty()) {
      std::cerr << "warpvis make-grid: --blocks is for the warpvis-raw kinds; moving-shell is one zone\n";
      return 2;
    }
    stream::MovingShellParams p;
    if (!o.dims.empty()) p.shell.dims = dims;
    p.steps = static_cast<std::size_t>(o.steps);
    p.timeStep = o.timeStep;
    auto written = stream::writeMovingShellPlot3d(o.output, o.kind, p, static_cast<std::size_t>(o.stepsPerGrid));
    if (!written) {
      std::cerr << "warpvis make-grid: " << written.error().message << '\n';
      return 1;
    }
    const int grids = (o.steps + o.stepsPerGrid - 1) / o.stepsPerGrid;
    std::cout << "wrote " << written->string() << " (" << p.shell.dims.toString() << ", " << o.steps << " steps on "
              << grids << " grid(s): a moving grid)\n";
    return 0;
  }
  Result<grid::Zone> zone = makeError(ErrorCode::InvalidArgument, "unknown kind");
  if (o.kind == "shell") {
    grid::ShellSectorParams p;
    if (!o.dims.empty()) p.dims = dims;
    zone = grid::makeShellSector(p);
  } else if (o.kind == "box") {
    grid::ShearedBoxParams p;
    if (!o.dims.empty()) p.dims = dims;
    zone = grid::makeShearedBox(p);
  } else if (o.kind == "cylinder") {
    grid::TaperedCylinderParams p;
    if (!o.dims.empty()) p.dims = dims;
    zone = grid::makeTaperedCylinder(p);
  } else if (o.kind == "wall") {
    grid::WallBoundedParams p;
    if (!o.dims.empty()) p.dims = dims;
    zone = grid::makeWallBounded(p);
  } else {
    std::cerr << "warpvis make-grid: kind '" << o.kind << "' is not shell, box, cylinder, wall or moving-shell\n";
    return 2;
  }
  if (!zone) {
    std::cerr << "warpvis make-grid: " << zone.error().message << '\n';
    return 2;
  }
  // A multi-block dataset: the grid cut into abutting blocks that share their cut planes.
  std::vector<grid::Zone> zones;
  for (const grid::NodeRange& r :
       grid::cutRange(grid::NodeRange::whole(zone->dims()), {int(blocks.ni), int(blocks.nj), int(blocks.nk)})) {
    auto piece = grid::subZone(*zone, r, zone->name() + (blocks.nodes() > 1 ? "-" + std::to_string(zones.size()) : ""));
    if (!piece) {
      std::cerr << "warpvis make-grid: " << piece.error().message << '\n';
      return 2;
    }
    zones.push_back(std::move(*piece));
  }
  // The wake suits the cylinder and the wall (flow past a body); the blobs the others.
  const bool wake = o.kind == "cylinder" || o.kind == "wall";
  const grid::OrbitingBlobs blobs = grid::OrbitingBlobs::demo();
  const grid::TravellingWake wakeField;
  std::vector<double> times;
  std::vector<std::vector<std::vector<float>>> density;
  for (int s = 0; s < o.steps; ++s) {
    times.push_back(s * o.timeStep);
    density.emplace_back();
    for (const grid::Zone& z : zones) {
      density.back().push_back(wake ? wakeField.sample(z, times.back()) : blobs.sample(z, times.back()));
    }
  }
  const std::filesystem::path descriptor = std::filesystem::path(o.output) / (o.kind + ".json");
  if (auto ok = grid::writeRawDataset(descriptor, o.kind, zones, {"density"}, times, {density}); !ok) {
    std::cerr << "warpvis make-grid: " << ok.error().message << '\n';
    return 1;
  }
  std::cout << "wrote " << descriptor.string() << " (" << zone->dims().toString() << ", " << zones.size()
            << " zone(s), " << o.steps << " steps)\n";
  return 0;
}

}  // namespace

Runner addMakeGridCommand(CLI::App& app) {
  auto options = std::make_shared<MakeGridOptions>();
  CLI::App* cmd = app.add_subcommand("make-grid", "Write a synthetic time-varying dataset (warpvis-raw format)");
  cmd->add_option("kind", options->kind,
                  "shell (spherical-shell sector), box (sheared box), cylinder (O-grid around a tapered "
                  "cylinder, with its seam), wall (wall-bounded, boundary-layer clustering) or moving-shell (the "
                  "shell turning and breathing: a moving grid, as PLOT3D files and a .p3d)")
      ->required();
  cmd->add_option("--dims", options->dims, "Grid nodes NIxNJxNK");
  cmd->add_option("--blocks", options->blocks, "Cut the grid into IxJxK abutting zones (a multi-block dataset)");
  cmd->add_option("--steps", options->steps, "Number of time steps");
  cmd->add_option("--dt", options->timeStep, "Time between steps");
  cmd->add_option("--steps-per-grid", options->stepsPerGrid,
                  "moving-shell: steps that share one grid file (a solver remeshing every K steps)");
  cmd->add_option("-o,--output", options->output, "Output folder")->required();
  return [options] { return run(*options); };
}

}  // namespace warpvis::tool
