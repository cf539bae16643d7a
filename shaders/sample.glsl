// sample(p): the one sampling function of every render mode (DESIGN.md "Rendering").
//
// Warp-texture modes: (s,t,r) = W(p) (warp fetch) → stencil test → range test → scalar fetch
// S(s,t,r) → transfer function. Resampled mode: the scalar straight from a regular grid with a
// validity mask. p is relative to the box's lo corner. Returns false, before any scalar fetch,
// when p is outside the grid (the paper's Figure 3b classes: stencil exactly 0, or (s,t,r)
// outside the grid's index range).
//
// Features are compiled in or out by the variant's defines:
//   RESAMPLED        regular-grid scalar with mask instead of warp + scalar
//   STENCIL          the stencil test (only grids whose box has exterior voxels need it)
//   MANUAL_FILTER    trilinear weights in fp32 from 8 texelFetch (GPUs filter with 8-bit weights)
//   SCALAR_UNORM16   scalar texels are 16-bit unorm, decoded before the log10 of LOG_MAPPING
//   SCALAR_UNORM8    the same for 8-bit texels (the paper's quantisation)
//   SCALAR_MISSING   unorm code 0 marks NaN: the 8 texels of the trilinear footprint are fetched
//                    and a code-0 texel among them makes the sample missing (a NaN texel makes a
//                    float texture's filtered value NaN; this gives unorm texels the same rule;
//                    MULTI_ZONE: the footprint inside the zone's region of the atlas)
//   LOG_MAPPING      transfer function indexed by log10(value)
//   MULTI_ZONE       several zones in one pass (sampleZones): every zone's warp in one atlas
//                    texture (uWarp) and its scalars in another (uScalar), each at its own texel
//                    offset; a lookup grid over the dataset's box lists the zones that can hold
//                    a point; the first zone (ascending) that holds the sample gives its scalar
//   OVERLAP          MULTI_ZONE where zones overlap in volume: every listed zone is tested and
//                    the lowest cell rank wins (warp/ZoneRule.h; ties to the lower zone index)
//   SHADING          the sample's colour lit by the headlight, its normal the scalar's gradient
//                    in physical space: central differences at p ± δ along each world axis, each
//                    value found through the warp as the sample's own (shadeSample*)
//
// Decodes that are affine are folded into the constants instead of compiled in: a 16-bit warp
// texel w stands for (s,t,r) = bias + scale · w, so the range test compares w itself against
// (0 - bias) / scale and (max - bias) / scale, and the scalar texture coordinate is one
// multiply-add of w; float warps use the same code with scale 1, bias 0. A 16-bit scalar's
// decode folds into the transfer function's linear mapping the same way (not into log10).

layout(binding = 0) uniform sampler3D uWarp;     // RGBA: (s,t,r) and stencil; RESAMPLED: RG = (value, mask)
layout(binding = 1) uniform sampler3D uScalar;   // R: the scalar on the grid's nodes
layout(binding = 2) uniform sampler1D uTransfer; // RGBA transfer function over [0, 1]

uniform vec3 uLatticeScale;  // (n - 1) / box size: p → lattice coordinates of the warp (or resampled grid)
uniform vec3 uTexelSize;     // 1 / n of the warp (or resampled) texture
uniform vec3 uWarpLo, uWarpHi;  // the valid (s,t,r) range [0, dims - 1] in warp texel units
uniform vec3 uScalarScale, uScalarBias;  // scalar texture coordinate = w * scale + bias
uniform vec2 uTableMapping;  // u = (m(value) - x) * y, m = identity or log10
uniform vec2 uTableTexture;  // texture coordinate = u * x + y (the table's texel centres)
#if defined(SCALAR_UNORM16) || defined(SCALAR_UNORM8)
uniform vec2 uScalarDecode;  // value = x * texel + y
#endif
#ifdef STENCIL
uniform float uStencilCut;  // 0: the paper's rule, stencil exactly 0 is outside
#endif
#ifdef MANUAL_FILTER
uniform ivec3 uWarpTexels;    // texel counts of uWarp
#endif
#if defined(MANUAL_FILTER) || defined(SCALAR_MISSING)
uniform ivec3 uScalarTexels;  // texel counts of uScalar (MULTI_ZONE: of the atlas)
uniform vec3 uWarpScale, uWarpBias;  // (s,t,r) = bias + scale * w, the lattice coordinates of uScalar
#endif

