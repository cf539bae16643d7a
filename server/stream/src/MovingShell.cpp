#include <warpvis/stream/MovingShell.h>

#include <cmath>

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

}  // namespace warpvis::stream
