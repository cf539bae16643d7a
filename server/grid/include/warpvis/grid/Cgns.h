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
// Moving grids (SIDS §11.2–11.3). With BaseIterativeData, a zone's ZoneIterativeData may say
// where its nodes are at each step: GridCoordinatesPointers name one of its GridCoordinates_t
// (ArbitraryGridMotion: a deforming grid stored per step) and RigidGridMotionPointers one of
// its RigidGridMotion_t (the original GridCoordinates moved as a rigid body); "Null" is no
// motion. A zone with both takes the named coordinates, which already are the step's positions
// (a note says the rigid motion is not applied on top). ArbitraryGridMotion_t nodes carry grid
// velocities only and are not needed for positions.
//
// libcgns is not thread-safe: readCgns serialises its calls, so it may be called from any thread.

#include <warpvis/grid/CurvilinearGrid.h>

#include <filesystem>
#include <optional>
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

// A RigidGridMotion_t: the zone's original nodes x go to
//   originEnd + Rz(angles.z) · Ry(angles.y) · Rx(angles.x) · (x − originStart),
// OriginLocation's two columns (the origin at the start and at the end of the motion) and
// RigidRotationAngle in radians (converted from DimensionalUnits AngleUnits = Degree), the
// rotations about the translated frame's x, then y, then z axes. SIDS leaves the order of
// rotations about several axes open; a note says so when a motion turns about more than one.
struct RigidMotion {
  glm::dvec3 originStart{0.0}, originEnd{0.0};
  glm::dvec3 angles{0.0};
  bool operator==(const RigidMotion&) const = default;
};
glm::dvec3 applyRigidMotion(const RigidMotion& motion, const glm::dvec3& x);

// Where one zone's nodes are at one step: one of the zone's coordinate sets, optionally
// moved as a rigid body.
struct ZonePlacement {
  std::size_t grid = 0;  // 0: the zone's GridCoordinates (Zone::coords); g: CgnsFile::movedGrids[zone][g - 1]
  std::optional<RigidMotion> rigid;
  bool operator==(const ZonePlacement&) const = default;
  bool moved() const { return grid != 0 || rigid.has_value(); }
};

struct Step {
  // From BaseIterativeData TimeValues; without them 0, or the step's index when a zone holds
  // several FlowSolution_t.
  double time = 0.0;
  std::vector<ZoneSolution> zones;  // one per zone of CgnsFile::zones, in the same order
  // One per zone when some zone moves during the run (empty: every zone stays at its
  // GridCoordinates for every step).
  std::vector<ZonePlacement> placements;
};

struct CgnsFile {
  std::string baseName;
  std::vector<Zone> zones;  // structured zones only, named as in the file, at GridCoordinates
  // [zone][g - 1]: the other GridCoordinates_t nodes the steps name, same dims as the zone
  // (one empty list per zone when none).
  std::vector<std::vector<std::vector<glm::dvec3>>> movedGrids;
  std::vector<Step> steps;         // empty for a grid-only file
  std::vector<std::string> notes;  // choices made while reading (averaging, skipped zones, …)
};

// The nodes of `zones[zone]` placed as `placement` says (the zone's own coordinates when it
// is not moved).
std::vector<glm::dvec3> placedCoordinates(const CgnsFile& file, std::size_t zone, const ZonePlacement& placement);

// Errors name the file, the zone and the node that is wrong.
Result<CgnsFile> readCgns(const std::filesystem::path& path, const Options& options = {});

}  // namespace warpvis::grid::cgns
