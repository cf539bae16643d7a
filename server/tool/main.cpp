// warpvis: the command-line tool (renderer info, grid generation; later play, report, …).

#include <warpvis/core/Version.h>

#include "Commands.h"

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"warpvis: tools for warp-texture visualization of curvilinear grids"};
  app.set_version_flag("--version", std::string("warpvis ") + warpvis::kVersion);
  app.require_subcommand(1);
  const auto info = warpvis::tool::addInfoCommand(app);
  const auto makeGrid = warpvis::tool::addMakeGridCommand(app);
  const auto warp = warpvis::tool::addWarpCommand(app);
  const auto compare = warpvis::tool::addCompareCommand(app);
  const auto render = warpvis::tool::addRenderCommand(app);
  const auto play = warpvis::tool::addPlayCommand(app);
  const auto report = warpvis::tool::addReportCommand(app);
  CLI11_PARSE(app, argc, argv);
  try {
    if (app.got_subcommand("info")) return info();
    if (app.got_subcommand("make-grid")) return makeGrid();
    if (app.got_subcommand("warp")) return warp();
    if (app.got_subcommand("compare")) return compare();
    if (app.got_subcommand("render")) return render();
    if (app.got_subcommand("play")) return play();
    if (app.got_subcommand("report")) return report();
  } catch (const std::exception& e) {
    std::cerr << "warpvis: unexpected error: " << e.what() << '\n';
    return 1;
  }
  return 2;
}
