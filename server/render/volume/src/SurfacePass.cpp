// The surface pass of VolumeRenderer: the scene's surfaces and outline as meshes of the grid's
// nodes (SurfaceMesh.h), drawn with depth test into the two targets the volume pass reads: the
// lit surfaces on transparent (the passes after it put the background under them) and the
// distance t at which each pixel's ray meets a surface (where the ray ends, and behind which
// slices are hidden). The mesh is rebuilt only when the surfaces, the outline or the visible
// zones change; the colour by scalar comes from the volume's scalar texture, so a new time step
// uploads nothing here.

#include <warpvis/render/Lighting.h>

#include "RendererGpu.h"
#include "SurfaceMesh.h"

#include <glm/gtc/type_ptr.hpp>

#include <cstddef>
#include <numeric>

namespace warpvis::render {

using namespace detail;

namespace {

constexpr float kNoSurface = 3.0e38f;  // t where no surface is: beyond any ray

// Outlines in a colour that stands out from the background.
glm::vec3 lineColorFor(const glm::dvec4& background) {
  const double luminance = 0.2126 * background.r + 0.7152 * background.g + 0.0722 * background.b;
  return luminance > 0.5 ? glm::vec3(0.1f) : glm::vec3(0.9f);
}

grid::NodeRange unionOf(const grid::NodeRange& a, const grid::NodeRange& b) {
  grid::NodeRange u;
  for (int axis = 0; axis < 3; ++axis) {
    u.lo[axis] = std::min(a.lo[axis], b.lo[axis]);
    u.hi[axis] = std::max(a.hi[axis], b.hi[axis]);
  }
  return u;
}

}  // namespace

Result<bool> VolumeRenderer::drawSurfaces(const Scene& scene, const glm::mat4& viewProjection, const glm::vec3& eye,
                                          const glm::vec3& forward) {
  if (scene.surfaces.empty() && !scene.outline) return false;
  Gpu& g = *mGpu;

  // The visible rendered zones, each with its dataset zone's whole node range (the union of its
  // pieces: seam pieces tile their zone).
  std::vector<SurfaceZone> zones;
  glm::dvec3 boxLo{};
  if (mMulti) {
    const MultiZone& m = *mMulti;
    boxLo = m.box.lo;
    std::vector<std::size_t> visible = scene.zones;
    if (visible.empty()) {
      visible.resize(m.zones.size());
      std::iota(visible.begin(), visible.end(), std::size_t{0});
    }
    for (std::size_t z : visible) {
      const ZoneOrigin& o = *m.zones[z].origin;
      SurfaceZone sz{m.zones[z].zone.get(), o.datasetZone, o.range, o.range, m.scalarPlan.offsets[z]};
      for (const ZoneVolume& other : m.zones) {
        if (other.origin->datasetZone == o.datasetZone) sz.datasetRange = unionOf(sz.datasetRange, other.origin->range);
      }
      zones.push_back(sz);
    }
  } else {
    boxLo = mWarp->box.lo;
    const ZoneOrigin o = mOrigin.value_or(ZoneOrigin{scene.zone, grid::NodeRange::whole(mZone->dims())});
    zones.push_back({mZone.get(), o.datasetZone, o.range, o.range, glm::ivec3(0)});
  }
  // A plane must exist in every visible zone it applies to. A surface of a hidden zone is hidden
  // with it (whether the zone exists is the caller's to check: checkSurfaces on the dataset).
  for (std::size_t n = 0; n < scene.surfaces.size(); ++n) {
    const Surface& s = scene.surfaces[n];
    for (const SurfaceZone& z : zones) {
      if (s.zone && *s.zone != z.datasetZone) continue;
      if (auto ok = checkSurfaceInZone(s, n, z.datasetZone, z.datasetRange.dims()); !ok) return ok.error();
    }
  }

  // A gradient's middle decides (lines run across it).
  const glm::vec3 lineColor =
      lineColorFor(scene.backgroundTop ? 0.5 * (scene.background + *scene.backgroundTop) : scene.background);
  std::string key = scene.outline ? "outline" : "";
  for (const Surface& s : scene.surfaces) key += "|" + toString(s);
  // The zones by position in the volume (a new volume clears the key: clearVolumeState).
  for (const SurfaceZone& z : zones)
    key += "#" + std::to_string(z.datasetZone) + "." + std::to_string(z.range.lo[0]) + "." +
           std::to_string(z.range.lo[1]) + "." + std::to_string(z.range.lo[2]);
  key += "/" + std::to_string(lineColor.r);
  if (key != g.surfaceKey || !g.surfaceVao) {
    const auto t0 = Clock::now();
    const SurfaceMesh mesh = buildSurfaceMesh(zones, scene.surfaces, scene.outline, boxLo, lineColor);
    std::vector<std::uint32_t> indices = mesh.triangles;
    indices.insert(indices.end(), mesh.lines.begin(), mesh.lines.end());
    g.surfaceVertices = gl::Buffer();
    g.surfaceIndices = gl::Buffer();
    g.surfaceVao = gl::VertexArray();
    g.surfaceTriangleIndices = static_cast<GLsizei>(mesh.triangles.size());
    g.surfaceLineIndices = static_cast<GLsizei>(mesh.lines.size());
    if (!mesh.vertices.empty() && !indices.empty()) {
      g.surfaceVertices.storage(mesh.vertices.size() * sizeof(SurfaceVertex), mesh.vertices.data(), 0);
      g.surfaceIndices.storage(indices.size() * sizeof(std::uint32_t), indices.data(), 0);
      const GLuint vao = g.surfaceVao.id();
      glVertexArrayVertexBuffer(vao, 0, g.surfaceVertices.id(), 0, sizeof(SurfaceVertex));
      glVertexArrayElementBuffer(vao, g.surfaceIndices.id());
      const GLuint offsets[4] = {offsetof(SurfaceVertex, position), offsetof(SurfaceVertex, normal),
                                 offsetof(SurfaceVertex, node), offsetof(SurfaceVertex, color)};
      for (GLuint a = 0; a < 4; ++a) {
        glEnableVertexArrayAttrib(vao, a);
        if (a == 2) {
          glVertexArrayAttribIFormat(vao, a, 4, GL_INT, offsets[a]);
        } else {
          glVertexArrayAttribFormat(vao, a, a == 3 ? 4 : 3, GL_FLOAT, GL_FALSE, offsets[a]);
        }
        glVertexArrayAttribBinding(vao, a, 0);
      }
    }
    g.surfaceKey = key;
    ++mCounters.surfaceMeshes;
    g.uploadSeconds += secondsSince(t0);
  }

  if (!g.surfaceFbo) {
    g.surfaceColor = gl::Texture(GL_TEXTURE_2D);
    glTextureStorage2D(g.surfaceColor.id(), 1, GL_RGBA8, scene.width, scene.height);
    g.surfaceT = gl::Texture(GL_TEXTURE_2D);
    glTextureStorage2D(g.surfaceT.id(), 1, GL_R32F, scene.width, scene.height);
    g.surfaceDepth = gl::Renderbuffer(GL_DEPTH_COMPONENT32F, scene.width, scene.height);
    g.surfaceFbo = gl::Framebuffer();
    g.surfaceFbo.attach(GL_COLOR_ATTACHMENT0, g.surfaceColor);
    g.surfaceFbo.attach(GL_COLOR_ATTACHMENT1, g.surfaceT);
    g.surfaceFbo.attach(GL_DEPTH_ATTACHMENT, g.surfaceDepth);
    const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glNamedFramebufferDrawBuffers(g.surfaceFbo.id(), 2, buffers);
    if (auto ok = g.surfaceFbo.checkComplete(); !ok) return ok.error();
  }
  // Transparent where no surface is: the passes after it put the background under it there
  // (background.glsl underAt), one colour or a gradient.
  const float transparent[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  const float none[4] = {kNoSurface, 0.0f, 0.0f, 0.0f};
  const float far = 1.0f;
  glClearNamedFramebufferfv(g.surfaceFbo.id(), GL_COLOR, 0, transparent);
  glClearNamedFramebufferfv(g.surfaceFbo.id(), GL_COLOR, 1, none);
  glClearNamedFramebufferfv(g.surfaceFbo.id(), GL_DEPTH, 0, &far);
  if (g.surfaceTriangleIndices + g.surfaceLineIndices == 0) return true;

  ShaderFeatures sf;
  sf.pass = Pass::Surface;
  sf.logMapping = scene.transfer.mapping == Mapping::Log;
  sf.orthographic = scene.camera.projection == Projection::Orthographic;
  auto program = mPrograms->get(sf);
  if (!program) return program.error();
  const Uniforms u{(*program)->id()};
  u.set("uViewProjection", viewProjection);
  u.set("uOrigin", eye);
  u.set("uForward", forward);
  u.set("uNodeDecode", glm::vec2(g.scalarDecode));
  u.set("uNodeMissing", g.scalarMissing ? 1.0f : 0.0f);
  u.set("uLight", glm::vec4(float(kHeadlight.ambient), float(kHeadlight.diffuse), float(kHeadlight.specular),
                            float(kHeadlight.shininess)));
  u.set("uNanColor", glm::vec3(0.5f));
  // The node values are data values: the table's own mapping, not one folded with a unorm decode.
  const TableMapping tm = tableMapping(scene.transfer);
  u.set("uTableMapping", glm::vec2(float(tm.offset), float(tm.scale)));
  const double entries = mOptions.tableEntries;
  u.set("uTableTexture", glm::vec2(float((entries - 1.0) / entries), float(0.5 / entries)));

  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.surfaceFbo.id());
  glViewport(0, 0, scene.width, scene.height);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glBindTextureUnit(1, mMulti ? mMulti->scalarAtlas.id() : g.scalar.id());
  glBindTextureUnit(2, g.table.id());
  glUseProgram((*program)->id());
  glBindVertexArray(g.surfaceVao.id());
  if (g.surfaceTriangleIndices > 0) glDrawElements(GL_TRIANGLES, g.surfaceTriangleIndices, GL_UNSIGNED_INT, nullptr);
  if (g.surfaceLineIndices > 0) {
    glDrawElements(GL_LINES, g.surfaceLineIndices, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(std::size_t(g.surfaceTriangleIndices) * sizeof(std::uint32_t)));
  }
  glDisable(GL_DEPTH_TEST);
  glBindVertexArray(0);
  if (auto ok = gl::checkError("drawing the surfaces"); !ok) return ok.error();
  return true;
}

}  // namespace warpvis::render
