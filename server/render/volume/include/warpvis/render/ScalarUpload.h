#pragma once
// A time step's scalar texels as the renderer takes them, in any of the scalar texture's
// formats: the render layer's side of playback (server/stream converts steps into these; the
// renderer does not depend on it). And the renderer's upload counters, which playback reports
// and tests assert on (one warp upload, one scalar upload per step).

#include <warpvis/core/ScalarFormat.h>

#include <cstddef>
#include <cstdint>
#include <span>

namespace warpvis::render {

struct ScalarUpload {
  ScalarFormat format = ScalarFormat::Float32;
  std::span<const std::byte> texels;  // one per node, i fastest, host byte order
  // value = decodeScale · t + decodeBias for the texel t in [0, 1] a unorm fetch returns (float:
  // 1, 0). Folded into the transfer function's mapping, so its range is independent of these.
  double decodeScale = 1.0, decodeBias = 0.0;
  bool missingCode = false;  // unorm: code 0 marks NaN (compiles SCALAR_MISSING)
  std::uint64_t step = 0;    // identifies the step: the same step is not uploaded twice
};

struct UploadCounters {
  std::uint64_t warpUploads = 0, scalarUploads = 0, resampledUploads = 0;
  std::uint64_t warpBytes = 0, scalarBytes = 0, resampledBytes = 0;
  double warpSeconds = 0.0, scalarSeconds = 0.0;
  double resampledSeconds = 0.0;    // the CPU resampling and its upload
  std::uint64_t surfaceMeshes = 0;  // surface meshes built and uploaded (a new step builds none)
  std::uint64_t bytes() const { return warpBytes + scalarBytes + resampledBytes; }
};

}  // namespace warpvis::render
