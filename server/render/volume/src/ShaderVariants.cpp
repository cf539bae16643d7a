#include <warpvis/render/ShaderVariants.h>
#include <warpvis/shaders/Program.h>

namespace warpvis::render {

const char* toString(ScalarFormat f) {
  switch (f) {
    case ScalarFormat::Unorm8: return "unorm8";
    case ScalarFormat::Unorm16: return "unorm16";
    case ScalarFormat::Float32: return "float32";
  }
  return "?";
}

const char* toString(Pass p) {
  switch (p) {
    case Pass::Raycast: return "raycast";
    case Pass::Slice: return "slice";
    case Pass::Resampled: return "resampled";
    case Pass::Surface: return "surface";
  }
  return "?";
}

std::vector<gl::Define> ShaderFeatures::defines() const {
  std::vector<gl::Define> d;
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
  return d;
}

std::string ShaderFeatures::key() const {
  std::string k = toString(pass);
  for (const gl::Define& d : defines()) k += "+" + d.name;
  return k;
}

namespace {
const char* fragmentFile(const ShaderFeatures& features) {
  switch (features.pass) {
    case Pass::Slice: return "slice.frag";
    case Pass::Surface: return "surface.frag";
    default: return "raycast.frag";
  }
}
}  // namespace

Result<const gl::Program*> ProgramCache::get(const ShaderFeatures& features) {
  const std::string key = features.key();
  if (auto it = mPrograms.find(key); it != mPrograms.end()) return it->second.get();
  // The vertex stages have no features: only the fragment stage gets the defines.
  const std::vector<gl::Define> defines = features.defines();
  const char* vertex = features.pass == Pass::Surface ? "surface.vert" : "volume.vert";
  auto program = shaders::buildProgram(vertex, {"sample.glsl", fragmentFile(features)}, defines, "volume " + key);
  if (!program) return program.error();
  ++mCompiles;
  auto owned = std::make_unique<gl::Program>(std::move(*program));
  const gl::Program* p = owned.get();
  mPrograms.emplace(key, std::move(owned));
  return p;
}

}  // namespace warpvis::render
