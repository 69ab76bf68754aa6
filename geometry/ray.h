// Rays, bounds and surface crossings shared by every analytic shape. No Embree types here:
// shapes are plain value types that the adapter in tracer/embree_scene.cpp wraps.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace gt::geometry {

struct Ray {
  glm::vec3 origin;
  glm::vec3 direction;  // unit length: shapes rely on it for the distance-to-centre form
};

struct Bounds3 {
  glm::vec3 lower;
  glm::vec3 upper;

  bool contains(const glm::vec3& p, float tolerance = 0.0f) const {
    return p.x >= lower.x - tolerance && p.y >= lower.y - tolerance && p.z >= lower.z - tolerance &&
           p.x <= upper.x + tolerance && p.y <= upper.y + tolerance && p.z <= upper.z + tolerance;
  }
};

// Where a ray crosses a closed surface, nearest first. A convex shape is crossed at most twice;
// the adapter offers each crossing to the filter in turn, so a rejected entry (say, a
// transparent hit) still leaves the exit point.
struct Crossings {
  static constexpr int kMax = 2;
  int count = 0;
  float t[kMax] = {0.0f, 0.0f};

  void add(float value) { t[count++] = value; }
};

// Roots of |o + t·d|² = r² for a sphere of radius r at the origin and a unit direction d: the
// same distance-to-centre form as below, in world units (scale-free: every term is relative to
// r²), without the normalisation a general direction needs. The hot path for sphere glyphs.
inline Crossings sphereCrossings(const glm::vec3& o, const glm::vec3& d, float radius, float tMin,
                                 float tMax) {
  Crossings out;
  const float r2 = radius * radius;
  const float b = glm::dot(o, d);
  const glm::vec3 closest = o - b * d;
  const float disc = r2 - glm::dot(closest, closest);
  if (disc < 0.0f) return out;
  const float c = glm::dot(o, o) - r2;
  const float q = -b - std::copysign(std::sqrt(disc), b);
  float t0 = (q != 0.0f) ? c / q : 0.0f;
  float t1 = q;
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > tMin && t0 < tMax) out.add(t0);
  if (t1 > tMin && t1 < tMax && t1 != t0) out.add(t1);
  return out;
}

// Roots of |o + t·d|² = 1 for a unit-radius sphere at the origin, with d of any length, kept
// only when inside (tMin, tMax). Uses the distance-to-centre form of the discriminant
// (Haines et al., "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems ch. 7)
// so that tiny glyphs seen from far away do not lose every significant bit to cancellation.
inline Crossings unitSphereCrossings(const glm::vec3& o, const glm::vec3& d, float tMin,
                                     float tMax) {
  Crossings out;
  const float dd = glm::dot(d, d);
  if (!(dd > 0.0f)) return out;
  const float invLen = 1.0f / std::sqrt(dd);
  const glm::vec3 dn = d * invLen;  // unit direction; parameters scale back by invLen
  const float b = glm::dot(o, dn);
  const glm::vec3 closest = o - b * dn;  // the point of the line nearest the centre
  const float disc = 1.0f - glm::dot(closest, closest);
  if (disc < 0.0f) return out;
  const float c = glm::dot(o, o) - 1.0f;
  const float q = -b - std::copysign(std::sqrt(disc), b);
  float t0 = (q != 0.0f) ? c / q : 0.0f;
  float t1 = q;
  if (t0 > t1) std::swap(t0, t1);
  t0 *= invLen;
  t1 *= invLen;
  if (t0 > tMin && t0 < tMax) out.add(t0);
  if (t1 > tMin && t1 < tMax && t1 != t0) out.add(t1);
  return out;
}

}  // namespace gt::geometry
