#include <warpvis/core/ImageEncoding.h>

namespace warpvis {

const char* toString(ImageEncoding e) {
  return e == ImageEncoding::Png ? "png" : "jpeg";
}

}  // namespace warpvis
