#pragma once
// How a rendered frame is compressed: JPEG (lossy, the interactive default), PNG (lossless), or
// a video stream (H.264 or VP9: each frame a packet that needs the stream's earlier frames to
// decode). One enum for the encoder (encode::EncodeOptions) and the wire (the frame header's
// byte 24, whose values these are: they must not change).

#include <cstdint>
#include <optional>
#include <string_view>

namespace warpvis {

enum class ImageEncoding : std::uint8_t { Jpeg = 0, Png = 1, H264 = 2, Vp9 = 3 };
const char* toString(ImageEncoding e);  // "jpeg", "png", "h264", "vp9"
// The encoding named by toString's text; nullopt for any other text.
std::optional<ImageEncoding> parseImageEncoding(std::string_view text);
// A video stream's packet, not a picture of its own.
constexpr bool isVideo(ImageEncoding e) {
  return e == ImageEncoding::H264 || e == ImageEncoding::Vp9;
}

}  // namespace warpvis
