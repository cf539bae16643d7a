#include <warpvis/gl/Gl.h>
#include <warpvis/render/WarpProbe.h>
#include <warpvis/shaders/Program.h>

#include <algorithm>
#include <array>
#include <optional>

namespace warpvis::render {

namespace {

// Points per row of the point texture and render target, and rows per draw.
constexpr int kRowPoints = 1024;
constexpr int kMaxRows = 1024;

}  // namespace

struct WarpProbe::Gpu {
  gl::VertexArray vao;
  std::array<gl::Program, 2> programs{gl::Program(gl::NoCreate), gl::Program(gl::NoCreate)};  // hardware, manual
  gl::Texture warp{gl::NoCreate};
  grid::Aabb box;
  warp::Resolution res;
  glm::dvec3 scale{1.0}, bias{0.0};
};

WarpProbe::~WarpProbe() = default;

Result<std::unique_ptr<WarpProbe>> WarpProbe::create() {
  std::unique_ptr<WarpProbe> p(new WarpProbe());
  p->mGpu = std::make_unique<Gpu>();
  for (int manual = 0; manual < 2; ++manual) {
    std::vector<gl::Define> defines;
    if (manual) defines.push_back({"MANUAL_FILTER"});
    auto program = shaders::buildProgram("fullscreen.vert", {"sample.glsl", "warp_probe.frag"}, defines,
                                         manual ? "warp probe (manual filter)" : "warp probe");
    if (!program) return program.error();
    p->mGpu->programs[static_cast<std::size_t>(manual)] = std::move(*program);
  }
  if (auto ok = gl::checkError("creating the warp probe"); !ok) return ok.error();
  return p;
}

Result<void> WarpProbe::setWarp(const warp::Warp& w, warp::Storage storage) {
  const auto voxels = static_cast<std::size_t>(w.res.voxels());
  if (w.str.size() != voxels || w.cls.size() != voxels) {
    return makeError(ErrorCode::InvalidArgument, "WarpProbe: the warp's arrays do not match its resolution");
  }
  const warp::WarpTexture packed = warp::pack(w, storage);
  gl::Texture tex(GL_TEXTURE_3D);
  const bool unorm = storage == warp::Storage::Unorm16;
  glTextureStorage3D(tex.id(), 1, unorm ? GL_RGBA16 : GL_RGBA32F, w.res.nx, w.res.ny, w.res.nz);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (unorm) {
    glTextureSubImage3D(tex.id(), 0, 0, 0, 0, w.res.nx, w.res.ny, w.res.nz, GL_RGBA, GL_UNSIGNED_SHORT,
                        packed.rgba16.data());
  } else {
    glTextureSubImage3D(tex.id(), 0, 0, 0, 0, w.res.nx, w.res.ny, w.res.nz, GL_RGBA, GL_FLOAT, packed.rgba32f.data());
  }
  glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(tex.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(tex.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTextureParameteri(tex.id(), GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
  if (auto ok = gl::checkError("uploading the probe's warp texture " + w.res.toString()); !ok) return ok.error();
  mGpu->warp = std::move(tex);
  mGpu->box = w.box;
  mGpu->res = w.res;
  mGpu->scale = glm::dvec3(packed.scale);
  mGpu->bias = glm::dvec3(packed.bias);
  return {};
}

Result<std::vector<glm::dvec4>> WarpProbe::probe(std::span<const glm::dvec3> points, Filter filter) {
  if (!mGpu->warp) return makeError(ErrorCode::InvalidArgument, "WarpProbe::probe before setWarp");
  Gpu& g = *mGpu;
  const gl::Program& program = g.programs[filter == Filter::Manual ? 1 : 0];
  const GLuint id = program.id();
  // The renderer's lattice uniforms (VolumeRenderer::render), in double then rounded once.
  const glm::dvec3 n(g.res.nx, g.res.ny, g.res.nz);
  const glm::vec3 latticeScale((n - 1.0) / g.box.size()), texelSize(1.0 / n);
  glProgramUniform3f(id, program.uniformLocation("uLatticeScale"), latticeScale.x, latticeScale.y, latticeScale.z);
  glProgramUniform3f(id, program.uniformLocation("uTexelSize"), texelSize.x, texelSize.y, texelSize.z);
  glProgramUniform3i(id, program.uniformLocation("uWarpTexels"), g.res.nx, g.res.ny, g.res.nz);

  std::vector<glm::dvec4> out;
  out.reserve(points.size());
  const std::size_t chunk = std::size_t{kRowPoints} * kMaxRows;
  std::vector<float> in, texels;
  for (std::size_t first = 0; first < points.size(); first += chunk) {
    const std::size_t count = std::min(chunk, points.size() - first);
    const int width = static_cast<int>(std::min<std::size_t>(count, kRowPoints));
    const int height = static_cast<int>((count + kRowPoints - 1) / kRowPoints);
    const std::size_t cells = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    in.assign(cells * 4, 0.0f);
    for (std::size_t i = 0; i < count; ++i) {
      const glm::vec3 p(points[first + i] - g.box.lo);
      in[4 * i + 0] = p.x;
      in[4 * i + 1] = p.y;
      in[4 * i + 2] = p.z;
      in[4 * i + 3] = 1.0f;
    }
    gl::Texture pointTex(GL_TEXTURE_2D);
    glTextureStorage2D(pointTex.id(), 1, GL_RGBA32F, width, height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(pointTex.id(), 0, 0, 0, width, height, GL_RGBA, GL_FLOAT, in.data());
    gl::Texture target(GL_TEXTURE_2D);
    glTextureStorage2D(target.id(), 1, GL_RGBA32F, width, height);
    gl::Framebuffer fbo;
    fbo.attach(GL_COLOR_ATTACHMENT0, target);
    if (auto ok = fbo.checkComplete(); !ok) return ok.error();

    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo.id());
    glViewport(0, 0, width, height);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glBindTextureUnit(0, g.warp.id());
    glBindTextureUnit(4, pointTex.id());
    glUseProgram(id);
    glBindVertexArray(g.vao.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);

    texels.assign(cells * 4, 0.0f);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo.id());
    glNamedFramebufferReadBuffer(fbo.id(), GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, texels.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBindVertexArray(0);
    glUseProgram(0);
    glBindTextureUnit(4, 0);
    if (auto ok = gl::checkError("running the warp probe"); !ok) return ok.error();
    for (std::size_t i = 0; i < count; ++i) {
      const glm::dvec3 w(texels[4 * i + 0], texels[4 * i + 1], texels[4 * i + 2]);
      out.emplace_back(g.bias + g.scale * w, double(texels[4 * i + 3]));
    }
  }
  return out;
}

}  // namespace warpvis::render
