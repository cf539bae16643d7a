#pragma once
// Encoding rendered frames for the wire: JPEG (libjpeg-turbo's TurboJPEG) or PNG (lossless, for
// tests and exact downloads). Frames are opaque (the renderer has composited them over the
// background), so JPEG drops alpha; PNG keeps it. Video (H.264, VP9) is a stream with state:
// Video.h; its options live here, beside the still formats, as one set of quality settings.
//
// Every function here is thread-safe: each thread that encodes or decodes JPEG lazily creates
// its own TurboJPEG handle (a tjhandle holds per-image state and must not be shared), freed when
// the thread exits.

#include <warpvis/core/ImageEncoding.h>
#include <warpvis/core/Result.h>
#include <warpvis/image/Image.h>

#include <cstdint>
#include <optional>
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

// Constant quality of a video stream, lower is better: libx264's CRF (0..51) or libvpx's
// (0..63). The default sits where both codecs keep a rendered volume's gradients free of
// visible banding (bench/VideoBench.cpp).
inline constexpr int kMaxCrfH264 = 51;
inline constexpr int kMaxCrfVp9 = 63;
inline constexpr int kMaxBitrateKbps = 200000;

// A video stream's rate control, and the still that replaces its last frame once frames stop
// (video artefacts never stay on screen).
struct VideoOptions {
  int bitrateKbps = 0;  // target bitrate (kbit/s at the nominal kVideoFps); 0: constant quality `crf`
  int crf = 26;
  std::optional<ImageEncoding> still = ImageEncoding::Jpeg;  // Jpeg or Png; nullopt: no still
  int stillQuality = 90;                                     // the still's JPEG quality
  bool operator==(const VideoOptions&) const = default;
};

struct EncodeOptions {
  ImageEncoding format = ImageEncoding::Jpeg;
  int quality = 80;                             // JPEG quality, kMinQuality..kMaxQuality; ignored for PNG
  Subsampling subsampling = Subsampling::S420;  // JPEG only
  VideoOptions video = {};                      // H.264 and VP9 only
  bool operator==(const EncodeOptions&) const = default;
};

// The options a video stream's still is encoded with (JPEG at video.stillQuality, 4:4:4, or
// PNG); nullopt when the options are not video or ask for no still.
std::optional<EncodeOptions> stillOptions(const EncodeOptions& options);

// InvalidArgument whose message names the field and its range ("quality 0 is outside 1..100").
Result<void> validate(const EncodeOptions& options);

struct Encoded {
  ImageEncoding format = ImageEncoding::Jpeg;
  std::vector<std::uint8_t> bytes;
  double seconds = 0.0;  // wall time of the encoding alone (not of validation or queueing)
  int width = 0, height = 0;
  bool keyframe = false;  // video: the packet decodes without the stream's earlier ones
};

// InvalidArgument when `image` has a side < 1 or its rgba does not hold width*height*4 bytes.
Result<void> checkImage(const image::Image& image);

// Encodes `image` as the options say. InvalidArgument for bad options, a video format (a stream:
// VideoStream encodes those) or an image whose rgba does not hold width*height*4 bytes or has a
// side < 1; LimitExceeded beyond kMaxJpegSide for JPEG; Internal when the library fails.
Result<Encoded> encode(const image::Image& image, const EncodeOptions& options);

// Decodes a JPEG to RGBA8 (alpha 255), for tests and the C++ client. BadData for bytes that are
// not a complete JPEG (garbage, truncated: libjpeg's warnings count as errors here, so a
// half-received frame is never shown as if whole); LimitExceeded beyond kMaxJpegSide /
// kMaxJpegPixels, checked from the header before the pixels are allocated.
Result<image::Image> decodeJpeg(std::span<const std::uint8_t> bytes);

}  // namespace warpvis::encode
