# Compiler settings shared by every warpvis target. Warnings are target-scoped (not global) so
# that third-party code pulled in later is not held to them.

add_library(warpvis_build_options INTERFACE)
add_library(warpvis::build_options ALIAS warpvis_build_options)

target_compile_options(warpvis_build_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Wunused -Woverloaded-virtual -Wdouble-promotion
  -Wformat=2 -Wimplicit-fallthrough)
if(WARPVIS_WARNINGS_AS_ERRORS)
  target_compile_options(warpvis_build_options INTERFACE -Werror)
endif()

# GCC 12.2 miscompiles float rounding under -O2's SLP vectoriser (docs/compiler.md). Probe the
# compiler once; when it drops the rounding, turn that one pass off for warpvis code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT DEFINED WARPVIS_SLP_ROUNDTRIP_OK)
  try_run(_slp_run _slp_compile ${CMAKE_BINARY_DIR}/checks/slp
          ${CMAKE_CURRENT_LIST_DIR}/checks/slp_float_roundtrip.cpp
          COMPILE_DEFINITIONS -O2 -std=c++20)
  if(_slp_compile AND _slp_run EQUAL 0)
    set(WARPVIS_SLP_ROUNDTRIP_OK ON CACHE INTERNAL "")
  else()
    set(WARPVIS_SLP_ROUNDTRIP_OK OFF CACHE INTERNAL "")
  endif()
endif()
if(DEFINED WARPVIS_SLP_ROUNDTRIP_OK AND NOT WARPVIS_SLP_ROUNDTRIP_OK)
  message(STATUS "warpvis: ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} drops float rounding under SLP vectorisation; adding -fno-tree-slp-vectorize")
  target_compile_options(warpvis_build_options INTERFACE -fno-tree-slp-vectorize)
endif()

if(WARPVIS_ENABLE_ASAN_UBSAN)
  # -fno-sanitize-recover makes every UBSan finding fail the test that triggered it.
  set(_san -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(warpvis_build_options INTERFACE ${_san})
  target_link_options(warpvis_build_options INTERFACE ${_san})
  # At the asan preset's -O1, GCC 12 reports -Wmaybe-uninitialized inside libstdc++'s std::regex
  # and std::function (false positives that sanitizer instrumentation is known to bring out); the
  # dev preset keeps the warning as an error at -O2.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(warpvis_build_options INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

if(WARPVIS_ENABLE_FUZZING)
  # libFuzzer (Clang only): warpvis code gets coverage instrumentation and ASan + UBSan; the
  # fuzz targets link libFuzzer's main (tests/fuzz).
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WARPVIS_ENABLE_FUZZING needs Clang (the fuzz preset sets it)")
  endif()
  set(_fuzz -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # Clang's -Wconversion also means -Wsign-conversion, which GCC (the warning gate) leaves out.
  target_compile_options(warpvis_build_options INTERFACE -Wno-sign-conversion)
  target_compile_options(warpvis_build_options INTERFACE ${_fuzz})
  target_link_options(warpvis_build_options INTERFACE -fsanitize=address,undefined)
endif()

if(WARPVIS_ENABLE_TSAN)
  if(WARPVIS_ENABLE_ASAN_UBSAN)
    message(FATAL_ERROR "ThreadSanitizer and AddressSanitizer cannot be combined: pick one preset")
  endif()
  set(_tsan -fsanitize=thread -fno-omit-frame-pointer)
  # GCC 12 warns that TSan does not model std::atomic_thread_fence (Boost.Asio's fenced blocks);
  # the tsan preset runs no socket tests, so the warning is not an error there.
  target_compile_options(warpvis_build_options INTERFACE ${_tsan} -Wno-tsan)
  target_link_options(warpvis_build_options INTERFACE ${_tsan})
endif()

# Adds a warpvis static library: sources, public include dir include/, and the shared options.
function(warpvis_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(warpvis::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE warpvis::build_options ${ARG_PRIVATE_DEPS})
endfunction()
