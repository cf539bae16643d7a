#include <warpvis/grid/CellQuality.h>
#include <warpvis/pipeline/ZoneSet.h>
#include <warpvis/warp/Seams.h>

#include <glm/common.hpp>

#include <algorithm>
#include <limits>
#include <numeric>
#include <sstream>

namespace warpvis::pipeline {

Result<ZoneSet> prepareZoneSet(const std::vector<grid::Zone>& zones, const ZoneSetOptions& options) {
  std::vector<std::size_t> chosen = options.zones;
  if (chosen.empty()) {
    chosen.resize(zones.size());
    std::iota(chosen.begin(), chosen.end(), std::size_t{0});
  }
  if (chosen.empty()) return makeError(ErrorCode::InvalidArgument, "the dataset has no zones");
  ZoneSet set;
  set.box = grid::Aabb::none();
  for (std::size_t n = 0; n < chosen.size(); ++n) {
    const std::size_t z = chosen[n];
    if (z >= zones.size()) {
      return makeError(ErrorCode::NotFound, "zone " + std::to_string(z) + " is outside 0.." +
                                                std::to_string(zones.size() - 1) + " (the dataset has " +
                                                std::to_string(zones.size()) + " zones)");
    }
    if (n > 0 && z <= chosen[n - 1]) {
      return makeError(ErrorCode::InvalidArgument, "zones: " + std::to_string(z) + " after " +
                                                       std::to_string(chosen[n - 1]) + " (ascending, each once)");
    }
    const grid::Zone& zone = zones[z];
    const glm::dvec3 size = zone.bounds().size();
    if (!(size.x > 0.0 && size.y > 0.0 && size.z > 0.0)) {
      // A zone without volume (a surface patch, a 2-D block) holds no point of the volume: the
      // other zones still render.
      set.notes.push_back("zone " + std::to_string(z) + " '" + zone.name() +
                          "' has a flat bounding box (zero volume): left out, nothing in it to render");
      continue;
    }
    std::vector<grid::NodeRange> ranges{grid::NodeRange::whole(zone.dims())};
    std::int64_t crossings = 0;
    if (options.splitSeams) {
      auto split = warp::splitAtSeams(zone, 32 * 32 * 32, 3, options.threads);
      if (!split) return makeError(split.error().code, "zone " + std::to_string(z) + ": " + split.error().message);
      ranges = split->pieces;
      crossings = split->crossings;
    }
    set.datasetZones.push_back(z);
    set.seamCrossings.push_back(crossings);
    if (ranges.size() > 1) {
      set.notes.push_back("zone " + std::to_string(z) + " '" + zone.name() + "' closes on itself (" +
                          std::to_string(crossings) + " seam crossings in a probe warp): split into " +
                          std::to_string(ranges.size()) + " pieces at the seam");
    }
    for (std::size_t p = 0; p < ranges.size(); ++p) {
      ZonePiece piece;
      piece.datasetZone = z;
      piece.range = ranges[p];
      piece.whole = ranges.size() == 1;
      if (piece.whole) {
        piece.zone = std::make_shared<const grid::Zone>(zone);
      } else {
        auto sub = grid::subZone(
            zone, ranges[p],
            zone.name() + " (seam piece " + std::to_string(p + 1) + "/" + std::to_string(ranges.size()) + ")");
        if (!sub) return sub.error();
        piece.zone = std::make_shared<const grid::Zone>(std::move(*sub));
      }
      set.box.extend(piece.zone->bounds());
      set.pieces.push_back(std::move(piece));
    }
  }
  if (set.pieces.empty()) {
    return makeError(ErrorCode::InvalidArgument,
                     "none of the zones has a volume to render" + (set.notes.empty() ? "" : ": " + set.notes.front()));
  }
  if (!options.buildWarps) return set;
  std::vector<grid::Aabb> boxes;
  for (const ZonePiece& p : set.pieces) boxes.push_back(p.zone->bounds());
  const std::vector<warp::Resolution> res = warp::resolutionsForBudget(boxes, options.warpVoxels);
  for (std::size_t p = 0; p < set.pieces.size(); ++p) {
    ZonePiece& piece = set.pieces[p];
    warp::BuildParams params;
    params.resolution = options.resolution ? *options.resolution : res[p];
    params.method = options.method;
    params.threads = options.threads;
    warp::Progress progress;
    if (options.progress) {
      progress = [&, p](double f) { options.progress(p, set.pieces.size(), f); };
    }
    auto w = warp::buildWarp(*piece.zone, params, options.maxBytes, progress);
    if (!w) {
      return makeError(w.error().code, "zone " + std::to_string(piece.datasetZone) + " '" + piece.zone->name() +
                                           "': " + w.error().message);
    }
    piece.warp = std::make_shared<const warp::Warp>(std::move(*w));
  }
  return set;
}

Result<std::vector<std::vector<float>>> readPieceScalars(const dataset::Dataset& dataset, std::size_t field,
                                                         std::size_t step, const ZoneSet& set) {
  std::vector<std::vector<float>> out(set.pieces.size());
  std::optional<std::size_t> readZone;
  std::vector<float> values;
  for (std::size_t p = 0; p < set.pieces.size(); ++p) {
    const ZonePiece& piece = set.pieces[p];
    if (readZone != piece.datasetZone) {
      auto v = dataset.readScalars(field, step, piece.datasetZone);
      if (!v) return v.error();
      values = std::move(*v);
      readZone = piece.datasetZone;
    }
    const grid::Dims& parent = dataset.zones()[piece.datasetZone].dims();
    out[p] = piece.whole ? values : grid::slicePieceScalars(parent, values, piece.range);
  }
  return out;
}

std::vector<std::vector<float>> pieceWeights(const ZoneSet& set) {
  std::vector<std::vector<float>> out;
  for (const ZonePiece& p : set.pieces) out.push_back(grid::nodeVolumes(*p.zone));
  return out;
}

Result<std::unique_ptr<stream::PieceStepSource>> pieceSteps(std::shared_ptr<const stream::StepSource> source,
                                                            const ZoneSet& set) {
  std::vector<stream::PieceStepSource::Piece> pieces;
  for (const ZonePiece& p : set.pieces) pieces.push_back({p.datasetZone, p.range, p.zone});
  return stream::PieceStepSource::create(std::move(source), std::move(pieces));
}

Result<std::vector<std::size_t>> parseZoneList(const std::string& text, std::size_t count) {
  std::vector<std::size_t> out;
  if (text.empty() || text == "all") return out;
  std::stringstream ss(text);
  std::string item;
  auto bad = [&](const std::string& why) {
    return makeError(ErrorCode::InvalidArgument, "--zones: '" + item + "' " + why + " (zones 0.." +
                                                     std::to_string(count == 0 ? 0 : count - 1) +
                                                     ", e.g. 0,2,5-7 or all)");
  };
  while (std::getline(ss, item, ',')) {
    const std::size_t dash = item.find('-');
    std::size_t a = 0, b = 0;
    try {
      std::size_t used = 0;
      const std::string first = item.substr(0, dash);
      a = std::stoul(first, &used);
      if (used != first.size()) return bad("is not a zone number or range");
      b = a;
      if (dash != std::string::npos) {
        const std::string second = item.substr(dash + 1);
        b = std::stoul(second, &used);
        if (used != second.size()) return bad("is not a zone number or range");
      }
    } catch (const std::exception&) {
      return bad("is not a zone number or range");
    }
    if (b < a) return bad("is a range that runs backwards");
    if (b >= count) return bad("names a zone the dataset does not have");
    for (std::size_t z = a; z <= b; ++z) out.push_back(z);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace warpvis::pipeline
