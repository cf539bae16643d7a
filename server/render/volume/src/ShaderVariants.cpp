#include <warpvis/render/ShaderVariants.h>
#include <warpvis/shaders/Shaders.h>

#include <array>

namespace warpvis::render {

const char* toString(Pass p) {
  switch (p) {
    case Pass::Raycast: return "raycast";
    case Pass::Slice: return "slice";
    case Pass::Resampled: return "resampled";
  }
  return "?";
}

std::vector<gl::Define> ShaderFeatures::defines() const {
  std::vector<gl::Define> d;
  // Resampled grids carry their own mask and plain values: no warp features apply.
  if (pass == Pass::Resampled) d.push_back({"RESAMPLED"});
  if (stencil && pass != Pass::Resampled) d.push_back({"STENCIL"});
  if (manualFilter) d.push_back({"MANUAL_FILTER"});
  // A 16-bit scalar's affine decode folds into a linear mapping; only log10 needs it decoded.
  if (scalarUnorm16 && logMapping && pass != Pass::Resampled) d.push_back({"SCALAR_UNORM16"});
  if (logMapping) d.push_back({"LOG_MAPPING"});
  if (orthographic) d.push_back({"ORTHOGRAPHIC"});
  if (countSamples && pass != Pass::Slice) d.push_back({"COUNT_SAMPLES"});
  if (rayBounds && pass == Pass::Raycast) d.push_back({"RAY_BOUNDS"});
  return d;
}

std::string ShaderFeatures::key() const {
  std::string k = toString(pass);
  for (const gl::Define& d : defines()) k += "+" + d.name;
  return k;
}

Result<VariantSources> variantSources(const ShaderFeatures& features) {
  auto vert = shaders::load("volume.vert");
  if (!vert) return vert.error();
  auto sample = shaders::load("sample.glsl");
  if (!sample) return sample.error();
  auto main = shaders::load(features.pass == Pass::Slice ? "slice.frag" : "raycast.frag");
  if (!main) return main.error();
  VariantSources s;
  s.defines = features.defines();
  s.vertex = {gl::SourceFile{vert->name, vert->text}};
  s.fragment = {gl::SourceFile{sample->name, sample->text}, gl::SourceFile{main->name, main->text}};
  return s;
}

Result<const gl::Program*> ProgramCache::get(const ShaderFeatures& features) {
  const std::string key = features.key();
  if (auto it = mPrograms.find(key); it != mPrograms.end()) return it->second.get();
  auto sources = variantSources(features);
  if (!sources) return sources.error();
  // The vertex stage has no features: it is compiled without defines.
  auto vs = gl::compileShader(GL_VERTEX_SHADER, {}, sources->vertex);
  if (!vs) return vs.error();
  auto fs = gl::compileShader(GL_FRAGMENT_SHADER, sources->defines, sources->fragment);
  if (!fs) return fs.error();
  const std::array<const gl::Shader*, 2> stages{&*vs, &*fs};
  auto program = gl::linkProgram(stages, "volume " + key);
  if (!program) return program.error();
  ++mCompiles;
  auto owned = std::make_unique<gl::Program>(std::move(*program));
  const gl::Program* p = owned.get();
  mPrograms.emplace(key, std::move(owned));
  return p;
}

}  // namespace warpvis::render