#ifdef MANUAL_FILTER
// Trilinear interpolation at lattice coordinates u (texel i at u = i) with fp32 weights.
vec4 fetchTrilinear(sampler3D tex, ivec3 texels, vec3 u) {
  const ivec3 i0 = clamp(ivec3(floor(u)), ivec3(0), max(texels - 2, ivec3(0)));
  const vec3 f = clamp(u - vec3(i0), 0.0, 1.0);
  const ivec3 i1 = min(i0 + 1, texels - 1);
  const vec4 c000 = texelFetch(tex, i0, 0);
  const vec4 c100 = texelFetch(tex, ivec3(i1.x, i0.y, i0.z), 0);
  const vec4 c010 = texelFetch(tex, ivec3(i0.x, i1.y, i0.z), 0);
  const vec4 c110 = texelFetch(tex, ivec3(i1.x, i1.y, i0.z), 0);
  const vec4 c001 = texelFetch(tex, ivec3(i0.x, i0.y, i1.z), 0);
  const vec4 c101 = texelFetch(tex, ivec3(i1.x, i0.y, i1.z), 0);
  const vec4 c011 = texelFetch(tex, ivec3(i0.x, i1.y, i1.z), 0);
  const vec4 c111 = texelFetch(tex, i1, 0);
  return mix(mix(mix(c000, c100, f.x), mix(c010, c110, f.x), f.y), mix(mix(c001, c101, f.x), mix(c011, c111, f.x), f.y),
             f.z);
}
#endif

#ifdef SCALAR_MISSING
// The scalar from the 8 texels of the footprint between texels i0 and i1, weighed by f in fp32,
// or false when one of them holds code 0 (NaN).
bool footprintOrMissing(ivec3 i0, ivec3 i1, vec3 f, out float value) {
  const float c000 = texelFetch(uScalar, i0, 0).r;
  const float c100 = texelFetch(uScalar, ivec3(i1.x, i0.y, i0.z), 0).r;
  const float c010 = texelFetch(uScalar, ivec3(i0.x, i1.y, i0.z), 0).r;
  const float c110 = texelFetch(uScalar, ivec3(i1.x, i1.y, i0.z), 0).r;
  const float c001 = texelFetch(uScalar, ivec3(i0.x, i0.y, i1.z), 0).r;
  const float c101 = texelFetch(uScalar, ivec3(i1.x, i0.y, i1.z), 0).r;
  const float c011 = texelFetch(uScalar, ivec3(i0.x, i1.y, i1.z), 0).r;
  const float c111 = texelFetch(uScalar, i1, 0).r;
  const float lowest = min(min(min(c000, c100), min(c010, c110)), min(min(c001, c101), min(c011, c111)));
  if (lowest == 0.0) return false;
  value = mix(mix(mix(c000, c100, f.x), mix(c010, c110, f.x), f.y), mix(mix(c001, c101, f.x), mix(c011, c111, f.x), f.y),
              f.z);
  return true;
}

// The scalar at lattice coordinates u (texel i at u = i) as a trilinear fetch weighs it, or
// false when its footprint touches code 0.
bool fetchScalarOrMissing(vec3 u, out float value) {
  const ivec3 i0 = clamp(ivec3(floor(u)), ivec3(0), max(uScalarTexels - 2, ivec3(0)));
  return footprintOrMissing(i0, min(i0 + 1, uScalarTexels - 1), clamp(u - vec3(i0), 0.0, 1.0), value);
}
#endif

// The headlight of render/Lighting.h (uLight: ambient, diffuse, specular, shininess) on colour
// `base` with normal direction `normal` (any length; 0: unlit) seen from unit direction `toEye`:
// two-sided Lambert diffuse and a Blinn-Phong highlight whose half vector is toEye itself.
uniform vec4 uLight;
vec3 headlit(vec3 base, vec3 normal, vec3 toEye) {
  const float n2 = dot(normal, normal);
  if (!(n2 > 0.0)) return base;
  const float d = abs(dot(normal * inversesqrt(n2), toEye));
  return min(base * (uLight.x + uLight.y * d) + vec3(uLight.z * pow(d, uLight.w)), vec3(1.0));
}

