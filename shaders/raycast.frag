// Single-pass ray casting (raycast and resampled modes): the ray through this pixel's centre,
// samples at t_k = (k + 0.5) h, front-to-back compositing, early termination. A transcription of
// server/render/scene Camera.h (rays, samplesOnRay) and Compositing.h; the CPU reference
// renderer follows the same lines in double precision.
//
//   ORTHOGRAPHIC   parallel rays from the image plane through the camera position
//   COUNT_SAMPLES  counts sample() calls (benchmarks only): per fragment, then one atomicAdd
//   RAY_BOUNDS     empty-space skipping: march only between the first entry into and the last
//                  exit from an occupied brick (bricks.vert), widened by one step; the samples
//                  kept are the same t_k, and those skipped lie where no voxel is inside, so the
//                  image is the same bit for bit
//   MULTI_ZONE     samples go to sampleZones (sample.glsl) in box-relative space
//   SHADING        each sample with opacity is lit (sample.glsl shadeSample*)
//   SURFACES       the surface pass (surface.frag) ran first: a ray ends at the surface's t and
//                  the volume composites over the surfaces (background.glsl underAt)
//   BACKGROUND_GRADIENT  the background is a vertical gradient (background.glsl)

layout(location = 0) out vec4 outColor;

uniform vec3 uOrigin;     // camera position relative to the box's lo corner
uniform vec3 uForward;
uniform vec3 uStepRight;  // Camera.h's R (perspective) or right · scale · W/H (orthographic)
uniform vec3 uStepUp;
uniform vec2 uViewport;   // W, H
uniform vec3 uBoxSize;
uniform float uStep;      // h, world units
#ifdef COUNT_SAMPLES
layout(std430, binding = 0) buffer SampleCount { uint uSampleCount; };
#endif
#ifdef RAY_BOUNDS
layout(binding = 3) uniform sampler2D uRayBounds;  // (first entry t, -last exit t) per pixel
#endif
#ifdef SURFACES
layout(binding = 7) uniform sampler2D uSurfaceT;  // where the ray meets a surface (3e38: none)
#endif

const float kEarlyTerminationAlpha = 0.99;  // Compositing.h

