#include <warpvis/dataset/Dataset.h>

#include "Sources.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <system_error>

namespace warpvis::dataset {

namespace fs = std::filesystem;

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string joined(const std::vector<FieldInfo>& fields) {
  std::string out;
  for (const FieldInfo& f : fields) out += (out.empty() ? "" : ", ") + f.name;
  return out.empty() ? "(none)" : out;
}

// The coordinates as scalars: lets a grid without fields be rendered (coloured by position).
class GeometryDataset final : public Dataset {
 public:
  GeometryDataset(std::string name, GridFormat format, std::vector<grid::Zone> zones, std::vector<double> times,
                  std::vector<std::string> notes)
      : Dataset(contents(std::move(name), format, std::move(zones), std::move(times), std::move(notes))) {}

  Result<std::vector<float>> readScalars(std::size_t field, std::size_t step, std::size_t zone) const override {
    if (auto ok = checkIndices(field, step, zone); !ok) return ok.error();
    const auto& coords = zones()[zone].coords();
    std::vector<double> axis(coords.size());
    for (std::size_t n = 0; n < coords.size(); ++n) axis[n] = coords[n][static_cast<glm::length_t>(field)];
    return detail::toFloats(axis, "zone '" + zones()[zone].name() + "' coordinate " + fields()[field].name);
  }

 private:
  static Contents contents(std::string name, GridFormat format, std::vector<grid::Zone> zones,
                           std::vector<double> times, std::vector<std::string> notes) {
    Contents c{std::move(name), format, std::move(zones), {{"x"}, {"y"}, {"z"}}, {}, std::move(notes), {}};
    if (times.empty()) times.push_back(0.0);
    for (double t : times) c.steps.push_back({t});
    c.notes.push_back("no fields in the file: the node coordinates are offered as fields x, y, z");
    return c;
  }
};

}  // namespace

GridFormat classifyGridFile(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".cgns" || endsWith(file.filename().string(), ".cgns.gz")) return GridFormat::Cgns;
  if (ext == ".vts" || ext == ".pvd" || ext == ".vtm") return GridFormat::Vtk;
  if (ext == ".json") return GridFormat::Raw;
  if (ext == ".p3d") return GridFormat::Plot3dMeta;
  return GridFormat::Plot3d;
}

const char* toString(GridFormat format) {
  switch (format) {
    case GridFormat::Raw: return "warpvis-raw";
    case GridFormat::Vtk: return "VTK";
    case GridFormat::Cgns: return "CGNS";
    case GridFormat::Plot3dMeta: return "PLOT3D descriptor";
    case GridFormat::Plot3d: return "PLOT3D";
  }
  return "?";
}

Dataset::Dataset(Contents contents)
    : mName(std::move(contents.name)),
      mFormat(contents.format),
      mZones(std::move(contents.zones)),
      mFields(std::move(contents.fields)),
      mSteps(std::move(contents.steps)),
      mNotes(std::move(contents.notes)),
      mStepGrids(std::move(contents.stepGrids)) {
  for (std::size_t g : mStepGrids) mGenerations = std::max(mGenerations, g + 1);
  if (mGenerations == 1) mStepGrids.clear();
}

Result<std::vector<grid::Zone>> Dataset::readGridFiles(std::size_t generation) const {
  return makeError(ErrorCode::Internal, "dataset '" + mName + "' has no grid generation " + std::to_string(generation));
}

Result<std::vector<grid::Zone>> Dataset::readGrid(std::size_t generation) const {
  if (generation >= mGenerations) {
    return makeError(ErrorCode::InvalidArgument, "dataset '" + mName + "': grid generation " +
                                                     std::to_string(generation) + " is out of range (it has " +
                                                     std::to_string(mGenerations) + ")");
  }
  if (generation == 0) return mZones;
  auto zones = readGridFiles(generation);
  if (!zones) return zones.error();
  if (zones->size() != mZones.size()) {
    return makeError(ErrorCode::BadData, "dataset '" + mName + "': grid generation " + std::to_string(generation) +
                                             " has " + std::to_string(zones->size()) + " zone(s), the first grid " +
                                             std::to_string(mZones.size()) + "; a moving grid keeps its zones");
  }
  for (std::size_t z = 0; z < zones->size(); ++z) {
    if ((*zones)[z].dims() != mZones[z].dims()) {
      return makeError(ErrorCode::BadData, "dataset '" + mName + "': grid generation " + std::to_string(generation) +
                                               " zone " + std::to_string(z) + " is " + (*zones)[z].dims().toString() +
                                               ", the first grid's " + mZones[z].dims().toString() +
                                               "; a moving grid keeps its dims");
    }
  }
  return zones;
}

