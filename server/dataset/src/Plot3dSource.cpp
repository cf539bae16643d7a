// PLOT3D: a grid with a Q and/or a function file (options.q / options.function), or a VTK .p3d
// descriptor listing such files per time step, on one grid or a grid per step (a moving grid).

#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Plot3dDerived.h>
#include <warpvis/grid/Plot3dMeta.h>

#include "Sources.h"

#include <algorithm>
#include <sstream>
#include <system_error>
#include <tuple>

namespace warpvis::dataset::detail {
namespace {

namespace fs = std::filesystem;
namespace p3d = grid::plot3d;

// The files of one time step; a step has a Q file exactly when the first step has one, and the
// same for function files.
struct StepFiles {
  double time = 0.0;
  std::optional<fs::path> q, function;
  std::size_t grid = 0;  // the step's grid generation (an index of the source's grid files)
};

bool needsGeometry(p3d::Quantity q) {
  return q == p3d::Quantity::VorticityMagnitude;
}

std::string stepName(std::size_t step, double time) {
  std::ostringstream s;
  s << "step " << step << " (t = " << time << ")";
  return s.str();
}

class Plot3dSource final : public Dataset {
 public:
  // `timeFromQ`: a bare grid's step takes the Q header's time; a .p3d step has its own.
  // `gridFiles`: one per grid generation (a moving grid has several), the first step's first.
  static Result<std::unique_ptr<Dataset>> open(std::string name, GridFormat format, std::vector<fs::path> gridFiles,
                                               std::vector<StepFiles> files, const p3d::Options& options,
                                               const p3d::GasModel& gas, bool timeFromQ) {
    auto grid = p3d::readGrid(gridFiles.front(), options);
    if (!grid) return grid.error();
    Contents c;
    c.name = std::move(name);
    c.format = format;
    c.zones = std::move(grid->zones);
    const StepFiles& first = files.front();
    if (!first.q && !first.function) {
      if (gridFiles.size() > 1) {
        return makeError(ErrorCode::InvalidArgument,
                         c.name +
                             ": the steps name grids but no \"q\" or \"function\" file: a moving grid "
                             "needs a field to show");
      }
      std::vector<double> times;
      for (const StepFiles& f : files) times.push_back(f.time);
      return makeGeometryDataset(std::move(c.name), format, std::move(c.zones), std::move(times), {});
    }
    std::optional<p3d::SolutionFile> q0;
    std::optional<p3d::FunctionFile> f0;
    std::size_t functionVars = 0;
    if (first.q) {
      auto q = p3d::readSolution(*first.q, c.zones, options);
      if (!q) return q.error();
      for (p3d::Quantity quantity : p3d::allQuantities()) c.fields.push_back({p3d::toString(quantity)});
      const p3d::Freestream& fs0 = q->blocks.front().freestream;
      std::ostringstream note;
      note << first.q->filename().string() << ": freestream mach " << fs0.mach << ", alpha " << fs0.alpha << ", re "
           << fs0.reynolds << ", time " << fs0.time << " (block 0)";
      c.notes.push_back(note.str());
      if (timeFromQ) files.front().time = fs0.time;
      q0 = std::move(*q);
    }
    if (first.function) {
      auto f = p3d::readFunction(*first.function, c.zones, options);
      if (!f) return f.error();
      functionVars = f->blocks.front().variables.size();
      for (std::size_t b = 1; b < f->blocks.size(); ++b) {
        if (f->blocks[b].variables.size() != functionVars) {
          return makeError(ErrorCode::BadData, first.function->string() + ": block " + std::to_string(b) + " has " +
                                                   std::to_string(f->blocks[b].variables.size()) +
                                                   " variables, block 0 " + std::to_string(functionVars) +
                                                   "; a field needs a value in every block");
        }
      }
      for (std::size_t v = 0; v < functionVars; ++v) c.fields.push_back({"f" + std::to_string(v + 1)});
      f0 = std::move(*f);
    }
    for (const StepFiles& f : files) {
      c.steps.push_back({f.time});
      c.stepGrids.push_back(f.grid);
    }
    if (gridFiles.size() > 1) {
      c.notes.push_back("a moving grid: " + std::to_string(gridFiles.size()) + " grid files for " +
                        std::to_string(files.size()) + " steps; each step is shown on its own grid");
    }
    return std::unique_ptr<Dataset>(new Plot3dSource(std::move(c), std::move(gridFiles), std::move(files), options, gas,
                                                     std::move(q0), std::move(f0), functionVars));
  }

