#pragma once
// A dataset's zones as the renderers take them: the chosen dataset zones, each split at its seams
// where it closes on itself (warp/Seams.h), with warps built from one voxel budget shared by all
// of them (the same voxel spacing everywhere) and the scalars of every piece read from the
// dataset. Used by `warpvis render`, the benches and the GL tests, so each prepares a
// multi-zone volume the same way.

#include <warpvis/dataset/Dataset.h>
#include <warpvis/grid/ZonePiece.h>
#include <warpvis/stream/StepSource.h>
#include <warpvis/warp/Warp.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace warpvis::pipeline {

struct ZoneSetOptions {
  std::vector<std::size_t> zones;              // dataset zones to prepare, ascending; empty: all
  bool splitSeams = true;                      // split zones that close on themselves
  std::int64_t warpVoxels = 128 * 128 * 128;   // shared by all pieces
  std::optional<warp::Resolution> resolution;  // one resolution for every piece instead of a budget
  bool buildWarps = true;                      // false: pieces only (the exact reference needs no warp)
  warp::Method method = warp::Method::Trilinear;
  int threads = 0;
  std::int64_t maxBytes = std::int64_t{8} << 30;  // per warp build
  // Called as pieces' warps progress: (piece index, pieces, fraction of that piece).
  std::function<void(std::size_t, std::size_t, double)> progress;
};

// One rendered zone: a piece of a dataset zone (the whole zone unless split at a seam).
struct ZonePiece {
  std::size_t datasetZone = 0;
  grid::NodeRange range;
  bool whole = true;  // the range is the whole dataset zone
  std::shared_ptr<const grid::Zone> zone;
  std::shared_ptr<const warp::Warp> warp;  // null when built without warps
};

struct ZoneSet {
  std::vector<ZonePiece> pieces;
  std::vector<std::size_t> datasetZones;    // the dataset zones prepared, ascending
  std::vector<std::int64_t> seamCrossings;  // per dataset zone prepared: its probe's crossings before splitting
  grid::Aabb box;                           // of every piece
  std::vector<std::string> notes;           // for the user: zones left out (flat ones), seam splits
};

// Fails naming the zone: an index out of range, zones not ascending, a warp build that fails, or
// no zone with a volume. A flat zone (zero-volume box) is left out with a note.
Result<ZoneSet> prepareZoneSet(const std::vector<grid::Zone>& zones, const ZoneSetOptions& options);

// The pieces' node values of `field` at `step`: each dataset zone read once, then sliced.
Result<std::vector<std::vector<float>>> readPieceScalars(const dataset::Dataset& dataset, std::size_t field,
                                                         std::size_t step, const ZoneSet& set);

// The volume each node of each piece stands for (grid::nodeVolumes): the weights of the value
// summaries of the pieces' scalars (render::summariseValues).
std::vector<std::vector<float>> pieceWeights(const ZoneSet& set);

// A step source whose zones are the set's pieces (for playback: the prefetcher reads pieces).
Result<std::unique_ptr<stream::PieceStepSource>> pieceSteps(std::shared_ptr<const stream::StepSource> source,
                                                            const ZoneSet& set);

// "0,2,5-7" → {0, 2, 5, 6, 7}; "all" or "" → {} (all). Errors name the bad item and the range
// of `count` zones.
Result<std::vector<std::size_t>> parseZoneList(const std::string& text, std::size_t count);

}  // namespace warpvis::pipeline
