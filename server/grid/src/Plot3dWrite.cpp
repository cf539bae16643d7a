#include <warpvis/grid/Plot3dWrite.h>

#include <nlohmann/json.hpp>

#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>

namespace warpvis::grid::plot3d {
namespace {

namespace fs = std::filesystem;
static_assert(std::endian::native == std::endian::little, "the writers emit the host's little-endian bytes");

class Out {
 public:
  explicit Out(const fs::path& path) : mPath(path), mFile(path, std::ios::binary | std::ios::trunc) {}
  void ints(std::initializer_list<std::int64_t> values) {
    for (std::int64_t v : values) {
      const auto i = static_cast<std::int32_t>(v);
      mFile.write(reinterpret_cast<const char*>(&i), sizeof i);
    }
  }
  template <typename T>
  void reals(std::span<const T> values) {
    std::vector<double> d(values.begin(), values.end());
    mFile.write(reinterpret_cast<const char*>(d.data()), static_cast<std::streamsize>(d.size() * sizeof(double)));
  }
  Result<void> finish() {
    mFile.close();
    if (!mFile) return makeError(ErrorCode::Unavailable, mPath.string() + ": could not be written");
    return {};
  }
  bool opened() const { return mFile.is_open(); }

 private:
  fs::path mPath;
  std::ofstream mFile;
};

Result<Out*> open(Out& out, const fs::path& path) {
  if (!out.opened()) return makeError(ErrorCode::Unavailable, path.string() + ": cannot be created");
  return &out;
}

Result<void> checkZones(const fs::path& path, std::span<const Zone> zones) {
  if (zones.empty()) return makeError(ErrorCode::InvalidArgument, path.string() + ": no zone to write");
  for (const Zone& z : zones) {
    const Dims& d = z.dims();
    if (d.ni > INT32_MAX || d.nj > INT32_MAX || d.nk > INT32_MAX) {
      return makeError(ErrorCode::InvalidArgument, path.string() + ": zone '" + z.name() + "' " + d.toString() +
                                                       " does not fit PLOT3D's 32-bit dims");
    }
  }
  return {};
}

}  // namespace

Result<void> writeGrid(const fs::path& path, std::span<const Zone> zones) {
  if (auto ok = checkZones(path, zones); !ok) return ok.error();
  Out out(path);
  if (auto ok = open(out, path); !ok) return ok.error();
  if (zones.size() > 1) out.ints({static_cast<std::int64_t>(zones.size())});
  for (const Zone& z : zones) out.ints({z.dims().ni, z.dims().nj, z.dims().nk});
  for (const Zone& z : zones) {
    std::vector<double> axis(z.coords().size());
    for (int a = 0; a < 3; ++a) {
      for (std::size_t n = 0; n < axis.size(); ++n) axis[n] = z.coords()[n][a];
      out.reals(std::span<const double>(axis));
    }
  }
  return out.finish();
}

Result<void> writeFunction(const fs::path& path, std::span<const Zone> zones,
                           const std::vector<std::vector<std::vector<float>>>& variables) {
  if (auto ok = checkZones(path, zones); !ok) return ok.error();
  if (variables.size() != zones.size() || variables.front().empty()) {
    return makeError(ErrorCode::InvalidArgument, path.string() + ": " + std::to_string(variables.size()) +
                                                     " blocks of variables for " + std::to_string(zones.size()) +
                                                     " zone(s); each needs one or more variables");
  }
  for (std::size_t b = 0; b < zones.size(); ++b) {
    if (variables[b].size() != variables.front().size()) {
      return makeError(ErrorCode::InvalidArgument, path.string() + ": block " + std::to_string(b) + " has " +
                                                       std::to_string(variables[b].size()) + " variables, block 0 " +
                                                       std::to_string(variables.front().size()));
    }
    for (const auto& v : variables[b]) {
      if (static_cast<std::int64_t>(v.size()) != zones[b].dims().nodes()) {
        return makeError(ErrorCode::InvalidArgument, path.string() + ": block " + std::to_string(b) + " has " +
                                                         std::to_string(v.size()) + " values for " +
                                                         std::to_string(zones[b].dims().nodes()) + " nodes");
      }
    }
  }
  Out out(path);
  if (auto ok = open(out, path); !ok) return ok.error();
  if (zones.size() > 1) out.ints({static_cast<std::int64_t>(zones.size())});
  for (std::size_t b = 0; b < zones.size(); ++b) {
    const Dims& d = zones[b].dims();
    out.ints({d.ni, d.nj, d.nk, static_cast<std::int64_t>(variables[b].size())});
  }
  for (const auto& block : variables)
    for (const auto& v : block) out.reals(std::span<const float>(v));
  return out.finish();
}

Result<void> writeMeta(const fs::path& path, const std::vector<MetaEntry>& steps) {
  if (steps.empty()) return makeError(ErrorCode::InvalidArgument, path.string() + ": no step to write");
  nlohmann::json files = nlohmann::json::array();
  for (std::size_t s = 0; s < steps.size(); ++s) {
    if (s > 0 && !(steps[s].time > steps[s - 1].time)) {
      return makeError(ErrorCode::InvalidArgument,
                       path.string() + ": step " + std::to_string(s) + "'s time does not exceed the previous one's");
    }
    nlohmann::json e{{"time", steps[s].time}, {"xyz", steps[s].grid.generic_string()}};
    if (steps[s].function) e["function"] = steps[s].function->generic_string();
    files.push_back(std::move(e));
  }
  const nlohmann::json j{{"auto-detect-format", false},  {"format", "binary"}, {"language", "C"},
                         {"byte-order", "little"},       {"precision", 64},    {"blanking", false},
                         {"filenames", std::move(files)}};
  std::ofstream out(path, std::ios::trunc);
  out << j.dump(2) << "\n";
  out.close();
  if (!out) return makeError(ErrorCode::Unavailable, path.string() + ": could not be written");
  return {};
}

}  // namespace warpvis::grid::plot3d
