// What the volume composites over (render::backgroundAt in Scene.h): the scene's background, one
// colour or, with BACKGROUND_GRADIENT, a vertical gradient from uBackground at the bottom row to
// uBackgroundTop at the top row; with SURFACES the surface pass's colour over it (its target is
// cleared transparent and its surfaces are opaque, so an empty pixel shows the background).
uniform vec4 uBackground;
#ifdef BACKGROUND_GRADIENT
uniform vec4 uBackgroundTop;
uniform float uBackgroundRows;  // the image height - 1, at least 1
#endif
#ifdef SURFACES
layout(binding = 6) uniform sampler2D uSurfaceColor;
#endif

vec4 backgroundAt(vec2 fragCoord) {
#ifdef BACKGROUND_GRADIENT
  // gl_FragCoord.y is the pixel centre from the bottom: 0.5 on the bottom row.
  return mix(uBackground, uBackgroundTop, clamp((fragCoord.y - 0.5) / uBackgroundRows, 0.0, 1.0));
#else
  return uBackground;
#endif
}

vec4 underAt(vec2 fragCoord) {
#ifdef SURFACES
  const vec4 surface = texelFetch(uSurfaceColor, ivec2(fragCoord), 0);
  return surface + (1.0 - surface.a) * backgroundAt(fragCoord);
#else
  return backgroundAt(fragCoord);
#endif
}
