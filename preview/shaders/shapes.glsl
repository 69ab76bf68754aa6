// GLSL twins of the glyph shapes of geometry/*.h, for the preview's ray-cast impostors: each
// shape's nearest crossing of a ray after tMin, its outward normal and its texture direction
// (geometry/texture_direction.h), in world space, in the same distance-to-centre forms as the
// C++ so that tiny glyphs far away keep their precision. Each shape is built from a glyph as
// tracer/embree_scene.cpp's *Traits::make builds it (the same parameters, the same scale for
// halos), and every branch, clamp and degenerate case follows the C++ of the same name.
//
// | shape (uShape) | C++ twin             | here        | texture direction              |
// |----------------|----------------------|-------------|--------------------------------|
// | 0 sphere       | geometry/sphere.h    | gtSphere    | the normal                     |
// | 1 ellipsoid    | geometry/ellipsoid.h | gtEllipsoid | the normal                     |
// | 2 comet        | geometry/comet.h     | gtComet     | the normal                     |
// | 3 arrow        | geometry/arrow.h     | gtArrowHit  | axial, about its middle        |
// | 4 triglyph     | geometry/triglyph.h  | gtTriglyph  | axial, about the centre        |
// | 5 square       | geometry/square.h    | gtSquare    | the normal (never textured)    |
// | 6 twig         | geometry/twig.h      | gtTwig      | axial, about the tube's middle |
//
// Triglyphs also give GtHit.edge, Triglyph::EdgeDistance (glyph.frag draws the cel-shaded
// outline from it). tests/test_preview.cpp runs each of these against the tracer's kernels.
//
// The numbering is scene::GlyphShape's (preview/preview_renderer.cpp asserts it). The program
// puts geometry/frame.glsl (gtFrameAround) before this file.
//
// Infinity: the C++ uses ±inf for unbounded intervals; here GT_INF, a finite stand-in far
// beyond any distance a scene has, so that no driver's handling of inf arithmetic matters.

const int GT_SHAPE_SPHERE = 0;
const int GT_SHAPE_ELLIPSOID = 1;
const int GT_SHAPE_COMET = 2;
const int GT_SHAPE_ARROW = 3;
const int GT_SHAPE_TRIGLYPH = 4;
const int GT_SHAPE_SQUARE = 5;
const int GT_SHAPE_TWIG = 6;

const float GT_INF = 3.0e38;
const float GT_NO_EDGE = 1e30;  // GtHit.edge of shapes without edges
// geometry::kPoleBand (texture_direction.h).
const float GT_POLE_BAND = 1e-5;

// frame::GlyphGeometryParams, as uniforms.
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
// Squares face the camera (GlyphGeometryParams::squaresFaceDirection, eye, towardsViewer,
// cameraUp): towards uSquareEye (perspective) or along uSquareTowardsViewer (orthographic),
// with edges along the camera's up.
uniform bool uSquareFacesDirection;
uniform vec3 uSquareEye;
uniform vec3 uSquareTowardsViewer;
uniform vec3 uSquareCameraUp;

struct GtHit {
  float t;
  vec3 normal;      // outward unit normal
  vec3 texDir;      // the texture direction at the hit
  float edge;       // distance to the nearest face edge / size (triglyphs), else GT_NO_EDGE
};

// std::copysign: the magnitude of x with the sign bit of s (−0 counts as negative).
float gtCopysign(float x, float s) {
  return (floatBitsToUint(s) & 0x80000000u) != 0u ? -abs(x) : abs(x);
}

// geometry::axialTextureDirection.
vec3 gtAxialTextureDirection(vec3 fromMiddle, vec3 axis, float halfExtent) {
  float along = dot(fromMiddle, axis);
  float t = clamp(along / halfExtent, -1.0, 1.0);
  if (abs(t) >= 1.0 - GT_POLE_BAND) return t < 0.0 ? -axis : axis;
  vec3 across = fromMiddle - along * axis;
  across -= dot(across, axis) * axis;
  float r2 = dot(across, across);
  if (!(r2 > 0.0) || !(halfExtent > 0.0)) return t < 0.0 ? -axis : axis;
  return t * axis + (sqrt(max(0.0, 1.0 - t * t)) / sqrt(r2)) * across;
}

