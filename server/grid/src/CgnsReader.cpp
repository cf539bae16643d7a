#include <warpvis/grid/Cgns.h>

#include "CgnsAverage.h"
#include "CgnsInflate.h"

#include <algorithm>
#include <cgnslib.h>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>

namespace warpvis::grid::cgns {
namespace {

namespace fs = std::filesystem;
using detail::Rind;

// CGNS node names hold at most 32 characters; libcgns writes them NUL-terminated.
constexpr size_t kNameBytes = 33;

// libcgns keeps every open file, the error text and the cg_goto position in globals.
std::mutex& libraryMutex() {
  static std::mutex m;
  return m;
}

std::string libraryMessage() {
  const char* text = cg_get_error();
  return text != nullptr && *text != '\0' ? std::string(text) : std::string("no message from libcgns");
}

Error bad(const std::string& where, const std::string& what) {
  return makeError(ErrorCode::BadData, where + ": " + what);
}

// A failed libcgns call: what we asked for, and libcgns's own account.
Error libraryError(const std::string& where, const std::string& what) {
  return bad(where, what + " failed (libcgns: " + libraryMessage() + ")");
}

// Closes the libcgns file on every path out of the reader.
class OpenFile {
 public:
  explicit OpenFile(int fn) : mFn(fn) {}
  OpenFile(const OpenFile&) = delete;
  OpenFile& operator=(const OpenFile&) = delete;
  ~OpenFile() { cg_close(mFn); }
  int fn() const { return mFn; }

 private:
  int mFn;
};

bool endsWithGz(const fs::path& path) {
  return path.extension() == ".gz";
}

// Names in CGNS character arrays are fixed-width and padded with blanks, or NUL-terminated
// with whatever the writer's buffer held after the NUL (CFL3D's files do that).
std::string trimmed(std::string s) {
  s.erase(std::min(s.find('\0'), s.size()));
  const auto end = s.find_last_not_of(' ');
  s.erase(end == std::string::npos ? 0 : end + 1);
  return s;
}

struct ArrayInfo {
  std::string name;
  CGNS_ENUMT(DataType_t) type = CGNS_ENUMV(DataTypeNull);
  std::vector<std::int64_t> dims;
};

bool isNumeric(CGNS_ENUMT(DataType_t) t) {
  return t == CGNS_ENUMV(Integer) || t == CGNS_ENUMV(LongInteger) || t == CGNS_ENUMV(RealSingle) ||
         t == CGNS_ENUMV(RealDouble);
}

std::string dimsText(const std::vector<std::int64_t>& dims) {
  std::string s;
  for (size_t a = 0; a < dims.size(); ++a) s += (a ? "x" : "") + std::to_string(dims[a]);
  return s.empty() ? "(none)" : s;
}

const char* locationName(CGNS_ENUMT(GridLocation_t) loc) {
  switch (loc) {
    case CGNS_ENUMV(Vertex): return "Vertex";
    case CGNS_ENUMV(CellCenter): return "CellCenter";
    case CGNS_ENUMV(FaceCenter): return "FaceCenter";
    case CGNS_ENUMV(IFaceCenter): return "IFaceCenter";
    case CGNS_ENUMV(JFaceCenter): return "JFaceCenter";
    case CGNS_ENUMV(KFaceCenter): return "KFaceCenter";
    case CGNS_ENUMV(EdgeCenter): return "EdgeCenter";
    default: return "an unknown location";
  }
}

// One FlowSolution_t of a zone as read, before steps are assigned.
struct SolutionRead {
  std::string name;
  bool usable = false;  // false: a location warpvis does not handle (the note says so)
  ZoneSolution solution;
};

// The names ZoneIterativeData gives per step, by array: FlowSolutionPointers,
// GridCoordinatesPointers, RigidGridMotionPointers.
using StepPointers = std::map<std::string, std::vector<std::string>>;
constexpr const char* kSolutionPointers = "FlowSolutionPointers";
constexpr const char* kGridPointers = "GridCoordinatesPointers";
constexpr const char* kRigidPointers = "RigidGridMotionPointers";

struct ZoneRead {
  int index = 0;  // the zone's number in the file (libcgns counts from 1)
  std::vector<SolutionRead> solutions;
  StepPointers pointers;
  std::vector<std::pair<std::string, int>> grids;  // every GridCoordinates_t: name, libcgns index
  std::string originalGrid;                        // the one Zone::coords holds
  std::vector<std::pair<std::string, RigidMotion>> rigidMotions;
  bool rigidMultiAxis = false;  // some motion turns about more than one axis
};

// Reads the first base of an open file. Every libcgns call that addresses a node of the tree
// goes through here, under the library mutex that readOpened holds.
class Reader {
 public:
  Reader(int fn, std::string file, const Options& options) : mFn(fn), mFile(std::move(file)), mOptions(options) {
    mBudget = options.maxBytes;
  }

