# One test executable per module, registered with CTest through gtest_discover_tests.
# Tests that need an EGL/OpenGL context end in GLTest and carry the label "gl"; they skip
# without a context unless WARPVIS_REQUIRE_GL=1 (set by scripts/test.sh and CI), where a
# missing context is a failure.

add_library(warpvis_test_support STATIC support/GlTestContext.cpp support/TempDir.cpp support/SharedData.cpp)
target_include_directories(warpvis_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(warpvis_test_support PUBLIC GTest::gtest warpvis::warpvis_egl warpvis::warpvis_core
  PRIVATE warpvis::build_options)
target_compile_definitions(warpvis_test_support PRIVATE WARPVIS_DATA_DEFAULT="${WARPVIS_DATA_DEFAULT}")

function(warpvis_add_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE warpvis::build_options warpvis_test_support GTest::gtest_main ${ARG_LIBS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABEL}")
endfunction()

warpvis_add_test(warpvis_core_tests
  SOURCES core/ResultTest.cpp core/LogTest.cpp core/FileLockTest.cpp core/EnvironmentTest.cpp core/CompilerTest.cpp
  LIBS warpvis::warpvis_core)

warpvis_add_test(warpvis_grid_tests
  SOURCES grid/CurvilinearGridTest.cpp grid/SyntheticTest.cpp grid/RawDatasetTest.cpp grid/Plot3dRealDataTest.cpp
          grid/Plot3dVariantsTest.cpp grid/Plot3dDerivedTest.cpp grid/Plot3dMetaTest.cpp grid/Plot3dWriteTest.cpp grid/CellQualityTest.cpp
  LIBS warpvis::warpvis_grid nlohmann_json::nlohmann_json)

# Moving CGNS series for the reader's and the daemon's tests (warpvis reads CGNS, never writes it).
add_library(warpvis_test_cgns STATIC support/CgnsSeriesWrite.cpp)
target_include_directories(warpvis_test_cgns PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support PRIVATE ${CGNS_INCLUDE_DIR})
target_link_libraries(warpvis_test_cgns PUBLIC warpvis::warpvis_grid_cgns PRIVATE ${CGNS_LIBRARY} warpvis::build_options)

warpvis_add_test(warpvis_cgns_tests
  SOURCES grid/CgnsTest.cpp
  LIBS warpvis::warpvis_grid_cgns warpvis::warpvis_dataset warpvis_test_cgns ${CGNS_LIBRARY} ZLIB::ZLIB)  # the tests write CGNS files themselves

warpvis_add_test(warpvis_vtk_tests
  SOURCES grid/VtkTest.cpp
  LIBS warpvis::warpvis_grid_vtk)

warpvis_add_test(warpvis_dataset_tests
  SOURCES dataset/DatasetTest.cpp
  LIBS warpvis::warpvis_dataset nlohmann_json::nlohmann_json)

warpvis_add_test(warpvis_image_tests
  SOURCES image/PngTest.cpp image/CompareTest.cpp
  LIBS warpvis::warpvis_image PNG::PNG ZLIB::ZLIB)  # the tests write PNG files with libpng themselves

warpvis_add_test(warpvis_encode_tests
  SOURCES encode/EncodeTest.cpp encode/EncoderPoolTest.cpp encode/VideoTest.cpp
  LIBS warpvis::warpvis_encode warpvis::warpvis_image)

warpvis_add_test(warpvis_catalog_tests
  SOURCES catalog/CatalogTest.cpp catalog/CatalogRealDataTest.cpp catalog/ListingTest.cpp fuzz/FuzzFindingsTest.cpp
  LIBS warpvis::warpvis_catalog)
warpvis_add_test(warpvis_store_tests
  SOURCES daemon/DatasetStoreTest.cpp daemon/FrameSchedulerTest.cpp
  LIBS warpvis::warpvis_daemon warpvis::warpvis_stream warpvis::warpvis_grid)

warpvis_add_test(warpvis_warp_tests
  SOURCES warp/CellInverseTest.cpp warp/WarpBuilderTest.cpp warp/WarpFileTest.cpp warp/WarpRobustnessTest.cpp
  LIBS warpvis::warpvis_warp)

warpvis_add_test(warpvis_zones_tests
  SOURCES render/ZoneLayoutTest.cpp dataset/FieldChoiceTest.cpp
  LIBS warpvis::warpvis_volume warpvis::warpvis_pipeline warpvis::warpvis_reference)

warpvis_add_test(warpvis_scene_tests
  SOURCES render/SceneTest.cpp render/CameraTest.cpp render/TransferFunctionTest.cpp render/SceneJsonTest.cpp
          render/DefaultSceneTest.cpp render/ScalarBarTest.cpp
  LIBS warpvis::warpvis_scene warpvis::warpvis_overlay)

warpvis_add_test(warpvis_reference_tests
  SOURCES render/PointLocatorTest.cpp render/ReferenceRendererTest.cpp
  LIBS warpvis::warpvis_reference)

warpvis_add_test(warpvis_stream_tests
  SOURCES stream/StepSourceTest.cpp stream/QuantizeTest.cpp stream/PrefetcherTest.cpp stream/StreamTestData.cpp
  LIBS warpvis::warpvis_stream)

warpvis_add_test(warpvis_report_tests
  SOURCES report/ReportOutputTest.cpp
  LIBS warpvis::warpvis_report)

warpvis_add_test(warpvis_protocol_tests
  SOURCES protocol/ProtocolTest.cpp
  LIBS warpvis::warpvis_protocol)
target_compile_definitions(warpvis_protocol_tests PRIVATE WARPVIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

warpvis_add_test(warpvis_service_tests
  SOURCES service/HttpServerTest.cpp service/WebSocketTest.cpp
  LIBS warpvis::warpvis_service warpvis::warpvis_client Boost::headers)

if(WARPVIS_BUILD_GL_TESTS)
  warpvis_add_test(warpvis_egl_tests LABEL gl
    SOURCES render/EglContextGLTest.cpp render/DeviceSelectionTest.cpp
    LIBS warpvis::warpvis_egl warpvis::warpvis_gl OpenGL::EGL)
  warpvis_add_test(warpvis_gl_tests LABEL gl
    SOURCES render/GlObjectsGLTest.cpp render/ShaderBuildGLTest.cpp render/TestPatternGLTest.cpp
    LIBS warpvis::warpvis_gl warpvis::warpvis_shaders warpvis::warpvis_selftest)
  warpvis_add_test(warpvis_stream_gl_tests LABEL gl
    SOURCES stream/PlaybackGLTest.cpp render/VolumeTestScenes.cpp
    LIBS warpvis::warpvis_playback warpvis::warpvis_reference warpvis::warpvis_image)
  warpvis_add_test(warpvis_volume_tests LABEL gl
    SOURCES render/VolumeRendererGLTest.cpp render/VolumeAccuracyGLTest.cpp render/VolumeTestScenes.cpp
    LIBS warpvis::warpvis_volume warpvis::warpvis_reference warpvis::warpvis_dataset warpvis::warpvis_image)
  warpvis_add_test(warpvis_multizone_tests LABEL gl
    SOURCES render/MultiZoneGLTest.cpp render/SurfacesGLTest.cpp render/ShadingGLTest.cpp render/BackgroundGLTest.cpp render/VolumeTestScenes.cpp
    LIBS warpvis::warpvis_volume warpvis::warpvis_reference warpvis::warpvis_pipeline warpvis::warpvis_image)
  warpvis_add_test(warpvis_warp_probe_tests LABEL gl
    SOURCES render/WarpProbeGLTest.cpp
    LIBS warpvis::warpvis_volume warpvis::warpvis_grid)
  warpvis_add_test(warpvis_daemon_tests LABEL gl
    SOURCES daemon/DaemonGLTest.cpp
    LIBS warpvis::warpvis_daemon warpvis::warpvis_client warpvis::warpvis_volume warpvis::warpvis_pipeline
         warpvis::warpvis_stream warpvis::warpvis_grid warpvis::warpvis_image warpvis_test_cgns Boost::headers)
endif()

# Command-line behaviour of the executables, as a user sees it.
find_program(BASH bash REQUIRED)
add_test(NAME tool.version COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/version.sh $<TARGET_FILE:warpvis> $<TARGET_FILE:warpvisd>)
add_test(NAME tool.make_grid_and_info COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/make_grid_info.sh $<TARGET_FILE:warpvis>)
add_test(NAME tool.info_without_egl_driver COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/info_no_egl.sh $<TARGET_FILE:warpvis>)
add_test(NAME tool.info_plot3d COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/info_plot3d.sh $<TARGET_FILE:warpvis> ${WARPVIS_DATA_DEFAULT})
set_tests_properties(tool.info_plot3d PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME tool.warp_command COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/warp_command.sh $<TARGET_FILE:warpvis>)
add_test(NAME tool.compare_command COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/compare_command.sh $<TARGET_FILE:warpvis>)
set_tests_properties(tool.compare_command PROPERTIES LABELS "unit")
set_tests_properties(tool.version tool.make_grid_and_info tool.info_without_egl_driver tool.info_plot3d
  tool.warp_command PROPERTIES LABELS "unit")

# deploy/: the fleet's manifests and configs, validated offline (no cluster, no daemon, no root).
# Debian's python3-kubernetes and python3-yaml live in the system interpreter, not in a pyenv or
# venv python3 that may come first on PATH, hence /usr/bin only. Each test exits 77 (skipped,
# with the reason) when its tool is not installed; scripts/install-deps.sh installs them all.
find_program(WARPVIS_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(WARPVIS_SYSTEM_PYTHON3)
  set(_warpvis_deploy_python ${WARPVIS_SYSTEM_PYTHON3})
else()
  # No system python3: the tests still register, and skip with a message.
  set(_warpvis_deploy_python ${BASH} -c "echo 'deploy: SKIP: no /usr/bin/python3' && exit 77" --)
endif()
add_test(NAME deploy.k8s_manifests COMMAND ${_warpvis_deploy_python}
  ${CMAKE_CURRENT_SOURCE_DIR}/deploy/validate_manifests.py ${PROJECT_SOURCE_DIR}/deploy/k8s)
add_test(NAME deploy.k8s_manifests_selftest COMMAND ${_warpvis_deploy_python}
  ${CMAKE_CURRENT_SOURCE_DIR}/deploy/validate_manifests.py --self-test ${PROJECT_SOURCE_DIR}/deploy/k8s)
find_program(WARPVIS_HAPROXY haproxy PATHS /usr/sbin /sbin)
if(NOT WARPVIS_HAPROXY)
  set(WARPVIS_HAPROXY "")  # the script then looks on PATH at test time, or skips
endif()
add_test(NAME deploy.haproxy_config COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/deploy/check_haproxy.sh ${WARPVIS_HAPROXY})
# With warpvisd given, the example instance config's keys are compared with its --help.
add_test(NAME deploy.systemd_unit COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/deploy/check_systemd.sh $<TARGET_FILE:warpvisd>)
set_tests_properties(deploy.k8s_manifests deploy.k8s_manifests_selftest deploy.haproxy_config deploy.systemd_unit
  PROPERTIES LABELS "unit" SKIP_RETURN_CODE 77)
# "end_to_end": whole runs of the product through its outermost layer (the browser on the demo, on
# the real datasets and on a multi-zone set, the quick report). Their C++ is reached by the unit
# and GL tests too, so the sanitizer preset leaves them out: under ASan they cost a third of CI's
# time (the report alone 234 s of a 300 s limit, the browser on the demo 92 s) and add no
# coverage. The dev preset runs them all.
if(WARPVIS_BUILD_GL_TESTS)
  add_test(NAME tool.info_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/info.sh $<TARGET_FILE:warpvis>)
  add_test(NAME daemon.serves_demo_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/daemon_smoke.sh $<TARGET_FILE:warpvisd>)
  add_test(NAME daemon.bounded_stop_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/daemon_stop.sh
           $<TARGET_FILE:warpvisd> $<TARGET_FILE:warpvis-client>)
  set_tests_properties(daemon.bounded_stop_GLTest PROPERTIES LABELS "gl" TIMEOUT 400)
  add_test(NAME browser.client_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.sh $<TARGET_FILE:warpvisd>)
  set_tests_properties(browser.client_GLTest PROPERTIES LABELS "gl;end_to_end" TIMEOUT 300)
  # Issue 20: frames as H.264 / VP9 decoded by WebCodecs, the JPEG fallback, keyframe recovery.
  add_test(NAME browser.video_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.sh $<TARGET_FILE:warpvisd>
                                             ${CMAKE_CURRENT_SOURCE_DIR}/browser/video.test.mjs)
  set_tests_properties(browser.video_GLTest PROPERTIES LABELS "gl;end_to_end" TIMEOUT 300)
  add_test(NAME browser.zones_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/browser/run-zones.sh
           $<TARGET_FILE:warpvisd> $<TARGET_FILE:warpvis>)
  set_tests_properties(browser.zones_GLTest PROPERTIES LABELS "gl;end_to_end" TIMEOUT 300)
  add_test(NAME browser.real_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/browser/run-real.sh
                                          $<TARGET_FILE:warpvisd> ${WARPVIS_DATA_DEFAULT})
  set_tests_properties(browser.real_GLTest PROPERTIES LABELS "gl;end_to_end" TIMEOUT 400 SKIP_RETURN_CODE 77)
  add_test(NAME tool.render_command_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/render_command.sh $<TARGET_FILE:warpvis>)
  add_test(NAME tool.render_zones_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/render_zones.sh $<TARGET_FILE:warpvis> ${WARPVIS_DATA_DEFAULT})
  add_test(NAME tool.play_command_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/play_command.sh $<TARGET_FILE:warpvis>)
  add_test(NAME tool.moving_grid_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/moving_grid.sh $<TARGET_FILE:warpvis>)
  set_tests_properties(tool.play_command_GLTest tool.moving_grid_GLTest PROPERTIES LABELS "gl")
  add_test(NAME tool.report_quick_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool/report_quick.sh $<TARGET_FILE:warpvis>)
  set_tests_properties(tool.report_quick_GLTest PROPERTIES LABELS "gl;end_to_end" TIMEOUT 300)
  # Three daemons behind a real HAProxy on deploy/haproxy/haproxy.cfg: routing, a kill, a drain.
  add_test(NAME deploy.fleet_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/deploy/fleet.sh
           $<TARGET_FILE:warpvisd> $<TARGET_FILE:warpvis> $<TARGET_FILE:warpvis-client> ${WARPVIS_HAPROXY})
  set_tests_properties(deploy.fleet_GLTest PROPERTIES LABELS "gl;end_to_end" TIMEOUT 300 SKIP_RETURN_CODE 77)
  set_tests_properties(tool.info_GLTest daemon.serves_demo_GLTest tool.render_command_GLTest tool.render_zones_GLTest PROPERTIES LABELS "gl")
endif()

# Offline GLSL validation of every shader stage as the runtime composes it (glslangValidator,
# from glslang-tools): NAME|DEFINES|FILES, files joined by ':' and relative to shaders/. The
# volume shaders are checked with no feature and with every feature, so both sides of each
# #ifdef compile.
set(WARPVIS_SHADER_CASES
  "fullscreen.vert|-|fullscreen.vert"
  "test_pattern.frag|-|test_pattern.frag"
  "volume.vert|-|volume.vert"
  "resolve.frag|-|background.glsl:resolve.frag"
  "resolve.frag.surfaces|SURFACES|background.glsl:resolve.frag"
  "resolve.frag.gradient_surfaces|SURFACES,BACKGROUND_GRADIENT|background.glsl:resolve.frag"
  "background.frag.gradient|BACKGROUND_GRADIENT|background.glsl:background.frag"
  "background.frag.surfaces|SURFACES|background.glsl:background.frag"
  "raycast.frag.gradient|BACKGROUND_GRADIENT,STENCIL|background.glsl:sample.glsl:raycast.frag"
  "raycast.frag.gradient_surfaces|BACKGROUND_GRADIENT,SURFACES,MULTI_ZONE|background.glsl:sample.glsl:raycast.frag"
  "surface.vert|-|surface.vert"
  "surface.frag|-|sample.glsl:surface.frag"
  "surface.frag.all|LOG_MAPPING,ORTHOGRAPHIC|sample.glsl:surface.frag"
  "raycast.frag.surfaces|SURFACES,STENCIL,RAY_BOUNDS|background.glsl:sample.glsl:raycast.frag"
  "raycast.frag.shading|SHADING,STENCIL,SCALAR_UNORM8,SCALAR_MISSING,LOG_MAPPING|background.glsl:sample.glsl:raycast.frag"
  "raycast.frag.multi_zone_shading|MULTI_ZONE,SHADING,STENCIL,RAY_BOUNDS|background.glsl:sample.glsl:raycast.frag"
  "raycast.frag.overlap_shading|MULTI_ZONE,OVERLAP,SHADING,MANUAL_FILTER|background.glsl:sample.glsl:raycast.frag"
  "slice.frag.shading|SHADING,STENCIL|sample.glsl:slice.frag"
  "slice.frag.multi_zone_shading|MULTI_ZONE,OVERLAP,SHADING|sample.glsl:slice.frag"
  "raycast.frag.multi_zone_surfaces|MULTI_ZONE,SURFACES,ORTHOGRAPHIC|background.glsl:sample.glsl:raycast.frag"
  "bricks.vert|-|bricks.vert"
  "bricks.frag|-|bricks.frag"
  "bricks.frag.orthographic|ORTHOGRAPHIC|bricks.frag"
  "raycast.frag.minimal|-|background.glsl:sample.glsl:raycast.frag"
  "raycast.frag.all|STENCIL,MANUAL_FILTER,SCALAR_UNORM16,LOG_MAPPING,ORTHOGRAPHIC,COUNT_SAMPLES,RAY_BOUNDS|background.glsl:sample.glsl:raycast.frag"
  "raycast.frag.resampled|RESAMPLED,LOG_MAPPING|background.glsl:sample.glsl:raycast.frag"
  "raycast.frag.unorm8_missing|STENCIL,SCALAR_UNORM8,SCALAR_MISSING,LOG_MAPPING|background.glsl:sample.glsl:raycast.frag"
  "raycast.frag.missing_manual|SCALAR_MISSING,MANUAL_FILTER|background.glsl:sample.glsl:raycast.frag"
  "slice.frag.unorm8_missing|SCALAR_UNORM8,SCALAR_MISSING,LOG_MAPPING|sample.glsl:slice.frag"
  "slice.frag.minimal|-|sample.glsl:slice.frag"
  "slice.frag.surfaces|SURFACES,MULTI_ZONE|sample.glsl:slice.frag"
  "raycast.frag.multi_zone|MULTI_ZONE,STENCIL,RAY_BOUNDS|background.glsl:sample.glsl:raycast.frag"
  "raycast.frag.multi_zone_all|MULTI_ZONE,OVERLAP,STENCIL,MANUAL_FILTER,SCALAR_UNORM16,LOG_MAPPING,ORTHOGRAPHIC,COUNT_SAMPLES,RAY_BOUNDS|background.glsl:sample.glsl:raycast.frag"
  "slice.frag.multi_zone|MULTI_ZONE,OVERLAP,STENCIL|sample.glsl:slice.frag"
  "slice.frag.all|STENCIL,MANUAL_FILTER,SCALAR_UNORM16,LOG_MAPPING,ORTHOGRAPHIC|sample.glsl:slice.frag"
  "warp_probe.frag|-|sample.glsl:warp_probe.frag"
  "warp_probe.frag.manual|MANUAL_FILTER|sample.glsl:warp_probe.frag")
find_program(GLSLANG_VALIDATOR glslangValidator)
if(GLSLANG_VALIDATOR)
  foreach(case IN LISTS WARPVIS_SHADER_CASES)
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 case_name)
    list(GET parts 1 case_defines)
    list(GET parts 2 case_files)
    string(REPLACE ":" ";" case_files "${case_files}")
    list(TRANSFORM case_files PREPEND ${PROJECT_SOURCE_DIR}/shaders/)
    add_test(NAME shaders.validate.${case_name}
             COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/validate.sh ${GLSLANG_VALIDATOR} ${case_defines} ${case_files})
    set_tests_properties(shaders.validate.${case_name} PROPERTIES LABELS "unit")
  endforeach()
else()
  message(WARNING "glslangValidator not found: shader validation tests are not registered (install glslang-tools)")
endif()

# The code follows .clang-format: a formatting drift fails the suite (fix: clang-format -i).
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME lint.clang_format
           COMMAND ${BASH} -c "set -o pipefail; git ls-files '*.cpp' '*.h' | xargs -r '${CLANG_FORMAT}' --dry-run -Werror"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(lint.clang_format PROPERTIES LABELS "unit")
endif()

# The scripted client (warpvis-client) and in-situ publishing, end to end over loopback.
if(WARPVIS_BUILD_GL_TESTS)
  warpvis_add_test(warpvis_client_cli_tests LABEL gl
    SOURCES client/ClientCliGLTest.cpp
    LIBS warpvis::warpvis_daemon warpvis::warpvis_client warpvis::warpvis_volume warpvis::warpvis_grid
         warpvis::warpvis_image warpvis::warpvis_encode)
  target_compile_definitions(warpvis_client_cli_tests PRIVATE WARPVIS_CLIENT_BIN="$<TARGET_FILE:warpvis-client>")
  add_dependencies(warpvis_client_cli_tests warpvis-client)
  warpvis_add_test(warpvis_insitu_tests LABEL gl
    SOURCES insitu/InsituGLTest.cpp
    LIBS warpvis::warpvis_daemon warpvis::warpvis_client warpvis::warpvis_insitu warpvis::warpvis_insitu_example
         warpvis::warpvis_volume warpvis::warpvis_image Boost::headers
         warpvis::warpvis_grid)
  target_compile_definitions(warpvis_insitu_tests PRIVATE WARPVIS_DAEMON_BIN="$<TARGET_FILE:warpvisd>")
  add_dependencies(warpvis_insitu_tests warpvisd)
  # mpirun -np 4 of the example against the same blocks from one process: equal frames.
  if(TARGET warpvis-insitu-example-mpi)
    set(_warpvis_example_mpi $<TARGET_FILE:warpvis-insitu-example-mpi>)
  else()
    set(_warpvis_example_mpi "")  # the script skips, saying what to install
  endif()
  add_test(NAME insitu.mpi_example_GLTest COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/insitu/mpi_example.sh
           $<TARGET_FILE:warpvisd> $<TARGET_FILE:warpvis-insitu-example> "${_warpvis_example_mpi}"
           $<TARGET_FILE:warpvis-client> $<TARGET_FILE:warpvis>)
  set_tests_properties(insitu.mpi_example_GLTest PROPERTIES LABELS "gl;end_to_end" TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