void main() {
  // gl_FragCoord is the pixel centre, y from the bottom: ny = 1 - 2 (H - fy) / H = 2 fy / H - 1.
  const vec2 ndc = 2.0 * gl_FragCoord.xy / uViewport - 1.0;
#ifdef ORTHOGRAPHIC
  const vec3 origin = uOrigin + ndc.x * uStepRight + ndc.y * uStepUp;
  const vec3 dir = uForward;
#else
  const vec3 origin = uOrigin;
  const vec3 dir = normalize(uForward + ndc.x * uStepRight + ndc.y * uStepUp);
#endif
  // Slab intersection with [0, box size]; components of dir that are 0 give ±inf, as intended.
  const vec3 inv = 1.0 / dir;
  const vec3 ta = -origin * inv, tb = (uBoxSize - origin) * inv;
  const vec3 tmin = min(ta, tb), tmax = max(ta, tb);
#ifdef RAY_BOUNDS
  const vec2 bounds = texelFetch(uRayBounds, ivec2(gl_FragCoord.xy), 0).rg;  // +inf: no brick
  const float tNear = max(max(max(max(tmin.x, tmin.y), tmin.z), 0.0), bounds.r - uStep);
  const float tFar = min(min(min(tmax.x, tmax.y), tmax.z), uStep - bounds.g);
#else
  const float tNear = max(max(max(tmin.x, tmin.y), tmin.z), 0.0);
  const float tFar = min(min(tmax.x, tmax.y), tmax.z);
#endif
#ifdef SURFACES
  // Samples at t_k < t_surface are in front of the surface; the rest are hidden by it.
  const float tEnd = min(tFar, texelFetch(uSurfaceT, ivec2(gl_FragCoord.xy), 0).r);
#else
  const float tEnd = tFar;
#endif
  const vec4 under = underAt(gl_FragCoord.xy);

  vec3 color = vec3(0.0);
  float alpha = 0.0;
  // Clamped before the conversion: float → int of an out-of-range value is undefined in GLSL (a
  // ray that misses has tNear = +inf or, past the bricks, 3e38). Scenes allow far fewer samples.
  const int first = int(clamp(ceil(tNear / uStep - 0.5), 0.0, 16777216.0));
  const int end = int(clamp(ceil(tEnd / uStep - 0.5), 0.0, 16777216.0));
#ifdef MULTI_ZONE
  // Samples at t_k = (k + 0.5) h in box-relative space: each zone maps them into its own warp.
  const vec3 stepP = uStep * dir;
  const vec3 firstP = origin + (float(first) + 0.5) * stepP;
#ifndef OVERLAP
  // The zone that held the previous sample, its constants and the ray in its atlas coordinates:
  // consecutive samples are almost always in one zone, which is then stepped like one zone.
  // Only what the loop needs of its constants is carried (llvmpipe keeps these in registers).
  int zone = -1;
  vec3 zoneTc = vec3(0.0), zoneTcStep = vec3(0.0), zoneTcMin = vec3(1.0), zoneTcMax = vec3(0.0);
  vec3 zoneWarpLo = vec3(0.0), zoneWarpHi = vec3(0.0), zoneScalarScale = vec3(0.0), zoneScalarBias = vec3(0.0);
#endif
#else
  // Samples at t_k = (k + 0.5) h, stepped in texture space (latticeCoord is affine).
  const vec3 originTc = latticeCoord(origin), dirTc = uStep * dir * uLatticeScale * uTexelSize;
  // From the first sample on, k - first stays small, so float(k - first) is exact even where the
  // camera is far and k itself is large.
  const vec3 firstTc = originTc + (float(first) + 0.5) * dirTc;
#endif
  int k = first;
  for (; k < end && alpha < kEarlyTerminationAlpha; ++k) {
    vec4 s;
#if defined(MULTI_ZONE) && !defined(OVERLAP)
    const float kf = float(k - first);
    vec4 warped;  // the holding zone's warp fetch
    bool held = zone >= 0 && zoneHoldsAt(zoneTc + kf * zoneTcStep, zoneTcMin, zoneTcMax, zoneWarpLo, zoneWarpHi, warped);
    if (!held) {
      const int found = findZone(firstP + kf * stepP, zone, warped);
      if (found >= 0) {
        zone = found;
        zoneTc = firstP * uZones[found].tcScale.xyz + uZones[found].tcBias.xyz;
        zoneTcStep = stepP * uZones[found].tcScale.xyz;
        zoneTcMin = uZones[found].tcMin.xyz;
        zoneTcMax = uZones[found].tcMax.xyz;
        zoneWarpLo = uZones[found].warpLo.xyz;
        zoneWarpHi = uZones[found].warpHi.xyz;
        zoneScalarScale = uZones[found].scalarScale.xyz;
        zoneScalarBias = uZones[found].scalarBias.xyz;
        held = true;
      }
    }
    if (held && classifyZoneSampleAt(zone, zoneScalarScale, zoneScalarBias, warped, s)) {
#elif defined(MULTI_ZONE)
    int holder;
    if (sampleZones(firstP + float(k - first) * stepP, s, holder)) {
#else
    if (sampleVolume(firstTc + float(k - first) * dirTc, s)) {
#endif
#ifdef SHADING
      if (s.a > 0.0) {
#if defined(MULTI_ZONE) && !defined(OVERLAP)
        s.rgb = shadeSampleInZone(s.rgb, zone, firstP + kf * stepP, -dir);
#elif defined(MULTI_ZONE)
        s.rgb = shadeSampleInZone(s.rgb, holder, firstP + float(k - first) * stepP, -dir);
#else
        s.rgb = shadeSample(s.rgb, firstTc + float(k - first) * dirTc, -dir);
#endif
      }
#endif
      // The table holds alpha already corrected for the step h (the step is fixed per frame).
      const float w = (1.0 - alpha) * s.a;
      color += w * s.rgb;
      alpha += w;
    }
  }
#ifdef COUNT_SAMPLES
  atomicAdd(uSampleCount, uint(max(k - first, 0)));
#endif
  outColor = vec4(color + (1.0 - alpha) * under.rgb, alpha + (1.0 - alpha) * under.a);
}