  Result<CgnsFile> read();

 private:
  std::string zoneWhere(const std::string& zone) const { return mFile + ": zone '" + zone + "'"; }
  Result<void> charge(std::int64_t bytes, const std::string& where);

  Result<std::optional<Zone>> readZone(int z, ZoneRead& zr);
  Result<void> readGridNames(int z, ZoneRead& zr, const std::string& where);
  Result<std::vector<glm::dvec3>> readCoordinates(int z, int grid, const Dims& dims, const std::string& where);
  Result<void> readRigidMotions(int z, ZoneRead& zr, const std::string& where);
  Result<double> angleScale(int z, const std::string& where);
  Result<Rind> readRind(const std::string& where);
  Result<ArrayInfo> arrayInfo(int a, const std::string& where);
  Result<std::vector<double>> readNumericArray(int a, const ArrayInfo& info, const std::vector<std::int64_t>& expected,
                                               const std::string& where);
  Result<SolutionRead> readSolution(int z, int s, const Dims& dims, const std::string& zoneName);
  Result<StepPointers> readStepPointers(int z, const std::string& where);
  Result<std::optional<std::vector<double>>> readTimeValues(int& nsteps);
  Result<std::vector<Step>> buildSteps(const std::vector<Zone>& zones, std::vector<ZoneRead>& reads);
  Result<void> placeZones(CgnsFile& out, const std::vector<ZoneRead>& reads);

