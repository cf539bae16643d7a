# warpvis_embed_files(<target> NAMESPACE <ns> FILES <abs paths...>)
# Generates a C++ source that holds each file's bytes, so that binaries carry their shaders and
# web assets and run from any directory. The generator runs at build time, so editing a shader
# rebuilds only the embedded source.
set(_warpvis_embed_script ${CMAKE_CURRENT_LIST_DIR}/EmbedFilesScript.cmake)

function(warpvis_embed_files target)
  cmake_parse_arguments(ARG "" "NAMESPACE;BASE_DIR" "FILES" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${target}_embedded.cpp)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${out} -DNAMESPACE=${ARG_NAMESPACE}
            -DBASE_DIR=${ARG_BASE_DIR} "-DFILES=${ARG_FILES}" -P ${_warpvis_embed_script}
    DEPENDS ${ARG_FILES} ${_warpvis_embed_script}
    COMMENT "Embedding ${target} files"
    VERBATIM)
  target_sources(${target} PRIVATE ${out})
endfunction()
