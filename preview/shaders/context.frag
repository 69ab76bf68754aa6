// Context surfaces, shaded as tracer::Integrator::shadeContext does without its rays: the
// object's colour × (ambient + light × n·l) for texture = "diffuse" (two-sided: the side the
// viewer sees is lit), the colour as is for "flat"; times §3.6's attenuation. Outputs as
// glyph.frag's (the G-buffer), or, for semi-transparent objects drawn after the composite, the
// blended colour in target 0 (uForward). The program puts depth_cue.glsl before this file.
in vec3 vPosition;
in vec3 vNormal;
in vec3 vColor;
in vec2 vSt;

uniform vec3 uEye;
uniform vec3 uForward;
uniform vec3 uRight;
uniform vec3 uUp;
uniform bool uOrthographic;
uniform float uAmbient;
uniform vec3 uLightDirection;
uniform float uLightIntensity;

uniform int uColorSource;  // 0 vertex colour, 1 scalar image + colormap, 2 RGB image
uniform sampler2D uImage;
uniform vec2 uImageSize;   // texels
uniform sampler2D uColormap;  // 1 × N, linear RGB
uniform float uColormapSize;
uniform vec2 uRange;  // lo, hi
uniform bool uLit;
uniform float uOpacity;
uniform bool uBlended;  // semi-transparent pass: straight to the final colour

layout(location = 0) out vec4 outAmbient;
layout(location = 1) out vec4 outDirect;
layout(location = 2) out vec4 outNormalDepth;


vec3 albedo() {
  vec2 st = clamp(vSt, 0.0, 1.0);
  if (uColorSource == 1) {
    // Corner samples: sample i at s = i / (size − 1); GL's texel i is centred at (i + ½) / size.
    vec2 uv = (st * (uImageSize - 1.0) + 0.5) / uImageSize;
    float value = texture(uImage, uv).r;
    if (!(value == value)) return vColor;  // NaN: the object's colour, as colorAt's fallback
    float x = clamp((value - uRange.x) / (uRange.y - uRange.x), 0.0, 1.0);
    return texture(uColormap, vec2((x * (uColormapSize - 1.0) + 0.5) / uColormapSize, 0.5)).rgb;
  }
  if (uColorSource == 2) return texture(uImage, st).rgb;  // texel-centred, as colorAt
  return vColor;
}

void main() {
  vec3 rd = uOrthographic ? uForward : normalize(vPosition - uEye);
  vec3 n = normalize(vNormal);
  if (dot(n, rd) > 0.0) n = -n;
  vec3 base = albedo();
  vec3 ambient = base;
  vec3 direct = vec3(0.0);
  float lit = 0.0;
  if (uLit) {
    ambient = base * uAmbient;
    direct = base * (uLightIntensity * max(0.0, dot(n, uLightDirection)));
    lit = 1.0;
  }
  float attenuation = gtDepthCue(length(vPosition - uEye));  // depth_cue.glsl
  if (uBlended) {
    outAmbient = vec4((ambient + direct) * attenuation * uOpacity, uOpacity);
    outDirect = vec4(0.0);
    outNormalDepth = vec4(0.0);
    return;
  }
  outAmbient = vec4(ambient, lit);
  outDirect = vec4(direct, attenuation);
  outNormalDepth = vec4(dot(n, uRight), dot(n, uUp), -dot(n, uForward), dot(vPosition - uEye, uForward));
}
