# GLSL sources: embedded into warpvis_shaders and validated offline with glslangValidator.
set(WARPVIS_SHADER_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/fullscreen.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/test_pattern.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/volume.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/sample.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/raycast.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/slice.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/background.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/background.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/resolve.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/bricks.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/bricks.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/warp_probe.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/surface.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/surface.frag)
set(WARPVIS_SHADER_FILES ${WARPVIS_SHADER_FILES} PARENT_SCOPE)

warpvis_add_library(warpvis_shaders
  SOURCES src/Shaders.cpp src/Program.cpp
  PUBLIC_DEPS warpvis::warpvis_core warpvis::warpvis_gl)
warpvis_embed_files(warpvis_shaders NAMESPACE warpvis::shaders
  BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR} FILES ${WARPVIS_SHADER_FILES})
