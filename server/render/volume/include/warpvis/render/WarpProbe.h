#pragma once
// The warp as the device interpolates it: a debug pass that fetches the warp texture at given
// physical points exactly as sample.glsl does (latticeCoord, then fetchLattice: hardware
// trilinear filtering, or MANUAL_FILTER's 8 texelFetch with fp32 weights) and reads the result
// back from an RGBA32F target. The report compares it with the exact inverse to show the effect
// of the device's filter precision on the warp error (hardware filtering uses fixed-point
// weights: 8 fractional bits on NVIDIA, and what llvmpipe uses is measured by the GL test).
//
// The warp is packed and uploaded as VolumeRenderer does it (RGBA16 with scale and bias, or
// RGBA32F, linear filtering, clamp to edge). Points are made relative to the box's lo corner in
// double and then rounded to float, as the renderer's ray positions are. Needs a current GL 4.5
// context; all calls on its thread.

#include <warpvis/render/Scene.h>
#include <warpvis/warp/WarpTexture.h>

#include <glm/vec4.hpp>

#include <memory>
#include <span>
#include <vector>

namespace warpvis::render {

class WarpProbe {
 public:
  static Result<std::unique_ptr<WarpProbe>> create();
  ~WarpProbe();
  WarpProbe(const WarpProbe&) = delete;
  WarpProbe& operator=(const WarpProbe&) = delete;

  // Uploads the warp's texture in `storage`; replaces a previous one.
  Result<void> setWarp(const warp::Warp& warp, warp::Storage storage);

  // Per point: (s,t,r) in grid-node units (the texel decoded in double: bias + scale · texel)
  // and the stencil in w, as the device's fetch returns them. Filter::Auto means Hardware.
  Result<std::vector<glm::dvec4>> probe(std::span<const glm::dvec3> points, Filter filter);

 private:
  WarpProbe() = default;
  struct Gpu;
  std::unique_ptr<Gpu> mGpu;
};

}  // namespace warpvis::render