// Where box-relative point p lies in the warp (or resampled) texture: texture coordinates, the
// texel centres at (i + 0.5) / n. Affine in p, so a ray maps to a ray: raycast.frag maps its
// origin and direction once and steps in texture space.
vec3 latticeCoord(vec3 p) {
  return (p * uLatticeScale + 0.5) * uTexelSize;
}

vec4 fetchLattice(vec3 tc) {
#ifdef MANUAL_FILTER
  return fetchTrilinear(uWarp, uWarpTexels, tc * vec3(uWarpTexels) - 0.5);
#else
  return texture(uWarp, tc);
#endif
}

// The transfer function at a data value: rgb and alpha as the table holds it.
vec4 classify(float value) {
#ifdef LOG_MAPPING
  const float m = value > 0.0 ? log2(value) * 0.30102999566 : -3.4e38;
#else
  const float m = value;
#endif
  const float u = clamp((m - uTableMapping.x) * uTableMapping.y, 0.0, 1.0);
  return texture(uTransfer, u * uTableTexture.x + uTableTexture.y);
}

// tc: the sample's texture coordinate in the warp (or resampled) texture, latticeCoord(p).
bool sampleVolume(vec3 tc, out vec4 rgba) {
#ifdef RESAMPLED
  const vec2 valueMask = fetchLattice(tc).rg;
  if (valueMask.g < 0.5) return false;  // the mask's half level is the resampled grid boundary
  const float value = valueMask.r;
#else
  const vec4 w = fetchLattice(tc);
#ifdef STENCIL
  if (w.a <= uStencilCut) return false;
#endif
  if (any(lessThan(w.xyz, uWarpLo)) || any(greaterThan(w.xyz, uWarpHi))) return false;
#if defined(SCALAR_MISSING)
  float value;
  if (!fetchScalarOrMissing(uWarpBias + uWarpScale * w.xyz, value)) return false;
#elif defined(MANUAL_FILTER)
  float value = fetchTrilinear(uScalar, uScalarTexels, uWarpBias + uWarpScale * w.xyz).r;
#else
  float value = texture(uScalar, w.xyz * uScalarScale + uScalarBias).r;
#endif
#if defined(SCALAR_UNORM16) || defined(SCALAR_UNORM8)
  value = uScalarDecode.x * value + uScalarDecode.y;
#endif
#endif
  if (isnan(value)) return false;  // missing data is transparent, as in the reference
  rgba = classify(value);
  return true;
}

#if defined(SHADING) && !defined(RESAMPLED)
uniform float uGradientStep;  // δ, world units

// The scalar texel at warp texture coordinate tc of a zone (its texel box tcMin..tcMax, its
// range test and scalar transform), or `outside` where tc is not in the grid. Raw texel units:
// the gradient's direction is all shading needs, and a unorm decode only scales it.
float rawValueAt(vec3 tc, vec3 tcMin, vec3 tcMax, vec3 warpLo, vec3 warpHi, vec3 scalarScale, vec3 scalarBias,
                 float outside) {
  if (any(lessThan(tc, tcMin)) || any(greaterThan(tc, tcMax))) return outside;
  const vec4 w = fetchLattice(tc);
#ifdef STENCIL
  if (w.a <= uStencilCut) return outside;
#endif
  if (any(lessThan(w.xyz, warpLo)) || any(greaterThan(w.xyz, warpHi))) return outside;
  const float v = texture(uScalar, w.xyz * scalarScale + scalarBias).r;
#ifdef SCALAR_MISSING
  if (v == 0.0) return outside;
#endif
  return isnan(v) ? outside : v;
}

// The sample's colour lit with the gradient at warp texture coordinate tc; tcPerWorld maps a
// world step to a texture step. Where a neighbour point is outside the grid its value is the
// centre's: a one-sided difference at the boundary.
vec3 shadeAt(vec3 rgb, vec3 tc, vec3 tcPerWorld, vec3 tcMin, vec3 tcMax, vec3 warpLo, vec3 warpHi, vec3 scalarScale,
             vec3 scalarBias, vec3 toEye) {
  const float c = rawValueAt(tc, tcMin, tcMax, warpLo, warpHi, scalarScale, scalarBias, 0.0);
  vec3 g;
  for (int a = 0; a < 3; ++a) {
    vec3 step = vec3(0.0);
    step[a] = uGradientStep * tcPerWorld[a];
    g[a] = rawValueAt(tc + step, tcMin, tcMax, warpLo, warpHi, scalarScale, scalarBias, c) -
           rawValueAt(tc - step, tcMin, tcMax, warpLo, warpHi, scalarScale, scalarBias, c);
  }
  return headlit(rgb, g, toEye);
}

