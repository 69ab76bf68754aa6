// The hemisphere SSAO's 4 × 4 average (ssao_hemisphere.frag rotates its directions by a 4 × 4
// pattern; the average over one tile of it sees every rotation once), over the lit pixels whose
// depth is within `uDepthTolerance` of this one, so occlusion does not bleed across silhouettes.
uniform sampler2D uRaw;          // the raw visibility
uniform sampler2D uNormalDepth;  // linear depth
uniform sampler2D uAmbient;      // a = 1 where AO applies
uniform float uDepthTolerance;   // world units
out float outVisibility;

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  float depth = texelFetch(uNormalDepth, pixel, 0).a;
  if (depth >= GT_BACKGROUND_DEPTH || texelFetch(uAmbient, pixel, 0).a < 0.5) {
    outVisibility = 1.0;
    return;
  }
  ivec2 last = ivec2(uViewport) - 1;
  float sum = 0.0, count = 0.0;
  for (int dy = -2; dy < 2; ++dy) {
    for (int dx = -2; dx < 2; ++dx) {
      ivec2 q = clamp(pixel + ivec2(dx, dy), ivec2(0), last);
      float d = texelFetch(uNormalDepth, q, 0).a;
      if (abs(d - depth) > uDepthTolerance || texelFetch(uAmbient, q, 0).a < 0.5) continue;
      sum += texelFetch(uRaw, q, 0).r;
      count += 1.0;
    }
  }
  outVisibility = count > 0.0 ? sum / count : texelFetch(uRaw, pixel, 0).r;
}
