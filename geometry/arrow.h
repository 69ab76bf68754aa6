// arrow: the classic vector glyph of thesis §2.1.7, which the thesis left unimplemented because
// a procedural cone-and-cylinder test costs more than a sphere test. A cylinder shaft with a
// cone head along the vector, closed by a disc at the shaft's base and by an annulus around the
// shaft at the cone's base, so it is a closed (not convex) solid: a ray crosses it up to four
// times (in at the shaft, out, back in through the annulus, out through the cone).
//
// s is the glyph's size, the half-length; the radii and head length are fractions of s, and
// the base is either centred (the midpoint at the glyph centre) or at the centre (the shaft's
// base there). Keys, defaults and ranges: `[glyphs.arrow]` in docs/scene-format.md.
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

#include "geometry/glyph_kinds.h"
#include "geometry/ray.h"
#include "geometry/texture_direction.h"

namespace gt::geometry {

// Up to four crossings, nearest first, with Crossings' interface. Crossings::kMax stays 2 so the
// convex shapes and the adapter's hot path keep their size.
struct ArrowCrossings {
  static constexpr int kMax = 4;
  int count = 0;
  float t[kMax] = {0.0f, 0.0f, 0.0f, 0.0f};

  void add(float value) { t[count++] = value; }
};

class Arrow {
 public:
  // The surface patches, for shading and for tests that count which part was hit.
  enum class Part { BaseDisc, Shaft, Annulus, Cone };

  // `axis` unit length or exactly zero. The proportions have no defaults here: the scene's
  // (scene::ArrowSettings, docs/scene-format.md [glyphs.arrow]) are the only ones.
  Arrow(const glm::vec3& center, const glm::vec3& axis, float size, float shaftRatio,
        float headLengthRatio, float headRadiusRatio, ArrowBase base = ArrowBase::Centred)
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
  // scale and sizes 1e-3…1e5 seen from far keep their precision. A line farther from the axis
  // than the head's rim misses both pieces and is dropped before either is solved.
  ArrowCrossings Intersect(const Ray& ray, float tMin, float tMax) const {
    ArrowCrossings out;
    if (!(length_ > 0.0f)) return out;
    const Line line = lineOf(ray);
    if (line.outsideRim) return out;
    merge(shaftPiece(line), headPiece(line), line.shift, tMin, tMax, out);
    return out;
  }

  // The crossings in (tMin, tMax) of a ray that starts on this arrow's surface and leaves it
  // (an AO or shadow ray spawned where a ray met the arrow): those of Intersect(), for less
  // work. `tolerance` is how far from the surface the start may have rounded, and tMin must
  // exceed it. A ray that leaves a convex piece outwards never re-enters it, and the extended
  // head cone r ≤ k·(length − x) contains the whole arrow, so only two outward starts can meet
  // the arrow again: the shaft's side heading forward (only the head can be met) and the
  // annulus heading back (only the shaft). Only that piece is solved; outward starts on the
  // cone, on the base disc, or on the shaft heading back meet nothing. A start within
  // `tolerance` of several patches (a rim) must leave every one of them; a ray that enters the
  // arrow at its start, or starts farther than `tolerance` from the surface, gets Intersect().
  // The one difference from Intersect(): a start that rounded inside a piece it leaves no
  // longer finds that piece's exit just past tMin on a grazing ray (no surface is there).
  ArrowCrossings IntersectFromSurface(const Ray& ray, float tMin, float tMax,
                                      float tolerance) const {
    return IntersectReaching(ray, tMin, tMax, Reachable(StartAt(ray.origin, tolerance), ray));
  }

  // IntersectFromSurface() in two steps, for rays that share their start (the AO rays of one
  // shading point): where the start lies, which needs the arrow, once; then for each ray what it
  // can reach, which needs only the Start, so a ray that reaches nothing never builds the arrow.
  struct Start {
    glm::vec3 axis;
    glm::vec3 across;  // the start's offset from the axis
    float coneTilt;    // headRadius·|across| / headLength: the cone normal's lean along the axis
    bool onShaft, onAnnulus, onBase, onCone;
  };
  enum class Reach { Nothing, Head, Shaft, Both, Everything };

