#include <warpvis/gl/Readback.h>
#include <warpvis/gl/ShaderBuild.h>
#include <warpvis/selftest/TestPattern.h>
#include <warpvis/shaders/Program.h>

#include <array>

namespace warpvis::selftest {

std::uint32_t expectedPatternPixel(int x, int y) {
  const auto r = static_cast<std::uint32_t>(x & 255), g = static_cast<std::uint32_t>(y & 255);
  const auto b = static_cast<std::uint32_t>((x ^ y) & 255);
  return r | (g << 8) | (b << 16) | (255u << 24);
}

Result<PatternReport> renderTestPattern(int width, int height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    return makeError(ErrorCode::InvalidArgument, "test pattern size must be 1..16384 in each direction");
  }
  auto program = shaders::buildProgram("fullscreen.vert", {"test_pattern.frag"}, {}, "test pattern");
  if (!program) return program.error();

  gl::Renderbuffer color(GL_RGBA8, width, height);
  gl::Framebuffer fbo;
  fbo.attach(GL_COLOR_ATTACHMENT0, color);
  if (auto ok = fbo.checkComplete(); !ok) return ok.error();
  gl::VertexArray vao;  // core profile needs a bound VAO even without vertex attributes

  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo.id());
  glViewport(0, 0, width, height);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(program->id());
  glBindVertexArray(vao.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glUseProgram(0);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);

  PatternReport report;
  report.width = width;
  report.height = height;
  report.pixels = gl::readPixelsRgba8(fbo, width, height);
  if (auto ok = gl::checkError("rendering the test pattern"); !ok) return ok.error();
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* p =
          &report.pixels[4 * (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x))];
      const std::uint32_t got =
          p[0] | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 24);
      if (got != expectedPatternPixel(x, y)) ++report.mismatches;
    }
  }
  return report;
}

}  // namespace warpvis::selftest
