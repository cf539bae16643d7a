#pragma once
// VTK's JSON ".p3d" descriptor for PLOT3D data (vtkPLOT3DMetaReader): the format settings of
// the files and a list of time steps, each naming a grid, a Q and/or a function file.
//
//   {"auto-detect-format": true, "byte-order": "big", "precision": 32, "multi-grid": false,
//    "format": "binary", "language": "C", "blanking": false, "2D": false, "R": 8.314,
//    "gamma": 1.4, "filenames": [{"time": 3.5, "xyz": "a.xyz", "q": "a.q", "function": "a.f"}]}

#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Plot3dDerived.h>

#include <filesystem>
#include <optional>
#include <vector>

namespace warpvis::grid::plot3d {

struct MetaStep {
  double time = 0.0;
  std::filesystem::path grid;                     // resolved against the descriptor's folder
  std::optional<std::filesystem::path> solution;  // "q"
  std::optional<std::filesystem::path> function;  // "function"
};

struct MetaFile {
  Options options;  // hints from the descriptor (none when "auto-detect-format" is true)
  GasModel gas;
  std::vector<MetaStep> steps;  // sorted by time
};

// Parses and checks the descriptor: known keys with the right types, times strictly increasing,
// every named file present and inside the descriptor's folder, "2D": true refused.
Result<MetaFile> readMeta(const std::filesystem::path& path);

}  // namespace warpvis::grid::plot3d
