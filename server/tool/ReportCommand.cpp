// `warpvis report [DATASET …] [--quick] [-o DIR]`: the accuracy and speed report of issue 9
// (server/report): per dataset, warp resolution, method, precision and render mode, the build
// time and memory, bytes per step, geometric error (CPU and device), image error and frame time
// (a multi-zone dataset as one volume of all its zones, --zones picks some),
// written as DIR/report.md, report.csv, report.svg and README-section.md.

#include <warpvis/egl/EglContext.h>
#include <warpvis/report/Report.h>
#include <warpvis/report/Volumes.h>

#include "Commands.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

namespace warpvis::tool {
namespace {

struct ReportOptions {
  std::vector<std::string> datasets;
  std::string q, field, zones = "all";
  bool quick = false;
  std::string output = "warpvis-report";
  int threads = 0;
  int frames = 0;
  std::string device = "auto";
  std::string command;
};

Result<void> writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) return makeError(ErrorCode::Internal, "cannot write " + path.string());
  return {};
}

int run(const ReportOptions& o) {
  const char* cmd = "warpvis report";
  const auto t0 = std::chrono::steady_clock::now();
  report::Report rep;
  rep.environment.command = o.command;
  report::Settings& st = rep.settings;
  if (o.quick) {
    st.methods = {warp::Method::Trilinear};
    st.storages = {warp::Storage::Unorm16, warp::Storage::Float32};
    st.slices = 64;
    st.resampled = {32};
    st.frameWidth = 160;
    st.frameHeight = 120;
    st.imageWidth = 48;
    st.imageHeight = 36;
    st.views = {{30.0, 20.0}, {200.0, -20.0}};
    st.warmupFrames = 1;
    st.frames = 2;
    st.errorSamples = 20'000;
    st.probePoints = 5'000;
  }
  st.threads = o.threads;
  if (o.frames > 0) st.frames = o.frames;

  std::vector<report::Volume> volumes;
  if (o.quick && o.datasets.empty()) {
    auto v = report::quickVolume();
    if (!v) {
      std::cerr << cmd << ": " << v.error().message << '\n';
      return 1;
    }
    volumes.push_back(std::move(*v));
  } else {
    const std::vector<std::string> names =
        o.datasets.empty() ? std::vector<std::string>{"shell", "cylinder", "bluntfin"} : o.datasets;
    for (const std::string& n : names) {
      if (n == "shell" || n == "cylinder" || n == "bluntfin") {
        std::string skipped;
        auto v = report::builtinVolume(n, skipped);
        if (!v) {
          std::cerr << cmd << ": " << v.error().message << '\n';
          return 1;
        }
        if (!*v) {
          std::printf("%s\n", skipped.c_str());
          rep.environment.notes.push_back(skipped);
          continue;
        }
        volumes.push_back(std::move(**v));
      } else {
        auto v = report::datasetVolume(n, o.q, o.field, o.zones);
        if (!v) {
          std::cerr << cmd << ": " << n << ": " << v.error().message << '\n';
          return 1;
        }
        volumes.push_back(std::move(*v));
      }
    }
  }
  if (volumes.empty()) {
    std::cerr << cmd << ": no volume to measure\n";
    return 1;
  }

  auto ctxOptions = egl::optionsForDeviceFlag(o.device);
  if (!ctxOptions) {
    std::cerr << cmd << ": " << ctxOptions.error().message << '\n';
    return 2;
  }
  auto context = egl::Context::create(*ctxOptions);
  if (!context) {
    std::cerr << cmd << ": " << context.error().message << '\n';
    return 1;
  }
  rep.environment.renderer = context->info().summary();
  rep.environment.machine = report::describeMachine();
  std::printf("%s\n%s\n", rep.environment.machine.c_str(), rep.environment.renderer.c_str());

  const report::Log log = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  for (const report::Volume& v : volumes) {
    std::printf("%s\n", v.name.c_str());
    const auto tv = std::chrono::steady_clock::now();
    auto rows = report::measureVolume(v, st, log);
    if (!rows) {
      std::cerr << cmd << ": " << v.name << ": " << rows.error().message << '\n';
      return 1;
    }
    std::printf("  %zu configurations in %.1f s\n", rows->size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - tv).count());
    rep.volumes.push_back(v.name);
    rep.rows.insert(rep.rows.end(), rows->begin(), rows->end());
  }
  report::markPareto(rep.rows);
  rep.environment.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::filesystem::path dir(o.output);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::cerr << cmd << ": cannot create " << dir << ": " << ec.message() << '\n';
    return 1;
  }
  for (const auto& [name, text] : {std::pair<const char*, std::string>{"report.md", report::markdown(rep)},
                                   {"report.csv", report::csv(rep)},
                                   {"report.svg", report::svg(rep)},
                                   {"README-section.md", report::readmeSection(rep)}}) {
    if (auto ok = writeText(dir / name, text); !ok) {
      std::cerr << cmd << ": " << ok.error().message << '\n';
      return 1;
    }
  }
  std::printf("wrote %s/{report.md,report.csv,report.svg,README-section.md}: %zu rows in %.0f s\n", dir.c_str(),
              rep.rows.size(), rep.environment.wallSeconds);
  return 0;
}

}  // namespace

Runner addReportCommand(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand("report", "Measure warp accuracy, image error and frame time; write a report");
  cmd->add_option("datasets", o->datasets,
                  "shell, cylinder, bluntfin (the default: all three) or dataset files (every zone)");
  cmd->add_option("--q", o->q, "PLOT3D solution (Q) file for a bare PLOT3D grid given as DATASET");
  cmd->add_option("--field", o->field, "Scalar field of a DATASET file (default: the first that is not constant)");
  cmd->add_option("--zones", o->zones,
                  "Zones of DATASET files: all (default) or a list such as 0,2,5-7; several are measured as one "
                  "multi-zone volume, split at their seams");
  cmd->add_flag("--quick", o->quick, "A small synthetic volume and tiny sizes: checks the pipeline end to end");
  cmd->add_option("-o,--output", o->output, "Output folder (default warpvis-report)");
  cmd->add_option("--frames", o->frames, "Timed frames per configuration (default 5; --quick 2)");
  cmd->add_option("--threads", o->threads, "CPU threads (default: all)");
  cmd->add_option("--egl-device", o->device, "auto, hardware, software or a device index");
  return [o, cmd] {
    o->command = "warpvis report";
    for (const std::string& d : o->datasets) o->command += " " + d;
    if (o->zones != "all") o->command += " --zones " + o->zones;
    if (o->quick) o->command += " --quick";
    if (o->frames > 0) o->command += " --frames " + std::to_string(o->frames);
    o->command += " -o " + o->output;
    (void)cmd;
    return run(*o);
  };
}

}  // namespace warpvis::tool
