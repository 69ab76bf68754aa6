// arrow: the classic vector glyph of thesis §2.1.7, which the thesis left unimplemented because
// a procedural cone-and-cylinder test costs more than a sphere test. A cylinder shaft with a
// cone head along the vector, closed by a disc at the shaft's base and by an annulus around the
// shaft at the cone's base, so it is a closed (not convex) solid: a ray crosses it up to four
// times (in at the shaft, out, back in through the annulus, out through the cone).
//
// | parameter               | default  | meaning                                        |
// |-------------------------|----------|------------------------------------------------|
// | size                    | 0.5·grid spacing | half the total length s (glyphs.size)  |
// | arrow_shaft_ratio       | 0.12     | shaft radius / s                               |
// | arrow_head_length_ratio | 0.6      | cone length / s, clamped to [0, 2]             |
// | arrow_head_radius_ratio | 0.3      | cone base radius / s, at least the shaft's     |
// | arrow_base              | "centred" | "centred": midpoint at the glyph centre;      |
// |                         |          | "at_centre": shaft base at the glyph centre    |
//
//   [glyphs]
//   shape = "arrow"
//   arrow_head_length_ratio = 0.6
//   arrow_base = "at_centre"
//
// A zero direction (zero vector) gives an empty shape: an arrow with no direction would show a
// direction that is not there, so nothing is drawn (Bounds() is the centre point). Tangent
// touches (zero-length chords) are dropped, so a ray that starts and ends outside always reports
// an even number of crossings and every entry has its exit.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/exponential.hpp>

#include "geometry/ray.h"

namespace gt::geometry {

// Up to four crossings, nearest first, with Crossings' interface. Crossings::kMax stays 2 so the
// convex shapes and the adapter's hot path keep their size.
struct ArrowCrossings {
  static constexpr int kMax = 4;
  int count = 0;
  float t[kMax] = {0.0f, 0.0f, 0.0f, 0.0f};

  void add(float value) { t[count++] = value; }
};

enum class ArrowBase { Centred, AtCentre };

class Arrow {
 public:
  static constexpr float kDefaultShaftRatio = 0.12f;
  static constexpr float kDefaultHeadLengthRatio = 0.6f;
  static constexpr float kDefaultHeadRadiusRatio = 0.3f;

  // The surface patches, for shading and for tests that count which part was hit.
  enum class Part { BaseDisc, Shaft, Annulus, Cone };

  // `axis` unit length or exactly zero.
  Arrow(const glm::vec3& center, const glm::vec3& axis, float size,
        float shaftRatio = kDefaultShaftRatio, float headLengthRatio = kDefaultHeadLengthRatio,
        float headRadiusRatio = kDefaultHeadRadiusRatio, ArrowBase base = ArrowBase::Centred)
      : center_(center), axis_(axis) {
    const bool valid = size > 0.0f && shaftRatio > 0.0f && glm::dot(axis, axis) > 0.0f;
    length_ = valid ? 2.0f * size : 0.0f;
    shaftRadius_ = valid ? size * shaftRatio : 0.0f;
    headLength_ = std::clamp(size * headLengthRatio, 0.0f, length_);
    headRadius_ = std::max(size * headRadiusRatio, shaftRadius_);
    joinAt_ = length_ - headLength_;
    baseOffset_ = (base == ArrowBase::Centred) ? -size : 0.0f;
    if (!valid) axis_ = glm::vec3(0.0f, 0.0f, 1.0f);
  }

  // Exact: the solid is the hull of the base disc and shaft, and of the head's base disc and
  // apex, so its box is the union of those two discs' boxes and the apex. A disc of radius r
  // perpendicular to a reaches r·√(1 − (a·e)²) along world axis e.
  Bounds3 Bounds() const {
    const glm::vec3 base = center_ + baseOffset_ * axis_;
    if (!(length_ > 0.0f)) return {center_, center_};
    const glm::vec3 join = base + joinAt_ * axis_;
    const glm::vec3 apex = base + length_ * axis_;
    const glm::vec3 spread = glm::sqrt(glm::max(glm::vec3(1.0f) - axis_ * axis_, 0.0f));
    const glm::vec3 shaft = shaftRadius_ * spread;
    const glm::vec3 head = headRadius_ * spread;
    return {glm::min(glm::min(base - shaft, join - head), apex),
            glm::max(glm::max(base + shaft, join + head), apex)};
  }

