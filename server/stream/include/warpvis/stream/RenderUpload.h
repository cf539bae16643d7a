#pragma once
// A prepared step as the renderer's ScalarUpload (header-only: for code that links the renderer
// anyway; warpvis_stream itself has no GL dependency).

#include <warpvis/render/ScalarUpload.h>
#include <warpvis/stream/Quantize.h>

namespace warpvis::stream {

// The upload refers to the step's bytes: keep the step alive until setScalars returns.
inline render::ScalarUpload toUpload(const PreparedStep& p) {
  render::ScalarUpload u;
  u.format = p.format;
  u.texels = p.bytes;
  u.decodeScale = p.decodeScale();
  u.decodeBias = p.decodeBias();
  u.missingCode = p.nanCode;
  u.step = p.step;
  return u;
}

}  // namespace warpvis::stream
