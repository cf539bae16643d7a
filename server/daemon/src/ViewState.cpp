#include <warpvis/daemon/ViewState.h>
#include <warpvis/render/DefaultScene.h>
#include <warpvis/render/SceneJson.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace warpvis::daemon {

using nlohmann::json;

namespace {

render::Camera fitted(const grid::Aabb& box, const glm::dvec3& direction, const render::Camera& like, int w, int h) {
  return render::fitCamera(box, direction, like.viewUp, double(w) / double(h), like.projection, like.viewAngle, 0.95);
}

}  // namespace

ViewState defaultView(const ViewContext& context, std::size_t field, const render::ValueSummary& summary, int width,
                      int height) {
  ViewState v;
  v.field = field;
  v.scene = render::defaultScene(boxOfZones(context, {}), width, height, summary);
  return v;
}

protocol::FieldSummary fieldSummary(const render::ValueSummary& s, const grid::Aabb& box) {
  protocol::FieldSummary f;
  f.min = s.min;
  f.max = s.max;
  f.range = {s.range.lo, s.range.hi};
  f.below = s.below;
  f.above = s.above;
  f.missing = s.missing;
  f.constant = s.constant();
  f.suggestLog = s.suggestLog();
  if (s.positiveCount > 0) f.positiveRange = std::array<double, 2>{s.positive.lo, s.positive.hi};
  f.transfer =
      render::toJson(*render::defaultTransfer(s, "viridis", render::kDefaultMaxOpacity, render::Mapping::Linear,
                                              std::nullopt, render::typicalPathUnits(box, s)));
  return f;
}

