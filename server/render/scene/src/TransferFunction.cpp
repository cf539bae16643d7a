#include <warpvis/render/TransferFunction.h>

#include "Format.h"

#include <glm/vec3.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace warpvis::render {
namespace {

using detail::num;

// The coordinate in which the function is piecewise linear.
double mapped(Mapping m, double value) {
  return m == Mapping::Log ? std::log10(value) : value;
}

// Piecewise-linear evaluation of one point list in mapping space. `get(p)` gives the point's
// value; `mix(a, b, t)` its interpolated entry. Among points of equal value the later one holds
// from that value on, so a step is written as two points at the same value.
template <class Point, class Out, class Mix>
Out interpolate(const std::vector<Point>& points, Mapping m, double value, Mix mix) {
  const Point& first = points.front();
  const Point& last = points.back();
  if (m == Mapping::Log && !(value > 0.0)) return mix(first, first, 0.0);
  const double x = mapped(m, value);
  if (x >= mapped(m, last.value)) return mix(last, last, 0.0);
  if (x < mapped(m, first.value)) return mix(first, first, 0.0);
  // The first point whose mapped value exceeds x; the one before it is the last with ≤ x.
  const auto it = std::upper_bound(points.begin(), points.end(), x,
                                   [m](double v, const Point& p) { return v < mapped(m, p.value); });
  const Point& b = *it;
  const Point& a = *(it - 1);
  const double xa = mapped(m, a.value);
  const double xb = mapped(m, b.value);
  return mix(a, b, (x - xa) / (xb - xa));
}

double lerp(double a, double b, double t) {
  return a + t * (b - a);
}

Error bad(const std::string& field, const std::string& what) {
  return makeError(ErrorCode::InvalidArgument, "transfer_function." + field + ": " + what);
}

// Checks one list's values; `name` is "color" or "opacity".
template <class Point>
Result<void> checkValues(const std::vector<Point>& points, const std::string& name, Mapping m) {
  if (points.empty()) return bad(name, "needs at least one point");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string field = name + "[" + std::to_string(i) + "]";
    const double v = points[i].value;
    if (!std::isfinite(v)) return bad(field, "value " + num(v) + " is not finite");
    if (m == Mapping::Log && !(v > 0.0)) return bad(field, "value " + num(v) + " is not > 0 (log mapping)");
    if (i > 0 && v < points[i - 1].value) {
      return bad(field, "value " + num(v) + " is less than the previous point's " + num(points[i - 1].value) +
                            " (points must be sorted by value)");
    }
  }
  return {};
}

bool unit(double v) {
  return v >= 0.0 && v <= 1.0;  // false for NaN
}

// Point i of n spread evenly over [lo, hi] in mapping space; the ends are exactly lo and hi.
double spread(std::size_t i, std::size_t n, double lo, double hi, Mapping m) {
  if (n < 2 || i == 0) return lo;
  if (i + 1 == n) return hi;
  const double f = static_cast<double>(i) / static_cast<double>(n - 1);
  const double v = m == Mapping::Log ? std::pow(10.0, lerp(std::log10(lo), std::log10(hi), f)) : lerp(lo, hi, f);
  return std::clamp(v, lo, hi);
}

using Rgb = std::array<double, 3>;

// matplotlib's viridis (van der Walt & Smith), every 17th of its 256 entries: u = i/15.
constexpr std::array<Rgb, 16> kViridis{{
    {0.267004, 0.004874, 0.329415},
    {0.282656, 0.100196, 0.422160},
    {0.277134, 0.185228, 0.489898},
    {0.253935, 0.265254, 0.529983},
    {0.221989, 0.339161, 0.548752},
    {0.190631, 0.407061, 0.556089},
    {0.163625, 0.471133, 0.558148},
    {0.139147, 0.533812, 0.555298},
    {0.120565, 0.596422, 0.543611},
    {0.134692, 0.658636, 0.517649},
    {0.208030, 0.718701, 0.472873},
    {0.327796, 0.773980, 0.406640},
    {0.477504, 0.821444, 0.318195},
    {0.647257, 0.858400, 0.209861},
    {0.824940, 0.884720, 0.106217},
    {0.993248, 0.906157, 0.143936},
}};

