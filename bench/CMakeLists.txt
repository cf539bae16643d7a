# Google Benchmark programs. They read the real datasets from $WARPVIS_DATA (default
# ../shared/data) and skip a case with a message when it is absent. Not part of the test run.
find_package(benchmark REQUIRED)

add_executable(warpvis_bench_readers ReadersBench.cpp)
target_link_libraries(warpvis_bench_readers PRIVATE warpvis::build_options warpvis::warpvis_grid warpvis::warpvis_core
  benchmark::benchmark)
target_compile_definitions(warpvis_bench_readers PRIVATE WARPVIS_DATA_DEFAULT="${WARPVIS_DATA_DEFAULT}")

add_executable(warpvis_bench_warp WarpBench.cpp)
target_link_libraries(warpvis_bench_warp PRIVATE warpvis::build_options warpvis::warpvis_warp warpvis::warpvis_core
  benchmark::benchmark)
target_compile_definitions(warpvis_bench_warp PRIVATE WARPVIS_DATA_DEFAULT="${WARPVIS_DATA_DEFAULT}")

if(WARPVIS_BUILD_GL_TESTS)
  add_executable(warpvis_bench_render RenderBench.cpp)
  target_link_libraries(warpvis_bench_render PRIVATE warpvis::build_options warpvis::warpvis_volume
    warpvis::warpvis_reference warpvis::warpvis_dataset warpvis::warpvis_egl warpvis::warpvis_image)
  target_compile_definitions(warpvis_bench_render PRIVATE WARPVIS_DATA_DEFAULT="${WARPVIS_DATA_DEFAULT}")
  add_executable(warpvis_bench_playback PlaybackBench.cpp)
  target_link_libraries(warpvis_bench_playback PRIVATE warpvis::build_options warpvis::warpvis_playback
    warpvis::warpvis_egl)
endif()

if(WARPVIS_BUILD_GL_TESTS)
  add_executable(warpvis_bench_daemon DaemonBench.cpp)
  target_link_libraries(warpvis_bench_daemon PRIVATE warpvis::build_options warpvis::warpvis_daemon
    warpvis::warpvis_client warpvis::warpvis_grid)
  add_executable(warpvis_bench_soak SoakBench.cpp)
  target_link_libraries(warpvis_bench_soak PRIVATE warpvis::build_options warpvis::warpvis_daemon
    warpvis::warpvis_client warpvis::warpvis_grid)
  add_executable(warpvis_bench_daemon_playback DaemonPlaybackBench.cpp)
  target_link_libraries(warpvis_bench_daemon_playback PRIVATE warpvis::build_options warpvis::warpvis_daemon
    warpvis::warpvis_client warpvis::warpvis_grid warpvis::warpvis_stream)
endif()

add_executable(warpvis_bench_encode EncodeBench.cpp)
target_link_libraries(warpvis_bench_encode PRIVATE warpvis::build_options warpvis::warpvis_encode warpvis::warpvis_image)
add_executable(warpvis_bench_video VideoBench.cpp)
target_link_libraries(warpvis_bench_video PRIVATE warpvis::build_options warpvis::warpvis_encode warpvis::warpvis_image)

if(WARPVIS_BUILD_GL_TESTS)
  add_executable(warpvis_bench_insitu InsituBench.cpp)
  target_link_libraries(warpvis_bench_insitu PRIVATE warpvis::build_options warpvis::warpvis_daemon
    warpvis::warpvis_client warpvis::warpvis_insitu warpvis::warpvis_insitu_example benchmark::benchmark)
endif()

if(WARPVIS_BUILD_GL_TESTS)
  add_executable(warpvis_bench_multizone MultiZoneBench.cpp)
  target_link_libraries(warpvis_bench_multizone PRIVATE warpvis::build_options warpvis::warpvis_pipeline
    warpvis::warpvis_egl)
  target_compile_definitions(warpvis_bench_multizone PRIVATE WARPVIS_DATA_DEFAULT="${WARPVIS_DATA_DEFAULT}")
endif()
