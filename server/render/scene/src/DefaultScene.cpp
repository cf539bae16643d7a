#include <warpvis/render/DefaultScene.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace warpvis::render {

namespace {

struct MinMax {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(std::span<const float> values) {
    for (float v : values) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, double(v));
      hi = std::max(hi, double(v));
    }
  }
  DisplayRange range() const {
    if (!(lo <= hi)) return {0.0, 1.0};
    return {lo, hi > lo ? hi : lo + 1.0};
  }
};

}  // namespace

DisplayRange displayRange(std::span<const float> values) {
  MinMax m;
  m.add(values);
  return m.range();
}

DisplayRange displayRange(std::span<const std::vector<float>> zones) {
  MinMax m;
  for (const std::vector<float>& z : zones) m.add(z);
  return m.range();
}

Camera defaultCamera(const grid::Aabb& box, int width, int height, const DefaultView& view) {
  const double aspect = double(std::max(width, 1)) / double(std::max(height, 1));
  return fitCamera(box, orbitDirection(view.azimuth, view.elevation), {0.0, 1.0, 0.0}, aspect, view.projection,
                   view.viewAngle, view.fill);
}

Scene defaultScene(const grid::Aabb& box, int width, int height, DisplayRange range, const DefaultView& view) {
  Scene s;
  s.width = width;
  s.height = height;
  s.camera = defaultCamera(box, width, height, view);
  // viridis is always a preset and lo < hi always holds, so this cannot fail.
  s.transfer = *preset("viridis", range.lo, range.hi, kDefaultMaxOpacity);
  return s;
}

}  // namespace warpvis::render