  // The patches within `tolerance` of `origin`, in squared radii (no root unless the start may
  // be on the cone).
  Start StartAt(const glm::vec3& origin, float tolerance) const {
    Start s{axis_, glm::vec3(0.0f), 0.0f, false, false, false, false};
    if (!(length_ > 0.0f)) return s;
    const glm::vec3 o = (origin - center_) - baseOffset_ * axis_;
    const float x = glm::dot(o, axis_);
    s.across = o - x * axis_;
    const float r2 = glm::dot(s.across, s.across);
    const auto square = [](float v) { return v * v; };
    const float shaftInner = std::max(shaftRadius_ - tolerance, 0.0f);
    const bool withinShaft = r2 <= square(shaftRadius_ + tolerance);
    s.onShaft =
        withinShaft && r2 >= square(shaftInner) && x >= -tolerance && x <= joinAt_ + tolerance;
    s.onAnnulus = std::abs(x - joinAt_) <= tolerance && r2 >= square(shaftInner) &&
                  r2 <= square(headRadius_ + tolerance);
    s.onBase = std::abs(x) <= tolerance && withinShaft;
    if (headLength_ > 0.0f && x >= joinAt_ - tolerance && x <= length_ + tolerance &&
        r2 <= square(headRadius_ + tolerance)) {
      const float r = std::sqrt(r2);
      // (r·headLength − headRadius·(length − x)) / slant is the distance from the cone's side.
      s.onCone = square(r * headLength_ - headRadius_ * (length_ - x)) <=
                 square(tolerance) * (square(headLength_) + square(headRadius_));
      s.coneTilt = headRadius_ * r / headLength_;
    }
    return s;
  }

  // What a ray from `start` can meet of the arrow (its origin must be the Start's point).
  static Reach Reachable(const Start& start, const Ray& ray) {
    if (!(start.onShaft || start.onAnnulus || start.onBase || start.onCone)) {
      return Reach::Everything;  // not a surface start
    }
    const float dx = glm::dot(ray.direction, start.axis);
    const float outwards = glm::dot(ray.direction, start.across);  // |across| × d·radial
    // Into the solid through a patch the start is on: against its outward normal (radial on
    // the shaft, −a on both caps, ∝ radial + a·headRadius/headLength on the cone).
    const bool enters = (start.onShaft && outwards < 0.0f) ||
                        ((start.onAnnulus || start.onBase) && dx > 0.0f) ||
                        (start.onCone && outwards + dx * start.coneTilt < 0.0f);
    if (enters) return Reach::Everything;
    const bool head = start.onShaft && dx > 0.0f;
    const bool shaft = start.onAnnulus && dx < 0.0f;
    if (head && shaft) return Reach::Both;
    return head ? Reach::Head : (shaft ? Reach::Shaft : Reach::Nothing);
  }

  // The crossings in (tMin, tMax) of the pieces `reach` names (Everything: Intersect()).
  ArrowCrossings IntersectReaching(const Ray& ray, float tMin, float tMax, Reach reach) const {
    ArrowCrossings out;
    if (reach == Reach::Everything) return Intersect(ray, tMin, tMax);
    if (reach == Reach::Nothing || !(length_ > 0.0f)) return out;
    const Line line = lineOf(ray);
    if (line.outsideRim) return out;
    if (reach == Reach::Both) {
      merge(shaftPiece(line), headPiece(line), line.shift, tMin, tMax, out);
    } else {
      const Interval piece = reach == Reach::Head ? headPiece(line) : shaftPiece(line);
      if (!piece.empty()) {
        add(out, piece.lo, line.shift, tMin, tMax);
        add(out, piece.hi, line.shift, tMin, tMax);
      }
    }
    return out;
  }

  bool IntersectP(const Ray& ray, float tMin, float tMax) const {
    return Intersect(ray, tMin, tMax).count > 0;
  }

