#pragma once
// Small series shared by the stream tests: a sheared box with a field that differs per step,
// and a warpvis-raw series of it on disk.

#include <warpvis/grid/CurvilinearGrid.h>

#include <filesystem>
#include <string>
#include <vector>

namespace warpvis::test {

grid::Zone smallZone();                             // 9×7×5 sheared box
std::vector<float> seriesValues(std::size_t step);  // a ramp that moves with the step
std::string stepFile(std::size_t step);             // the raw series' file name of a step
// Writes a warpvis-raw series of `steps` steps of seriesValues on smallZone; returns the descriptor.
std::filesystem::path writeSeries(const std::filesystem::path& folder, std::size_t steps);

}  // namespace warpvis::test
