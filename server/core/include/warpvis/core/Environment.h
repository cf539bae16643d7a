#pragma once
// Reading settings from the environment in one place, so every override is easy to find.

#include <filesystem>
#include <optional>
#include <string>

namespace warpvis::env {

// The variable's value, or nullopt when it is unset or empty.
std::optional<std::string> get(const char* name);

// Folder of the real datasets used by tests and benchmarks: $WARPVIS_DATA, else `fallback`.
std::filesystem::path dataRoot(const std::filesystem::path& fallback);

}  // namespace warpvis::env
