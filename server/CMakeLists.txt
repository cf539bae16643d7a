add_subdirectory(core)
add_subdirectory(grid)
add_subdirectory(image)
add_subdirectory(warp)
add_subdirectory(render/egl)
add_subdirectory(render/gl)
add_subdirectory(render/selftest)
add_subdirectory(render/scene)
add_subdirectory(render/overlay)
add_subdirectory(render/reference)
add_subdirectory(service)
add_subdirectory(dataset)
add_subdirectory(render/volume)
add_subdirectory(pipeline)
add_subdirectory(stream)
add_subdirectory(encode)
add_subdirectory(catalog)
add_subdirectory(report)

add_subdirectory(daemon)

add_executable(warpvis tool/main.cpp tool/InfoCommand.cpp tool/MakeGridCommand.cpp tool/WarpCommand.cpp
  tool/LoadGrid.cpp tool/CompareCommand.cpp tool/RenderCommand.cpp tool/PlayCommand.cpp tool/ReportCommand.cpp)
target_link_libraries(warpvis PRIVATE warpvis::build_options warpvis::warpvis_egl warpvis::warpvis_selftest
  warpvis::warpvis_grid warpvis::warpvis_grid_cgns warpvis::warpvis_grid_vtk warpvis::warpvis_dataset
  warpvis::warpvis_warp warpvis::warpvis_image warpvis::warpvis_volume warpvis::warpvis_playback warpvis::warpvis_reference
  warpvis::warpvis_report warpvis::warpvis_encode warpvis::warpvis_pipeline warpvis::warpvis_overlay
  nlohmann_json::nlohmann_json CLI11::CLI11)
install(TARGETS warpvis RUNTIME DESTINATION bin)
