// Surfaces and outlines (server/render/volume SurfaceMesh.h): the grid's own nodes, projected
// with the volume's camera. A surface coloured by the scalar reads its node's value from the
// volume's scalar texture (the same texels the rays sample, decoded to the data value), so it
// needs no upload of its own per time step.
layout(location = 0) in vec3 aPosition;  // relative to the box's lo corner
layout(location = 1) in vec3 aNormal;
layout(location = 2) in ivec4 aNode;     // xyz: the node's scalar texel; w: the style
layout(location = 3) in vec4 aColor;

uniform mat4 uViewProjection;
uniform vec2 uNodeDecode;       // value = x · texel + y
uniform float uNodeMissing;     // 1: texel 0 is a missing value (unorm code 0)
layout(binding = 1) uniform sampler3D uScalar;

out vec3 vPosition;
out vec3 vNormal;
out float vValue;
flat out int vStyle;
flat out vec3 vColor;

void main() {
  vPosition = aPosition;
  vNormal = aNormal;
  vStyle = aNode.w;
  vColor = aColor.rgb;
  vValue = 0.0;
  if (aNode.w == 1) {
    const float texel = texelFetch(uScalar, aNode.xyz, 0).r;
    // NaN propagates through the interpolation, so a cell touching a missing node is missing.
    vValue = (uNodeMissing > 0.5 && texel == 0.0) ? uintBitsToFloat(0x7fc00000u) : uNodeDecode.x * texel + uNodeDecode.y;
  }
  gl_Position = uViewProjection * vec4(aPosition, 1.0);
  // Outline lines lie on the boundary faces: pulled a little towards the camera in depth so they
  // win the depth test there (a polygon offset on the faces instead would push grazing faces
  // behind the faces they hide). t, the rays' end, comes from the position and is not moved.
  if (aNode.w == 2) gl_Position.z -= 2e-4 * gl_Position.w;
}