#ifndef MULTI_ZONE
// One zone: tc = latticeCoord(p), the sample's own texture coordinate.
vec3 shadeSample(vec3 rgb, vec3 tc, vec3 toEye) {
  return shadeAt(rgb, tc, uLatticeScale * uTexelSize, vec3(0.0), vec3(1.0), uWarpLo, uWarpHi, uScalarScale,
                 uScalarBias, toEye);
}
#endif
#endif

#ifdef MULTI_ZONE
// One zone's constants (server/render/volume ZoneParamsGpu), positions relative to the dataset
// box's lo corner; (s,t,r) decodes folded as in sampleVolume.
struct ZoneParams {
  vec4 lo, hi;                 // the zone's box
  vec4 tcScale, tcBias;        // warp atlas texture coordinate = p * scale + bias
  vec4 tcMin, tcMax;           // the zone's first and last texel centres in the atlas
  vec4 warpLo, warpHi;         // the valid (s,t,r) range in warp texel units
  vec4 scalarScale, scalarBias;  // scalar atlas texture coordinate = w * scale + bias
  vec4 strScale, strBias;      // (s,t,r) = bias + scale * w
  ivec4 cellOffset, cellMax;   // OVERLAP: rank texel = offset + clamp(floor(s,t,r), 0, max)
};
layout(std430, binding = 1) readonly buffer ZoneParamsBuffer { ZoneParams uZones[]; };
layout(std430, binding = 2) readonly buffer ZoneListBuffer { uint uZoneList[]; };
layout(binding = 4) uniform usampler3D uZoneLookup;  // per lookup cell: (first, count) in uZoneList
#ifdef OVERLAP
layout(binding = 5) uniform sampler3D uCellRank;     // per cell of every zone, the scalar atlas layout
#endif
uniform vec3 uLookupScale;  // lookup cells per world unit
uniform ivec3 uLookupMax;   // lookup cells - 1

float fetchScalarAt(vec3 tc) {
#ifdef MANUAL_FILTER
  return fetchTrilinear(uScalar, uScalarTexels, tc * vec3(uScalarTexels) - 0.5).r;
#else
  return texture(uScalar, tc).r;
#endif
}

// Whether the zone of constants `c` holds the sample at warp atlas coordinate tc (p · tcScale +
// tcBias): inside its box (its texel centres in the atlas, so the warp's trilinear footprint
// stays in the zone's texels), the stencil and the range test; w is the warp fetch.
// The constants are passed one by one so that the ray caster can keep just these in registers.
bool zoneHoldsAt(vec3 tc, vec3 tcMin, vec3 tcMax, vec3 warpLo, vec3 warpHi, out vec4 w) {
  if (any(lessThan(tc, tcMin)) || any(greaterThan(tc, tcMax))) return false;
  w = fetchLattice(tc);
#ifdef STENCIL
  if (w.a <= uStencilCut) return false;
#endif
  return !(any(lessThan(w.xyz, warpLo)) || any(greaterThan(w.xyz, warpHi)));
}

bool zoneHolds(const ZoneParams c, vec3 tc, out vec4 w) {
  return zoneHoldsAt(tc, c.tcMin.xyz, c.tcMax.xyz, c.warpLo.xyz, c.warpHi.xyz, w);
}

#ifdef SCALAR_MISSING
// fetchScalarOrMissing inside one zone's region of the scalar atlas: u in atlas lattice units
// (texel i at u = i), the footprint clamped to the zone's cells (first texel `offset`, last cell
// corner offset + cellMax), so a neighbour's texels or the atlas's slack never count.
bool fetchZoneScalarOrMissing(vec3 u, ivec3 offset, ivec3 cellMax, out float value) {
  const ivec3 i0 = offset + clamp(ivec3(floor(u)) - offset, ivec3(0), cellMax);
  return footprintOrMissing(i0, i0 + 1, clamp(u - vec3(i0), 0.0, 1.0), value);
}
#endif

