# The CPU reference renderer: exact point location at every ray sample, the ground truth the GPU
# renderers' images and error bounds are checked against.
warpvis_add_library(warpvis_reference
  SOURCES src/PointLocator.cpp src/ReferenceRenderer.cpp
  PUBLIC_DEPS warpvis::warpvis_scene warpvis::warpvis_image warpvis::warpvis_warp warpvis::warpvis_grid)
