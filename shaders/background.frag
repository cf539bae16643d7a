// Fills the ray caster's target with what the volume composites over (background.glsl underAt)
// before the proxy box is drawn, so pixels the box does not cover show it too. Used when that is
// more than one colour (a gradient, surfaces); one colour is a clear.
layout(location = 0) out vec4 outColor;

void main() {
  outColor = underAt(gl_FragCoord.xy);
}
