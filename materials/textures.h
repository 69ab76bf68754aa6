// Procedural glyph textures as pure functions of a unit texture direction, the glyph's direction
// and its base colour. The texture direction (the parameter called `normal` below, n in the
// thesis) is the surface normal on smooth shapes and the axial projection of the hit point on
// arrows, triglyphs and twigs (geometry/texture_direction.h; docs/rendering.md has the table);
// the lighting never sees it. materials/textures.glsl is the GL preview's twin of this file.
//
// flat (§2.2.1) and diffuse (§2.2.2) are the base colour, unlit and lit; dipole (§2.2.4,
// §5.4.1), cross (§2.2.5, §5.4.2) and rings (§2.2.6, §5.4.3) are below, each parameter
// documented where it is declared. The scene keys and their ranges: docs/scene-format.md
// (`[glyphs.dipole]`, `[glyphs.cross]`, `[glyphs.rings]`).
//
// Everything here is inline: textureColor() runs once per shaded sample, and keeping it visible
// to the integrator lets the compiler fold the dispatch and the per-shape constants.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "materials/texture_kind.h"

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
inline bool isLit(TextureKind kind) {
  return kind != TextureKind::Flat;
}

namespace detail {
// The projection of a unit vector on a unit one is known to a few ulps: this much is rounding.
inline constexpr float kPoleProjection = 16.0f * std::numeric_limits<float>::epsilon();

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

// ---------------------------------------------------------------------------------------------
// Cross mark texture

inline constexpr float kPi = 3.14159265358979323846f;

struct CrossParams {
  // θ_ε of §5.4.2: a normal on the head hemisphere is on an arm when its projection onto the
  // plane ⟂ v lies within this angle of ±tangent or ±bitangent. Constant in angle while the
  // projected radius shrinks to 0 at the pole, so each arm is a triangle (a lune) whose tip is
  // the pole. Values >= π/4 merge the four arms into the whole head hemisphere.
  float armAngle = 0.08f * kPi;
  // Triangle colour of §5.4.2: clamp(c·0.45 + ⟨1,1,1⟩·0.65, 0, 1), c the base colour.
  float armScale = 0.45f;
  glm::vec3 armLift{0.65f, 0.65f, 0.65f};
  // Tail spot (ours: §2.2.5 only says "a dark painted spot (similar to dipole texture)"):
  // the normals within spotAngle of -v, i.e. v·n < -cos(spotAngle), get spotColor, with a
  // hard edge like the arms. 35° is about where the sphere dipole (kSphereDipole, mid-grey
  // base) reaches black. spotAngle <= 0 disables the spot.
  float spotAngle = 35.0f * kPi / 180.0f;
  glm::vec3 spotColor{0.0f, 0.0f, 0.0f};
};

// Cross mark texture of §2.2.5 / §5.4.2. `normal` and `direction` (v) are unit vectors, or v is
// zero. `tangent` and `bitangent` are the caller's orthonormal basis (y, z) of the plane ⟂ v:
// the arms point along ±tangent and ±bitangent, so the caller decides where they lie; the
// tracer passes geometry::frameAround(v).tangent/.bitangent, the same frame the glyph geometry
// uses.
//
// Head (v·n > 0): on an arm, the triangle colour; elsewhere the base colour. Equator and tail
// (v·n <= 0) never show arms. Tail: inside the spot (v·n < -cos(spotAngle)) spotColor, else
// the base colour. At the pole itself the projection is zero (to rounding) and has no azimuth:
// it is on an arm, the arms' common tip.
//
// §5.4.2 writes the test as arccos(pos_yz·y_yz)/|pos_yz| < θ_ε against +y and +z only; we read
// it as "angle of the projected normal to the axis" and test all four half-axes, which is what
// gives the four triangles the text and Figure 2.8 describe.
//
// Like dipole(): a zero direction gives the clamped base colour (no poles, no marks), NaN in
// normal, direction, tangent or bitangent gives the clamped base colour (or, with only the
// bitangent NaN, a finite colour), NaN base channels come out as 0; the result is always in
// [0, 1].
inline glm::vec3 crossMark(const CrossParams& params, const glm::vec3& normal,
                           const glm::vec3& direction, const glm::vec3& tangent,
                           const glm::vec3& bitangent, const glm::vec3& base) {
  const float x = glm::dot(direction, normal);
  if (glm::dot(direction, direction) == 0.0f || std::isnan(x)) return detail::saturate(base);
  if (x > 0.0f) {
    // The projection of n onto the plane ⟂ v has coordinates (n·y, n·z). Folding both signs and
    // both axes together, atan2(min, max) is its angle to the nearest half-axis, in [0, π/4].
    const float py = std::abs(glm::dot(normal, tangent));
    const float pz = std::abs(glm::dot(normal, bitangent));
    const glm::vec3 onArm = detail::saturate(params.armScale * base + params.armLift);
    // At the pole the projection is rounding alone, whose angle means nothing: it is the arms'
    // common tip. (A point on a sphere; a whole flat head cap, whose texture direction is the
    // pole, geometry/texture_direction.h.)
    if (std::max(py, pz) <= detail::kPoleProjection) return onArm;
    const float offAxis = std::atan2(std::min(py, pz), std::max(py, pz));
    if (offAxis < params.armAngle) return onArm;
    return detail::saturate(base);
  }
  if (params.spotAngle > 0.0f && x < -std::cos(params.spotAngle)) {
    return detail::saturate(params.spotColor);
  }
  return detail::saturate(base);
}

// ---------------------------------------------------------------------------------------------
// Concentric ring texture

// An open interval (lo, hi) of x = v·n; hi = +inf makes a cap around the head pole.
struct RingInterval {
  float lo;
  float hi;
};

inline constexpr std::size_t kMaxRings = 8;

struct RingParams {
  // §5.4.3: 2 rings and a cap, {[-0.05, 0.25], [0.63, 0.75], [0.97, ∞]}, compared strictly
  // (x > a and x < b) as in the thesis. Only the first `count` entries are used.
  std::array<RingInterval, kMaxRings> intervals{
      {{-0.05f, 0.25f}, {0.63f, 0.75f}, {0.97f, std::numeric_limits<float>::infinity()}}};
  std::size_t count = 3;  // values above kMaxRings are read as kMaxRings
  // The "solid color" of §5.4.3 (ours: dark, so the rings read like the dipole's dark spot and
  // stay distinct for every colormap). Linear RGB; clamped on output.
  glm::vec3 color{0.05f, 0.05f, 0.05f};
};

// Concentric ring texture of §2.2.6 / §5.4.3: rings around the axis v, at positions given by
// x = v·n, the cosine between texture direction and axis (the thesis's v_x in the glyph frame).
// On a sphere, and on the shapes with an axial texture direction, that is the position along
// the axis; on an ellipsoid elongated along v the normal turns towards v only near the tips, so
// the rings crowd there. x inside any interval: the ring
// colour, else the base colour. Zero direction and NaN as for dipole(): the clamped base
// colour; the result is always in [0, 1].
inline glm::vec3 concentricRings(const RingParams& params, const glm::vec3& normal,
                                 const glm::vec3& direction, const glm::vec3& base) {
  const float x = glm::dot(direction, normal);
  if (glm::dot(direction, direction) == 0.0f || std::isnan(x)) return detail::saturate(base);
  const std::size_t count = params.count < kMaxRings ? params.count : kMaxRings;
  for (std::size_t i = 0; i < count; ++i) {
    if (x > params.intervals[i].lo && x < params.intervals[i].hi) {
      return detail::saturate(params.color);
    }
  }
  return detail::saturate(base);
}

// ---------------------------------------------------------------------------------------------
// Dispatch

// Everything the textures can be tuned with. The dipole weights depend on the glyph shape;
// the caller picks kSphereDipole or kEllipsoidDipole (the sphere's is only the default here).
struct TextureParams {
  DipoleParams dipole = kSphereDipole;
  CrossParams cross;
  RingParams rings;
};

// The entry point: `tangent`/`bitangent` are the caller's basis ⟂ `direction` (see
// crossMark); only the cross texture reads them. Flat and diffuse return the base colour
// untouched; they differ only in isLit().
inline glm::vec3 textureColor(TextureKind kind, const TextureParams& params,
                              const glm::vec3& normal, const glm::vec3& direction,
                              const glm::vec3& tangent, const glm::vec3& bitangent,
                              const glm::vec3& base) {
  switch (kind) {
    case TextureKind::Flat:
    case TextureKind::Diffuse:
      return base;
    case TextureKind::Dipole:
      return dipole(params.dipole, normal, direction, base);
    case TextureKind::Cross:
      return crossMark(params.cross, normal, direction, tangent, bitangent, base);
    case TextureKind::Rings:
      return concentricRings(params.rings, normal, direction, base);
  }
  return base;  // out-of-range enum value cast in from a file: fall back to the plain colour
}

}  // namespace gt::materials
