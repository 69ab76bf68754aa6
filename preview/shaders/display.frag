// The window's last pass (preview/window.cpp): the preview's (or the tracer render's) linear,
// premultiplied colour over the background, encoded as sRGB for the window's framebuffer, as
// the tracer's PNG writer encodes it.
in vec2 vUv;
uniform sampler2D uImage;
uniform vec3 uBackground;  // linear
uniform bool uFlipY;       // images stored top row first
out vec4 outColor;
vec3 encodeSrgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
void main() {
  vec4 c = texture(uImage, uFlipY ? vec2(vUv.x, 1.0 - vUv.y) : vUv);
  outColor = vec4(encodeSrgb(c.rgb + (1.0 - c.a) * uBackground), 1.0);
}
