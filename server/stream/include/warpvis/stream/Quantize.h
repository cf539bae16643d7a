#pragma once
// A time step turned into the bytes the scalar texture takes, with what the conversion cost.
//
// Formats: Float32 (the values as read), Unorm16 and Unorm8 (the paper's 8-bit quantisation).
// A quantised code c stands for value = lo + (hi - lo) · (c - first) / levels, with
// first = 1 when code 0 marks NaN and 0 otherwise, levels = 2^bits - 1 - first. Rounding to the
// nearest code keeps a value in [lo, hi] within half a step, bound = (hi - lo) / (2 · levels).
//
// NaN convention: a step (zone) that holds NaN reserves code 0 for it (`nanCode`); the renderer
// then compiles SCALAR_MISSING, which treats a sample whose filter footprint touches a code-0
// texel as missing — what a NaN texel does to a float texture's filtered value. Steps without
// NaN use every code. Infinities are not NaN: +inf takes the top code and -inf the first (the
// transfer function is constant beyond its ends, as for float); they and finite values outside
// [lo, hi] are counted as `clamped`, and only finite values enter the error statistics.
//
// Ranges: PerStep uses the step's own finite min and max (the best precision, but the same value
// maps to different codes in different steps); Global uses one range for the whole series,
// given or found by scanGlobalRange (one read of every step: the cost of a full pass over the
// data before playback; give the range when it is known). The transfer function's range is
// independent of either: the renderer folds the decode into the table mapping.

#include <warpvis/core/Result.h>
#include <warpvis/core/ScalarFormat.h>
#include <warpvis/grid/CurvilinearGrid.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace warpvis::stream {

enum class RangeMode { Global, PerStep };
const char* toString(RangeMode m);  // "global", "per-step"
Result<RangeMode> parseRangeMode(const std::string& text);

struct ValueRange {
  double lo = 0.0, hi = 0.0;
};

// Finite min and max (0, 0 when there is no finite value).
ValueRange finiteRange(std::span<const float> values);

struct QuantizationError {
  double maxAbs = 0.0;  // field units, over finite values
  double rms = 0.0;
  double bound = 0.0;  // half a quantisation step: (hi - lo) / (2 · levels); 0 for float
  std::int64_t nanCount = 0;
  std::int64_t clamped = 0;  // infinities and finite values outside [lo, hi]
};

// One step of one or more zones. The zones' texels follow one another in `bytes`, converted
// with one range (their codes mean the same values in every zone, as one multi-zone volume
// needs); `offsets` says where each zone's texels start.
struct PreparedStep {
  std::size_t step = 0;
  std::vector<std::size_t> zones;    // the source's zones, in order
  std::vector<std::size_t> offsets;  // first texel of each zone, then the total: zones.size() + 1
  double time = 0.0;
  ScalarFormat format = ScalarFormat::Float32;
  std::vector<std::byte> bytes;  // one texel per node, i fastest, in the format's host layout
  double lo = 0.0, hi = 0.0;     // the values codes first and 2^bits - 1 stand for (float: the finite range)
  bool nanCode = false;          // quantised: code 0 marks NaN
  QuantizationError error;
  // Lagrangian series: each zone's own grid this step (empty when the grid is fixed).
  std::vector<std::shared_ptr<const grid::Zone>> grids;
  double readSeconds = 0.0, prepareSeconds = 0.0;

  std::size_t values() const { return bytes.size() / bytesPerValue(format); }
  // The texels of the k-th zone of `zones` (k < zones.size()).
  std::span<const std::byte> zoneBytes(std::size_t k) const;
  // Float32 steps: the k-th zone's values as read.
  std::span<const float> zoneValues(std::size_t k) const;
  // What this step occupies in memory (the prefetcher's budget unit).
  std::size_t footprint() const;
  // Value of node i as the renderer will see it (NaN for the NaN code).
  double decode(std::size_t i) const;
  // value = scale · t + bias for the texel t in [0, 1] a unorm texture returns (float: 1, 0).
  double decodeScale() const;
  double decodeBias() const;
};

// Converts one step. `range` is used for the quantised formats (PerStep callers pass
// finiteRange(values)); hi < lo is an error, hi == lo maps everything to one code.
Result<PreparedStep> prepareStep(std::span<const float> values, ScalarFormat format, ValueRange range);

}  // namespace warpvis::stream
