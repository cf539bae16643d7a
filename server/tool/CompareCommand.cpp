// `warpvis compare A.png B.png`: RMSE, PSNR, largest error and differing pixels of two images
// of one size (RGB only, alpha ignored), optionally a difference image. For scripts, the exit
// status is 0 when compared (and within --max-rmse / --min-psnr, when given), 1 when beyond
// those limits, and 2 when the images could not be compared (a missing or malformed file, sizes
// that differ, a bad option, a difference image that cannot be written).

#include <warpvis/image/Compare.h>
#include <warpvis/image/Png.h>

#include "Commands.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace warpvis::tool {
namespace {

struct CompareOptions {
  std::string first, second;
  std::string diff;
  double gain = 1.0;
  bool json = false;
  double maxRmse = 0.0;
  double minPsnr = 0.0;
  // Whether the limits were given: every value of them is meaningful, so none can mean "unset".
  CLI::Option* maxRmseOption = nullptr;
  CLI::Option* minPsnrOption = nullptr;
};

int run(const CompareOptions& o) {
  const bool haveMaxRmse = o.maxRmseOption->count() > 0;
  const bool haveMinPsnr = o.minPsnrOption->count() > 0;
  if (!std::isfinite(o.gain) || o.gain <= 0.0) {
    std::cerr << "warpvis compare: --gain must be a number above 0\n";
    return 2;
  }
  if (haveMaxRmse && (!std::isfinite(o.maxRmse) || o.maxRmse < 0.0)) {
    std::cerr << "warpvis compare: --max-rmse must be a number >= 0\n";
    return 2;
  }
  if (haveMinPsnr && !std::isfinite(o.minPsnr)) {
    std::cerr << "warpvis compare: --min-psnr must be a finite number (dB)\n";
    return 2;
  }
  auto a = image::readPng(o.first);
  if (!a) {
    std::cerr << "warpvis compare: " << a.error().message << '\n';
    return 2;
  }
  auto b = image::readPng(o.second);
  if (!b) {
    std::cerr << "warpvis compare: " << b.error().message << '\n';
    return 2;
  }
  auto c = image::compareImages(*a, *b);
  if (!c) {
    std::cerr << "warpvis compare: " << o.first << " and " << o.second << ": " << c.error().message << '\n';
    return 2;
  }
  if (!o.diff.empty()) {
    if (auto ok = image::writePng(o.diff, image::differenceImage(*a, *b, o.gain)); !ok) {
      std::cerr << "warpvis compare: " << ok.error().message << '\n';
      return 2;
    }
  }
  const bool rmseOk = !haveMaxRmse || c->rmse <= o.maxRmse;
  const bool psnrOk = !haveMinPsnr || c->psnr >= o.minPsnr;
  if (o.json) {
    nlohmann::json j = {{"width", a->width},
                        {"height", a->height},
                        {"rmse", c->rmse},
                        // JSON has no infinity: identical images give null (and "identical": true).
                        {"psnr", std::isinf(c->psnr) ? nlohmann::json(nullptr) : nlohmann::json(c->psnr)},
                        {"maxError", c->maxError},
                        {"meanAbsError", c->meanAbsError},
                        {"pixelsDiffering", c->pixelsDiffering},
                        {"pixels", c->pixels},
                        {"identical", c->pixelsDiffering == 0},
                        {"withinLimits", rmseOk && psnrOk}};
    if (!o.diff.empty()) j["diff"] = o.diff;
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("rmse %.3f  psnr %.1f dB  max %d  differing %lld/%lld pixels\n", c->rmse, c->psnr, c->maxError,
                static_cast<long long>(c->pixelsDiffering), static_cast<long long>(c->pixels));
    if (!o.diff.empty()) std::printf("wrote %s\n", o.diff.c_str());
  }
  if (!rmseOk) std::cerr << "warpvis compare: rmse " << c->rmse << " is above --max-rmse " << o.maxRmse << '\n';
  if (!psnrOk) std::cerr << "warpvis compare: psnr " << c->psnr << " dB is below --min-psnr " << o.minPsnr << '\n';
  return rmseOk && psnrOk ? 0 : 1;
}

}  // namespace

Runner addCompareCommand(CLI::App& app) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* cmd =
      app.add_subcommand("compare", "Compare two PNG images: RMSE, PSNR, largest error (RGB, alpha ignored)");
  cmd->add_option("first", options->first, "First PNG image")->required();
  cmd->add_option("second", options->second, "Second PNG image, of the same size")->required();
  cmd->add_option("--diff", options->diff, "Write |first - second| per RGB channel, times --gain, as a PNG");
  cmd->add_option("--gain", options->gain, "Factor of the difference image (default 1)");
  cmd->add_flag("--json", options->json, "Print one JSON object (psnr null when identical)");
  options->maxRmseOption =
      cmd->add_option("--max-rmse", options->maxRmse, "Exit with status 1 when the RMSE is above this (0..255 units)");
  options->minPsnrOption =
      cmd->add_option("--min-psnr", options->minPsnr, "Exit with status 1 when the PSNR is below this (dB)");
  return [options] {
    // Status 1 means "differ beyond the limits" to scripts, so a failure of ours must not return it.
    try {
      return run(*options);
    } catch (const std::exception& e) {
      std::cerr << "warpvis compare: unexpected error: " << e.what() << '\n';
      return 2;
    }
  };
}

}  // namespace warpvis::tool
