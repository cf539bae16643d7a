// Empty-space skipping, pass 1 (see bricks.vert): (t, -t) of this face point along the pixel's
// ray, MIN-blended. Perspective: t is the distance from the camera (rays have unit direction);
// orthographic: the distance from the image plane through the camera.
layout(location = 0) out vec2 outBounds;

in vec3 vPosition;

uniform vec3 uOrigin;
uniform vec3 uForward;

void main() {
#ifdef ORTHOGRAPHIC
  const float t = dot(vPosition - uOrigin, uForward);
#else
  const float t = length(vPosition - uOrigin);
#endif
  outBounds = vec2(t, -t);
}
