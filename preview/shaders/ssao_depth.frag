// The thesis SSAO's depth buffer (§3.7, §5.5.1): the linear depth along the view axis mapped to
// [0, 1] between the occlusion pass's near and far planes and clamped to them, as a depth buffer
// drawn with those planes would hold it; the background is 1 (far). Linearly filtered, so the
// noise-offset taps of ssao_thesis.frag interpolate between texels (§5.5.1).
uniform sampler2D uNormalDepth;  // the glyph pass's view-space normal and linear depth
uniform vec2 uNearFar;
out float outDepth;

void main() {
  float d = texelFetch(uNormalDepth, ivec2(gl_FragCoord.xy), 0).a;
  outDepth = d >= GT_BACKGROUND_DEPTH
                 ? 1.0
                 : clamp((d - uNearFar.x) / (uNearFar.y - uNearFar.x), 0.0, 1.0);
}
