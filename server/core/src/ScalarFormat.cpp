#include <warpvis/core/ScalarFormat.h>

namespace warpvis {

const char* toString(ScalarFormat f) {
  switch (f) {
    case ScalarFormat::Unorm8: return "unorm8";
    case ScalarFormat::Unorm16: return "unorm16";
    case ScalarFormat::Float32: return "float32";
  }
  return "?";
}

Result<ScalarFormat> parseScalarFormat(const std::string& text) {
  for (ScalarFormat f : {ScalarFormat::Unorm8, ScalarFormat::Unorm16, ScalarFormat::Float32}) {
    if (text == toString(f)) return f;
  }
  return makeError(ErrorCode::InvalidArgument, "scalar format '" + text + "' is not unorm8, unorm16 or float32");
}

std::size_t bytesPerValue(ScalarFormat f) {
  return f == ScalarFormat::Unorm8 ? 1 : (f == ScalarFormat::Unorm16 ? 2 : 4);
}

}  // namespace warpvis
