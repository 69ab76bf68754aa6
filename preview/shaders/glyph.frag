// The glyph impostor: the ray of this pixel (the tracer's camera model, tracer/camera.cpp),
// intersected with the glyph's analytic shape (shapes.glsl), shaded by the tracer's formula
// without its ray-traced terms (tracer/integrator.cpp): the texture (materials/textures.glsl)
// × (ambient + light × n·l), with the ambient part kept apart so that SSAO can scale it later.
//
// Outputs (preview/preview_renderer.cpp composites them):
//   0 ambient part (rgb), and 1 where AO applies (lit surfaces), 0 where it does not
//   1 direct part (rgb), and the §3.6 attenuation factor
//   2 view-space normal facing the viewer (rgb), linear depth along the view axis (a)
flat in vec3 vCenter;
flat in vec3 vDirection;
flat in float vMagnitude;
flat in float vSize;
flat in vec4 vColor;
flat in float vHaloScale;
flat in uint vInstance;

// A partly opaque glyph covers a fraction `opacity` of the samples, chosen by a hash of
// (sample position, glyph), the GPU twin of the tracer's transparency coin: with supersampling
// the pixel's average tends to the blend, and depth testing and SSAO keep working (screen-door
// transparency; docs/preview.md).
uint gtHash(uint x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

uniform vec2 uViewport;  // pixels
uniform vec3 uEye;
uniform vec3 uForward;
uniform vec3 uRight;
uniform vec3 uUp;
uniform float uHalfHeight;  // tan(fov / 2), or half the view height (orthographic)
uniform bool uOrthographic;
uniform mat4 uWorldToClip;
uniform int uShape;

uniform int uTexture;
uniform GtDipoleParams uDipole;
uniform GtCrossParams uCross;
uniform GtRingParams uRings;
uniform float uAmbient;
uniform vec3 uLightDirection;
uniform float uLightIntensity;
uniform bool uFlatGlyphs;
uniform int uCelBands;
uniform float uEdgeWidth;
uniform bool uHalo;
uniform bool uSoftHalo;
uniform vec3 uHaloColor;

layout(location = 0) out vec4 outAmbient;
layout(location = 1) out vec4 outDirect;
layout(location = 2) out vec4 outNormalDepth;

void main() {
  // The tracer's Camera::generateRay at this pixel (gl_FragCoord's y runs up, the image's down).
  vec2 ndc = 2.0 * gl_FragCoord.xy / uViewport - 1.0;
  float aspect = uViewport.x / uViewport.y;
  vec3 offset = uRight * (ndc.x * uHalfHeight * aspect) + uUp * (ndc.y * uHalfHeight);
  vec3 ro = uOrthographic ? uEye + offset : uEye;
  vec3 rd = uOrthographic ? uForward : normalize(uForward + offset);

  GtHit hit;
  bool onGlyph = gtIntersectGlyph(uShape, vCenter, vDirection, vSize, vMagnitude, 1.0, ro, rd,
                                  0.0, hit);
  bool onHalo = false;
  if (!onGlyph) {
    if (!uHalo || !gtIntersectGlyph(uShape, vCenter, vDirection, vSize, vMagnitude, vHaloScale,
                                    ro, rd, 0.0, hit)) {
      discard;
    }
    onHalo = true;
  }
  if (vColor.a < 1.0) {
    uvec2 pixel = uvec2(gl_FragCoord.xy);
    uint h = gtHash(pixel.x ^ gtHash(pixel.y ^ gtHash(vInstance)));
    if (float(h >> 8) * (1.0 / 16777216.0) >= vColor.a) discard;
  }
  vec3 p = ro + hit.t * rd;
  vec3 n = dot(hit.normal, rd) > 0.0 ? -hit.normal : hit.normal;
  vec3 base = vColor.rgb;
  vec3 ambient = vec3(0.0);
  vec3 direct = vec3(0.0);
  float lit = 0.0;
  if (onHalo) {
    if (uSoftHalo) {
      // The tracer's soft halo (tracer/integrator.cpp): smoothstep of the depth into the band.
      float depth = gtHaloDepth(uShape, vCenter, vDirection, vSize, vMagnitude, vHaloScale, ro, rd);
      float blend = depth * depth * (3.0 - 2.0 * depth);
      ambient = mix(base, uHaloColor, blend);
    } else {
      ambient = uHaloColor;
    }
  } else if (uFlatGlyphs) {
    ambient = base;
  } else if (uEdgeWidth > 0.0 && hit.edge < uEdgeWidth) {
    ambient = vec3(0.0);
  } else {
    vec3 tangent = vec3(0.0), bitangent = vec3(0.0);
    if (dot(vDirection, vDirection) > 0.0) gtFrameAround(vDirection, tangent, bitangent);
    vec3 textured = gtTextureColor(uTexture, uDipole, uCross, uRings, hit.texDir, vDirection,
                                   tangent, bitangent, base);
    if (uTexture == GT_TEXTURE_FLAT) {
      ambient = textured;
    } else {
      float nDotL = max(0.0, dot(n, uLightDirection));
      if (uCelBands > 0) nDotL = floor(nDotL * float(uCelBands)) / float(uCelBands);
      ambient = textured * uAmbient;
      direct = textured * (uLightIntensity * nDotL);
      lit = 1.0;
    }
  }
  float attenuation = onHalo ? 1.0 : gtDepthCue(length(p - uEye));  // depth_cue.glsl
  outAmbient = vec4(ambient, lit);
  outDirect = vec4(direct, attenuation);
  vec3 viewNormal = vec3(dot(n, uRight), dot(n, uUp), -dot(n, uForward));
  outNormalDepth = vec4(viewNormal, dot(p - uEye, uForward));
  vec4 clip = uWorldToClip * vec4(p, 1.0);
  gl_FragDepth = clamp(0.5 * (clip.z / clip.w) + 0.5, 0.0, 1.0);
}
