// The multi-zone half of VolumeRenderer: every zone's warp and scalars in texture atlases, the
// per-zone constants and the lookup grid the MULTI_ZONE shaders read (sample.glsl sampleZones).
// What depends on the visible zones (lookup grid, bricks, overlap, stencil) is rebuilt when the
// scene's zone list changes; the atlases hold every zone, so toggling a zone uploads no warp.

#include <warpvis/render/ZoneLayout.h>
#include <warpvis/stream/Quantize.h>
#include <warpvis/warp/WarpTexture.h>
#include <warpvis/warp/ZoneRule.h>

#include "RendererGpu.h"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace warpvis::render {

using namespace detail;

namespace {

// sample.glsl's ZoneParams, std430: vec4/ivec4 members only, so no padding rules apply.
struct ZoneParamsGpu {
  glm::vec4 lo, hi;
  glm::vec4 tcScale, tcBias;
  glm::vec4 tcMin, tcMax;
  glm::vec4 warpLo, warpHi;
  glm::vec4 scalarScale, scalarBias;
  glm::vec4 strScale, strBias;
  glm::ivec4 cellOffset, cellMax;
};
static_assert(sizeof(ZoneParamsGpu) == 14 * 16, "ZoneParamsGpu must match sample.glsl's ZoneParams");

// Lookup cells per zone: enough that a cell lists few zones, bounded for memory.
constexpr std::int64_t kLookupCellsPerZone = 256;
constexpr std::int64_t kMaxLookupCells = std::int64_t{1} << 18;

glm::ivec3 dimsOf(const grid::Dims& d) {
  return {int(d.ni), int(d.nj), int(d.nk)};
}

glm::ivec3 resOf(const warp::Resolution& r) {
  return {r.nx, r.ny, r.nz};
}

}  // namespace

Result<void> VolumeRenderer::setVolumes(std::vector<ZoneVolume> zones) {
  if (zones.empty()) return makeError(ErrorCode::InvalidArgument, "setVolumes: no zones");
  if (zones.size() == 1) {
    mMulti.reset();
    std::optional<ZoneOrigin> origin = zones[0].origin;
    if (auto ok = setVolume(std::move(zones[0].zone), std::move(zones[0].warp)); !ok) return ok;
    mOrigin = std::move(origin);
    return {};
  }
  auto m = std::make_unique<MultiZone>();
  m->box = grid::Aabb::none();
  std::vector<glm::ivec3> warpBoxes, scalarBoxes;
  for (std::size_t z = 0; z < zones.size(); ++z) {
    const ZoneVolume& v = zones[z];
    if (!v.zone || !v.warp) {
      return makeError(ErrorCode::InvalidArgument, "setVolumes: zone " + std::to_string(z) + " has no grid or warp");
    }
    const std::string name = "zone " + std::to_string(z) + " '" + v.zone->name() + "'";
    if (auto ok = checkZoneVolume(*v.zone, *v.warp, name); !ok) return ok;
    if (!v.origin) zones[z].origin = ZoneOrigin{z, grid::NodeRange::whole(v.zone->dims())};
    if (zones[z].origin->range.dims() != v.zone->dims()) {
      return makeError(ErrorCode::InvalidArgument, name + ": its origin's node range " +
                                                       zones[z].origin->range.dims().toString() +
                                                       " does not match its dims " + v.zone->dims().toString());
    }
    m->box.extend(v.zone->bounds());
    m->bricks.push_back(occupiedBricks(*v.warp));
    warpBoxes.push_back(resOf(v.warp->res));
    scalarBoxes.push_back(dimsOf(v.zone->dims()));
  }
  GLint maxSide = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSide);
  auto warpPlan = packAtlas(warpBoxes, maxSide);
  if (!warpPlan) return makeError(warpPlan.error().code, "the zones' warps: " + warpPlan.error().message);
  auto scalarPlan = packAtlas(scalarBoxes, maxSide);
  if (!scalarPlan) return makeError(scalarPlan.error().code, "the zones' scalars: " + scalarPlan.error().message);
  m->warpPlan = std::move(*warpPlan);
  m->scalarPlan = std::move(*scalarPlan);
  m->values.resize(zones.size());
  m->steps.resize(zones.size());
  m->gpuSteps.resize(zones.size());
  m->prepared.resize(zones.size());
  m->valuesHaveNaN.resize(zones.size());
  m->zones = std::move(zones);
  // The one-zone state goes: one renderer shows one volume at a time.
  mZone.reset();
  mWarp.reset();
  clearVolumeState(false);
  mMulti = std::move(m);
  Scene all;
  return prepareZones(all);
}

