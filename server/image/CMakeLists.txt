# Images in memory, PNG files, and image comparison (regression tests of rendered frames).
# libpng stays private: callers see only Image and bytes.
warpvis_add_library(warpvis_image
  SOURCES src/Png.cpp src/Compare.cpp
  PUBLIC_DEPS warpvis::warpvis_core
  PRIVATE_DEPS PNG::PNG)
