// GlyphSea's SSAO (thesis §3.7, §5.5.1), after Luft et al. 2006, "Image enhancement by unsharp
// masking the depth buffer": the normalised linear depth D (ssao_depth.frag) is blurred with a
// Gaussian whose radius is `uBlurRadius` world units at the pixel's depth, so the kernel shrinks
// with distance and far glyphs contribute less (§3.7); Δ = blur(D) − D is negative where the
// pixel lies behind its surroundings. The occlusion is exaggerated as §5.5.1 does it,
// (s · Δ)² clamped to [0, 1] (of the negative part: only what lies behind is shaded), and the
// pass writes visibility = 1 − occlusion. The blur and the occlusion pass are one shader: the
// blurred depth is needed at the pixel itself only.
//
// Taps: `uSamples` points on a golden-angle spiral filling the kernel's disc (the thesis skips
// pixels of the full-resolution buffer rather than blurring a down-sampled one, §5.5.1), each
// offset by Gaussian noise of up to `uNoise` texels against the sampling artefacts that
// skipping brings (GlyphSea: a Gaussian noise texture, offsets of up to one texel; here a hash
// of the pixel, so every frame is the same).
uniform sampler2D uDepth;        // ssao_depth.frag, linear filtering
uniform sampler2D uNormalDepth;  // linear depth in world units, for the kernel's radius
uniform sampler2D uAmbient;      // a = 1 where AO applies (lit surfaces)
uniform float uBlurRadius;           // world units
uniform float uPixelFootprint;   // world units per pixel at unit distance (or flat, ortho)
uniform float uMaxRadiusPixels;
uniform int uSamples;
uniform float uExaggeration;  // s of §5.5.1
uniform float uNoise;         // texels
out float outVisibility;

const float GT_GOLDEN_ANGLE = 2.39996323;

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  float depth = texelFetch(uNormalDepth, pixel, 0).a;
  if (depth >= GT_BACKGROUND_DEPTH || texelFetch(uAmbient, pixel, 0).a < 0.5) {
    outVisibility = 1.0;  // background and unlit surfaces: open, as the tracer's AOV has them
    return;
  }
  float centre = texelFetch(uDepth, pixel, 0).r;
  float radius = uBlurRadius / (uPixelFootprint * (uOrthographic ? 1.0 : depth));
  radius = clamp(radius, 1.0, uMaxRadiusPixels);
  float sigma = 0.5 * radius;
  float sum = centre, weights = 1.0;
  for (int k = 0; k < uSamples; ++k) {
    float rho = radius * sqrt((float(k) + 0.5) / float(uSamples));
    float phi = float(k) * GT_GOLDEN_ANGLE;
    vec2 offset = rho * vec2(cos(phi), sin(phi));
    // Box–Muller: a Gaussian pair of σ = 0.5 texel, clamped to one texel, times uNoise.
    float u1 = max(gtNoise(pixel, 2 * k), 1e-7);
    float u2 = gtNoise(pixel, 2 * k + 1);
    vec2 gauss = 0.5 * sqrt(-2.0 * log(u1)) * vec2(cos(6.28318531 * u2), sin(6.28318531 * u2));
    offset += uNoise * clamp(gauss, -1.0, 1.0);
    float w = exp(-0.5 * rho * rho / (sigma * sigma));
    sum += w * texture(uDepth, (gl_FragCoord.xy + offset) / uViewport).r;
    weights += w;
  }
  float delta = sum / weights - centre;
  float occlusion = clamp(pow(uExaggeration * max(-delta, 0.0), 2.0), 0.0, 1.0);
  outVisibility = 1.0 - occlusion;
}
