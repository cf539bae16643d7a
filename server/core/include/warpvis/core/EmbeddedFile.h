#pragma once
// A file compiled into the binary (shaders, web client), see cmake/WarpvisEmbed.cmake.

#include <optional>
#include <span>
#include <string_view>

namespace warpvis {

struct EmbeddedFile {
  std::string_view path;  // relative to the folder it was embedded from, '/'-separated
  std::string_view data;
};

inline std::optional<std::string_view> findEmbedded(std::span<const EmbeddedFile> files, std::string_view path) {
  for (const EmbeddedFile& f : files) {
    if (f.path == path) return f.data;
  }
  return std::nullopt;
}

}  // namespace warpvis
