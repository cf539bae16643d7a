#include <warpvis/gl/ShaderBuild.h>

#include <sstream>

namespace warpvis::gl {
namespace {

std::string infoLog(GLuint id, bool isProgram) {
  GLint length = 0;
  if (isProgram) {
    glGetProgramiv(id, GL_INFO_LOG_LENGTH, &length);
  } else {
    glGetShaderiv(id, GL_INFO_LOG_LENGTH, &length);
  }
  if (length <= 1) return "(the driver gave no log)";
  std::string log(static_cast<size_t>(length), '\0');
  GLsizei written = 0;
  if (isProgram) {
    glGetProgramInfoLog(id, length, &written, log.data());
  } else {
    glGetShaderInfoLog(id, length, &written, log.data());
  }
  log.resize(static_cast<size_t>(written));
  return log;
}

}  // namespace

const char* stageName(GLenum stage) {
  switch (stage) {
    case GL_VERTEX_SHADER: return "vertex";
    case GL_FRAGMENT_SHADER: return "fragment";
    case GL_GEOMETRY_SHADER: return "geometry";
    case GL_COMPUTE_SHADER: return "compute";
    case GL_TESS_CONTROL_SHADER: return "tessellation control";
    case GL_TESS_EVALUATION_SHADER: return "tessellation evaluation";
    default: return "unknown-stage";
  }
}

std::string composeSource(std::span<const Define> defines, std::span<const SourceFile> files, int glslVersion) {
  std::ostringstream s;
  s << "#version " << glslVersion << " core\n";
  for (const Define& d : defines) s << "#define " << d.name << ' ' << d.value << '\n';
  // Source string 0 is this preamble; file k (0-based) becomes source string k + 1.
  for (size_t k = 0; k < files.size(); ++k) {
    s << "#line 1 " << (k + 1) << '\n' << files[k].text;
    if (files[k].text.empty() || files[k].text.back() != '\n') s << '\n';
  }
  return s.str();
}

Result<Shader> compileShader(GLenum stage, std::span<const Define> defines, std::span<const SourceFile> files) {
  const std::string source = composeSource(defines, files);
  Shader shader(stage);
  if (!shader)
    return makeError(ErrorCode::Internal, std::string("glCreateShader failed for a ") + stageName(stage) + " shader");
  const char* text = source.c_str();
  glShaderSource(shader.id(), 1, &text, nullptr);
  glCompileShader(shader.id());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return shader;

  std::ostringstream msg;
  msg << "compiling the " << stageName(stage) << " shader from";
  for (const SourceFile& f : files) msg << ' ' << f.name;
  msg << " failed:\n" << infoLog(shader.id(), false) << "\nsource strings: 0 = #version and #defines";
  for (size_t k = 0; k < files.size(); ++k) msg << ", " << (k + 1) << " = " << files[k].name;
  return makeError(ErrorCode::BadData, msg.str());
}

Result<Program> linkProgram(std::span<const Shader* const> shaders, std::string_view programName) {
  Program program;
  for (const Shader* s : shaders) glAttachShader(program.id(), s->id());
  glLinkProgram(program.id());
  for (const Shader* s : shaders) glDetachShader(program.id(), s->id());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  if (ok == GL_TRUE) return program;
  return makeError(ErrorCode::BadData,
                   "linking program '" + std::string(programName) + "' failed:\n" + infoLog(program.id(), true));
}

}  // namespace warpvis::gl
