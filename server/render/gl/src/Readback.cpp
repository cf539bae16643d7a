#include <warpvis/gl/Readback.h>

namespace warpvis::gl {

std::vector<std::uint8_t> readPixelsRgba8(const Framebuffer& fbo, GLsizei width, GLsizei height) {
  std::vector<std::uint8_t> pixels(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo.id());
  glNamedFramebufferReadBuffer(fbo.id(), GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadnPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(pixels.size()), pixels.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  return pixels;
}

}  // namespace warpvis::gl
