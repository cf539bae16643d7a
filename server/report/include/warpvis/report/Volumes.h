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

// The zones of a dataset file picked by `zones` ("all" or a list such as 0,2-3) and `field`
// (empty: the first), with warps of 64³ and 128³ voxels (one zone: shaped by its box; several:
// budgets shared by their seam pieces). A single-step dataset's steps all hold step 0 (each is
// still uploaded).
Result<Volume> datasetVolume(const std::string& path, const std::string& q, const std::string& field,
                             const std::string& zones = "all");

}  // namespace warpvis::report