// geometry::sphereCrossings with an unbounded range: the roots of |o + t d|² = r², d unit,
// nearest first; false where the line misses. Both roots are equal for a tangent touch, which
// sphereCrossings reports as one crossing and a comet or twig piece does not count as a chord.
bool gtSphereRoots(vec3 o, vec3 d, float r, out float t0, out float t1) {
  t0 = 0.0;
  t1 = 0.0;
  float r2 = r * r;
  float b = dot(o, d);
  vec3 closest = o - b * d;
  float disc = r2 - dot(closest, closest);
  if (disc < 0.0) return false;
  float c = dot(o, o) - r2;
  float q = -b - gtCopysign(sqrt(disc), b);
  t0 = q != 0.0 ? c / q : 0.0;
  t1 = q;
  if (t0 > t1) {
    float s = t0;
    t0 = t1;
    t1 = s;
  }
  return true;
}

// geometry::unitSphereCrossings with an unbounded range: |o + t d|² = 1, d of any length.
bool gtUnitSphereRoots(vec3 o, vec3 d, out float t0, out float t1) {
  t0 = 0.0;
  t1 = 0.0;
  float dd = dot(d, d);
  if (!(dd > 0.0)) return false;
  float invLen = 1.0 / sqrt(dd);
  vec3 dn = d * invLen;
  float b = dot(o, dn);
  vec3 closest = o - b * dn;
  float disc = 1.0 - dot(closest, closest);
  if (disc < 0.0) return false;
  float c = dot(o, o) - 1.0;
  float q = -b - gtCopysign(sqrt(disc), b);
  t0 = q != 0.0 ? c / q : 0.0;
  t1 = q;
  if (t0 > t1) {
    float s = t0;
    t0 = t1;
    t1 = s;
  }
  t0 *= invLen;
  t1 *= invLen;
  return true;
}

// The first crossing after tMin of sorted roots t0 ≤ t1: Crossings' first entry (a double
// root counts once).
bool gtFirstAfter(float t0, float t1, float tMin, out float t) {
  t = t0;
  if (t0 > tMin && t0 < GT_INF) return true;
  t = t1;
  return t1 > tMin && t1 < GT_INF && t1 != t0;
}

// --- sphere (geometry::Sphere)

bool gtSphere(vec3 c, float r, vec3 ro, vec3 rd, float tMin, out GtHit hit) {
  hit = GtHit(0.0, vec3(0.0), vec3(0.0), GT_NO_EDGE);
  if (!(r > 0.0)) return false;
  float t0, t1, t;
  if (!gtSphereRoots(ro - c, rd, r, t0, t1) || !gtFirstAfter(t0, t1, tMin, t)) return false;
  hit.t = t;
  hit.normal = normalize(ro + t * rd - c);
  hit.texDir = hit.normal;
  return true;
}

// --- ellipsoid (geometry::Ellipsoid): a spheroid, `major` along `axis` (unit, or zero for a
// sphere of `minor`), mapped to the unit sphere by M v = a (a·v)/A + (v − a (a·v))/B.

vec3 gtToUnit(vec3 v, vec3 axis, float major, float minor) {
  float along = dot(v, axis);
  return axis * (along / major) + (v - along * axis) / minor;
}

bool gtEllipsoid(vec3 c, vec3 axis, float major, float minor, vec3 ro, vec3 rd, float tMin,
                 out GtHit hit) {
  hit = GtHit(0.0, vec3(0.0), vec3(0.0), GT_NO_EDGE);
  if (dot(axis, axis) == 0.0) {
    axis = vec3(0.0, 0.0, 1.0);
    major = minor;
  }
  if (!(major > 0.0 && minor > 0.0)) return false;
  float t0, t1, t;
  if (!gtUnitSphereRoots(gtToUnit(ro - c, axis, major, minor), gtToUnit(rd, axis, major, minor),
                         t0, t1) ||
      !gtFirstAfter(t0, t1, tMin, t)) {
    return false;
  }
  hit.t = t;
  vec3 rel = ro + t * rd - c;
  float along = dot(rel, axis);
  vec3 across = rel - along * axis;
  hit.normal = normalize(axis * (along / (major * major)) + across / (minor * minor));
  hit.texDir = hit.normal;
  return true;
}

