// Shared by the SSAO passes (preview/preview_renderer.cpp): deterministic per-pixel noise (a hash
// of the pixel and an index, never the time, so a still frame is the same frame every time) and
// the tracer's camera model between pixels and view space. View space here is the tracer's
// camera frame: x along right, y along up, z along forward (the depth the G-buffer holds).

uniform vec2 uViewport;     // pixels of the framebuffer
uniform float uHalfHeight;  // tan(fov / 2), or half the view height (orthographic)
uniform bool uOrthographic;

// Chris Wellons' lowbias32: a good 32-bit integer hash.
uint gtHash(uint x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// Uniform in [0, 1), keyed by a pixel and an index.
float gtNoise(ivec2 pixel, int index) {
  uint h = gtHash(uint(pixel.x) ^ gtHash(uint(pixel.y) ^ gtHash(uint(index))));
  return float(h >> 8) * (1.0 / 16777216.0);
}

// Where the ray through a framebuffer position meets the plane at `depth` along the view axis
// (tracer::Camera::generateRay: the same position on the image plane).
vec3 gtViewPosition(vec2 fragCoord, float depth) {
  vec2 ndc = 2.0 * fragCoord / uViewport - 1.0;
  vec2 plane = ndc * vec2(uHalfHeight * uViewport.x / uViewport.y, uHalfHeight);
  return uOrthographic ? vec3(plane, depth) : vec3(plane * depth, depth);
}

// The framebuffer position a view-space point lands on (q.z > 0 for perspective views).
vec2 gtProject(vec3 q) {
  vec2 plane = uOrthographic ? q.xy : q.xy / q.z;
  vec2 ndc = plane / vec2(uHalfHeight * uViewport.x / uViewport.y, uHalfHeight);
  return (0.5 * ndc + 0.5) * uViewport;
}

// The G-buffer stores +inf depth for the background; anything this far is background.
const float GT_BACKGROUND_DEPTH = 1e30;
