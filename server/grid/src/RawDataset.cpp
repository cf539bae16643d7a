#include <warpvis/grid/RawDataset.h>

#include "JsonFile.h"

#include <nlohmann/json.hpp>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <limits>
#include <sys/mman.h>
#include <unistd.h>
#include <utility>

namespace warpvis::grid {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

Error bad(const fs::path& file, const std::string& what) {
  return makeError(ErrorCode::BadData, file.string() + ": " + what);
}

size_t dtypeSize(DType t) {
  return t == DType::Float32 ? 4 : 8;
}

Result<DType> parseDtype(const json& j, const std::string& where) {
  const std::string s = j.value("dtype", "float32");
  if (s == "float32") return DType::Float32;
  if (s == "float64") return DType::Float64;
  return makeError(ErrorCode::BadData, where + ": dtype '" + s + "' is not float32 or float64");
}

Result<Endian> parseEndian(const json& j, const std::string& where) {
  const std::string s = j.value("endian", "little");
  if (s == "little") return Endian::Little;
  if (s == "big") return Endian::Big;
  return makeError(ErrorCode::BadData, where + ": endian '" + s + "' is not little or big");
}

// A file name from the descriptor must stay inside its folder (no absolute paths, no "..").
Result<void> checkRelative(const std::string& name, const std::string& where) {
  const fs::path p(name);
  if (name.empty() || p.is_absolute())
    return makeError(ErrorCode::BadData, where + ": file '" + name + "' must be a relative path");
  for (const auto& part : p) {
    if (part == "..") return makeError(ErrorCode::BadData, where + ": file '" + name + "' leaves the dataset folder");
  }
  return {};
}

// Reads exactly `count` values of `dtype`/`endian` from `path` as doubles.
Result<std::vector<double>> readArray(const fs::path& path, DType dtype, Endian endian, std::int64_t count,
                                      std::int64_t maxBytes) {
  const auto bytes = static_cast<std::int64_t>(dtypeSize(dtype)) * count;
  if (count < 0 || bytes > maxBytes) {
    return makeError(ErrorCode::LimitExceeded, path.string() + ": " + std::to_string(bytes) +
                                                   " bytes exceed the per-array limit of " + std::to_string(maxBytes));
  }
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return makeError(ErrorCode::NotFound, path.string() + ": cannot read (" + ec.message() + ")");
  if (static_cast<std::int64_t>(size) != bytes) {
    return bad(path, "holds " + std::to_string(size) + " bytes, expected " + std::to_string(bytes) + " (" +
                         std::to_string(count) + " values of " + (dtype == DType::Float32 ? "float32" : "float64") +
                         ")");
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> raw(static_cast<size_t>(bytes));
  if (!in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(bytes))) {
    return bad(path, "short read");
  }
  const bool swap = (endian == Endian::Little) != (std::endian::native == std::endian::little);
  std::vector<double> out(static_cast<size_t>(count));
  const size_t w = dtypeSize(dtype);
  for (size_t n = 0; n < out.size(); ++n) {
    unsigned char b[8];
    std::memcpy(b, raw.data() + n * w, w);
    if (swap) {
      for (size_t a = 0; a < w / 2; ++a) std::swap(b[a], b[w - 1 - a]);
    }
    if (dtype == DType::Float32) {
      float f;
      std::memcpy(&f, b, 4);
      out[n] = static_cast<double>(f);
    } else {
      std::memcpy(&out[n], b, 8);
    }
  }
  return out;
}

const char* toString(DType t) {
  return t == DType::Float32 ? "float32" : "float64";
}

template <class T>
Result<void> writeLittle(const fs::path& path, const T* data, size_t count) {
  static_assert(std::endian::native == std::endian::little, "writer assumes a little-endian host");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(count * sizeof(T)));
  if (!out) return makeError(ErrorCode::Internal, path.string() + ": write failed");
  return {};
}

}  // namespace

