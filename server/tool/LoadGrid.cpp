#include "LoadGrid.h"

#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Plot3dMeta.h>
#include <warpvis/grid/RawDataset.h>

#include <filesystem>

namespace warpvis::tool {

Result<std::vector<grid::Zone>> loadGrid(const std::string& file) {
  const std::string ext = std::filesystem::path(file).extension().string();
  if (ext == ".json") {
    auto ds = grid::RawDataset::open(file);
    if (!ds) return ds.error();
    std::vector<grid::Zone> zones;
    for (size_t z = 0; z < ds->desc().zones.size(); ++z) {
      auto zone = ds->readZone(z);
      if (!zone) return zone.error();
      zones.push_back(std::move(*zone));
    }
    return zones;
  }
  grid::plot3d::Options options;
  std::string gridFile = file;
  if (ext == ".p3d") {
    auto meta = grid::plot3d::readMeta(file);
    if (!meta) return meta.error();
    options = meta->options;
    gridFile = meta->steps.front().grid.string();
  }
  auto g = grid::plot3d::readGrid(gridFile, options);
  if (!g) return g.error();
  return std::move(g->zones);
}

}  // namespace warpvis::tool
