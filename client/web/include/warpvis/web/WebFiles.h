#pragma once
// The browser client's files (client/web), embedded for the daemon's static-file route.

#include <warpvis/core/EmbeddedFile.h>

#include <span>

namespace warpvis::web {

std::span<const EmbeddedFile> embeddedFiles();

}  // namespace warpvis::web