Result<RawDataset> RawDataset::open(const fs::path& descriptor, ReadLimits limits) {
  auto parsed = detail::readJsonFile(descriptor);
  if (!parsed) return parsed.error();
  const json& j = *parsed;
  RawDataset ds;
  ds.mFolder = descriptor.parent_path();
  ds.mLimits = limits;
  try {
    if (j.value("format", "") != "warpvis-raw") return bad(descriptor, "\"format\" must be \"warpvis-raw\"");
    if (j.value("version", 0) != 1) return bad(descriptor, "\"version\" must be 1");
    ds.mDesc.name = j.value("name", descriptor.stem().string());
    if (!j.contains("zones") || !j["zones"].is_array() || j["zones"].empty()) {
      return bad(descriptor, "\"zones\" must be a non-empty array");
    }
    for (size_t z = 0; z < j["zones"].size(); ++z) {
      const json& jz = j["zones"][z];
      const std::string where = descriptor.string() + ": zones[" + std::to_string(z) + "]";
      RawZoneDesc zd;
      zd.name = jz.value("name", "zone" + std::to_string(z));
      const json& dims = jz.at("dims");
      if (!dims.is_array() || dims.size() != 3)
        return makeError(ErrorCode::BadData, where + ": \"dims\" must be [ni, nj, nk]");
      zd.dims = {dims[0].get<std::int64_t>(), dims[1].get<std::int64_t>(), dims[2].get<std::int64_t>()};
      if (auto ok = validateDims(zd.dims, 24, std::numeric_limits<std::int64_t>::max(), where); !ok) return ok.error();
      const json& jc = jz.at("coordinates");
      zd.coordinates.file = jc.at("file").get<std::string>();
      if (auto ok = checkRelative(zd.coordinates.file, where); !ok) return ok.error();
      auto dt = parseDtype(jc, where);
      if (!dt) return dt.error();
      auto en = parseEndian(jc, where);
      if (!en) return en.error();
      zd.coordinates.dtype = *dt;
      zd.coordinates.endian = *en;
      const std::string layout = jc.value("layout", "interleaved");
      if (layout == "interleaved") {
        zd.layout = CoordLayout::Interleaved;
      } else if (layout == "planar") {
        zd.layout = CoordLayout::Planar;
      } else {
        return makeError(ErrorCode::BadData, where + ": layout '" + layout + "' is not interleaved or planar");
      }
      ds.mDesc.zones.push_back(std::move(zd));
    }
    for (size_t f = 0; f < j.value("fields", json::array()).size(); ++f) {
      const json& jf = j["fields"][f];
      const std::string where = descriptor.string() + ": fields[" + std::to_string(f) + "]";
      RawFieldDesc fd;
      fd.name = jf.at("name").get<std::string>();
      auto dt = parseDtype(jf, where);
      if (!dt) return dt.error();
      auto en = parseEndian(jf, where);
      if (!en) return en.error();
      fd.dtype = *dt;
      fd.endian = *en;
      const json& steps = jf.at("steps");
      for (size_t s = 0; s < steps.size(); ++s) {
        const std::string swhere = where + ".steps[" + std::to_string(s) + "]";
        RawStepDesc sd;
        sd.time = steps[s].at("time").get<double>();
        if (!std::isfinite(sd.time)) return makeError(ErrorCode::BadData, swhere + ": time is not finite");
        if (!fd.steps.empty() && !(sd.time > fd.steps.back().time)) {
          return makeError(ErrorCode::BadData, swhere + ": times must increase (" + std::to_string(sd.time) +
                                                   " follows " + std::to_string(fd.steps.back().time) + ")");
        }
        sd.files = steps[s].at("files").get<std::vector<std::string>>();
        if (sd.files.size() != ds.mDesc.zones.size()) {
          return makeError(ErrorCode::BadData, swhere + ": names " + std::to_string(sd.files.size()) + " files for " +
                                                   std::to_string(ds.mDesc.zones.size()) + " zones");
        }
        for (const std::string& file : sd.files) {
          if (auto ok = checkRelative(file, swhere); !ok) return ok.error();
        }
        fd.steps.push_back(std::move(sd));
      }
      ds.mDesc.fields.push_back(std::move(fd));
    }
  } catch (const json::exception& e) {
    // Missing keys and wrong JSON types: nlohmann's message names the key or type.
    return bad(descriptor, std::string("malformed descriptor: ") + e.what());
  }
  return ds;
}

