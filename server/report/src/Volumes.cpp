#include <warpvis/core/Environment.h>
#include <warpvis/dataset/Dataset.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/pipeline/FieldChoice.h>
#include <warpvis/pipeline/ZoneSet.h>
#include <warpvis/report/Volumes.h>

namespace warpvis::report {

namespace {

std::vector<warp::Resolution> resolutions(std::initializer_list<const char*> texts) {
  std::vector<warp::Resolution> out;
  for (const char* t : texts) out.push_back(*warp::Resolution::parse(t));
  return out;
}

}  // namespace

Result<std::optional<Volume>> builtinVolume(const std::string& name, std::string& skipped) {
  if (name == "shell") {
    auto z = grid::makeShellSector({});
    if (!z) return z.error();
    auto zone = std::make_shared<const grid::Zone>(std::move(*z));
    return std::optional<Volume>(Volume{"shell 192x192x64",
                                        "KDPhrd",
                                        {zone},
                                        [zone](int step) {
                                          return std::vector<std::vector<float>>{
                                              grid::OrbitingBlobs::demo().sample(*zone, 0.25 * step)};
                                        },
                                        resolutions({"128x128x256", "256x128x256", "256x256x256"}),
                                        {}});
  }
  if (name == "cylinder") {
    auto z = grid::makeTaperedCylinder({});
    if (!z) return z.error();
    auto zone = std::make_shared<const grid::Zone>(std::move(*z));
    return std::optional<Volume>(Volume{
        "tapered cylinder 64x64x32",
        "Cylinder",
        {zone},
        [zone](int step) { return std::vector<std::vector<float>>{grid::TravellingWake{}.sample(*zone, 0.25 * step)}; },
        resolutions({"128x128x64", "128x128x128", "256x256x128"}),
        {}});
  }
  if (name == "bluntfin") {
    const auto root = env::dataRoot(WARPVIS_DATA_DEFAULT);
    const auto xyz = root / "blunt-fin" / "bluntfinxyz.bin";
    std::error_code ec;
    if (!std::filesystem::exists(xyz, ec)) {
      skipped = "Blunt Fin skipped: " + xyz.string() + " is absent (set WARPVIS_DATA)";
      return std::optional<Volume>();
    }
    auto v = datasetVolume(xyz.string(), (root / "blunt-fin" / "bluntfinq.bin").string(), "density");
    if (!v) {
      skipped = "Blunt Fin skipped: " + v.error().message;
      return std::optional<Volume>();
    }
    v->name = "Blunt Fin " + v->zones[0]->dims().toString();
    v->paperModel = "BluntFin";
    v->warpResolutions = resolutions({"64x64x64", "128x128x128", "256x128x128"});
    return std::optional<Volume>(std::move(*v));
  }
  return makeError(ErrorCode::InvalidArgument,
                   "unknown built-in volume '" + name + "' (shell, cylinder, bluntfin, or a dataset file)");
}

Result<Volume> quickVolume() {
  grid::ShellSectorParams p;
  p.dims = {48, 40, 16};
  auto z = grid::makeShellSector(p);
  if (!z) return z.error();
  auto zone = std::make_shared<const grid::Zone>(std::move(*z));
  return Volume{"shell 48x40x16 (quick)",
                "",
                {zone},
                [zone](int step) {
                  return std::vector<std::vector<float>>{grid::OrbitingBlobs::demo().sample(*zone, 0.25 * step)};
                },
                resolutions({"32x32x32"}),
                {}};
}

Result<Volume> datasetVolume(const std::string& path, const std::string& q, const std::string& field,
                             const std::string& zoneList) {
  dataset::OpenOptions o;
  if (!q.empty()) o.q = q;
  auto ds = dataset::openDataset(path, o);
  if (!ds) return ds.error();
  std::shared_ptr<const dataset::Dataset> data(std::move(*ds));
  if (data->zones().empty()) return makeError(ErrorCode::InvalidArgument, path + ": no zones");
  auto chosen = pipeline::parseZoneList(zoneList, data->zones().size());
  if (!chosen) return chosen.error();
  std::size_t f = 0;
  if (!field.empty()) {
    auto fi = data->fieldIndex(field);
    if (!fi) return fi.error();
    f = *fi;
  } else {
    auto choice = pipeline::chooseField(*data, 0, *chosen);  // the first field that is not constant
    if (!choice) return choice.error();
    f = choice->field;
  }
  if (chosen->empty()) {
    for (std::size_t z = 0; z < data->zones().size(); ++z) chosen->push_back(z);
  }
  Volume v;
  for (std::size_t z : *chosen) v.zones.push_back(std::make_shared<const grid::Zone>(data->zones()[z]));
  // The steps on the first grid (a moving grid's later generations have other nodes).
  std::size_t steps = 0;
  while (steps < data->steps().size() && data->gridGeneration(steps) == 0) ++steps;
  // Steps are read up front (a failed read is reported here, not in the middle of a timing).
  std::vector<std::vector<std::vector<float>>> values;
  for (std::size_t s = 0; s < std::min<std::size_t>(steps, 3); ++s) {
    std::vector<std::vector<float>> zones;
    for (std::size_t z : *chosen) {
      auto read = data->readScalars(f, s, z);
      if (!read) return read.error();
      zones.push_back(std::move(*read));
    }
    values.push_back(std::move(zones));
  }
  if (values.empty()) return makeError(ErrorCode::InvalidArgument, path + ": no time steps");
  auto held = std::make_shared<const std::vector<std::vector<std::vector<float>>>>(std::move(values));
  v.field = [held](int step) { return (*held)[static_cast<std::size_t>(step) % held->size()]; };
  v.splitSeams = true;
  v.warpBudgets = {64 * 64 * 64, 128 * 128 * 128};
  if (v.zones.size() == 1) {
    const grid::Zone& zone = *v.zones[0];
    v.name = zone.name() + " " + zone.dims().toString();
    for (std::int64_t b : v.warpBudgets) v.warpResolutions.push_back(warp::resolutionForBudget(zone.bounds(), b));
  } else {
    std::int64_t nodes = 0;
    for (const auto& z : v.zones) nodes += z->dims().nodes();
    v.name = data->name() + " " + std::to_string(v.zones.size()) + " zones " + std::to_string(nodes) + " nodes";
  }
  return v;
}

}  // namespace warpvis::report
