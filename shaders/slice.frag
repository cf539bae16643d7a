// The paper's view-aligned slicing: instance i of the box proxy is the plane at distance
// d_i = uSliceFirst + i · uSliceSpacing along the view direction; this fragment samples where
// its pixel's ray meets that plane and is blended front to back (instance 0 nearest) into a
// float accumulation buffer with premultiplied colour: dst += (1 - dst.a) · src. A resolve pass
// puts the background under it.
//
//   ORTHOGRAPHIC   parallel rays, as in raycast.frag
//   SHADING        the sample is lit, as in raycast.frag
//   SURFACES       a slice sample at or behind the surface its ray meets (surface.frag's t) is
//                  hidden by it; the resolve pass puts the surfaces' colour under the slices

layout(location = 0) out vec4 outColor;

flat in int vSlice;

uniform vec3 uOrigin;
uniform vec3 uForward;
uniform vec3 uStepRight;
uniform vec3 uStepUp;
uniform vec2 uViewport;
uniform vec3 uBoxSize;
uniform float uSliceFirst;    // distance of slice 0 from the camera along uForward
uniform float uSliceSpacing;  // distance between slices along uForward
uniform float uUnitDistance;  // opacity unit distance
#ifdef SURFACES
layout(binding = 7) uniform sampler2D uSurfaceT;
#endif

void main() {
  const vec2 ndc = 2.0 * gl_FragCoord.xy / uViewport - 1.0;
#ifdef ORTHOGRAPHIC
  const vec3 origin = uOrigin + ndc.x * uStepRight + ndc.y * uStepUp;
  const vec3 dir = uForward;
#else
  const vec3 origin = uOrigin;
  const vec3 dir = normalize(uForward + ndc.x * uStepRight + ndc.y * uStepUp);
#endif
  const float cosine = dot(dir, uForward);
  const float t = (uSliceFirst + float(vSlice) * uSliceSpacing) / cosine;
  const vec3 p = origin + t * dir;
  if (any(lessThan(p, vec3(0.0))) || any(greaterThan(p, uBoxSize))) discard;
#ifdef SURFACES
  if (t >= texelFetch(uSurfaceT, ivec2(gl_FragCoord.xy), 0).r) discard;
#endif
  vec4 s;
#ifdef MULTI_ZONE
  int zone;
  if (!sampleZones(p, s, zone)) discard;
#ifdef SHADING
  if (s.a > 0.0) s.rgb = shadeSampleInZone(s.rgb, zone, p, -dir);
#endif
#else
  if (!sampleVolume(latticeCoord(p), s)) discard;
#ifdef SHADING
  if (s.a > 0.0) s.rgb = shadeSample(s.rgb, latticeCoord(p), -dir);
#endif
#endif
  // The segment this slice stands for along the ray is spacing / cos.
  const float alpha = s.a >= 1.0 ? 1.0 : 1.0 - pow(1.0 - s.a, uSliceSpacing / (cosine * uUnitDistance));
  outColor = vec4(alpha * s.rgb, alpha);
}