  // Crossings in (tMin, tMax), nearest first. The solid is the union of two convex pieces
  // (shaft cylinder, head cone); each meets the line in one interval, and the two intervals
  // either overlap (merged: two crossings) or not (four). The shaft and head slabs share one
  // computed parameter for the join plane, so a ray passing from shaft to head through the join
  // disc gets exactly touching intervals and no phantom crossing there. The ray is first moved to
  // its point nearest the glyph centre, so every quadratic sees coefficients of the glyph's own
  // scale and sizes 1e-3…1e5 seen from far keep their precision.
  ArrowCrossings Intersect(const Ray& ray, float tMin, float tMax) const {
    ArrowCrossings out;
    if (!(length_ > 0.0f)) return out;
    const glm::vec3& d = ray.direction;
    const glm::vec3 rel = ray.origin - center_;
    const float shift = -glm::dot(rel, d);
    const glm::vec3 o = (rel + shift * d) - baseOffset_ * axis_;  // relative to the shaft base

    const float ox = glm::dot(o, axis_);
    const float dx = glm::dot(d, axis_);
    const glm::vec3 qo = o - ox * axis_;
    const glm::vec3 qd = d - dx * axis_;

    Interval shaft = slab(ox, dx, 0.0f, joinAt_);
    Interval head = slab(ox, dx, joinAt_, length_);
    shaft = shaft.meet(cylinder(qo, qd));
    head = head.meet(cone(qo, qd, length_ - ox, -dx));

    const Interval* first = &shaft;
    const Interval* second = &head;
    if (!first->empty() && !second->empty()) {
      if (second->lo < first->lo) std::swap(first, second);
      if (second->lo <= first->hi) {
        add(out, first->lo, shift, tMin, tMax);
        add(out, std::max(first->hi, second->hi), shift, tMin, tMax);
        return out;
      }
    }
    for (const Interval* piece : {first, second}) {
      if (piece->empty()) continue;
      add(out, piece->lo, shift, tMin, tMax);
      add(out, piece->hi, shift, tMin, tMax);
    }
    return out;
  }

  bool IntersectP(const Ray& ray, float tMin, float tMax) const {
    return Intersect(ray, tMin, tMax).count > 0;
  }

  // The patch nearest p, by distance in the (along, radial) half-plane.
  Part PartAt(const glm::vec3& p) const {
    const Local l = local(p);
    const float disc = patchDistance(l.x, l.r, 0.0f, 0.0f, 0.0f, shaftRadius_);
    const float side = patchDistance(l.x, l.r, 0.0f, shaftRadius_, joinAt_, shaftRadius_);
    const float annulus = patchDistance(l.x, l.r, joinAt_, shaftRadius_, joinAt_, headRadius_);
    const float cone = patchDistance(l.x, l.r, joinAt_, headRadius_, length_, 0.0f);
    const float best = std::min(std::min(disc, side), std::min(annulus, cone));
    if (best == side) return Part::Shaft;
    if (best == cone) return Part::Cone;
    if (best == disc) return Part::BaseDisc;
    return Part::Annulus;
  }

  // Outward unit normal of the nearest patch: −a on both caps (they face the tail), radial on
  // the shaft, radial tilted forward by the half-angle on the cone.
  glm::vec3 Normal(const glm::vec3& p) const {
    const Part part = PartAt(p);
    if (part == Part::BaseDisc || part == Part::Annulus) return -axis_;
    const Local l = local(p);
    const glm::vec3 radial = l.r > 0.0f ? l.across / l.r : glm::vec3(0.0f);
    if (part == Part::Shaft) return l.r > 0.0f ? radial : -axis_;
    // ∇(r + k·x) for the cone r = k·(length − x), k = headRadius / headLength.
    return glm::normalize(radial * headLength_ + axis_ * headRadius_);
  }

  const glm::vec3& center() const { return center_; }
  const glm::vec3& axis() const { return axis_; }
  float length() const { return length_; }
  float shaftRadius() const { return shaftRadius_; }
  float headLength() const { return headLength_; }
  float headRadius() const { return headRadius_; }
  // The shaft's base is at c + baseOffset·a: −size when centred, 0 at the centre.
  float baseOffset() const { return baseOffset_; }

 private:
  static constexpr float kInf = std::numeric_limits<float>::infinity();

  struct Interval {
    float lo = -kInf;
    float hi = kInf;
    bool empty() const { return !(lo < hi); }
    Interval meet(const Interval& other) const {
      return {std::max(lo, other.lo), std::min(hi, other.hi)};
    }
  };
  static constexpr Interval kNowhere{kInf, -kInf};