// The sample's colour from zone `zone`'s warp fetch w, with that zone's scalar atlas transform
// (false: missing data, transparent). The transform comes in registers (the ray caster keeps
// its zone's); the missing-code test reads the zone's cell range from its constants.
bool classifyZoneSampleAt(int zone, vec3 scalarScale, vec3 scalarBias, vec4 w, out vec4 rgba) {
#ifdef SCALAR_MISSING
  float value;
  const vec3 u = (w.xyz * scalarScale + scalarBias) * vec3(uScalarTexels) - 0.5;
  if (!fetchZoneScalarOrMissing(u, uZones[zone].cellOffset.xyz, uZones[zone].cellMax.xyz, value)) return false;
#else
  float value = fetchScalarAt(w.xyz * scalarScale + scalarBias);
#endif
#if defined(SCALAR_UNORM16) || defined(SCALAR_UNORM8)
  value = uScalarDecode.x * value + uScalarDecode.y;
#endif
  if (isnan(value)) return false;
  rgba = classify(value);
  return true;
}

bool classifyZoneSample(int zone, vec4 w, out vec4 rgba) {
  return classifyZoneSampleAt(zone, uZones[zone].scalarScale.xyz, uZones[zone].scalarBias.xyz, w, rgba);
}

// The zones the lookup grid lists for box-relative point p: (first, count) in uZoneList.
uvec2 zonesAt(vec3 p) {
  return texelFetch(uZoneLookup, clamp(ivec3(p * uLookupScale), ivec3(0), uLookupMax), 0).rg;
}

#ifndef OVERLAP
// The first listed zone other than `skip` that holds p (-1: none); w its warp fetch. The ray
// caster tests the previous sample's zone itself, from registers, before calling this.
int findZone(vec3 p, int skip, out vec4 w) {
  const uvec2 list = zonesAt(p);
  for (uint n = 0u; n < list.y; ++n) {
    const uint z = uZoneList[list.x + n];
    if (int(z) == skip || any(lessThan(p, uZones[z].lo.xyz)) || any(greaterThan(p, uZones[z].hi.xyz))) continue;
    if (zoneHolds(uZones[z], p * uZones[z].tcScale.xyz + uZones[z].tcBias.xyz, w)) return int(z);
  }
  return -1;
}
#endif

// sampleVolume for a dataset of several zones, p relative to the dataset box's lo corner:
// without OVERLAP the first listed zone that holds p gives the scalar; with it every listed zone
// is tested and the lowest cell rank wins (ties: the lower zone index, listed first). `zone`:
// the zone that gave it.
bool sampleZones(vec3 p, out vec4 rgba, out int zone) {
  vec4 w;
#ifndef OVERLAP
  zone = findZone(p, -1, w);
  return zone >= 0 && classifyZoneSample(zone, w, rgba);
#else
  const uvec2 list = zonesAt(p);
  float best = 3.0e38;
  int holder = -1;
  vec4 holderW = vec4(0.0);
  for (uint n = 0u; n < list.y; ++n) {
    const uint z = uZoneList[list.x + n];
    if (!zoneHolds(uZones[z], p * uZones[z].tcScale.xyz + uZones[z].tcBias.xyz, w)) continue;
    const ivec3 cell = uZones[z].cellOffset.xyz +
                       clamp(ivec3(floor(uZones[z].strBias.xyz + uZones[z].strScale.xyz * w.xyz)), ivec3(0),
                             uZones[z].cellMax.xyz);
    const float rank = texelFetch(uCellRank, cell, 0).r;
    if (rank >= best) continue;
    best = rank;
    holder = int(z);
    holderW = w;
  }
  zone = holder;
  return holder >= 0 && classifyZoneSample(holder, holderW, rgba);
#endif
}

bool sampleZones(vec3 p, out vec4 rgba) {
  int zone;
  return sampleZones(p, rgba, zone);
}

#ifdef SHADING
// The sample at box-relative p, given by `zone`, lit with the gradient in that zone's warp.
vec3 shadeSampleInZone(vec3 rgb, int zone, vec3 p, vec3 toEye) {
  const ZoneParams c = uZones[zone];
  return shadeAt(rgb, p * c.tcScale.xyz + c.tcBias.xyz, c.tcScale.xyz, c.tcMin.xyz, c.tcMax.xyz, c.warpLo.xyz,
                 c.warpHi.xyz, c.scalarScale.xyz, c.scalarBias.xyz, toEye);
}
#endif
#endif
