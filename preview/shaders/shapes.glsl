// GLSL twins of the glyph shapes of geometry/*.h, for the preview's ray-cast impostors: each
// shape's nearest crossing of a ray, its outward normal and its texture direction
// (geometry/texture_direction.h), in world space, in the same distance-to-centre forms as the
// C++ so that tiny glyphs far away keep their precision.
//
// | shape (uShape) | C++ twin                | here                          |
// |----------------|-------------------------|-------------------------------|
// | 0 sphere       | geometry/sphere.h       | gtSphere                      |
// | 1 ellipsoid    | geometry/ellipsoid.h    | gtEllipsoid                   |
// | 2 comet        | geometry/comet.h        | gtComet                       |
// | 3 arrow        | geometry/arrow.h        | gtArrow                       |
// | 4 triglyph     | geometry/triglyph.h     | gtTriglyph                    |
// | 5 square       | geometry/square.h       | gtSquare                      |
// | 6 twig         | geometry/twig.h         | gtTwig                        |
//
// The numbering is scene::GlyphShape's (preview/glyph_program.cpp asserts it).

const int GT_SHAPE_SPHERE = 0;
const int GT_SHAPE_ELLIPSOID = 1;
const int GT_SHAPE_COMET = 2;
const int GT_SHAPE_ARROW = 3;
const int GT_SHAPE_TRIGLYPH = 4;
const int GT_SHAPE_SQUARE = 5;
const int GT_SHAPE_TWIG = 6;

// tracer::GlyphGeometryParams, as uniforms.
uniform float uEllipsoidRatio;
uniform float uCometHeadRatio;
uniform float uArrowShaftRatio;
uniform float uArrowHeadLengthRatio;
uniform float uArrowHeadRadiusRatio;
uniform bool uArrowBaseAtCentre;
uniform float uTriglyphRadiusRatio;
uniform float uTriglyphTaper;
uniform float uTwigLengthScale;
uniform float uTwigRadiusRatio;

struct GtHit {
  float t;
  vec3 normal;      // outward unit normal
  vec3 texDir;      // the texture direction at the hit
  float edge;       // distance to the nearest face edge / size (triglyphs), else 1e30
};

// The nearest root of |o + t d|² = r² in (tMin, tMax), d unit: geometry::sphereCrossings.
bool gtSphereRoot(vec3 o, vec3 d, float r, float tMin, float tMax, out float t) {
  float r2 = r * r;
  float b = dot(o, d);
  vec3 closest = o - b * d;
  float disc = r2 - dot(closest, closest);
  if (disc < 0.0) return false;
  float c = dot(o, o) - r2;
  float q = -b - (b >= 0.0 ? sqrt(disc) : -sqrt(disc));
  float t0 = q != 0.0 ? c / q : 0.0;
  float t1 = q;
  if (t0 > t1) {
    float s = t0;
    t0 = t1;
    t1 = s;
  }
  if (t0 > tMin && t0 < tMax) {
    t = t0;
    return true;
  }
  if (t1 > tMin && t1 < tMax) {
    t = t1;
    return true;
  }
  return false;
}

bool gtSphere(vec3 c, float r, vec3 ro, vec3 rd, float tMin, out GtHit hit) {
  if (!(r > 0.0)) return false;
  float t;
  if (!gtSphereRoot(ro - c, rd, r, tMin, 1e30, t)) return false;
  hit.t = t;
  hit.normal = normalize(ro + t * rd - c);
  hit.texDir = hit.normal;
  hit.edge = 1e30;
  return true;
}

// geometry::Ellipsoid: a spheroid, `major` along `axis` (unit, or zero for a sphere of
// `minor`), mapped to the unit sphere by M v = a (a·v)/A + (v − a (a·v))/B.
vec3 gtToUnit(vec3 v, vec3 axis, float major, float minor) {
  float along = dot(v, axis);
  return axis * (along / major) + (v - along * axis) / minor;
}

bool gtEllipsoid(vec3 c, vec3 axis, float major, float minor, vec3 ro, vec3 rd, float tMin,
                 out GtHit hit) {
  if (dot(axis, axis) == 0.0) {
    axis = vec3(0.0, 0.0, 1.0);
    major = minor;
  }
  if (!(major > 0.0 && minor > 0.0)) return false;
  vec3 o = gtToUnit(ro - c, axis, major, minor);
  vec3 d = gtToUnit(rd, axis, major, minor);
  float dd = dot(d, d);
  if (!(dd > 0.0)) return false;
  float invLen = inversesqrt(dd);
  float t;
  if (!gtSphereRoot(o, d * invLen, 1.0, tMin / invLen, 1e30, t)) return false;
  hit.t = t * invLen;
  vec3 rel = ro + hit.t * rd - c;
  float along = dot(rel, axis);
  vec3 across = rel - along * axis;
  hit.normal = normalize(axis * (along / (major * major)) + across / (minor * minor));
  hit.texDir = hit.normal;
  hit.edge = 1e30;
  return true;
}

// The radius of a ball about the glyph's centre that holds the whole glyph, for its billboard.
float gtBoundingRadius(int shape, float size, float magnitude) {
  if (shape == GT_SHAPE_TWIG) {
    return 0.5 * uTwigLengthScale * magnitude + size * uTwigRadiusRatio;
  }
  if (shape == GT_SHAPE_ARROW) {
    float r = max(uArrowShaftRatio, uArrowHeadRadiusRatio);
    float reach = uArrowBaseAtCentre ? 2.0 : 1.0;
    return size * sqrt(reach * reach + r * r);
  }
  if (shape == GT_SHAPE_TRIGLYPH) {
    float across = uTriglyphRadiusRatio * max(1.0, uTriglyphTaper);
    return size * sqrt(1.0 + across * across);
  }
  if (shape == GT_SHAPE_SQUARE) return size * 1.41421356;
  return size;  // sphere, ellipsoid, comet: within the major radius
}

// The nearest crossing of glyph (c, v, size, magnitude), scaled by `scale` (halos: > 1), after
// tMin. Shapes without a GLSL twin yet draw as their bounding sphere's inscribed sphere.
bool gtIntersectGlyph(int shape, vec3 c, vec3 v, float size, float magnitude, float scale,
                      vec3 ro, vec3 rd, float tMin, out GtHit hit) {
  float s = scale * size;
  if (shape == GT_SHAPE_ELLIPSOID) {
    return gtEllipsoid(c, v, s, s * uEllipsoidRatio, ro, rd, tMin, hit);
  }
  return gtSphere(c, s, ro, rd, tMin, hit);
}
