#include <warpvis/core/Environment.h>

#include <cstdlib>

namespace warpvis::env {

std::optional<std::string> get(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return std::nullopt;
  return std::string(v);
}

std::filesystem::path dataRoot(const std::filesystem::path& fallback) {
  if (auto v = get("WARPVIS_DATA")) return *v;
  return fallback;
}

}  // namespace warpvis::env
