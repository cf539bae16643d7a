#include <warpvis/render/DefaultScene.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace warpvis::render {

namespace {

constexpr std::size_t kExactPercentiles = std::size_t{1} << 20;
constexpr int kModeBins = 64;
constexpr double kLowPercentile = 0.005, kHighPercentile = 0.995;

struct Weighted {
  float value;
  float weight;
};

// The q-quantile of the weighted values (sorted here): the first value whose cumulative weight
// reaches q of the total (the nearest rank when every weight is 1).
double quantile(std::vector<Weighted>& v, double total, double q) {
  const double target = q * total;
  double cumulative = 0.0;
  for (const Weighted& w : v) {
    cumulative += double(w.weight);
    if (cumulative >= target) return double(w.value);
  }
  return double(v.back().value);
}

// The robust range of the values `keep` accepts, from an even stride of them when there are
// more than kExactPercentiles; nullopt when none has weight.
template <class Keep>
std::optional<DisplayRange> robustRange(std::span<const std::vector<float>> zones,
                                        std::span<const std::vector<float>> weights, std::int64_t count, Keep keep) {
  const std::size_t stride =
      std::max<std::size_t>(1, (static_cast<std::size_t>(count) + kExactPercentiles - 1) / kExactPercentiles);
  std::vector<Weighted> sample;
  sample.reserve(static_cast<std::size_t>(count) / stride + 1);
  std::size_t n = 0;
  double total = 0.0;
  for (std::size_t z = 0; z < zones.size(); ++z) {
    for (std::size_t i = 0; i < zones[z].size(); ++i) {
      const float v = zones[z][i];
      if (!keep(v) || n++ % stride != 0) continue;
      const float w = weights.empty() ? 1.0f : weights[z][i];
      if (!(w > 0.0f)) continue;
      sample.push_back({v, w});
      total += double(w);
    }
  }
  if (sample.empty()) return std::nullopt;
  std::sort(sample.begin(), sample.end(), [](const Weighted& a, const Weighted& b) { return a.value < b.value; });
  return DisplayRange{quantile(sample, total, kLowPercentile), quantile(sample, total, kHighPercentile)};
}

}  // namespace

bool ValueSummary::suggestLog() const {
  if (positiveCount == 0 || min < 0.0) return false;
  return std::log10(positive.hi / positive.lo) >= kLogDecades;
}

ValueSummary summariseValues(std::span<const std::vector<float>> zones, std::span<const std::vector<float>> weights) {
  if (!weights.empty() && weights.size() != zones.size()) weights = {};  // mismatched: unweighted
  for (std::size_t z = 0; z < weights.size(); ++z) {
    if (weights[z].size() != zones[z].size()) {
      weights = {};
      break;
    }
  }
  const auto weightOf = [&](std::size_t z, std::size_t i) { return weights.empty() ? 1.0 : double(weights[z][i]); };
  ValueSummary s;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const std::vector<float>& z : zones) {
    for (float v : z) {
      if (!std::isfinite(v)) {
        ++s.missing;
        continue;
      }
      ++s.count;
      lo = std::min(lo, double(v));
      hi = std::max(hi, double(v));
      if (v > 0.0f) ++s.positiveCount;
    }
  }
  if (s.count == 0) return s;  // range [0, 1]
  s.min = lo;
  s.max = hi;
  if (lo == hi) {
    s.range = {lo, lo + 1.0};
    s.mode = lo;
    s.modeShare = 1.0;
  } else {
    auto r = robustRange(zones, {}, s.count, [](float v) { return std::isfinite(v); });
    double plo = r ? r->lo : lo, phi = r ? r->hi : hi;
    if (!(plo < phi)) plo = lo, phi = hi;  // over 99 % of the weight is one value: the extremes
    s.range = {plo, phi};
    std::vector<double> bins(kModeBins, 0.0);
    double total = 0.0;
    const double width = (phi - plo) / kModeBins;
    for (std::size_t z = 0; z < zones.size(); ++z) {
      for (std::size_t i = 0; i < zones[z].size(); ++i) {
        const float v = zones[z][i];
        if (!std::isfinite(v)) continue;
        const double x = double(v), w = weightOf(z, i);
        total += w;
        if (x < plo) {
          ++s.below;
        } else if (x > phi) {
          ++s.above;
        } else {
          bins[static_cast<std::size_t>(std::min<double>(kModeBins - 1, std::floor((x - plo) / width)))] += w;
        }
      }
    }
    const auto fullest = static_cast<std::size_t>(std::max_element(bins.begin(), bins.end()) - bins.begin());
    s.modeWidth = width;
    s.mode = plo + (double(fullest) + 0.5) * width;
    s.modeShare = total > 0.0 ? bins[fullest] / total : 0.0;
    s.histogram = bins;
    for (double& b : s.histogram) b = total > 0.0 ? b / total : 0.0;
    if (!weights.empty()) s.volume = total;
  }
  if (s.positiveCount > 0) {
    auto r = robustRange(zones, {}, s.positiveCount, [](float v) { return std::isfinite(v) && v > 0.0f; });
    if (r) {
      s.positive = *r;
      if (!(s.positive.lo < s.positive.hi)) s.positive.lo = s.positive.hi / 10.0;
    } else {
      s.positive = {hi / 10.0, hi};
    }
  }
  return s;
}

