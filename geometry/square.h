// square: the billboard glyph of thesis §2.1.1, a flat square in one uniform colour facing the
// camera, a "background" for the colour map that shows no direction. Here a planar square of
// half-width s centred on the glyph centre c, with unit normal n towards the viewer and in-plane
// axes right and up taken from the camera, so the squares line up with the image.
//
// s is the glyph's size: the square is 2s wide (`[glyphs]` in docs/scene-format.md).
//
// Facing, passed by the renderer: for a perspective camera n = Square::facingFrom(c, eye), the
// unit vector from the centre to the eye (each square faces the eye); for an orthographic
// camera n = −view direction (all squares parallel to the image plane).
//
// In-plane axes: with the camera's up vector U, right = normalize(U × n) and up = n × right,
// i.e. U projected onto the plane, so a camera looking along −n with up U sees the square's
// edges along its image axes. Without U, or where U is parallel to n (or zero), the axes are
// (tangent, bitangent) of frameAround(n) (geometry/frame.h): deterministic, but not
// image-aligned. The square spans c + x·right + y·up for |x|, |y| ≤ s, edges included.
//
// The square is two-sided and has no volume: a ray crosses it once (one crossing, never two).
// Normal(p) is n, towards the viewer; for a ray arriving from behind (a shadow or ambient
// occlusion ray) FacingNormal(direction) gives n flipped to face the ray's origin. A zero facing
// vector (an eye at the centre) or a size of zero or less gives an empty shape (never hit;
// Bounds() is the centre point).
#pragma once

#include <algorithm>
#include <cmath>

#include "geometry/frame.h"
#include "geometry/ray.h"

namespace gt::geometry {

class Square {
 public:
  // The unit vector from `center` towards `eye`, zero where they coincide.
  static glm::vec3 facingFrom(const glm::vec3& center, const glm::vec3& eye) {
    const glm::vec3 v = eye - center;
    const float length = glm::length(v);
    return length > 0.0f ? v / length : glm::vec3(0.0f);
  }

  // `towardsViewer` unit length (it is normalised again here) or zero; axes from frameAround.
  Square(const glm::vec3& center, float size, const glm::vec3& towardsViewer)
      : Square(center, size, towardsViewer, glm::vec3(0.0f)) {}

  // Axes aligned with the camera: up is `cameraUp` projected onto the square's plane.
  Square(const glm::vec3& center, float size, const glm::vec3& towardsViewer,
         const glm::vec3& cameraUp)
      : center_(center), size_(size) {
    const float facingLength = glm::length(towardsViewer);
    valid_ = size > 0.0f && facingLength > 0.0f && std::isfinite(size);
    if (!valid_) {
      normal_ = glm::vec3(0.0f, 0.0f, 1.0f);
      right_ = glm::vec3(1.0f, 0.0f, 0.0f);
      up_ = glm::vec3(0.0f, 1.0f, 0.0f);
      return;
    }
    normal_ = towardsViewer / facingLength;
    const glm::vec3 right = glm::cross(cameraUp, normal_);
    const float rightLength = glm::length(right);
    // Parallel to within ~1e-6 rad (or no up at all): the projection has no direction left.
    if (rightLength > 1e-6f * glm::length(cameraUp)) {
      right_ = right / rightLength;
      up_ = glm::cross(normal_, right_);
    } else {
      const Frame frame = frameAround(normal_);
      right_ = frame.tangent;
      up_ = frame.bitangent;
    }
  }

  // Exact: the box of the four corners.
  Bounds3 Bounds() const {
    if (!valid_) return {center_, center_};
    glm::vec3 lower = Corner(0), upper = lower;
    for (int i = 1; i < 4; ++i) {
      lower = glm::min(lower, Corner(i));
      upper = glm::max(upper, Corner(i));
    }
    return {lower, upper};
  }

  // The crossing of the plane in (tMin, tMax) when it falls within the square; a ray in the
  // plane never crosses it.
  Crossings Intersect(const Ray& ray, float tMin, float tMax) const {
    Crossings out;
    if (!valid_) return out;
    const float rate = glm::dot(normal_, ray.direction);
    if (rate == 0.0f) return out;
    const glm::vec3 rel = ray.origin - center_;
    const float t = -glm::dot(normal_, rel) / rate;
    if (!(t > tMin && t < tMax)) return out;
    const glm::vec3 q = rel + t * ray.direction;
    if (std::abs(glm::dot(q, right_)) <= size_ && std::abs(glm::dot(q, up_)) <= size_) out.add(t);
    return out;
  }

  bool IntersectP(const Ray& ray, float tMin, float tMax) const {
    return Intersect(ray, tMin, tMax).count > 0;
  }

  // The normal towards the viewer, everywhere on the square.
  glm::vec3 Normal(const glm::vec3& /*p*/) const { return normal_; }
  // The normal flipped, if need be, to face where a ray of this direction came from.
  glm::vec3 FacingNormal(const glm::vec3& direction) const {
    return glm::dot(normal_, direction) > 0.0f ? -normal_ : normal_;
  }

  // Corner i: c + (±s)·right + (±s)·up, counter-clockwise seen from the viewer from (−s, −s).
  glm::vec3 Corner(int i) const {
    const float x = (i == 1 || i == 2) ? size_ : -size_;
    const float y = (i >= 2) ? size_ : -size_;
    return center_ + x * right_ + y * up_;
  }

  const glm::vec3& center() const { return center_; }
  float size() const { return size_; }
  const glm::vec3& normal() const { return normal_; }
  const glm::vec3& right() const { return right_; }
  const glm::vec3& up() const { return up_; }
  bool empty() const { return !valid_; }

 private:
  glm::vec3 center_;
  float size_;
  bool valid_;
  glm::vec3 normal_;
  glm::vec3 right_;
  glm::vec3 up_;
};

}  // namespace gt::geometry
