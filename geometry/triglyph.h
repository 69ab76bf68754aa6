// triglyph: the oriented glyph of thesis §2.1.6, made to fix the twig's (§2.1.5) lack of body: a
// triangular prism along the vector with two triangles as caps and the body filled between, drawn
// cel-shaded with dark edges. Here it is an exact convex polytope of five planes: a tail cap at
// c − s·a, a head cap at c + s·a, and three planar (trapezoid) side faces. Each cross-section is
// an equilateral triangle whose circumradius runs linearly from r0 = s·radius_ratio at the tail
// to r1 = r0·taper at the head, so taper < 1 narrows the glyph towards the head and shows which
// way the vector points.
//
// s is the glyph's size; taper 1 is a straight prism. Keys, defaults and ranges:
// `[glyphs.triglyph]` in docs/scene-format.md.
//
// Orientation around the axis, a function of the axis alone: with (t, b, a) = frameAround(a)
// (geometry/frame.h, Duff et al.'s branchless basis), vertex k ∈ {0, 1, 2} of each cap points
// along u_k = cos(2πk/3)·t + sin(2πk/3)·b, so vertex 0 of both caps lies in the (a, t) half
// plane. The same axis therefore gives the same triangle at any centre and size (−0 and +0 in
// a.z alike, as frameAround has it); like the frame, the rotation jumps where a.z changes sign
// (neighbouring glyphs either side of the horizontal may be turned differently).
//
// Vertices: Vertex(k) = c − s·a + r0·u_k (tail), Vertex(3 + k) = c + s·a + r1·u_k (head). Side
// face k spans vertices k, k+1 (mod 3) of both caps; its outward normal lies between u_k and
// u_{k+1}, tilted towards the head by (r0 − r1)/(4s) before normalising.
//
// EdgeDistance(p) is the distance from p to the nearest edge of the face p lies on, divided by s:
// 0 on every edge, growing linearly into the face (at the tail cap's centroid it is
// radius_ratio / 2, at the head cap's radius_ratio·taper / 2). The renderer darkens the glyph
// where it is below a width to draw the cel-shaded outlines of §2.1.6; dividing by s keeps the
// outline a fixed fraction of the glyph at any scale.
//
// A zero direction (zero vector) gives an empty shape, as for the arrow: a triglyph without a
// direction would show one that is not there. Non-positive size, radius_ratio or taper are empty
// too (never hit; Bounds() is the centre point). taper > 1 is allowed and widens the head.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/frame.h"
#include "geometry/ray.h"
#include "geometry/texture_direction.h"

namespace gt::geometry {

class Triglyph {
 public:
  // Face indices: the planes Normal() and FaceAt() choose between.
  enum class Face { TailCap = 0, HeadCap = 1, Side0 = 2, Side1 = 3, Side2 = 4 };
  static constexpr int kFaceCount = 5;
  static constexpr int kVertexCount = 6;

  // `axis` unit length or exactly zero; `size` is half the cap-to-cap length. The proportions'
  // defaults are the scene's (scene::TriglyphSettings).
  Triglyph(const glm::vec3& center, const glm::vec3& axis, float size, float radiusRatio,
           float taper)
      : center_(center), axis_(axis), size_(size) {
    valid_ = size > 0.0f && radiusRatio > 0.0f && taper > 0.0f && glm::dot(axis, axis) > 0.0f &&
             std::isfinite(size * radiusRatio * taper);
    if (!valid_) {
      axis_ = glm::vec3(0.0f, 0.0f, 1.0f);
      for (glm::vec3& v : vertices_) v = glm::vec3(0.0f);
      for (int i = 0; i < kFaceCount; ++i) normals_[i] = glm::vec3(0.0f), offsets_[i] = -1.0f;
      return;
    }
    const Frame frame = frameAround(axis);
    const float r0 = size * radiusRatio;
    const float r1 = r0 * taper;
    constexpr float kHalfRoot3 = 0.866025403784438647f;
    const glm::vec3 u[3] = {frame.tangent, -0.5f * frame.tangent + kHalfRoot3 * frame.bitangent,
                            -0.5f * frame.tangent - kHalfRoot3 * frame.bitangent};
    for (int k = 0; k < 3; ++k) {
      vertices_[k] = -size * axis_ + r0 * u[k];
      vertices_[3 + k] = size * axis_ + r1 * u[k];
    }
    normals_[0] = -axis_;
    offsets_[0] = size;
    normals_[1] = axis_;
    offsets_[1] = size;
    // Side k in the (along a, towards its edge midpoint m) half plane: the edge runs from
    // (−s, r0/2) to (s, r1/2), so m·q + a·q·(r0 − r1)/(4s) ≤ (r0 + r1)/4. The tilt and the
    // offset are written in the ratios so they stay scale-free.
    const float tilt = radiusRatio * (1.0f - taper) / 4.0f;
    const float norm = std::sqrt(1.0f + tilt * tilt);
    const glm::vec3 mid[3] = {-u[2], -u[0], -u[1]};  // between u_k and u_{k+1}
    for (int k = 0; k < 3; ++k) {
      normals_[2 + k] = glm::normalize(mid[k] + tilt * axis_);
      offsets_[2 + k] = size * (radiusRatio * (1.0f + taper) / 4.0f) / norm;
    }
  }

  // Exact: the box of the six vertices (a polytope's extremes are at vertices).
  Bounds3 Bounds() const {
    glm::vec3 lower = center_, upper = center_;
    if (!valid_) return {lower, upper};
    lower = upper = Vertex(0);
    for (int i = 1; i < kVertexCount; ++i) {
      lower = glm::min(lower, Vertex(i));
      upper = glm::max(upper, Vertex(i));
    }
    return {lower, upper};
  }

