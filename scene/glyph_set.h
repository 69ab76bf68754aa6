// The glyph set: one record per drawn glyph, structure-of-arrays, built from a vector field by
// the filters in scene/filters.h. The tracer and the GL preview both consume it.
//
// 24 bytes per glyph: centre (3 floats), direction (octahedral, 2 × 16 bits), size and
// magnitude. Colour is not stored: it is the colour mapping (materials/colormap.h) applied to
// the magnitude at shading time, which keeps a million glyphs plus their BVH within 128 bytes
// per glyph at peak (docs/performance.md) and lets the preview upload the same 24 bytes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace gt::scene {

// Octahedral encoding of unit vectors (Cigolle et al., "A Survey of Efficient Representations
// for Independent Unit Vectors", JCGT 2014) in 2 × 16 bits: worst-case error under 1e-4 rad
// (0.006°; measured 0.0036°). kZeroDirection marks a zero vector (an isotropic glyph); no unit
// vector encodes to it.
inline constexpr std::uint32_t kZeroDirection = 0xffffffffu;

std::uint32_t encodeDirection(const glm::vec3& unitOrZero);

inline glm::vec3 decodeDirection(std::uint32_t code) {
  if (code == kZeroDirection) return glm::vec3(0.0f);
  constexpr float kScale = 1.0f / 32767.0f;
  const auto qx = static_cast<std::int16_t>(code & 0xffffu);
  const auto qy = static_cast<std::int16_t>(code >> 16);
  glm::vec2 e(static_cast<float>(qx) * kScale, static_cast<float>(qy) * kScale);
  glm::vec3 v(e.x, e.y, 1.0f - std::abs(e.x) - std::abs(e.y));
  // Fold the lower hemisphere back (Rune Stubbe's branch-light form).
  const float t = std::max(-v.z, 0.0f);
  v.x += v.x >= 0.0f ? -t : t;
  v.y += v.y >= 0.0f ? -t : t;
  return glm::normalize(v);
}

struct GlyphSet {
  std::vector<glm::vec3> center;
  std::vector<std::uint32_t> direction;  // encodeDirection(); kZeroDirection for zero vectors
  std::vector<float> size;               // major radius, world units
  std::vector<float> magnitude;          // |v|: what the colour mapping reads

  std::size_t count() const { return center.size(); }
  glm::vec3 directionOf(std::size_t i) const { return decodeDirection(direction[i]); }

  void reserve(std::size_t n);
  // `dir` is unit length, or zero for an isotropic glyph.
  void push(const glm::vec3& c, const glm::vec3& dir, float mag, float sz);
  std::size_t bytes() const;
};

}  // namespace gt::scene