// --- comet (geometry::Comet): a hemisphere head of radius R = size·ratio on the +a side of the
// join plane at c + (size − R)·a, a half-spheroid tail (L = 2·size − R along −a, R across) on
// the other side.

bool gtComet(vec3 c, vec3 axis, float size, float headRatio, vec3 ro, vec3 rd, float tMin,
             out GtHit hit) {
  hit = GtHit(0.0, vec3(0.0), vec3(0.0), GT_NO_EDGE);
  float ratio = min(headRatio, 1.0);
  float radius = (size > 0.0 && ratio > 0.0) ? size * ratio : 0.0;
  float tail = 2.0 * size - radius;
  float joinOffset = size - radius;
  if (dot(axis, axis) == 0.0) {
    axis = vec3(0.0, 0.0, 1.0);
    tail = radius;
    joinOffset = 0.0;
  }
  if (!(radius > 0.0)) return false;
  vec3 o = (ro - c) - joinOffset * axis;
  float start = GT_INF, end = -GT_INF;
  float h0, h1;
  // A piece counts only as a chord (Crossings of two entries).
  if (gtSphereRoots(o, rd, radius, h0, h1) && h0 != h1) {
    start = h0;
    end = h1;
  }
  float lo, hi;
  if (tail > radius &&
      gtUnitSphereRoots(gtToUnit(o, axis, tail, radius), gtToUnit(rd, axis, tail, radius), lo,
                        hi) &&
      lo != hi) {
    // Keep the part of the spheroid chord on the tail side (along ≤ 0) of the join plane.
    float along = dot(o, axis);
    float rate = dot(rd, axis);
    if (rate != 0.0) {
      float plane = -along / rate;
      if (rate > 0.0) hi = min(hi, plane);
      if (rate < 0.0) lo = max(lo, plane);
    } else if (along > 0.0) {
      hi = lo - 1.0;
    }
    if (lo < hi) {
      start = min(start, lo);
      end = max(end, hi);
    }
  }
  if (!(start < end)) return false;
  float t;
  if (start > tMin && start < GT_INF) {
    t = start;
  } else if (end > tMin && end < GT_INF) {
    t = end;
  } else {
    return false;
  }
  hit.t = t;
  vec3 rel = (ro + t * rd - c) - joinOffset * axis;
  float along = dot(rel, axis);
  if (along >= 0.0) {
    hit.normal = normalize(rel);
  } else {
    vec3 across = rel - along * axis;
    hit.normal = normalize(axis * (along / (tail * tail)) + across / (radius * radius));
  }
  hit.texDir = hit.normal;
  return true;
}

// --- arrow (geometry::Arrow): a cylinder shaft from the base disc, a cone head from the
// annulus at joinAt to the apex at `length`, all along the axis from the shaft's base at
// c + baseOffset·a. Intervals are vec2(lo, hi); empty unless lo < hi.

const vec2 GT_EVERYWHERE = vec2(-GT_INF, GT_INF);
const vec2 GT_NOWHERE = vec2(GT_INF, -GT_INF);

bool gtEmpty(vec2 i) { return !(i.x < i.y); }
vec2 gtMeet(vec2 a, vec2 b) { return vec2(max(a.x, b.x), min(a.y, b.y)); }

// Where lo ≤ ox + t·dx ≤ hi.
vec2 gtSlab(float ox, float dx, float lo, float hi) {
  if (dx == 0.0) return (ox >= lo && ox <= hi) ? GT_EVERYWHERE : GT_NOWHERE;
  float a = (lo - ox) / dx;
  float b = (hi - ox) / dx;
  return vec2(min(a, b), max(a, b));
}

// Where y0 + t·dy ≥ 0: Arrow's slab(y0, dy, 0, +inf), without inf arithmetic.
vec2 gtHalfLine(float y0, float dy) {
  if (dy == 0.0) return y0 >= 0.0 ? GT_EVERYWHERE : GT_NOWHERE;
  float a = -y0 / dy;
  return dy > 0.0 ? vec2(a, GT_INF) : vec2(-GT_INF, a);
}

