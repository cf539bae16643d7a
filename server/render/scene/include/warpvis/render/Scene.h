#pragma once
// Everything that decides one image: which zone and time step, the camera, the transfer
// function, the image size, how densely to sample, the background, the render mode and the
// precisions. Plain data; validate() checks it against configurable limits and resolve() fills
// the automatic values from the volume's box.

#include <warpvis/core/ScalarFormat.h>
#include <warpvis/render/Camera.h>
#include <warpvis/render/Surfaces.h>
#include <warpvis/render/TransferFunction.h>
#include <warpvis/warp/Storage.h>

#include <glm/vec4.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace warpvis::render {

enum class RenderMode {
  Raycast,    // warp-texture ray casting (default)
  Slice,      // the paper's view-aligned slicing with `slices` slices
  Resampled,  // the scalar field resampled onto a regular grid through the warp, ray cast directly
  Reference,  // the CPU reference: exact point location at every ray sample
};
const char* toString(RenderMode m);
Result<RenderMode> parseRenderMode(const std::string& text);

// How the GPU interpolates the warp (and the scalar) between texels. GPUs filter with 8-bit
// fractional weights (1/256 of a texel), which can dominate the warp error at fine resolutions;
// Manual fetches the 8 texels and weighs them in fp32. Auto picks Manual only when the scene's
// error target (below) is smaller than what 8-bit weights allow.
enum class Filter { Auto, Hardware, Manual };
const char* toString(Filter f);
Result<Filter> parseFilter(const std::string& text);

// A scene's warp storage in the CLI's words: "float32" (RGBA32F) or "unorm16" (RGBA16). The
// warp files and reports call the same two rgba32f and rgba16 (warp::toString).
const char* warpPrecisionName(warp::Storage s);
Result<warp::Storage> parseWarpPrecision(const std::string& text);

struct Scene {
  std::size_t zone = 0;  // one-zone pipelines: the dataset zone they render
  // Multi-zone volumes: the visible zones, ascending and distinct; empty: all of them.
  std::vector<std::size_t> zones;
  std::size_t step = 0;  // time step index
  Camera camera;
  TransferFunction transfer;
  int width = 640, height = 480;
  double sampleDistance = 0.0;       // world units between ray samples; 0: box diagonal / 500
  int slices = 800;                  // slice mode (the paper's count)
  double opacityUnitDistance = 0.0;  // world units; 0: box diagonal / 60 (the peers' setting)
  glm::dvec4 background{0.0, 0.0, 0.0, 1.0};
  // Set: the background is a vertical gradient, `background` on the bottom row and this on the
  // top row (ParaView's Background / Background2), linear in the row (backgroundAt).
  std::optional<glm::dvec4> backgroundTop;
  RenderMode mode = RenderMode::Raycast;
  Filter filter = Filter::Auto;
  double errorTarget = 0.0;  // acceptable warp error in texels for Filter::Auto; 0: 1/256 (hardware suffices)
  warp::Storage warpPrecision = warp::Storage::Unorm16;
  // The scalar texture's storage: the values as read, or quantised to 16 or 8 bits (one range
  // over the visible zones; ScalarFormat.h).
  ScalarFormat scalarPrecision = ScalarFormat::Float32;
  int resampledResolution = 256;  // Resampled mode: voxels along the box's longest side
  // Opaque surfaces drawn with the volume (Surfaces.h); the rays end at them.
  std::vector<Surface> surfaces;
  // The visible zones' boundary edges (the grid lines along each zone's 12 edges) as lines.
  bool outline = false;
  // Light the volume's samples with the headlight (Lighting.h), the normal the scalar's gradient
  // in physical space. Ray casting, slicing and the reference; not resampled mode.
  bool shading = false;
  // A scalar bar burned into the frame after it is rendered (render/ScalarBar.h): the field's
  // name, the colour map over the transfer function's range, round ticks. Drawn by the daemon and
  // `warpvis render`, not by the volume renderer.
  bool scalarBar = false;
  // Every member: two equal scenes render the same picture of the same data.
  bool operator==(const Scene&) const = default;
};

struct SceneLimits {
  int maxWidth = 8192, maxHeight = 8192;
  std::int64_t maxPixels = std::int64_t{8192} * 4096;
  int maxSlices = 16384;
  std::int64_t maxSamplesPerRay = 1 << 16;  // box diagonal / sampleDistance
  int maxResampledResolution = 1024;
  // What one frame may cost, so that one request cannot hold the render thread (and every other
  // session) for minutes or take the machine's memory: pixels × samples along the box diagonal
  // (the most a frame's rays take; 2^35 lets an 8192×4096 image at ~1000 samples a ray through,
  // not 65 000), and the resampled lattice's points (2^25: ~270 MB of lattice and texture).
  std::int64_t maxSamplesPerFrame = std::int64_t{1} << 35;
  std::int64_t maxResampledPoints = std::int64_t{1} << 25;
};

// Fails with a message naming the field and the allowed range: sizes < 1 or over the limits, a
// bad camera or transfer function, a non-finite or negative distance, too many samples per ray,
// background components outside [0, 1], a zone or step index the dataset does not have, a zone
// list that is not ascending and distinct.
// What a frame of `scene` costs at most, in samples: pixels × samples along the box diagonal
// (slice mode: pixels × slices). The limit maxSamplesPerFrame and the daemon's banded frames
// (a costly frame drawn in bands of rows, other sessions' frames in between) both use it.
double frameSamples(const Scene& scene, const grid::Aabb& box);

// Rows `top` … `top + rows - 1` of a frame (0 at the top, as images are stored): a band drawn
// on its own, each pixel exactly as in the whole frame.
struct RowBand {
  int top = 0, rows = 0;
};

Result<void> validateScene(const Scene& scene, const SceneLimits& limits, const grid::Aabb& box, std::size_t zones,
                           std::size_t steps);

// The background of image row `row` (0 at the top, as images are stored) of a scene `height`
// rows high: `background`, or with a gradient the mix from the bottom row's to the top row's.
glm::dvec4 backgroundAt(const Scene& scene, int row);

// The scene with its automatic values (sampleDistance, opacityUnitDistance) filled in for a
// volume with this box.
Scene resolveScene(const Scene& scene, const grid::Aabb& box);

// Filter::Auto's choice: Manual when errorTarget > 0 and below 1/256 texel.
Filter effectiveFilter(const Scene& scene);

}  // namespace warpvis::render
