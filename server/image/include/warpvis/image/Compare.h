#pragma once
// Comparison of two images of one size, for regression tests of rendered frames. Every measure
// is over the R, G and B channels only: alpha is ignored, because frames are composited on an
// opaque background and a renderer's alpha output is not part of what a viewer sees. Values are
// in 0..255 units.

#include <warpvis/core/Result.h>
#include <warpvis/image/Image.h>

#include <cstdint>
#include <vector>

namespace warpvis::image {

struct Comparison {
  double rmse = 0.0;                 // sqrt(mean over pixels and RGB channels of (a - b)^2)
  double psnr = 0.0;                 // 20·log10(255 / rmse) dB; +infinity when the images are identical
  int maxError = 0;                  // largest |a - b| of any RGB channel
  std::int64_t pixelsDiffering = 0;  // pixels with any RGB channel different
  std::int64_t pixels = 0;           // pixels compared (all, or those the mask selects)
  double meanAbsError = 0.0;         // mean over pixels and RGB channels of |a - b|
};

// Compares a and b; InvalidArgument when their sizes differ (the message names both) or an
// image's rgba does not hold width*height*4 bytes.
Result<Comparison> compareImages(const Image& a, const Image& b);

// As above, counting only the pixels whose mask byte (width*height, row 0 at the top) is not 0.
// A null mask selects every pixel; a mask selecting none gives pixels 0 and identical measures.
Result<Comparison> compareImages(const Image& a, const Image& b, const std::vector<std::uint8_t>* mask);

// Per pixel and RGB channel, round(|a - b| · gain) clamped to 0..255; alpha 255. A gain above 1
// makes small differences visible. a and b must have one size (compareImages checks it): an
// empty image is returned otherwise.
Image differenceImage(const Image& a, const Image& b, double gain = 1.0);

}  // namespace warpvis::image
