// Normal-oriented hemisphere SSAO, estimating what the tracer's AO estimates
// (tracer/integrator.h): the cosine-weighted fraction of the hemisphere around the normal that
// is open up to `uRadius`. `uSamples` cosine-distributed directions, rotated per pixel by a
// 4 × 4 pattern that ssao_blur.frag averages away, are each marched in GT_STEPS steps to the
// radius; a step that lands more than `uBias` behind the visible surface at its pixel, and less
// than `uThickness` behind it (surfaces are taken to be that thick; a step farther behind passed
// behind them), is blocked, and so is its direction. Visibility = open directions / all.
uniform sampler2D uNormalDepth;  // view-space normal (right, up, −forward) and linear depth
uniform sampler2D uAmbient;      // a = 1 where AO applies (lit surfaces)
uniform float uRadius;           // world units: the tracer's lighting.ao.distance by default
uniform float uBias;             // world units
uniform float uThickness;        // world units
uniform int uSamples;
out float outVisibility;

const int GT_STEPS = 4;
const float GT_TWO_PI = 6.28318531;

// A 4 × 4 Bayer matrix, in [0, 1): per-pixel offsets that a 4 × 4 average spreads evenly.
float gtBayer(ivec2 p) {
  int x = p.x & 3, y = p.y & 3;
  int v = ((x ^ y) & 1) * 8 + (y & 1) * 4 + (((x ^ y) >> 1) & 1) * 2 + ((y >> 1) & 1);
  return (float(v) + 0.5) / 16.0;
}

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  vec4 nd = texelFetch(uNormalDepth, pixel, 0);
  if (nd.a >= GT_BACKGROUND_DEPTH || texelFetch(uAmbient, pixel, 0).a < 0.5) {
    outVisibility = 1.0;  // background and unlit surfaces: open, as the tracer's AOV has them
    return;
  }
  vec3 p = gtViewPosition(gl_FragCoord.xy, nd.a);
  vec3 n = normalize(vec3(nd.x, nd.y, -nd.z));
  vec3 t, b;
  gtFrameAround(n, t, b);  // geometry/frame.glsl, as the tracer's AO frame
  float rotation = gtBayer(pixel);
  float stratum = gtBayer(ivec2(pixel.y + 1, pixel.x + 2));
  int open = 0;
  for (int k = 0; k < uSamples; ++k) {
    // Malley's method on a stratified point: u1 in the k-th stratum, u2 on a golden-ratio walk.
    float u1 = (float(k) + stratum) / float(uSamples);
    float phi = GT_TWO_PI * fract(float(k) * 0.61803399 + rotation);
    float r = sqrt(u1);
    vec3 dir = r * cos(phi) * t + r * sin(phi) * b + sqrt(max(1.0 - u1, 0.0)) * n;
    bool blocked = false;
    for (int s = 0; s < GT_STEPS && !blocked; ++s) {
      vec3 q = p + dir * (uRadius * (float(s) + 1.0 - 0.5 * rotation) / float(GT_STEPS));
      if (!uOrthographic && q.z <= 0.0) break;
      vec2 at = gtProject(q);
      if (any(lessThan(at, vec2(0.0))) || any(greaterThanEqual(at, uViewport))) break;
      float surface = texelFetch(uNormalDepth, ivec2(at), 0).a;
      float behind = q.z - surface;
      blocked = surface < GT_BACKGROUND_DEPTH && behind > uBias && behind < uThickness;
    }
    if (!blocked) ++open;
  }
  outVisibility = float(open) / float(uSamples);
}
