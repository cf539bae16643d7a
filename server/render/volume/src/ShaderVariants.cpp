#include <warpvis/render/ShaderVariants.h>
#include <warpvis/shaders/Program.h>

#include <span>

namespace warpvis::render {

const char* toString(Pass p) {
  switch (p) {
    case Pass::Raycast: return "raycast";
    case Pass::Slice: return "slice";
    case Pass::Resampled: return "resampled";
    case Pass::Surface: return "surface";
    case Pass::Resolve: return "resolve";
    case Pass::Background: return "background";
  }
  return "?";
}

std::vector<gl::Define> ShaderFeatures::defines() const {
  std::vector<gl::Define> d;
  if (pass == Pass::Resolve || pass == Pass::Background) {
    // What lies under the volume: background.glsl's features only.
    if (surfaces) d.push_back({"SURFACES"});
    if (backgroundGradient) d.push_back({"BACKGROUND_GRADIENT"});
    return d;
  }
  if (pass == Pass::Surface) {
    // Surfaces read node values, not samples: only the table's mapping and the projection apply.
    if (logMapping) d.push_back({"LOG_MAPPING"});
    if (orthographic) d.push_back({"ORTHOGRAPHIC"});
    return d;
  }
  // Resampled grids carry their own mask and plain values: no warp features apply.
  if (pass == Pass::Resampled) d.push_back({"RESAMPLED"});
  if (stencil && pass != Pass::Resampled) d.push_back({"STENCIL"});
  if (manualFilter) d.push_back({"MANUAL_FILTER"});
  // A 16-bit scalar's affine decode folds into a linear mapping; only log10 needs it decoded.
  if (scalarFormat != ScalarFormat::Float32 && logMapping && pass != Pass::Resampled) {
    d.push_back({scalarFormat == ScalarFormat::Unorm8 ? "SCALAR_UNORM8" : "SCALAR_UNORM16"});
  }
  if (scalarMissing && scalarFormat != ScalarFormat::Float32 && pass != Pass::Resampled) {
    d.push_back({"SCALAR_MISSING"});
  }
  if (logMapping) d.push_back({"LOG_MAPPING"});
  if (orthographic) d.push_back({"ORTHOGRAPHIC"});
  if (countSamples && pass != Pass::Slice) d.push_back({"COUNT_SAMPLES"});
  if (rayBounds && pass == Pass::Raycast) d.push_back({"RAY_BOUNDS"});
  if (multiZone && pass != Pass::Resampled) d.push_back({"MULTI_ZONE"});
  if (multiZone && overlap && pass != Pass::Resampled) d.push_back({"OVERLAP"});
  if (surfaces) d.push_back({"SURFACES"});
  if (shading && pass != Pass::Resampled) d.push_back({"SHADING"});
  // Slices composite over the background in the resolve pass, not in slice.frag.
  if (backgroundGradient && pass != Pass::Slice) d.push_back({"BACKGROUND_GRADIENT"});
  return d;
}

std::string ShaderFeatures::key() const {
  std::string k = toString(pass);
  for (const gl::Define& d : defines()) k += "+" + d.name;
  return k;
}

namespace {
// Each pass's stages: the vertex file and the fragment files joined in order.
Result<gl::Program> buildPass(const ShaderFeatures& features, std::span<const gl::Define> defines,
                              const std::string& name) {
  switch (features.pass) {
    case Pass::Slice: return shaders::buildProgram("volume.vert", {"sample.glsl", "slice.frag"}, defines, name);
    case Pass::Surface: return shaders::buildProgram("surface.vert", {"sample.glsl", "surface.frag"}, defines, name);
    case Pass::Resolve:
      return shaders::buildProgram("fullscreen.vert", {"background.glsl", "resolve.frag"}, defines, name);
    case Pass::Background:
      return shaders::buildProgram("fullscreen.vert", {"background.glsl", "background.frag"}, defines, name);
    case Pass::Raycast:
    case Pass::Resampled: break;
  }
  return shaders::buildProgram("volume.vert", {"background.glsl", "sample.glsl", "raycast.frag"}, defines, name);
}
}  // namespace

Result<const gl::Program*> ProgramCache::get(const ShaderFeatures& features) {
  const std::string key = features.key();
  if (auto it = mPrograms.find(key); it != mPrograms.end()) return it->second.get();
  // The vertex stages have no features: only the fragment stage gets the defines.
  const std::vector<gl::Define> defines = features.defines();
  auto program = buildPass(features, defines, "volume " + key);
  if (!program) return program.error();
  ++mCompiles;
  auto owned = std::make_unique<gl::Program>(std::move(*program));
  const gl::Program* p = owned.get();
  mPrograms.emplace(key, std::move(owned));
  return p;
}

}  // namespace warpvis::render