  // The radius of a ball about the glyph centre that holds the arrow, from its parameters
  // alone: a ray can be rejected before the axis is even decoded. Centred, the arrow spans ±s
  // along the axis; at the centre, 0…2s; across, the wider of head and shaft.
  static float BoundingRadius(float size, float shaftRatio, float headRadiusRatio, ArrowBase base) {
    const float along = (base == ArrowBase::Centred ? 1.0f : 2.0f) * size;
    const float across = size * std::max(shaftRatio, headRadiusRatio);
    return std::sqrt(along * along + across * across);
  }

  // Texture direction (geometry/texture_direction.h): the axial projection about the middle of
  // the arrow's length. v·d runs from −1 on the base disc to +1 at the apex in proportion to
  // the distance along the arrow, so the shaft carries the tail half of every texture and the
  // head end the rest; the annulus lies at its own place along the axis, not at the tail pole.
  glm::vec3 TextureDirection(const glm::vec3& p) const {
    const float half = 0.5f * length_;
    return axialTextureDirection((p - center_) - (baseOffset_ + half) * axis_, axis_, half);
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

  // The ray moved to its point nearest the glyph centre (parameters relative to `shift`), in
  // the arrow's frame: along the axis from the shaft base (ox + t·dx) and across it (qo + t·qd).
  struct Line {
    float shift;
    float ox, dx;
    glm::vec3 qo, qd;
    float qq;         // |qd|²
    float closest2;   // the line's least squared distance from the axis (|qo|² when qq = 0)
    bool outsideRim;  // farther from the axis than the head's rim: meets neither piece
  };

  Line lineOf(const Ray& ray) const {
    Line l;
    const glm::vec3& d = ray.direction;
    const glm::vec3 rel = ray.origin - center_;
    l.shift = -glm::dot(rel, d);
    const glm::vec3 o = (rel + l.shift * d) - baseOffset_ * axis_;  // relative to the shaft base
    l.ox = glm::dot(o, axis_);
    l.dx = glm::dot(d, axis_);
    l.qo = o - l.ox * axis_;
    l.qd = d - l.dx * axis_;
    l.qq = glm::dot(l.qd, l.qd);
    if (l.qq == 0.0f) {
      l.closest2 = glm::dot(l.qo, l.qo);
    } else {
      const glm::vec3 closest = l.qo + (-glm::dot(l.qo, l.qd) / l.qq) * l.qd;
      l.closest2 = glm::dot(closest, closest);
    }
    l.outsideRim = l.closest2 > headRadius_ * headRadius_;
    return l;
  }

  Interval shaftPiece(const Line& l) const {
    return slab(l.ox, l.dx, 0.0f, joinAt_).meet(cylinder(l));
  }
  Interval headPiece(const Line& l) const {
    return slab(l.ox, l.dx, joinAt_, length_).meet(cone(l.qo, l.qd, length_ - l.ox, -l.dx));
  }

  // The union of the two pieces' intervals as crossings: one interval if they overlap.
  static void merge(const Interval& shaft, const Interval& head, float shift, float tMin,
                    float tMax, ArrowCrossings& out) {
    const Interval* first = &shaft;
    const Interval* second = &head;
    if (!first->empty() && !second->empty()) {
      if (second->lo < first->lo) std::swap(first, second);
      if (second->lo <= first->hi) {
        add(out, first->lo, shift, tMin, tMax);
        add(out, std::max(first->hi, second->hi), shift, tMin, tMax);
        return;
      }
    }
    for (const Interval* piece : {first, second}) {
      if (piece->empty()) continue;
      add(out, piece->lo, shift, tMin, tMax);
      add(out, piece->hi, shift, tMin, tMax);
    }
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
  Interval cylinder(const Line& l) const {
    const float r2 = shaftRadius_ * shaftRadius_;
    if (l.qq == 0.0f) return l.closest2 <= r2 ? Interval{} : kNowhere;
    const float disc = r2 - l.closest2;
    if (disc < 0.0f) return kNowhere;
    const float tc = -glm::dot(l.qo, l.qd) / l.qq;
    const float half = std::sqrt(disc / l.qq);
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