std::size_t VolumeRenderer::zoneCount() const {
  return mMulti ? mMulti->zones.size() : (mZone ? 1 : 0);
}

Result<void> VolumeRenderer::setScalars(std::size_t zone, std::span<const float> values, std::uint64_t step) {
  if (!mMulti) {
    if (zone != 0) {
      return makeError(ErrorCode::InvalidArgument, "setScalars: zone " + std::to_string(zone) + " of a volume of " +
                                                       std::to_string(zoneCount()) + " zone" +
                                                       (zoneCount() == 1 ? "" : "s"));
    }
    return setScalars(values, step);
  }
  MultiZone& m = *mMulti;
  if (zone >= m.zones.size()) {
    return makeError(ErrorCode::InvalidArgument, "setScalars: zone " + std::to_string(zone) + " is outside 0.." +
                                                     std::to_string(m.zones.size() - 1));
  }
  const grid::Zone& g = *m.zones[zone].zone;
  if (static_cast<std::int64_t>(values.size()) != g.dims().nodes()) {
    return makeError(ErrorCode::InvalidArgument, "setScalars: " + std::to_string(values.size()) + " values for zone " +
                                                     std::to_string(zone) + " '" + g.name() + "' of " +
                                                     std::to_string(g.dims().nodes()) + " nodes");
  }
  if (m.steps[zone] == step && !m.prepared[zone]) return {};
  m.values[zone].assign(values.begin(), values.end());
  m.valuesHaveNaN[zone] = std::any_of(values.begin(), values.end(), [](float v) { return std::isnan(v); });
  m.steps[zone] = step;
  m.gpuSteps[zone].reset();
  m.prepared[zone].reset();
  return {};
}

Result<void> VolumeRenderer::setScalars(std::size_t zone, const ScalarUpload& upload) {
  if (!mMulti) {
    if (zone != 0) {
      return makeError(ErrorCode::InvalidArgument, "setScalars: zone " + std::to_string(zone) + " of a volume of " +
                                                       std::to_string(zoneCount()) + " zone" +
                                                       (zoneCount() == 1 ? "" : "s"));
    }
    return setScalars(upload);
  }
  MultiZone& m = *mMulti;
  if (zone >= m.zones.size()) {
    return makeError(ErrorCode::InvalidArgument, "setScalars: zone " + std::to_string(zone) + " is outside 0.." +
                                                     std::to_string(m.zones.size() - 1));
  }
  const grid::Zone& g = *m.zones[zone].zone;
  const auto nodes = static_cast<std::size_t>(g.dims().nodes());
  if (upload.texels.size() != nodes * bytesPerValue(upload.format)) {
    return makeError(ErrorCode::InvalidArgument,
                     std::string("setScalars: ") + std::to_string(upload.texels.size()) + " bytes of " +
                         toString(upload.format) + " for zone " + std::to_string(zone) + " '" + g.name() + "' of " +
                         std::to_string(nodes) + " nodes (" + std::to_string(nodes * bytesPerValue(upload.format)) +
                         " bytes expected)");
  }
  if (!std::isfinite(upload.decodeScale) || !std::isfinite(upload.decodeBias)) {
    return makeError(ErrorCode::InvalidArgument, "setScalars: the decode is not finite");
  }
  const MultiZone::PreparedZone p{
      upload.format,
      upload.format == ScalarFormat::Float32 ? glm::dvec2(1.0, 0.0) : glm::dvec2(upload.decodeScale, upload.decodeBias),
      upload.missingCode && upload.format != ScalarFormat::Float32};
  if (m.prepared[zone] == p && m.steps[zone] == upload.step && m.gpuSteps[zone] == upload.step) return {};
  ensureScalarAtlas(upload.format);
  if (auto ok = uploadZoneTexels(zone, upload.format, upload.texels.data(), upload.texels.size()); !ok) return ok;
  m.values[zone].clear();  // the texels are on the GPU: no copy kept
  m.values[zone].shrink_to_fit();
  m.steps[zone] = m.gpuSteps[zone] = upload.step;
  m.prepared[zone] = p;
  m.decodeZones.clear();
  return {};
}

