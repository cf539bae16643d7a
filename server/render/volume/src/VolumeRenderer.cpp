#include <warpvis/gl/Gl.h>
#include <warpvis/render/Compositing.h>
#include <warpvis/render/Lighting.h>
#include <warpvis/render/VolumeRenderer.h>
#include <warpvis/shaders/Program.h>
#include <warpvis/stream/Quantize.h>

#include "EmptySpace.h"
#include "RendererGpu.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

namespace warpvis::render {

using namespace detail;

namespace {

// Range of the box's corners along `forward`, measured from `eye`.
void depthRange(const grid::Aabb& box, const glm::dvec3& eye, const glm::dvec3& forward, double& dmin, double& dmax) {
  dmin = std::numeric_limits<double>::max();
  dmax = std::numeric_limits<double>::lowest();
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 corner((c & 1) ? box.hi.x : box.lo.x, (c & 2) ? box.hi.y : box.lo.y,
                            (c & 4) ? box.hi.z : box.lo.z);
    const double d = glm::dot(corner - eye, forward);
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
  }
}

}  // namespace

VolumeRenderer::~VolumeRenderer() = default;

Result<std::unique_ptr<VolumeRenderer>> VolumeRenderer::create(const RendererOptions& options) {
  if (options.tableEntries < 2 || options.tableEntries > 65536) {
    return makeError(ErrorCode::InvalidArgument, "transfer-function table entries must be 2..65536");
  }
  std::unique_ptr<VolumeRenderer> r(new VolumeRenderer());
  r->mOptions = options;
  r->mPrograms = options.programs ? options.programs : std::make_shared<ProgramCache>();
  r->mGpu = std::make_unique<Gpu>();
  glTextureStorage1D(r->mGpu->table.id(), 1, GL_RGBA32F, options.tableEntries);
  glTextureParameteri(r->mGpu->table.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(r->mGpu->table.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(r->mGpu->table.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  if (options.countSamples) {
    r->mGpu->counter = gl::Buffer();
    r->mGpu->counter.storage(sizeof(GLuint), nullptr, GL_DYNAMIC_STORAGE_BIT);
  }
  if (auto ok = gl::checkError("creating the volume renderer"); !ok) return ok.error();
  return r;
}

Result<void> detail::checkZoneVolume(const grid::Zone& zone, const warp::Warp& warp, const std::string& name) {
  const glm::dvec3 size = warp.box.size();
  if (!(size.x > 0.0 && size.y > 0.0 && size.z > 0.0)) {
    return makeError(ErrorCode::InvalidArgument, name + " has a flat bounding box: nothing to render");
  }
  const auto voxels = static_cast<std::size_t>(warp.res.voxels());
  if (warp.str.size() != voxels || warp.cls.size() != voxels) {
    return makeError(ErrorCode::InvalidArgument,
                     name + ": the warp's arrays do not match its resolution " + warp.res.toString());
  }
  if (warp.box.lo != zone.bounds().lo || warp.box.hi != zone.bounds().hi) {
    return makeError(ErrorCode::InvalidArgument, name + ": the warp was not built for this zone (its box differs)");
  }
  return {};
}

void VolumeRenderer::clearVolumeState(bool keepScalarStorage) {
  mScalars.clear();
  mStep.reset();
  mUploaded = false;
  mLattice.reset();
  mGpu->warp = gl::Texture(gl::NoCreate);
  mGpu->warpPrecision.reset();
  if (!keepScalarStorage) {
    mGpu->scalar = gl::Texture(gl::NoCreate);
    mGpu->scalarFormat.reset();
  }
  mGpu->scalarStep.reset();
  mGpu->scalarMissing = false;
  mGpu->resampled = gl::Texture(gl::NoCreate);
  mGpu->resampledStep.reset();
  mGpu->bricks.reset();
  mGpu->brickBuffer = gl::Buffer(gl::NoCreate);
  mGpu->surfaceKey.clear();  // the surfaces' mesh was of the old zones
}

Result<void> VolumeRenderer::setVolume(std::shared_ptr<const grid::Zone> zone, std::shared_ptr<const warp::Warp> warp) {
  if (!zone || !warp) return makeError(ErrorCode::InvalidArgument, "setVolume: zone and warp are required");
  if (auto ok = detail::checkZoneVolume(*zone, *warp, "zone '" + zone->name() + "'"); !ok) return ok;
  mMulti.reset();
  mOrigin.reset();
  // A moving grid keeps its dims from step to step: the scalar texture's storage stays.
  const bool sameDims = mZone && mZone->dims() == zone->dims();
  mZone = std::move(zone);
  mWarp = std::move(warp);
  clearVolumeState(sameDims);
  mGpu->bricks = detail::occupiedBricks(*mWarp);
  return {};
}

Result<void> VolumeRenderer::setScalars(std::span<const float> values, std::uint64_t step) {
  if (mMulti) {
    return makeError(ErrorCode::InvalidArgument, "setScalars: a volume of " + std::to_string(mMulti->zones.size()) +
                                                     " zones takes its values per zone");
  }
  if (!mZone) return makeError(ErrorCode::InvalidArgument, "setScalars before setVolume");
  if (static_cast<std::int64_t>(values.size()) != mZone->dims().nodes()) {
    return makeError(ErrorCode::InvalidArgument, "setScalars: " + std::to_string(values.size()) + " values for zone '" +
                                                     mZone->name() + "' of " + std::to_string(mZone->dims().nodes()) +
                                                     " nodes");
  }
  if (!mUploaded && mStep == step) return {};
  mScalars.assign(values.begin(), values.end());
  mScalarsHaveNaN = std::any_of(mScalars.begin(), mScalars.end(), [](float v) { return std::isnan(v); });
  mStep = step;
  mUploaded = false;
  mGpu->scalarStep.reset();
  return {};
}

Result<void> VolumeRenderer::setScalars(const ScalarUpload& upload) {
  if (mMulti) {
    return makeError(ErrorCode::InvalidArgument, "setScalars: prepared uploads are for one-zone volumes; a volume of " +
                                                     std::to_string(mMulti->zones.size()) +
                                                     " zones takes float values per zone");
  }
  if (!mZone) return makeError(ErrorCode::InvalidArgument, "setScalars before setVolume");
  const std::size_t perValue =
      upload.format == ScalarFormat::Unorm8 ? 1 : (upload.format == ScalarFormat::Unorm16 ? 2 : 4);
  const auto nodes = static_cast<std::size_t>(mZone->dims().nodes());
  if (upload.texels.size() != nodes * perValue) {
    return makeError(ErrorCode::InvalidArgument, std::string("setScalars: ") + std::to_string(upload.texels.size()) +
                                                     " bytes of " + toString(upload.format) + " for zone '" +
                                                     mZone->name() + "' of " + std::to_string(nodes) + " nodes (" +
                                                     std::to_string(nodes * perValue) + " bytes expected)");
  }
  if (!std::isfinite(upload.decodeScale) || !std::isfinite(upload.decodeBias)) {
    return makeError(ErrorCode::InvalidArgument, "setScalars: the decode is not finite");
  }
  if (mUploaded && mStep == upload.step && mGpu->scalarFormat == upload.format) return {};
  if (auto ok = uploadScalarTexels(upload.format, upload.texels.data(), upload.texels.size()); !ok) return ok;
  mScalars.clear();
  mUploaded = true;
  mStep = upload.step;
  mGpu->scalarStep = upload.step;
  mGpu->scalarDecode =
      upload.format == ScalarFormat::Float32 ? glm::dvec2(1.0, 0.0) : glm::dvec2(upload.decodeScale, upload.decodeBias);
  mGpu->scalarMissing = upload.missingCode && upload.format != ScalarFormat::Float32;
  return {};
}

Result<void> VolumeRenderer::uploadScalarTexels(ScalarFormat format, const void* texels, std::size_t bytes) {
  const auto t0 = Clock::now();
  Gpu& g = *mGpu;
  const grid::Dims& d = mZone->dims();
  const auto ni = static_cast<GLsizei>(d.ni), nj = static_cast<GLsizei>(d.nj), nk = static_cast<GLsizei>(d.nk);
  if (g.scalarFormat != format || !g.scalar) {
    // Storage once per zone dims and format; each later step only replaces the texels.
    g.scalar = gl::Texture(GL_TEXTURE_3D);
    const GLenum internal =
        format == ScalarFormat::Unorm8 ? GL_R8 : (format == ScalarFormat::Unorm16 ? GL_R16 : GL_R32F);
    glTextureStorage3D(g.scalar.id(), 1, internal, ni, nj, nk);
    setLinearClamp(g.scalar.id());
    g.scalarFormat = format;
  }
  // Orphaning (glNamedBufferData with no data) lets the driver hand out fresh memory while an
  // earlier upload may still read the old block; two buffers in turn keep that from piling up.
  gl::Buffer& buffer = g.unpack[static_cast<std::size_t>(g.unpackNext)];
  g.unpackNext ^= 1;
  if (!buffer) buffer = gl::Buffer();
  glNamedBufferData(buffer.id(), static_cast<GLsizeiptr>(bytes), nullptr, GL_STREAM_DRAW);
  void* mapped = glMapNamedBufferRange(buffer.id(), 0, static_cast<GLsizeiptr>(bytes),
                                       GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_BUFFER_BIT);
  if (mapped == nullptr) return makeError(ErrorCode::Internal, "mapping the scalar upload buffer failed");
  std::memcpy(mapped, texels, bytes);
  glUnmapNamedBuffer(buffer.id());
  const GLenum type = format == ScalarFormat::Unorm8 ? GL_UNSIGNED_BYTE
                                                     : (format == ScalarFormat::Unorm16 ? GL_UNSIGNED_SHORT : GL_FLOAT);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, buffer.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage3D(g.scalar.id(), 0, 0, 0, 0, ni, nj, nk, GL_RED, type, nullptr);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  if (auto ok = gl::checkError("uploading the scalar texture"); !ok) return ok.error();
  const double seconds = secondsSince(t0);
  ++mCounters.scalarUploads;
  mCounters.scalarBytes += bytes;
  mCounters.scalarSeconds += seconds;
  g.uploadSeconds += seconds;
  return {};
}

Result<void> VolumeRenderer::ensureWarp(warp::Storage precision) {
  if (mGpu->warpPrecision == precision) return {};
  const auto t0 = Clock::now();
  const warp::WarpTexture packed = warp::pack(*mWarp, precision);
  gl::Texture tex(GL_TEXTURE_3D);
  const warp::Resolution& r = mWarp->res;
  glTextureStorage3D(tex.id(), 1, precision == warp::Storage::Unorm16 ? GL_RGBA16 : GL_RGBA32F, r.nx, r.ny, r.nz);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (precision == warp::Storage::Unorm16) {
    glTextureSubImage3D(tex.id(), 0, 0, 0, 0, r.nx, r.ny, r.nz, GL_RGBA, GL_UNSIGNED_SHORT, packed.rgba16.data());
  } else {
    glTextureSubImage3D(tex.id(), 0, 0, 0, 0, r.nx, r.ny, r.nz, GL_RGBA, GL_FLOAT, packed.rgba32f.data());
  }
  setLinearClamp(tex.id());
  if (auto ok = gl::checkError("uploading the warp texture " + r.toString()); !ok) return ok.error();
  mGpu->warp = std::move(tex);
  mGpu->warpPrecision = precision;
  mGpu->warpScale = packed.scale;
  mGpu->warpBias = packed.bias;
  const double seconds = secondsSince(t0);
  ++mCounters.warpUploads;
  mCounters.warpBytes += static_cast<std::uint64_t>(r.voxels()) * (precision == warp::Storage::Unorm16 ? 8u : 16u);
  mCounters.warpSeconds += seconds;
  mGpu->uploadSeconds += seconds;
  return {};
}

Result<void> VolumeRenderer::ensureScalars(ScalarFormat format) {
  if (!mStep) return makeError(ErrorCode::InvalidArgument, "render: no scalar values set (setScalars)");
  if (mUploaded) return {};  // setScalars(ScalarUpload) put the step in the texture already
  if (mGpu->scalarFormat == format && mGpu->scalarStep == mStep) return {};
  if (format == ScalarFormat::Float32) {
    if (auto ok = uploadScalarTexels(format, mScalars.data(), mScalars.size() * sizeof(float)); !ok) return ok;
    mGpu->scalarDecode = {1.0, 0.0};
    mGpu->scalarMissing = false;
  } else {
    // The one quantiser (stream/Quantize.h): the step's own finite range, code 0 for NaN.
    auto q = stream::prepareStep(mScalars, format, stream::finiteRange(mScalars));
    if (!q) return q.error();
    if (auto ok = uploadScalarTexels(format, q->bytes.data(), q->bytes.size()); !ok) return ok;
    mGpu->scalarDecode = {q->decodeScale(), q->decodeBias()};
    mGpu->scalarMissing = q->nanCode;
  }
  mGpu->scalarStep = mStep;
  return {};
}

Result<void> VolumeRenderer::ensureResampled(int longestSide) {
  if (!mStep) return makeError(ErrorCode::InvalidArgument, "render: no scalar values set (setScalars)");
  if (mUploaded) {
    return makeError(ErrorCode::InvalidArgument,
                     "resampled mode resamples the step's float values: use setScalars(values), not a ScalarUpload");
  }
  if (!mLattice || mGpu->resampledSide != longestSide) {
    auto lattice = ResampledLattice::build(*mZone, *mWarp, longestSide, mOptions.threads);
    if (!lattice) return lattice.error();
    mLattice = std::move(*lattice);
    mGpu->resampled = gl::Texture(gl::NoCreate);
    mGpu->resampledStep.reset();
    mGpu->resampledSide = longestSide;
  }
  if (mGpu->resampledStep == mStep) return {};
  const auto t0 = Clock::now();
  auto rg = mLattice->resample(mScalars, mOptions.threads);
  if (!rg) return rg.error();
  const warp::Resolution& r = mLattice->resolution();
  if (!mGpu->resampled) {
    mGpu->resampled = gl::Texture(GL_TEXTURE_3D);
    glTextureStorage3D(mGpu->resampled.id(), 1, GL_RG32F, r.nx, r.ny, r.nz);
    setLinearClamp(mGpu->resampled.id());
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage3D(mGpu->resampled.id(), 0, 0, 0, 0, r.nx, r.ny, r.nz, GL_RG, GL_FLOAT, rg->data());
  if (auto ok = gl::checkError("uploading the resampled grid " + r.toString()); !ok) return ok.error();
  mGpu->resampledStep = mStep;
  const double seconds = secondsSince(t0);
  ++mCounters.resampledUploads;
  mCounters.resampledBytes += rg->size() * sizeof(float);
  mCounters.resampledSeconds += seconds;
  mGpu->uploadSeconds += seconds;
  return {};
}

Result<void> VolumeRenderer::ensureTable(const Scene& scene, bool precorrected) {
  // The table depends on the function, and for ray casting on the step and unit distance too.
  std::vector<double> key{precorrected ? 1.0 : 0.0, scene.sampleDistance, scene.opacityUnitDistance,
                          scene.transfer.mapping == Mapping::Log ? 1.0 : 0.0};
  for (const ColorPoint& c : scene.transfer.color) key.insert(key.end(), {c.value, c.r, c.g, c.b});
  key.push_back(-1.0);
  for (const OpacityPoint& o : scene.transfer.opacity) key.insert(key.end(), {o.value, o.alpha});
  if (key == mGpu->tableKey) return {};
  const auto t0 = Clock::now();
  std::vector<glm::vec4> texels = table(scene.transfer, mOptions.tableEntries);
  if (precorrected) {
    for (glm::vec4& t : texels) {
      t.a = static_cast<float>(correctOpacity(double(t.a), scene.sampleDistance, scene.opacityUnitDistance));
    }
  }
  glTextureSubImage1D(mGpu->table.id(), 0, 0, mOptions.tableEntries, GL_RGBA, GL_FLOAT, texels.data());
  if (auto ok = gl::checkError("uploading the transfer function"); !ok) return ok.error();
  mGpu->tableKey = std::move(key);
  mGpu->uploadSeconds += secondsSince(t0);
  return {};
}

Result<void> VolumeRenderer::ensureTargets(int width, int height, bool accumulation) {
  Gpu& g = *mGpu;
  if (g.width != width || g.height != height || !g.fbo) {
    g.color = gl::Renderbuffer(GL_RGBA8, width, height);
    g.fbo = gl::Framebuffer();
    g.fbo.attach(GL_COLOR_ATTACHMENT0, g.color);
    if (auto ok = g.fbo.checkComplete(); !ok) return ok.error();
    g.pbo = gl::Buffer();
    g.pbo.storage(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, nullptr, GL_MAP_READ_BIT);
    g.accumulation = gl::Texture(gl::NoCreate);
    g.accumulationFbo = gl::Framebuffer(gl::NoCreate);
    g.bounds = gl::Texture(gl::NoCreate);
    g.boundsFbo = gl::Framebuffer(gl::NoCreate);
    g.surfaceFbo = gl::Framebuffer(gl::NoCreate);
    g.surfaceColor = gl::Texture(gl::NoCreate);
    g.surfaceT = gl::Texture(gl::NoCreate);
    g.surfaceDepth = gl::Renderbuffer(gl::NoCreate);
    g.width = width;
    g.height = height;
  }
  if (accumulation && !g.accumulation) {
    g.accumulation = gl::Texture(GL_TEXTURE_2D);
    glTextureStorage2D(g.accumulation.id(), 1, GL_RGBA32F, width, height);
    g.accumulationFbo = gl::Framebuffer();
    g.accumulationFbo.attach(GL_COLOR_ATTACHMENT0, g.accumulation);
    if (auto ok = g.accumulationFbo.checkComplete(); !ok) return ok.error();
  }
  return gl::checkError("allocating render targets");
}

Result<GLuint> VolumeRenderer::underProgram(Pass pass, const Scene& scene, bool surfaces) {
  ShaderFeatures f;
  f.pass = pass;
  f.surfaces = surfaces;
  f.backgroundGradient = scene.backgroundTop.has_value();
  auto program = mPrograms->get(f);
  if (!program) return program.error();
  const GLuint id = (*program)->id();
  Uniforms{id}.setBackground(scene);
  return id;
}

Result<void> VolumeRenderer::drawRayBounds(const Scene& scene, const glm::mat4& viewProjection, const glm::vec3& eye,
                                           const glm::vec3& forward) {
  Gpu& g = *mGpu;
  const detail::Bricks& bricks = *g.bricks;
  if (!g.brickBuffer) {
    g.brickBuffer = gl::Buffer();
    g.brickBuffer.storage(bricks.loHi.size() * sizeof(glm::vec3), bricks.loHi.data(), 0);
    g.brickVao = gl::VertexArray();
    const GLuint vao = g.brickVao.id();
    glVertexArrayVertexBuffer(vao, 0, g.brickBuffer.id(), 0, 2 * sizeof(glm::vec3));
    glVertexArrayBindingDivisor(vao, 0, 1);
    for (GLuint a = 0; a < 2; ++a) {
      glEnableVertexArrayAttrib(vao, a);
      glVertexArrayAttribFormat(vao, a, 3, GL_FLOAT, GL_FALSE, a * sizeof(glm::vec3));
      glVertexArrayAttribBinding(vao, a, 0);
    }
  }
  if (!g.bounds) {
    g.bounds = gl::Texture(GL_TEXTURE_2D);
    glTextureStorage2D(g.bounds.id(), 1, GL_RG32F, scene.width, scene.height);
    g.boundsFbo = gl::Framebuffer();
    g.boundsFbo.attach(GL_COLOR_ATTACHMENT0, g.bounds);
    if (auto ok = g.boundsFbo.checkComplete(); !ok) return ok.error();
  }
  const bool ortho = scene.camera.projection == Projection::Orthographic;
  gl::Program& program = g.brickPrograms[ortho ? 1 : 0];
  if (!program) {
    std::vector<gl::Define> defines;
    if (ortho) defines.push_back({"ORTHOGRAPHIC"});
    auto linked =
        shaders::buildProgram("bricks.vert", {"bricks.frag"}, defines, ortho ? "bricks (orthographic)" : "bricks");
    if (!linked) return linked.error();
    program = std::move(*linked);
  }
  const Uniforms u{program.id()};
  u.set("uViewProjection", viewProjection);
  u.set("uOrigin", eye);
  u.set("uForward", forward);
  const float far[4] = {3.0e38f, 3.0e38f, 0.0f, 0.0f};
  glClearNamedFramebufferfv(g.boundsFbo.id(), GL_COLOR, 0, far);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.boundsFbo.id());
  glViewport(0, 0, scene.width, scene.height);
  glDisable(GL_CULL_FACE);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendEquation(GL_MIN);  // both channels: min t and min -t, i.e. the first entry and the last exit
  glUseProgram(program.id());
  glBindVertexArray(g.brickVao.id());
  glDrawArraysInstanced(GL_TRIANGLES, 0, 36, static_cast<GLsizei>(bricks.occupied()));
  glBlendEquation(GL_FUNC_ADD);
  glDisable(GL_BLEND);
  return gl::checkError("drawing the empty-space bounds");
}

ShaderFeatures VolumeRenderer::featuresFor(const Scene& scene) const {
  ShaderFeatures f;
  f.pass = scene.mode == RenderMode::Slice ? Pass::Slice
                                           : (scene.mode == RenderMode::Resampled ? Pass::Resampled : Pass::Raycast);
  // The stencil only matters where exterior voxels (whose warp values are meaningless) exist.
  const bool exterior = mMulti ? mMulti->exterior : (mWarp && mWarp->stats.exterior > 0);
  f.stencil = exterior && !mOptions.withoutStencil;
  f.multiZone = mMulti != nullptr;
  f.overlap = mMulti && mMulti->overlap;
  // A prepared upload brings its own format; otherwise the scene's precision decides.
  f.scalarFormat = mUploaded ? mGpu->scalarFormat.value_or(ScalarFormat::Float32) : scene.scalarPrecision;
  // Quantised here, NaN takes code 0 (ensureScalars); uploads say whether they have it.
  f.scalarMissing = mUploaded ? mGpu->scalarMissing : mScalarsHaveNaN && f.scalarFormat != ScalarFormat::Float32;
  if (mMulti) {
    // Zones come prepared all alike or not at all (render checks): the first visible one tells
    // the format; any visible zone with NaN at 16 or 8 bits makes the samples test code 0.
    const MultiZone& m = *mMulti;
    std::vector<std::size_t> visible = scene.zones;
    if (visible.empty())
      for (std::size_t z = 0; z < m.zones.size(); ++z) visible.push_back(z);
    const std::size_t first = visible.empty() ? 0 : visible.front();
    const bool prepared = first < m.prepared.size() && m.prepared[first];
    if (prepared) f.scalarFormat = m.prepared[first]->format;
    f.scalarMissing =
        f.scalarFormat != ScalarFormat::Float32 && std::any_of(visible.begin(), visible.end(), [&](std::size_t z) {
          if (z >= m.zones.size()) return false;
          return prepared ? m.prepared[z] && m.prepared[z]->missing : bool(m.valuesHaveNaN[z]);
        });
  }
  f.manualFilter = effectiveFilter(scene) == Filter::Manual;
  f.logMapping = scene.transfer.mapping == Mapping::Log;
  f.orthographic = scene.camera.projection == Projection::Orthographic;
  f.countSamples = mOptions.countSamples;
  f.surfaces = !scene.surfaces.empty() || scene.outline;
  f.shading = scene.shading;
  f.backgroundGradient = scene.backgroundTop.has_value();
  // Empty-space skipping pays where bricks are empty, and is exact only while the camera is
  // outside every occupied brick (a ray starting inside one would skip to its first exit).
  // Bricks of exterior voxels are empty only because the stencil cuts them: without the stencil
  // (a diagnostic) their warp values would show, so they must be marched.
  if (f.pass == Pass::Raycast && f.stencil && mOptions.skipEmptySpace && (mWarp || mMulti) && mGpu->bricks &&
      mGpu->bricks->occupied() > 0 && mGpu->bricks->occupied() < mGpu->bricks->total) {
    const grid::Aabb& box = mMulti ? mMulti->box : mWarp->box;
    const Scene resolved = resolveScene(scene, box);
    const glm::dvec3 eye = scene.camera.position - box.lo;
    const double margin = 2.0 * resolved.sampleDistance + 1e-5 * box.diagonal();
    // Orthographic rays start on the image plane: every occupied brick must lie in front of it.
    f.rayBounds = f.orthographic
                      ? detail::nearestBrickDepth(
                            *mGpu->bricks, eye, makeRayFrame(scene.camera, scene.width, scene.height).forward) > margin
                      : detail::distanceToBricks(*mGpu->bricks, eye) > margin;
  }
  return f;
}

namespace {

// Scissors every pass to a band of rows while it lives (GL rows count from the bottom).
class BandScissor {
 public:
  BandScissor(const std::optional<RowBand>& band, int width, int height) : mOn(band.has_value()) {
    if (!mOn) return;
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, height - band->top - band->rows, width, band->rows);
  }
  ~BandScissor() {
    if (mOn) glDisable(GL_SCISSOR_TEST);
  }
  BandScissor(const BandScissor&) = delete;
  BandScissor& operator=(const BandScissor&) = delete;

 private:
  bool mOn;
};

}  // namespace

Result<Frame> VolumeRenderer::render(const Scene& sceneIn, const SceneLimits& limits, std::optional<RowBand> band) {
  if (!mZone && !mMulti) return makeError(ErrorCode::InvalidArgument, "render before setVolume");
  if (sceneIn.mode == RenderMode::Reference) {
    return makeError(ErrorCode::InvalidArgument, "mode 'reference' is the CPU reference renderer, not the GPU's");
  }
  const grid::Aabb& box = mMulti ? mMulti->box : mWarp->box;
  // One zone: scene.zone names the dataset's zone this volume is; several: scene.zones picks.
  const std::size_t zones = mMulti ? mMulti->zones.size() : std::max(sceneIn.zone + 1, sceneIn.zones.size());
  if (!mMulti && !sceneIn.zones.empty() && sceneIn.zones != std::vector<std::size_t>{sceneIn.zone}) {
    return makeError(ErrorCode::InvalidArgument,
                     "scene.zones: this volume holds one zone (" + std::to_string(sceneIn.zone) + ")");
  }
  Scene checked = sceneIn;
  if (mMulti) checked.zone = 0;
  if (auto ok = validateScene(checked, limits, box, zones, sceneIn.step + 1); !ok) return ok.error();
  if (band && (band->top < 0 || band->rows < 1 || band->top + band->rows > sceneIn.height)) {
    return makeError(ErrorCode::InvalidArgument, "render band: rows " + std::to_string(band->top) + " + " +
                                                     std::to_string(band->rows) + " are outside the frame's " +
                                                     std::to_string(sceneIn.height));
  }
  const Scene scene = resolveScene(sceneIn, box);
  Gpu& g = *mGpu;
  g.uploadSeconds = 0.0;
  if (scene.shading && scene.mode == RenderMode::Resampled) {
    return makeError(
        ErrorCode::InvalidArgument,
        "scene.shading: resampled mode is not shaded; ray casting and slicing are (mode raycast or slice)");
  }
  if (mMulti) {
    if (scene.mode == RenderMode::Resampled) {
      return makeError(ErrorCode::InvalidArgument, "mode 'resampled' renders one zone; a volume of " +
                                                       std::to_string(mMulti->zones.size()) +
                                                       " zones renders by raycast or slice");
    }
    if (auto ok = prepareZones(scene); !ok) return ok.error();
  }

  const ShaderFeatures features = featuresFor(scene);
  const int compilesBefore = mPrograms->compiles();
  auto program = mPrograms->get(features);
  if (!program) return program.error();

  const bool resampled = features.pass == Pass::Resampled;
  const bool slice = features.pass == Pass::Slice;
  if (mMulti) {
    if (auto ok = ensureZoneTextures(scene, features); !ok) return ok.error();
  } else if (resampled) {
    if (auto ok = ensureResampled(scene.resampledResolution); !ok) return ok.error();
    // Surfaces coloured by the scalar read the node values from the scalar texture.
    const bool nodeValues =
        std::any_of(scene.surfaces.begin(), scene.surfaces.end(), [](const Surface& s) { return s.byScalar; });
    if (nodeValues) {
      if (auto ok = ensureScalars(scene.scalarPrecision); !ok) return ok.error();
    }
  } else {
    if (auto ok = ensureWarp(scene.warpPrecision); !ok) return ok.error();
    if (auto ok = ensureScalars(scene.scalarPrecision); !ok) return ok.error();
  }
  if (auto ok = ensureTable(scene, !slice); !ok) return ok.error();
  if (auto ok = ensureTargets(scene.width, scene.height, slice); !ok) return ok.error();

  // Uniforms. Positions are relative to the box's lo corner, computed in double here, so fp32
  // in the shader keeps its precision for grids far from the origin.
  const RayFrame frame = makeRayFrame(scene.camera, scene.width, scene.height);
  const glm::dvec3 eye = frame.origin - box.lo;
  const Uniforms u{(*program)->id()};
  const glm::dvec3 size = box.size();
  u.set("uBoxSize", toVec3(size));
  u.set("uOrigin", toVec3(eye));
  u.set("uForward", toVec3(frame.forward));
  u.set("uStepRight", toVec3(frame.stepRight));
  u.set("uStepUp", toVec3(frame.stepUp));
  u.set("uViewport", glm::vec2(float(scene.width), float(scene.height)));
  u.set("uStep", static_cast<float>(scene.sampleDistance));
  u.setBackground(scene);
  if (!mMulti) {
    // The warp's decode str = bias + scale · w folded into the range test and the scalar texture
    // coordinate (str + 0.5) / dims (sample.glsl); double here, one rounding to float.
    const grid::Dims& dims = mZone->dims();
    const glm::dvec3 gridMax(double(dims.ni - 1), double(dims.nj - 1), double(dims.nk - 1));
    const glm::dvec3 warpScale(g.warpScale), warpBias(g.warpBias);
    const glm::dvec3 gridDims = gridMax + 1.0;
    u.set("uWarpLo", toVec3((0.0 - warpBias) / warpScale));
    u.set("uWarpHi", toVec3((gridMax - warpBias) / warpScale));
    u.set("uScalarScale", toVec3(warpScale / gridDims));
    u.set("uScalarBias", toVec3((warpBias + 0.5) / gridDims));
    u.set("uScalarTexels", glm::ivec3(int(dims.ni), int(dims.nj), int(dims.nk)));
    const warp::Resolution lattice = resampled ? mLattice->resolution() : mWarp->res;
    const glm::dvec3 n(lattice.nx, lattice.ny, lattice.nz);
    u.set("uLatticeScale", toVec3((n - 1.0) / size));
    u.set("uTexelSize", toVec3(1.0 / n));
    u.set("uWarpTexels", glm::ivec3(lattice.nx, lattice.ny, lattice.nz));
    u.set("uWarpScale", g.warpScale);
    u.set("uWarpBias", g.warpBias);
  }
  u.set("uScalarDecode", glm::vec2(g.scalarDecode));
  u.set("uStencilCut", 0.0f);
  TableMapping tm = tableMapping(scene.transfer);
  if (!resampled && features.scalarFormat != ScalarFormat::Float32 && !tm.log) {
    // value = a · texel + b folded into u = (value - offset) · scale.
    const double a = g.scalarDecode.x, b = g.scalarDecode.y;
    tm = {(tm.offset - b) / a, tm.scale * a, false};
  }
  u.set("uTableMapping", glm::vec2(float(tm.offset), float(tm.scale)));
  const double entries = mOptions.tableEntries;
  u.set("uTableTexture", glm::vec2(float((entries - 1.0) / entries), float(0.5 / entries)));
  u.set("uUnitDistance", static_cast<float>(scene.opacityUnitDistance));
  // Shading: central differences over one sample distance, under a cell of any usable grid.
  u.set("uGradientStep", static_cast<float>(scene.sampleDistance));
  u.set("uLight", glm::vec4(float(kHeadlight.ambient), float(kHeadlight.diffuse), float(kHeadlight.specular),
                            float(kHeadlight.shininess)));

  // The proxy's projection: the camera's own, with near and far planes around the box.
  double dmin = 0.0, dmax = 0.0;
  depthRange(box, frame.origin, frame.forward, dmin, dmax);
  const double aspect = double(scene.width) / double(scene.height);
  const double farPlane = std::max(dmax * 1.01, 1e-30);
  glm::dmat4 projection;
  if (frame.orthographic) {
    const double s = scene.camera.parallelScale;
    projection = glm::ortho(-s * aspect, s * aspect, -s, s, 0.0, farPlane);
  } else {
    const double nearPlane = std::max(dmin * 0.5, farPlane * 1e-6);
    projection = glm::perspective(glm::radians(scene.camera.viewAngle), aspect, nearPlane, farPlane);
  }
  const glm::dmat4 view = glm::lookAt(eye, eye + frame.forward, frame.up);
  u.set("uViewProjection", glm::mat4(projection * view));

  // Slices: `slices` planes over the box's depth in front of the camera, nearest first.
  int instances = 1;
  if (slice) {
    const double nearest = frame.orthographic ? std::max(dmin, 0.0) : std::max(dmin, farPlane * 1e-6);
    const double spacing = (dmax - nearest) / scene.slices;
    u.set("uSliceFirst", static_cast<float>(nearest + 0.5 * spacing));
    u.set("uSliceSpacing", static_cast<float>(spacing));
    instances = scene.slices;
  }

  const auto t0 = Clock::now();
  const bool visible = dmax > 0.0;
  bool surfaces = false;
  const BandScissor scissor(band, scene.width, scene.height);
  if (features.surfaces && visible) {
    auto drawn = drawSurfaces(scene, glm::mat4(projection * view), toVec3(eye), toVec3(frame.forward));
    if (!drawn) return drawn.error();
    surfaces = *drawn;
  }
  if (features.rayBounds && visible) {
    if (auto ok = drawRayBounds(scene, glm::mat4(projection * view), toVec3(eye), toVec3(frame.forward)); !ok) {
      return ok.error();
    }
  }
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, slice ? g.accumulationFbo.id() : g.fbo.id());
  glViewport(0, 0, scene.width, scene.height);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_FRONT);
  glFrontFace(GL_CCW);
  if (slice) {
    const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    glClearNamedFramebufferfv(g.accumulationFbo.id(), GL_COLOR, 0, zero);
    // Front to back "under": dst += (1 - dst.a) · src, src premultiplied.
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_ONE_MINUS_DST_ALPHA, GL_ONE, GL_ONE_MINUS_DST_ALPHA, GL_ONE);
  } else {
    // Every pixel is written (the proxy covers the box; outside it what lies under the volume
    // shows): one colour is a clear; a gradient or surfaces are drawn.
    glDisable(GL_BLEND);
    if (surfaces || features.backgroundGradient) {
      auto under = underProgram(Pass::Background, scene, surfaces);
      if (!under) return under.error();
      glDisable(GL_CULL_FACE);
      glBindTextureUnit(6, surfaces ? g.surfaceColor.id() : 0);
      glUseProgram(*under);
      glBindVertexArray(g.vao.id());
      glDrawArrays(GL_TRIANGLES, 0, 3);
      glEnable(GL_CULL_FACE);
    } else {
      const glm::vec4 bg(scene.background);
      glClearNamedFramebufferfv(g.fbo.id(), GL_COLOR, 0, &bg.x);
    }
  }
  if (features.countSamples && !slice) {
    const GLuint zero = 0;
    g.counter.subData(0, sizeof zero, &zero);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, g.counter.id());
  }
  glBindTextureUnit(0, resampled ? g.resampled.id() : g.warp.id());
  glBindTextureUnit(1, resampled ? 0 : g.scalar.id());
  glBindTextureUnit(2, g.table.id());
  glBindTextureUnit(3, features.rayBounds ? g.bounds.id() : 0);
  glBindTextureUnit(6, surfaces ? g.surfaceColor.id() : 0);
  glBindTextureUnit(7, surfaces ? g.surfaceT.id() : 0);
  if (mMulti) setZoneUniforms((*program)->id());
  glUseProgram((*program)->id());
  glBindVertexArray(g.vao.id());
  if (visible) glDrawArraysInstanced(GL_TRIANGLES, 0, 36, instances);
  glDisable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glDisable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ZERO);
  if (slice) {
    // The background under the accumulated slices, into the RGBA8 target.
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.fbo.id());
    auto resolve = underProgram(Pass::Resolve, scene, surfaces);
    if (!resolve) return resolve.error();
    glUseProgram(*resolve);
    glBindTextureUnit(0, g.accumulation.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  glFinish();
  Frame out;
  out.stats.drawSeconds = secondsSince(t0);
  if (auto ok = gl::checkError("drawing the volume"); !ok) return ok.error();

  // Readback through the PBO (the band's rows only), flipped to row 0 at the top.
  const auto t1 = Clock::now();
  const int rows = band ? band->rows : scene.height;
  const int bottom = band ? scene.height - band->top - band->rows : 0;
  const std::size_t rowBytes = static_cast<std::size_t>(scene.width) * 4;
  const std::size_t bytes = rowBytes * static_cast<std::size_t>(rows);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.fbo.id());
  glNamedFramebufferReadBuffer(g.fbo.id(), GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, g.pbo.id());
  glReadPixels(0, bottom, scene.width, rows, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  const auto* mapped = static_cast<const std::uint8_t*>(
      glMapNamedBufferRange(g.pbo.id(), 0, static_cast<GLsizeiptr>(bytes), GL_MAP_READ_BIT));
  if (mapped == nullptr) {
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    return makeError(ErrorCode::Internal, "mapping the pixel-buffer object for readback failed");
  }
  out.image = image::Image::blank(scene.width, rows);
  for (int y = 0; y < rows; ++y) {
    std::memcpy(out.image.pixel(0, y), mapped + rowBytes * static_cast<std::size_t>(rows - 1 - y), rowBytes);
  }
  glUnmapNamedBuffer(g.pbo.id());
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBindVertexArray(0);
  glUseProgram(0);
  if (features.countSamples && !slice) {
    GLuint count = 0;
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);  // shader atomics before the buffer read
    glGetNamedBufferSubData(g.counter.id(), 0, sizeof count, &count);
    out.stats.samples = count;
  }
  out.stats.readbackSeconds = secondsSince(t1);
  if (auto ok = gl::checkError("reading the frame back"); !ok) return ok.error();
  out.stats.variant = features.key();
  out.stats.uploadSeconds = g.uploadSeconds;
  out.stats.compiled = mPrograms->compiles() != compilesBefore;
  return out;
}

}  // namespace warpvis::render
