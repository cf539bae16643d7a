warpvis_add_library(warpvis_gl
  SOURCES src/Gl.cpp src/Objects.cpp src/ShaderBuild.cpp src/Readback.cpp
  PUBLIC_DEPS warpvis::warpvis_core OpenGL::OpenGL)
