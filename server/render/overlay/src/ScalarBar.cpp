#include <warpvis/render/ScalarBar.h>

#include "Glyphs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace warpvis::render {

std::vector<double> scalarBarTicks(double lo, double hi, Mapping mapping, int count) {
  std::vector<double> out;
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) return out;
  // As JavaScript's Number(v.toPrecision(12)): 0.1 × 3 is 0.3.
  const auto rounded = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.12g", v);
    return std::strtod(b, nullptr);
  };
  if (mapping == Mapping::Log && lo > 0.0) {
    const int d0 = static_cast<int>(std::floor(std::log10(lo))), d1 = static_cast<int>(std::ceil(std::log10(hi)));
    const std::vector<double> multiples = d1 - d0 <= 2 ? std::vector<double>{1, 2, 5} : std::vector<double>{1};
    for (int d = d0; d <= d1; ++d)
      for (double m : multiples) {
        const double v = m * std::pow(10.0, d);
        if (v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12)) out.push_back(rounded(v));
      }
    return out;
  }
  const double raw = (hi - lo) / std::max(count, 1);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * power;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * power >= raw) {
      step = m * power;
      break;
    }
  }
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) out.push_back(rounded(k * step));
  return out;
}

std::string formatTickValue(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "NaN" : (v > 0 ? "Infinity" : "-Infinity");
  if (v == 0.0) return "0";
  char b[32];
  const double a = std::abs(v);
  if (a >= 1e5 || a < 1e-3) {
    // JavaScript's toExponential(3): one digit, three decimals, an unpadded exponent.
    std::snprintf(b, sizeof b, "%.3e", v);
    std::string s = b;
    const auto e = s.find('e');
    std::string mant = s.substr(0, e), exp = s.substr(e + 1);
    const char sign = exp[0];
    exp = exp.substr(1);
    while (exp.size() > 1 && exp[0] == '0') exp.erase(0, 1);
    return mant + "e" + (sign == '-' ? "-" : "+") + exp;
  }
  std::snprintf(b, sizeof b, "%.5g", v);  // toPrecision(5), trailing zeros dropped as Number() does
  return b;
}

Result<ScalarBarLayout> drawScalarBar(image::Image& image, const TransferFunction& tf, const std::string& title) {
  const int W = image.width, H = image.height;
  if (H < 64 || W < 48) {
    return makeError(ErrorCode::InvalidArgument, "scalar bar: the image (" + std::to_string(W) + "×" +
                                                     std::to_string(H) + ") is too small for one (at least 48×64)");
  }
  const double lo = tf.lo(), hi = tf.hi();
  // Sizes from the height (the browser's bar is 11 px text on a few hundred pixels).
  const int font = std::clamp(static_cast<int>(std::lround(0.03 * H)), 9, 64);
  const int pad = std::max(3, font / 2), barW = std::max(6, font);
  ScalarBarLayout l;
  std::vector<ScalarBarLayout::Tick> ticks;
  // The widest label decides the box's width.
  int labelW = 0;
  const std::vector<double> round = scalarBarTicks(lo, hi, tf.mapping);
  std::vector<double> values{lo, hi};
  values.insert(values.end(), round.begin(), round.end());
  for (double v : values) {
    auto w = detail::textWidth(formatTickValue(v), font);
    if (!w) return w.error();
    labelW = std::max(labelW, *w);
  }
  auto titleW = detail::textWidth(title, font);
  if (!titleW) return titleW.error();
  l.boxWidth = std::min(W / 2, std::max(*titleW, labelW + pad + barW) + 2 * pad);
  l.boxHeight = std::min(H - 2 * pad, static_cast<int>(0.6 * H));
  l.boxX = W - l.boxWidth - pad;
  l.boxY = pad;
  l.barWidth = barW;
  l.barX = l.boxX + l.boxWidth - pad - barW;
  l.barTop = l.boxY + pad + 2 * font;
  l.barBottom = l.boxY + l.boxHeight - pad - font / 2;
  if (l.barBottom - l.barTop < 2 * font) {
    return makeError(ErrorCode::InvalidArgument, "scalar bar: the image is too small for its text");
  }
  // The box: 45 % black over the frame.
  for (int y = l.boxY; y < l.boxY + l.boxHeight; ++y)
    for (int x = std::max(l.boxX, 0); x < l.boxX + l.boxWidth; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(std::lround(p[c] * 0.55));
    }
  // The colours: row r at the value its position stands for (in log10 under log mapping).
  const bool log = tf.mapping == Mapping::Log && lo > 0.0;
  const double mlo = log ? std::log10(lo) : lo, mhi = log ? std::log10(hi) : hi;
  const auto valueAt = [&](double u) { return log ? std::pow(10.0, mlo + u * (mhi - mlo)) : mlo + u * (mhi - mlo); };
  const auto rowOf = [&](double v) {
    const double m = log ? std::log10(v) : v;
    const double u = mhi > mlo ? (m - mlo) / (mhi - mlo) : 0.0;
    return static_cast<int>(std::lround(l.barBottom - u * (l.barBottom - l.barTop)));
  };
  for (int y = l.barTop; y <= l.barBottom; ++y) {
    const double u = double(l.barBottom - y) / double(l.barBottom - l.barTop);
    const glm::dvec4 c = evaluate(tf, valueAt(u));
    for (int x = l.barX; x < l.barX + barW; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      for (int ch = 0; ch < 3; ++ch) p[ch] = image::toUnorm8(std::clamp(c[ch], 0.0, 1.0));
    }
  }
  // The title, then the ends and the round values far enough from them to be read.
  if (auto ok =
          detail::drawText(image, title, l.boxX + l.boxWidth - pad, l.boxY + pad + font, font, detail::Align::Right);
      !ok) {
    return ok.error();
  }
  const auto mark = [&](double v) -> Result<void> {
    const int y = rowOf(v);
    for (int x = l.barX - font / 3; x < l.barX; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      p[0] = p[1] = p[2] = 255;
    }
    if (auto ok =
            detail::drawText(image, formatTickValue(v), l.barX - font / 2, y + font / 3, font, detail::Align::Right);
        !ok) {
      return ok.error();
    }
    ticks.push_back({v, formatTickValue(v), y});
    return {};
  };
  if (auto ok = mark(hi); !ok) return ok.error();
  if (auto ok = mark(lo); !ok) return ok.error();
  for (double v : round) {
    const int y = rowOf(v);
    if (std::abs(y - rowOf(lo)) > 1.2 * font && std::abs(y - rowOf(hi)) > 1.2 * font) {
      if (auto ok = mark(v); !ok) return ok.error();
    }
  }
  std::sort(ticks.begin(), ticks.end(), [](const auto& a, const auto& b) { return a.value < b.value; });
  l.ticks = std::move(ticks);
  return l;
}

}  // namespace warpvis::render
