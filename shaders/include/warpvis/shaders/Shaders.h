#pragma once
// The GLSL sources of shaders/, compiled into the binary so the daemon runs from any folder.

#include <warpvis/core/EmbeddedFile.h>
#include <warpvis/core/Result.h>

#include <span>
#include <string>
#include <string_view>

namespace warpvis::shaders {

std::span<const EmbeddedFile> embeddedFiles();

struct Source {
  std::string name;  // "shaders/<file>", as shown in compile errors
  std::string text;
};

// The source of shaders/<file>, or NotFound naming the file.
Result<Source> load(std::string_view file);

}  // namespace warpvis::shaders
