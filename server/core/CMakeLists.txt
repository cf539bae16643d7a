configure_file(Version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/warpvis/core/Version.h @ONLY)
warpvis_add_library(warpvis_core
  SOURCES src/Result.cpp src/Log.cpp src/Environment.cpp src/ScalarFormat.cpp src/ImageEncoding.cpp src/FileLock.cpp
  PUBLIC_DEPS Threads::Threads)
target_include_directories(warpvis_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