void VolumeRenderer::ensureScalarAtlas(ScalarFormat format) {
  MultiZone& m = *mMulti;
  if (m.scalarFormat == format) return;
  gl::Texture atlas(GL_TEXTURE_3D);
  const GLenum internal = format == ScalarFormat::Unorm8 ? GL_R8 : (format == ScalarFormat::Unorm16 ? GL_R16 : GL_R32F);
  glTextureStorage3D(atlas.id(), 1, internal, m.scalarPlan.size.x, m.scalarPlan.size.y, m.scalarPlan.size.z);
  setLinearClamp(atlas.id());
  m.scalarAtlas = std::move(atlas);
  m.scalarFormat = format;
  std::fill(m.gpuSteps.begin(), m.gpuSteps.end(), std::nullopt);
}

Result<void> VolumeRenderer::uploadZoneTexels(std::size_t zone, ScalarFormat format, const void* texels,
                                              std::size_t bytes) {
  MultiZone& m = *mMulti;
  const auto t0 = Clock::now();
  const grid::Dims& d = m.zones[zone].zone->dims();
  const glm::ivec3 o = m.scalarPlan.offsets[zone];
  const GLenum type = format == ScalarFormat::Unorm8 ? GL_UNSIGNED_BYTE
                                                     : (format == ScalarFormat::Unorm16 ? GL_UNSIGNED_SHORT : GL_FLOAT);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage3D(m.scalarAtlas.id(), 0, o.x, o.y, o.z, GLsizei(d.ni), GLsizei(d.nj), GLsizei(d.nk), GL_RED, type,
                      texels);
  if (auto ok = gl::checkError("uploading the scalars of zone " + std::to_string(zone)); !ok) return ok.error();
  const double seconds = secondsSince(t0);
  ++mCounters.scalarUploads;
  mCounters.scalarBytes += bytes;
  mCounters.scalarSeconds += seconds;
  mGpu->uploadSeconds += seconds;
  return {};
}

Result<void> VolumeRenderer::prepareZones(const Scene& scene) {
  MultiZone& m = *mMulti;
  std::vector<std::size_t> visible = scene.zones;
  if (visible.empty()) {
    visible.resize(m.zones.size());
    std::iota(visible.begin(), visible.end(), std::size_t{0});
  }
  if (m.visible == visible) return {};
  std::vector<const warp::Warp*> warps;
  std::vector<ZoneRegion> regions;
  Bricks merged;
  bool fringe = false, exterior = false;
  for (std::size_t z : visible) {
    if (z >= m.zones.size()) {
      return makeError(ErrorCode::NotFound,
                       "scene.zones: " + std::to_string(z) + " is outside 0.." + std::to_string(m.zones.size() - 1));
    }
    const ZoneVolume& v = m.zones[z];
    warps.push_back(v.warp.get());
    fringe = fringe || warp::hasFringe(*v.zone);
    exterior = exterior || v.warp->stats.exterior > 0;
    // The zone's bricks relative to the dataset box: its occupied region for the lookup grid
    // and for empty-space skipping.
    const glm::vec3 offset(v.zone->bounds().lo - m.box.lo);
    ZoneRegion region{static_cast<std::uint32_t>(z), {}};
    for (const glm::vec3& corner : m.bricks[z].loHi) region.loHi.push_back(corner + offset);
    merged.loHi.insert(merged.loHi.end(), region.loHi.begin(), region.loHi.end());
    merged.total += m.bricks[z].total;
    regions.push_back(std::move(region));
  }
  m.overlap = fringe || zonesOverlap(warps);
  m.exterior = exterior;
  const auto cells =
      std::clamp<std::int64_t>(kLookupCellsPerZone * static_cast<std::int64_t>(m.zones.size()), 512, kMaxLookupCells);
  m.lookup = buildZoneLookup(m.box.size(), regions, cells);
  m.lookupTexture = gl::Texture(gl::NoCreate);
  m.lookupList = gl::Buffer(gl::NoCreate);
  mGpu->bricks = std::move(merged);
  mGpu->brickBuffer = gl::Buffer(gl::NoCreate);
  m.visible = std::move(visible);
  return {};
}

