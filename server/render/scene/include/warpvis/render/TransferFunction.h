#pragma once
// Transfer functions in ParaView's terms: a colour function of (value, r, g, b) points and an
// opacity function of (value, alpha) points, both in data values, piecewise linear between
// points (in log10(value) when the mapping is logarithmic, ParaView's "UseLogScale"), constant
// beyond the first and last point. Alpha is the opacity of a slab of thickness
// `opacityUnitDistance` (ParaView's "Scalar Opacity Unit Distance"); a sample standing for a
// ray segment of length h has opacity 1 - (1 - alpha)^(h / unitDistance).
//
// The function's range is [lo, hi] = the smallest and largest point value of both lists; the GPU
// table covers exactly that range (see table()).

#include <warpvis/core/Result.h>

#include <glm/vec4.hpp>

#include <string>
#include <vector>

namespace warpvis::render {

enum class Mapping { Linear, Log };
const char* toString(Mapping m);

struct ColorPoint {
  double value = 0.0, r = 0.0, g = 0.0, b = 0.0;  // r, g, b in [0, 1]
  bool operator==(const ColorPoint&) const = default;
};
struct OpacityPoint {
  double value = 0.0, alpha = 0.0;  // alpha in [0, 1]
  bool operator==(const OpacityPoint&) const = default;
};

struct TransferFunction {
  std::vector<ColorPoint> color;      // sorted by value, ≥ 1 point
  std::vector<OpacityPoint> opacity;  // sorted by value, ≥ 1 point
  Mapping mapping = Mapping::Linear;
  bool operator==(const TransferFunction&) const = default;

  double lo() const;  // smallest point value of both lists
  double hi() const;  // largest
};

// Fails naming the point: empty lists, values not finite or not non-decreasing, colours or
// alphas outside [0, 1], log mapping with a point value ≤ 0, range lo == hi with more than one
// distinct point (a zero-width range is allowed only for a constant function).
Result<void> validateTransferFunction(const TransferFunction& tf);

// The exact function at a data value (the reference renderer's evaluation): rgb and alpha
// (slab opacity, before the step-length correction). Values ≤ 0 under log mapping take the
// first point's entry; NaN values are transparent black.
glm::dvec4 evaluate(const TransferFunction& tf, double value);

// Where `value` lies in the table's coordinate u ∈ [0, 1] (0 at lo, 1 at hi, clamped; in log10
// space for log mapping). The GPU computes the same in fp32 from the uniforms of tableMapping().
double tableCoordinate(const TransferFunction& tf, double value);

// What the shader needs to compute tableCoordinate: u = clamp((m(value) - offset) * scale, 0, 1),
// m = identity or log10. scale is 0 for a zero-width range.
struct TableMapping {
  double offset = 0.0, scale = 0.0;
  bool log = false;
};
TableMapping tableMapping(const TransferFunction& tf);

// `entries` RGBA texels for a linearly filtered 1D texture: texel i holds evaluate() at
// u = i / (entries - 1), so a fetch at u·(n-1)/n + 0.5/n reproduces the function exactly at
// every texel and linearly between them.
std::vector<glm::vec4> table(const TransferFunction& tf, int entries);

// One sample's opacity for a ray segment of length h: 1 - (1 - alpha)^(h / unitDistance).
double correctOpacity(double alpha, double h, double unitDistance);

// Named colour maps, as colour points spread evenly over [lo, hi]: "viridis", "cool-warm"
// (Moreland's diverging map, ParaView's default), "grey" (black to white), "hue" (a full-
// saturation hue ramp from blue through green to red, the colouring of the paper's Figure 5),
// "jet" (MATLAB's rainbow, dark blue to dark red), "hot" (black, red at 3/8, yellow at 6/8,
// white), "blue-white-red" (a plain diverging map). The opacity is a linear ramp from 0 at lo
// to `maxAlpha` at hi. NotFound names the known presets when `name` is not one of them.
Result<TransferFunction> preset(const std::string& name, double lo, double hi, double maxAlpha = 1.0,
                                Mapping mapping = Mapping::Linear);
const std::vector<std::string>& presetNames();

// The colour map turned end for end: the colour points keep their values and take the colours
// in reverse order (for evenly spread points, the map mirrored; ParaView's "Invert").
void reverseColors(TransferFunction& tf);

}  // namespace warpvis::render
