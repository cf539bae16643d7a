#pragma once
// Compiling and linking GLSL from named source pieces. A shader is the `#version` line, the
// variant's `#define`s, then each source file; `#line 1 N` before file N makes the compiler's log
// name source string N, and the error lists which file each N is.

#include <warpvis/gl/Objects.h>

#include <span>
#include <string>
#include <vector>

namespace warpvis::gl {

struct SourceFile {
  std::string name;  // shown in errors, e.g. "shaders/raycast.frag"
  std::string text;  // without a #version line
};

struct Define {
  std::string name;
  std::string value = "1";
};

// The full text handed to the compiler (also what tests inspect to see a feature left out).
std::string composeSource(std::span<const Define> defines, std::span<const SourceFile> files, int glslVersion = 450);

// Compiles one stage; on failure the error carries the GLSL log and the file names.
Result<Shader> compileShader(GLenum stage, std::span<const Define> defines, std::span<const SourceFile> files);

// Links compiled stages; on failure the error carries the link log.
Result<Program> linkProgram(std::span<const Shader* const> shaders, std::string_view programName);

const char* stageName(GLenum stage);

}  // namespace warpvis::gl
