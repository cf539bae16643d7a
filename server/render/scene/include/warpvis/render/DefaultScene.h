#pragma once
// The first picture of a dataset, the same everywhere one is made without a scene of the user's
// (the daemon's open and histograms, `warpvis render/play/report`, the benchmarks): the camera
// fitted to the box of the zones shown, from azimuth 30° and elevation 20°, perspective 30°, the
// bounding sphere filling 95 % of the view; viridis over the display range with the default
// opacity.
//
// Display range: the robust range of every value shown (all zones together, NaN and
// infinities left out), the 0.5th to the 99.5th percentile, so a few outliers (a vorticity spike
// at a singular point, a sentinel value) do not squeeze the data into one colour; the values
// beyond are counted and named as outliers. The percentiles count nodes: a feature is small in
// volume but resolved by many nodes (a vortex core, a shock), and by volume it would fall among
// the outliers. Where the percentiles coincide (over 99 % of the
// values equal) the extremes are used instead; a constant field maps to [v, v + 1] and a field
// with no finite value to [0, 1].
//
// Default opacity: where one value dominates the space the data fills (a free stream, a
// quiescent background: the fullest of 64 bins over the range holds at least 20 % of the
// weight, the volume each node stands for (grid::nodeVolumes) when the weights are given: a
// grid is finest where little space is, and by node count a boundary layer would pass for the
// background of a picture that the rest of the volume fills) that bin is made
// transparent and opacity rises linearly from it to the maximum at both ends of the range, so
// the features that differ from the background are what the picture shows; otherwise a linear
// ramp from 0 at the low end to the maximum at the high end (ParaView's default shape).
//
// Opacity scale: the opacity is then scaled down (never up) so that a typical ray through the
// data accumulates kTypicalRayOpacity on average: a ray crosses typicalPathUnits opacity unit
// distances (the cube root of the data's volume over the automatic unit distance, the box
// diagonal / 60), and the mean of the opacity over the data's volume is what each unit adds.
// Without it a large or thick dataset renders as an opaque shell of its own outside.
//
// Log mapping is suggested when the positive values' own robust range spans three decades or
// more and the values are all positive or zero.

#include <warpvis/render/Scene.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace warpvis::render {

struct DisplayRange {
  double lo = 0.0, hi = 1.0;  // lo < hi always
};

struct ValueSummary {
  std::int64_t count = 0;    // finite values
  std::int64_t missing = 0;  // NaN and infinities
  double min = 0.0, max = 0.0;
  DisplayRange range;                 // the display range (see above)
  std::int64_t below = 0, above = 0;  // finite values outside it: the outliers
  double mode = 0.0;                  // centre of the fullest of 64 bins over the range
  double modeShare = 0.0;             // the fraction of the finite values' weight in that bin
  double modeWidth = 0.0;             // the bin's width
  DisplayRange positive;              // the positive values' robust range (when there are some)
  std::int64_t positiveCount = 0;
  double volume = 0.0;            // the weights' sum (the data's volume), 0 when unweighted
  std::vector<double> histogram;  // 64 bins over the range: each one's share of the weight

  bool constant() const { return count > 0 && min == max; }
  bool dominated() const { return modeShare >= kDominantShare; }
  bool suggestLog() const;
  static constexpr double kDominantShare = 0.2;
  static constexpr double kLogDecades = 3.0;
};

// Percentiles are exact on up to 2^20 values and taken on an even stride of them beyond.
// `weights`: one per value of each zone (the zones' nodeVolumes), or empty (every value 1).
ValueSummary summariseValues(std::span<const std::vector<float>> zones,
                             std::span<const std::vector<float>> weights = {});
ValueSummary summariseValues(std::span<const float> values);  // one zone, unweighted (copies it)

inline constexpr double kDefaultMaxOpacity = 0.8;
inline constexpr double kTypicalRayOpacity = 0.6;

// The opacity unit distances a typical ray crosses in the data (see above); `box` is the box of
// the zones the summary covers (an unweighted summary takes its volume for the data's).
double typicalPathUnits(const grid::Aabb& box, const ValueSummary& summary);

// The preset's colours over `range` (default: the summary's display range) and the default
// opacity for the summary's values (linear mapping) or a ramp (log mapping), scaled for rays of
// `pathUnits` unit distances (0: not scaled); NotFound for an unknown preset.
Result<TransferFunction> defaultTransfer(const ValueSummary& summary, const std::string& preset = "viridis",
                                         double maxOpacity = kDefaultMaxOpacity, Mapping mapping = Mapping::Linear,
                                         std::optional<DisplayRange> range = std::nullopt, double pathUnits = 0.0);

struct DefaultView {
  double azimuth = 30.0, elevation = 20.0;  // degrees, orbitDirection's convention
  double viewAngle = 30.0;                  // degrees
  Projection projection = Projection::Perspective;
  double fill = 0.95;  // of the view the bounding sphere fills
};

// fitCamera for `box` as DefaultView says, for an image of width × height.
Camera defaultCamera(const grid::Aabb& box, int width, int height, const DefaultView& view = {});

// The default camera and transfer function at width × height (not resolved: callers set the
// step and zones first, then resolveScene).
Scene defaultScene(const grid::Aabb& box, int width, int height, const ValueSummary& summary,
                   const DefaultView& view = {});

}  // namespace warpvis::render