struct GtArrow {
  vec3 center, axis;
  float length, shaftRadius, headLength, headRadius, joinAt, baseOffset;
};

GtArrow gtMakeArrow(vec3 c, vec3 axis, float size) {
  GtArrow a;
  a.center = c;
  a.axis = axis;
  bool valid = size > 0.0 && uArrowShaftRatio > 0.0 && dot(axis, axis) > 0.0;
  a.length = valid ? 2.0 * size : 0.0;
  a.shaftRadius = valid ? size * uArrowShaftRatio : 0.0;
  a.headLength = clamp(size * uArrowHeadLengthRatio, 0.0, a.length);
  a.headRadius = max(size * uArrowHeadRadiusRatio, a.shaftRadius);
  a.joinAt = a.length - a.headLength;
  a.baseOffset = uArrowBaseAtCentre ? 0.0 : -size;
  if (!valid) a.axis = vec3(0.0, 0.0, 1.0);
  return a;
}

// Where |qo + t·qd| ≤ k·y, y = y0 + t·dy ≥ 0 the distance behind the apex (Arrow::cone).
vec2 gtArrowCone(GtArrow a, vec3 qo, vec3 qd, float y0, float dy) {
  if (!(a.headLength > 0.0)) return GT_NOWHERE;
  float k = a.headRadius / a.headLength;
  float k2 = k * k;
  float A = dot(qd, qd) - k2 * dy * dy;
  float B = dot(qo, qd) - k2 * y0 * dy;
  float C = dot(qo, qo) - k2 * y0 * y0;
  vec2 behind = gtHalfLine(y0, dy);
  if (A == 0.0) {
    if (B == 0.0) return C <= 0.0 ? behind : GT_NOWHERE;
    float root = -C / (2.0 * B);
    return gtMeet(behind, B > 0.0 ? vec2(-GT_INF, root) : vec2(root, GT_INF));
  }
  float disc = B * B - A * C;
  if (disc < 0.0) return GT_NOWHERE;
  float q = -(B + gtCopysign(sqrt(disc), B));
  float t0 = q / A;
  float t1 = q != 0.0 ? C / q : 0.0;
  if (t0 > t1) {
    float s = t0;
    t0 = t1;
    t1 = s;
  }
  if (A > 0.0) return gtMeet(behind, vec2(t0, t1));
  return gtMeet(behind, dy > 0.0 ? vec2(t1, GT_INF) : vec2(-GT_INF, t0));
}

// Arrow::patchDistance.
float gtPatchDistance(float x, float r, float x0, float r0, float x1, float r1) {
  float ex = x1 - x0, er = r1 - r0;
  float len2 = ex * ex + er * er;
  float s = len2 > 0.0 ? clamp(((x - x0) * ex + (r - r0) * er) / len2, 0.0, 1.0) : 0.0;
  return length(vec2(x - (x0 + s * ex), r - (r0 + s * er)));
}

void gtOffer(float t, float shift, float tMin, inout float best) {
  float value = t + shift;
  if (value > tMin && value < best) best = value;
}

