warpvis_add_library(warpvis_egl
  SOURCES src/EglContext.cpp
  PUBLIC_DEPS warpvis::warpvis_core
  PRIVATE_DEPS OpenGL::EGL OpenGL::OpenGL)
