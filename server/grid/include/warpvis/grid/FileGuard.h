#pragma once
// Asked before a reader opens a file a dataset names (a step's function or Q file, a moving
// grid's grid file, a .pvd's piece, a warpvis-raw step file), at open and at every later read:
// the daemon refuses files outside its data root, so a file swapped for a link out of the root
// after the scan is not followed (issue 18). An empty guard lets every file through.

#include <warpvis/core/Result.h>

#include <filesystem>
#include <functional>

namespace warpvis::grid {

using FileGuard = std::function<Result<void>(const std::filesystem::path&)>;

inline Result<void> checkFile(const FileGuard& guard, const std::filesystem::path& path) {
  return guard ? guard(path) : Result<void>{};
}

}  // namespace warpvis::grid
