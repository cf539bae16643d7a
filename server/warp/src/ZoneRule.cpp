#include <warpvis/warp/CellInverse.h>
#include <warpvis/warp/ZoneRule.h>

#include <glm/matrix.hpp>

#include <cmath>

namespace warpvis::warp {

std::vector<float> cellRanks(const grid::Zone& zone, double scale) {
  const grid::Dims& d = zone.dims();
  const auto& iblank = zone.iblank();
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(d.cells()));
  for (std::int64_t k = 0; k + 1 < d.nk; ++k)
    for (std::int64_t j = 0; j + 1 < d.nj; ++j)
      for (std::int64_t i = 0; i + 1 < d.ni; ++i) {
        const double volume = std::abs(glm::determinant(jacobianAt(cellCorners(zone, i, j, k), glm::dvec3(0.5))));
        double rank = std::cbrt(volume) / scale;
        if (iblank) {
          for (int c = 0; c < 8; ++c) {
            const std::int32_t b =
                (*iblank)[static_cast<std::size_t>(d.index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)))];
            if (b != 0 && b != 1) {
              rank += double(kFringeRank);
              break;
            }
          }
        }
        out.push_back(static_cast<float>(rank));
      }
  return out;
}

bool hasFringe(const grid::Zone& zone) {
  if (!zone.iblank()) return false;
  for (std::int32_t b : *zone.iblank())
    if (b != 0 && b != 1) return true;
  return false;
}

}  // namespace warpvis::warp
