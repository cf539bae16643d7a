// Puts the background under the slices' premultiplied accumulation: Compositing.h's over().
layout(location = 0) out vec4 outColor;
layout(binding = 0) uniform sampler2D uAccumulation;
uniform vec4 uBackground;

void main() {
  const vec4 c = texelFetch(uAccumulation, ivec2(gl_FragCoord.xy), 0);
  outColor = vec4(c.rgb + (1.0 - c.a) * uBackground.rgb, c.a + (1.0 - c.a) * uBackground.a);
}
