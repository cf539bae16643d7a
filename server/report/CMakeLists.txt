warpvis_add_library(warpvis_report
  SOURCES src/Measure.cpp src/Output.cpp src/Volumes.cpp
  PUBLIC_DEPS warpvis::warpvis_grid warpvis::warpvis_warp
  PRIVATE_DEPS warpvis::warpvis_volume warpvis::warpvis_reference warpvis::warpvis_image warpvis::warpvis_dataset
               warpvis::warpvis_pipeline)
target_compile_definitions(warpvis_report PRIVATE WARPVIS_DATA_DEFAULT="${WARPVIS_DATA_DEFAULT}")