  // Entry and exit in (tMin, tMax), by clipping the line against the five half-spaces n·q ≤ h
  // (Kay and Kajiya's slabs): entry = the largest t where the line enters a half-space, exit =
  // the smallest where it leaves one. A line parallel to a plane and outside it misses; a chord
  // of zero length (a line through an edge or vertex only) is dropped. The line is first moved
  // to its point nearest the centre, so each plane test sees glyph-sized numbers and sizes
  // 1e-3…1e5 seen from far keep their relative precision.
  Crossings Intersect(const Ray& ray, float tMin, float tMax) const {
    Crossings out;
    if (!valid_) return out;
    const glm::vec3& d = ray.direction;
    const glm::vec3 rel = ray.origin - center_;
    const float shift = -glm::dot(rel, d);
    const glm::vec3 o = rel + shift * d;
    float enter = -std::numeric_limits<float>::infinity();
    float exit = std::numeric_limits<float>::infinity();
    for (int i = 0; i < kFaceCount; ++i) {
      const float rate = glm::dot(normals_[i], d);
      const float room = offsets_[i] - glm::dot(normals_[i], o);
      if (rate == 0.0f) {
        if (room < 0.0f) return out;
        continue;
      }
      const float t = room / rate;
      if (rate < 0.0f) {
        enter = std::max(enter, t);
      } else {
        exit = std::min(exit, t);
      }
    }
    if (!(enter < exit)) return out;
    const float t0 = enter + shift, t1 = exit + shift;
    if (t0 > tMin && t0 < tMax) out.add(t0);
    if (t1 > tMin && t1 < tMax && t1 != t0) out.add(t1);
    return out;
  }

  bool IntersectP(const Ray& ray, float tMin, float tMax) const {
    return Intersect(ray, tMin, tMax).count > 0;
  }

  // The radius of a ball about the centre that holds the triglyph, from its parameters alone
  // (the vertices of the wider cap are the farthest points): a ray can be rejected before the
  // axis is even decoded.
  static float BoundingRadius(float size, float radiusRatio, float taper) {
    const float across = radiusRatio * std::max(1.0f, taper);
    return size * std::sqrt(1.0f + across * across);
  }

  // Texture direction (geometry/texture_direction.h): the axial projection about the centre
  // over the half-length s. v·d runs from −1 on the tail cap to +1 on the head cap in
  // proportion to the distance along the axis, the same on all three side faces, so bands are
  // planes across the prism; each cap lies at its pole (the head cap is where the cross's arms
  // meet, the tail cap is the dark end).
  glm::vec3 TextureDirection(const glm::vec3& p) const {
    return axialTextureDirection(p - center_, axis_, size_);
  }

  // The face p lies on: the plane with the largest signed distance n·(p − c) − h, which for a
  // point on or inside the solid is its nearest face.
  Face FaceAt(const glm::vec3& p) const {
    const glm::vec3 q = p - center_;
    int best = 0;
    float bestDistance = -std::numeric_limits<float>::infinity();
    for (int i = 0; i < kFaceCount; ++i) {
      const float distance = glm::dot(normals_[i], q) - offsets_[i];
      if (distance > bestDistance) bestDistance = distance, best = i;
    }
    return static_cast<Face>(best);
  }

  // Outward unit normal of the face p lies on (FaceAt): flat shading per face.
  glm::vec3 Normal(const glm::vec3& p) const { return normals_[int(FaceAt(p))]; }

  // Distance from p to the nearest edge of the face p lies on, divided by size: 0 on the edges,
  // the in-face distance to the face's boundary for points on it. 0 for an empty shape.
  float EdgeDistance(const glm::vec3& p) const {
    if (!valid_) return 0.0f;
    const glm::vec3 q = p - center_;
    const int face = int(FaceAt(p));
    float best = std::numeric_limits<float>::infinity();
    auto edge = [&](int i, int j) {
      best = std::min(best, segmentDistance(q, vertices_[i], vertices_[j]));
    };
    if (face < 2) {
      const int first = face == 0 ? 0 : 3;
      for (int k = 0; k < 3; ++k) edge(first + k, first + (k + 1) % 3);
    } else {
      const int k = face - 2, next = (k + 1) % 3;
      edge(k, next);
      edge(3 + k, 3 + next);
      edge(k, 3 + k);
      edge(next, 3 + next);
    }
    return best / size_;
  }

  // World position of vertex i: 0..2 on the tail cap, 3..5 on the head cap (see above).
  glm::vec3 Vertex(int i) const { return center_ + vertices_[i]; }
  // Outward unit normal of face f, and its plane's distance from the centre.
  const glm::vec3& FaceNormal(Face f) const { return normals_[int(f)]; }
  float FaceOffset(Face f) const { return offsets_[int(f)]; }

  const glm::vec3& center() const { return center_; }
  const glm::vec3& axis() const { return axis_; }
  float size() const { return size_; }
  bool empty() const { return !valid_; }

 private:
  static float segmentDistance(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b) {
    const glm::vec3 e = b - a;
    const float len2 = glm::dot(e, e);
    const float s = len2 > 0.0f ? std::clamp(glm::dot(p - a, e) / len2, 0.0f, 1.0f) : 0.0f;
    return glm::length(p - (a + s * e));
  }

  glm::vec3 center_;
  glm::vec3 axis_;
  float size_;
  bool valid_;
  glm::vec3 vertices_[kVertexCount];  // relative to the centre
  glm::vec3 normals_[kFaceCount];     // outward unit normals, indexed by Face
  float offsets_[kFaceCount];         // n·(p − c) ≤ offset inside
};

}  // namespace gt::geometry
