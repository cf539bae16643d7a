# libFuzzer targets (issue 18), built by the `fuzz` preset (Clang) and run by scripts/fuzz.sh:
# a short run of each in CI, longer ones by hand. `warpvis_fuzzers` builds them all and only
# the libraries they need.
function(warpvis_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE warpvis::build_options ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(warpvis_fuzzers ${name})
endfunction()

add_custom_target(warpvis_fuzzers)
warpvis_add_fuzzer(warpvis_fuzz_request FuzzRequest.cpp warpvis::warpvis_protocol)
warpvis_add_fuzzer(warpvis_fuzz_binary_headers FuzzBinaryHeaders.cpp warpvis::warpvis_protocol)
warpvis_add_fuzzer(warpvis_fuzz_readers FuzzReaders.cpp warpvis::warpvis_grid warpvis::warpvis_grid_vtk
                   warpvis::warpvis_grid_cgns)
warpvis_add_fuzzer(warpvis_fuzz_catalog FuzzCatalog.cpp warpvis::warpvis_catalog)
