// `warpvis make-grid`: writes a synthetic dataset (grid + time-varying analytic scalar) in the
// warpvis-raw format, for tests, benchmarks and demos.

#include <warpvis/grid/DemoDataset.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/grid/ZonePiece.h>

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
    std::cerr << "warpvis make-grid: kind '" << o.kind << "' is not shell, box, cylinder or wall\n";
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
                  "cylinder, with its seam) or wall (wall-bounded, boundary-layer clustering)")
      ->required();
  cmd->add_option("--dims", options->dims, "Grid nodes NIxNJxNK");
  cmd->add_option("--blocks", options->blocks, "Cut the grid into IxJxK abutting zones (a multi-block dataset)");
  cmd->add_option("--steps", options->steps, "Number of time steps");
  cmd->add_option("--dt", options->timeStep, "Time between steps");
  cmd->add_option("-o,--output", options->output, "Output folder")->required();
  return [options] { return run(*options); };
}

}  // namespace warpvis::tool
