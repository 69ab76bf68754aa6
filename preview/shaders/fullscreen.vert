// One triangle that covers the viewport, for the post passes (SSAO, composite); vUv in [0, 1]².
out vec2 vUv;
void main() {
  vec2 corner = vec2((gl_VertexID & 1) != 0 ? 3.0 : -1.0, (gl_VertexID & 2) != 0 ? 3.0 : -1.0);
  vUv = 0.5 * corner + 0.5;
  gl_Position = vec4(corner, 0.0, 1.0);
}