Dataset::~Dataset() = default;

Result<std::size_t> Dataset::fieldIndex(const std::string& name) const {
  for (std::size_t f = 0; f < mFields.size(); ++f) {
    if (mFields[f].name == name) return f;
  }
  return makeError(ErrorCode::NotFound,
                   "dataset '" + mName + "' has no field '" + name + "'; available: " + joined(mFields));
}

Result<void> Dataset::checkIndices(std::size_t field, std::size_t step, std::size_t zone) const {
  auto outOfRange = [this](const char* what, std::size_t index, std::size_t count) {
    return makeError(ErrorCode::InvalidArgument, "dataset '" + mName + "': " + what + " " + std::to_string(index) +
                                                     " is out of range (it has " + std::to_string(count) + ")");
  };
  if (field >= mFields.size()) return outOfRange("field", field, mFields.size());
  if (step >= mSteps.size()) return outOfRange("step", step, mSteps.size());
  if (zone >= mZones.size()) return outOfRange("zone", zone, mZones.size());
  return {};
}

Result<std::unique_ptr<Dataset>> openDataset(const fs::path& path, const OpenOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    return makeError(ErrorCode::NotFound, path.string() + ": no such file");
  }
  const GridFormat format = classifyGridFile(path);
  if ((options.q || options.function) && format != GridFormat::Plot3d) {
    return makeError(ErrorCode::InvalidArgument, path.string() + " is a " + toString(format) +
                                                     " file, which names its own fields: a PLOT3D Q or function file "
                                                     "goes with a bare PLOT3D grid only");
  }
  if (!options.pieces.empty() && format != GridFormat::Vtk) {
    return makeError(ErrorCode::InvalidArgument,
                     path.string() + " is a " + toString(format) + " file: more pieces go with a VTK .vts only");
  }
  Result<std::unique_ptr<Dataset>> opened = [&]() -> Result<std::unique_ptr<Dataset>> {
    switch (format) {
      case GridFormat::Raw: return detail::openRaw(path, options);
      case GridFormat::Vtk: return detail::openVtk(path, options);
      case GridFormat::Cgns: return detail::openCgns(path, options);
      case GridFormat::Plot3dMeta: return detail::openPlot3dMeta(path, options);
      case GridFormat::Plot3d: return detail::openPlot3d(path, options);
    }
    return makeError(ErrorCode::Internal, "unknown format");
  }();
  if (!opened) return opened;
  // fieldIndex answers with the first match: two fields of one name would hide the second.
  std::set<std::string> seen;
  for (const FieldInfo& f : (*opened)->fields()) {
    if (!seen.insert(f.name).second) {
      return makeError(ErrorCode::BadData, path.string() + ": two fields are called '" + f.name + "'");
    }
  }
  return opened;
}

namespace detail {

std::string datasetName(const fs::path& path) {
  const fs::path file = path.extension() == ".gz" ? path.stem() : path.filename();
  return file.stem().string();
}

Result<std::vector<float>> toFloats(std::span<const double> values, const std::string& what) {
  std::vector<float> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    out[i] = static_cast<float>(values[i]);
    if (std::isinf(out[i]) && std::isfinite(values[i])) {
      return makeError(ErrorCode::BadData, what + ": value " + std::to_string(values[i]) + " at node " +
                                               std::to_string(i) + " is outside float32 range");
    }
  }
  return out;
}

std::unique_ptr<Dataset> makeGeometryDataset(std::string name, GridFormat format, std::vector<grid::Zone> zones,
                                             std::vector<double> times, std::vector<std::string> notes) {
  return std::make_unique<GeometryDataset>(std::move(name), format, std::move(zones), std::move(times),
                                           std::move(notes));
}

}  // namespace detail

}  // namespace warpvis::dataset
