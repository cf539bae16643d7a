cmake_minimum_required(VERSION 3.25)
project(warpvis VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Remote visualization of time-varying curvilinear grids with a 3D warp texture")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every option below is wired up; see cmake/WarpvisOptions.cmake for where.
option(WARPVIS_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(WARPVIS_ENABLE_ASAN_UBSAN "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WARPVIS_ENABLE_TSAN "Build with ThreadSanitizer" OFF)
option(WARPVIS_BUILD_TESTS "Build the unit and GL tests" ON)
option(WARPVIS_BUILD_GL_TESTS "Register tests that need an EGL/OpenGL 4.5 context" ON)
option(WARPVIS_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
option(WARPVIS_ENABLE_FUZZING "Build the libFuzzer targets of tests/fuzz (Clang; the fuzz preset)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(WarpvisOptions)
include(WarpvisEmbed)

find_package(Threads REQUIRED)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(Boost 1.81 REQUIRED CONFIG)
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(pugixml REQUIRED)
find_package(Freetype REQUIRED)
find_library(CGNS_LIBRARY cgns REQUIRED)  # Debian's libcgns-dev ships no CMake config
find_path(CGNS_INCLUDE_DIR cgnslib.h REQUIRED)
find_package(CLI11 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  # Debian's libcli11-dev is header-only; fall back to the header when no config is installed.
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()

# Where tests and benchmarks look for the real datasets (never copied into the repository).
set(WARPVIS_DATA_DEFAULT "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Default for WARPVIS_DATA: folder with the real datasets used by tests and benchmarks")

add_subdirectory(shaders)
add_subdirectory(protocol)
add_subdirectory(server)
add_subdirectory(client)

if(WARPVIS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(WARPVIS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(WARPVIS_ENABLE_FUZZING)
  add_subdirectory(tests/fuzz)
endif()