ValueSummary summariseValues(std::span<const float> values) {
  const std::vector<float> one(values.begin(), values.end());
  return summariseValues(std::span<const std::vector<float>>(&one, 1));
}

double typicalPathUnits(const grid::Aabb& box, const ValueSummary& summary) {
  const glm::dvec3 e = box.size();
  const double volume = summary.volume > 0.0 ? summary.volume : e.x * e.y * e.z;
  const double diagonal = box.diagonal();
  if (!(volume > 0.0) || !(diagonal > 0.0)) return 0.0;
  return std::cbrt(volume) / (diagonal / 60.0);
}

namespace {

// The mean of the opacity function over the summary's weight (its histogram, linear mapping).
double meanOpacity(const TransferFunction& tf, const ValueSummary& s) {
  if (s.histogram.empty()) return 0.0;
  const double width = (s.range.hi - s.range.lo) / double(s.histogram.size());
  double mean = 0.0;
  for (std::size_t b = 0; b < s.histogram.size(); ++b) {
    mean += s.histogram[b] * evaluate(tf, s.range.lo + (double(b) + 0.5) * width).a;
  }
  return mean;
}

}  // namespace

Result<TransferFunction> defaultTransfer(const ValueSummary& s, const std::string& name, double maxOpacity,
                                         Mapping mapping, std::optional<DisplayRange> given, double pathUnits) {
  DisplayRange r = given.value_or(s.range);
  if (mapping == Mapping::Log && !given) r = s.positiveCount > 0 ? s.positive : DisplayRange{1e-6, 1.0};
  auto tf = preset(name, r.lo, r.hi, maxOpacity, mapping);
  if (!tf) return tf.error();
  // The dominant value's bin transparent, a ramp up to both ends; the ramp of the preset when
  // no value dominates, under log mapping, or when the bin is not inside the range.
  const double notchLo = std::max(r.lo, s.mode - 0.5 * s.modeWidth);
  const double notchHi = std::min(r.hi, s.mode + 0.5 * s.modeWidth);
  if (mapping == Mapping::Linear && s.dominated() && !s.constant() && s.mode >= r.lo && s.mode <= r.hi) {
    std::vector<OpacityPoint> o;
    o.push_back({r.lo, notchLo > r.lo ? maxOpacity : 0.0});
    if (notchLo > r.lo) o.push_back({notchLo, 0.0});
    if (notchHi < r.hi) o.push_back({notchHi, 0.0});
    o.push_back({r.hi, notchHi < r.hi ? maxOpacity : 0.0});
    tf->opacity = std::move(o);
  }
  // Scaled so that a typical ray accumulates kTypicalRayOpacity: 1 - (1 - k·mean)^path.
  const double mean = mapping == Mapping::Linear ? meanOpacity(*tf, s) : 0.0;
  if (pathUnits > 1.0 && mean > 0.0) {
    const double perUnit = 1.0 - std::pow(1.0 - kTypicalRayOpacity, 1.0 / pathUnits);
    const double k = std::min(1.0, perUnit / mean);
    for (OpacityPoint& p : tf->opacity) p.alpha *= k;
  }
  return tf;
}

Camera defaultCamera(const grid::Aabb& box, int width, int height, const DefaultView& view) {
  const double aspect = double(std::max(width, 1)) / double(std::max(height, 1));
  return fitCamera(box, orbitDirection(view.azimuth, view.elevation), {0.0, 1.0, 0.0}, aspect, view.projection,
                   view.viewAngle, view.fill);
}

Scene defaultScene(const grid::Aabb& box, int width, int height, const ValueSummary& summary, const DefaultView& view) {
  Scene s;
  s.width = width;
  s.height = height;
  s.camera = defaultCamera(box, width, height, view);
  // viridis is a preset and the display range has lo < hi, so this cannot fail.
  s.transfer = *defaultTransfer(summary, "viridis", kDefaultMaxOpacity, Mapping::Linear, std::nullopt,
                                typicalPathUnits(box, summary));
  return s;
}

}  // namespace warpvis::render
