#pragma once
// Shader variants compiled from what a scene needs. Each feature is a preprocessor define of
// shaders/sample.glsl, raycast.frag and slice.frag; a feature the scene does not use is not in
// the compiled program at all (its uniforms vanish, which tests check). Programs are cached by
// feature set, so a scene change that keeps the features compiles nothing.

#include <warpvis/gl/Objects.h>
#include <warpvis/gl/ShaderBuild.h>
#include <warpvis/render/ScalarUpload.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace warpvis::render {

// Surface: the surfaces and outline of a scene (surface.vert/.frag), drawn before the volume.
// Resolve: the background (and surfaces) under the slices' accumulation (resolve.frag).
// Background: the ray caster's target filled with what the volume composites over, where that is
// more than one colour (background.frag; one colour is a clear).
enum class Pass { Raycast, Slice, Resampled, Surface, Resolve, Background };
const char* toString(Pass p);

struct ShaderFeatures {
  Pass pass = Pass::Raycast;
  bool stencil = false;       // the grid's box has exterior voxels
  bool manualFilter = false;  // fp32 trilinear weights from 8 texelFetch
  // The scalar texels' format: a unorm decode is folded into the table mapping, and only log
  // mapping compiles it in (SCALAR_UNORM8 / SCALAR_UNORM16).
  ScalarFormat scalarFormat = ScalarFormat::Float32;
  bool scalarMissing = false;  // unorm code 0 marks NaN: SCALAR_MISSING
  bool logMapping = false;     // transfer function indexed by log10(value)
  bool orthographic = false;
  bool countSamples = false;  // benchmark counter of sample() calls
  bool rayBounds = false;     // raycast: march only between the first and last occupied brick
  // Several zones in one pass: each sample tests the zones a lookup grid lists for it.
  bool multiZone = false;
  bool overlap = false;  // multiZone with zones overlapping in volume: the overlap rule ranks them
  // The scene has surfaces: rays (and slices) end where the surface pass says and composite
  // over its colour instead of the background (SURFACES).
  bool surfaces = false;
  // Gradient lighting of the volume's samples (SHADING; warp-texture passes, not resampled).
  bool shading = false;
  // The background is a vertical gradient (BACKGROUND_GRADIENT; the passes that draw it).
  bool backgroundGradient = false;

  std::vector<gl::Define> defines() const;
  std::string key() const;  // e.g. "raycast+STENCIL+RAY_BOUNDS"
  bool operator==(const ShaderFeatures&) const = default;
};

class ProgramCache {
 public:
  // The linked program of a variant, compiled on first use.
  Result<const gl::Program*> get(const ShaderFeatures& features);
  std::size_t size() const { return mPrograms.size(); }
  int compiles() const { return mCompiles; }

 private:
  std::map<std::string, std::unique_ptr<gl::Program>> mPrograms;
  int mCompiles = 0;
};

}  // namespace warpvis::render
