// Surfaces and outlines, pass 1 of a scene with surfaces: the lit colour over the background
// and, for the rays of the volume pass, the distance t at which they end here (as bricks.frag:
// perspective, from the camera; orthographic, from the image plane through it). Lighting is a
// headlight with two-sided Lambert diffuse and Blinn-Phong highlight (render/Lighting.h);
// outline lines and degenerate normals are unlit.
layout(location = 0) out vec4 outColor;
layout(location = 1) out float outT;

in vec3 vPosition;
in vec3 vNormal;
in float vValue;
flat in int vStyle;
flat in vec3 vColor;

uniform vec3 uOrigin;   // camera position relative to the box's lo corner
uniform vec3 uForward;
uniform vec4 uLight;    // ambient, diffuse, specular, shininess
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
  vec3 lit = base;
  const float n2 = dot(vNormal, vNormal);
  if (vStyle != 2 && n2 > 0.0) {
    const vec3 n = vNormal * inversesqrt(n2);
    // Headlight: the light is at the eye, so the half vector is the view direction itself.
    const float d = abs(dot(n, toEye));
    lit = base * (uLight.x + uLight.y * d) + vec3(uLight.z * pow(d, uLight.w));
  }
  outColor = vec4(min(lit, vec3(1.0)), 1.0);
  outT = t;
}