bool gtArrowHit(vec3 c, vec3 axis, float size, vec3 ro, vec3 rd, float tMin, out GtHit hit) {
  hit = GtHit(0.0, vec3(0.0), vec3(0.0), GT_NO_EDGE);
  GtArrow a = gtMakeArrow(c, axis, size);
  if (!(a.length > 0.0)) return false;
  // Arrow::lineOf: the ray moved to its point nearest the centre, in the arrow's frame.
  vec3 rel = ro - c;
  float shift = -dot(rel, rd);
  vec3 o = (rel + shift * rd) - a.baseOffset * a.axis;
  float ox = dot(o, a.axis);
  float dx = dot(rd, a.axis);
  vec3 qo = o - ox * a.axis;
  vec3 qd = rd - dx * a.axis;
  float qq = dot(qd, qd);
  float closest2;
  if (qq == 0.0) {
    closest2 = dot(qo, qo);
  } else {
    vec3 closest = qo + (-dot(qo, qd) / qq) * qd;
    closest2 = dot(closest, closest);
  }
  if (closest2 > a.headRadius * a.headRadius) return false;
  // Arrow::cylinder, met with the shaft's slab; the cone met with the head's.
  vec2 cylinder;
  float r2 = a.shaftRadius * a.shaftRadius;
  if (qq == 0.0) {
    cylinder = closest2 <= r2 ? GT_EVERYWHERE : GT_NOWHERE;
  } else {
    float disc = r2 - closest2;
    if (disc < 0.0) {
      cylinder = GT_NOWHERE;
    } else {
      float tc = -dot(qo, qd) / qq;
      float half_ = sqrt(disc / qq);
      cylinder = vec2(tc - half_, tc + half_);
    }
  }
  vec2 shaft = gtMeet(gtSlab(ox, dx, 0.0, a.joinAt), cylinder);
  vec2 head = gtMeet(gtSlab(ox, dx, a.joinAt, a.length),
                     gtArrowCone(a, qo, qd, a.length - ox, -dx));
  // Arrow::merge: one interval where they overlap, else both; the nearest end after tMin.
  float best = GT_INF;
  bool shaftEmpty = gtEmpty(shaft), headEmpty = gtEmpty(head);
  if (!shaftEmpty && !headEmpty) {
    vec2 first = shaft, second = head;
    if (second.x < first.x) {
      first = head;
      second = shaft;
    }
    if (second.x <= first.y) {
      gtOffer(first.x, shift, tMin, best);
      gtOffer(max(first.y, second.y), shift, tMin, best);
    } else {
      gtOffer(first.x, shift, tMin, best);
      gtOffer(first.y, shift, tMin, best);
      gtOffer(second.x, shift, tMin, best);
      gtOffer(second.y, shift, tMin, best);
    }
  } else if (!shaftEmpty) {
    gtOffer(shaft.x, shift, tMin, best);
    gtOffer(shaft.y, shift, tMin, best);
  } else if (!headEmpty) {
    gtOffer(head.x, shift, tMin, best);
    gtOffer(head.y, shift, tMin, best);
  }
  if (!(best < GT_INF)) return false;
  hit.t = best;
  // Arrow::Normal by Arrow::PartAt: the patch nearest p in the (along, radial) half-plane.
  vec3 p = ro + best * rd;
  vec3 lo = (p - a.center) - a.baseOffset * a.axis;
  float x = dot(lo, a.axis);
  vec3 across = lo - x * a.axis;
  float r = length(across);
  float discD = gtPatchDistance(x, r, 0.0, 0.0, 0.0, a.shaftRadius);
  float sideD = gtPatchDistance(x, r, 0.0, a.shaftRadius, a.joinAt, a.shaftRadius);
  float annulusD = gtPatchDistance(x, r, a.joinAt, a.shaftRadius, a.joinAt, a.headRadius);
  float coneD = gtPatchDistance(x, r, a.joinAt, a.headRadius, a.length, 0.0);
  float nearest = min(min(discD, sideD), min(annulusD, coneD));
  vec3 radial = r > 0.0 ? across / r : vec3(0.0);
  if (nearest == sideD) {
    hit.normal = r > 0.0 ? radial : -a.axis;
  } else if (nearest == coneD) {
    hit.normal = normalize(radial * a.headLength + a.axis * a.headRadius);
  } else {
    hit.normal = -a.axis;  // base disc or annulus: both face the tail
  }
  // Arrow::TextureDirection: axial about the middle of the length.
  float halfLength = 0.5 * a.length;
  hit.texDir = gtAxialTextureDirection((p - a.center) - (a.baseOffset + halfLength) * a.axis,
                                       a.axis, halfLength);
  return true;
}

// --- triglyph (geometry::Triglyph): the convex polytope of five planes n·(p − c) ≤ h.

// Triglyph::segmentDistance.
float gtSegmentDistance(vec3 p, vec3 a, vec3 b) {
  vec3 e = b - a;
  float len2 = dot(e, e);
  float s = len2 > 0.0 ? clamp(dot(p - a, e) / len2, 0.0, 1.0) : 0.0;
  return length(p - (a + s * e));
}

