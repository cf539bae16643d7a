// `warpvis info`: the EGL devices and the renderer warpvis would use, checked by the exact
// self-test; with dataset descriptors, their zones, fields and ranges.

#include <warpvis/egl/EglContext.h>
#include <warpvis/grid/CellQuality.h>
#include <warpvis/grid/Cgns.h>
#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Plot3dDerived.h>
#include <warpvis/grid/Plot3dMeta.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Vtk.h>
#include <warpvis/selftest/TestPattern.h>

#include "Commands.h"
#include "LoadGrid.h"  // Plot3dFlags

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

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

template <class Values>
std::string rangeOf(const Values& v) {
  if (v.empty()) return "[]";
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  std::ostringstream s;
  s << "[" << *lo << ", " << *hi << "]";
  return s.str();
}

int printCgns(const std::string& file) {
  auto c = grid::cgns::readCgns(file);
  if (!c) {
    std::cerr << "warpvis info: " << c.error().message << '\n';
    return 1;
  }
  std::cout << file << ": CGNS base '" << c->baseName << "', " << c->zones.size() << " zone(s), " << c->steps.size()
            << " step(s)\n";
  for (const grid::Zone& z : c->zones) printZone(z);
  for (size_t s = 0; s < c->steps.size(); ++s) {
    const grid::cgns::Step& step = c->steps[s];
    std::cout << "  step " << s << " (t = " << step.time << ")";
    if (step.zones.empty() || step.zones[0].fields.empty()) {
      std::cout << ": no fields\n";
      continue;
    }
    std::cout << ", solution '" << step.zones[0].solutionName << "':\n";
    // Ranges over all zones, per field of the first zone's solution.
    for (size_t f = 0; f < step.zones[0].fields.size(); ++f) {
      const grid::cgns::Field& field = step.zones[0].fields[f];
      std::vector<double> all;
      for (const auto& zs : step.zones)
        if (f < zs.fields.size()) all.insert(all.end(), zs.fields[f].values.begin(), zs.fields[f].values.end());
      std::cout << "    " << field.name << (field.averagedToNodes ? " (cell-centred, averaged to nodes)" : "") << ": "
                << rangeOf(all) << '\n';
    }
  }
  for (const std::string& note : c->notes) std::cout << "  note: " << note << '\n';
  return 0;
}

int printVts(const std::string& file) {
  std::filesystem::path piece = file;
  if (std::filesystem::path(file).extension() == ".pvd") {
    auto entries = grid::vtk::readPvd(file);
    if (!entries) {
      std::cerr << "warpvis info: " << entries.error().message << '\n';
      return 1;
    }
    std::cout << file << ": VTK collection of " << entries->size() << " dataset(s), t = " << entries->front().time
              << " .. " << entries->back().time << "; the first:\n";
    piece = entries->front().file;
  }
  auto v = grid::vtk::readVts(piece);
  if (!v) {
    std::cerr << "warpvis info: " << v.error().message << '\n';
    return 1;
  }
  std::cout << piece.string() << ": VTK StructuredGrid, extent " << v->extent[0] << " " << v->extent[1] << " "
            << v->extent[2] << " " << v->extent[3] << " " << v->extent[4] << " " << v->extent[5] << '\n';
  printZone(v->zone);
  for (const grid::vtk::PointArray& a : v->pointData) {
    std::vector<double> shown;
    if (a.components == 1) {
      shown = a.values;
    } else {
      for (size_t n = 0; n + size_t(a.components) <= a.values.size(); n += size_t(a.components)) {
        double sq = 0;
        for (int c = 0; c < a.components; ++c) sq += a.values[n + size_t(c)] * a.values[n + size_t(c)];
        shown.push_back(std::sqrt(sq));
      }
    }
    std::cout << "    " << a.name
              << (a.components == 1 ? "" : " (magnitude of " + std::to_string(a.components) + " components)") << ": "
              << rangeOf(shown) << '\n';
  }
  return 0;
}

int printPlot3dWith(const std::string& file, const std::string& qFile, const grid::plot3d::Options& options);

int printPlot3d(const std::string& file, const std::string& qFile, const grid::plot3d::FormatHints& hints) {
  grid::plot3d::Options options;
  options.hints = hints;
  return printPlot3dWith(file, qFile, options);
}

int printPlot3dWith(const std::string& file, const std::string& qFile, const grid::plot3d::Options& options) {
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
  auto options = egl::optionsForDeviceFlag(o.device);
  if (!options) {
    std::cerr << "warpvis info: " << options.error().message << '\n';
    return 2;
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
  auto context = egl::Context::create(*options);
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

// A VTK .p3d descriptor: its format settings, then its first time step's grid and Q file.
int printPlot3dMeta(const std::string& file) {
  auto meta = grid::plot3d::readMeta(file);
  if (!meta) {
    std::cerr << "warpvis info: " << meta.error().message << '\n';
    return 1;
  }
  std::cout << file << ": VTK PLOT3D descriptor, " << meta->steps.size()
            << " time step(s), t = " << meta->steps.front().time << " .. " << meta->steps.back().time
            << "; the first:\n";
  const grid::plot3d::MetaStep& first = meta->steps.front();
  return printPlot3dWith(first.grid.string(), first.solution ? first.solution->string() : std::string(), meta->options);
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
    auto hints = options->plot3d.hints();
    if (!hints) {
      std::cerr << "warpvis info: " << hints.error().message << '\n';
      return 2;
    }
    for (const std::string& f : options->files) {
      switch (classifyGridFile(f)) {
        case GridFormat::Raw: status = std::max(status, printDataset(f)); break;
        case GridFormat::Vtk: status = std::max(status, printVts(f)); break;
        case GridFormat::Cgns: status = std::max(status, printCgns(f)); break;
        case GridFormat::Plot3dMeta: status = std::max(status, printPlot3dMeta(f)); break;
        case GridFormat::Plot3d: status = std::max(status, printPlot3d(f, options->solution, *hints)); break;
      }
    }
    return status;
  };
}

}  // namespace warpvis::tool
