// twig: the line glyph of thesis §2.1.5 and §5.3.5: a thin round tube from the glyph's position
// p0 to p1 = p0 + s·v, so its length is s·|v| and its direction keeps the vector's sign (the
// tube starts at the data point instead of being centred on it). The tube is a capsule: every
// point within the radius of the segment p0–p1, a cylinder closed by two hemispheres (the shape
// of an Embree round linear curve of constant radius, which twigs were drawn as before). It is
// an exact convex solid like the other shapes, so the adapter intersects it as user geometry.
//
// s is `length_scale` (world units of length per unit |v|) and the tube's radius is
// size·radius_ratio: `[glyphs.twig]` in docs/scene-format.md.
//
// A zero vector (zero direction or magnitude) gives a ball of the tube's radius at p0. A radius
// of zero or less gives an empty shape (never hit).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/ray.h"
#include "geometry/texture_direction.h"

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

class Twig {
 public:
  // The tube of twigSegment(position, direction, magnitude, lengthScale, radius), given
  // `length` = lengthScale·magnitude: built without the segment's square root, as the adapter
  // builds one per candidate ray. `direction` unit or zero.
  Twig(const glm::vec3& position, const glm::vec3& direction, float length, float radius)
      : middle_(position + (0.5f * length) * direction),
        axis_(direction),
        half_(0.5f * std::abs(length)),
        radius_(std::max(radius, 0.0f)) {
    if (!(glm::dot(direction, direction) > 0.0f)) {
      axis_ = glm::vec3(0.0f, 0.0f, 1.0f);
      half_ = 0.0f;
    }
  }

  // Exact: the box of the two end balls.
  Bounds3 Bounds() const {
    const glm::vec3 reach = half_ * glm::abs(axis_) + glm::vec3(radius_);
    return {middle_ - reach, middle_ + reach};
  }

  // Entry and exit in (tMin, tMax). The capsule lies inside the infinite cylinder of its radius
  // about the axis, so a line farther from the axis misses at once; otherwise the cylinder's
  // chord clipped to the segment's slab, and an end ball only where that chord runs past its
  // end of the slab (elsewhere the ball is inside the cylinder part). The convex union of the
  // pieces is one interval: entry the least start, exit the greatest end. The ray is first
  // moved to its point nearest the middle, so sizes 1e-3…1e5 seen from far keep their precision.
  Crossings Intersect(const Ray& ray, float tMin, float tMax) const {
    Crossings out;
    if (!(radius_ > 0.0f)) return out;
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const glm::vec3& d = ray.direction;
    const glm::vec3 rel = ray.origin - middle_;
    const float shift = -glm::dot(rel, d);
    const glm::vec3 o = rel + shift * d;
    const float ox = glm::dot(o, axis_);
    const float dx = glm::dot(d, axis_);
    const glm::vec3 qo = o - ox * axis_;
    const glm::vec3 qd = d - dx * axis_;
    const float qq = glm::dot(qd, qd);
    const float r2 = radius_ * radius_;
    float start = kInf, end = -kInf;
    // May the line run past that end of the slab within the radius (parallel: both may)?
    bool pastHead = true, pastTail = true;
    if (qq > 0.0f) {
      const float tc = -glm::dot(qo, qd) / qq;
      const glm::vec3 closest = qo + tc * qd;
      const float disc = r2 - glm::dot(closest, closest);
      if (disc < 0.0f) return out;
      const float halfChord = std::sqrt(disc / qq);
      const float c0 = tc - halfChord, c1 = tc + halfChord;
      const float x0 = ox + c0 * dx, x1 = ox + c1 * dx;
      pastHead = std::max(x0, x1) > half_;
      pastTail = std::min(x0, x1) < -half_;
      float lo = c0, hi = c1;
      if (dx != 0.0f) {
        const float a = (-half_ - ox) / dx, b = (half_ - ox) / dx;
        lo = std::max(lo, std::min(a, b));
        hi = std::min(hi, std::max(a, b));
      } else if (std::abs(ox) > half_) {
        lo = kInf;
      }
      if (lo < hi) start = lo, end = hi;
    } else if (glm::dot(qo, qo) > r2) {
      return out;
    }
    for (const float side : {1.0f, -1.0f}) {
      if (!(side > 0.0f ? pastHead : pastTail)) continue;
      const Crossings ball = sphereCrossings(o - (side * half_) * axis_, d, radius_, -kInf, kInf);
      if (ball.count == 2) {
        start = std::min(start, ball.t[0]);
        end = std::max(end, ball.t[1]);
      }
    }
    if (!(start < end)) return out;
    const float t0 = start + shift, t1 = end + shift;
    if (t0 > tMin && t0 < tMax) out.add(t0);
    if (t1 > tMin && t1 < tMax && t1 != t0) out.add(t1);
    return out;
  }

  bool IntersectP(const Ray& ray, float tMin, float tMax) const {
    return Intersect(ray, tMin, tMax).count > 0;
  }

  // Outward unit normal: away from the nearest point of the segment.
  glm::vec3 Normal(const glm::vec3& p) const {
    const glm::vec3 rel = p - middle_;
    const float along = std::clamp(glm::dot(rel, axis_), -half_, half_);
    return glm::normalize(rel - along * axis_);
  }

  // Texture direction (geometry/texture_direction.h): the axial projection about the tube's
  // middle over half its whole length, round ends included, along the glyph's own direction.
  // v·d runs from −1 at the tip of the end v points away from to +1 at the end it points to, so
  // the tube carries the dipole's gradient, the rings and the cross's arms along its length,
  // where its normal would leave v·n = 0 all along the body. (A ball's is its normal; the
  // textures give a zero direction no marks anyway.)
  glm::vec3 TextureDirection(const glm::vec3& p) const {
    return axialTextureDirection(p - middle_, axis_, half_ + radius_);
  }

  const glm::vec3& middle() const { return middle_; }
  // The glyph's direction (+z for a zero vector): the tube's axis, p0 → p1 for s·|v| > 0.
  const glm::vec3& axis() const { return axis_; }
  float halfLength() const { return half_; }
  float radius() const { return radius_; }

 private:
  glm::vec3 middle_;
  glm::vec3 axis_;
  float half_;
  float radius_;
};

}  // namespace gt::geometry
