#pragma once
// The zones of a grid file, whatever its format (chosen by extension; PLOT3D otherwise).

#include <warpvis/dataset/Dataset.h>
#include <warpvis/grid/Plot3d.h>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace warpvis::tool {

// PLOT3D layout options for what a file cannot tell (or the user knows better); empty = detect.
struct Plot3dFlags {
  std::string endian, precision, encoding, blocks, iblank;
  void addTo(CLI::App& cmd);
  Result<grid::plot3d::FormatHints> hints() const;  // errors name the bad flag value
};

// What a grid file is, by its name: decided in the dataset library only, so `info`, `warp` and
// openDataset never disagree.
using dataset::classifyGridFile;
using dataset::GridFormat;

Result<std::vector<grid::Zone>> loadGrid(const std::string& file, const grid::plot3d::FormatHints& hints = {});

}  // namespace warpvis::tool
