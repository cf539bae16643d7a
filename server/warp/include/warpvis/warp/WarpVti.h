#pragma once
// Export of a warp as VTK XML ImageData (.vti) for inspection in ParaView and for checks by
// other tools: the sample lattice is exactly an image (origin box.lo, spacing voxelSize()), with
// point data s, t, r (the stored, decoded values), stencil, class (0 exterior, 1 boundary,
// 2 interior) and, when given, the local maximum error. Raw appended data, little-endian,
// UInt64 block headers.

#include <warpvis/warp/WarpTexture.h>

#include <filesystem>
#include <vector>

namespace warpvis::warp {

Result<void> writeVti(const std::filesystem::path& path, const Warp& warp, const WarpTexture& texture,
                      const std::vector<float>* localError = nullptr);

}  // namespace warpvis::warp
