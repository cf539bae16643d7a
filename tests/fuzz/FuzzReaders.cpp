// The dataset readers on any file a user may point the daemon at. The first byte chooses the
// reader, the rest is the file: a PLOT3D grid (.xyz), a grid and a solution (.q) over it, VTK XML
// structured grid (.vts), its collections (.pvd, .vtm), the PLOT3D descriptor (.p3d), a
// warpvis-raw descriptor (.json, with its zone read), CGNS through libcgns (.cgns). Errors are
// expected; crashes, hangs, leaks and allocations past libFuzzer's limit are findings.
#include <warpvis/grid/Cgns.h>
#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Plot3dMeta.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Vtk.h>

#include "FuzzInput.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace warpvis;
  if (size < 1) return 0;
  const auto& in = fuzz::folder();
  const std::uint8_t which = data[0] % 8;
  ++data, --size;
  switch (which) {
    case 0: (void)grid::plot3d::readGrid(in.write("g.xyz", data, size)); break;
    case 1: {
      // A grid and a Q file over it: a 4-byte little-endian length, the grid's bytes, the Q's.
      if (size < 4) break;
      std::uint32_t gridBytes = 0;
      std::memcpy(&gridBytes, data, 4);
      data += 4, size -= 4;
      gridBytes = static_cast<std::uint32_t>(std::min<std::size_t>(gridBytes, size));
      auto g = grid::plot3d::readGrid(in.write("s.xyz", data, gridBytes));
      if (g) (void)grid::plot3d::readSolution(in.write("s.q", data + gridBytes, size - gridBytes), g->zones);
      break;
    }
    case 2: (void)grid::vtk::readVts(in.write("s.vts", data, size)); break;
    case 3: (void)grid::vtk::readPvd(in.write("c.pvd", data, size)); break;
    case 4: (void)grid::vtk::readVtm(in.write("m.vtm", data, size)); break;
    case 5: (void)grid::plot3d::readMeta(in.write("d.p3d", data, size)); break;
    case 6: {
      auto raw = grid::RawDataset::open(in.write("r.json", data, size), {std::int64_t{64} << 20});
      if (raw) (void)raw->readZone(0);
      break;
    }
    case 7: (void)grid::cgns::readCgns(in.write("f.cgns", data, size)); break;
  }
  return 0;
}
