// The glyph set: one record per drawn glyph, structure-of-arrays, built from a vector field by
// the filters in scene/glyph_builder.h. The tracer and the GL preview both consume it.
//
// 28 bytes per glyph: centre (3 floats), direction (octahedral, 2 × 16 bits), size, magnitude
// and colour. The colour is the filters' final word on the glyph's look: the colormap of its
// color_by quantity, times its colour jitter (§3.4), as 8-bit sRGB, plus its opacity (§2.7) as
// 8 bits, so the tracer and the GL preview need no colormap, range or visibility function of
// their own, and the preview uploads the same 28 bytes. 8-bit sRGB steps are below what the eye
// tells apart on one glyph, and the colormaps themselves are 256-entry tables.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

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

// Colour and opacity in one word: sRGB-encoded R, G, B in bits 0-7, 8-15, 16-23 and opacity in
// 24-31. `linear` is linear RGB in [0, 1] (clamped), opacity in [0, 1].
std::uint32_t packColor(const glm::vec3& linear, float opacity);
// Linear RGB and opacity back (an exact table lookup per channel).
glm::vec4 unpackColor(std::uint32_t packed);
inline float opacityOf(std::uint32_t packed) {
  constexpr float kInv255 = 1.0f / 255.0f;
  return static_cast<float>(packed >> 24) * kInv255;
}
inline constexpr std::uint32_t kOpaqueWhite = 0xffffffffu;

struct GlyphSet {
  std::vector<glm::vec3> center;
  std::vector<std::uint32_t> direction;  // encodeDirection(); kZeroDirection for zero vectors
  std::vector<float> size;               // major radius, world units
  std::vector<float> magnitude;          // |v| of the glyph's vector (a twig's length: s·|v|)
  std::vector<std::uint32_t> color;      // packColor(): colour and opacity

  std::size_t count() const { return center.size(); }
  glm::vec3 directionOf(std::size_t i) const { return decodeDirection(direction[i]); }

  void reserve(std::size_t n);
  // `dir` is unit length, or zero for an isotropic glyph; `rgba` from packColor().
  void push(const glm::vec3& c, const glm::vec3& dir, float mag, float sz, std::uint32_t rgba);
  // A glyph in opaque white: for tests and benchmarks that colour glyphs themselves.
  void push(const glm::vec3& c, const glm::vec3& dir, float mag, float sz) {
    push(c, dir, mag, sz, kOpaqueWhite);
  }
  std::size_t bytes() const;
};

}  // namespace gt::scene
