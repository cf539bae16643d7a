#pragma once
// One view of every input warpvis reads: zones, named node-centred scalar fields and one time
// axis shared by all fields, whatever the file format. The renderer and the CLI ask a Dataset
// for "field f at step s in zone z" and never see the readers below it.
//
// Formats, decided from the file name alone (classifyGridFile, the only place that does so):
//   .json            warpvis-raw descriptor: its fields and steps. Every field must have the same
//                    step times (one time axis); a descriptor whose fields disagree is refused.
//   .p3d             VTK's PLOT3D descriptor: its steps, each a Q and/or function file on a
//                    grid file. Steps naming different grid files are a moving grid (below);
//                    every grid must have step 0's block dims.
//   .vts / .pvd      VTK StructuredGrid: scalar point arrays by name, arrays of several
//                    components as "NAME_magnitude". A .pvd's distinct times are the steps and
//                    the parts of its first time the zones; later entries must match their dims
//                    and may move their points (a moving grid, below).
//                    A .vts with OpenOptions::pieces is one step whose zones are those pieces;
//   .vtm             a VTK multiblock: its .vts leaves (nested blocks too) are the zones of one step.
//   .cgns[.gz]       CGNS: structured zones of the first base, FlowSolution_t nodes as steps;
//                    fields present in every zone and step (others are left out with a note).
//                    Zones that ZoneIterativeData moves (GridCoordinatesPointers,
//                    RigidGridMotionPointers) are a moving grid, below.
//   anything else    PLOT3D grid, with OpenOptions::q (fields: the Plot3dDerived quantities,
//                    "density" … "vorticity-magnitude"; one step at the Q header's time) and/or
//                    OpenOptions::function (fields "f1" … "fN"; step time 0 without a Q file).
// A dataset with no fields of its own (a bare grid, a grid-only CGNS file, …) gets the
// coordinates as fields "x", "y", "z" at one step (t = 0), so that any grid can be rendered.
//
// Values are converted to float32 on read; a finite value outside float32's range is an error,
// not an infinity. NaN and infinities are kept as read (a PLOT3D Mach number where the pressure
// is negative is NaN): the renderer treats NaN as transparent.
//
// Moving grids. Each step belongs to a grid generation: the steps of one generation share node
// positions (a .p3d's steps naming one grid file; a .pvd's consecutive steps whose pieces have
// the same points; a CGNS file's steps whose zones are placed alike). Generation 0 is zones(); later ones are read on
// demand (readGrid), with the dims of zones(). A fixed grid has one generation. PLOT3D quantities derived with the
// grid's metrics (vorticity, …) use the step's own grid.
//
// Memory: zones (24 bytes per node) stay in memory. Field values are read on demand where the
// format allows: warpvis-raw reads the step file per readScalars call; PLOT3D keeps the first
// step's Q/function arrays (double) and re-reads later steps' files per call; VTK keeps the
// first step's point arrays (double) and re-reads later pieces per call (open reads every
// piece once to check it); CGNS keeps every step of every field (double), as libcgns reads them.
// readScalars keeps no cache and changes nothing, so it may be called from several threads.

#include <warpvis/core/Result.h>
#include <warpvis/grid/CurvilinearGrid.h>
#include <warpvis/grid/FileGuard.h>
#include <warpvis/grid/Plot3d.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace warpvis::dataset {

// What a file is, by its name (extension; PLOT3D when none matches).
enum class GridFormat { Raw, Vtk, Cgns, Plot3dMeta, Plot3d };
GridFormat classifyGridFile(const std::filesystem::path& file);
const char* toString(GridFormat format);  // "warpvis-raw", "VTK", "CGNS", "PLOT3D descriptor", "PLOT3D"

struct FieldInfo {
  std::string name;
};

struct StepInfo {
  double time = 0.0;
};

struct OpenOptions {
  grid::plot3d::FormatHints hints;  // PLOT3D layouts (a .p3d's own settings yield to the ones set here)
  // The solution and function file of a bare PLOT3D grid; an error with any other format,
  // which names its own fields.
  std::optional<std::filesystem::path> q, function;
  // A .vts: more pieces of the same dataset (numbered pieces a solver wrote per block or rank),
  // opened as the zones after the file's own, in this order; an error with any other format.
  std::vector<std::filesystem::path> pieces;
  std::int64_t maxBytes = std::int64_t{16} << 30;  // the largest file or array any reader accepts
  // Asked before every file the dataset names is read, at open and at every later read (the
  // daemon: inside its data root; grid/FileGuard.h). CGNS files name no other file.
  grid::FileGuard guard;
};

class Dataset {
 public:
  virtual ~Dataset();
  Dataset(const Dataset&) = delete;
  Dataset& operator=(const Dataset&) = delete;

  const std::string& name() const { return mName; }
  GridFormat format() const { return mFormat; }
  const std::vector<grid::Zone>& zones() const { return mZones; }
  const std::vector<FieldInfo>& fields() const { return mFields; }
  const std::vector<StepInfo>& steps() const { return mSteps; }  // shared by all fields
  // Choices made while opening (cell data averaged to nodes, fields left out, PLOT3D freestream).
  const std::vector<std::string>& notes() const { return mNotes; }

  // The grid generations (1: a fixed grid) and the one of each step.
  std::size_t gridGenerations() const { return mGenerations; }
  std::size_t gridGeneration(std::size_t step) const { return mStepGrids.empty() ? 0 : mStepGrids.at(step); }
  bool movingGrid() const { return mGenerations > 1; }
  // The zones of `generation` (0: zones()), read from its files per call; errors name the
  // generation's file and what does not match zones() (their count or dims).
  Result<std::vector<grid::Zone>> readGrid(std::size_t generation) const;

  // Field `field` at step `step` in zone `zone`: one value per node of the zone, i fastest.
  // Indices out of range are an InvalidArgument error naming the valid range.
  virtual Result<std::vector<float>> readScalars(std::size_t field, std::size_t step, std::size_t zone) const = 0;

  // The index of the field called `name`; the NotFound error lists the available names.
  Result<std::size_t> fieldIndex(const std::string& name) const;

 protected:
  // What a format's implementation hands the base when it is built.
  struct Contents {
    std::string name;
    GridFormat format = GridFormat::Plot3d;
    std::vector<grid::Zone> zones;
    std::vector<FieldInfo> fields;
    std::vector<StepInfo> steps;
    std::vector<std::string> notes;
    std::vector<std::size_t> stepGrids;  // moving grids: each step's generation, 0, 1, … in order of first use
  };
  explicit Dataset(Contents contents);
  // A moving grid's later generations (1 … gridGenerations() - 1), as their files hold them.
  virtual Result<std::vector<grid::Zone>> readGridFiles(std::size_t generation) const;

  // The range check every readScalars does first.
  Result<void> checkIndices(std::size_t field, std::size_t step, std::size_t zone) const;

 private:
  std::string mName;
  GridFormat mFormat;
  std::vector<grid::Zone> mZones;
  std::vector<FieldInfo> mFields;
  std::vector<StepInfo> mSteps;
  std::vector<std::string> mNotes;
  std::vector<std::size_t> mStepGrids;
  std::size_t mGenerations = 1;
};

// Opens `path` as its name says (see classifyGridFile). Errors name the file and what is wrong.
Result<std::unique_ptr<Dataset>> openDataset(const std::filesystem::path& path, const OpenOptions& options = {});

}  // namespace warpvis::dataset
