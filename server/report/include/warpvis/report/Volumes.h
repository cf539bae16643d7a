#pragma once
// The report's volumes: the built-in cases (the paper's Figure 4 grid sizes) and any dataset
// openDataset reads.

#include <warpvis/report/Report.h>

#include <optional>

namespace warpvis::report {

// "shell": the synthetic KDPhrd-sized shell sector 192×192×64 with orbiting blobs (as
// bench/RenderBench.cpp builds it); "cylinder": the synthetic tapered cylinder O-grid 64×64×32
// with a travelling wake; "bluntfin": NASA's Blunt Fin 40×32×32 (density) from
// $WARPVIS_DATA/blunt-fin (default ../shared/data): nullopt with `skipped` set when absent.
// Each carries the paper's Figure 4 warp resolutions for its model.
Result<std::optional<Volume>> builtinVolume(const std::string& name, std::string& skipped);

// The --quick volume: a 48×40×16 shell sector with one 32³ warp.
Result<Volume> quickVolume();

// Zone 0 and `field` (empty: the first) of a dataset file, with warps of 64³ and 128³ voxels
// shaped by the box. A single-step dataset's steps all hold step 0 (each is still uploaded).
Result<Volume> datasetVolume(const std::string& path, const std::string& q, const std::string& field);

}  // namespace warpvis::report
