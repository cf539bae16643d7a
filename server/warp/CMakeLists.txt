warpvis_add_library(warpvis_warp
  SOURCES src/CellInverse.cpp src/WarpBuilder.cpp src/WarpTexture.cpp src/WarpError.cpp src/WarpFile.cpp src/WarpVti.cpp src/Seams.cpp src/ZoneRule.cpp
  PUBLIC_DEPS warpvis::warpvis_grid)
