#include <warpvis/stream/Quantize.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

namespace warpvis::stream {

const char* toString(RangeMode m) {
  return m == RangeMode::Global ? "global" : "per-step";
}

Result<RangeMode> parseRangeMode(const std::string& text) {
  if (text == "global") return RangeMode::Global;
  if (text == "per-step") return RangeMode::PerStep;
  return makeError(ErrorCode::InvalidArgument, "range mode '" + text + "' is not global or per-step");
}

ValueRange finiteRange(std::span<const float> values) {
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  for (float v : values) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (lo > hi) return {};
  return {double(lo), double(hi)};
}

namespace {

std::uint32_t maxCode(ScalarFormat f) {
  return f == ScalarFormat::Unorm8 ? 255u : 65535u;
}

template <class Code>
void quantize(std::span<const float> values, ValueRange range, bool nanCode, std::vector<std::byte>& out,
              QuantizationError& err) {
  const std::uint32_t top = sizeof(Code) == 1 ? 255u : 65535u;
  const std::uint32_t first = nanCode ? 1u : 0u;
  const double levels = double(top - first);
  const double width = range.hi - range.lo;
  const double toCode = width > 0.0 ? levels / width : 0.0;
  const double toValue = levels > 0.0 ? width / levels : 0.0;
  out.resize(values.size() * sizeof(Code));
  auto* codes = reinterpret_cast<Code*>(out.data());  // std::byte storage of Code-sized texels
  double sq = 0.0, maxAbs = 0.0;
  std::int64_t finite = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const float v = values[i];
    if (std::isnan(v)) {
      codes[i] = 0;
      ++err.nanCount;
      continue;
    }
    const double x = double(v);
    const double c = std::clamp((x - range.lo) * toCode, 0.0, levels);
    if (!(x >= range.lo && x <= range.hi)) ++err.clamped;
    const auto code = static_cast<std::uint32_t>(std::lround(c));
    codes[i] = static_cast<Code>(code + first);
    if (std::isfinite(v)) {
      const double e = std::abs(range.lo + double(code) * toValue - x);
      maxAbs = std::max(maxAbs, e);
      sq += e * e;
      ++finite;
    }
  }
  err.maxAbs = maxAbs;
  err.rms = finite > 0 ? std::sqrt(sq / double(finite)) : 0.0;
  err.bound = levels > 0.0 ? width / (2.0 * levels) : 0.0;
}

}  // namespace

Result<PreparedStep> prepareStep(std::span<const float> values, ScalarFormat format, ValueRange range) {
  const auto t0 = std::chrono::steady_clock::now();
  PreparedStep p;
  p.format = format;
  p.zones = {0};  // one zone unless the caller says which zones the values hold
  p.offsets = {0, values.size()};
  if (format == ScalarFormat::Float32) {
    p.bytes.resize(values.size_bytes());
    if (!values.empty()) std::memcpy(p.bytes.data(), values.data(), values.size_bytes());
    const ValueRange r = finiteRange(values);
    p.lo = r.lo;
    p.hi = r.hi;
    for (float v : values) p.error.nanCount += std::isnan(v) ? 1 : 0;
  } else {
    if (!(std::isfinite(range.lo) && std::isfinite(range.hi)) || range.hi < range.lo) {
      return makeError(ErrorCode::InvalidArgument, "quantisation range [" + std::to_string(range.lo) + ", " +
                                                       std::to_string(range.hi) + "] is not a finite interval");
    }
    p.lo = range.lo;
    p.hi = range.hi;
    p.nanCode = std::any_of(values.begin(), values.end(), [](float v) { return std::isnan(v); });
    if (format == ScalarFormat::Unorm8) {
      quantize<std::uint8_t>(values, range, p.nanCode, p.bytes, p.error);
    } else {
      quantize<std::uint16_t>(values, range, p.nanCode, p.bytes, p.error);
    }
  }
  p.prepareSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

std::size_t PreparedStep::footprint() const {
  std::size_t gridBytes = 0;
  for (const auto& g : grids) gridBytes += g ? g->coords().size() * sizeof(glm::dvec3) : 0;
  return bytes.size() + gridBytes;
}

std::span<const std::byte> PreparedStep::zoneBytes(std::size_t k) const {
  const std::size_t b = bytesPerValue(format);
  return std::span<const std::byte>(bytes).subspan(offsets[k] * b, (offsets[k + 1] - offsets[k]) * b);
}

std::span<const float> PreparedStep::zoneValues(std::size_t k) const {
  const std::span<const std::byte> z = zoneBytes(k);
  // Float32 bytes are the floats as read (vector storage is aligned for any scalar type).
  return {reinterpret_cast<const float*>(z.data()), z.size() / sizeof(float)};
}

double PreparedStep::decodeScale() const {
  if (format == ScalarFormat::Float32) return 1.0;
  const double top = double(maxCode(format));
  const double levels = top - (nanCode ? 1.0 : 0.0);
  return (hi - lo) * top / levels;
}

double PreparedStep::decodeBias() const {
  if (format == ScalarFormat::Float32) return 0.0;
  const double levels = double(maxCode(format)) - (nanCode ? 1.0 : 0.0);
  return lo - (nanCode ? (hi - lo) / levels : 0.0);
}

double PreparedStep::decode(std::size_t i) const {
  std::uint32_t code = 0;
  switch (format) {
    case ScalarFormat::Float32: {
      float v = 0.0f;
      std::memcpy(&v, bytes.data() + i * 4, 4);
      return double(v);
    }
    case ScalarFormat::Unorm8: code = std::to_integer<std::uint32_t>(bytes[i]); break;
    case ScalarFormat::Unorm16: {
      std::uint16_t c = 0;
      std::memcpy(&c, bytes.data() + i * 2, 2);
      code = c;
      break;
    }
  }
  if (nanCode && code == 0) return std::numeric_limits<double>::quiet_NaN();
  return decodeScale() * (double(code) / double(maxCode(format))) + decodeBias();
}

}  // namespace warpvis::stream
