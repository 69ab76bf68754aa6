// The last stage of the filter chain (§5.2; scene/filter_chain.h runs the earlier ones): glyph
// scale and opacity from a visibility function (§2.5, §2.6, §2.7) of the scale_by quantity,
// colour from the color_by quantity through a colormap times the colour jitter (§3.4), and
// position jitter (§2.3), into the glyph set.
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

float visibility(ScaleMapping mapping, float scaleFactor, float normalizedMagnitude);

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
  std::size_t thinned = 0;                   // left out by [glyphs] stride or subsample
};

// `scene` must be resolved (resolveDefaults). Points outside frame.subset (chosen here from
// frame.data, or the field, when the frame carries none) get no glyph, before any visibility
// function reads them: the colour and scale ranges stay those of all the points.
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
