// CGNS: libcgns reads the whole file at once, so every step of every field stays in memory
// (double) for the dataset's life, and so do a moving grid's coordinate sets (its rigid
// motions are applied when a generation is read).

#include <warpvis/grid/Cgns.h>

#include "Sources.h"

#include <algorithm>
#include <sstream>

namespace warpvis::dataset::detail {
namespace {

namespace cgns = grid::cgns;

// The position of field `name` in a zone's solution, if it has it.
std::optional<std::size_t> find(const cgns::ZoneSolution& zs, const std::string& name) {
  for (std::size_t f = 0; f < zs.fields.size(); ++f) {
    if (zs.fields[f].name == name) return f;
  }
  return std::nullopt;
}

class CgnsSource final : public Dataset {
 public:
  static Result<std::unique_ptr<Dataset>> open(const std::filesystem::path& path, const OpenOptions& options) {
    cgns::Options cgnsOptions;
    cgnsOptions.maxBytes = options.maxBytes;
    auto file = cgns::readCgns(path, cgnsOptions);
    if (!file) return file.error();
    Contents c;
    c.name = datasetName(path);
    c.format = GridFormat::Cgns;
    c.notes = file->notes;
    std::vector<double> times;
    for (const cgns::Step& s : file->steps) times.push_back(s.time);
    // A field is one of the dataset's when every zone has it at every step; the first zone's
    // first solution gives the order.
    std::vector<std::vector<std::vector<std::size_t>>> where;  // [field][step][zone]
    if (!file->steps.empty() && !file->steps.front().zones.empty()) {
      for (const cgns::Field& candidate : file->steps.front().zones.front().fields) {
        std::vector<std::vector<std::size_t>> at(file->steps.size());
        std::string missing;
        for (std::size_t s = 0; s < file->steps.size() && missing.empty(); ++s) {
          for (std::size_t z = 0; z < file->zones.size() && missing.empty(); ++z) {
            const auto index = z < file->steps[s].zones.size() ? find(file->steps[s].zones[z], candidate.name)
                                                               : std::optional<std::size_t>();
            if (index) {
              at[s].push_back(*index);
            } else {
              std::ostringstream note;
              note << "field '" << candidate.name << "' left out: zone '" << file->zones[z].name()
                   << "' has none at step " << s << " (t = " << file->steps[s].time << ")";
              missing = note.str();
            }
          }
        }
        if (!missing.empty()) {
          c.notes.push_back(missing);
          continue;
        }
        c.fields.push_back({candidate.name});
        where.push_back(std::move(at));
      }
    }
    if (c.fields.empty()) {
      return makeGeometryDataset(std::move(c.name), c.format, std::move(file->zones), std::move(times),
                                 std::move(c.notes));
    }
    for (double t : times) c.steps.push_back({t});
    // Grid generations: the distinct placements of all zones, in order of first use.
    std::vector<std::vector<cgns::ZonePlacement>> generations;
    for (const cgns::Step& s : file->steps) {
      if (s.placements.empty()) break;
      auto known = std::find(generations.begin(), generations.end(), s.placements);
      if (known == generations.end()) known = generations.insert(generations.end(), s.placements);
      c.stepGrids.push_back(static_cast<std::size_t>(known - generations.begin()));
    }
    // The zones' own coordinates and the moved sets stay for the later generations.
    cgns::CgnsFile grids;
    if (!generations.empty()) {
      auto first = placedZones(*file, generations.front());
      if (!first) return first.error();
      c.zones = std::move(*first);
      grids.zones = std::move(file->zones);
      grids.movedGrids = std::move(file->movedGrids);
    } else {
      c.zones = std::move(file->zones);
    }
    return std::unique_ptr<Dataset>(new CgnsSource(std::move(c), std::move(file->steps), std::move(where),
                                                   std::move(grids), std::move(generations)));
  }

  // The zones placed as every zone's placement says; a coordinate the motion makes non-finite
  // is an error naming the zone.
  static Result<std::vector<grid::Zone>> placedZones(const cgns::CgnsFile& file,
                                                     const std::vector<cgns::ZonePlacement>& placements) {
    std::vector<grid::Zone> zones;
    for (std::size_t z = 0; z < file.zones.size(); ++z) {
      const grid::Zone& original = file.zones[z];
      auto zone = grid::Zone::create(original.name(), original.dims(), cgns::placedCoordinates(file, z, placements[z]));
      if (!zone) return zone.error();
      zones.push_back(std::move(*zone));
    }
    return zones;
  }

  Result<std::vector<grid::Zone>> readGridFiles(std::size_t generation) const override {
    return placedZones(mGrids, mGenerations.at(generation));
  }

  Result<std::vector<float>> readScalars(std::size_t field, std::size_t step, std::size_t zone) const override {
    if (auto ok = checkIndices(field, step, zone); !ok) return ok.error();
    const cgns::Field& f = mSteps[step].zones[zone].fields[mWhere[field][step][zone]];
    return toFloats(f.values, name() + " step " + std::to_string(step) + " zone '" + zones()[zone].name() +
                                  "' field '" + f.name + "'");
  }

 private:
  CgnsSource(Contents c, std::vector<cgns::Step> steps, std::vector<std::vector<std::vector<std::size_t>>> where,
             cgns::CgnsFile grids, std::vector<std::vector<cgns::ZonePlacement>> generations)
      : Dataset(std::move(c)),
        mSteps(std::move(steps)),
        mWhere(std::move(where)),
        mGrids(std::move(grids)),
        mGenerations(std::move(generations)) {}

  std::vector<cgns::Step> mSteps;
  std::vector<std::vector<std::vector<std::size_t>>> mWhere;
  cgns::CgnsFile mGrids;  // a moving grid's original zones and moved coordinate sets (steps unused)
  std::vector<std::vector<cgns::ZonePlacement>> mGenerations;  // every zone's placement, per generation
};

}  // namespace

Result<std::unique_ptr<Dataset>> openCgns(const std::filesystem::path& path, const OpenOptions& options) {
  return CgnsSource::open(path, options);
}

}  // namespace warpvis::dataset::detail
