#pragma once
// A linked vertex + fragment program from built-in shader files: the one place that loads,
// composes, compiles and links, so every program's errors name its files the same way.

#include <warpvis/gl/ShaderBuild.h>

#include <initializer_list>
#include <span>
#include <string_view>

namespace warpvis::shaders {

// `fragmentFiles` are concatenated in order (e.g. sample.glsl, raycast.frag); `fragmentDefines`
// select the fragment stage's variant. `name` names the program in link errors.
Result<gl::Program> buildProgram(std::string_view vertexFile, std::initializer_list<std::string_view> fragmentFiles,
                                 std::span<const gl::Define> fragmentDefines, std::string_view name);

}  // namespace warpvis::shaders