// Moreland's cool-warm map, his published 33-entry table (u = i/32). ParaView's "Cool to Warm"
// interpolates its three stops in Msh space; these samples of that curve let plain RGB
// interpolation follow it instead of cutting through grey-blue straight lines.
constexpr std::array<Rgb, 33> kCoolWarm{{
    {0.2298057, 0.298717966, 0.753683153},   {0.26623388, 0.353094838, 0.801466763},
    {0.30386891, 0.406535296, 0.84495867},   {0.342804478, 0.458757618, 0.883725899},
    {0.38301334, 0.50941904, 0.917387822},   {0.424369608, 0.558148092, 0.945619588},
    {0.46666708, 0.604562568, 0.968154911},  {0.509635204, 0.648280772, 0.98478814},
    {0.552953156, 0.688929332, 0.995375608}, {0.596262162, 0.726149107, 0.999836203},
    {0.639176211, 0.759599947, 0.998151185}, {0.681291281, 0.788964712, 0.990363227},
    {0.722193294, 0.813952739, 0.976574709}, {0.761464949, 0.834302879, 0.956945269},
    {0.798691636, 0.849786142, 0.931688648}, {0.833466556, 0.860207984, 0.901068838},
    {0.865395197, 0.86541021, 0.865395561},  {0.897787179, 0.848937047, 0.820880546},
    {0.924127593, 0.827384882, 0.774508472}, {0.944468518, 0.800927443, 0.726736146},
    {0.958852946, 0.769767752, 0.678007945}, {0.96732803, 0.734132809, 0.628751763},
    {0.969954137, 0.694266682, 0.579375448}, {0.966811177, 0.650421156, 0.530263762},
    {0.958003065, 0.602842431, 0.481775914}, {0.943660866, 0.551750968, 0.434243684},
    {0.923944917, 0.49730856, 0.387970225},  {0.89904617, 0.439559467, 0.343229596},
    {0.869186849, 0.378313092, 0.300267182}, {0.834620542, 0.312874446, 0.259301199},
    {0.795631745, 0.24128379, 0.220525627},  {0.752534934, 0.157246067, 0.184115123},
    {0.705673158, 0.01555616, 0.150232812},
}};

// HSV at full saturation and value. It is piecewise linear in hue with kinks at multiples of
// 60°, so stops every 20° reproduce the hue ramp exactly under RGB interpolation.
Rgb hueColor(double hueDeg) {
  const double h = hueDeg / 60.0;
  const auto channel = [h](double n) {
    const double k = std::fmod(n + h, 6.0);
    return 1.0 - std::clamp(std::min(k, 4.0 - k), 0.0, 1.0);
  };
  return {channel(5.0), channel(3.0), channel(1.0)};
}

std::vector<Rgb> presetColors(const std::string& name) {
  if (name == "viridis") return {kViridis.begin(), kViridis.end()};
  if (name == "cool-warm") return {kCoolWarm.begin(), kCoolWarm.end()};
  if (name == "grey") return {{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};
  if (name == "hue") {
    std::vector<Rgb> out;
    for (int i = 0; i <= 12; ++i) out.push_back(hueColor(240.0 - 20.0 * i));
    return out;
  }
  // MATLAB's jet and hot are piecewise linear with kinks at multiples of 1/8: stops every 1/8
  // reproduce them exactly.
  if (name == "jet") {
    return {{0.0, 0.0, 0.5}, {0.0, 0.0, 1.0}, {0.0, 0.5, 1.0}, {0.0, 1.0, 1.0}, {0.5, 1.0, 0.5},
            {1.0, 1.0, 0.0}, {1.0, 0.5, 0.0}, {1.0, 0.0, 0.0}, {0.5, 0.0, 0.0}};
  }
  if (name == "hot") {
    const double t = 1.0 / 3.0;
    return {{0.0, 0.0, 0.0},   {t, 0.0, 0.0},   {2 * t, 0.0, 0.0}, {1.0, 0.0, 0.0}, {1.0, t, 0.0},
            {1.0, 2 * t, 0.0}, {1.0, 1.0, 0.0}, {1.0, 1.0, 0.5},   {1.0, 1.0, 1.0}};
  }
  if (name == "blue-white-red") return {{0.0, 0.0, 1.0}, {1.0, 1.0, 1.0}, {1.0, 0.0, 0.0}};
  return {};
}

}  // namespace

const char* toString(Mapping m) {
  return m == Mapping::Log ? "log" : "linear";
}

double TransferFunction::lo() const {
  double v = std::numeric_limits<double>::infinity();
  for (const auto& p : color) v = std::min(v, p.value);
  for (const auto& p : opacity) v = std::min(v, p.value);
  return std::isinf(v) && v > 0.0 ? 0.0 : v;
}

double TransferFunction::hi() const {
  double v = -std::numeric_limits<double>::infinity();
  for (const auto& p : color) v = std::max(v, p.value);
  for (const auto& p : opacity) v = std::max(v, p.value);
  return std::isinf(v) && v < 0.0 ? 0.0 : v;
}

Result<void> validateTransferFunction(const TransferFunction& tf) {
  if (auto r = checkValues(tf.color, "color", tf.mapping); !r) return r;
  if (auto r = checkValues(tf.opacity, "opacity", tf.mapping); !r) return r;
  for (std::size_t i = 0; i < tf.color.size(); ++i) {
    const ColorPoint& p = tf.color[i];
    if (!unit(p.r) || !unit(p.g) || !unit(p.b)) {
      return bad("color[" + std::to_string(i) + "]",
                 "rgb (" + num(p.r) + ", " + num(p.g) + ", " + num(p.b) + ") is outside [0, 1]");
    }
  }
  for (std::size_t i = 0; i < tf.opacity.size(); ++i) {
    if (!unit(tf.opacity[i].alpha))
      return bad("opacity[" + std::to_string(i) + "]", "alpha " + num(tf.opacity[i].alpha) + " is outside [0, 1]");
  }
  if (tf.lo() == tf.hi()) {
    // One value for every point: the function is a step there, which a zero-width table
    // cannot show, so only a constant function is allowed.
    const ColorPoint& c0 = tf.color.front();
    for (const auto& p : tf.color) {
      if (p.r != c0.r || p.g != c0.g || p.b != c0.b)
        return bad("color", "every point is at " + num(tf.lo()) + " but the colours differ (zero-width range)");
    }
    for (const auto& p : tf.opacity) {
      if (p.alpha != tf.opacity.front().alpha)
        return bad("opacity", "every point is at " + num(tf.lo()) + " but the alphas differ (zero-width range)");
    }
  }
  return {};
}

