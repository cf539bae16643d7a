// Where a moving CGNS zone's nodes are at a step: the arithmetic of Cgns.h's RigidMotion and
// ZonePlacement, kept apart from libcgns so that it is plain functions of the values read.

#include <warpvis/grid/Cgns.h>

#include <cmath>

namespace warpvis::grid::cgns {

glm::dvec3 applyRigidMotion(const RigidMotion& motion, const glm::dvec3& x) {
  glm::dvec3 p = x - motion.originStart;
  // About x, then y, then z, each a right-handed turn of the translated frame.
  const double cx = std::cos(motion.angles.x), sx = std::sin(motion.angles.x);
  p = {p.x, cx * p.y - sx * p.z, sx * p.y + cx * p.z};
  const double cy = std::cos(motion.angles.y), sy = std::sin(motion.angles.y);
  p = {cy * p.x + sy * p.z, p.y, -sy * p.x + cy * p.z};
  const double cz = std::cos(motion.angles.z), sz = std::sin(motion.angles.z);
  p = {cz * p.x - sz * p.y, sz * p.x + cz * p.y, p.z};
  return motion.originEnd + p;
}

std::vector<glm::dvec3> placedCoordinates(const CgnsFile& file, std::size_t zone, const ZonePlacement& placement) {
  const std::vector<glm::dvec3>& from =
      placement.grid == 0 ? file.zones.at(zone).coords() : file.movedGrids.at(zone).at(placement.grid - 1);
  if (!placement.rigid) return from;
  std::vector<glm::dvec3> out(from.size());
  for (std::size_t n = 0; n < from.size(); ++n) out[n] = applyRigidMotion(*placement.rigid, from[n]);
  return out;
}

}  // namespace warpvis::grid::cgns
