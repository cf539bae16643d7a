#pragma once
// A synthetic Lagrangian series for tests and benchmarks: the shell sector of grid/Synthetic.h
// turning about z by `angularVelocity` radians per time unit while its outer radius breathes by
// ±`breathing` (relative), with OrbitingBlobs::demo() sampled on each step's nodes. Every step
// has its own coordinates and bounding box, so a renderer must rebuild (or fetch) its warp.

#include <warpvis/grid/Synthetic.h>
#include <warpvis/stream/StepSource.h>

#include <filesystem>

namespace warpvis::stream {

struct MovingShellParams {
  grid::ShellSectorParams shell{grid::Dims{48, 48, 16}};
  std::size_t steps = 8;
  double timeStep = 0.25;
  double angularVelocity = 0.2;
  double breathing = 0.05;
};

class MovingShellSource final : public StepSource {
 public:
  explicit MovingShellSource(MovingShellParams params);

  std::string name() const override { return "moving shell"; }
  std::size_t zoneCount() const override { return 1; }
  grid::Dims dims(std::size_t) const override { return mParams.shell.dims; }
  std::size_t stepCount() const override { return mParams.steps; }
  double stepTime(std::size_t step) const override { return double(step) * mParams.timeStep; }
  bool movingGrid() const override { return true; }

  // The shell parameters of a step (its rotation and radius).
  grid::ShellSectorParams shellAt(std::size_t step) const;

 protected:
  Result<std::vector<float>> readValues(std::size_t step, std::size_t zone) const override;
  Result<grid::Zone> readZone(std::size_t step, std::size_t zone) const override;

 private:
  MovingShellParams mParams;
};

// The series as files, a moving grid as solvers write it: a VTK .p3d descriptor `name`.p3d in
// `folder` naming per step a PLOT3D function file (one variable, the blobs on that step's
// grid) and a grid file per generation — every `stepsPerGrid` steps share the grid of the
// first of them (1: a grid per step), as a solver that remeshes every few steps writes.
// Returns the descriptor's path.
Result<std::filesystem::path> writeMovingShellPlot3d(const std::filesystem::path& folder, const std::string& name,
                                                     const MovingShellParams& params, std::size_t stepsPerGrid = 1);

}  // namespace warpvis::stream
