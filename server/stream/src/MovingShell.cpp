#include <warpvis/grid/Plot3dWrite.h>
#include <warpvis/stream/MovingShell.h>

#include <cmath>
#include <system_error>

namespace warpvis::stream {

MovingShellSource::MovingShellSource(MovingShellParams params) : mParams(params) {}

grid::ShellSectorParams MovingShellSource::shellAt(std::size_t step) const {
  const double t = stepTime(step);
  grid::ShellSectorParams p = mParams.shell;
  const double turn = mParams.angularVelocity * t;
  p.phiMin += turn;
  p.phiMax += turn;
  p.outerRadius = p.innerRadius + (p.outerRadius - p.innerRadius) * (1.0 + mParams.breathing * std::sin(2.0 * t));
  return p;
}

Result<grid::Zone> MovingShellSource::readZone(std::size_t step, std::size_t) const {
  return grid::makeShellSector(shellAt(step));
}

Result<std::vector<float>> MovingShellSource::readValues(std::size_t step, std::size_t zone) const {
  auto z = readZone(step, zone);
  if (!z) return z.error();
  return grid::OrbitingBlobs::demo().sample(*z, stepTime(step));
}

Result<std::filesystem::path> writeMovingShellPlot3d(const std::filesystem::path& folder, const std::string& name,
                                                     const MovingShellParams& params, std::size_t stepsPerGrid) {
  if (stepsPerGrid == 0) return makeError(ErrorCode::InvalidArgument, "writeMovingShellPlot3d: stepsPerGrid is 0");
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return makeError(ErrorCode::Unavailable, folder.string() + ": " + ec.message());
  const MovingShellSource source(params);
  std::vector<grid::plot3d::MetaEntry> entries;
  std::optional<grid::Zone> zone;
  for (std::size_t step = 0; step < params.steps; ++step) {
    const std::size_t generation = step / stepsPerGrid;
    const std::string gridFile = name + "-grid" + std::to_string(generation) + ".xyz";
    if (step % stepsPerGrid == 0) {
      auto z = grid::makeShellSector(source.shellAt(step));
      if (!z) return z.error();
      zone = std::move(*z);
      if (auto ok = grid::plot3d::writeGrid(folder / gridFile, std::span(&*zone, 1)); !ok) return ok.error();
    }
    const std::string functionFile = name + "-" + std::to_string(step) + ".f";
    std::vector<std::vector<std::vector<float>>> values{
        {grid::OrbitingBlobs::demo().sample(*zone, source.stepTime(step))}};
    if (auto ok = grid::plot3d::writeFunction(folder / functionFile, std::span(&*zone, 1), values); !ok)
      return ok.error();
    entries.push_back({source.stepTime(step), gridFile, functionFile});
  }
  const std::filesystem::path descriptor = folder / (name + ".p3d");
  if (auto ok = grid::plot3d::writeMeta(descriptor, entries); !ok) return ok.error();
  return descriptor;
}

}  // namespace warpvis::stream
