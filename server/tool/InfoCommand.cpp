// `warpvis info`: the EGL devices and the renderer warpvis would use, checked by the exact
// self-test; with dataset descriptors, their zones, fields and ranges.

#include <warpvis/egl/EglContext.h>
#include <warpvis/grid/CellQuality.h>
#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Plot3dDerived.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/selftest/TestPattern.h>

#include "Commands.h"
#include "LoadGrid.h"

#include <algorithm>
#include <iostream>
#include <memory>

namespace warpvis::tool {
namespace {

struct InfoOptions {
  std::string device = "auto";
  std::vector<std::string> files;
  std::string solution;  // PLOT3D Q file for the grid given in files
  Plot3dFlags plot3d;
};

void printZone(const grid::Zone& zone) {
  const auto& b = zone.bounds();
  std::cout << "  zone '" << zone.name() << "' " << zone.dims().toString() << ", box [" << b.lo.x << ", " << b.lo.y
            << ", " << b.lo.z << "] - [" << b.hi.x << ", " << b.hi.y << ", " << b.hi.z << "]";
  if (zone.iblank()) {
    const auto& ib = *zone.iblank();
    const auto blanked = std::count_if(ib.begin(), ib.end(), [](std::int32_t v) { return v == 0; });
    std::cout << ", iblank (" << blanked << " blanked, "
              << std::count_if(ib.begin(), ib.end(), [](std::int32_t v) { return v < 0; }) << " negative)";
  }
  const grid::CellQuality q = grid::measureCells(zone);
  const double mib =
      static_cast<double>(zone.dims().nodes()) * (sizeof(glm::dvec3) + sizeof(float)) / (1024.0 * 1024.0);
  std::cout << "\n    cells " << q.cells << (q.leftHanded ? " (left-handed)" : "") << ", inverted " << q.inverted
            << ", degenerate " << q.degenerate << ", aspect ratio " << q.minAspect << " .. " << q.maxAspect
            << ", memory " << mib << " MiB (coordinates + one float32 scalar)\n";
}

int printZones(const std::string& file) {
  auto zones = loadGrid(file);
  if (!zones) {
    std::cerr << "warpvis info: " << zones.error().message << '\n';
    return 1;
  }
  std::cout << file << ": " << zones->size() << " zone(s)\n";
  for (const grid::Zone& z : *zones) printZone(z);
  return 0;
}

int printPlot3d(const std::string& file, const std::string& qFile, const grid::plot3d::FormatHints& hints) {
  grid::plot3d::Options options;
  options.hints = hints;
  auto g = grid::plot3d::readGrid(file, options);
  if (!g) {
    std::cerr << "warpvis info: " << g.error().message << '\n';
    return 1;
  }
  std::cout << file << ": PLOT3D grid (" << g->format.toString() << "), " << g->zones.size() << " zone(s)\n";
  for (const grid::Zone& z : g->zones) printZone(z);
  if (qFile.empty()) return 0;
  auto q = grid::plot3d::readSolution(qFile, g->zones, options);
  if (!q) {
    std::cerr << "warpvis info: " << q.error().message << '\n';
    return 1;
  }
  std::cout << qFile << ": PLOT3D Q (" << q->format.toString() << ")\n";
  for (size_t b = 0; b < q->blocks.size(); ++b) {
    const auto& fs = q->blocks[b].freestream;
    std::cout << "  block " << b << ": mach " << fs.mach << ", alpha " << fs.alpha << ", re " << fs.reynolds
              << ", time " << fs.time << '\n';
    for (grid::plot3d::Quantity quantity : grid::plot3d::allQuantities()) {
      auto v = grid::plot3d::derive(q->blocks[b], g->zones[b], quantity);
      std::cout << "    " << grid::plot3d::toString(quantity) << ": ";
      if (!v) {
        std::cout << "unavailable (" << v.error().message << ")\n";
        continue;
      }
      const auto [lo, hi] = std::minmax_element(v->begin(), v->end());
      std::cout << "[" << *lo << ", " << *hi << "]\n";
    }
  }
  return 0;
}

int printRenderer(const InfoOptions& o) {
  egl::ContextOptions options;
  if (o.device == "auto") {
    auto withEnv = egl::applyEnvironment(options);
    if (!withEnv) {
      std::cerr << "warpvis info: " << withEnv.error().message << '\n';
      return 2;
    }
    options = *withEnv;
  } else {
    auto sel = egl::DeviceSelection::parse(o.device);
    if (!sel) {
      std::cerr << "warpvis info: " << sel.error().message << '\n';
      return 2;
    }
    options.device = *sel;
  }
  auto devices = egl::enumerateDevices();
  if (!devices) {
    std::cerr << "warpvis info: " << devices.error().message << '\n';
    return 1;
  }
  std::cout << "EGL devices:\n";
  for (const egl::DeviceInfo& d : *devices) {
    std::cout << "  #" << d.index << "  " << (d.kind == egl::DeviceKind::Software ? "software" : "hardware") << "  "
              << d.name << '\n';
  }
  auto context = egl::Context::create(options);
  if (!context) {
    std::cerr << "warpvis info: " << context.error().message << '\n';
    return 1;
  }
  const egl::ContextInfo& i = context->info();
  std::cout << "selected:     #" << i.device.index << " " << i.device.name << " ("
            << (i.isSoftware() ? "software" : "hardware") << ", platform " << i.platform << ")\n"
            << "EGL:          " << i.eglVersion << " (" << i.eglVendor << ")\n"
            << "GL vendor:    " << i.glVendor << '\n'
            << "GL renderer:  " << i.glRenderer << '\n'
            << "GL version:   " << i.glVersion << '\n'
            << "GLSL version: " << i.glslVersion << '\n';
  auto pattern = selftest::renderTestPattern(256, 256);
  if (!pattern) {
    std::cout << "self-test:    FAILED: " << pattern.error().message << '\n';
    return 1;
  }
  std::cout << "self-test:    " << (pattern->mismatches == 0 ? "exact" : "FAILED") << " (256x256 pattern, "
            << pattern->mismatches << " pixels differ)\n";
  return pattern->mismatches == 0 ? 0 : 1;
}

int printDataset(const std::string& file) {
  auto ds = grid::RawDataset::open(file);
  if (!ds) {
    std::cerr << "warpvis info: " << ds.error().message << '\n';
    return 1;
  }
  std::cout << file << ": dataset '" << ds->desc().name << "', " << ds->desc().zones.size() << " zone(s)\n";
  for (size_t z = 0; z < ds->desc().zones.size(); ++z) {
    auto zone = ds->readZone(z);
    if (!zone) {
      std::cerr << "warpvis info: " << zone.error().message << '\n';
      return 1;
    }
    const auto& b = zone->bounds();
    std::cout << "  zone '" << zone->name() << "' " << zone->dims().toString() << ", box [" << b.lo.x << ", " << b.lo.y
              << ", " << b.lo.z << "] - [" << b.hi.x << ", " << b.hi.y << ", " << b.hi.z << "]\n";
  }
  for (size_t f = 0; f < ds->desc().fields.size(); ++f) {
    const auto& fd = ds->desc().fields[f];
    std::cout << "  field '" << fd.name << "': " << fd.steps.size() << " step(s)";
    if (!fd.steps.empty()) {
      auto values = ds->readStep(f, 0, 0);
      if (!values) {
        std::cerr << "\nwarpvis info: " << values.error().message << '\n';
        return 1;
      }
      const auto [lo, hi] = std::minmax_element(values->begin(), values->end());
      std::cout << ", t = " << fd.steps.front().time << " .. " << fd.steps.back().time << ", step 0 range [" << *lo
                << ", " << *hi << "]";
    }
    std::cout << '\n';
  }
  return 0;
}

}  // namespace

Runner addInfoCommand(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "Print the EGL renderer warpvis would use, or describe dataset files");
  cmd->add_option("--egl-device", options->device, "auto, hardware, software or a device index");
  cmd->add_option("files", options->files, "Datasets to describe: warpvis-raw descriptors (.json) or PLOT3D grids");
  cmd->add_option("--q", options->solution, "PLOT3D Q file of the (single) PLOT3D grid given");
  options->plot3d.addTo(*cmd);
  return [options] {
    if (options->files.empty()) return printRenderer(*options);
    if (!options->solution.empty() && options->files.size() != 1) {
      std::cerr << "warpvis info: --q needs exactly one grid file\n";
      return 2;
    }
    int status = 0;
    for (const std::string& f : options->files) {
      const std::string ext = std::filesystem::path(f).extension().string();
      if (ext == ".json") {
        status = std::max(status, printDataset(f));
      } else if (ext == ".vts" || ext == ".pvd" || ext == ".cgns" || ext == ".gz") {
        status = std::max(status, printZones(f));
      } else {
        auto hints = options->plot3d.hints();
        if (!hints) {
          std::cerr << "warpvis info: " << hints.error().message << '\n';
          return 2;
        }
        status = std::max(status, printPlot3d(f, options->solution, *hints));
      }
    }
    return status;
  };
}

}  // namespace warpvis::tool
