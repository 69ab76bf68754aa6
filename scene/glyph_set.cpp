#include "scene/glyph_set.h"

#include <array>

#include "materials/colormap.h"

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

namespace {

constexpr float kByteMax = 255.0f;

std::uint32_t toByte(float unit) {
  const float c = std::clamp(std::isnan(unit) ? 0.0f : unit, 0.0f, 1.0f);
  return static_cast<std::uint32_t>(std::lround(c * kByteMax));
}

// sRGB byte → linear, for the 256 codes; built once, read by every shaded hit.
const std::array<float, 256>& linearOfSrgbByte() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (std::size_t i = 0; i < t.size(); ++i)
      t[i] = materials::srgbToLinear(static_cast<float>(i) / kByteMax);
    return t;
  }();
  return table;
}

}  // namespace

std::uint32_t packColor(const glm::vec3& linear, float opacity) {
  return toByte(materials::linearToSrgb(std::clamp(linear.r, 0.0f, 1.0f))) |
         toByte(materials::linearToSrgb(std::clamp(linear.g, 0.0f, 1.0f))) << 8 |
         toByte(materials::linearToSrgb(std::clamp(linear.b, 0.0f, 1.0f))) << 16 |
         toByte(opacity) << 24;
}

glm::vec4 unpackColor(std::uint32_t packed) {
  const auto& t = linearOfSrgbByte();
  constexpr std::uint32_t kByte = 0xffu;
  return {t[packed & kByte], t[(packed >> 8) & kByte], t[(packed >> 16) & kByte],
          opacityOf(packed)};
}

void GlyphSet::reserve(std::size_t n) {
  center.reserve(n);
  direction.reserve(n);
  size.reserve(n);
  magnitude.reserve(n);
  color.reserve(n);
}

void GlyphSet::push(const glm::vec3& c, const glm::vec3& dir, float mag, float sz,
                    std::uint32_t rgba) {
  center.push_back(c);
  direction.push_back(encodeDirection(dir));
  size.push_back(sz);
  magnitude.push_back(mag);
  color.push_back(rgba);
}

std::size_t GlyphSet::bytes() const {
  return center.capacity() * sizeof(glm::vec3) + direction.capacity() * sizeof(std::uint32_t) +
         size.capacity() * sizeof(float) + magnitude.capacity() * sizeof(float) +
         color.capacity() * sizeof(std::uint32_t);
}

}  // namespace gt::scene
