// What one frame's data holds (count, magnitudes, bounds) and the data-dependent ranges that
// the defaults come from: magnitude_max defaults to the 99.5th percentile of |scale_by| and
// color_range to [0, the 99.5th percentile of color_by] (symmetric about 0 for signed
// quantities), over the frame or, with auto_range = "series", over every timestep (§5.2).
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "scene/filter_chain.h"
#include "scene/scene.h"
#include "scene/vector_field.h"

namespace gt::scene {

inline bool finite3(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// |v| in double: squaring float components below ~1e-19 or above ~1e19 leaves float range, which
// made tiny vectors zero vectors and huge ones of infinite magnitude (and zero direction).
inline double magnitudeOf(const glm::vec3& v) {
  return glm::length(glm::dvec3(v));
}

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

// The frame-sized loops (computeStats, the quantiles, buildGlyphs) run on TBB's threads (the
// calling arena's) over fixed chunks of kPointChunk points: chunk c is [c·kPointChunk,
// (c+1)·kPointChunk) whatever the thread count, and per-chunk results are combined in chunk
// order, so every result is the same for any thread count.
inline constexpr std::size_t kPointChunk = std::size_t{1} << 16;
// Calls body(chunk, begin, end) for every chunk of [0, n), in parallel, in no set order.
void forEachPointChunk(std::size_t n,
                       const std::function<void(std::size_t, std::size_t, std::size_t)>& body);

// The q-quantile of the finite values (absolute: of |value|, zeros left out): the element of
// rank ⌊q·(count − 1)⌋ in ascending order, −0 ranked before +0, as std::nth_element on a copy
// would find it, but found by two parallel 16-bit radix histograms, without the copy. nullopt
// when no value is kept.
std::optional<float> quantileOf(const std::vector<float>& values, double q, bool absolute);

// The data-dependent ranges of one frame (or, merged, of a series): the top of the visibility
// function's input (scale_by) and the colour range of color_by.
struct QuantityRanges {
  double scaleMax = 1.0;       // the robust quantile of |scale_by|; 1 when all are zero
  glm::dvec2 color{0.0, 1.0};  // unsigned: [0, robust max]; signed: ±robust max of |value|;
                               // a named scalar: its robust [low, high] quantiles
  void merge(const QuantityRanges& other);  // the union (series ranges)
};
QuantityRanges rangesOf(const Scene& scene, const FilteredField& frame);

// A bare field as the filter chain would pass it on with every quantity the magnitude.
FilteredField magnitudesOf(const VectorField& field);

}  // namespace gt::scene
