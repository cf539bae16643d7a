#pragma once
// CGNS structured zones through libcgns (ADF and HDF5 files; gzip-compressed files accepted and
// inflated to a private temporary file first). Reads every structured zone of the first base,
// its coordinates (double), iblank-free, and its FlowSolution_t nodes as time steps: as
// BaseIterativeData (TimeValues) and ZoneIterativeData (FlowSolutionPointers) say when the file
// has both, else the k-th FlowSolution_t of every zone is step k (a note says so when k > 1).
// Vertex fields are taken as they are (rind layers dropped); cell-centred fields (with or
// without rind cells) are averaged to the nodes, and that choice is recorded in the field and
// in CgnsFile::notes. Zones that are not Structured and solutions at other locations
// (FaceCenter, …) are skipped with a note; a 2D zone or one without CoordinateX/Y/Z is an error.
//
// libcgns is not thread-safe: readCgns serialises its calls, so it may be called from any thread.

#include <warpvis/grid/CurvilinearGrid.h>

#include <filesystem>
#include <string>
#include <vector>

namespace warpvis::grid::cgns {

struct Options {
  // Refuse (inflated) files over this size, and files whose decoded arrays would exceed it.
  std::int64_t maxBytes = std::int64_t{16} << 30;
};

enum class Location { Vertex, CellCenter };

struct Field {
  std::string name;  // as in the file, e.g. "Density"
  Location location = Location::Vertex;
  bool averagedToNodes = false;  // true for CellCenter fields: values are node averages
  std::vector<double> values;    // one per node of the zone, i fastest
};

struct ZoneSolution {
  std::string solutionName;  // the FlowSolution_t node's name ("" if the zone has none for this step)
  std::vector<Field> fields;
};

struct Step {
  // From BaseIterativeData TimeValues; without them 0, or the step's index when a zone holds
  // several FlowSolution_t.
  double time = 0.0;
  std::vector<ZoneSolution> zones;  // one per zone of CgnsFile::zones, in the same order
};

struct CgnsFile {
  std::string baseName;
  std::vector<Zone> zones;         // structured zones only, named as in the file
  std::vector<Step> steps;         // empty for a grid-only file
  std::vector<std::string> notes;  // choices made while reading (averaging, skipped zones, …)
};

// Errors name the file, the zone and the node that is wrong.
Result<CgnsFile> readCgns(const std::filesystem::path& path, const Options& options = {});

}  // namespace warpvis::grid::cgns