Result<ViewState> applyUpdate(const protocol::SceneUpdate& u, const ViewState& current, const ViewContext& context) {
  ViewState v = current;
  render::Scene& s = v.scene;
  auto invalid = [](std::string message) { return makeError(ErrorCode::InvalidArgument, std::move(message)); };

  if (u.field) {
    const auto it = std::find(context.fields.begin(), context.fields.end(), *u.field);
    if (it == context.fields.end()) {
      std::string known;
      for (const std::string& f : context.fields) known += (known.empty() ? "" : ", ") + f;
      return makeError(ErrorCode::NotFound,
                       "scene.field: '" + *u.field + "' is not a field of this dataset (" + known + ")");
    }
    v.field = static_cast<std::size_t>(it - context.fields.begin());
  }
  if (u.zones) {
    // Ascending and distinct, as scenes keep them; every zone listed is the same as [] (all).
    std::vector<std::size_t> zones;
    for (std::int64_t z : *u.zones) {
      if (z < 0 || static_cast<std::size_t>(z) >= context.zoneBoxes.size()) {
        return makeError(ErrorCode::NotFound, "scene.zones: " + std::to_string(z) + " is outside 0.." +
                                                  std::to_string(context.zoneBoxes.size() - 1) + " (the dataset has " +
                                                  std::to_string(context.zoneBoxes.size()) + " zones)");
      }
      zones.push_back(static_cast<std::size_t>(z));
    }
    std::sort(zones.begin(), zones.end());
    zones.erase(std::unique(zones.begin(), zones.end()), zones.end());
    if (zones.size() == context.zoneBoxes.size()) zones.clear();
    s.zones = std::move(zones);
  }
  if (u.step) s.step = static_cast<std::size_t>(*u.step);
  // An explicit step stops following unless the same delta asks to follow.
  if (u.follow) {
    v.follow = *u.follow;
  } else if (u.step) {
    v.follow = false;
  }
  if (v.follow && context.steps > 0) s.step = context.steps - 1;
  if (u.size) {
    s.width = static_cast<int>((*u.size)[0]);
    s.height = static_cast<int>((*u.size)[1]);
  }
  if (context.zoneBoxes.empty()) return invalid("scene: the dataset has no zones");
  // Camera fits frame the visible zones; distances and limits follow the whole dataset's box,
  // as the renderer resolves them.
  const grid::Aabb visible = boxOfZones(context, s.zones);
  const grid::Aabb box = boxOfZones(context, {});
  if (u.mode) {
    auto m = render::parseRenderMode(*u.mode);
    if (!m) return m.error();
    if (*m == render::RenderMode::Reference) {
      return invalid(
          "scene.mode: 'reference' is the offline CPU renderer (warpvis render --mode reference), "
          "not served interactively");
    }
    s.mode = *m;
  }
  if (u.filter) {
    auto f = render::parseFilter(*u.filter);
    if (!f) return f.error();
    s.filter = *f;
  }
  if (u.scalarPrecision) {
    auto p = parseScalarFormat(*u.scalarPrecision);
    if (!p) return invalid("scene.scalar_precision: " + p.error().message);
    s.scalarPrecision = *p;
  }
  if (u.sampleDistance) {
    if (*u.sampleDistance < 0.0) return invalid("scene.sample_distance: must be ≥ 0 (0: automatic)");
    s.sampleDistance = *u.sampleDistance;
  }
  if (u.opacityUnitDistance) {
    if (*u.opacityUnitDistance < 0.0) return invalid("scene.opacity_unit_distance: must be ≥ 0 (0: automatic)");
    s.opacityUnitDistance = *u.opacityUnitDistance;
  }
  if (u.slices) s.slices = static_cast<int>(*u.slices);
  if (u.resampled) s.resampledResolution = static_cast<int>(*u.resampled);
  if (u.background) {
    const auto rgba = [](const std::array<double, 3>& c) { return glm::dvec4(c[0], c[1], c[2], 1.0); };
    s.background = rgba(u.background->bottom);
    s.backgroundTop = u.background->top ? std::optional(rgba(*u.background->top)) : std::nullopt;
  }
  if (u.surfaces) {
    std::vector<render::Surface> surfaces;
    for (std::size_t n = 0; n < u.surfaces->size(); ++n) {
      auto surface = render::parseSurface((*u.surfaces)[n]);
      if (!surface) {
        return makeError(surface.error().code, "scene.surfaces[" + std::to_string(n) + "]: " + surface.error().message);
      }
      surfaces.push_back(*surface);
    }
    s.surfaces = std::move(surfaces);
  }
  if (u.outline) s.outline = *u.outline;
  if (u.shading) s.shading = *u.shading;
  if (u.scalarBar) s.scalarBar = *u.scalarBar;
  if (s.shading && s.mode == render::RenderMode::Resampled) {
    return invalid("scene.shading: resampled mode is not shaded; ray casting and slicing are (mode raycast or slice)");
  }
  if (u.surfaces) {
    if (auto ok = render::checkSurfaces(s.surfaces, context.zoneDims); !ok) return ok.error();
  }
  if (u.camera) {
    auto c = render::cameraFromJson(*u.camera, s.camera);
    if (!c) return makeError(c.error().code, "scene.camera: " + c.error().message);
    s.camera = *c;
  }
  if (u.view) {
    s.camera = fitted(visible, render::orbitDirection((*u.view)[0], (*u.view)[1]), s.camera, s.width, s.height);
  } else if (u.fit) {
    glm::dvec3 dir = s.camera.position - s.camera.focalPoint;
    if (!(glm::length(dir) > 0.0)) dir = render::orbitDirection(30.0, 20.0);
    s.camera = fitted(visible, dir, s.camera, s.width, s.height);
  }
  if (u.transfer) {
    auto tf = render::transferFunctionFromJson(*u.transfer);
    if (!tf) return makeError(tf.error().code, "scene.transfer: " + tf.error().message);
    s.transfer = *tf;
  }
  if (u.quality) {
    const protocol::Quality& q = *u.quality;
    if (q.format) {
      const auto format = parseImageEncoding(*q.format);
      if (!format) return invalid("scene.quality.format: '" + *q.format + "' is not jpeg, png, h264 or vp9");
      v.encode.format = *format;
    }
    if (q.jpegQuality) v.encode.quality = *q.jpegQuality;
    if (q.subsampling) {
      auto ss = encode::parseSubsampling(*q.subsampling);
      if (!ss) return makeError(ss.error().code, "scene.quality.subsampling: " + ss.error().message);
      v.encode.subsampling = *ss;
    }
    if (q.bitrateKbps) v.encode.video.bitrateKbps = *q.bitrateKbps;
    if (q.crf) v.encode.video.crf = *q.crf;
    if (q.still) {
      if (*q.still == "none") {
        v.encode.video.still.reset();
      } else {
        const auto still = parseImageEncoding(*q.still);
        if (!still || isVideo(*still))
          return invalid("scene.quality.still: '" + *q.still + "' is not jpeg, png or none");
        v.encode.video.still = *still;
      }
    }
    if (q.stillQuality) v.encode.video.stillQuality = *q.stillQuality;
    if (auto ok = encode::validate(v.encode); !ok) return invalid("scene.quality: " + ok.error().message);
  }
  if (auto ok = render::validateScene(s, context.limits, box, context.zoneBoxes.size(), context.steps); !ok) {
    return ok.error();
  }
  return v;
}

