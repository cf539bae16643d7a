#include <warpvis/core/ImageEncoding.h>

namespace warpvis {

const char* toString(ImageEncoding e) {
  switch (e) {  // no default: -Wswitch names a new enumerator here
    case ImageEncoding::Jpeg: return "jpeg";
    case ImageEncoding::Png: return "png";
    case ImageEncoding::H264: return "h264";
    case ImageEncoding::Vp9: return "vp9";
  }
  return "jpeg";
}

std::optional<ImageEncoding> parseImageEncoding(std::string_view text) {
  for (ImageEncoding e : {ImageEncoding::Jpeg, ImageEncoding::Png, ImageEncoding::H264, ImageEncoding::Vp9}) {
    if (text == toString(e)) return e;
  }
  return std::nullopt;
}

}  // namespace warpvis
