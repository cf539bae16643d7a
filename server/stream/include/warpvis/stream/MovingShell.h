#pragma once
// A synthetic Lagrangian series for tests and benchmarks: the shell sector of grid/Synthetic.h
// turning about z by `angularVelocity` radians per time unit while its outer radius breathes by
// ±`breathing` (relative), with OrbitingBlobs::demo() sampled on each step's nodes. Every step
// has its own coordinates and bounding box, so a renderer must rebuild (or fetch) its warp.

#include <warpvis/grid/Synthetic.h>
#include <warpvis/stream/StepSource.h>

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

}  // namespace warpvis::stream
