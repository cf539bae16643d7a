#include <warpvis/core/Log.h>
#include <warpvis/grid/DemoDataset.h>
#include <warpvis/grid/RawDataset.h>

namespace warpvis::grid {

Result<std::filesystem::path> ensureDemoDataset(const std::filesystem::path& folder, const DemoParams& params) {
  const std::filesystem::path descriptor = folder / "demo-shell.json";
  if (std::filesystem::exists(descriptor)) return descriptor;
  if (params.steps < 1) return makeError(ErrorCode::InvalidArgument, "demo dataset: steps must be at least 1");

  ShellSectorParams shell;
  shell.dims = params.dims;
  auto zone = makeShellSector(shell);
  if (!zone) return zone.error();
  const OrbitingBlobs blobs = OrbitingBlobs::demo();
  std::vector<double> times;
  std::vector<std::vector<std::vector<float>>> density;  // [step][zone]
  for (int s = 0; s < params.steps; ++s) {
    const double t = s * params.timeStep;
    times.push_back(t);
    density.push_back({blobs.sample(*zone, t)});
  }
  log::info("writing the demo dataset (" + params.dims.toString() + ", " + std::to_string(params.steps) +
            " steps) to " + folder.string());
  if (auto ok = writeRawDataset(descriptor, "demo-shell", {*zone}, {"density"}, times, {density}); !ok) {
    return ok.error();
  }
  return descriptor;
}

}  // namespace warpvis::grid
