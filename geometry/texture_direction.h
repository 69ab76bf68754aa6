// The direction every texture is looked up with (materials/textures.h): a unit vector d for each
// surface point, read against the glyph's vector v. x = v·d places the point between the tail
// (−1) and the head (+1), and d's azimuth about v places the cross's arms. Lighting never uses
// it: shading keeps the true normal.
//
// Smooth convex shapes (sphere, ellipsoid, comet) take their outward normal, the thesis's
// choice (§5.4): its Gauss map covers every direction once, from −v at the tail's tip to +v at
// the head's. Flat caps, straight sides and thin bodies (arrow, triglyph, twig) would see the
// normal hold still over whole faces (v·n = 0 all along a shaft, one value per cap), so they
// take the axial projection below. docs/rendering.md tabulates the choice per shape.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace gt::geometry {

// The axial projection of a point, given as its offset `fromMiddle` from the middle of the
// glyph's extent along the unit axis a, `halfExtent` (> 0) half that extent:
//
//   t = clamp((fromMiddle·a) / halfExtent, −1, 1),   d = t·a + √(1 − t²)·û,
//
// û the unit offset of the point from the axis. So v·d = t: the textures' bands are planes
// across the axis, placed in proportion to the glyph's length, and the azimuth about the axis is
// the point's own. On a sphere (middle its centre, halfExtent its radius) d is the normal; on a
// spheroid it is the point mapped to the unit sphere, M(p − c). A flat cap across the axis sits
// at t = ±1: the whole cap is the pole (one colour for every texture; the cross's arms meet
// there). So that rounding cannot scatter a cap's points just off the pole, where √(1 − t²)
// would give them an azimuth, |t| within kPoleBand of 1 is the pole exactly; that band of a
// side face is 10⁻⁵ of the half-extent wide, far below a pixel. A point on the axis (an apex)
// has no azimuth either and gets the nearer pole.
inline constexpr float kPoleBand = 1e-5f;

inline glm::vec3 axialTextureDirection(const glm::vec3& fromMiddle, const glm::vec3& axis,
                                       float halfExtent) {
  const float along = glm::dot(fromMiddle, axis);
  const float t = std::clamp(along / halfExtent, -1.0f, 1.0f);
  if (std::abs(t) >= 1.0f - kPoleBand) return t < 0.0f ? -axis : axis;
  glm::vec3 across = fromMiddle - along * axis;
  // Close to the axis (near an apex) the rounding of `along` is a large part of `across`; a
  // second projection removes it, so d stays unit.
  across -= glm::dot(across, axis) * axis;
  const float r2 = glm::dot(across, across);
  if (!(r2 > 0.0f) || !(halfExtent > 0.0f)) return t < 0.0f ? -axis : axis;
  return t * axis + (std::sqrt(std::max(0.0f, 1.0f - t * t)) / std::sqrt(r2)) * across;
}

}  // namespace gt::geometry
