#include <warpvis/image/Compare.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

namespace warpvis::image {
namespace {

std::string sizeText(const Image& image) {
  return std::to_string(image.width) + "x" + std::to_string(image.height);
}

bool wellFormed(const Image& image) {
  return image.width >= 0 && image.height >= 0 &&
         image.rgba.size() == static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4;
}

}  // namespace

Result<Comparison> compareImages(const Image& a, const Image& b) {
  return compareImages(a, b, nullptr);
}

Result<Comparison> compareImages(const Image& a, const Image& b, const std::vector<std::uint8_t>* mask) {
  if (a.width != b.width || a.height != b.height) {
    return makeError(ErrorCode::InvalidArgument,
                     "image sizes differ: " + sizeText(a) + " and " + sizeText(b) + " (width x height)");
  }
  for (const Image* image : {&a, &b}) {
    if (!wellFormed(*image)) {
      return makeError(
          ErrorCode::InvalidArgument,
          "image " + sizeText(*image) + " holds " + std::to_string(image->rgba.size()) + " bytes, not width*height*4");
    }
  }
  const std::size_t count = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
  if (mask != nullptr && mask->size() != count) {
    return makeError(ErrorCode::InvalidArgument, "mask holds " + std::to_string(mask->size()) +
                                                     " bytes, not one per pixel of the " + sizeText(a) + " images");
  }
  // Integer sums are exact: at most 3 · 2^28 · 255^2 < 2^63 for the largest PNG we read.
  std::int64_t sumSquared = 0, sumAbs = 0, differing = 0, pixels = 0;
  int maxError = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (mask != nullptr && (*mask)[i] == 0) continue;
    ++pixels;
    bool differs = false;
    for (std::size_t c = 0; c < 3; ++c) {
      const int d = std::abs(int{a.rgba[4 * i + c]} - int{b.rgba[4 * i + c]});
      sumSquared += d * d;
      sumAbs += d;
      if (d > maxError) maxError = d;
      differs = differs || d != 0;
    }
    if (differs) ++differing;
  }
  Comparison r;
  r.pixels = pixels;
  r.pixelsDiffering = differing;
  r.maxError = maxError;
  const double samples = 3.0 * static_cast<double>(pixels);
  r.rmse = pixels == 0 ? 0.0 : std::sqrt(static_cast<double>(sumSquared) / samples);
  r.meanAbsError = pixels == 0 ? 0.0 : static_cast<double>(sumAbs) / samples;
  r.psnr = sumSquared == 0 ? std::numeric_limits<double>::infinity() : 20.0 * std::log10(255.0 / r.rmse);
  return r;
}

Image differenceImage(const Image& a, const Image& b, double gain) {
  if (a.width != b.width || a.height != b.height || !wellFormed(a) || !wellFormed(b)) return Image{};
  Image out = Image::blank(a.width, a.height);
  for (std::size_t i = 0; i < out.rgba.size(); i += 4) {
    for (std::size_t c = 0; c < 3; ++c) {
      const double d = std::abs(int{a.rgba[i + c]} - int{b.rgba[i + c]}) * gain + 0.5;
      // Written so that a NaN gain gives 0 rather than an undefined conversion.
      out.rgba[i + c] = static_cast<std::uint8_t>(d > 0.0 ? std::min(d, 255.0) : 0.0);
    }
    out.rgba[i + 3] = 255;
  }
  return out;
}

}  // namespace warpvis::image
