// Surfaces and outlines, pass 1 of a scene with surfaces: the lit colour (on a transparent clear)
// and, for the rays of the volume pass, the distance t at which they end here (as bricks.frag:
// perspective, from the camera; orthographic, from the image plane through it). Lighting is
// sample.glsl's headlit (render/Lighting.h); outlines and degenerate normals are unlit.
layout(location = 0) out vec4 outColor;
layout(location = 1) out float outT;

in vec3 vPosition;
in vec3 vNormal;
in float vValue;
flat in int vStyle;
flat in vec3 vColor;

uniform vec3 uOrigin;   // camera position relative to the box's lo corner
uniform vec3 uForward;
uniform vec3 uNanColor;

void main() {
#ifdef ORTHOGRAPHIC
  const float t = dot(vPosition - uOrigin, uForward);
  const vec3 toEye = -uForward;
#else
  const float t = length(vPosition - uOrigin);
  const vec3 toEye = (uOrigin - vPosition) / max(t, 1e-30);
#endif
  vec3 base = vColor;
  if (vStyle == 1) base = isnan(vValue) ? uNanColor : classify(vValue).rgb;
  outColor = vec4(vStyle == 2 ? base : headlit(base, vNormal, toEye), 1.0);
  outT = t;
}
