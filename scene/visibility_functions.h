// Visibility functions beyond the smooth operators, and colour jitter: pure per-glyph functions
// of the thesis's §2.5.2 (Bézier editor), §2.5.3 (linear history), §2.5.4 (orientation
// difference) and §3.4 (colour jitter). §2.5.1's operators live in scene/glyph_builder.h.
//
// Every visibility function returns a value in [0, 1] (§2.6: "one scalar value of visibility in
// the range 0 to 1"); a non-finite input or result gives 0, i.e. the glyph is not drawn, which is
// what buildGlyphs already does with non-finite vectors. Magnitudes are passed normalized,
// x = |v| / magnitude_max, the same x as §2.5.1, so every parameter below is dimensionless.
//
// | function / parameter          | default            | range               | thesis   |
// |-------------------------------|--------------------|---------------------|----------|
// | bezier: control points        | (0,0), (1,1)       | 2..8 points in      | §2.5.2   |
// |                               | (identity)         | [0,1]², x0 = 0,     |          |
// |                               |                    | xn = 1, x non-desc. |          |
// | linear history: p             | 1                  | > 0                 | §2.5.3   |
// | linear history: s             | 1                  | >= 0                | §2.5.3   |
// | linear history: c             | 0                  | finite              | §2.5.3   |
// | orientation difference:metric | "spherical"        | "spherical","angle" | §2.5.4   |
// | colour jitter: amount         | 0 (off)            | [0, 1]              | §3.4     |
//
// The thesis gives no values for p, s, c or the colour-jitter amount; the defaults make
// linear history r = |d| (the bare prediction error, 0 on a linear ramp) and leave colour
// jitter off, as position jitter (§2.3) is off by default.
//
// Scene keys ([glyphs] `scale` picks the visibility function, §2.5.1's operators included):
//
//   [glyphs]
//   scale = "bezier"                                   # §2.5.2
//   bezier = [[0.0, 0.0], [0.4, 0.05], [0.7, 0.9], [1.0, 1.0]]
//
//   [glyphs]
//   scale = "linear_history"                           # §2.5.3
//   history = { p = 1.0, s = 8.0, c = 0.0 }
//
//   [glyphs]
//   scale = "orientation_difference"                   # §2.5.4
//   orientation_difference = { metric = "spherical" }  # or "angle"
//
//   [glyphs]
//   color_jitter = 0.1                                 # §3.4: brightness × [0.9, 1.1]
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace gt::scene {

// ---------------------------------------------------------------------------------------------
// §2.5.2 Bézier editor: the user sketches visibility (y, 0..1) against normalized magnitude
// (x, 0..1) as one Bézier curve of degree n = points − 1 over its control points.

inline constexpr std::size_t kBezierMinPoints = 2;  // a straight line: the least curve there is
// Ours, not the thesis's: beyond degree 7 a single Bézier curve's control points pull on the
// curve so weakly that sketching with them stops being intuitive.
inline constexpr std::size_t kBezierMaxPoints = 8;

struct BezierParams {
  std::vector<glm::dvec2> points{{0.0, 0.0}, {1.0, 1.0}};

  bool operator==(const BezierParams&) const = default;
};

// "" when `params` is usable, otherwise a sentence saying which control point is wrong and why
// (for the parser to report). Usable means: kBezierMinPoints..kBezierMaxPoints finite points in
// the unit square, the first at x = 0 and the last at x = 1 (so the curve spans every
// magnitude), and x never decreasing from one control point to the next. The last condition
// makes x(t) strictly increasing on (0, 1) (its derivative is a Bernstein sum of the x steps,
// all >= 0 and not all 0), so each magnitude has exactly one visibility. It is sufficient, not
// necessary: a few control polygons that double back still give a monotone curve, but
// rejecting them keeps the rule one the user can check by eye.
std::string validateBezier(const BezierParams& params);

// y(t) at the t where x(t) = clamp(normalizedMagnitude, 0, 1), clamped to [0, 1]. `params` must
// have passed validateBezier (otherwise the result is some point of the curve, never UB).
// x(t) is inverted by Newton's method safeguarded with bisection, to ~1e-15 in x.
float bezierVisibility(double normalizedMagnitude, const BezierParams& params = {});

// ---------------------------------------------------------------------------------------------
// §2.5.3 Linear history: hide what a straight line through the two previous timesteps
// predicts. In the thesis's notation, with t_1 two timesteps back, t_0 one back and t_2 now:
//   t'_2 = 2·t_0 − t_1,   d = t_2 − t'_2,   r = |d^p|·s + c,
// with |d^p| read as |d|^p (equal wherever d^p is real; d < 0 with fractional p has no real
// d^p). Result: clamp(r, 0, 1).

struct LinearHistoryParams {
  double p = 1.0;  // §2.5.3 exponent
  double s = 1.0;  // §2.5.3 gain
  double c = 0.0;  // §2.5.3 offset; < 0 hides small surprises, > 0 shows every glyph a little

  bool operator==(const LinearHistoryParams&) const = default;
};

// "" or the reason `params` is unusable: p must be > 0 (p <= 0 makes 0^p 1 or infinite, so a
// perfect prediction would show), s >= 0, and all three finite.
std::string validateLinearHistory(const LinearHistoryParams& params);

// t'_2 = 2·t_0 − t_1: the value at the current timestep on the line through the two before.
double linearHistoryPrediction(double twoBack, double oneBack);

// Arguments in time order: twoBack = t_1, oneBack = t_0, current = t_2 of §2.5.3, each a
// normalized magnitude |v|/magnitude_max. Where fewer than two earlier timesteps exist, pass the
// earliest one available for the missing ones (t_1 = t_0 = t_2 gives d = 0, r = c).
float linearHistoryVisibility(double twoBack, double oneBack, double current,
                              const LinearHistoryParams& params = {});

// ---------------------------------------------------------------------------------------------
// §2.5.4 Orientation difference: how far the direction moved since the previous timestep.
//
// "spherical" (the thesis): with azimuth θ = atan2(y, x) ∈ (−π, π] (the thesis's arctan(y/x),
// taken over all four quadrants; 0 on the z axis, where it is undefined, whatever the signs of
// the zero components) and polar angle φ = arccos(z/r) ∈ [0, π],
//   mag = |⟨φ, θ⟩ − ⟨φ', θ'⟩|,
// where the θ difference is the shortest way round the circle, in [0, π], so directions either
// side of the ±π cut (the negative x axis) are close, as they are. mag ∈ [0, π√2] and the
// result is mag / (π√2). Inherited from spherical coordinates: the value is not a function of the
// angle between the vectors. Opposite vectors give sqrt((π − 2φ)² + π²)/(π√2) ∈ [1/√2, 1) (1/√2
// for horizontal ones), some non-opposite pairs give more, and near the poles (z axis) a tiny
// change can move θ by up to π — the "mathematical noise" §2.5.4 reports.
//
// "angle" (ours): the angle between the vectors over π, i.e. 0 for equal directions and 1 for
// opposite ones, with no pole artefacts; the measure the thesis's footnote 2 says it avoided only
// to save memory.
//
// A zero or non-finite vector (either one) has no direction, so it gives 0: a glyph whose
// orientation is undefined is not treated as having turned.

enum class OrientationMetric { Spherical, Angle };

// §2.5.4: sqrt(Δφ² + Δθ²) with Δφ ∈ [0, π] and |Δθ| ∈ [0, π] is at most π√2.
inline constexpr double kOrientationSphericalMax = 4.44288293815836624702;  // π·√2

struct OrientationDifferenceParams {
  OrientationMetric metric = OrientationMetric::Spherical;  // §2.5.4

  bool operator==(const OrientationDifferenceParams&) const = default;
};

struct SphericalAngles {
  double polar;    // φ = arccos(z/r) ∈ [0, π]
  double azimuth;  // θ = atan2(y, x) ∈ (−π, π]
};

// §2.5.4's conversion, or nullopt for a zero or non-finite vector. φ is computed as
// atan2(hypot(x, y), z), equal to arccos(z/r) but accurate near the poles. A caller that
// wants the thesis's two-floats-per-glyph history can keep these instead of the vectors.
std::optional<SphericalAngles> sphericalAngles(const glm::vec3& v);

float orientationDifferenceVisibility(const glm::vec3& previous, const glm::vec3& current,
                                      const OrientationDifferenceParams& params = {});

// ---------------------------------------------------------------------------------------------
// §3.4 Colour jitter: a per-glyph brightness multiplier 1 + amount·u, u uniform on [−1, 1],
// so the factor lies in [1 − amount, 1 + amount] with mean 1. Its only entropy is the glyph's
// place in the data (§3.4: "unique per glyph, not change per frame, not change per timestep,
// not change per orientation", and not with the camera) and the scene seed. Multiply the glyph's
// linear RGB by it.
//
// §3.4 used a linear congruential generator seeded with the position; we hash instead
// (splitmix64), because an LCG's first output is an affine function of its seed, so glyphs in
// a row would get brightnesses in arithmetic progression (stripes) rather than noise. The hash
// stream differs from jitterOffset's (scene/glyph_builder.h), so a glyph's brightness does not
// follow its position offset.

inline constexpr double kColorJitterMaxAmount = 1.0;  // keeps the factor >= 0

struct ColorJitterParams {
  double amount = 0.0;  // 0: off (§3.4 found the noise can distract; AO supplants it)

  bool operator==(const ColorJitterParams&) const = default;
};

// "" or why `params` is unusable: amount must be in [0, kColorJitterMaxAmount].
std::string validateColorJitter(const ColorJitterParams& params);

// Keyed by the data-point index (the order the data source yields points, as jitterOffset).
float colorJitterFactor(std::uint64_t pointIndex, std::uint64_t seed, double amount);

// Keyed by the grid position (i, j, k) itself, for callers that name glyphs by grid cell
// rather than by read order (so a reader that changes the point order keeps the pattern).
float colorJitterFactor(const glm::ivec3& gridIndex, std::uint64_t seed, double amount);

}  // namespace gt::scene
