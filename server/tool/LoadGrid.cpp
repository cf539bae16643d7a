#include "LoadGrid.h"

#include <warpvis/grid/Cgns.h>
#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Plot3dMeta.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Vtk.h>

#include <filesystem>

namespace warpvis::tool {

void Plot3dFlags::addTo(CLI::App& cmd) {
  cmd.add_option("--plot3d-endian", endian, "PLOT3D byte order: big or little (default: detect)");
  cmd.add_option("--plot3d-precision", precision, "PLOT3D reals: 32 or 64 bits (default: detect)");
  cmd.add_option("--plot3d-encoding", encoding, "PLOT3D encoding: c, fortran or ascii (default: detect)");
  cmd.add_option("--plot3d-blocks", blocks, "PLOT3D block header: single or multi (default: detect)");
  cmd.add_option("--plot3d-iblank", iblank, "PLOT3D grid iblank array: yes or no (default: detect)");
}

Result<grid::plot3d::FormatHints> Plot3dFlags::hints() const {
  grid::plot3d::FormatHints h;
  auto bad = [](const char* flag, const std::string& v, const char* allowed) {
    return makeError(ErrorCode::InvalidArgument, std::string(flag) + " '" + v + "' is not " + allowed);
  };
  if (!endian.empty()) {
    if (endian != "big" && endian != "little") return bad("--plot3d-endian", endian, "big or little");
    h.bigEndian = endian == "big";
  }
  if (!precision.empty()) {
    if (precision != "32" && precision != "64") return bad("--plot3d-precision", precision, "32 or 64");
    h.realBytes = precision == "32" ? 4 : 8;
  }
  if (!encoding.empty()) {
    if (encoding == "c") {
      h.encoding = grid::plot3d::Encoding::CBinary;
    } else if (encoding == "fortran") {
      h.encoding = grid::plot3d::Encoding::Fortran;
    } else if (encoding == "ascii") {
      h.encoding = grid::plot3d::Encoding::Ascii;
    } else {
      return bad("--plot3d-encoding", encoding, "c, fortran or ascii");
    }
  }
  if (!blocks.empty()) {
    if (blocks != "single" && blocks != "multi") return bad("--plot3d-blocks", blocks, "single or multi");
    h.multiBlock = blocks == "multi";
  }
  if (!iblank.empty()) {
    if (iblank != "yes" && iblank != "no") return bad("--plot3d-iblank", iblank, "yes or no");
    h.iblank = iblank == "yes";
  }
  return h;
}

Result<std::vector<grid::Zone>> loadGrid(const std::string& file, const grid::plot3d::FormatHints& hints) {
  const std::string ext = std::filesystem::path(file).extension().string();
  const GridFormat format = classifyGridFile(file);
  if (format == GridFormat::Cgns) {
    auto c = grid::cgns::readCgns(file);
    if (!c) return c.error();
    return std::move(c->zones);
  }
  if (format == GridFormat::Vtk) {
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
  if (format == GridFormat::Raw) {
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
  options.hints = hints;
  std::string gridFile = file;
  if (format == GridFormat::Plot3dMeta) {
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
