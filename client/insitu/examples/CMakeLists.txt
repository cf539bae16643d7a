# The example simulation (a library, so the tests run the same solver) and its executable.
warpvis_add_library(warpvis_insitu_example
  SOURCES AdvectionDiffusion.cpp
  PUBLIC_DEPS warpvis::warpvis_grid)
target_include_directories(warpvis_insitu_example PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(warpvis-insitu-example main.cpp)
target_link_libraries(warpvis-insitu-example PRIVATE warpvis::build_options warpvis::warpvis_insitu_example
  warpvis::warpvis_insitu CLI11::CLI11)
