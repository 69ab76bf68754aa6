// Filters: the stages between a data source and the glyph set (thesis §5.2's filter chain).
//
// The last stages of the chain (scene/filter_chain.h runs the earlier ones): glyph scale and
// opacity from a visibility function (§2.5, §2.6, §2.7) of the scale_by quantity, colour from
// the color_by quantity through a colormap times the colour jitter (§3.4), and position jitter
// (§2.3). Defaults that depend on the data (glyph size, magnitude_max, colour range, AO distance,
// camera framing) are resolved here: magnitude_max defaults to the 99.5th percentile of
// |scale_by| and color_range to [0, the 99.5th percentile of color_by] (symmetric about 0 for
// signed quantities), over the frame or, with auto_range = "series", over every timestep; the
// resolved scene written into each image reproduces it exactly.
//
// Visibility of a vector v, with x = |v| / magnitude_max and s = scale_factor:
// | scale        | value (clamped to [0, 1])            | note                                 |
// |--------------|--------------------------------------|--------------------------------------|
// | linear       | s·x                                  | s is a gain                          |
// | power        | x^s                                  | s = 2: kinetic energy (Fig. 2.11)    |
// | exponential  | (e^{s·x} − 1) / (e^s − 1)            | §2.5.1's e^{s|v|}, rescaled to [0, 1]|
// | log          | log(s·x + 1) / log(s + 1)            | §2.5.1 with its footnote's +1        |
// | uniform      | 1                                    |                                      |
//
// Zero vectors (|v| = 0) have no direction: with zero_vectors = "hide" (default) they are not
// drawn; with "dot" they are drawn as isotropic spheres of kZeroDotScale × size, coloured as
// magnitude 0, with no poles (their texture shows the plain base colour). NaN or infinite
// vectors are skipped and counted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "materials/colormap.h"
#include "scene/filter_chain.h"
#include "scene/glyph_set.h"
#include "scene/scene.h"
#include "scene/vector_field.h"

namespace gt::scene {

// A zero vector drawn as a dot is this fraction of the glyph size across.
inline constexpr float kZeroDotScale = 0.25f;
// Default glyph size: half the smallest grid spacing, so neighbours at full size just touch.
inline constexpr double kDefaultSizePerSpacing = 0.5;
// Default AO distance, in glyph sizes: a few neighbours' worth of occluders.
inline constexpr double kDefaultAoDistancePerSize = 4.0;

// Quantile of the non-zero magnitudes that sets the default magnitude_max and colour range.
inline constexpr double kRobustMagnitudeQuantile = 0.995;

struct FieldStats {
  std::size_t count = 0;
  std::size_t nonFinite = 0;  // NaN or Inf in any component (or position)
  std::size_t zero = 0;
  float minMagnitude = 0.0f;  // over finite, non-zero vectors
  float maxMagnitude = 0.0f;
  // The kRobustMagnitudeQuantile quantile of those magnitudes: the default top of the scale
  // and colour ranges, so one singular sample (a point source's neighbourhood, a spike) does
  // not shrink every other glyph to nothing.
  float robustMaxMagnitude = 0.0f;
  glm::vec3 lower{0.0f};  // bounds of finite positions
  glm::vec3 upper{0.0f};
};

FieldStats computeStats(const VectorField& field);

// The data-dependent ranges of one frame (or, merged, of a series): the top of the visibility
// function's input (scale_by) and the colour range of color_by.
struct QuantityRanges {
  double scaleMax = 1.0;       // the robust quantile of |scale_by|; 1 when all are zero
  glm::dvec2 color{0.0, 1.0};  // unsigned: [0, robust max]; signed: ±robust max of |value|;
                               // a named scalar: its robust [low, high] quantiles
  void merge(const QuantityRanges& other);  // the union (series ranges)
};
QuantityRanges rangesOf(const Scene& scene, const FilteredField& frame);

// Fills every data-dependent default of `scene` (those left unset in the file).
void resolveDefaults(Scene& scene, const FilteredField& frame, const FieldStats& stats,
                     const QuantityRanges& ranges);
// Same, for a bare field: scale_by and color_by are both its magnitude.
void resolveDefaults(Scene& scene, const VectorField& field, const FieldStats& stats);
// A bare field as the filter chain would pass it on with every quantity the magnitude.
FilteredField magnitudesOf(const VectorField& field);

float visibility(ScaleMapping mapping, float scaleFactor, float normalizedMagnitude);

// Depth cues (§3.5 fog, §3.6 light attenuation). resolveDepthCue fills an enabled cue's unset
// start and end with the nearest and farthest point of the box [lower, upper] seen from `eye`
// (resolveDefaults passes the data's bounds, grown by the glyph size). depthCueFactor is 1 up to
// `start`, falls linearly to `minimum` at `end` and stays there; 1 everywhere when disabled.
void resolveDepthCue(DepthCueSettings& cue, const glm::dvec3& eye, const glm::dvec3& lower,
                     const glm::dvec3& upper);
float depthCueFactor(const DepthCueSettings& cue, double distance);

// Deterministic jitter offset in [−amount, amount]·spacing per axis, from (point index, seed).
glm::vec3 jitterOffset(std::uint64_t pointIndex, std::uint64_t seed, const glm::dvec3& spacing,
                       double amount);

// The glyph colour of the resolved scene: its colormap over color_range, or its constant colour.
materials::ColorMapping colorMappingFor(const Scene& resolved);

struct GlyphBuildReport {
  std::size_t skippedNonFinite = 0;
  std::size_t hiddenZero = 0;
  std::size_t culledSmall = 0;
  std::size_t skippedNonFiniteQuantity = 0;  // finite vector, but NaN scale or colour input
};

// `scene` must be resolved (resolveDefaults).
// `sourceIndex`, when given, receives the data-point index of each glyph (for picking and
// tests; the glyph set itself does not carry it).
GlyphSet buildGlyphs(const Scene& scene, const FilteredField& frame,
                     GlyphBuildReport* report = nullptr,
                     std::vector<std::uint32_t>* sourceIndex = nullptr);
// Same, for a bare field (magnitudesOf).
GlyphSet buildGlyphs(const Scene& scene, const VectorField& field,
                     GlyphBuildReport* report = nullptr,
                     std::vector<std::uint32_t>* sourceIndex = nullptr);

}  // namespace gt::scene
