#include <warpvis/render/SceneJson.h>

#include "Format.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace warpvis::render {
namespace {

using detail::num;
using nlohmann::json;

Error bad(const std::string& field, const std::string& what) {
  return makeError(ErrorCode::InvalidArgument, field + ": " + what);
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

// Refuses keys outside `known`, so that a misspelt field fails instead of being ignored.
Result<void> checkKeys(const json& j, const std::string& where, const std::vector<std::string>& known) {
  if (!j.is_object()) return bad(where, "expected an object, got " + std::string(j.type_name()));
  for (const auto& item : j.items()) {
    bool found = false;
    for (const auto& k : known) found = found || item.key() == k;
    if (!found) return bad(where + "." + item.key(), "unknown field (known: " + joined(known) + ")");
  }
  return {};
}

std::optional<double> finiteNumber(const json& j) {
  if (!j.is_number()) return std::nullopt;
  const double v = j.get<double>();
  if (!std::isfinite(v)) return std::nullopt;  // e.g. 1e999, which the parser reads as infinity
  return v;
}

Result<double> number(const json& j, const std::string& field) {
  if (auto v = finiteNumber(j)) return *v;
  return bad(field, "expected a finite number, got " + (j.is_number() ? num(j.get<double>()) : j.dump()));
}

// `n` finite numbers; the error describes the expected form with `form` ("3 numbers").
template <std::size_t N>
Result<std::array<double, N>> numbers(const json& j, const std::string& field, const std::string& form) {
  std::array<double, N> out{};
  if (!j.is_array() || j.size() != N) return bad(field, "expected " + form);
  for (std::size_t i = 0; i < N; ++i) {
    auto v = finiteNumber(j[i]);
    if (!v) return bad(field, "expected " + form + " (element " + std::to_string(i) + " is not a finite number)");
    out[i] = *v;
  }
  return out;
}

Result<glm::dvec3> vec3(const json& j, const std::string& field) {
  auto a = numbers<3>(j, field, "3 numbers");
  if (!a) return a.error();
  return glm::dvec3((*a)[0], (*a)[1], (*a)[2]);
}

json toJson(const glm::dvec3& v) {
  return json::array({v.x, v.y, v.z});
}

Result<Mapping> mappingFromJson(const json& j, const std::string& field) {
  if (j == "linear") return Mapping::Linear;
  if (j == "log") return Mapping::Log;
  return bad(field, j.dump() + " is not one of \"linear\", \"log\"");
}

Result<std::vector<OpacityPoint>> opacityFromJson(const json& j, const std::string& field) {
  if (!j.is_array()) return bad(field, "expected an array of [value, alpha]");
  std::vector<OpacityPoint> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    auto p = numbers<2>(j[i], field + "[" + std::to_string(i) + "]", "[value, alpha]");
    if (!p) return p.error();
    out.push_back({(*p)[0], (*p)[1]});
  }
  return out;
}

Result<std::vector<ColorPoint>> colorFromJson(const json& j, const std::string& field) {
  if (!j.is_array()) return bad(field, "expected an array of [value, r, g, b]");
  std::vector<ColorPoint> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    auto p = numbers<4>(j[i], field + "[" + std::to_string(i) + "]", "[value, r, g, b]");
    if (!p) return p.error();
    out.push_back({(*p)[0], (*p)[1], (*p)[2], (*p)[3]});
  }
  return out;
}

}  // namespace

Result<Camera> cameraFromJson(const json& j, const Camera& defaults) {
  const std::string w = "camera";
  if (auto r = checkKeys(j, w, {"position", "focal_point", "view_up", "view_angle", "projection", "parallel_scale"});
      !r) {
    return r.error();
  }
  Camera c = defaults;
  for (const auto& [key, field, target] : {std::tuple{"position", "camera.position", &c.position},
                                           std::tuple{"focal_point", "camera.focal_point", &c.focalPoint},
                                           std::tuple{"view_up", "camera.view_up", &c.viewUp}}) {
    if (!j.contains(key)) continue;
    auto v = vec3(j.at(key), field);
    if (!v) return v.error();
    *target = *v;
  }
  for (const auto& [key, field, target] : {std::tuple{"view_angle", "camera.view_angle", &c.viewAngle},
                                           std::tuple{"parallel_scale", "camera.parallel_scale", &c.parallelScale}}) {
    if (!j.contains(key)) continue;
    auto v = number(j.at(key), field);
    if (!v) return v.error();
    *target = *v;
  }
  if (j.contains("projection")) {
    const json& p = j.at("projection");
    if (p == "perspective") {
      c.projection = Projection::Perspective;
    } else if (p == "orthographic") {
      c.projection = Projection::Orthographic;
    } else {
      return bad("camera.projection", p.dump() + " is not one of \"perspective\", \"orthographic\"");
    }
  }
  if (auto r = validateCamera(c); !r) return r.error();
  return c;
}

