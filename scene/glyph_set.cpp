#include "scene/glyph_set.h"

namespace gt::scene {

std::uint32_t encodeDirection(const glm::vec3& v) {
  const float l1 = std::abs(v.x) + std::abs(v.y) + std::abs(v.z);
  if (!(l1 > 0.0f)) return kZeroDirection;
  glm::vec2 e(v.x / l1, v.y / l1);
  if (v.z < 0.0f) {
    const glm::vec2 folded((1.0f - std::abs(e.y)) * (e.x >= 0.0f ? 1.0f : -1.0f),
                           (1.0f - std::abs(e.x)) * (e.y >= 0.0f ? 1.0f : -1.0f));
    e = folded;
  }
  constexpr float kScale = 32767.0f;
  const auto qx = static_cast<std::int16_t>(std::lround(std::clamp(e.x, -1.0f, 1.0f) * kScale));
  const auto qy = static_cast<std::int16_t>(std::lround(std::clamp(e.y, -1.0f, 1.0f) * kScale));
  // (−1, −1) in 16 bits is the all-ones word reserved for zero vectors; move that one real
  // direction by one quantum so the two never collide.
  const std::uint32_t code = static_cast<std::uint16_t>(qx) |
                             (static_cast<std::uint32_t>(static_cast<std::uint16_t>(qy)) << 16);
  return code == kZeroDirection ? (code & 0xfffffffeu) : code;
}

void GlyphSet::reserve(std::size_t n) {
  center.reserve(n);
  direction.reserve(n);
  size.reserve(n);
  magnitude.reserve(n);
}

void GlyphSet::push(const glm::vec3& c, const glm::vec3& dir, float mag, float sz) {
  center.push_back(c);
  direction.push_back(encodeDirection(dir));
  size.push_back(sz);
  magnitude.push_back(mag);
}

std::size_t GlyphSet::bytes() const {
  return center.capacity() * sizeof(glm::vec3) + direction.capacity() * sizeof(std::uint32_t) +
         size.capacity() * sizeof(float) + magnitude.capacity() * sizeof(float);
}

}  // namespace gt::scene
