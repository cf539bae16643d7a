#pragma once
// The first picture of a dataset, the same everywhere one is made without a scene of the user's
// (the daemon's open, `warpvis render/play/report`, the benchmarks): the camera fitted to the box
// of the zones shown, from azimuth 30° and elevation 20°, perspective 30°, the bounding sphere
// filling 95 % of the view; viridis with an opacity ramp from 0 to 0.8 over the display range.
//
// The display range is one rule: the finite minimum and maximum over every value shown (all
// zones together, NaN and infinities left out); a constant field maps to [v, v + 1] and a field
// with no finite value to [0, 1], so a transfer function can always be made from it.

#include <warpvis/render/Scene.h>

#include <span>
#include <vector>

namespace warpvis::render {

struct DisplayRange {
  double lo = 0.0, hi = 1.0;  // lo < hi always
};

DisplayRange displayRange(std::span<const float> values);
DisplayRange displayRange(std::span<const std::vector<float>> zones);

struct DefaultView {
  double azimuth = 30.0, elevation = 20.0;  // degrees, orbitDirection's convention
  double viewAngle = 30.0;                  // degrees
  Projection projection = Projection::Perspective;
  double fill = 0.95;  // of the view the bounding sphere fills
};

// fitCamera for `box` as DefaultView says, for an image of width × height.
Camera defaultCamera(const grid::Aabb& box, int width, int height, const DefaultView& view = {});

inline constexpr double kDefaultMaxOpacity = 0.8;

// The default camera and a viridis ramp over `range`, at width × height (not resolved: callers
// set the step and zones first, then resolveScene).
Scene defaultScene(const grid::Aabb& box, int width, int height, DisplayRange range, const DefaultView& view = {});

}  // namespace warpvis::render
