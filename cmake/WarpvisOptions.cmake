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

if(WARPVIS_ENABLE_ASAN_UBSAN)
  # -fno-sanitize-recover makes every UBSan finding fail the test that triggered it.
  set(_san -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(warpvis_build_options INTERFACE ${_san})
  target_link_options(warpvis_build_options INTERFACE ${_san})
endif()

# Adds a warpvis static library: sources, public include dir include/, and the shared options.
function(warpvis_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(warpvis::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE warpvis::build_options ${ARG_PRIVATE_DEPS})
endfunction()