  int mFn;
  int mBase = 1;
  std::string mFile;
  Options mOptions;
  std::int64_t mBudget = 0;  // bytes of decoded arrays still allowed
  int mIterativeSteps = 0;   // BaseIterativeData NumberOfSteps (0: none)
  std::vector<std::string> mNotes;
};

// Decoded arrays are bounded by the same limit as the file: a small file can still declare a
// huge zone (HDF5 stores unwritten datasets in no space at all).
Result<void> Reader::charge(std::int64_t bytes, const std::string& where) {
  if (bytes < 0 || bytes > mBudget) {
    return makeError(ErrorCode::LimitExceeded, where + ": the decoded arrays exceed the size limit of " +
                                                   std::to_string(mOptions.maxBytes) + " bytes");
  }
  mBudget -= bytes;
  return {};
}

Result<CgnsFile> Reader::read() {
  CgnsFile out;
  int nbases = 0;
  if (cg_nbases(mFn, &nbases) != CG_OK) return libraryError(mFile, "counting the CGNSBase_t nodes");
  if (nbases < 1) return bad(mFile, "holds no CGNSBase_t node");
  if (nbases > 1) mNotes.push_back(std::to_string(nbases) + " bases in the file: only the first one is read");
  char name[kNameBytes] = {};
  int cellDim = 0, physDim = 0;
  if (cg_base_read(mFn, mBase, name, &cellDim, &physDim) != CG_OK) return libraryError(mFile, "reading base 1");
  out.baseName = name;

  int nzones = 0;
  if (cg_nzones(mFn, mBase, &nzones) != CG_OK) return libraryError(mFile, "counting the zones");
  std::vector<ZoneRead> reads;
  for (int z = 1; z <= nzones; ++z) {
    ZoneRead zr;
    auto zone = readZone(z, zr);
    if (!zone) return zone.error();
    if (!*zone) continue;
    out.zones.push_back(std::move(**zone));
    reads.push_back(std::move(zr));
  }
  if (out.zones.empty()) return bad(mFile, "base '" + out.baseName + "' holds no structured zone");

  auto steps = buildSteps(out.zones, reads);
  if (!steps) return steps.error();
  out.steps = std::move(*steps);
  if (auto placed = placeZones(out, reads); !placed) return placed.error();
  out.notes = std::move(mNotes);
  return out;
}

// An empty optional: a zone skipped with a note (not structured).
Result<std::optional<Zone>> Reader::readZone(int z, ZoneRead& zr) {
  char name[kNameBytes] = {};
  cgsize_t size[9] = {};
  if (cg_zone_read(mFn, mBase, z, name, size) != CG_OK) {
    return libraryError(mFile, "reading zone " + std::to_string(z));
  }
  const std::string zoneName = name;
  const std::string where = zoneWhere(zoneName);
  CGNS_ENUMT(ZoneType_t) type = CGNS_ENUMV(ZoneTypeNull);
  if (cg_zone_type(mFn, mBase, z, &type) != CG_OK) return libraryError(where, "reading the zone type");
  if (type != CGNS_ENUMV(Structured)) {
    mNotes.push_back("zone '" + zoneName + "' is not Structured: skipped");
    return std::optional<Zone>{};
  }
  int indexDim = 0;
  if (cg_index_dim(mFn, mBase, z, &indexDim) != CG_OK) return libraryError(where, "reading the index dimension");
  if (indexDim != 3) {
    return bad(where, "index dimension " + std::to_string(indexDim) + " (a " + std::to_string(indexDim) +
                          "D zone): only 3D structured zones can be read");
  }
  const Dims dims{size[0], size[1], size[2]};
  if (auto ok = validateDims(dims, sizeof(glm::dvec3), mBudget, where); !ok) return ok.error();
  if (auto ok = charge(dims.nodes() * std::int64_t{sizeof(glm::dvec3)}, where); !ok) return ok.error();

  zr.index = z;
  if (auto ok = readGridNames(z, zr, where); !ok) return ok.error();
  const auto original =
      std::find_if(zr.grids.begin(), zr.grids.end(), [&](const auto& g) { return g.first == zr.originalGrid; });
  auto coords = readCoordinates(z, original->second, dims, where);
  if (!coords) return coords.error();
  auto zone = Zone::create(zoneName, dims, std::move(*coords));
  if (!zone) return makeError(zone.error().code, mFile + ": " + zone.error().message);

  int nsols = 0;
  if (cg_nsols(mFn, mBase, z, &nsols) != CG_OK) return libraryError(where, "counting the FlowSolution_t nodes");
  for (int s = 1; s <= nsols; ++s) {
    auto sol = readSolution(z, s, dims, zoneName);
    if (!sol) return sol.error();
    zr.solutions.push_back(std::move(*sol));
  }
  auto pointers = readStepPointers(z, where);
  if (!pointers) return pointers.error();
  zr.pointers = std::move(*pointers);
  if (zr.pointers.count(kRigidPointers)) {
    if (auto ok = readRigidMotions(z, zr, where); !ok) return ok.error();
  }
  return std::optional<Zone>(std::move(*zone));
}

// The zone's GridCoordinates_t nodes; the original is the one SIDS names "GridCoordinates",
// else the first.
Result<void> Reader::readGridNames(int z, ZoneRead& zr, const std::string& where) {
  int ngrids = 0;
  if (cg_ngrids(mFn, mBase, z, &ngrids) != CG_OK) return libraryError(where, "counting the GridCoordinates_t nodes");
  if (ngrids < 1) return bad(where, "has no GridCoordinates_t node");
  for (int g = 1; g <= ngrids; ++g) {
    char name[kNameBytes] = {};
    if (cg_grid_read(mFn, mBase, z, g, name) != CG_OK) {
      return libraryError(where, "reading GridCoordinates_t " + std::to_string(g));
    }
    zr.grids.emplace_back(name, g);
  }
  const bool named =
      std::any_of(zr.grids.begin(), zr.grids.end(), [](const auto& g) { return g.first == "GridCoordinates"; });
  zr.originalGrid = named ? "GridCoordinates" : zr.grids.front().first;
  return {};
}

Result<Rind> Reader::readRind(const std::string& where) {
  int raw[6] = {};
  const int rc = cg_rind_read(raw);
  if (rc == CG_NODE_NOT_FOUND) return Rind{};
  if (rc != CG_OK) return libraryError(where, "reading Rind");
  Rind rind{};
  for (size_t a = 0; a < rind.size(); ++a) {
    if (raw[a] < 0) return bad(where, "negative rind layer count " + std::to_string(raw[a]));
    rind[a] = raw[a];
  }
  return rind;
}

Result<ArrayInfo> Reader::arrayInfo(int a, const std::string& where) {
  char name[kNameBytes] = {};
  CGNS_ENUMT(DataType_t) type = CGNS_ENUMV(DataTypeNull);
  int ndim = 0;
  cgsize_t dims[12] = {};
  if (cg_array_info(a, name, &type, &ndim, dims) != CG_OK) {
    return libraryError(where, "reading DataArray_t " + std::to_string(a));
  }
  if (ndim < 0 || ndim > 12)
    return bad(where, "DataArray_t '" + std::string(name) + "' has " + std::to_string(ndim) + " dimensions");
  ArrayInfo info{name, type, {}};
  for (int d = 0; d < ndim; ++d) info.dims.push_back(dims[d]);
  return info;
}

// Reads the whole array `a` of the node cg_goto last reached, converted to double by libcgns.
// Reading whole arrays (not ranges) keeps rind handling ours: libcgns's range semantics for
// rind changed across versions (CG_CONFIG_RIND_INDEX).
Result<std::vector<double>> Reader::readNumericArray(int a, const ArrayInfo& info,
                                                     const std::vector<std::int64_t>& expected,
                                                     const std::string& where) {
  const std::string what = where + ": DataArray_t '" + info.name + "'";
  if (!isNumeric(info.type)) return bad(what, "is not numeric");
  if (info.dims != expected) {
    return bad(what, "has dimensions " + dimsText(info.dims) + ", expected " + dimsText(expected));
  }
  std::int64_t count = 1;
  for (std::int64_t d : expected) count *= d;
  if (auto ok = charge(count * std::int64_t{sizeof(double)}, what); !ok) return ok.error();
  std::vector<double> values(static_cast<size_t>(count));
  if (cg_array_read_as(a, CGNS_ENUMV(RealDouble), values.data()) != CG_OK) return libraryError(what, "reading");
  return values;
}

Result<std::vector<glm::dvec3>> Reader::readCoordinates(int z, int grid, const Dims& dims, const std::string& where) {
  char gridName[kNameBytes] = {};
  if (cg_grid_read(mFn, mBase, z, grid, gridName) != CG_OK) {
    return libraryError(where, "reading GridCoordinates_t " + std::to_string(grid));
  }
  const std::string at = where + ": " + gridName;
  if (cg_goto(mFn, mBase, "Zone_t", z, "GridCoordinates_t", grid, "end") != CG_OK) {
    return libraryError(at, "finding it");
  }
  auto rind = readRind(at);
  if (!rind) return rind.error();
  const Dims full = detail::padded(dims, *rind);
  const std::vector<std::int64_t> expected{full.ni, full.nj, full.nk};
  int narrays = 0;
  if (cg_narrays(&narrays) != CG_OK) return libraryError(at, "counting the coordinate arrays");

  static constexpr const char* kNames[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
  std::vector<glm::dvec3> coords(static_cast<size_t>(dims.nodes()));
  bool found[3] = {false, false, false};
  for (int a = 1; a <= narrays; ++a) {
    auto info = arrayInfo(a, at);
    if (!info) return info.error();
    const auto it = std::find(std::begin(kNames), std::end(kNames), info->name);
    if (it == std::end(kNames)) continue;
    const auto axis = static_cast<size_t>(it - std::begin(kNames));
    auto values = readNumericArray(a, *info, expected, at);
    if (!values) return values.error();
    const std::vector<double> core = detail::hasRind(*rind) ? detail::stripRind(dims, *values, *rind) : *values;
    for (size_t n = 0; n < coords.size(); ++n) coords[n][static_cast<glm::length_t>(axis)] = core[n];
    found[axis] = true;
    mBudget += std::int64_t{sizeof(double)} * static_cast<std::int64_t>(values->size());  // freed again
  }
  for (size_t axis = 0; axis < 3; ++axis) {
    if (!found[axis]) {
      return bad(at, std::string("has no ") + kNames[axis] + " (Cartesian X, Y and Z coordinates are required)");
    }
  }
  return coords;
}

Result<SolutionRead> Reader::readSolution(int z, int s, const Dims& dims, const std::string& zoneName) {
  char name[kNameBytes] = {};
  CGNS_ENUMT(GridLocation_t) location = CGNS_ENUMV(GridLocationNull);
  const std::string where = zoneWhere(zoneName);
  if (cg_sol_info(mFn, mBase, z, s, name, &location) != CG_OK) {
    return libraryError(where, "reading FlowSolution_t " + std::to_string(s));
  }
  SolutionRead out;
  out.name = name;
  out.solution.solutionName = name;
  const std::string label = "zone '" + zoneName + "' solution '" + out.name + "'";
  const std::string at = mFile + ": " + label;
  const bool cells = location == CGNS_ENUMV(CellCenter);
  if (!cells && location != CGNS_ENUMV(Vertex)) {
    mNotes.push_back(label + ": GridLocation " + locationName(location) + " is not supported: skipped");
    return out;
  }
  out.usable = true;
  if (cg_goto(mFn, mBase, "Zone_t", z, "FlowSolution_t", s, "end") != CG_OK) return libraryError(at, "finding it");
  auto rind = readRind(at);
  if (!rind) return rind.error();
  const Dims core = cells ? Dims{dims.ni - 1, dims.nj - 1, dims.nk - 1} : dims;
  const Dims full = detail::padded(core, *rind);
  const std::vector<std::int64_t> expected{full.ni, full.nj, full.nk};

  int narrays = 0;
  if (cg_narrays(&narrays) != CG_OK) return libraryError(at, "counting its fields");
  for (int a = 1; a <= narrays; ++a) {
    auto info = arrayInfo(a, at);
    if (!info) return info.error();
    if (!isNumeric(info->type)) {
      mNotes.push_back(label + ": field '" + info->name + "' is not numeric: skipped");
      continue;
    }
    auto values = readNumericArray(a, *info, expected, at);
    if (!values) return values.error();
    Field f;
    f.name = info->name;
    f.location = cells ? Location::CellCenter : Location::Vertex;
    f.averagedToNodes = cells;
    if (cells) {
      f.values = detail::averageCellsToNodes(dims, *values, *rind);
    } else {
      f.values = detail::hasRind(*rind) ? detail::stripRind(dims, *values, *rind) : std::move(*values);
    }
    out.solution.fields.push_back(std::move(f));
  }
  if (cells) {
    mNotes.push_back(label + ": cell-centred fields averaged to nodes (" +
                     (detail::hasRind(*rind) ? "rind " + detail::rindText(*rind) + ": 1 layer used"
                                             : std::string("no rind: boundary nodes average the cells inside")) +
                     ")");
  } else if (detail::hasRind(*rind)) {
    mNotes.push_back(label + ": vertex rind layers " + detail::rindText(*rind) + " dropped");
  }
  return out;
}

Result<StepPointers> Reader::readStepPointers(int z, const std::string& where) {
  char name[kNameBytes] = {};
  const int rc = cg_ziter_read(mFn, mBase, z, name);
  if (rc == CG_NODE_NOT_FOUND) return StepPointers{};
  if (rc != CG_OK) return libraryError(where, "reading ZoneIterativeData");
  const std::string at = where + ": ZoneIterativeData '" + std::string(name) + "'";
  if (cg_goto(mFn, mBase, "Zone_t", z, "ZoneIterativeData_t", 1, "end") != CG_OK) return libraryError(at, "finding it");
  int narrays = 0;
  if (cg_narrays(&narrays) != CG_OK) return libraryError(at, "counting its arrays");
  StepPointers out;
  for (int a = 1; a <= narrays; ++a) {
    auto info = arrayInfo(a, at);
    if (!info) return info.error();
    if (info->name != kSolutionPointers && info->name != kGridPointers && info->name != kRigidPointers) continue;
    if (info->type != CGNS_ENUMV(Character) || info->dims.size() != 2 || info->dims[0] < 1 || info->dims[1] < 0 ||
        info->dims[0] > 1024) {
      return bad(at, info->name + " is not a character array of names (type " + std::to_string(info->type) +
                         ", dimensions " + dimsText(info->dims) + ")");
    }
    const auto width = static_cast<size_t>(info->dims[0]);
    const auto count = static_cast<size_t>(info->dims[1]);
    if (auto ok = charge(static_cast<std::int64_t>(width * count), at); !ok) return ok.error();
    std::string chars(width * count, '\0');
    if (cg_array_read(a, chars.data()) != CG_OK) return libraryError(at, "reading " + info->name);
    std::vector<std::string> names;
    for (size_t n = 0; n < count; ++n) names.push_back(trimmed(chars.substr(n * width, width)));
    out[info->name] = std::move(names);
  }
  return out;
}

// Radians per unit of the angles below the node cg_goto reached last: DimensionalUnits of
// the RigidGridMotion_t, else of the zone, else of the base (SIDS: units apply downwards).
Result<double> Reader::angleScale(int z, const std::string& where) {
  for (int level = 0; level < 3; ++level) {
    if (level == 1 && cg_goto(mFn, mBase, "Zone_t", z, "end") != CG_OK) return libraryError(where, "finding the zone");
    if (level == 2 && cg_goto(mFn, mBase, "end") != CG_OK) return libraryError(where, "finding the base");
    CGNS_ENUMT(MassUnits_t) mass;
    CGNS_ENUMT(LengthUnits_t) length;
    CGNS_ENUMT(TimeUnits_t) time;
    CGNS_ENUMT(TemperatureUnits_t) temperature;
    CGNS_ENUMT(AngleUnits_t) angle;
    const int rc = cg_units_read(&mass, &length, &time, &temperature, &angle);
    if (rc == CG_NODE_NOT_FOUND) continue;
    if (rc != CG_OK) return libraryError(where, "reading DimensionalUnits");
    return angle == CGNS_ENUMV(Degree) ? std::acos(-1.0) / 180.0 : 1.0;
  }
  return 1.0;
}

Result<void> Reader::readRigidMotions(int z, ZoneRead& zr, const std::string& where) {
  int n = 0;
  if (cg_n_rigid_motions(mFn, mBase, z, &n) != CG_OK)
    return libraryError(where, "counting the RigidGridMotion_t nodes");
  for (int r = 1; r <= n; ++r) {
    char name[kNameBytes] = {};
    CGNS_ENUMT(RigidGridMotionType_t) type = CGNS_ENUMV(RigidGridMotionTypeNull);
    if (cg_rigid_motion_read(mFn, mBase, z, r, name, &type) != CG_OK) {
      return libraryError(where, "reading RigidGridMotion_t " + std::to_string(r));
    }
    const std::string at = where + ": RigidGridMotion_t '" + std::string(name) + "'";
    if (cg_goto(mFn, mBase, "Zone_t", z, "RigidGridMotion_t", r, "end") != CG_OK) return libraryError(at, "finding it");
    int narrays = 0;
    if (cg_narrays(&narrays) != CG_OK) return libraryError(at, "counting its arrays");
    std::optional<std::vector<double>> origin, angles;
    bool rate = false;
    for (int a = 1; a <= narrays; ++a) {
      auto info = arrayInfo(a, at);
      if (!info) return info.error();
      rate = rate || info->name == "RigidRotationRate";
      if (info->name != "OriginLocation" && info->name != "RigidRotationAngle") continue;
      const bool isOrigin = info->name == "OriginLocation";
      auto values =
          readNumericArray(a, *info, isOrigin ? std::vector<std::int64_t>{3, 2} : std::vector<std::int64_t>{3}, at);
      if (!values) return values.error();
      for (double v : *values) {
        if (!std::isfinite(v)) return bad(at, info->name + " holds a value that is not finite");
      }
      (isOrigin ? origin : angles) = std::move(*values);
    }
    if (!origin) return bad(at, "has no OriginLocation (SIDS requires it: the origin before and after the motion)");
    RigidMotion m;
    m.originStart = {(*origin)[0], (*origin)[1], (*origin)[2]};
    m.originEnd = {(*origin)[3], (*origin)[4], (*origin)[5]};
    if (angles) {
      if (cg_goto(mFn, mBase, "Zone_t", z, "RigidGridMotion_t", r, "end") != CG_OK)
        return libraryError(at, "finding it");
      auto scale = angleScale(z, at);
      if (!scale) return scale.error();
      m.angles = glm::dvec3{(*angles)[0], (*angles)[1], (*angles)[2]} * *scale;
      const int turning = (m.angles.x != 0.0) + (m.angles.y != 0.0) + (m.angles.z != 0.0);
      zr.rigidMultiAxis = zr.rigidMultiAxis || turning > 1;
    } else if (rate) {
      mNotes.push_back(std::string("RigidGridMotion_t '") + name + "' of zone " + std::to_string(z) +
                       " has a RigidRotationRate but no RigidRotationAngle: only its translation is applied");
    }
    zr.rigidMotions.emplace_back(name, m);
  }
  return {};
}

// BaseIterativeData: the step count, and TimeValues when present.
Result<std::optional<std::vector<double>>> Reader::readTimeValues(int& nsteps) {
  using Times = std::optional<std::vector<double>>;
  nsteps = 0;
  char name[kNameBytes] = {};
  const int rc = cg_biter_read(mFn, mBase, name, &nsteps);
  if (rc == CG_NODE_NOT_FOUND) return Times{};
  if (rc != CG_OK) return libraryError(mFile, "reading BaseIterativeData");
  const std::string at = mFile + ": BaseIterativeData '" + std::string(name) + "'";
  if (nsteps < 0) return bad(at, "NumberOfSteps is " + std::to_string(nsteps));
  if (cg_goto(mFn, mBase, "BaseIterativeData_t", 1, "end") != CG_OK) return libraryError(at, "finding it");
  int narrays = 0;
  if (cg_narrays(&narrays) != CG_OK) return libraryError(at, "counting its arrays");
  for (int a = 1; a <= narrays; ++a) {
    auto info = arrayInfo(a, at);
    if (!info) return info.error();
    if (info->name != "TimeValues") continue;
    auto values = readNumericArray(a, *info, {nsteps}, at);
    if (!values) return values.error();
    return Times(std::move(*values));
  }
  return Times{};
}

Result<std::vector<Step>> Reader::buildSteps(const std::vector<Zone>& zones, std::vector<ZoneRead>& reads) {
  size_t maxSolutions = 0;
  for (const ZoneRead& zr : reads) maxSolutions = std::max(maxSolutions, zr.solutions.size());
  if (maxSolutions == 0) return std::vector<Step>{};  // a grid-only file

  int nsteps = 0;
  auto times = readTimeValues(nsteps);
  if (!times) return times.error();
  mIterativeSteps = nsteps;
  const bool baseIter = nsteps > 0;
  bool allPointers = baseIter;
  for (const ZoneRead& zr : reads) {
    if (!zr.solutions.empty() && !zr.pointers.count(kSolutionPointers)) allPointers = false;
  }

  std::vector<Step> steps;
  if (allPointers) {
    // Iterative data names the solution of each zone at each step.
    steps.resize(static_cast<size_t>(nsteps));
    for (size_t s = 0; s < steps.size(); ++s) {
      steps[s].time = *times ? (**times)[s] : 0.0;
      for (size_t z = 0; z < reads.size(); ++z) {
        const ZoneRead& zr = reads[z];
        ZoneSolution zs;
        if (const auto found = zr.pointers.find(kSolutionPointers); found != zr.pointers.end()) {
          const std::vector<std::string>& pointers = found->second;
          if (pointers.size() != steps.size()) {
            return bad(zoneWhere(zones[z].name()), "FlowSolutionPointers names " + std::to_string(pointers.size()) +
                                                       " solutions for " + std::to_string(steps.size()) + " steps");
          }
          const std::string& wanted = pointers[s];
          const auto it = std::find_if(zr.solutions.begin(), zr.solutions.end(),
                                       [&](const SolutionRead& r) { return r.name == wanted; });
          if (it == zr.solutions.end()) {
            if (wanted != "Null") {
              return bad(zoneWhere(zones[z].name()), "FlowSolutionPointers names '" + wanted + "' for step " +
                                                         std::to_string(s) +
                                                         ", which is no FlowSolution_t of the zone");
            }
          } else if (it->usable) {
            zs = it->solution;
          }
          zs.solutionName = wanted;
        }
        steps[s].zones.push_back(std::move(zs));
      }
    }
    return steps;
  }

  // No usable iterative data: the k-th FlowSolution_t of every zone is step k.
  steps.resize(maxSolutions);
  const bool useTimes = *times && (**times).size() == maxSolutions;
  for (size_t s = 0; s < steps.size(); ++s) {
    steps[s].time = useTimes ? (**times)[s] : (maxSolutions > 1 ? static_cast<double>(s) : 0.0);
    for (ZoneRead& zr : reads) {
      ZoneSolution zs;
      if (s < zr.solutions.size()) {
        zs.solutionName = zr.solutions[s].name;
        if (zr.solutions[s].usable) zs.fields = std::move(zr.solutions[s].solution.fields);
      }
      steps[s].zones.push_back(std::move(zs));
    }
  }
  if (maxSolutions > 1) {
    mNotes.push_back(std::to_string(maxSolutions) + " FlowSolution_t nodes per zone without " +
                     (baseIter ? "ZoneIterativeData FlowSolutionPointers" : "iterative data") +
                     ": one step per solution in file order, time = " + (useTimes ? "TimeValues" : "its index"));
  }
  return steps;
}

// Each step's placement of every zone, from GridCoordinatesPointers and RigidGridMotionPointers;
// placements stay empty when no zone moves.
Result<void> Reader::placeZones(CgnsFile& out, const std::vector<ZoneRead>& reads) {
  out.movedGrids.assign(out.zones.size(), {});
  bool anyPointers = false;
  for (const ZoneRead& zr : reads) {
    anyPointers = anyPointers || zr.pointers.count(kGridPointers) > 0 || zr.pointers.count(kRigidPointers) > 0;
  }
  if (!anyPointers || out.steps.empty()) return {};
  if (static_cast<size_t>(mIterativeSteps) != out.steps.size()) {
    mNotes.push_back("grid motion left out: the zones' motion pointers follow BaseIterativeData's " +
                     std::to_string(mIterativeSteps) + " steps, but the solutions make " +
                     std::to_string(out.steps.size()));
    return {};
  }
  const size_t nsteps = out.steps.size();
  std::vector<std::vector<ZonePlacement>> placements(nsteps, std::vector<ZonePlacement>(out.zones.size()));
  bool moves = false;
  for (size_t z = 0; z < reads.size(); ++z) {
    const ZoneRead& zr = reads[z];
    const Zone& zone = out.zones[z];
    const std::string where = zoneWhere(zone.name());
    const std::vector<std::string>* gridNames = nullptr;
    const std::vector<std::string>* rigidNames = nullptr;
    for (const char* array : {kGridPointers, kRigidPointers}) {
      const auto found = zr.pointers.find(array);
      if (found == zr.pointers.end()) continue;
      if (found->second.size() != nsteps) {
        return bad(where, std::string(array) + " names " + std::to_string(found->second.size()) + " nodes for " +
                              std::to_string(nsteps) + " steps");
      }
      (array == kGridPointers ? gridNames : rigidNames) = &found->second;
    }
    std::map<std::string, size_t> movedIndex;  // a GridCoordinates_t's name → its placement grid
    bool rigidIgnored = false;
    for (size_t s = 0; s < nsteps; ++s) {
      ZonePlacement& p = placements[s][z];
      const std::string gridName = gridNames ? (*gridNames)[s] : std::string();
      if (!gridName.empty() && gridName != "Null" && gridName != zr.originalGrid) {
        auto known = movedIndex.find(gridName);
        if (known == movedIndex.end()) {
          const auto g = std::find_if(zr.grids.begin(), zr.grids.end(),
                                      [&](const auto& named) { return named.first == gridName; });
          if (g == zr.grids.end()) {
            return bad(where, "GridCoordinatesPointers names '" + gridName + "' for step " + std::to_string(s) +
                                  ", which is no GridCoordinates_t of the zone");
          }
          if (auto ok = charge(zone.dims().nodes() * std::int64_t{sizeof(glm::dvec3)}, where); !ok) return ok.error();
          auto coords = readCoordinates(zr.index, g->second, zone.dims(), where);
          if (!coords) return coords.error();
          for (const glm::dvec3& c : *coords) {
            if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) {
              return bad(where + ": " + gridName, "holds a coordinate that is not finite");
            }
          }
          out.movedGrids[z].push_back(std::move(*coords));
          known = movedIndex.emplace(gridName, out.movedGrids[z].size()).first;
        }
        p.grid = known->second;
      }
      const std::string rigidName = rigidNames ? (*rigidNames)[s] : std::string();
      if (!rigidName.empty() && rigidName != "Null") {
        const auto m = std::find_if(zr.rigidMotions.begin(), zr.rigidMotions.end(),
                                    [&](const auto& named) { return named.first == rigidName; });
        if (m == zr.rigidMotions.end()) {
          return bad(where, "RigidGridMotionPointers names '" + rigidName + "' for step " + std::to_string(s) +
                                ", which is no RigidGridMotion_t of the zone");
        }
        const RigidMotion& motion = m->second;
        const bool identity = motion.originStart == motion.originEnd && motion.angles == glm::dvec3(0.0);
        if (p.grid != 0) {
          rigidIgnored = true;
        } else if (!identity) {
          p.rigid = motion;
        }
      }
      moves = moves || p.moved();
    }
    if (rigidIgnored) {
      mNotes.push_back("zone '" + zone.name() +
                       "': steps that name their own GridCoordinates take those positions; their "
                       "RigidGridMotion is not applied on top");
    }
    if (zr.rigidMultiAxis) {
      mNotes.push_back("zone '" + zone.name() +
                       "': a RigidRotationAngle turns about several axes, applied about x, then y, then z "
                       "(SIDS leaves the order open)");
    }
  }
  if (!moves) {
    out.movedGrids.assign(out.zones.size(), {});
    return {};
  }
  for (size_t s = 0; s < nsteps; ++s) out.steps[s].placements = std::move(placements[s]);
  return {};
}

Result<CgnsFile> readOpened(const fs::path& cgnsPath, const std::string& label, const Options& options) {
  std::lock_guard lock(libraryMutex());
  int fn = -1;
  if (cg_open(cgnsPath.c_str(), CG_MODE_READ, &fn) != CG_OK) {
    Error error =
        makeError(ErrorCode::BadData, label + ": not a readable CGNS file (libcgns: " + libraryMessage() + ")");
    // When the tree fails to load after the file itself opened, libcgns 3.4 keeps the file number
    // and its descriptor, but cg_close on that half-built state can free garbage: a bit-flipped
    // HDF5 file crashed there (CgnsBrokenFileTest.BitFlippedRealFilesNeverCrash). Leaking one
    // descriptor per unreadable file is the lesser harm; reading CGNS in a child process would
    // contain both (see docs/readers.md).
    return error;
  }
  OpenFile file(fn);
  Reader reader(file.fn(), label, options);
  return reader.read();
}

}  // namespace

Result<CgnsFile> readCgns(const fs::path& path, const Options& options) {
  const std::string label = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    return makeError(ErrorCode::NotFound, label + ": no such file" + (ec ? " (" + ec.message() + ")" : ""));
  }
  if (!endsWithGz(path)) {
    const auto size = fs::file_size(path, ec);
    if (ec) return makeError(ErrorCode::NotFound, label + ": cannot read (" + ec.message() + ")");
    if (static_cast<std::int64_t>(size) > options.maxBytes) {
      return makeError(
          ErrorCode::LimitExceeded,
          label + ": " + std::to_string(size) + " bytes exceed the size limit of " + std::to_string(options.maxBytes));
    }
    return readOpened(path, label, options);
  }
  // The temporary file outlives the libcgns handle (closed inside readOpened) and is removed
  // on every path out of here.
  auto inflated = detail::inflateToTempFile(path, options.maxBytes);
  if (!inflated) return inflated.error();
  return readOpened(inflated->path(), label, options);
}

}  // namespace warpvis::grid::cgns
