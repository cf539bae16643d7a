#include <warpvis/render/Scene.h>

#include "Format.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>

namespace warpvis::render {
namespace {

using detail::num;

// Looks `text` up among (word, value) pairs; the error lists the accepted words.
template <class E>
Result<E> parseWord(const std::string& text, const char* what, std::initializer_list<std::pair<const char*, E>> words) {
  std::string known;
  for (const auto& [word, value] : words) {
    if (text == word) return value;
    known += (known.empty() ? "" : ", ") + std::string(word);
  }
  return makeError(ErrorCode::InvalidArgument, std::string(what) + " '" + text + "' is not one of " + known);
}

// "scene.<field>: <v> is outside lo..hi"; above the limit is LimitExceeded, below it a bad value.
Result<void> checkRange(const char* field, std::int64_t v, std::int64_t lo, std::int64_t hi) {
  if (v >= lo && v <= hi) return {};
  return makeError(v > hi ? ErrorCode::LimitExceeded : ErrorCode::InvalidArgument,
                   std::string("scene.") + field + ": " + std::to_string(v) + " is outside " + std::to_string(lo) +
                       ".." + std::to_string(hi));
}

Result<void> checkDistance(const char* field, double v) {
  if (std::isfinite(v) && v >= 0.0) return {};
  return makeError(ErrorCode::InvalidArgument,
                   std::string("scene.") + field + ": " + num(v) + " is not a finite number ≥ 0 (0: automatic)");
}

Result<void> checkIndex(const char* field, std::size_t v, std::size_t count, const char* what) {
  if (v < count) return {};
  if (count == 0) {
    return makeError(ErrorCode::NotFound, std::string("scene.") + field + ": " + std::to_string(v) +
                                              " is out of range (the dataset has no " + what + "s)");
  }
  return makeError(ErrorCode::NotFound, std::string("scene.") + field + ": " + std::to_string(v) + " is outside 0.." +
                                            std::to_string(count - 1) + " (the dataset has " + std::to_string(count) +
                                            " " + what + (count == 1 ? "" : "s") + ")");
}

}  // namespace

const char* toString(RenderMode m) {
  switch (m) {
    case RenderMode::Raycast: return "raycast";
    case RenderMode::Slice: return "slice";
    case RenderMode::Resampled: return "resampled";
    case RenderMode::Reference: return "reference";
  }
  return "?";
}

Result<RenderMode> parseRenderMode(const std::string& text) {
  return parseWord<RenderMode>(text, "render mode",
                               {{"raycast", RenderMode::Raycast},
                                {"slice", RenderMode::Slice},
                                {"resampled", RenderMode::Resampled},
                                {"reference", RenderMode::Reference}});
}

const char* toString(Filter f) {
  switch (f) {
    case Filter::Auto: return "auto";
    case Filter::Hardware: return "hardware";
    case Filter::Manual: return "manual";
  }
  return "?";
}

Result<Filter> parseFilter(const std::string& text) {
  return parseWord<Filter>(text, "filter",
                           {{"auto", Filter::Auto}, {"hardware", Filter::Hardware}, {"manual", Filter::Manual}});
}

const char* warpPrecisionName(warp::Storage s) {
  return s == warp::Storage::Float32 ? "float32" : "unorm16";
}

Result<warp::Storage> parseWarpPrecision(const std::string& text) {
  return parseWord<warp::Storage>(text, "precision",
                                  {{"float32", warp::Storage::Float32}, {"unorm16", warp::Storage::Unorm16}});
}

double frameSamples(const Scene& scene, const grid::Aabb& box) {
  // Slicing draws every slice over the pixels it covers; the others march each ray.
  const double pixels = double(scene.width) * double(scene.height);
  if (scene.mode == RenderMode::Slice) return double(scene.slices) * pixels;
  const Scene resolved = resolveScene(scene, box);
  return box.diagonal() / resolved.sampleDistance * pixels;
}

Result<void> validateScene(const Scene& scene, const SceneLimits& limits, const grid::Aabb& box, std::size_t zones,
                           std::size_t steps) {
  if (auto r = checkIndex("zone", scene.zone, zones, "zone"); !r) return r;
  for (std::size_t n = 0; n < scene.zones.size(); ++n) {
    if (auto r = checkIndex("zones", scene.zones[n], zones, "zone"); !r) return r;
    if (n > 0 && scene.zones[n] <= scene.zones[n - 1]) {
      return makeError(ErrorCode::InvalidArgument, "scene.zones: " + std::to_string(scene.zones[n]) + " after " +
                                                       std::to_string(scene.zones[n - 1]) +
                                                       " (the list must be ascending, each zone once)");
    }
  }
  if (auto r = checkIndex("step", scene.step, steps, "time step"); !r) return r;
  if (auto r = checkRange("width", scene.width, 1, limits.maxWidth); !r) return r;
  if (auto r = checkRange("height", scene.height, 1, limits.maxHeight); !r) return r;
  const std::int64_t pixels = std::int64_t{scene.width} * scene.height;
  if (pixels > limits.maxPixels) {
    return makeError(ErrorCode::LimitExceeded, "scene.width × scene.height: " + std::to_string(scene.width) + "×" +
                                                   std::to_string(scene.height) + " = " + std::to_string(pixels) +
                                                   " pixels exceed the limit of " + std::to_string(limits.maxPixels));
  }
  if (auto r = validateCamera(scene.camera); !r) return r;
  if (auto r = validateTransferFunction(scene.transfer); !r) return r;
  if (auto r = checkDistance("sample_distance", scene.sampleDistance); !r) return r;
  if (auto r = checkDistance("opacity_unit_distance", scene.opacityUnitDistance); !r) return r;
  if (auto r = checkRange("slices", scene.slices, 1, limits.maxSlices); !r) return r;
  for (int c = 0; c < 4; ++c) {
    const double v = scene.background[c];
    if (!(v >= 0.0 && v <= 1.0)) {
      return makeError(ErrorCode::InvalidArgument,
                       "scene.background[" + std::to_string(c) + "]: " + num(v) + " is outside 0..1");
    }
    if (!scene.backgroundTop) continue;
    const double top = (*scene.backgroundTop)[c];
    if (!(top >= 0.0 && top <= 1.0)) {
      return makeError(ErrorCode::InvalidArgument,
                       "scene.background.top[" + std::to_string(c) + "]: " + num(top) + " is outside 0..1");
    }
  }
  if (!std::isfinite(scene.errorTarget) || !(scene.errorTarget >= 0.0)) {
    return makeError(ErrorCode::InvalidArgument, "scene.error_target: " + num(scene.errorTarget) +
                                                     " is not a finite number ≥ 0 (texels; 0: 1/256)");
  }
  if (auto r = checkRange("resampled_resolution", scene.resampledResolution, 2, limits.maxResampledResolution); !r)
    return r;
  // The surfaces' zones and planes are checked against the zones' dims where those are known
  // (checkSurfaces); here only their count.
  if (scene.surfaces.size() > kMaxSurfaces) {
    return makeError(ErrorCode::LimitExceeded, "scene.surfaces: " + std::to_string(scene.surfaces.size()) +
                                                   " surfaces, at most " + std::to_string(kMaxSurfaces));
  }
  for (std::size_t n = 0; n < scene.surfaces.size(); ++n) {
    const Surface& f = scene.surfaces[n];
    for (int c = 0; c < 3; ++c) {
      if (!(f.color[c] >= 0.0 && f.color[c] <= 1.0)) {
        return makeError(ErrorCode::InvalidArgument, "scene.surfaces[" + std::to_string(n) + "].color[" +
                                                         std::to_string(c) + "]: " + num(f.color[c]) +
                                                         " is outside 0..1");
      }
    }
  }

  // The automatic distances come from the box, so an empty box leaves them 0: report the cause.
  const double diagonal = box.diagonal();
  if (!(diagonal > 0.0) || !std::isfinite(diagonal)) {
    return makeError(ErrorCode::InvalidArgument,
                     "volume box: diagonal " + num(diagonal) + " is not positive; sample distances cannot be set");
  }
  const Scene resolved = resolveScene(scene, box);
  const double samples = diagonal / resolved.sampleDistance;
  if (!(samples <= static_cast<double>(limits.maxSamplesPerRay))) {
    return makeError(ErrorCode::LimitExceeded, "scene.sample_distance: " + num(resolved.sampleDistance) + " gives " +
                                                   num(std::ceil(samples)) + " samples along the box diagonal " +
                                                   num(diagonal) + "; the limit is " +
                                                   std::to_string(limits.maxSamplesPerRay));
  }
  const double samplesPerFrame = frameSamples(scene, box);
  if (!(samplesPerFrame <= static_cast<double>(limits.maxSamplesPerFrame))) {
    return makeError(
        ErrorCode::LimitExceeded,
        "scene: " + std::to_string(pixels) + " pixels × " +
            (scene.mode == RenderMode::Slice
                 ? std::to_string(scene.slices) + " slices"
                 : num(std::ceil(samples)) + " samples a ray (sample_distance " + num(resolved.sampleDistance) + ")") +
            " is " + num(samplesPerFrame) + " samples a frame, over the limit of " +
            std::to_string(limits.maxSamplesPerFrame) + ": use a smaller size or a larger sample_distance");
  }
  if (scene.mode == RenderMode::Resampled) {
    // The lattice: resampled_resolution points along the box's longest side, the others in
    // proportion (at least 2), as render::ResampledLattice builds it.
    const glm::dvec3 e = box.size();
    const double longest = std::max({e.x, e.y, e.z});
    double points = 1.0;
    for (int a = 0; a < 3; ++a) points *= std::max(2.0, std::ceil(scene.resampledResolution * e[a] / longest));
    if (!(points <= static_cast<double>(limits.maxResampledPoints))) {
      return makeError(ErrorCode::LimitExceeded,
                       "scene.resampled_resolution: " + std::to_string(scene.resampledResolution) + " gives " +
                           num(points) + " lattice points over this box, over the limit of " +
                           std::to_string(limits.maxResampledPoints));
    }
  }
  if (!(resolved.opacityUnitDistance > 0.0)) {
    return makeError(ErrorCode::InvalidArgument,
                     "scene.opacity_unit_distance: " + num(resolved.opacityUnitDistance) + " is not positive");
  }
  return {};
}

glm::dvec4 backgroundAt(const Scene& scene, int row) {
  if (!scene.backgroundTop) return scene.background;
  // The GPU's gl_FragCoord.y - 0.5 is the row from the bottom: height - 1 - row.
  const double fromBottom = double(scene.height - 1 - row) / double(std::max(scene.height - 1, 1));
  return scene.background + std::clamp(fromBottom, 0.0, 1.0) * (*scene.backgroundTop - scene.background);
}

Scene resolveScene(const Scene& scene, const grid::Aabb& box) {
  Scene s = scene;
  const double diagonal = box.diagonal();
  if (!(diagonal > 0.0) || !std::isfinite(diagonal)) return s;  // left for validateScene to report
  if (s.sampleDistance == 0.0) s.sampleDistance = diagonal / 500.0;
  if (s.opacityUnitDistance == 0.0) s.opacityUnitDistance = diagonal / 60.0;
  return s;
}

Filter effectiveFilter(const Scene& scene) {
  if (scene.filter != Filter::Auto) return scene.filter;
  // Hardware filtering weighs texels with 8-bit fractions: errors below 1/256 texel need fp32.
  return scene.errorTarget > 0.0 && scene.errorTarget < 1.0 / 256.0 ? Filter::Manual : Filter::Hardware;
}

}  // namespace warpvis::render