bool gtTriglyph(vec3 c, vec3 axis, float size, vec3 ro, vec3 rd, float tMin, out GtHit hit) {
  hit = GtHit(0.0, vec3(0.0), vec3(0.0), GT_NO_EDGE);
  float ratio = uTriglyphRadiusRatio, taper = uTriglyphTaper;
  float product = size * ratio * taper;
  if (!(size > 0.0 && ratio > 0.0 && taper > 0.0 && dot(axis, axis) > 0.0) || isinf(product) ||
      isnan(product)) {
    return false;
  }
  vec3 tangent, bitangent;
  gtFrameAround(axis, tangent, bitangent);
  float r0 = size * ratio;
  float r1 = r0 * taper;
  const float kHalfRoot3 = 0.866025403784438647;
  vec3 u[3];
  u[0] = tangent;
  u[1] = -0.5 * tangent + kHalfRoot3 * bitangent;
  u[2] = -0.5 * tangent - kHalfRoot3 * bitangent;
  vec3 vertices[6];
  for (int k = 0; k < 3; ++k) {
    vertices[k] = -size * axis + r0 * u[k];
    vertices[3 + k] = size * axis + r1 * u[k];
  }
  vec3 normals[5];
  float offsets[5];
  normals[0] = -axis;
  offsets[0] = size;
  normals[1] = axis;
  offsets[1] = size;
  float tilt = ratio * (1.0 - taper) / 4.0;
  float norm = sqrt(1.0 + tilt * tilt);
  float sideOffset = size * (ratio * (1.0 + taper) / 4.0) / norm;
  normals[2] = normalize(-u[2] + tilt * axis);
  normals[3] = normalize(-u[0] + tilt * axis);
  normals[4] = normalize(-u[1] + tilt * axis);
  offsets[2] = sideOffset;
  offsets[3] = sideOffset;
  offsets[4] = sideOffset;

  // Triglyph::Intersect: the line clipped against the five half-spaces.
  vec3 rel = ro - c;
  float shift = -dot(rel, rd);
  vec3 o = rel + shift * rd;
  float enter = -GT_INF, exit = GT_INF;
  for (int i = 0; i < 5; ++i) {
    float rate = dot(normals[i], rd);
    float room = offsets[i] - dot(normals[i], o);
    if (rate == 0.0) {
      if (room < 0.0) return false;
      continue;
    }
    float t = room / rate;
    if (rate < 0.0) {
      enter = max(enter, t);
    } else {
      exit = min(exit, t);
    }
  }
  if (!(enter < exit)) return false;
  float t;
  if (!gtFirstAfter(enter + shift, exit + shift, tMin, t)) return false;
  hit.t = t;
  vec3 q = ro + t * rd - c;
  // Triglyph::FaceAt: the plane with the largest signed distance.
  int face = 0;
  float bestDistance = -GT_INF;
  for (int i = 0; i < 5; ++i) {
    float distance = dot(normals[i], q) - offsets[i];
    if (distance > bestDistance) {
      bestDistance = distance;
      face = i;
    }
  }
  hit.normal = normals[face];
  // Triglyph::EdgeDistance: to the nearest edge of that face, over the size.
  float edge = GT_INF;
  if (face < 2) {
    int first = face == 0 ? 0 : 3;
    for (int k = 0; k < 3; ++k) {
      edge = min(edge, gtSegmentDistance(q, vertices[first + k], vertices[first + (k + 1) % 3]));
    }
  } else {
    int k = face - 2, next = (k + 1) % 3;
    edge = min(edge, gtSegmentDistance(q, vertices[k], vertices[next]));
    edge = min(edge, gtSegmentDistance(q, vertices[3 + k], vertices[3 + next]));
    edge = min(edge, gtSegmentDistance(q, vertices[k], vertices[3 + k]));
    edge = min(edge, gtSegmentDistance(q, vertices[next], vertices[3 + next]));
  }
  hit.edge = edge / size;
  hit.texDir = gtAxialTextureDirection(q, axis, size);
  return true;
}

