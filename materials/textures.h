// Procedural glyph textures as pure functions of the surface normal, the glyph's direction and
// its base colour. The GL preview will carry GLSL twins of these beside this file.
//
// | texture | thesis  | parameters                        |
// |---------|---------|-----------------------------------|
// | flat    | §2.2.1  | none: the base colour, unlit      |
// | diffuse | §2.2.2  | none: the base colour, lit        |
// | dipole  | §2.2.4, §5.4.1 | exponent s, Ka, Kd, Ks (per shape defaults) |
//
//   [glyphs]
//   texture = "dipole"
//   [glyphs.dipole]   # optional: the thesis values for the shape are the defaults
//   exponent = 100
//   ka = 0.7
//   kd = 0.4
//   ks = 0.6
//
// Everything here is inline: textureColor() runs once per shaded sample, and keeping it visible
// to the integrator lets the compiler fold the dispatch and the per-shape constants.
#pragma once

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace gt::materials {

struct DipoleParams {
  float exponent;  // s, the dipole attenuation of §5.4.1; expected > 0
  float ka;        // weight of the base colour
  float kd;        // weight of the diffuse-like term I_d = v·n
  float ks;        // weight of the specular-like term I_s = I_d^s
};

// Thesis §5.4.1: sphere s=10, Ka=0.8, Kd=0.3, Ks=0.8; ellipsoid s=100, Ka=0.7, Kd=0.4, Ks=0.6.
inline constexpr DipoleParams kSphereDipole{10.0f, 0.8f, 0.3f, 0.8f};
inline constexpr DipoleParams kEllipsoidDipole{100.0f, 0.7f, 0.4f, 0.6f};

// Does the texture want the scene's lighting applied on top (flat does not)?
enum class TextureKind { Flat, Diffuse, Dipole };
inline bool isLit(TextureKind kind) {
  return kind != TextureKind::Flat;
}

namespace detail {
// Clamp to [0, 1] with NaN going to 0: NaN fails `x > 0`, where std::clamp would pass it on.
inline float saturate(float x) {
  return x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;
}
inline glm::vec3 saturate(const glm::vec3& c) {
  return {saturate(c.r), saturate(c.g), saturate(c.b)};
}
}  // namespace detail

// Dipole texture of §5.4.1: color = Ka·c + Kd·I_d + Ks·I_s, I_d = v·n, I_s = I_d^s, with both
// terms negated on the dark side (v·n < 0: I_d = v·n, I_s = -|v·n|^s) and the result clamped
// to [0, 1] per channel. The glyph is brightest where the normal points along the direction
// and, with the thesis weights (Kd + Ks >= Ka), black at the opposite pole.
// `normal` and `direction` are unit vectors; works in linear RGB.
//
// A zero direction (an isotropic glyph, |v| = 0) has no poles: it returns the base colour,
// clamped, i.e. it looks like the diffuse texture rather than like the dipole's equator (Ka·c),
// so a vanishing vector reads as "no direction" instead of as a dimmed glyph.
// NaN anywhere in the normal or direction also yields the clamped base colour, and NaN base
// channels come out as 0, so a bad sample never poisons the image with NaN.
inline glm::vec3 dipole(const DipoleParams& params, const glm::vec3& normal,
                        const glm::vec3& direction, const glm::vec3& base) {
  const float id = glm::dot(direction, normal);
  if (glm::dot(direction, direction) == 0.0f || std::isnan(id)) return detail::saturate(base);
  // Unit inputs can still give |v·n| a few ulps above 1; s = 100 would turn that into a
  // visible overshoot of the pole before the clamp.
  const float d = id < -1.0f ? -1.0f : (id > 1.0f ? 1.0f : id);
  const float attenuated = std::pow(std::abs(d), params.exponent);
  const float is = d < 0.0f ? -attenuated : attenuated;
  return detail::saturate(params.ka * base + glm::vec3(params.kd * d + params.ks * is));
}

// One entry point for the integrator. Flat and diffuse return the base colour untouched; they
// differ only in isLit().
inline glm::vec3 textureColor(TextureKind kind, const DipoleParams& params, const glm::vec3& normal,
                              const glm::vec3& direction, const glm::vec3& base) {
  switch (kind) {
    case TextureKind::Flat:
    case TextureKind::Diffuse:
      return base;
    case TextureKind::Dipole:
      return dipole(params, normal, direction, base);
  }
  return base;  // out-of-range enum value cast in from a file: fall back to the plain colour
}

}  // namespace gt::materials
