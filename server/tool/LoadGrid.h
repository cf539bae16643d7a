#pragma once
// The zones of a grid file, whatever its format (chosen by extension; PLOT3D otherwise).

#include <warpvis/grid/CurvilinearGrid.h>

#include <string>
#include <vector>

namespace warpvis::tool {

Result<std::vector<grid::Zone>> loadGrid(const std::string& file);

}  // namespace warpvis::tool