  Result<std::vector<float>> readScalars(std::size_t field, std::size_t step, std::size_t zone) const override {
    if (auto ok = checkIndices(field, step, zone); !ok) return ok.error();
    const grid::Zone& z = zones()[zone];
    const std::size_t quantities = mQ0 ? p3d::allQuantities().size() : 0;
    const std::string what = name() + " " + stepName(step, steps()[step].time) + " zone '" + z.name() + "' field '" +
                             fields()[field].name + "'";
    if (field < quantities) {
      std::optional<p3d::SolutionFile> later;
      if (step > 0) {
        auto q = p3d::readSolution(*mFiles[step].q, zones(), mOptions);
        if (!q) return q.error();
        later = std::move(*q);
      }
      const p3d::SolutionFile& solution = step == 0 ? *mQ0 : *later;
      const p3d::Quantity quantity = p3d::allQuantities()[field];
      // A moving grid's metrics are the step's own grid's.
      std::optional<std::vector<grid::Zone>> moved;
      if (gridGeneration(step) != 0 && needsGeometry(quantity)) {
        auto g = readGrid(gridGeneration(step));
        if (!g) return g.error();
        moved = std::move(*g);
      }
      auto values = p3d::derive(solution.blocks[zone], moved ? (*moved)[zone] : z, quantity, mGas);
      if (!values) return makeError(values.error().code, what + ": " + values.error().message);
      return toFloats(*values, what);
    }
    const std::size_t variable = field - quantities;
    std::optional<p3d::FunctionFile> later;
    if (step > 0) {
      auto f = p3d::readFunction(*mFiles[step].function, zones(), mOptions);
      if (!f) return f.error();
      if (f->blocks[zone].variables.size() != mFunctionVars) {
        return makeError(ErrorCode::BadData, mFiles[step].function->string() + ": block " + std::to_string(zone) +
                                                 " has " + std::to_string(f->blocks[zone].variables.size()) +
                                                 " variables, the first step's " + std::to_string(mFunctionVars));
      }
      later = std::move(*f);
    }
    const p3d::FunctionFile& function = step == 0 ? *mF0 : *later;
    return toFloats(function.blocks[zone].variables[variable], what);
  }

 protected:
  Result<std::vector<grid::Zone>> readGridFiles(std::size_t generation) const override {
    auto g = p3d::readGrid(mGridFiles[generation], mOptions);
    if (!g) return g.error();
    if (g->zones.size() != zones().size()) {
      return makeError(ErrorCode::BadData, mGridFiles[generation].string() + " has " + std::to_string(g->zones.size()) +
                                               " block(s), " + mGridFiles.front().filename().string() + " " +
                                               std::to_string(zones().size()) + "; a moving grid keeps its blocks");
    }
    for (std::size_t z = 0; z < g->zones.size(); ++z) {
      if (g->zones[z].dims() != zones()[z].dims()) {
        return makeError(ErrorCode::BadData, mGridFiles[generation].string() + " block " + std::to_string(z) + " is " +
                                                 g->zones[z].dims().toString() + ", " +
                                                 mGridFiles.front().filename().string() + " " +
                                                 zones()[z].dims().toString() + "; a moving grid keeps its dims");
      }
    }
    return std::move(g->zones);
  }

 private:
  Plot3dSource(Contents c, std::vector<fs::path> gridFiles, std::vector<StepFiles> files, p3d::Options options,
               p3d::GasModel gas, std::optional<p3d::SolutionFile> q0, std::optional<p3d::FunctionFile> f0,
               std::size_t functionVars)
      : Dataset(std::move(c)),
        mGridFiles(std::move(gridFiles)),
        mFiles(std::move(files)),
        mOptions(std::move(options)),
        mGas(gas),
        mQ0(std::move(q0)),
        mF0(std::move(f0)),
        mFunctionVars(functionVars) {}

