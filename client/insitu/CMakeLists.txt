# In-situ attachment: the library a simulation links to (C++ API and C API) and an example.
warpvis_add_library(warpvis_insitu
  SOURCES src/Publisher.cpp src/CApi.cpp
  PUBLIC_DEPS warpvis::warpvis_core warpvis::warpvis_grid
  PRIVATE_DEPS warpvis::warpvis_client)
add_subdirectory(examples)
