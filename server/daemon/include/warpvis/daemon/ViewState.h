#pragma once
// A session's view: the render::Scene, the field it shows and how its frames are encoded, and
// the translation between it and the protocol's scene messages (deltas in, the full state out).

#include <warpvis/encode/Encode.h>
#include <warpvis/protocol/Protocol.h>
#include <warpvis/render/DefaultScene.h>
#include <warpvis/render/Scene.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace warpvis::daemon {

struct ViewState {
  render::Scene scene;
  std::size_t field = 0;
  encode::EncodeOptions encode;
  bool follow = false;  // re-render at the newest step of a live dataset as steps arrive
};

// What a delta is checked against: the open dataset's shape and the daemon's limits.
struct ViewContext {
  std::vector<std::string> fields;
  std::vector<grid::Aabb> zoneBoxes;  // the dataset's zones (scene.zones indexes them)
  std::vector<grid::Dims> zoneDims;   // their node dims (scene.surfaces name planes in them)
  std::size_t steps = 0;
  render::SceneLimits limits;
};

// The box of the zones listed (ascending; empty: all of them).
grid::Aabb boxOfZones(const ViewContext& context, const std::vector<std::size_t>& zones);

// The starting view of a dataset: every zone, step 0, render::defaultScene over the box of
// every zone for `summary` (of every zone's values).
ViewState defaultView(const ViewContext& context, std::size_t field, const render::ValueSummary& summary,
                      int width = 640, int height = 480);

// A summary of the values in `box` as the protocol tells it, with its default transfer
// function (the one defaultScene makes for that box).
protocol::FieldSummary fieldSummary(const render::ValueSummary& summary, const grid::Aabb& box);

// `current` with the delta applied, or an error naming the key; `current` is never half-changed.
// A field change keeps the transfer function unless the delta sends one.
Result<ViewState> applyUpdate(const protocol::SceneUpdate& update, const ViewState& current,
                              const ViewContext& context);

// The full state in the scene message's keys (every key present).
nlohmann::json toJson(const ViewState& view, const ViewContext& context);

// The warp's geometric error `worldError` in pixels for this view: the worst case, projected at
// the point of the zone's box nearest the camera (1 pixel floor distance when inside the box).
double errorInPixels(const render::Scene& scene, const grid::Aabb& box, double worldError);

}  // namespace warpvis::daemon
