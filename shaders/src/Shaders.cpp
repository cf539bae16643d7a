#include <warpvis/shaders/Shaders.h>

namespace warpvis::shaders {

Result<Source> load(std::string_view file) {
  if (auto text = findEmbedded(embeddedFiles(), file)) {
    return Source{"shaders/" + std::string(file), std::string(*text)};
  }
  return makeError(ErrorCode::NotFound, "no shader named 'shaders/" + std::string(file) + "' is built in");
}

}  // namespace warpvis::shaders
