#pragma once
// The renderer's GL state, shared by VolumeRenderer.cpp (one zone, the pass) and MultiZone.cpp
// (the zone atlases and lookup grid). Private to the volume module.

#include <warpvis/gl/Gl.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/render/ZoneLayout.h>

#include "EmptySpace.h"

#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace warpvis::render {
namespace detail {

using Clock = std::chrono::steady_clock;

inline double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

inline glm::vec3 toVec3(const glm::dvec3& v) {
  return glm::vec3(v);
}

inline void setLinearClamp(GLuint tex) {
  glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(tex, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(tex, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTextureParameteri(tex, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
}

// Program uniforms by name; absent ones (compiled out of this variant) are skipped by GL (-1).
struct Uniforms {
  GLuint program;
  GLint at(const char* name) const { return glGetUniformLocation(program, name); }
  void set(const char* name, float v) const { glProgramUniform1f(program, at(name), v); }
  void set(const char* name, const glm::vec2& v) const { glProgramUniform2f(program, at(name), v.x, v.y); }
  void set(const char* name, const glm::vec3& v) const { glProgramUniform3f(program, at(name), v.x, v.y, v.z); }
  void set(const char* name, const glm::vec4& v) const { glProgramUniform4f(program, at(name), v.x, v.y, v.z, v.w); }
  void set(const char* name, const glm::ivec3& v) const { glProgramUniform3i(program, at(name), v.x, v.y, v.z); }
  void set(const char* name, const glm::mat4& m) const {
    glProgramUniformMatrix4fv(program, at(name), 1, GL_FALSE, glm::value_ptr(m));
  }
  // background.glsl's uniforms (those a variant left out are ignored: location -1).
  void setBackground(const Scene& scene) const {
    set("uBackground", glm::vec4(scene.background));
    if (!scene.backgroundTop) return;
    set("uBackgroundTop", glm::vec4(*scene.backgroundTop));
    set("uBackgroundRows", static_cast<float>(std::max(scene.height - 1, 1)));
  }
};

// What setVolume and setVolumes check of a zone and its warp; `name` names the zone in errors.
Result<void> checkZoneVolume(const grid::Zone& zone, const warp::Warp& warp, const std::string& name);

}  // namespace detail

struct VolumeRenderer::Gpu {
  gl::VertexArray vao;
  gl::Texture warp{gl::NoCreate};
  std::optional<warp::Storage> warpPrecision;
  glm::vec3 warpScale{1.0f}, warpBias{0.0f};
  gl::Texture scalar{gl::NoCreate};
  std::optional<ScalarFormat> scalarFormat;  // the scalar texture's storage
  std::optional<std::uint64_t> scalarStep;   // the step the scalar texture holds
  glm::dvec2 scalarDecode{1.0, 0.0};         // value = x · texel + y
  bool scalarMissing = false;                // unorm code 0 marks NaN
  // Pixel-unpack buffers for scalar uploads, used in turn.
  std::array<gl::Buffer, 2> unpack{gl::Buffer(gl::NoCreate), gl::Buffer(gl::NoCreate)};
  int unpackNext = 0;
  gl::Texture resampled{gl::NoCreate};
  std::optional<std::uint64_t> resampledStep;
  int resampledSide = 0;
  gl::Texture table{gl::Texture(GL_TEXTURE_1D)};
  std::vector<double> tableKey;
  gl::Renderbuffer color{gl::NoCreate};
  gl::Texture accumulation{gl::NoCreate};
  gl::Framebuffer fbo{gl::NoCreate}, accumulationFbo{gl::NoCreate};
  gl::Buffer pbo{gl::NoCreate};
  gl::Buffer counter{gl::NoCreate};
  // Empty-space skipping: occupied bricks (per zone), their instance buffer, the per-pixel
  // (entry, -exit) target and the programs that draw it (perspective, orthographic).
  std::optional<detail::Bricks> bricks;
  gl::Buffer brickBuffer{gl::NoCreate};
  gl::VertexArray brickVao{gl::NoCreate};
  gl::Texture bounds{gl::NoCreate};
  gl::Framebuffer boundsFbo{gl::NoCreate};
  std::array<gl::Program, 2> brickPrograms{gl::Program(gl::NoCreate), gl::Program(gl::NoCreate)};
  // Surfaces: the mesh (and the key of the scene parts it was built from) and the pass's targets
  // (the lit surfaces on transparent, the rays' end t, its own depth buffer).
  std::string surfaceKey;
  gl::Buffer surfaceVertices{gl::NoCreate}, surfaceIndices{gl::NoCreate};
  gl::VertexArray surfaceVao{gl::NoCreate};
  GLsizei surfaceTriangleIndices = 0, surfaceLineIndices = 0;
  gl::Texture surfaceColor{gl::NoCreate}, surfaceT{gl::NoCreate};
  gl::Renderbuffer surfaceDepth{gl::NoCreate};
  gl::Framebuffer surfaceFbo{gl::NoCreate};
  int width = 0, height = 0;
  double uploadSeconds = 0.0;
};

// setVolumes with several zones: atlases of every zone, the visible zones' lookup grid.
struct VolumeRenderer::MultiZone {
  std::vector<ZoneVolume> zones;                    // origins filled in
  grid::Aabb box;                                   // of all zones: the camera's and the distances' box
  std::vector<detail::Bricks> bricks;               // per zone, relative to its own box
  std::vector<std::vector<float>> values;           // per zone: the step set by setScalars
  std::vector<std::optional<std::uint64_t>> steps;  // per zone: that step's id
  AtlasPlan warpPlan, scalarPlan;                   // scalarPlan also lays out the cell ranks

  gl::Texture warpAtlas{gl::NoCreate};
  std::optional<warp::Storage> warpPrecision;
  std::vector<glm::vec3> warpScale, warpBias;  // per zone: (s,t,r) = bias + scale · texel
  gl::Texture scalarAtlas{gl::NoCreate};
  std::optional<ScalarFormat> scalarFormat;
  std::vector<std::optional<std::uint64_t>> gpuSteps;  // per zone: the step its atlas region holds
  // Float values quantised here: value = x · texel + y over the visible zones `decodeZones`.
  glm::dvec2 decode{1.0, 0.0};
  bool missing = false;
  std::vector<std::size_t> decodeZones;
  // Per zone: set when its step came prepared (setScalars(zone, ScalarUpload)), with its decode.
  struct PreparedZone {
    ScalarFormat format = ScalarFormat::Float32;
    glm::dvec2 decode{1.0, 0.0};
    bool missing = false;
    bool operator==(const PreparedZone&) const = default;
  };
  std::vector<std::optional<PreparedZone>> prepared;
  std::vector<bool> valuesHaveNaN;  // per zone: its float values hold NaN (quantised: code 0)
  gl::Texture rankAtlas{gl::NoCreate};
  gl::Buffer params{gl::NoCreate};

  // The visible zones' layout.
  std::optional<std::vector<std::size_t>> visible;
  bool overlap = false, exterior = false;
  ZoneLookup lookup;
  gl::Texture lookupTexture{gl::NoCreate};
  gl::Buffer lookupList{gl::NoCreate};
};

}  // namespace warpvis::render
