// The preview's final colour from the glyph pass's targets and the occlusion term, by the
// tracer's formula (tracer/integrator.h) with the SSAO visibility in place of the ray-traced one:
//   darken:  (ambient × (1 − o) + direct) × attenuation,  o = strength × (1 − visibility)
//   lighten: mix(ambient + direct, white, o) × attenuation   (§5.5.1)
// Unlit surfaces (flat, halos) show their colour × attenuation, as in the tracer.
in vec2 vUv;
uniform sampler2D uAmbient;
uniform sampler2D uDirect;
uniform sampler2D uDepth;
uniform sampler2D uVisibility;
uniform vec4 uBackground;  // linear, premultiplied
uniform float uAoStrength;
uniform bool uAoLighten;
out vec4 outColor;

void main() {
  if (texture(uDepth, vUv).r >= 1.0) {
    outColor = uBackground;
    return;
  }
  vec4 ambient = texture(uAmbient, vUv);
  vec4 direct = texture(uDirect, vUv);
  float o = ambient.a > 0.5 ? uAoStrength * (1.0 - texture(uVisibility, vUv).r) : 0.0;
  vec3 color = uAoLighten ? mix(ambient.rgb + direct.rgb, vec3(1.0), o)
                          : ambient.rgb * (1.0 - o) + direct.rgb;
  outColor = vec4(color * direct.a, 1.0);
}
