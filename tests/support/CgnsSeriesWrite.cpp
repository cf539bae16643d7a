#include "CgnsSeriesWrite.h"

#include <algorithm>
#include <cgnslib.h>
#include <cmath>
#include <cstring>

namespace warpvis::test {
namespace {

// One libcgns call: its failure names the call and what libcgns says.
Result<void> check(int rc, const char* call) {
  if (rc == CG_OK) return {};
  return makeError(ErrorCode::Internal, std::string(call) + " failed: " + cg_get_error());
}
#define WARPVIS_CG(call)                                           \
  do {                                                             \
    if (auto ok_ = check((call), #call); !ok_) return ok_.error(); \
  } while (false)

// Writes the three coordinate arrays below the node cg_goto reached.
Result<void> writeCoordinates(const grid::Dims& d, const std::vector<glm::dvec3>& coords) {
  cgsize_t dims[3] = {static_cast<cgsize_t>(d.ni), static_cast<cgsize_t>(d.nj), static_cast<cgsize_t>(d.nk)};
  static constexpr const char* kNames[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
  std::vector<double> axis(coords.size());
  for (int a = 0; a < 3; ++a) {
    for (std::size_t n = 0; n < coords.size(); ++n) axis[n] = coords[n][a];
    WARPVIS_CG(cg_array_write(kNames[a], CGNS_ENUMV(RealDouble), 3, dims, axis.data()));
  }
  return {};
}

// Names in a fixed-width character array, blank-padded, as cg_array_write takes them.
std::vector<char> nameArray(const std::vector<std::string>& names) {
  std::vector<char> chars(32 * names.size(), ' ');
  for (std::size_t n = 0; n < names.size(); ++n) {
    std::memcpy(chars.data() + 32 * n, names[n].data(), std::min<std::size_t>(names[n].size(), 32));
  }
  return chars;
}

class File {
 public:
  ~File() {
    if (fn >= 0) cg_close(fn);
  }
  int fn = -1;
};

}  // namespace

Result<void> writeCgnsSeries(const std::filesystem::path& path, const CgnsSeries& series) {
  File file;
  WARPVIS_CG(cg_open(path.c_str(), CG_MODE_WRITE, &file.fn));
  const int fn = file.fn;
  int b = 0;
  WARPVIS_CG(cg_base_write(fn, "Moving", 3, 3, &b));
  WARPVIS_CG(cg_simulation_type_write(fn, b, CGNS_ENUMV(TimeAccurate)));
  const auto nsteps = static_cast<int>(series.times.size());
  WARPVIS_CG(cg_biter_write(fn, b, "TimeIterValues", nsteps));
  WARPVIS_CG(cg_goto(fn, b, "BaseIterativeData_t", 1, "end"));
  cgsize_t stepCount = nsteps;
  WARPVIS_CG(cg_array_write("TimeValues", CGNS_ENUMV(RealDouble), 1, &stepCount, series.times.data()));

  for (const CgnsZoneSeries& zs : series.zones) {
    const grid::Dims& d = zs.zone.dims();
    cgsize_t size[9] = {static_cast<cgsize_t>(d.ni),
                        static_cast<cgsize_t>(d.nj),
                        static_cast<cgsize_t>(d.nk),
                        static_cast<cgsize_t>(d.ni - 1),
                        static_cast<cgsize_t>(d.nj - 1),
                        static_cast<cgsize_t>(d.nk - 1),
                        0,
                        0,
                        0};
    int z = 0;
    WARPVIS_CG(cg_zone_write(fn, b, zs.zone.name().c_str(), size, CGNS_ENUMV(Structured), &z));
    int g = 0;
    WARPVIS_CG(cg_grid_write(fn, b, z, "GridCoordinates", &g));
    WARPVIS_CG(cg_goto(fn, b, "Zone_t", z, "GridCoordinates_t", g, "end"));
    if (auto ok = writeCoordinates(d, zs.zone.coords()); !ok) return ok.error();
    for (const auto& [name, coords] : zs.grids) {
      WARPVIS_CG(cg_grid_write(fn, b, z, name.c_str(), &g));
      WARPVIS_CG(cg_goto(fn, b, "Zone_t", z, "GridCoordinates_t", g, "end"));
      if (auto ok = writeCoordinates(d, coords); !ok) return ok.error();
    }
    for (const auto& [name, motion] : zs.rigidMotions) {
      int r = 0;
      WARPVIS_CG(cg_rigid_motion_write(fn, b, z, name.c_str(), CGNS_ENUMV(ConstantRate), &r));
      WARPVIS_CG(cg_goto(fn, b, "Zone_t", z, "RigidGridMotion_t", r, "end"));
      const double origin[6] = {motion.originStart.x, motion.originStart.y, motion.originStart.z,
                                motion.originEnd.x,   motion.originEnd.y,   motion.originEnd.z};
      cgsize_t originDims[2] = {3, 2};
      WARPVIS_CG(cg_array_write("OriginLocation", CGNS_ENUMV(RealDouble), 2, originDims, origin));
      const double scale = series.anglesInDegrees ? 180.0 / std::acos(-1.0) : 1.0;
      const double angles[3] = {motion.angles.x * scale, motion.angles.y * scale, motion.angles.z * scale};
      cgsize_t three = 3;
      WARPVIS_CG(cg_array_write("RigidRotationAngle", CGNS_ENUMV(RealDouble), 1, &three, angles));
      if (series.anglesInDegrees) {
        WARPVIS_CG(cg_units_write(CGNS_ENUMV(Kilogram), CGNS_ENUMV(Meter), CGNS_ENUMV(Second), CGNS_ENUMV(Kelvin),
                                  CGNS_ENUMV(Degree)));
      }
    }
    std::vector<std::string> solutions, grids, rigid;
    for (std::size_t s = 0; s < zs.steps.size(); ++s) {
      const std::string name = "FlowSolution#" + std::to_string(s);
      int sol = 0, field = 0;
      WARPVIS_CG(cg_sol_write(fn, b, z, name.c_str(), CGNS_ENUMV(Vertex), &sol));
      WARPVIS_CG(cg_field_write(fn, b, z, sol, CGNS_ENUMV(RealDouble), "Density", zs.steps[s].density.data(), &field));
      solutions.push_back(name);
      grids.push_back(zs.steps[s].grid);
      rigid.push_back(zs.steps[s].rigid);
    }
    WARPVIS_CG(cg_ziter_write(fn, b, z, "ZoneIterativeData"));
    WARPVIS_CG(cg_goto(fn, b, "Zone_t", z, "ZoneIterativeData_t", 1, "end"));
    cgsize_t pointerDims[2] = {32, stepCount};
    const auto write = [&](const char* array, const std::vector<std::string>& names) {
      const std::vector<char> chars = nameArray(names);
      return check(cg_array_write(array, CGNS_ENUMV(Character), 2, pointerDims, chars.data()), array);
    };
    if (auto ok = write("FlowSolutionPointers", solutions); !ok) return ok.error();
    if (!zs.grids.empty()) {
      if (auto ok = write("GridCoordinatesPointers", grids); !ok) return ok.error();
    }
    if (!zs.rigidMotions.empty()) {
      if (auto ok = write("RigidGridMotionPointers", rigid); !ok) return ok.error();
    }
  }
  return {};
}

}  // namespace warpvis::test
