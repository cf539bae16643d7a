#pragma once
// Reading a JSON descriptor file, shared by the warpvis-raw and VTK .p3d readers: a missing file
// is NotFound, unparsable text is BadData naming the file and the parser's position.

#include <warpvis/core/Result.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace warpvis::grid::detail {

inline Result<nlohmann::json> readJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return makeError(ErrorCode::NotFound, path.string() + ": cannot open the descriptor");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    // Not only parse_error: a number out of range (1e999) throws out_of_range, which ended the
    // process (found by the reader fuzzer).
    return makeError(ErrorCode::BadData, path.string() + ": not valid JSON: " + e.what());
  }
}

}  // namespace warpvis::grid::detail