namespace {
json surfaceTexts(const std::vector<render::Surface>& surfaces) {
  json texts = json::array();
  for (const render::Surface& f : surfaces) texts.push_back(render::toString(f));
  return texts;
}

// As the scene key reads it: [r, g, b], or {"bottom", "top"} for a gradient.
json backgroundJson(const render::Scene& s) {
  const auto rgb = [](const glm::dvec4& c) { return json::array({c.r, c.g, c.b}); };
  if (s.backgroundTop) return {{"bottom", rgb(s.background)}, {"top", rgb(*s.backgroundTop)}};
  return rgb(s.background);
}
}  // namespace

grid::Aabb boxOfZones(const ViewContext& context, const std::vector<std::size_t>& zones) {
  grid::Aabb box = grid::Aabb::none();
  for (std::size_t z = 0; z < context.zoneBoxes.size(); ++z) {
    if (!zones.empty() && !std::binary_search(zones.begin(), zones.end(), z)) continue;
    box.extend(context.zoneBoxes[z]);
  }
  return box.holdsNothing() ? grid::Aabb{} : box;
}

json toJson(const ViewState& v, const ViewContext& context) {
  const render::Scene& s = v.scene;
  json zones = json::array();
  for (std::size_t z = 0; z < context.zoneBoxes.size(); ++z) {
    if (s.zones.empty() || std::binary_search(s.zones.begin(), s.zones.end(), z)) zones.push_back(z);
  }
  return {{"field", v.field < context.fields.size() ? context.fields[v.field] : std::string()},
          {"zones", zones},
          {"step", s.step},
          {"camera", render::toJson(s.camera)},
          {"transfer", render::toJson(s.transfer)},
          {"size", {s.width, s.height}},
          {"mode", render::toString(s.mode)},
          {"filter", render::toString(s.filter)},
          {"scalar_precision", toString(s.scalarPrecision)},
          {"sample_distance", s.sampleDistance},
          {"opacity_unit_distance", s.opacityUnitDistance},
          {"slices", s.slices},
          {"resampled", s.resampledResolution},
          {"background", backgroundJson(s)},
          {"surfaces", surfaceTexts(s.surfaces)},
          {"outline", s.outline},
          {"shading", s.shading},
          {"scalar_bar", s.scalarBar},
          {"quality",
           {{"format", toString(v.encode.format)},
            {"jpeg_quality", v.encode.quality},
            {"subsampling", encode::toString(v.encode.subsampling)},
            {"bitrate_kbps", v.encode.video.bitrateKbps},
            {"crf", v.encode.video.crf},
            {"still", v.encode.video.still ? toString(*v.encode.video.still) : "none"},
            {"still_quality", v.encode.video.stillQuality}}},
          {"follow", v.follow}};
}

double errorInPixels(const render::Scene& scene, const grid::Aabb& box, double worldError) {
  const render::Camera& c = scene.camera;
  if (c.projection == render::Projection::Orthographic) {
    return worldError * double(scene.height) / (2.0 * c.parallelScale);
  }
  const glm::dvec3 nearest = glm::clamp(c.position, box.lo, box.hi);
  const double diagonal = glm::length(box.size());
  // Inside the box the nearest sample is one step ahead of the camera.
  const double distance = std::max(glm::length(nearest - c.position), std::max(diagonal / 500.0, 1e-300));
  const double pixelsPerUnit =
      double(scene.height) / (2.0 * distance * std::tan((c.viewAngle * 3.14159265358979323846 / 180.0) / 2.0));
  return worldError * pixelsPerUnit;
}

}  // namespace warpvis::daemon
