#pragma once
// Subcommands of the `warpvis` tool. Each registers its options on the app and returns the
// function that runs it (exit status).

#include <CLI/CLI.hpp>

#include <functional>

namespace warpvis::tool {

using Runner = std::function<int()>;

Runner addInfoCommand(CLI::App& app);
Runner addMakeGridCommand(CLI::App& app);
Runner addWarpCommand(CLI::App& app);
Runner addRenderCommand(CLI::App& app);
Runner addCompareCommand(CLI::App& app);
Runner addPlayCommand(CLI::App& app);
Runner addReportCommand(CLI::App& app);

}  // namespace warpvis::tool
