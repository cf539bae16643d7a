// Puts what the volume composites over (background.glsl underAt: the background, the surfaces
// over it) under the slices' premultiplied accumulation: Compositing.h's over().
layout(location = 0) out vec4 outColor;
layout(binding = 0) uniform sampler2D uAccumulation;

void main() {
  const vec4 c = texelFetch(uAccumulation, ivec2(gl_FragCoord.xy), 0);
  const vec4 under = underAt(gl_FragCoord.xy);
  outColor = vec4(c.rgb + (1.0 - c.a) * under.rgb, c.a + (1.0 - c.a) * under.a);
}
