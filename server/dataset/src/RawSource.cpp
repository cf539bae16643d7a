// warpvis-raw descriptors: the descriptor's fields and steps, read from the step files on demand.

#include <warpvis/grid/RawDataset.h>

#include "Sources.h"

namespace warpvis::dataset::detail {
namespace {

class RawSource final : public Dataset {
 public:
  static Result<std::unique_ptr<Dataset>> open(const std::filesystem::path& path, const OpenOptions& options) {
    grid::ReadLimits limits;
    limits.maxBytesPerArray = options.maxBytes;
    limits.guard = options.guard;
    auto raw = grid::RawDataset::open(path, limits);
    if (!raw) return raw.error();
    const grid::RawDatasetDesc& desc = raw->desc();
    Contents c;
    c.name = desc.name;
    c.format = GridFormat::Raw;
    for (std::size_t z = 0; z < desc.zones.size(); ++z) {
      auto zone = raw->readZone(z);
      if (!zone) return zone.error();
      c.zones.push_back(std::move(*zone));
    }
    if (desc.fields.empty()) {
      return makeGeometryDataset(c.name, c.format, std::move(c.zones), {}, {});
    }
    // One time axis for all fields: a renderer steps every field together. Fields with steps of
    // their own would need a per-field axis, which no caller has asked for yet.
    const grid::RawFieldDesc& first = desc.fields.front();
    for (const grid::RawFieldDesc& fd : desc.fields) {
      const std::string differs = path.string() + ": field '" + fd.name + "' and field '" + first.name + "' ";
      if (fd.steps.size() != first.steps.size()) {
        return makeError(ErrorCode::BadData, differs + "have " + std::to_string(fd.steps.size()) + " and " +
                                                 std::to_string(first.steps.size()) +
                                                 " steps; a dataset needs every field at the same times");
      }
      for (std::size_t s = 0; s < fd.steps.size(); ++s) {
        if (fd.steps[s].time != first.steps[s].time) {
          return makeError(ErrorCode::BadData, differs + "differ in step " + std::to_string(s) + "'s time (" +
                                                   std::to_string(fd.steps[s].time) + " and " +
                                                   std::to_string(first.steps[s].time) +
                                                   "); a dataset needs every field at the same times");
        }
      }
      c.fields.push_back({fd.name});
    }
    for (const grid::RawStepDesc& s : first.steps) c.steps.push_back({s.time});
    return std::unique_ptr<Dataset>(new RawSource(std::move(c), std::move(*raw)));
  }

  Result<std::vector<float>> readScalars(std::size_t field, std::size_t step, std::size_t zone) const override {
    if (auto ok = checkIndices(field, step, zone); !ok) return ok.error();
    return mRaw.readStep(field, step, zone);
  }

 private:
  RawSource(Contents c, grid::RawDataset raw) : Dataset(std::move(c)), mRaw(std::move(raw)) {}
  grid::RawDataset mRaw;
};

}  // namespace

Result<std::unique_ptr<Dataset>> openRaw(const std::filesystem::path& path, const OpenOptions& options) {
  return RawSource::open(path, options);
}

}  // namespace warpvis::dataset::detail