glm::dvec4 evaluate(const TransferFunction& tf, double value) {
  if (std::isnan(value) || tf.color.empty() || tf.opacity.empty()) return glm::dvec4(0.0);
  const auto rgb = interpolate<ColorPoint, glm::dvec3>(
      tf.color, tf.mapping, value, [](const ColorPoint& a, const ColorPoint& b, double t) {
        return glm::dvec3(lerp(a.r, b.r, t), lerp(a.g, b.g, t), lerp(a.b, b.b, t));
      });
  const double alpha = interpolate<OpacityPoint, double>(
      tf.opacity, tf.mapping, value,
      [](const OpacityPoint& a, const OpacityPoint& b, double t) { return lerp(a.alpha, b.alpha, t); });
  return glm::dvec4(rgb, alpha);
}

TableMapping tableMapping(const TransferFunction& tf) {
  TableMapping tm;
  tm.log = tf.mapping == Mapping::Log;
  const double lo = tf.lo();
  const double hi = tf.hi();
  if (tm.log) {
    if (!(lo > 0.0)) return tm;  // an invalid function: keep the uniforms finite
    tm.offset = std::log10(lo);
    const double width = std::log10(hi) - tm.offset;
    tm.scale = width > 0.0 ? 1.0 / width : 0.0;
  } else {
    tm.offset = lo;
    tm.scale = hi > lo ? 1.0 / (hi - lo) : 0.0;
  }
  return tm;
}

double tableCoordinate(const TransferFunction& tf, double value) {
  const TableMapping tm = tableMapping(tf);
  if (std::isnan(value) || (tm.log && !(value > 0.0))) return 0.0;
  const double m = tm.log ? std::log10(value) : value;
  return std::clamp((m - tm.offset) * tm.scale, 0.0, 1.0);
}

std::vector<glm::vec4> table(const TransferFunction& tf, int entries) {
  std::vector<glm::vec4> out;
  if (entries < 1) return out;
  out.reserve(static_cast<std::size_t>(entries));
  const double lo = tf.lo();
  const double hi = tf.hi();
  const auto n = static_cast<std::size_t>(entries);
  for (std::size_t i = 0; i < n; ++i) out.emplace_back(glm::vec4(evaluate(tf, spread(i, n, lo, hi, tf.mapping))));
  return out;
}

double correctOpacity(double alpha, double h, double unitDistance) {
  if (alpha >= 1.0) return 1.0;
  if (!(alpha > 0.0)) return 0.0;
  return 1.0 - std::pow(1.0 - alpha, h / unitDistance);
}

const std::vector<std::string>& presetNames() {
  static const std::vector<std::string> names{"viridis", "cool-warm", "grey", "hue", "jet", "hot", "blue-white-red"};
  return names;
}

Result<TransferFunction> preset(const std::string& name, double lo, double hi, double maxAlpha, Mapping mapping) {
  const std::vector<Rgb> colors = presetColors(name);
  if (colors.empty()) {
    std::string known;
    for (const auto& n : presetNames()) known += (known.empty() ? "" : ", ") + n;
    return makeError(ErrorCode::NotFound, "transfer function preset '" + name + "' is unknown (known: " + known + ")");
  }
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
    return makeError(ErrorCode::InvalidArgument,
                     "preset range [" + num(lo) + ", " + num(hi) + "] must be finite with lo < hi");
  }
  if (mapping == Mapping::Log && !(lo > 0.0)) {
    return makeError(ErrorCode::InvalidArgument,
                     "preset range [" + num(lo) + ", " + num(hi) + "] must be > 0 for log mapping");
  }
  if (!unit(maxAlpha))
    return makeError(ErrorCode::InvalidArgument, "preset max opacity " + num(maxAlpha) + " is outside [0, 1]");

  TransferFunction tf;
  tf.mapping = mapping;
  for (std::size_t i = 0; i < colors.size(); ++i) {
    const Rgb& c = colors[i];
    tf.color.push_back({spread(i, colors.size(), lo, hi, mapping), c[0], c[1], c[2]});
  }
  tf.opacity = {{lo, 0.0}, {hi, maxAlpha}};
  return tf;
}

void reverseColors(TransferFunction& tf) {
  const std::size_t n = tf.color.size();
  for (std::size_t i = 0; i < n / 2; ++i) {
    ColorPoint& a = tf.color[i];
    ColorPoint& b = tf.color[n - 1 - i];
    std::swap(a.r, b.r);
    std::swap(a.g, b.g);
    std::swap(a.b, b.b);
  }
}

}  // namespace warpvis::render
