# The offline pipeline from a dataset's zones to rendered frames: seam splits, one warp budget
# shared by the zones, their warps and per-zone scalars, and the GPU renderer and exact reference
# fed from them (CLI, report, benches, tests).
warpvis_add_library(warpvis_pipeline
  SOURCES src/ZoneSet.cpp src/ZoneRender.cpp src/FieldChoice.cpp
  PUBLIC_DEPS warpvis::warpvis_dataset warpvis::warpvis_warp warpvis::warpvis_grid warpvis::warpvis_reference
              warpvis::warpvis_volume warpvis::warpvis_stream)
