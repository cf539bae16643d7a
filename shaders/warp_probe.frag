// The warp as the device interpolates it (the report's debug pass): each fragment reads one
// box-relative physical point from uPoints (texel i of a row-major WxH layout, xyz; w = 1 for a
// used texel) and writes the warp fetch there, exactly as sample.glsl's sampleVolume does it:
// latticeCoord(p) then fetchLattice(tc) (hardware trilinear, or the MANUAL_FILTER 8-texel fp32
// path). The output is the raw texel value (RGBA16 warps: before bias + scale; A: stencil);
// the CPU decodes it in double. Composed after sample.glsl, whose uniforms it sets.
layout(location = 0) out vec4 outWarp;
layout(binding = 4) uniform sampler2D uPoints;

void main() {
  const vec4 p = texelFetch(uPoints, ivec2(gl_FragCoord.xy), 0);
  if (p.w == 0.0) {
    outWarp = vec4(0.0);
    return;
  }
  outWarp = fetchLattice(latticeCoord(p.xyz));
}
