#pragma once
// Writers for PLOT3D files warpvis (and VTK's vtkMultiBlockPLOT3DReader) read: C binary,
// little-endian, float64 (the doubles of a grid exactly), multi-block when more than one zone
// is written. They exist for generated data — moving-grid series for tests and benchmarks —
// so they write one layout, not every variant the readers accept.
//
//   writeGrid      header (block count when multi-block, then ni nj nk per block), then per
//                  block its x, y, z arrays (i fastest)
//   writeFunction  header (block count, then ni nj nk nvars per block), then per block its
//                  variables one after another
//   writeMeta      a VTK .p3d descriptor naming a grid and a function file per step

#include <warpvis/core/Result.h>
#include <warpvis/grid/CurvilinearGrid.h>

#include <filesystem>
#include <optional>
#include <span>
#include <vector>

namespace warpvis::grid::plot3d {

Result<void> writeGrid(const std::filesystem::path& path, std::span<const Zone> zones);

// variables[block][variable][node]: every block the same variable count, one value per node of
// its zone. Errors name the block whose sizes do not match.
Result<void> writeFunction(const std::filesystem::path& path, std::span<const Zone> zones,
                           const std::vector<std::vector<std::vector<float>>>& variables);

struct MetaEntry {
  double time = 0.0;
  std::filesystem::path grid;                     // relative to the descriptor's folder
  std::optional<std::filesystem::path> function;  // relative to the descriptor's folder
};

// Times must increase (readMeta's rule); the files named are not checked here.
Result<void> writeMeta(const std::filesystem::path& path, const std::vector<MetaEntry>& steps);

}  // namespace warpvis::grid::plot3d