// --- square (geometry::Square): a two-sided planar square of half-width `size` facing the
// viewer, edges along the camera's up projected onto its plane.

bool gtSquare(vec3 c, float size, vec3 ro, vec3 rd, float tMin, out GtHit hit) {
  hit = GtHit(0.0, vec3(0.0), vec3(0.0), GT_NO_EDGE);
  // SquareTraits::make: the facing, then Square's constructor.
  vec3 facing = uSquareTowardsViewer;
  if (!uSquareFacesDirection) {
    vec3 v = uSquareEye - c;
    float l = length(v);
    facing = l > 0.0 ? v / l : vec3(0.0);
  }
  float facingLength = length(facing);
  if (!(size > 0.0 && facingLength > 0.0) || isinf(size)) return false;
  vec3 normal = facing / facingLength;
  vec3 right = cross(uSquareCameraUp, normal);
  float rightLength = length(right);
  vec3 up;
  if (rightLength > 1e-6 * length(uSquareCameraUp)) {
    right /= rightLength;
    up = cross(normal, right);
  } else {
    gtFrameAround(normal, right, up);
  }
  float rate = dot(normal, rd);
  if (rate == 0.0) return false;
  vec3 rel = ro - c;
  float t = -dot(normal, rel) / rate;
  if (!(t > tMin && t < GT_INF)) return false;
  vec3 q = rel + t * rd;
  if (!(abs(dot(q, right)) <= size && abs(dot(q, up)) <= size)) return false;
  hit.t = t;
  hit.normal = normal;
  hit.texDir = normal;
  return true;
}

// --- twig (geometry::Twig): the capsule of `radius` about the segment from `position` to
// position + length·direction.

bool gtTwig(vec3 position, vec3 direction, float len, float radius, vec3 ro, vec3 rd, float tMin,
            out GtHit hit) {
  hit = GtHit(0.0, vec3(0.0), vec3(0.0), GT_NO_EDGE);
  vec3 middle = position + (0.5 * len) * direction;
  vec3 axis = direction;
  float half_ = 0.5 * abs(len);
  radius = max(radius, 0.0);
  if (!(dot(direction, direction) > 0.0)) {
    axis = vec3(0.0, 0.0, 1.0);
    half_ = 0.0;
  }
  if (!(radius > 0.0)) return false;
  vec3 rel = ro - middle;
  float shift = -dot(rel, rd);
  vec3 o = rel + shift * rd;
  float ox = dot(o, axis);
  float dx = dot(rd, axis);
  vec3 qo = o - ox * axis;
  vec3 qd = rd - dx * axis;
  float qq = dot(qd, qd);
  float r2 = radius * radius;
  float start = GT_INF, end = -GT_INF;
  bool pastHead = true, pastTail = true;
  if (qq > 0.0) {
    float tc = -dot(qo, qd) / qq;
    vec3 closest = qo + tc * qd;
    float disc = r2 - dot(closest, closest);
    if (disc < 0.0) return false;
    float halfChord = sqrt(disc / qq);
    float c0 = tc - halfChord, c1 = tc + halfChord;
    float x0 = ox + c0 * dx, x1 = ox + c1 * dx;
    pastHead = max(x0, x1) > half_;
    pastTail = min(x0, x1) < -half_;
    float lo = c0, hi = c1;
    if (dx != 0.0) {
      float a = (-half_ - ox) / dx, b = (half_ - ox) / dx;
      lo = max(lo, min(a, b));
      hi = min(hi, max(a, b));
    } else if (abs(ox) > half_) {
      lo = GT_INF;
    }
    if (lo < hi) {
      start = lo;
      end = hi;
    }
  } else if (dot(qo, qo) > r2) {
    return false;
  }
  for (int k = 0; k < 2; ++k) {
    float side = k == 0 ? 1.0 : -1.0;
    if (!(side > 0.0 ? pastHead : pastTail)) continue;
    float b0, b1;
    if (gtSphereRoots(o - (side * half_) * axis, rd, radius, b0, b1) && b0 != b1) {
      start = min(start, b0);
      end = max(end, b1);
    }
  }
  if (!(start < end)) return false;
  float t;
  if (!gtFirstAfter(start + shift, end + shift, tMin, t)) return false;
  hit.t = t;
  vec3 fromMiddle = ro + t * rd - middle;
  float along = clamp(dot(fromMiddle, axis), -half_, half_);
  hit.normal = normalize(fromMiddle - along * axis);
  hit.texDir = gtAxialTextureDirection(fromMiddle, axis, half_ + radius);
  return true;
}

