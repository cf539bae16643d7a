#pragma once
// The per-format Dataset implementations behind openDataset, and what they share.

#include <warpvis/dataset/Dataset.h>

#include <span>
#include <string>
#include <vector>

namespace warpvis::dataset::detail {

Result<std::unique_ptr<Dataset>> openRaw(const std::filesystem::path& path, const OpenOptions& options);
Result<std::unique_ptr<Dataset>> openPlot3d(const std::filesystem::path& path, const OpenOptions& options);
Result<std::unique_ptr<Dataset>> openPlot3dMeta(const std::filesystem::path& path, const OpenOptions& options);
Result<std::unique_ptr<Dataset>> openVtk(const std::filesystem::path& path, const OpenOptions& options);
Result<std::unique_ptr<Dataset>> openCgns(const std::filesystem::path& path, const OpenOptions& options);

// The name a dataset takes from its file: the file name without its format's extensions.
std::string datasetName(const std::filesystem::path& path);

// Narrows to float32: NaN and infinities are kept; a finite value that float32 cannot hold is a
// BadData error naming `what` and the node (no silent infinity).
Result<std::vector<float>> toFloats(std::span<const double> values, const std::string& what);

// A dataset whose fields are the node coordinates "x", "y", "z", at `times` (one step at t = 0
// when empty): what a source with no fields of its own offers.
std::unique_ptr<Dataset> makeGeometryDataset(std::string name, GridFormat format, std::vector<grid::Zone> zones,
                                             std::vector<double> times, std::vector<std::string> notes);

}  // namespace warpvis::dataset::detail
