#pragma once
// Writes CGNS files whose zones move, as time-accurate solvers write them (SIDS §11): a
// BaseIterativeData with TimeValues, and per zone a ZoneIterativeData whose
// FlowSolutionPointers, GridCoordinatesPointers and RigidGridMotionPointers name each step's
// nodes. warpvis itself reads CGNS only; tests need files with every kind of motion.

#include <warpvis/core/Result.h>
#include <warpvis/grid/Cgns.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace warpvis::test {

struct CgnsZoneAt {
  std::string grid = "Null";    // a name of CgnsZoneSeries::grids, or "Null": the zone's GridCoordinates
  std::string rigid = "Null";   // a name of CgnsZoneSeries::rigidMotions, or "Null": not moved
  std::vector<double> density;  // the vertex field "Density", one value per node
};

struct CgnsZoneSeries {
  grid::Zone zone;                                                     // its GridCoordinates
  std::vector<std::pair<std::string, std::vector<glm::dvec3>>> grids;  // more GridCoordinates_t
  std::vector<std::pair<std::string, grid::cgns::RigidMotion>> rigidMotions;
  std::vector<CgnsZoneAt> steps;  // one per time
};

struct CgnsSeries {
  std::vector<double> times;
  std::vector<CgnsZoneSeries> zones;
  bool anglesInDegrees = false;  // RigidRotationAngle written in degrees (DimensionalUnits says so)
};

// Errors carry libcgns's message and the call that failed.
Result<void> writeCgnsSeries(const std::filesystem::path& path, const CgnsSeries& series);

}  // namespace warpvis::test