Result<void> VolumeRenderer::ensureZoneTextures(const Scene& scene, const ShaderFeatures& features) {
  MultiZone& m = *mMulti;
  Gpu& g = *mGpu;
  const std::vector<std::size_t>& visible = *m.visible;

  // Warps: every zone's, packed at its offset, once per precision.
  if (m.warpPrecision != scene.warpPrecision) {
    const auto t0 = Clock::now();
    const bool unorm = scene.warpPrecision == warp::Storage::Unorm16;
    gl::Texture atlas(GL_TEXTURE_3D);
    glTextureStorage3D(atlas.id(), 1, unorm ? GL_RGBA16 : GL_RGBA32F, m.warpPlan.size.x, m.warpPlan.size.y,
                       m.warpPlan.size.z);
    setLinearClamp(atlas.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    m.warpScale.assign(m.zones.size(), glm::vec3(1.0f));
    m.warpBias.assign(m.zones.size(), glm::vec3(0.0f));
    for (std::size_t z = 0; z < m.zones.size(); ++z) {
      const warp::Warp& w = *m.zones[z].warp;
      const warp::WarpTexture packed = warp::pack(w, unorm ? warp::Storage::Unorm16 : warp::Storage::Float32);
      const glm::ivec3 o = m.warpPlan.offsets[z];
      if (unorm) {
        glTextureSubImage3D(atlas.id(), 0, o.x, o.y, o.z, w.res.nx, w.res.ny, w.res.nz, GL_RGBA, GL_UNSIGNED_SHORT,
                            packed.rgba16.data());
      } else {
        glTextureSubImage3D(atlas.id(), 0, o.x, o.y, o.z, w.res.nx, w.res.ny, w.res.nz, GL_RGBA, GL_FLOAT,
                            packed.rgba32f.data());
      }
      m.warpScale[z] = packed.scale;
      m.warpBias[z] = packed.bias;
      ++mCounters.warpUploads;
      mCounters.warpBytes += static_cast<std::uint64_t>(w.res.voxels()) * (unorm ? 8u : 16u);
    }
    if (auto ok = gl::checkError("uploading the warp atlas"); !ok) return ok.error();
    m.warpAtlas = std::move(atlas);
    m.warpPrecision = scene.warpPrecision;
    m.params = gl::Buffer(gl::NoCreate);
    const double seconds = secondsSince(t0);
    mCounters.warpSeconds += seconds;
    g.uploadSeconds += seconds;
  }

  // Per-zone constants (sample.glsl ZoneParams), relative to the dataset box's lo corner and
  // computed in double, one rounding to float.
  if (!m.params) {
    std::vector<ZoneParamsGpu> params(m.zones.size());
    const glm::dvec3 warpAtlas(m.warpPlan.size), scalarAtlas(m.scalarPlan.size);
    for (std::size_t z = 0; z < m.zones.size(); ++z) {
      const grid::Zone& zone = *m.zones[z].zone;
      const warp::Warp& w = *m.zones[z].warp;
      const glm::dvec3 lo = zone.bounds().lo - m.box.lo, hi = zone.bounds().hi - m.box.lo;
      const glm::dvec3 n(resOf(w.res));
      const glm::dvec3 lattice = (n - 1.0) / w.box.size();
      const glm::dvec3 wo(m.warpPlan.offsets[z]), so(m.scalarPlan.offsets[z]);
      const glm::dvec3 scale(m.warpScale[z]), bias(m.warpBias[z]);
      const glm::dvec3 gridMax = glm::dvec3(dimsOf(zone.dims())) - 1.0;
      ZoneParamsGpu& p = params[z];
      p.lo = glm::vec4(glm::vec3(lo), 0.0f);
      p.hi = glm::vec4(glm::vec3(hi), 0.0f);
      p.tcScale = glm::vec4(glm::vec3(lattice / warpAtlas), 0.0f);
      p.tcBias = glm::vec4(glm::vec3((0.5 + wo - lo * lattice) / warpAtlas), 0.0f);
      p.tcMin = glm::vec4(glm::vec3((wo + 0.5) / warpAtlas), 0.0f);
      p.tcMax = glm::vec4(glm::vec3((wo + n - 0.5) / warpAtlas), 0.0f);
      p.warpLo = glm::vec4(glm::vec3((0.0 - bias) / scale), 0.0f);
      p.warpHi = glm::vec4(glm::vec3((gridMax - bias) / scale), 0.0f);
      p.scalarScale = glm::vec4(glm::vec3(scale / scalarAtlas), 0.0f);
      p.scalarBias = glm::vec4(glm::vec3((bias + 0.5 + so) / scalarAtlas), 0.0f);
      p.strScale = glm::vec4(glm::vec3(scale), 0.0f);
      p.strBias = glm::vec4(glm::vec3(bias), 0.0f);
      p.cellOffset = glm::ivec4(m.scalarPlan.offsets[z], 0);
      p.cellMax = glm::ivec4(dimsOf(zone.dims()) - 2, 0);
    }
    m.params = gl::Buffer();
    m.params.storage(params.size() * sizeof(ZoneParamsGpu), params.data(), 0);
  }

  // Scalars of the visible zones, into their atlas regions: prepared uploads as they came
  // (setScalars(zone, ScalarUpload)), float values in the scene's precision.
  for (std::size_t z : visible) {
    if (!m.steps[z]) {
      return makeError(ErrorCode::InvalidArgument, "render: no scalar values set for zone " + std::to_string(z) + " '" +
                                                       m.zones[z].zone->name() + "' (setScalars)");
    }
  }
  const auto prepared = [&](std::size_t z) { return m.prepared[z].has_value(); };
  if (std::any_of(visible.begin(), visible.end(), prepared)) {
    const std::size_t first = visible.front();
    for (std::size_t z : visible) {
      if (!prepared(z)) {
        return makeError(ErrorCode::InvalidArgument,
                         "render: zone " + std::to_string(z) + " has float values and zone " + std::to_string(first) +
                             " a prepared upload: set the visible zones' scalars the same way");
      }
      if (m.gpuSteps[z] != m.steps[z]) {
        return makeError(ErrorCode::InvalidArgument, "render: zone " + std::to_string(z) +
                                                         "'s prepared scalars were dropped when the scalar atlas "
                                                         "changed format; set them again");
      }
      const MultiZone::PreparedZone& a = *m.prepared[first];
      const MultiZone::PreparedZone& b = *m.prepared[z];
      if (a.format != b.format || a.decode != b.decode) {
        return makeError(ErrorCode::InvalidArgument,
                         "render: zones " + std::to_string(first) + " and " + std::to_string(z) +
                             " were prepared with different formats or ranges; prepare the visible zones' step "
                             "together (one range over all of them)");
      }
    }
    g.scalarDecode = m.prepared[first]->decode;
    g.scalarMissing =
        std::any_of(visible.begin(), visible.end(), [&](std::size_t z) { return m.prepared[z]->missing; });
  } else {
    const ScalarFormat format = scene.scalarPrecision;
    ensureScalarAtlas(format);
    const bool current = m.decodeZones == visible && std::all_of(visible.begin(), visible.end(), [&](std::size_t z) {
                           return m.gpuSteps[z] == m.steps[z];
                         });
    if (!current && format == ScalarFormat::Float32) {
      for (std::size_t z : visible) {
        if (m.gpuSteps[z] == m.steps[z]) continue;
        const std::vector<float>& values = m.values[z];
        if (auto ok = uploadZoneTexels(z, format, values.data(), values.size() * sizeof(float)); !ok) return ok;
        m.gpuSteps[z] = m.steps[z];
      }
      m.decode = {1.0, 0.0};
      m.missing = false;
    } else if (!current) {
      // One range over the visible zones, so one decode folds into the table mapping: the one
      // quantiser (stream/Quantize.h) over their values one after another.
      std::vector<float> all;
      for (std::size_t z : visible) all.insert(all.end(), m.values[z].begin(), m.values[z].end());
      auto q = stream::prepareStep(all, format, stream::finiteRange(all));
      if (!q) return q.error();
      const std::size_t per = bytesPerValue(format);
      std::size_t offset = 0;
      for (std::size_t z : visible) {
        const std::size_t bytes = m.values[z].size() * per;
        if (auto ok = uploadZoneTexels(z, format, q->bytes.data() + offset, bytes); !ok) return ok;
        offset += bytes;
        m.gpuSteps[z] = m.steps[z];
      }
      m.decode = {q->decodeScale(), q->decodeBias()};
      m.missing = q->nanCode;  // code 0 marks NaN (SCALAR_MISSING: featuresFor saw the zones' NaN)
    }
    m.decodeZones = visible;
    g.scalarDecode = m.decode;
    g.scalarMissing = m.missing;
  }

  // Cell ranks for the overlap rule, once, in the scalar atlas's layout (cells fit in nodes).
  if (features.overlap && !m.rankAtlas) {
    gl::Texture atlas(GL_TEXTURE_3D);
    glTextureStorage3D(atlas.id(), 1, GL_R32F, m.scalarPlan.size.x, m.scalarPlan.size.y, m.scalarPlan.size.z);
    const double scale = m.box.diagonal();
    for (std::size_t z = 0; z < m.zones.size(); ++z) {
      const grid::Dims& d = m.zones[z].zone->dims();
      const std::vector<float> ranks = warp::cellRanks(*m.zones[z].zone, scale);
      const glm::ivec3 o = m.scalarPlan.offsets[z];
      glTextureSubImage3D(atlas.id(), 0, o.x, o.y, o.z, GLsizei(d.ni - 1), GLsizei(d.nj - 1), GLsizei(d.nk - 1), GL_RED,
                          GL_FLOAT, ranks.data());
    }
    if (auto ok = gl::checkError("uploading the cell ranks"); !ok) return ok.error();
    m.rankAtlas = std::move(atlas);
  }

  // The visible zones' lookup grid.
  if (!m.lookupTexture) {
    gl::Texture lookup(GL_TEXTURE_3D);
    const glm::ivec3 c = m.lookup.cells;
    glTextureStorage3D(lookup.id(), 1, GL_RG32UI, c.x, c.y, c.z);
    glTextureParameteri(lookup.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(lookup.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTextureSubImage3D(lookup.id(), 0, 0, 0, 0, c.x, c.y, c.z, GL_RG_INTEGER, GL_UNSIGNED_INT, m.lookup.ranges.data());
    std::vector<std::uint32_t> list = m.lookup.zones;
    if (list.empty()) list.push_back(0);  // a buffer cannot be empty; no cell reads it
    m.lookupList = gl::Buffer();
    m.lookupList.storage(list.size() * sizeof(std::uint32_t), list.data(), 0);
    if (auto ok = gl::checkError("uploading the zone lookup grid"); !ok) return ok.error();
    m.lookupTexture = std::move(lookup);
  }
  return {};
}

void VolumeRenderer::setZoneUniforms(GLuint program) const {
  const MultiZone& m = *mMulti;
  const Uniforms u{program};
  u.set("uLookupScale", toVec3(m.lookup.cellsPerUnit));
  u.set("uLookupMax", m.lookup.cells - 1);
  u.set("uWarpTexels", m.warpPlan.size);
  u.set("uScalarTexels", m.scalarPlan.size);
  glBindTextureUnit(0, m.warpAtlas.id());
  glBindTextureUnit(1, m.scalarAtlas.id());
  glBindTextureUnit(4, m.lookupTexture.id());
  glBindTextureUnit(5, m.rankAtlas ? m.rankAtlas.id() : 0);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, m.params.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, m.lookupList.id());
}

GpuMemory VolumeRenderer::gpuMemory() const {
  GpuMemory out;
  if (!mMulti) {
    if (!mZone || !mWarp) return out;
    ZoneGpuBytes b;
    if (mGpu->warpPrecision) {
      b.warp = std::size_t(mWarp->res.voxels()) * (*mGpu->warpPrecision == warp::Storage::Unorm16 ? 8 : 16);
    }
    if (mGpu->scalarFormat) {
      b.scalar = std::size_t(mZone->dims().nodes()) * bytesPerValue(*mGpu->scalarFormat);
    }
    out.zones.push_back(b);
    out.warpAtlas = b.warp;
    out.scalarAtlas = b.scalar;
    return out;
  }
  const MultiZone& m = *mMulti;
  const std::size_t warpTexel = !m.warpPrecision ? 0 : (*m.warpPrecision == warp::Storage::Unorm16 ? 8 : 16);
  const std::size_t scalarTexel = !m.scalarFormat ? 0 : bytesPerValue(*m.scalarFormat);
  for (const ZoneVolume& v : m.zones) {
    ZoneGpuBytes b;
    b.warp = std::size_t(v.warp->res.voxels()) * warpTexel;
    b.scalar = std::size_t(v.zone->dims().nodes()) * scalarTexel;
    b.rank = m.rankAtlas ? std::size_t(v.zone->dims().cells()) * 4 : 0;
    out.zones.push_back(b);
  }
  out.warpAtlas = std::size_t(m.warpPlan.texels()) * warpTexel;
  out.scalarAtlas = std::size_t(m.scalarPlan.texels()) * scalarTexel;
  out.rankAtlas = m.rankAtlas ? std::size_t(m.scalarPlan.texels()) * 4 : 0;
  out.lookup = m.lookup.ranges.size() * 8 + m.lookup.zones.size() * 4 + m.zones.size() * sizeof(ZoneParamsGpu);
  return out;
}

}  // namespace warpvis::render
