// A pattern whose every pixel value is known exactly: (x, y, x xor y) / 255 at pixel (x, y).
// The GL self-test and `warpvis info --self-test` render it and compare the readback bit for bit.
layout(location = 0) out vec4 outColor;

void main() {
  const ivec2 p = ivec2(gl_FragCoord.xy);
  outColor = vec4(float(p.x & 255), float(p.y & 255), float((p.x ^ p.y) & 255), 255.0) / 255.0;
}
