// VTK XML: one .vts piece (one zone, one step; more pieces through OpenOptions::pieces), a .vtm
// multiblock whose .vts leaves are the zones of one step, or a .pvd collection whose distinct
// times are the steps and whose parts at the first time are the zones.

#include <warpvis/grid/Vtk.h>

#include "Sources.h"

#include <cmath>
#include <sstream>

namespace warpvis::dataset::detail {
namespace {

namespace fs = std::filesystem;
namespace vtk = grid::vtk;

// A point array as a field: scalars by name, several components by the magnitude.
struct FieldSource {
  std::string name;  // the array's
  int components = 1;
  bool operator==(const FieldSource&) const = default;
};

std::string fieldName(const FieldSource& f) {
  return f.components == 1 ? f.name : f.name + "_magnitude";
}

std::vector<FieldSource> fieldsOf(const vtk::StructuredGrid& g) {
  std::vector<FieldSource> out;
  for (const vtk::PointArray& a : g.pointData) out.push_back({a.name, a.components});
  return out;
}

std::string describe(const std::vector<FieldSource>& fields) {
  std::string out;
  for (const FieldSource& f : fields)
    out += (out.empty() ? "" : ", ") + f.name + "(" + std::to_string(f.components) + ")";
  return out.empty() ? "no point arrays" : out;
}

class VtkSource final : public Dataset {
 public:
  // files[step][zone]: the piece of each zone at each step, with the step times.
  static Result<std::unique_ptr<Dataset>> open(const fs::path& path, std::vector<double> times,
                                               std::vector<std::vector<fs::path>> files, const vtk::Options& options) {
    Contents c;
    c.name = datasetName(path);
    c.format = GridFormat::Vtk;
    std::vector<vtk::StructuredGrid> first;
    for (const fs::path& piece : files.front()) {
      auto g = vtk::readVts(piece, options);
      if (!g) return g.error();
      first.push_back(std::move(*g));
    }
    const std::vector<FieldSource> sources = fieldsOf(first.front());
    for (std::size_t z = 0; z < first.size(); ++z) {
      if (fieldsOf(first[z]) != sources) {
        return makeError(ErrorCode::BadData, files.front()[z].string() + " has " + describe(fieldsOf(first[z])) + ", " +
                                                 files.front()[0].string() + " " + describe(sources) +
                                                 "; every zone must have the same point arrays");
      }
    }
    // Every later piece is read once here, so that a series that does not fit together is
    // refused when it is opened rather than part-way through playing it. A step whose pieces
    // move their points starts a grid generation (a moving grid); its first step's pieces are
    // what readGrid reads again.
    std::vector<std::vector<glm::dvec3>> previous;
    for (const vtk::StructuredGrid& g : first) previous.push_back(g.zone.coords());
    std::vector<std::size_t> generationStart{0};  // the first step of each generation
    c.stepGrids.push_back(0);
    for (std::size_t s = 1; s < files.size(); ++s) {
      if (files[s].size() != first.size()) {
        std::ostringstream msg;
        msg << path.string() << ": time " << times[s] << " has " << files[s].size() << " part(s), time " << times[0]
            << " " << first.size() << "; every step must have the same parts";
        return makeError(ErrorCode::BadData, msg.str());
      }
      bool moved = false;
      for (std::size_t z = 0; z < files[s].size(); ++z) {
        auto g = vtk::readVts(files[s][z], options);
        if (!g) return g.error();
        if (auto ok = matches(*g, first[z], files[s][z], files.front()[z], sources); !ok) return ok.error();
        if (g->zone.coords() != previous[z]) {
          moved = true;
          previous[z] = g->zone.coords();
        }
      }
      if (moved) generationStart.push_back(s);
      c.stepGrids.push_back(generationStart.size() - 1);
    }
    if (generationStart.size() > 1) {
      c.notes.push_back("a moving grid: the points change " + std::to_string(generationStart.size() - 1) +
                        " time(s) over " + std::to_string(files.size()) + " steps; each step is shown on its own grid");
    }
    for (vtk::StructuredGrid& g : first) c.zones.push_back(std::move(g.zone));
    if (sources.empty()) {
      if (generationStart.size() > 1) {
        return makeError(ErrorCode::InvalidArgument, path.string() +
                                                         ": the pieces move their points but have no point arrays: "
                                                         "a moving grid needs a field to show");
      }
      return makeGeometryDataset(std::move(c.name), c.format, std::move(c.zones), std::move(times), std::move(c.notes));
    }
    for (const FieldSource& f : sources) c.fields.push_back({fieldName(f)});
    for (double t : times) c.steps.push_back({t});
    std::vector<std::vector<vtk::PointArray>> arrays;
    for (vtk::StructuredGrid& g : first) arrays.push_back(std::move(g.pointData));
    return std::unique_ptr<Dataset>(
        new VtkSource(std::move(c), std::move(files), options, std::move(arrays), std::move(generationStart)));
  }

