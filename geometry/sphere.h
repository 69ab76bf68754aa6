// sphere: the round glyph of thesis §2.1.2. Rotationally symmetric, so it shows direction only
// through its texture (dipole, §2.2.4). Its radius is the glyph's size (`[glyphs]` in
// docs/scene-format.md).
#pragma once

#include <cmath>

#include "geometry/ray.h"

namespace gt::geometry {

class Sphere {
 public:
  Sphere(const glm::vec3& center, float radius) : center_(center), radius_(radius) {}

  Bounds3 Bounds() const {
    const glm::vec3 r(radius_);
    return {center_ - r, center_ + r};
  }

  // Crossings in (tMin, tMax), relative to the centre in the distance-to-centre form, so sizes
  // from 1e-3 to 1e5 keep the same relative precision.
  Crossings Intersect(const Ray& ray, float tMin, float tMax) const {
    if (!(radius_ > 0.0f)) return {};
    return sphereCrossings(ray.origin - center_, ray.direction, radius_, tMin, tMax);
  }

  bool IntersectP(const Ray& ray, float tMin, float tMax) const {
    return Intersect(ray, tMin, tMax).count > 0;
  }

  // Outward unit normal at a point on (or near) the surface.
  glm::vec3 Normal(const glm::vec3& p) const { return glm::normalize(p - center_); }

  // Texture direction (geometry/texture_direction.h): the normal, which on a sphere is also the
  // axial projection about the centre, whatever the axis.
  glm::vec3 TextureDirection(const glm::vec3& p) const { return Normal(p); }

  const glm::vec3& center() const { return center_; }
  float radius() const { return radius_; }

 private:
  glm::vec3 center_;
  float radius_;
};

}  // namespace gt::geometry
