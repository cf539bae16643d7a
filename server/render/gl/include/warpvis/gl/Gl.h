#pragma once
// The one place that includes the OpenGL 4.5 core API. Entry points come straight from
// libglvnd's libOpenGL, which dispatches to whichever vendor owns the current EGL context
// (Mesa or NVIDIA), so no loader is needed.

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <warpvis/core/Result.h>

#include <GL/glcorearb.h>

#include <string_view>

namespace warpvis::gl {

// Name of a glGetError() code, e.g. "GL_INVALID_OPERATION".
const char* errorName(GLenum error);

// Drains glGetError(); an error naming `what` and every pending code when any was set.
Result<void> checkError(std::string_view what);

}  // namespace warpvis::gl
