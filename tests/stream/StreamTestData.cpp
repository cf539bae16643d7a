#include "StreamTestData.h"

#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Synthetic.h>

#include <gtest/gtest.h>

#include <cmath>

namespace warpvis::test {

grid::Zone smallZone() {
  grid::ShearedBoxParams p;
  p.dims = {9, 7, 5};
  return *grid::makeShearedBox(p);
}

std::vector<float> seriesValues(std::size_t step) {
  const grid::Zone z = smallZone();
  std::vector<float> v(z.coords().size());
  for (std::size_t n = 0; n < v.size(); ++n) {
    const glm::dvec3& p = z.coords()[n];
    v[n] = static_cast<float>(std::sin(0.7 * p.x - 0.4 * double(step)) + 0.1 * p.z + 0.01 * double(step));
  }
  return v;
}

std::string stepFile(std::size_t step) {
  // writeRawDataset names step files FIELD.STEP.ZONE.f32, the step in five digits.
  char name[64];
  std::snprintf(name, sizeof name, "f.%05zu.sheared-box.f32", step);
  return name;
}

std::filesystem::path writeSeries(const std::filesystem::path& folder, std::size_t steps) {
  grid::Zone z = smallZone();
  std::vector<grid::Zone> zones{z};
  std::vector<double> times;
  std::vector<std::vector<std::vector<float>>> field;
  for (std::size_t s = 0; s < steps; ++s) {
    times.push_back(double(s) * 0.5);
    field.push_back({seriesValues(s)});
  }
  const auto descriptor = folder / "series.json";
  auto ok = grid::writeRawDataset(descriptor, "series", zones, {"f"}, times, {field});
  EXPECT_TRUE(ok) << ok.error().message;
  return descriptor;
}

}  // namespace warpvis::test