json toJson(const Camera& camera) {
  return json{{"position", toJson(camera.position)},       {"focal_point", toJson(camera.focalPoint)},
              {"view_up", toJson(camera.viewUp)},          {"view_angle", camera.viewAngle},
              {"projection", toString(camera.projection)}, {"parallel_scale", camera.parallelScale}};
}

Result<TransferFunction> transferFunctionFromJson(const json& j) {
  const std::string w = "transfer_function";
  if (auto r = checkKeys(j, w, {"color", "opacity", "mapping", "preset", "range", "max_opacity", "invert"}); !r)
    return r.error();
  bool invert = false;
  if (j.contains("invert")) {
    if (!j.at("invert").is_boolean()) return bad(w + ".invert", "expected true or false");
    invert = j.at("invert").get<bool>();
  }
  Mapping mapping = Mapping::Linear;
  if (j.contains("mapping")) {
    auto m = mappingFromJson(j.at("mapping"), w + ".mapping");
    if (!m) return m.error();
    mapping = *m;
  }
  std::optional<std::vector<OpacityPoint>> opacity;
  if (j.contains("opacity")) {
    auto o = opacityFromJson(j.at("opacity"), w + ".opacity");
    if (!o) return o.error();
    opacity = std::move(*o);
  }

  TransferFunction tf;
  if (j.contains("preset")) {
    if (j.contains("color")) return bad(w + ".color", "not allowed with a preset (the preset gives the colours)");
    const json& p = j.at("preset");
    if (!p.is_string()) return bad(w + ".preset", "expected a name, one of " + joined(presetNames()));
    const std::string name = p.get<std::string>();
    bool known = false;
    for (const auto& n : presetNames()) known = known || n == name;
    if (!known) {
      return makeError(ErrorCode::NotFound,
                       w + ".preset: '" + name + "' is not a known preset (known: " + joined(presetNames()) + ")");
    }
    if (!j.contains("range")) return bad(w + ".range", "missing; a preset needs [lo, hi]");
    auto range = numbers<2>(j.at("range"), w + ".range", "2 numbers [lo, hi]");
    if (!range) return range.error();
    const double lo = (*range)[0];
    const double hi = (*range)[1];
    if (!(lo < hi)) return bad(w + ".range", "[" + num(lo) + ", " + num(hi) + "] must have lo < hi");
    if (mapping == Mapping::Log && !(lo > 0.0))
      return bad(w + ".range", "[" + num(lo) + ", " + num(hi) + "] must be > 0 for log mapping");
    double maxAlpha = 1.0;
    if (j.contains("max_opacity")) {
      auto a = number(j.at("max_opacity"), w + ".max_opacity");
      if (!a) return a.error();
      if (!(*a >= 0.0 && *a <= 1.0)) return bad(w + ".max_opacity", num(*a) + " is outside 0..1");
      maxAlpha = *a;
    }
    auto made = preset(name, lo, hi, maxAlpha, mapping);
    if (!made) return made.error();
    tf = std::move(*made);
    if (invert) reverseColors(tf);
    if (opacity) tf.opacity = std::move(*opacity);
  } else {
    for (const char* key : {"range", "max_opacity", "invert"}) {
      if (j.contains(key)) return bad(w + "." + key, "only allowed with a preset");
    }
    if (!j.contains("color")) return bad(w + ".color", "missing; give colour points or a preset");
    if (!opacity) return bad(w + ".opacity", "missing; give opacity points or a preset");
    auto c = colorFromJson(j.at("color"), w + ".color");
    if (!c) return c.error();
    tf.color = std::move(*c);
    tf.opacity = std::move(*opacity);
    tf.mapping = mapping;
  }
  if (auto r = validateTransferFunction(tf); !r) return r.error();
  return tf;
}

json toJson(const TransferFunction& tf) {
  json color = json::array();
  for (const auto& p : tf.color) color.push_back(json::array({p.value, p.r, p.g, p.b}));
  json opacity = json::array();
  for (const auto& p : tf.opacity) opacity.push_back(json::array({p.value, p.alpha}));
  return json{{"color", std::move(color)}, {"opacity", std::move(opacity)}, {"mapping", toString(tf.mapping)}};
}

Result<json> parseJsonText(const std::string& text, const std::string& what) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    // parse_error, or out_of_range for a number that overflows a double ("1e999"). e.what()
    // starts with the library's tag ("[json.exception.parse_error.101] parse error at line 1,
    // column 7: ..."): keep what follows it, which carries the position.
    std::string message = e.what();
    if (const auto pos = message.find("] "); message.rfind("[json.exception", 0) == 0 && pos != std::string::npos)
      message = message.substr(pos + 2);
    return makeError(ErrorCode::BadData, what + ": " + message);
  }
}

}  // namespace warpvis::render
