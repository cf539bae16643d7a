#include <warpvis/gl/Gl.h>

#include <string>

namespace warpvis::gl {

const char* errorName(GLenum error) {
  switch (error) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    default: return "unknown GL error";
  }
}

Result<void> checkError(std::string_view what) {
  std::string codes;
  // glGetError returns one flag per call; a bounded loop avoids spinning on a lost context.
  for (int i = 0; i < 16; ++i) {
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR) break;
    if (!codes.empty()) codes += ", ";
    codes += errorName(e);
  }
  if (codes.empty()) return {};
  return makeError(ErrorCode::Internal, std::string(what) + ": " + codes);
}

}  // namespace warpvis::gl
