# warpvisd's engine as a library (sessions, scheduling, dataset store, metrics), so the
# integration tests run the whole daemon in-process; main.cpp only parses flags.
warpvis_add_library(warpvis_daemon
  SOURCES src/Metrics.cpp src/ViewState.cpp src/DatasetStore.cpp src/GridGenerations.cpp src/FrameScheduler.cpp src/GlFrameRenderer.cpp src/RenderService.cpp
          src/ClientSession.cpp
          src/Daemon.cpp src/LiveDatasets.cpp
  PUBLIC_DEPS warpvis::warpvis_stream warpvis::warpvis_service warpvis::warpvis_protocol warpvis::warpvis_catalog warpvis::warpvis_dataset
              warpvis::warpvis_warp warpvis::warpvis_scene warpvis::warpvis_overlay warpvis::warpvis_encode warpvis::warpvis_egl
  PRIVATE_DEPS warpvis::warpvis_volume warpvis::warpvis_pipeline warpvis::warpvis_selftest warpvis::warpvis_web)

add_executable(warpvisd main.cpp)
target_link_libraries(warpvisd PRIVATE warpvis::build_options warpvis::warpvis_daemon warpvis::warpvis_grid
  CLI11::CLI11)
install(TARGETS warpvisd RUNTIME DESTINATION bin)
