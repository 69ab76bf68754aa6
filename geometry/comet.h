// comet: the flow glyph of thesis §2.1.4 and §5.3.4, a round head with a long tapering tail
// pointing along the vector. The thesis clips a thin ellipsoid's tip with a fixed radius test
// (t_x² + t_y² > 0.155); here the shape is an exact convex solid instead: a hemisphere head of
// radius R on the +a side of the join plane and a half-spheroid tail (semi-axis L along −a, R
// across) on the −a side. Both have radius R and a tangent plane along the axis at the join, so
// the surface is C1 there and the normal never jumps.
//
// s is the glyph's size, the half-length; R = s·head_ratio and the tail is L = 2s − R long.
// Keys, defaults and ranges: `[glyphs.comet]` in docs/scene-format.md.
//
// The centre is the midpoint of the total extent, so the head's tip is at c + s·a, the join at
// c + (s − R)·a and the tail's end at c − s·a. head_ratio plays the role of the thesis's 0.155
// tip test: both set how much of the glyph is blunt head. It is clamped to at most 1 (R = L = s,
// a sphere), because only for R ≤ L does the tail spheroid contain the whole head sphere, which
// the intersector relies on. A ratio or size of zero or less gives an empty shape (never hit).
// A zero direction (zero vector) degenerates to a sphere of radius R at the centre.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/ray.h"

namespace gt::geometry {

class Comet {
 public:
  // `axis` unit length or exactly zero; `size` is half the tip-to-tail length. The head ratio's
  // default is the scene's (scene::CometSettings).
  Comet(const glm::vec3& center, const glm::vec3& axis, float size, float headRatio)
      : center_(center), axis_(axis) {
    const float ratio = std::min(headRatio, 1.0f);
    radius_ = (size > 0.0f && ratio > 0.0f) ? size * ratio : 0.0f;
    tail_ = 2.0f * size - radius_;
    joinOffset_ = size - radius_;
    if (glm::dot(axis, axis) == 0.0f) {
      axis_ = glm::vec3(0.0f, 0.0f, 1.0f);
      tail_ = radius_;
      joinOffset_ = 0.0f;
    }
  }

  // Exact: per world axis e, the head sphere reaches R either way, and the tail reaches its
  // spheroid support √(L²(a·e)² + R²(1 − (a·e)²)) on the side that −a points to; on the other
  // side the tail's furthest point is its join rim, which the head already covers.
  Bounds3 Bounds() const {
    const glm::vec3 join = center_ + joinOffset_ * axis_;
    const float L2 = tail_ * tail_;
    const float R2 = radius_ * radius_;
    glm::vec3 lower, upper;
    for (int i = 0; i < 3; ++i) {
      const float ai = axis_[i];
      const float tailReach = std::sqrt(L2 * ai * ai + R2 * (1.0f - ai * ai));
      upper[i] = join[i] + (ai < 0.0f ? tailReach : radius_);
      lower[i] = join[i] - (ai > 0.0f ? tailReach : radius_);
    }
    return {lower, upper};
  }

  // Entry and exit in (tMin, tMax). Because R ≤ L the whole head sphere lies inside the comet
  // (its back half is inside the tail), so the solid is the union of the full sphere and the
  // half-spheroid; a line meets each in one interval and, the comet being convex, their union is
  // one interval: entry = the smaller start, exit = the larger end. Taking min/max, rather than
  // classifying each root by which side of the join it fell, cannot open a crack at the join
  // when rounding puts both roots there on the same side. Both pieces use the
  // distance-to-centre form relative to the join point, so sizes 1e-3…1e5 keep their precision.
  Crossings Intersect(const Ray& ray, float tMin, float tMax) const {
    if (!(radius_ > 0.0f)) return {};
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const glm::vec3 o = (ray.origin - center_) - joinOffset_ * axis_;
    const glm::vec3& d = ray.direction;

    float start = kInf, end = -kInf;
    const Crossings head = sphereCrossings(o, d, radius_, -kInf, kInf);
    if (head.count == 2) {
      start = head.t[0];
      end = head.t[1];
    }
    // A tail no longer than the head (ratio 1, or the zero-axis sphere) lies inside the head
    // sphere: skipping it keeps those cases exactly the sphere's crossings.
    const Crossings tail =
        tail_ > radius_ ? unitSphereCrossings(toUnit(o), toUnit(d), -kInf, kInf) : Crossings{};
    if (tail.count == 2) {
      // Keep the part of the spheroid chord on the tail side (along ≤ 0) of the join plane.
      float lo = tail.t[0], hi = tail.t[1];
      const float along = glm::dot(o, axis_);
      const float rate = glm::dot(d, axis_);
      if (rate != 0.0f) {
        const float plane = -along / rate;
        if (rate > 0.0f) hi = std::min(hi, plane);
        if (rate < 0.0f) lo = std::max(lo, plane);
      } else if (along > 0.0f) {
        hi = lo - 1.0f;  // parallel to the join plane on the head side: no tail
      }
      if (lo < hi) {
        start = std::min(start, lo);
        end = std::max(end, hi);
      }
    }
    Crossings out;
    if (!(start < end)) return out;
    if (start > tMin && start < tMax) out.add(start);
    if (end > tMin && end < tMax) out.add(end);
    return out;
  }

  bool IntersectP(const Ray& ray, float tMin, float tMax) const {
    return Intersect(ray, tMin, tMax).count > 0;
  }

  // Outward unit normal: the sphere's on the head side of the join plane, the spheroid's
  // gradient on the tail side. At the join both are the radial direction across the axis.
  glm::vec3 Normal(const glm::vec3& p) const {
    const glm::vec3 rel = (p - center_) - joinOffset_ * axis_;
    const float along = glm::dot(rel, axis_);
    if (along >= 0.0f) return glm::normalize(rel);
    const glm::vec3 across = rel - along * axis_;
    return glm::normalize(axis_ * (along / (tail_ * tail_)) + across / (radius_ * radius_));
  }

  // Texture direction (geometry/texture_direction.h): the normal, as for the ellipsoid and in
  // the thesis. It is C1 across the join, so every texture is continuous there; the whole head
  // hemisphere faces +v and carries the head half of each texture, the tail's normal turns to
  // −v only near its tip.
  glm::vec3 TextureDirection(const glm::vec3& p) const { return Normal(p); }

  const glm::vec3& center() const { return center_; }
  const glm::vec3& axis() const { return axis_; }
  float headRadius() const { return radius_; }
  float tailLength() const { return tail_; }
  // Centre of the head sphere and of the tail spheroid: c + joinOffset·a.
  float joinOffset() const { return joinOffset_; }

 private:
  // The map that sends the tail spheroid (centred at the join) to the unit sphere.
  glm::vec3 toUnit(const glm::vec3& v) const {
    const float along = glm::dot(v, axis_);
    return axis_ * (along / tail_) + (v - along * axis_) / radius_;
  }

  glm::vec3 center_;
  glm::vec3 axis_;
  float radius_;
  float tail_;
  float joinOffset_;
};

}  // namespace gt::geometry
