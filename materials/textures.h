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
#pragma once

#include <glm/vec3.hpp>

namespace gt::materials {

struct DipoleParams {
  float exponent;  // s, the dipole attenuation of §5.4.1
  float ka;        // weight of the base colour
  float kd;        // weight of the diffuse-like term I_d = v·n
  float ks;        // weight of the specular-like term I_s = I_d^s
};

// Thesis §5.4.1: sphere s=10, Ka=0.8, Kd=0.3, Ks=0.8; ellipsoid s=100, Ka=0.7, Kd=0.4, Ks=0.6.
inline constexpr DipoleParams kSphereDipole{10.0f, 0.8f, 0.3f, 0.8f};
inline constexpr DipoleParams kEllipsoidDipole{100.0f, 0.7f, 0.4f, 0.6f};

// Does the texture want the scene's lighting applied on top (flat does not)?
enum class TextureKind { Flat, Diffuse, Dipole };
bool isLit(TextureKind kind);

// Dipole texture of §5.4.1: color = Ka·c + Kd·I_d + Ks·I_s, I_d = v·n, I_s = I_d^s, with both
// terms negated on the dark side (v·n < 0) and the result clamped to [0, 1].
// `direction` is the unit glyph direction; a zero direction has no poles and yields Ka·c.
// Works in linear RGB.
glm::vec3 dipole(const DipoleParams& params, const glm::vec3& normal, const glm::vec3& direction,
                 const glm::vec3& base);

// One entry point for the integrator.
glm::vec3 textureColor(TextureKind kind, const DipoleParams& params, const glm::vec3& normal,
                       const glm::vec3& direction, const glm::vec3& base);

}  // namespace gt::materials
