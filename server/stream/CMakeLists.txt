# Time-varying playback: where steps come from (StepSource), how they are turned into upload
# buffers (Quantize) and the background read-ahead (Prefetcher). No GL here: the renderer takes
# the prepared bytes through render::ScalarUpload (RenderUpload.h, header-only, for callers that
# link the renderer anyway).
find_package(Threads REQUIRED)
# The one quantiser (float32 steps to unorm16/unorm8 codes with their error): its own library,
# so the renderer uses it too without linking the readers.
warpvis_add_library(warpvis_quantize
  SOURCES src/Quantize.cpp
  PUBLIC_DEPS warpvis::warpvis_core warpvis::warpvis_grid)
warpvis_add_library(warpvis_stream
  SOURCES src/StepSource.cpp src/MovingShell.cpp src/Prefetcher.cpp
  PUBLIC_DEPS warpvis::warpvis_quantize warpvis::warpvis_dataset warpvis::warpvis_grid Threads::Threads)

# Playback through the GPU renderer (the `play` command, benchmarks, GL tests).
warpvis_add_library(warpvis_playback
  SOURCES src/Playback.cpp
  PUBLIC_DEPS warpvis::warpvis_stream warpvis::warpvis_volume warpvis::warpvis_warp)
