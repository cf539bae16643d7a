// Empty-space skipping, pass 1: the boxes of the occupied bricks (groups of 8³ warp lattice
// cells holding any voxel that is not exterior), one instance per brick, drawn into a two-channel
// float target with MIN blending, so each pixel gets the ray distance of its first brick entry
// and (negated) of its last brick exit. Flat faces give exact ray distances, whatever the angle.
layout(location = 0) in vec3 aBrickLo;  // per instance, box-relative world coordinates
layout(location = 1) in vec3 aBrickHi;

uniform mat4 uViewProjection;

out vec3 vPosition;

const int kCorners[36] = int[36](0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 4, 6, 0, 6, 2,
                                 1, 3, 7, 1, 7, 5, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3);

void main() {
  const int c = kCorners[gl_VertexID];
  const vec3 unit = vec3(float(c & 1), float((c >> 1) & 1), float((c >> 2) & 1));
  vPosition = mix(aBrickLo, aBrickHi, unit);
  gl_Position = uViewProjection * vec4(vPosition, 1.0);
}
