#include "LoadGrid.h"

#include <warpvis/grid/Cgns.h>
#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Plot3dMeta.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Vtk.h>

#include <filesystem>

namespace warpvis::tool {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

Result<std::vector<grid::Zone>> loadGrid(const std::string& file) {
  const std::string ext = std::filesystem::path(file).extension().string();
  if (ext == ".cgns" || endsWith(file, ".cgns.gz")) {
    auto c = grid::cgns::readCgns(file);
    if (!c) return c.error();
    return std::move(c->zones);
  }
  if (ext == ".vts" || ext == ".pvd") {
    std::filesystem::path piece = file;
    if (ext == ".pvd") {
      auto entries = grid::vtk::readPvd(file);
      if (!entries) return entries.error();
      piece = entries->front().file;  // the first time step's grid
    }
    auto v = grid::vtk::readVts(piece);
    if (!v) return v.error();
    std::vector<grid::Zone> zones;
    zones.push_back(std::move(v->zone));
    return zones;
  }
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
