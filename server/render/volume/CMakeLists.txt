warpvis_add_library(warpvis_volume
  SOURCES src/ShaderVariants.cpp src/Resampler.cpp src/EmptySpace.cpp src/VolumeRenderer.cpp src/WarpProbe.cpp src/ZoneLayout.cpp src/MultiZone.cpp src/SurfaceMesh.cpp src/SurfacePass.cpp
  PUBLIC_DEPS warpvis::warpvis_scene warpvis::warpvis_quantize warpvis::warpvis_warp warpvis::warpvis_gl warpvis::warpvis_image
  PRIVATE_DEPS warpvis::warpvis_shaders)