Result<Zone> RawDataset::readZone(size_t zone) const {
  if (zone >= mDesc.zones.size()) {
    return makeError(ErrorCode::InvalidArgument, "zone " + std::to_string(zone) + " does not exist (dataset has " +
                                                     std::to_string(mDesc.zones.size()) + ")");
  }
  const RawZoneDesc& zd = mDesc.zones[zone];
  const fs::path path = mFolder / zd.coordinates.file;
  if (auto ok = checkFile(mLimits.guard, path); !ok) return ok.error();
  auto values =
      readArray(path, zd.coordinates.dtype, zd.coordinates.endian, 3 * zd.dims.nodes(), mLimits.maxBytesPerArray);
  if (!values) return values.error();
  const auto n = static_cast<size_t>(zd.dims.nodes());
  std::vector<glm::dvec3> coords(n);
  const std::vector<double>& v = *values;
  for (size_t i = 0; i < n; ++i) {
    coords[i] = zd.layout == CoordLayout::Interleaved ? glm::dvec3(v[3 * i], v[3 * i + 1], v[3 * i + 2])
                                                      : glm::dvec3(v[i], v[n + i], v[2 * n + i]);
  }
  auto z = Zone::create(zd.name, zd.dims, std::move(coords));
  if (!z) return makeError(z.error().code, path.string() + ": " + z.error().message);
  return z;
}

Result<std::vector<float>> RawDataset::readStep(size_t field, size_t step, size_t zone) const {
  if (field >= mDesc.fields.size() || zone >= mDesc.zones.size() || step >= mDesc.fields[field].steps.size()) {
    return makeError(ErrorCode::InvalidArgument, "field " + std::to_string(field) + ", step " + std::to_string(step) +
                                                     ", zone " + std::to_string(zone) + " is out of range");
  }
  const RawFieldDesc& fd = mDesc.fields[field];
  const fs::path path = mFolder / fd.steps[step].files[zone];
  if (auto ok = checkFile(mLimits.guard, path); !ok) return ok.error();
  auto values = readArray(path, fd.dtype, fd.endian, mDesc.zones[zone].dims.nodes(), mLimits.maxBytesPerArray);
  if (!values) return values.error();
  std::vector<float> out(values->size());
  constexpr double kMax = static_cast<double>(std::numeric_limits<float>::max());
  for (size_t i = 0; i < out.size(); ++i) {
    const double v = (*values)[i];
    if (std::isfinite(v) && std::abs(v) > kMax) {
      return bad(path, "value " + std::to_string(v) + " at index " + std::to_string(i) + " is outside float32 range");
    }
    out[i] = static_cast<float>(v);
  }
  return out;
}

MappedFloats::MappedFloats(MappedFloats&& o) noexcept
    : mData(std::exchange(o.mData, nullptr)), mBytes(std::exchange(o.mBytes, 0)), mCount(std::exchange(o.mCount, 0)) {}

MappedFloats& MappedFloats::operator=(MappedFloats&& o) noexcept {
  if (this != &o) {
    MappedFloats dying(std::move(*this));
    mData = std::exchange(o.mData, nullptr);
    mBytes = std::exchange(o.mBytes, 0);
    mCount = std::exchange(o.mCount, 0);
  }
  return *this;
}

MappedFloats::~MappedFloats() {
  if (mData != nullptr) munmap(mData, mBytes);
}