// The radius of a ball about the glyph's centre that holds the whole glyph, for its billboard;
// the C++ twin is preview::boundingRadius. Halos scale every shape but the twig (which has
// none) about the centre, so the halo's ball is this one times the halo's scale.
float gtBoundingRadius(int shape, float size, float magnitude) {
  if (shape == GT_SHAPE_TWIG) {
    // The tube starts at the centre: its far end's ball reaches |length| + radius.
    return abs(uTwigLengthScale * magnitude) + size * max(uTwigRadiusRatio, 0.0);
  }
  if (shape == GT_SHAPE_ARROW) {  // geometry::Arrow::BoundingRadius
    float along = (uArrowBaseAtCentre ? 2.0 : 1.0) * size;
    float across = size * max(uArrowShaftRatio, uArrowHeadRadiusRatio);
    return sqrt(along * along + across * across);
  }
  if (shape == GT_SHAPE_TRIGLYPH) {  // geometry::Triglyph::BoundingRadius
    float across = uTriglyphRadiusRatio * max(1.0, uTriglyphTaper);
    return size * sqrt(1.0 + across * across);
  }
  if (shape == GT_SHAPE_SQUARE) return size * 1.41421356;
  if (shape == GT_SHAPE_ELLIPSOID) return size * max(1.0, uEllipsoidRatio);
  return size;  // sphere; comet: tip and tail end at ±size, the body within
}

// The nearest crossing of glyph (c, v, size, magnitude) after tMin, its shape built as the
// tracer's *Traits::make(d, i, scale) builds it (halos: scale > 1).
bool gtIntersectGlyph(int shape, vec3 c, vec3 v, float size, float magnitude, float scale,
                      vec3 ro, vec3 rd, float tMin, out GtHit hit) {
  float s = scale * size;
  if (shape == GT_SHAPE_ELLIPSOID) {
    return gtEllipsoid(c, v, s, s * uEllipsoidRatio, ro, rd, tMin, hit);
  }
  if (shape == GT_SHAPE_COMET) return gtComet(c, v, s, uCometHeadRatio, ro, rd, tMin, hit);
  if (shape == GT_SHAPE_ARROW) return gtArrowHit(c, v, s, ro, rd, tMin, hit);
  if (shape == GT_SHAPE_TRIGLYPH) return gtTriglyph(c, v, s, ro, rd, tMin, hit);
  if (shape == GT_SHAPE_SQUARE) return gtSquare(c, s, ro, rd, tMin, hit);
  if (shape == GT_SHAPE_TWIG) {
    return gtTwig(c, v, uTwigLengthScale * magnitude, s * uTwigRadiusRatio, ro, rd, tMin, hit);
  }
  return gtSphere(c, s, ro, rd, tMin, hit);
}

// tracer::EmbreeScene::haloDepth (haloDepthOf in tracer/embree_scene.cpp): how deep into the
// halo band of scale `haloScale` a ray that misses the glyph passes, 0 at the glyph's
// silhouette to 1 at the band's outer edge, by the same 16 bisections on the scale (1/65536 of
// the band: below any visible step).
float gtHaloDepth(int shape, vec3 c, vec3 v, float size, float magnitude, float haloScale,
                  vec3 ro, vec3 rd) {
  float lo = 1.0, hi = haloScale;
  for (int k = 0; k < 16; ++k) {
    float mid = 0.5 * (lo + hi);
    GtHit probe;
    if (gtIntersectGlyph(shape, c, v, size, magnitude, mid, ro, rd, 0.0, probe)) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return haloScale > 1.0 ? clamp((hi - 1.0) / (haloScale - 1.0), 0.0, 1.0) : 1.0;
}
