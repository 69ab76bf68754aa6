// ellipsoid: the glyph of thesis §2.1.3 and §5.3.3, a spheroid whose long (major) axis lies
// along the vector and whose two minor radii are equal, so it is symmetric about its axis.
// A zero direction (zero vector) degenerates to a sphere of the minor radius.
//
// The major radius is the glyph's size, the minor one size·ellipsoid_ratio (`[glyphs]` in
// docs/scene-format.md).
//
// Intersection maps the ray into the frame where the ellipsoid is the unit sphere (Gumhold
// 2003's idea, §5.3.3), then uses the distance-to-centre sphere test.
#pragma once

#include <cmath>

#include "geometry/ray.h"

namespace gt::geometry {

class Ellipsoid {
 public:
  // `axis` unit length or exactly zero; majorRadius along it, minorRadius across it.
  Ellipsoid(const glm::vec3& center, const glm::vec3& axis, float majorRadius, float minorRadius)
      : center_(center), axis_(axis), major_(majorRadius), minor_(minorRadius) {
    if (glm::dot(axis, axis) == 0.0f) {
      axis_ = glm::vec3(0.0f, 0.0f, 1.0f);
      major_ = minorRadius;
    }
  }

  Bounds3 Bounds() const {
    // Extent along world axis e: sqrt(A² (a·e)² + B² (1 − (a·e)²)), exact for a spheroid.
    const glm::vec3 a2 = axis_ * axis_;
    const float A2 = major_ * major_;
    const float B2 = minor_ * minor_;
    const glm::vec3 half(std::sqrt(A2 * a2.x + B2 * (1.0f - a2.x)),
                         std::sqrt(A2 * a2.y + B2 * (1.0f - a2.y)),
                         std::sqrt(A2 * a2.z + B2 * (1.0f - a2.z)));
    return {center_ - half, center_ + half};
  }

  Crossings Intersect(const Ray& ray, float tMin, float tMax) const {
    if (!(major_ > 0.0f && minor_ > 0.0f)) return {};
    return unitSphereCrossings(toUnit(ray.origin - center_), toUnit(ray.direction), tMin, tMax);
  }

  bool IntersectP(const Ray& ray, float tMin, float tMax) const {
    return Intersect(ray, tMin, tMax).count > 0;
  }

  // Outward unit normal: the gradient of |M(p − c)|², i.e. M²(p − c).
  glm::vec3 Normal(const glm::vec3& p) const {
    const glm::vec3 rel = p - center_;
    const float along = glm::dot(rel, axis_);
    const glm::vec3 across = rel - along * axis_;
    return glm::normalize(axis_ * (along / (major_ * major_)) + across / (minor_ * minor_));
  }

  // Texture direction (geometry/texture_direction.h): the normal, as in the thesis, whose
  // dipole constants (s = 100, §5.4.1) were chosen on it. The poles stay small and bright at
  // the tips; bands of v·n crowd towards the tips on a thin spheroid, where the normal turns.
  // (The axial projection would be M(p − c), the point mapped to the unit sphere: bands evenly
  // along the axis, a dipole spread over the whole body. Not taken, to keep GlyphSea's look.)
  glm::vec3 TextureDirection(const glm::vec3& p) const { return Normal(p); }

  const glm::vec3& center() const { return center_; }
  const glm::vec3& axis() const { return axis_; }
  float majorRadius() const { return major_; }
  float minorRadius() const { return minor_; }

 private:
  // M v = a (a·v)/A + (v − a (a·v))/B: the map that sends the ellipsoid to the unit sphere.
  glm::vec3 toUnit(const glm::vec3& v) const {
    const float along = glm::dot(v, axis_);
    return axis_ * (along / major_) + (v - along * axis_) / minor_;
  }

  glm::vec3 center_;
  glm::vec3 axis_;
  float major_;
  float minor_;
};

}  // namespace gt::geometry
