# warpvis-client: scripted frame requests (frames, batch, list) over the C++ client library.
warpvis_add_library(warpvis_client_jobs
  SOURCES Jobs.cpp
  PUBLIC_DEPS warpvis::warpvis_client
  PRIVATE_DEPS warpvis::warpvis_encode)
target_include_directories(warpvis_client_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(warpvis-client main.cpp)
target_link_libraries(warpvis-client PRIVATE warpvis::build_options warpvis::warpvis_client_jobs CLI11::CLI11)
install(TARGETS warpvis-client RUNTIME DESTINATION bin)
