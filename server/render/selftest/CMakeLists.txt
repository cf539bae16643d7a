warpvis_add_library(warpvis_selftest
  SOURCES src/TestPattern.cpp
  PUBLIC_DEPS warpvis::warpvis_core
  PRIVATE_DEPS warpvis::warpvis_gl warpvis::warpvis_shaders)
