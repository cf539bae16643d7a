#pragma once
// How the warp texture stores (s,t,r) and the stencil: RGBA32F (every value as built) or RGBA16
// unorm (scaled and biased; WarpTexture.h). One enum for the warp files, the renderer and scenes
// (a scene's warpPrecision).

namespace warpvis::warp {

enum class Storage { Float32, Unorm16 };
const char* toString(Storage s);  // "rgba32f", "rgba16" (the warp files' and the reports' words)

}  // namespace warpvis::warp
