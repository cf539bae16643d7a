// The volume's bounding box as a proxy: 36 vertices (12 triangles, outward counter-clockwise)
// from gl_VertexID, no vertex buffer. The renderer culls front faces, so each pixel inside the
// box's projection gets exactly one fragment (the box is convex), whether the camera is outside
// the box or inside it. Slice mode draws one instance per slice.
uniform mat4 uViewProjection;  // from box-relative world coordinates
uniform vec3 uBoxSize;

flat out int vSlice;

// Corner c of the unit cube: bit 0 → x, bit 1 → y, bit 2 → z.
const int kCorners[36] = int[36](0, 2, 3, 0, 3, 1,   // z = 0 face (normal -z)
                                 4, 5, 7, 4, 7, 6,   // z = 1 face (+z)
                                 0, 4, 6, 0, 6, 2,   // x = 0 face (-x)
                                 1, 3, 7, 1, 7, 5,   // x = 1 face (+x)
                                 0, 1, 5, 0, 5, 4,   // y = 0 face (-y)
                                 2, 6, 7, 2, 7, 3);  // y = 1 face (+y)

void main() {
  const int c = kCorners[gl_VertexID];
  const vec3 unit = vec3(float(c & 1), float((c >> 1) & 1), float((c >> 2) & 1));
  vSlice = gl_InstanceID;
  gl_Position = uViewProjection * vec4(unit * uBoxSize, 1.0);
}