Result<MappedFloats> RawDataset::mapStep(size_t field, size_t step, size_t zone) const {
  if (field >= mDesc.fields.size() || zone >= mDesc.zones.size() || step >= mDesc.fields[field].steps.size()) {
    return makeError(ErrorCode::InvalidArgument, "field " + std::to_string(field) + ", step " + std::to_string(step) +
                                                     ", zone " + std::to_string(zone) + " is out of range");
  }
  const RawFieldDesc& fd = mDesc.fields[field];
  const fs::path path = mFolder / fd.steps[step].files[zone];
  if (auto ok = checkFile(mLimits.guard, path); !ok) return ok.error();
  const bool native = (fd.endian == Endian::Little) == (std::endian::native == std::endian::little);
  if (fd.dtype != DType::Float32 || !native) {
    return makeError(ErrorCode::InvalidArgument, path.string() + ": " + toString(fd.dtype) + " " +
                                                     (fd.endian == Endian::Little ? "little" : "big") +
                                                     "-endian values cannot be used in place; use readStep");
  }
  const auto count = static_cast<std::size_t>(mDesc.zones[zone].dims.nodes());
  const std::size_t bytes = count * sizeof(float);
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return makeError(ErrorCode::NotFound, path.string() + ": cannot read (" + ec.message() + ")");
  if (size != bytes) {
    return bad(path, "holds " + std::to_string(size) + " bytes, expected " + std::to_string(bytes) + " (" +
                         std::to_string(count) + " values of float32)");
  }
  const int fd0 = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd0 < 0) return makeError(ErrorCode::NotFound, path.string() + ": cannot open (" + std::strerror(errno) + ")");
  void* data = mmap(nullptr, bytes, PROT_READ, MAP_PRIVATE, fd0, 0);
  ::close(fd0);  // the mapping keeps the file's pages
  if (data == MAP_FAILED)
    return makeError(ErrorCode::Internal, path.string() + ": mmap failed (" + std::strerror(errno) + ")");
  MappedFloats m;
  m.mData = data;
  m.mBytes = bytes;
  m.mCount = count;
  return m;
}

Result<void> writeRawDataset(const fs::path& descriptor, const std::string& name, const std::vector<Zone>& zones,
                             const std::vector<std::string>& fieldNames, const std::vector<double>& times,
                             const std::vector<std::vector<std::vector<std::vector<float>>>>& steps) {
  const fs::path folder = descriptor.parent_path();
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return makeError(ErrorCode::Internal, folder.string() + ": cannot create (" + ec.message() + ")");
  json j;
  j["format"] = "warpvis-raw";
  j["version"] = 1;
  j["name"] = name;
  j["zones"] = json::array();
  for (const Zone& z : zones) {
    const std::string file = z.name() + ".xyz.f64";
    if (auto ok = writeLittle(folder / file, &z.coords()[0].x, 3 * z.coords().size()); !ok) return ok;
    j["zones"].push_back(
        {{"name", z.name()},
         {"dims", {z.dims().ni, z.dims().nj, z.dims().nk}},
         {"coordinates",
          {{"file", file}, {"dtype", toString(DType::Float64)}, {"endian", "little"}, {"layout", "interleaved"}}}});
  }
  j["fields"] = json::array();
  for (size_t f = 0; f < fieldNames.size(); ++f) {
    json jf = {{"name", fieldNames[f]}, {"dtype", "float32"}, {"endian", "little"}, {"steps", json::array()}};
    for (size_t s = 0; s < times.size(); ++s) {
      json files = json::array();
      for (size_t z = 0; z < zones.size(); ++z) {
        char file[256];
        std::snprintf(file, sizeof file, "%s.%05zu.%s.f32", fieldNames[f].c_str(), s, zones[z].name().c_str());
        const std::vector<float>& values = steps.at(f).at(s).at(z);
        if (values.size() != zones[z].coords().size()) {
          return makeError(ErrorCode::InvalidArgument, "field '" + fieldNames[f] + "' step " + std::to_string(s) +
                                                           " has " + std::to_string(values.size()) + " values for " +
                                                           std::to_string(zones[z].coords().size()) + " nodes");
        }
        if (auto ok = writeLittle(folder / file, values.data(), values.size()); !ok) return ok;
        files.push_back(file);
      }
      jf["steps"].push_back({{"time", times[s]}, {"files", files}});
    }
    j["fields"].push_back(std::move(jf));
  }
  // Write the descriptor last and atomically: a reader never sees one whose arrays are missing.
  const fs::path tmp = descriptor.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << j.dump(2) << '\n';
    if (!out) return makeError(ErrorCode::Internal, tmp.string() + ": write failed");
  }
  fs::rename(tmp, descriptor, ec);
  if (ec) return makeError(ErrorCode::Internal, descriptor.string() + ": rename failed (" + ec.message() + ")");
  return {};
}

}  // namespace warpvis::grid
