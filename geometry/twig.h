// twig: the line glyph of thesis §2.1.5 and §5.3.5: a thin round tube from the glyph's position
// p0 to p1 = p0 + s·v, so its length is s·|v| and its direction keeps the vector's sign (the
// tube starts at the data point instead of being centred on it). The tube itself is an Embree
// round linear curve (a cylinder with round ends), which tracer/embree_scene.cpp builds from the
// segment computed here; this file holds the glyph's geometry without Embree types.
//
// | parameter     | default                          | meaning                               |
// |---------------|----------------------------------|---------------------------------------|
// | length_scale  | 2 · size / magnitude_max         | s: world units of length per unit |v|  |
// | radius_ratio  | 0.05                             | tube radius / glyph size              |
//
//   [glyphs]
//   shape = "twig"
//   [glyphs.twig]
//   radius_ratio = 0.05
#pragma once

#include <algorithm>

#include "geometry/ray.h"

namespace gt::geometry {

struct TwigSegment {
  glm::vec3 p0;
  glm::vec3 p1;
  float radius;

  float length() const { return glm::length(p1 - p0); }
  Bounds3 Bounds() const {
    const glm::vec3 r(radius);
    return {glm::min(p0, p1) - r, glm::max(p0, p1) + r};
  }
};

// `direction` unit (or zero: a zero-length twig, i.e. a ball of the tube's radius).
inline TwigSegment twigSegment(const glm::vec3& position, const glm::vec3& direction,
                               float magnitude, float lengthScale, float radius) {
  return {position, position + (lengthScale * magnitude) * direction, std::max(radius, 0.0f)};
}

}  // namespace gt::geometry
