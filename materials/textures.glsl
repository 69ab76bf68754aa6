// GLSL twin of materials/textures.h: the procedural glyph textures as pure functions of a unit
// texture direction n, the glyph's direction v (unit, or zero) and its base colour c (linear
// RGB). Every branch, constant and clamp follows the C++ function of the same name; the GL
// preview (preview/) prepends this file to its glyph fragment shader, and
// tests/test_preview.cpp evaluates both on the same inputs and compares them.
//
// | function         | C++ twin                      | thesis          |
// |------------------|-------------------------------|-----------------|
// | gtDipole         | materials::dipole             | §2.2.4, §5.4.1  |
// | gtCrossMark      | materials::crossMark          | §2.2.5, §5.4.2  |
// | gtConcentricRings| materials::concentricRings    | §2.2.6, §5.4.3  |
// | gtTextureColor   | materials::textureColor       | dispatch        |
//
// Texture kinds, as materials::TextureKind: 0 flat, 1 diffuse, 2 dipole, 3 cross, 4 rings.

const int GT_TEXTURE_FLAT = 0;
const int GT_TEXTURE_DIFFUSE = 1;
const int GT_TEXTURE_DIPOLE = 2;
const int GT_TEXTURE_CROSS = 3;
const int GT_TEXTURE_RINGS = 4;
const int GT_MAX_RINGS = 8;  // materials::kMaxRings
// materials::detail::kPoleProjection: 16 float ulps of a unit projection.
const float GT_POLE_PROJECTION = 16.0 * 1.1920929e-7;

struct GtDipoleParams {
  float exponent;
  float ka;
  float kd;
  float ks;
};

struct GtCrossParams {
  float armAngle;
  float armScale;
  vec3 armLift;
  float spotAngle;
  vec3 spotColor;
};

struct GtRingParams {
  vec2 intervals[GT_MAX_RINGS];  // (lo, hi); hi may be a huge number standing for +inf
  int count;
  vec3 color;
};

// NaN goes to 0, as materials::detail::saturate (x > 0 fails for NaN).
float gtSaturate(float x) { return x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0; }
vec3 gtSaturate(vec3 c) { return vec3(gtSaturate(c.r), gtSaturate(c.g), gtSaturate(c.b)); }
bool gtIsNan(float x) { return !(x == x); }

vec3 gtDipole(GtDipoleParams p, vec3 n, vec3 v, vec3 base) {
  float id = dot(v, n);
  if (dot(v, v) == 0.0 || gtIsNan(id)) return gtSaturate(base);
  float d = clamp(id, -1.0, 1.0);
  float attenuated = pow(abs(d), p.exponent);
  float is = d < 0.0 ? -attenuated : attenuated;
  return gtSaturate(p.ka * base + vec3(p.kd * d + p.ks * is));
}

vec3 gtCrossMark(GtCrossParams p, vec3 n, vec3 v, vec3 tangent, vec3 bitangent, vec3 base) {
  float x = dot(v, n);
  if (dot(v, v) == 0.0 || gtIsNan(x)) return gtSaturate(base);
  if (x > 0.0) {
    float py = abs(dot(n, tangent));
    float pz = abs(dot(n, bitangent));
    vec3 onArm = gtSaturate(p.armScale * base + p.armLift);
    if (max(py, pz) <= GT_POLE_PROJECTION) return onArm;
    float offAxis = atan(min(py, pz), max(py, pz));
    if (offAxis < p.armAngle) return onArm;
    return gtSaturate(base);
  }
  if (p.spotAngle > 0.0 && x < -cos(p.spotAngle)) return gtSaturate(p.spotColor);
  return gtSaturate(base);
}

vec3 gtConcentricRings(GtRingParams p, vec3 n, vec3 v, vec3 base) {
  float x = dot(v, n);
  if (dot(v, v) == 0.0 || gtIsNan(x)) return gtSaturate(base);
  int count = min(p.count, GT_MAX_RINGS);
  for (int i = 0; i < count; ++i) {
    if (x > p.intervals[i].x && x < p.intervals[i].y) return gtSaturate(p.color);
  }
  return gtSaturate(base);
}

vec3 gtTextureColor(int kind, GtDipoleParams dipole, GtCrossParams cross, GtRingParams rings,
                    vec3 n, vec3 v, vec3 tangent, vec3 bitangent, vec3 base) {
  if (kind == GT_TEXTURE_DIPOLE) return gtDipole(dipole, n, v, base);
  if (kind == GT_TEXTURE_CROSS) return gtCrossMark(cross, n, v, tangent, bitangent, base);
  if (kind == GT_TEXTURE_RINGS) return gtConcentricRings(rings, n, v, base);
  return base;  // flat and diffuse: the base colour untouched
}
