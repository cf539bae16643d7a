#include <warpvis/grid/Plot3dMeta.h>

#include "JsonFile.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>

namespace warpvis::grid::plot3d {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Error bad(const fs::path& file, const std::string& what) {
  return makeError(ErrorCode::BadData, file.string() + ": " + what);
}

Result<fs::path> resolve(const fs::path& descriptor, const json& entry, const char* key, size_t index) {
  const std::string where = "filenames[" + std::to_string(index) + "]." + key;
  if (!entry[key].is_string()) return bad(descriptor, where + " must be a string");
  const fs::path rel(entry[key].get<std::string>());
  if (rel.empty() || rel.is_absolute() || std::find(rel.begin(), rel.end(), "..") != rel.end()) {
    return bad(descriptor, where + " '" + rel.string() + "' must be a relative path inside the descriptor's folder");
  }
  const fs::path full = descriptor.parent_path() / rel;
  if (!fs::exists(full)) {
    return makeError(ErrorCode::NotFound, descriptor.string() + ": " + where + " names '" + rel.string() +
                                              "', which does not exist in " + descriptor.parent_path().string());
  }
  return full;
}

}  // namespace

Result<MetaFile> readMeta(const fs::path& path) {
  auto parsed = detail::readJsonFile(path);
  if (!parsed) return parsed.error();
  const json& j = *parsed;
  if (!j.is_object()) return bad(path, "the descriptor must be a JSON object");
  MetaFile meta;
  try {
    if (j.value("2D", false)) return bad(path, "\"2D\": true describes 2D data; warpvis renders 3D volumes only");
    if (!j.value("auto-detect-format", false)) {
      FormatHints& h = meta.options.hints;
      if (j.contains("byte-order")) {
        const std::string order = j["byte-order"].get<std::string>();
        if (order != "big" && order != "little")
          return bad(path, "\"byte-order\" '" + order + "' is not big or little");
        h.bigEndian = order == "big";
      }
      if (j.contains("precision")) {
        const int bits = j["precision"].get<int>();
        if (bits != 32 && bits != 64) return bad(path, "\"precision\" " + std::to_string(bits) + " is not 32 or 64");
        h.realBytes = bits / 8;
      }
      if (j.contains("multi-grid")) h.multiBlock = j["multi-grid"].get<bool>();
      if (j.contains("blanking")) h.iblank = j["blanking"].get<bool>();
      const std::string format = j.value("format", "binary");
      const std::string language = j.value("language", "C");
      if (format == "ascii") {
        h.encoding = Encoding::Ascii;
      } else if (format == "binary") {
        if (language == "C" || language == "c") {
          h.encoding = Encoding::CBinary;
        } else if (language == "fortran" || language == "Fortran") {
          h.encoding = Encoding::Fortran;
        } else {
          return bad(path, "\"language\" '" + language + "' is not C or fortran");
        }
      } else {
        return bad(path, "\"format\" '" + format + "' is not binary or ascii");
      }
    }
    if (j.contains("R")) meta.gas.gasConstant = j["R"].get<double>();
    if (j.contains("gamma")) meta.gas.gamma = j["gamma"].get<double>();
    if (!(meta.gas.gasConstant > 0.0) || !(meta.gas.gamma > 1.0)) return bad(path, "need R > 0 and gamma > 1");
    if (!j.contains("filenames") || !j["filenames"].is_array() || j["filenames"].empty()) {
      return bad(path, "\"filenames\" must be a non-empty array");
    }
    for (size_t i = 0; i < j["filenames"].size(); ++i) {
      const json& e = j["filenames"][i];
      MetaStep step;
      step.time = e.value("time", 0.0);
      if (!e.contains("xyz")) return bad(path, "filenames[" + std::to_string(i) + "] has no \"xyz\" grid file");
      auto grid = resolve(path, e, "xyz", i);
      if (!grid) return grid.error();
      step.grid = *grid;
      for (const char* key : {"q", "function"}) {
        if (!e.contains(key)) continue;
        auto f = resolve(path, e, key, i);
        if (!f) return f.error();
        (std::string(key) == "q" ? step.solution : step.function) = *f;
      }
      meta.steps.push_back(std::move(step));
    }
  } catch (const json::exception& e) {
    return bad(path, std::string("malformed descriptor: ") + e.what());
  }
  std::stable_sort(meta.steps.begin(), meta.steps.end(),
                   [](const MetaStep& a, const MetaStep& b) { return a.time < b.time; });
  for (size_t i = 1; i < meta.steps.size(); ++i) {
    if (!(meta.steps[i].time > meta.steps[i - 1].time)) {
      return bad(path, "two steps share time " + std::to_string(meta.steps[i].time));
    }
  }
  return meta;
}

}  // namespace warpvis::grid::plot3d
