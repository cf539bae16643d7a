// Puts the background under the slices' premultiplied accumulation: Compositing.h's over().
// SURFACES: the surface pass's colour (the surfaces over the background) instead.
layout(location = 0) out vec4 outColor;
layout(binding = 0) uniform sampler2D uAccumulation;
#ifdef SURFACES
layout(binding = 6) uniform sampler2D uSurfaceColor;
#else
uniform vec4 uBackground;
#endif

void main() {
  const vec4 c = texelFetch(uAccumulation, ivec2(gl_FragCoord.xy), 0);
#ifdef SURFACES
  const vec4 under = texelFetch(uSurfaceColor, ivec2(gl_FragCoord.xy), 0);
#else
  const vec4 under = uBackground;
#endif
  outColor = vec4(c.rgb + (1.0 - c.a) * under.rgb, c.a + (1.0 - c.a) * under.a);
}