  Result<std::vector<float>> readScalars(std::size_t field, std::size_t step, std::size_t zone) const override {
    if (auto ok = checkIndices(field, step, zone); !ok) return ok.error();
    const std::string what = mFiles[step][zone].string() + ": " + fields()[field].name;
    if (step == 0) return valuesOf(mFirst[zone][field], what);
    auto g = vtk::readVts(mFiles[step][zone], mOptions);
    if (!g) return g.error();
    // The file may have changed since open checked it.
    if (g->zone.dims() != zones()[zone].dims() || field >= g->pointData.size() ||
        g->pointData[field].name != mFirst[zone][field].name ||
        g->pointData[field].components != mFirst[zone][field].components) {
      return makeError(ErrorCode::BadData, mFiles[step][zone].string() + " no longer matches the dataset opened");
    }
    return valuesOf(g->pointData[field], what);
  }

 protected:
  Result<std::vector<grid::Zone>> readGridFiles(std::size_t generation) const override {
    std::vector<grid::Zone> out;
    for (const fs::path& piece : mFiles[mGenerationStart[generation]]) {
      auto g = vtk::readVts(piece, mOptions);
      if (!g) return g.error();
      out.push_back(std::move(g->zone));
    }
    return out;
  }

 private:
  VtkSource(Contents c, std::vector<std::vector<fs::path>> files, vtk::Options options,
            std::vector<std::vector<vtk::PointArray>> first, std::vector<std::size_t> generationStart)
      : Dataset(std::move(c)),
        mFiles(std::move(files)),
        mOptions(options),
        mFirst(std::move(first)),
        mGenerationStart(std::move(generationStart)) {}

  static Result<void> matches(const vtk::StructuredGrid& g, const vtk::StructuredGrid& first, const fs::path& file,
                              const fs::path& firstFile, const std::vector<FieldSource>& sources) {
    if (g.zone.dims() != first.zone.dims()) {
      return makeError(ErrorCode::BadData, file.string() + " is " + g.zone.dims().toString() + ", " +
                                               firstFile.string() + " " + first.zone.dims().toString() +
                                               "; every step must have the first step's grid dims");
    }
    if (fieldsOf(g) != sources) {
      return makeError(ErrorCode::BadData, file.string() + " has " + describe(fieldsOf(g)) + ", " + firstFile.string() +
                                               " " + describe(sources) +
                                               "; every step must have the same point arrays");
    }
    return {};
  }

  static Result<std::vector<float>> valuesOf(const vtk::PointArray& a, const std::string& what) {
    if (a.components == 1) return toFloats(a.values, what);
    const auto components = static_cast<std::size_t>(a.components);
    std::vector<double> magnitude(a.values.size() / components);
    for (std::size_t n = 0; n < magnitude.size(); ++n) {
      double sq = 0.0;
      for (std::size_t k = 0; k < components; ++k) sq += a.values[n * components + k] * a.values[n * components + k];
      magnitude[n] = std::sqrt(sq);
    }
    return toFloats(magnitude, what);
  }

  std::vector<std::vector<fs::path>> mFiles;
  vtk::Options mOptions;
  // The first step's arrays, [zone][field]; later steps are re-read per call.
  std::vector<std::vector<vtk::PointArray>> mFirst;
  std::vector<std::size_t> mGenerationStart;  // per grid generation, its first step
};

}  // namespace

Result<std::unique_ptr<Dataset>> openVtk(const fs::path& path, const OpenOptions& options) {
  vtk::Options vtkOptions;
  vtkOptions.maxBytes = options.maxBytes;
  vtkOptions.guard = options.guard;
  if (path.extension() == ".vtm") {
    if (!options.pieces.empty()) {
      return makeError(ErrorCode::InvalidArgument,
                       path.string() + ": a .vtm names its own pieces; extra pieces are for a .vts");
    }
    auto pieces = vtk::readVtm(path);
    if (!pieces) return pieces.error();
    return VtkSource::open(path, {0.0}, {*pieces}, vtkOptions);
  }
  if (path.extension() != ".pvd") {
    std::vector<fs::path> zones{path};
    zones.insert(zones.end(), options.pieces.begin(), options.pieces.end());
    return VtkSource::open(path, {0.0}, {zones}, vtkOptions);
  }
  if (!options.pieces.empty()) {
    return makeError(ErrorCode::InvalidArgument,
                     path.string() + ": a .pvd names its own pieces; extra pieces are for a .vts");
  }
  auto entries = vtk::readPvd(path);
  if (!entries) return entries.error();
  // Entries come sorted by (time, part): each run of one time is a step, its parts the zones.
  std::vector<double> times;
  std::vector<std::vector<fs::path>> files;
  for (const vtk::PvdEntry& e : *entries) {
    if (times.empty() || e.time != times.back()) {
      times.push_back(e.time);
      files.emplace_back();
    }
    files.back().push_back(e.file);
  }
  return VtkSource::open(path, std::move(times), std::move(files), vtkOptions);
}

}  // namespace warpvis::dataset::detail
