#pragma once
// VTK XML StructuredGrid (.vts) pieces and .pvd collections (time series).
// Encodings: ascii, binary (base64, with or without vtkZLibDataCompressor) and raw appended
// data (with or without compression, or base64 appended); header_type UInt32 or UInt64;
// byte_order LittleEndian or BigEndian; Float32/Float64/Int32/UInt8… arrays.
// One <Piece> per file; <CellData> and <FieldData> are not read (warpvis renders point data).
// Integer arrays become doubles: 64-bit values above 2^53 lose their low bits.

#include <warpvis/grid/CurvilinearGrid.h>
#include <warpvis/grid/FileGuard.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace warpvis::grid::vtk {

struct Options {
  std::int64_t maxBytes = std::int64_t{16} << 30;
  FileGuard guard = {};  // asked before every piece is read
};

struct PointArray {
  std::string name;
  int components = 1;          // 1 for scalars, 3 for vectors, …
  std::vector<double> values;  // nodes × components, node-major, i fastest
};

struct StructuredGrid {
  int extent[6] = {0, 0, 0, 0, 0, 0};  // the piece's extent (WholeExtent when there is one piece)
  Zone zone;                           // named after the file stem
  std::vector<PointArray> pointData;
};

// Errors name the file, the XML element or attribute, and what was expected.
Result<StructuredGrid> readVts(const std::filesystem::path& path, const Options& options = {});

struct PvdEntry {
  double time = 0.0;
  int part = 0;
  std::filesystem::path file;  // resolved against the .pvd's folder
};

// Entries sorted by (time, part). Refuses file names that leave the .pvd's folder.
Result<std::vector<PvdEntry>> readPvd(const std::filesystem::path& path);

// A .vtm (vtkMultiBlockDataSet): the .vts files of its <DataSet> leaves, nested <Block>s
// included, in document order — one zone each. Refuses file names that leave the .vtm's folder
// and leaves of other types (.vtu, .vti: not structured grids), naming them.
Result<std::vector<std::filesystem::path>> readVtm(const std::filesystem::path& path);

}  // namespace warpvis::grid::vtk