  std::vector<fs::path> mGridFiles;  // per grid generation
  std::vector<StepFiles> mFiles;
  p3d::Options mOptions;
  p3d::GasModel mGas;
  // The first step stays in memory (most PLOT3D data has one step); later steps are re-read
  // per call, so a long series costs no memory beyond one step's files while it is read.
  std::optional<p3d::SolutionFile> mQ0;
  std::optional<p3d::FunctionFile> mF0;
  std::size_t mFunctionVars = 0;
};

// Hints set by the caller win over the descriptor's: the user may know better than the file.
void applyUserHints(p3d::FormatHints& hints, const p3d::FormatHints& user) {
  if (user.encoding) hints.encoding = user.encoding;
  if (user.bigEndian) hints.bigEndian = user.bigEndian;
  if (user.realBytes) hints.realBytes = user.realBytes;
  if (user.multiBlock) hints.multiBlock = user.multiBlock;
  if (user.iblank) hints.iblank = user.iblank;
}

bool sameFile(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  const bool same = fs::equivalent(a, b, ec);
  return ec ? a.lexically_normal() == b.lexically_normal() : same;
}

}  // namespace

Result<std::unique_ptr<Dataset>> openPlot3d(const fs::path& path, const OpenOptions& options) {
  p3d::Options p3dOptions;
  p3dOptions.hints = options.hints;
  p3dOptions.maxFileBytes = options.maxBytes;
  p3dOptions.guard = options.guard;
  return Plot3dSource::open(datasetName(path), GridFormat::Plot3d, {path}, {{0.0, options.q, options.function, 0}},
                            p3dOptions, {}, true);
}

Result<std::unique_ptr<Dataset>> openPlot3dMeta(const fs::path& path, const OpenOptions& options) {
  auto meta = p3d::readMeta(path);
  if (!meta) return meta.error();
  applyUserHints(meta->options.hints, options.hints);
  meta->options.maxFileBytes = options.maxBytes;
  meta->options.guard = options.guard;
  const p3d::MetaStep& first = meta->steps.front();
  std::vector<StepFiles> files;
  std::vector<fs::path> grids;  // one per generation, in order of first use
  for (std::size_t s = 0; s < meta->steps.size(); ++s) {
    const p3d::MetaStep& step = meta->steps[s];
    const std::string where = path.string() + ": " + stepName(s, step.time);
    std::size_t generation = 0;
    while (generation < grids.size() && !sameFile(step.grid, grids[generation])) ++generation;
    if (generation == grids.size()) {
      // A grid of another size than the first has other dims (or another layout, which the
      // read tells): read it now, so that a series that does not fit is refused when opened.
      // Grids of the first's size are checked when read (Dataset::readGrid).
      std::error_code ec;
      if (!grids.empty() && fs::file_size(step.grid, ec) != fs::file_size(grids.front(), ec)) {
        auto g0 = p3d::readGrid(grids.front(), meta->options);
        if (!g0) return g0.error();
        auto g = p3d::readGrid(step.grid, meta->options);
        if (!g) return g.error();
        const bool sameDims = g->zones.size() == g0->zones.size() &&
                              std::equal(g->zones.begin(), g->zones.end(), g0->zones.begin(),
                                         [](const grid::Zone& a, const grid::Zone& b) { return a.dims() == b.dims(); });
        if (!sameDims) {
          return makeError(ErrorCode::BadData,
                           where + " names grid '" + step.grid.filename().string() + "' (" +
                               std::to_string(g->zones.size()) + " block(s), the first " +
                               g->zones.front().dims().toString() + "), step 0 '" + first.grid.filename().string() +
                               "' (" + std::to_string(g0->zones.size()) + ", " + g0->zones.front().dims().toString() +
                               "): the grids of a moving grid must have the same blocks and dims");
        }
      }
      grids.push_back(step.grid);
    }
    for (auto [has, firstHas, key] : {std::tuple{step.solution.has_value(), first.solution.has_value(), "q"},
                                      std::tuple{step.function.has_value(), first.function.has_value(), "function"}}) {
      if (has != firstHas) {
        return makeError(ErrorCode::BadData, where + (has ? " names" : " names no") + " \"" + key + "\" file, step 0" +
                                                 (firstHas ? " does" : " does not") +
                                                 "; every step must have the same fields");
      }
    }
    files.push_back({step.time, step.solution, step.function, generation});
  }
  return Plot3dSource::open(datasetName(path), GridFormat::Plot3dMeta, std::move(grids), std::move(files),
                            meta->options, meta->gas, false);
}

}  // namespace warpvis::dataset::detail
