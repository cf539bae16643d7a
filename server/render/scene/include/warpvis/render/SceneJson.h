#pragma once
// JSON forms of the scene's parts, for the CLI (--camera, --tf) and the wire protocol. Field
// names follow ParaView's Python names where there is one:
//
// camera: {"position": [x,y,z], "focal_point": [x,y,z], "view_up": [x,y,z], "view_angle": 30,
//          "projection": "perspective" | "orthographic", "parallel_scale": 1}
// transfer function: either explicit points
//          {"color": [[v,r,g,b], ...], "opacity": [[v,a], ...], "mapping": "linear" | "log"}
//          or a preset {"preset": "viridis", "range": [lo, hi], "max_opacity": 1, "mapping": ...}
//          optionally with explicit "opacity" points replacing the preset's ramp.
// Missing fields keep their defaults; unknown fields are refused (a typo must not pass silently);
// errors name the field ("camera.view_up: expected 3 numbers").

#include <warpvis/render/Scene.h>

#include <nlohmann/json_fwd.hpp>

namespace warpvis::render {

Result<Camera> cameraFromJson(const nlohmann::json& j, const Camera& defaults = {});
nlohmann::json toJson(const Camera& camera);

Result<TransferFunction> transferFunctionFromJson(const nlohmann::json& j);
nlohmann::json toJson(const TransferFunction& tf);

// Parses text that is JSON; errors carry the parser's position.
Result<nlohmann::json> parseJsonText(const std::string& text, const std::string& what);

}  // namespace warpvis::render
