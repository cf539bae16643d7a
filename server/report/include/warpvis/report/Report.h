#pragma once
// `warpvis report`: the measurements behind docs/results/ (issue 9). For each volume, each warp
// resolution, method (trilinear, tetra) and precision (RGBA16, RGBA32F), and each render mode
// (raycast, slice, resampled at several resolutions):
//   - warp build time, the builder's arrays (CPU memory) and the GPU texture's bytes;
//   - bytes uploaded per time step (the renderer's upload counters over the timed steps);
//   - the §4 geometric error (warp::measureError: mean, std, p99, max in % of the diagonal);
//   - the same error at a fixed set of probe points three ways: the CPU's emulation of a
//     trilinear fetch (warp::sampleWarp), and the device's own fetch (WarpProbe) with hardware
//     and with manual (fp32) filtering, so the device's filter precision shows;
//   - the image error against the exact CPU reference at a fixed set of views (RMSE and PSNR of
//     all views' pixels together), at a small image size because the reference is slow;
//   - the frame time at the frame size (default 640×480): the median over rotating frames,
//     each with a new time step uploaded first (the paper's time-varying frame rate), after
//     warm-up frames.
// Configurations whose error or frame time cannot be had (a failed render) carry NaN.

#include <warpvis/grid/CurvilinearGrid.h>
#include <warpvis/warp/Warp.h>
#include <warpvis/warp/WarpError.h>

#include <glm/vec2.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace warpvis::report {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A volume is measured as the renderers show it (server/pipeline): its zones, split at their
// seams when `splitSeams`. One rendered zone is measured in every configuration: its warp
// resolutions, the probes and the resampled lattices. Several (a multi-block dataset, or a
// zone that closes on itself) are measured with each warp budget shared by the pieces, raycast
// and slice against the multi-zone exact reference, the §4 error pooled over the pieces; probes
// and resampled mode are single-zone and left out. The paper's cases keep their seams (the
// paper's set-up, for its Figure 4 comparison).
struct Volume {
  std::string name;        // e.g. "shell 192x192x64"
  std::string paperModel;  // the paper's Figure 4 model of the same grid size, or empty
  std::vector<std::shared_ptr<const grid::Zone>> zones;
  std::function<std::vector<std::vector<float>>(int step)> field;  // node values of a step, per zone
  std::vector<warp::Resolution> warpResolutions;                   // one rendered zone
  std::vector<std::int64_t> warpBudgets;                           // several: voxels shared by the pieces
  bool splitSeams = false;
};

struct Settings {
  std::vector<warp::Method> methods{warp::Method::Trilinear, warp::Method::Tetra};
  std::vector<warp::Storage> storages{warp::Storage::Unorm16, warp::Storage::Float32};
  // Slice mode (the paper's timing mode) for these: each warp resolution, first method and
  // first storage only ("first"), every warp configuration ("all") or never ("none").
  std::string sliceConfigs = "first";
  int slices = 800;
  std::vector<int> resampled{64, 128, 256};  // resampled-mode lattices (points along the longest side)
  int frameWidth = 640, frameHeight = 480;
  int imageWidth = 160, imageHeight = 120;
  std::vector<glm::dvec2> views{{30.0, 20.0}, {150.0, -15.0}, {260.0, 50.0}};  // azimuth, elevation
  int warmupFrames = 1, frames = 5;
  double orbitDegrees = 3.0;  // per timed frame
  std::int64_t errorSamples = 1'000'000;
  std::int64_t probePoints = 100'000;
  int threads = 0;
};

struct ErrorSummary {
  std::int64_t samples = 0;
  double mean = kNaN, stddev = kNaN, p99 = kNaN, max = kNaN;  // % of the box diagonal
};

struct Row {
  std::string volume, paperModel, grid;
  int pieces = 1;       // rendered zones (several zones: the dataset's, split at their seams)
  std::string mode;     // raycast, slice, resampled
  std::string warpRes;  // the warp's resolution (resampled: the warp the lattice came from; several zones: the budget)
  std::string method;   // trilinear, tetra ("-" for resampled)
  std::string precision;  // rgba16, rgba32f (resampled: rg32f)
  int resampled = 0;      // lattice points along the longest side (resampled mode)
  std::string lattice;    // the resampled lattice's resolution
  double buildSeconds = kNaN;
  double buildMiB = kNaN;    // the builder's voxel arrays (str, class, cell)
  double textureMiB = kNaN;  // resident on the GPU: warp texture, or the resampled lattice
  double bytesPerStep = kNaN;
  ErrorSummary cpu;            // §4: Monte Carlo + interior voxel centres (measureError "all")
  ErrorSummary probeCpu;       // at the probe points, CPU sampleWarp
  ErrorSummary probeHw;        // at the probe points, device fetch, hardware filtering
  ErrorSummary probeManual;    // the same, MANUAL_FILTER (fp32 weights)
  double probeHwDelta = kNaN;  // max |q_device - q_cpu| over the probe points, in grid-node units
  double probeManualDelta = kNaN;
  double rmse = kNaN, psnr = kNaN;  // against the reference, all views
  double frameSeconds = kNaN;       // median time-varying frame (upload + draw + readback)
  double drawSeconds = kNaN;        // median draw alone
  bool pareto = false;              // on the volume's (frame time, RMSE) Pareto front
  std::string label() const;        // short, for the plot
};

struct Environment {
  std::string machine;   // CPU model, cores, OS
  std::string renderer;  // the EGL context's summary line
  std::string command;
  double wallSeconds = 0.0;
  std::vector<std::string> notes;  // skipped volumes, failures
};

struct Report {
  Settings settings;
  Environment environment;
  std::vector<std::string> volumes;  // in order
  std::vector<Row> rows;
};

using Log = std::function<void(const std::string&)>;

// Runs every measurement on the current GL context (created by the caller).
Result<std::vector<Row>> measureVolume(const Volume& volume, const Settings& settings, const Log& log);

// Marks, per volume, the rows on the Pareto front of (frameSeconds, rmse), both minimised
// (rows with NaN in either are never on it).
void markPareto(std::vector<Row>& rows);

// The indices of the non-dominated points (x, y both minimised), in ascending x.
std::vector<std::size_t> paretoFront(const std::vector<double>& x, const std::vector<double>& y);

std::string csv(const Report& report);
std::string markdown(const Report& report);
std::string svg(const Report& report);
std::string readmeSection(const Report& report);

// The machine: CPU model (/proc/cpuinfo), hardware threads, kernel (uname).
std::string describeMachine();

}  // namespace warpvis::report
