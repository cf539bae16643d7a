#pragma once
// Reading rendered pixels back to the CPU.

#include <warpvis/gl/Objects.h>

#include <cstdint>
#include <vector>

namespace warpvis::gl {

// RGBA8 pixels of colour attachment 0 of `fbo`, rows bottom-up as GL stores them.
std::vector<std::uint8_t> readPixelsRgba8(const Framebuffer& fbo, GLsizei width, GLsizei height);

}  // namespace warpvis::gl