  struct Local {
    float x;           // along the axis from the shaft base
    float r;           // distance from the axis
    glm::vec3 across;  // the offset from the axis
  };

  Local local(const glm::vec3& p) const {
    const glm::vec3 o = (p - center_) - baseOffset_ * axis_;
    const float x = glm::dot(o, axis_);
    const glm::vec3 across = o - x * axis_;
    return {x, glm::length(across), across};
  }

  static void add(ArrowCrossings& out, float t, float shift, float tMin, float tMax) {
    const float value = t + shift;
    if (value > tMin && value < tMax) out.add(value);
  }

  // Where lo ≤ ox + t·dx ≤ hi.
  static Interval slab(float ox, float dx, float lo, float hi) {
    if (dx == 0.0f) return (ox >= lo && ox <= hi) ? Interval{} : kNowhere;
    const float a = (lo - ox) / dx;
    const float b = (hi - ox) / dx;
    return {std::min(a, b), std::max(a, b)};
  }

  // Where |qo + t·qd| ≤ shaftRadius, in the distance-to-axis form.
  Interval cylinder(const glm::vec3& qo, const glm::vec3& qd) const {
    const float a = glm::dot(qd, qd);
    const float r2 = shaftRadius_ * shaftRadius_;
    if (a == 0.0f) return glm::dot(qo, qo) <= r2 ? Interval{} : kNowhere;
    const float tc = -glm::dot(qo, qd) / a;
    const glm::vec3 closest = qo + tc * qd;
    const float disc = r2 - glm::dot(closest, closest);
    if (disc < 0.0f) return kNowhere;
    const float half = std::sqrt(disc / a);
    return {tc - half, tc + half};
  }

  // Where the line lies in the head's nappe: |qo + t·qd| ≤ k·y, y = y0 + t·dy ≥ 0 the distance
  // behind the apex. g(t) = |q|² − k²y² = A t² + 2B t + C.
  Interval cone(const glm::vec3& qo, const glm::vec3& qd, float y0, float dy) const {
    if (!(headLength_ > 0.0f)) return kNowhere;
    const float k = headRadius_ / headLength_;
    const float k2 = k * k;
    const float A = glm::dot(qd, qd) - k2 * dy * dy;
    const float B = glm::dot(qo, qd) - k2 * y0 * dy;
    const float C = glm::dot(qo, qo) - k2 * y0 * y0;
    // The half-line on the apex's back side, y ≥ 0: the nappe the head is cut from.
    const Interval behind = slab(y0, dy, 0.0f, kInf);
    if (A == 0.0f) {
      // Parallel to a generator: g is linear and changes sign once.
      if (B == 0.0f) return C <= 0.0f ? behind : kNowhere;
      const float root = -C / (2.0f * B);
      return behind.meet(B > 0.0f ? Interval{-kInf, root} : Interval{root, kInf});
    }
    const float disc = B * B - A * C;
    // Negative only by rounding for a line through the apex, which touches it at one point.
    if (disc < 0.0f) return kNowhere;
    const float q = -(B + std::copysign(std::sqrt(disc), B));
    float t0 = q / A;
    float t1 = (q != 0.0f) ? C / q : 0.0f;
    if (t0 > t1) std::swap(t0, t1);
    if (A > 0.0f) return behind.meet({t0, t1});
    // Steeper than the cone: the line runs through both nappes and g ≤ 0 outside [t0, t1].
    return behind.meet(dy > 0.0f ? Interval{t1, kInf} : Interval{-kInf, t0});
  }

  // Distance from (x, r) to the segment (x0, r0)–(x1, r1) of the half-plane.
  static float patchDistance(float x, float r, float x0, float r0, float x1, float r1) {
    const float ex = x1 - x0, er = r1 - r0;
    const float len2 = ex * ex + er * er;
    const float s =
        len2 > 0.0f ? std::clamp(((x - x0) * ex + (r - r0) * er) / len2, 0.0f, 1.0f) : 0.0f;
    return std::hypot(x - (x0 + s * ex), r - (r0 + s * er));
  }

  glm::vec3 center_;
  glm::vec3 axis_;
  float length_;
  float shaftRadius_;
  float headLength_;
  float headRadius_;
  float joinAt_;  // along the axis from the shaft base: where shaft, annulus and cone meet
  float baseOffset_;
};

}  // namespace gt::geometry
