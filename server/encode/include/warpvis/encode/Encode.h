#pragma once
// Encoding rendered frames for the wire: JPEG (libjpeg-turbo's TurboJPEG) or PNG (lossless, for
// tests and exact downloads). Frames are opaque (the renderer has composited them over the
// background), so JPEG drops alpha; PNG keeps it.
//
// Every function here is thread-safe: each thread that encodes or decodes JPEG lazily creates
// its own TurboJPEG handle (a tjhandle holds per-image state and must not be shared), freed when
// the thread exits.

#include <warpvis/core/ImageEncoding.h>
#include <warpvis/core/Result.h>
#include <warpvis/image/Image.h>

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace warpvis::encode {

// Chroma subsampling of a JPEG: full (4:4:4), half horizontally (4:2:2), half both ways (4:2:0),
// or no chroma at all (greyscale: R = G = B after decoding).
enum class Subsampling { S444, S422, S420, Gray };

const char* toString(Subsampling subsampling);  // "444", "422", "420", "gray"
// "444", "422", "420" or "gray"; InvalidArgument naming the accepted values otherwise.
Result<Subsampling> parseSubsampling(std::string_view text);

inline constexpr int kMinQuality = 1;
inline constexpr int kMaxQuality = 100;
// JPEG's headers hold 16-bit sizes; larger frames are refused before any allocation.
inline constexpr int kMaxJpegSide = 65535;
// Largest image decodeJpeg accepts (2^28 pixels = 1 GiB of RGBA8), as image::kMaxPngPixels.
inline constexpr std::int64_t kMaxJpegPixels = std::int64_t{1} << 28;

struct EncodeOptions {
  ImageEncoding format = ImageEncoding::Jpeg;
  int quality = 80;                             // JPEG quality, kMinQuality..kMaxQuality; ignored for PNG
  Subsampling subsampling = Subsampling::S420;  // JPEG only
  bool operator==(const EncodeOptions&) const = default;
};

// InvalidArgument whose message names the field and its range ("quality 0 is outside 1..100").
Result<void> validate(const EncodeOptions& options);

struct Encoded {
  ImageEncoding format = ImageEncoding::Jpeg;
  std::vector<std::uint8_t> bytes;
  double seconds = 0.0;  // wall time of the encoding alone (not of validation or queueing)
  int width = 0, height = 0;
};

// Encodes `image` as the options say. InvalidArgument for bad options or an image whose rgba does
// not hold width*height*4 bytes or has a side < 1; LimitExceeded beyond kMaxJpegSide for JPEG;
// Internal when the library fails.
Result<Encoded> encode(const image::Image& image, const EncodeOptions& options);

// Decodes a JPEG to RGBA8 (alpha 255), for tests and the C++ client. BadData for bytes that are
// not a complete JPEG (garbage, truncated: libjpeg's warnings count as errors here, so a
// half-received frame is never shown as if whole); LimitExceeded beyond kMaxJpegSide /
// kMaxJpegPixels, checked from the header before the pixels are allocated.
Result<image::Image> decodeJpeg(std::span<const std::uint8_t> bytes);

}  // namespace warpvis::encode
