# The example simulation (a library, so the tests run the same solver) and its executable.
warpvis_add_library(warpvis_insitu_example
  SOURCES AdvectionDiffusion.cpp
  PUBLIC_DEPS warpvis::warpvis_grid)
target_include_directories(warpvis_insitu_example PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(warpvis-insitu-example main.cpp)
target_link_libraries(warpvis-insitu-example PRIVATE warpvis::build_options warpvis::warpvis_insitu_example
  warpvis::warpvis_insitu CLI11::CLI11)

# The same simulation decomposed over MPI ranks (Debian's Open MPI): each rank steps its slab,
# swaps halo planes with its neighbours and publishes its own block (insitu/MpiPublisher.h).
# Built when MPI is found (scripts/install-deps.sh installs it).
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_executable(warpvis-insitu-example-mpi main.cpp)
  target_compile_definitions(warpvis-insitu-example-mpi PRIVATE WARPVIS_EXAMPLE_MPI=1)
  target_link_libraries(warpvis-insitu-example-mpi PRIVATE warpvis::build_options warpvis::warpvis_insitu_example
    warpvis::warpvis_insitu CLI11::CLI11 MPI::MPI_CXX)
else()
  message(STATUS "MPI not found: warpvis-insitu-example-mpi is not built (install libopenmpi-dev)")
endif()
