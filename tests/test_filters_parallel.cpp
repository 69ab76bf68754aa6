// computeStats, the quantiles (rangesOf, quantileOf) and buildGlyphs run in parallel over fixed
// chunks (scene/field_stats.h). Their results must be bit-identical for any thread count, and
// equal to the serial reference: the loops as they were before they ran in chunks, kept here,
// and std::nth_element on a copy for the quantiles. The field is seeded and random, large enough
// for several chunks and for the radix path of the quantile, with NaN, Inf, zero vectors and −0.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "scene/depth_cue.h"
#include "scene/field_stats.h"
#include "scene/glyph_builder.h"
#include "scene/glyph_set.h"
#include "scene/scene.h"
#include "scene/visibility_functions.h"

namespace gt::scene {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
// Several chunks, the last one partial, and above the quantile's serial cut-off.
constexpr std::size_t kPoints = 4 * kPointChunk + 12345;
constexpr int kThreadCounts[] = {1, 2, 7};

// Points on a grid's cells with random vectors: magnitudes over 12 decades (tiny to huge), 1 in
// 50 a zero vector, 1 in 97 with a NaN or Inf component, 1 in 89 a NaN position, 1 in 61 with
// −0 components; a colour quantity of either sign with zeros and NaNs.
FilteredField randomField(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_real_distribution<float> decade(-6.0f, 6.0f);
  FilteredField f;
  VectorField& v = f.field;
  v.grid = GridGeometry{};
  v.grid->spacing = glm::dvec3(1.0, 2.0, 0.5);
  for (std::size_t i = 0; i < kPoints; ++i) {
    glm::vec3 p(u(rng) * 100.0f, u(rng) * 50.0f, u(rng) * 20.0f);
    glm::vec3 vec = glm::vec3(u(rng), u(rng), u(rng)) * std::pow(10.0f, decade(rng));
    if (i % 50 == 3) vec = glm::vec3(0.0f);
    if (i % 97 == 5) vec.y = (i % 2 != 0) ? kNaN : kInf;
    if (i % 89 == 7) p.x = kNaN;
    if (i % 61 == 11) vec = glm::vec3(-0.0f, 0.0f, -0.0f);
    if (i % 73 == 13) p.z = -0.0f;
    v.positions.push_back(p);
    v.vectors.push_back(vec);
    const float m = static_cast<float>(magnitudeOf(vec));
    f.scaleInput.push_back(m);
    float c = u(rng) * 10.0f;
    if (i % 40 == 1) c = 0.0f;
    if (i % 41 == 2) c = -0.0f;
    if (i % 199 == 3) c = kNaN;
    f.colorValue.push_back(c);
  }
  return f;
}

Scene sceneFor(ZeroVectorLook zeros) {
  Scene s;
  GlyphSettings& g = s.glyphs;
  g.size = 0.4;
  g.magnitudeMax = 2.0;
  g.scale = ScaleMapping::Log;
  g.scaleFactor = 8.0;
  g.minScale = 0.05;
  g.jitter = 0.3;
  g.zeroVectors = zeros;
  g.opacity = 0.8;
  g.visibilityTo = VisibilityTarget::Both;
  g.colorJitter.amount = 0.2;
  g.colorRange = glm::dvec2(-5.0, 5.0);
  s.lighting.fog.enabled = true;
  s.lighting.fog.start = 10.0;
  s.lighting.fog.end = 150.0;
  s.camera.position = glm::dvec3(0.0, -200.0, 30.0);
  s.seed = 7;
  return s;
}

// The serial loop of buildGlyphs before it ran in chunks (magnitude visibility functions only).
GlyphSet referenceGlyphs(const Scene& scene, const FilteredField& frame, GlyphBuildReport& local,
                         std::vector<std::uint32_t>& sourceIndex) {
  const VectorField& field = frame.field;
  const GlyphSettings& g = scene.glyphs;
  const auto baseSize = static_cast<float>(g.size.value_or(1.0));
  const double magMax = g.magnitudeMax.value_or(1.0);
  const materials::ColorMapping coloring = colorMappingFor(scene);
  const bool opacityFromVisibility = g.visibilityTo != VisibilityTarget::Scale;
  const auto constantOpacity = static_cast<float>(g.opacity);
  const DepthCueSettings& fog = scene.lighting.fog;
  const glm::dvec3 eye = scene.camera.position.value_or(glm::dvec3(0.0));
  const auto fogAt = [&](const glm::vec3& p) {
    return fog.enabled ? depthCueFactor(fog, glm::length(glm::dvec3(p) - eye)) : 1.0f;
  };
  GlyphSet set;
  for (std::size_t i = 0; i < field.vectors.size(); ++i) {
    const glm::vec3& v = field.vectors[i];
    glm::vec3 p = field.positions[i];
    if (!finite3(v) || !finite3(p)) {
      ++local.skippedNonFinite;
      continue;
    }
    if (!std::isfinite(frame.scaleInput[i]) || !std::isfinite(frame.colorValue[i])) {
      ++local.skippedNonFiniteQuantity;
      continue;
    }
    p += jitterOffset(i, scene.seed, field.grid->spacing, g.jitter);
    const float brightness = colorJitterFactor(i, scene.seed, g.colorJitter.amount);
    const glm::vec3 colour = coloring(frame.colorValue[i]) * brightness;
    const double norm = magnitudeOf(v);
    if (norm == 0.0) {
      if (g.zeroVectors == ZeroVectorLook::Hide) {
        ++local.hiddenZero;
        continue;
      }
      set.push(p, glm::vec3(0.0f), 0.0f, baseSize * kZeroDotScale,
               packColor(coloring(0.0f) * brightness, constantOpacity * fogAt(p)));
      sourceIndex.push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    const double x = static_cast<double>(frame.scaleInput[i]) / magMax;
    const float vis =
        visibility(g.scale, static_cast<float>(g.scaleFactor), static_cast<float>(std::abs(x)));
    if (!(vis > 0.0f) || vis < static_cast<float>(g.minScale)) {
      ++local.culledSmall;
      continue;
    }
    const float scale = g.visibilityTo == VisibilityTarget::Opacity ? 1.0f : vis;
    const float opacity =
        (opacityFromVisibility ? constantOpacity * vis : constantOpacity) * fogAt(p);
    set.push(p, glm::vec3(glm::dvec3(v) / norm), static_cast<float>(norm), baseSize * scale,
             packColor(colour, opacity));
    sourceIndex.push_back(static_cast<std::uint32_t>(i));
  }
  return set;
}

// The rank ⌊q·(count − 1)⌋ value of the kept values by std::nth_element on a copy.
std::optional<float> referenceQuantile(const std::vector<float>& values, double q, bool absolute) {
  std::vector<float> kept;
  for (const float v : values) {
    if (!std::isfinite(v)) continue;
    if (absolute) {
      if (v != 0.0f) kept.push_back(std::abs(v));
    } else {
      kept.push_back(v);
    }
  }
  if (kept.empty()) return std::nullopt;
  const auto k = static_cast<std::size_t>(std::floor(q * static_cast<double>(kept.size() - 1)));
  std::nth_element(kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(k), kept.end());
  return kept[k];
}

template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

bool sameBytes(const GlyphSet& a, const GlyphSet& b) {
  return sameBytes(a.center, b.center) && sameBytes(a.direction, b.direction) &&
         sameBytes(a.size, b.size) && sameBytes(a.magnitude, b.magnitude) &&
         sameBytes(a.color, b.color);
}

// Runs `body` on exactly `threads` threads at most (the arena), the pool raised if needed.
template <class Body>
auto onThreads(int threads, const Body& body) {
  const tbb::global_control raise(tbb::global_control::max_allowed_parallelism,
                                  static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);
  return arena.execute(body);
}

TEST(FiltersParallel, StatsEqualTheSerialReferenceOnAnyThreadCount) {
  const FilteredField f = randomField(1);
  // Reference: a plain loop and nth_element on the kept magnitudes.
  std::size_t nonFinite = 0, zero = 0;
  float lo = kInf, hi = 0.0f;
  glm::vec3 lower(kInf), upper(-kInf);
  std::vector<float> magnitudes;
  for (std::size_t i = 0; i < kPoints; ++i) {
    const glm::vec3& v = f.field.vectors[i];
    const glm::vec3& p = f.field.positions[i];
    if (!finite3(v) || !finite3(p)) {
      ++nonFinite;
      continue;
    }
    lower = glm::min(lower, p);
    upper = glm::max(upper, p);
    const auto m = static_cast<float>(magnitudeOf(v));
    if (m == 0.0f) {
      ++zero;
      continue;
    }
    lo = std::min(lo, m);
    hi = std::max(hi, m);
    magnitudes.push_back(m);
  }
  const float robust = *referenceQuantile(magnitudes, kRobustMagnitudeQuantile, false);
  ASSERT_GT(nonFinite, 0u);
  ASSERT_GT(zero, 0u);
  for (const int threads : kThreadCounts) {
    SCOPED_TRACE(threads);
    const FieldStats s = onThreads(threads, [&] { return computeStats(f.field); });
    EXPECT_EQ(s.count, kPoints);
    EXPECT_EQ(s.nonFinite, nonFinite);
    EXPECT_EQ(s.zero, zero);
    EXPECT_EQ(std::bit_cast<std::uint32_t>(s.minMagnitude), std::bit_cast<std::uint32_t>(lo));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(s.maxMagnitude), std::bit_cast<std::uint32_t>(hi));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(s.robustMaxMagnitude),
              std::bit_cast<std::uint32_t>(robust));
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(std::bit_cast<std::uint32_t>(s.lower[a]), std::bit_cast<std::uint32_t>(lower[a]));
      EXPECT_EQ(std::bit_cast<std::uint32_t>(s.upper[a]), std::bit_cast<std::uint32_t>(upper[a]));
    }
  }
}

TEST(FiltersParallel, QuantilesEqualNthElementOnACopyOnAnyThreadCount) {
  const FilteredField f = randomField(2);
  // Signed values with zeros of both signs, small and large inputs (serial and radix paths),
  // and quantiles at the ends, in the middle and at the defaults' 0.5 % and 99.5 %.
  for (const std::size_t n : {std::size_t{1}, std::size_t{1000}, kPoints}) {
    const std::vector<float> values(f.colorValue.begin(),
                                    f.colorValue.begin() + static_cast<std::ptrdiff_t>(n));
    for (const double q :
         {0.0, 1.0 - kRobustMagnitudeQuantile, 0.5, kRobustMagnitudeQuantile, 1.0}) {
      for (const bool absolute : {false, true}) {
        SCOPED_TRACE(testing::Message() << "n " << n << " q " << q << " absolute " << absolute);
        const std::optional<float> expected = referenceQuantile(values, q, absolute);
        for (const int threads : kThreadCounts) {
          const std::optional<float> got =
              onThreads(threads, [&] { return quantileOf(values, q, absolute); });
          ASSERT_EQ(got.has_value(), expected.has_value());
          if (!got) continue;
          // Equal as numbers; −0 and +0 may tie, where the radix order ranks −0 first.
          EXPECT_EQ(*got, *expected) << threads << " threads";
          if (*expected != 0.0f) {
            EXPECT_EQ(std::bit_cast<std::uint32_t>(*got), std::bit_cast<std::uint32_t>(*expected));
          }
        }
      }
    }
  }
  // Nothing kept: every value non-finite or (absolute) zero.
  const std::vector<float> none(kPoints, 0.0f);
  EXPECT_FALSE(quantileOf(none, 0.5, true).has_value());
  EXPECT_EQ(quantileOf(none, 0.5, false).value_or(1.0f), 0.0f);
}

TEST(FiltersParallel, GlyphsEqualTheSerialReferenceOnAnyThreadCount) {
  const FilteredField f = randomField(3);
  for (const ZeroVectorLook zeros : {ZeroVectorLook::Hide, ZeroVectorLook::Dot}) {
    const Scene scene = sceneFor(zeros);
    GlyphBuildReport expectedReport;
    std::vector<std::uint32_t> expectedIndex;
    const GlyphSet expected = referenceGlyphs(scene, f, expectedReport, expectedIndex);
    ASSERT_GT(expectedReport.skippedNonFinite, 0u);
    ASSERT_GT(expectedReport.skippedNonFiniteQuantity, 0u);
    ASSERT_GT(expectedReport.culledSmall, 0u);
    ASSERT_GT(expected.count(), 2 * kPointChunk);  // spans several chunks
    for (const int threads : kThreadCounts) {
      SCOPED_TRACE(threads);
      GlyphBuildReport report;
      std::vector<std::uint32_t> index{1, 2, 3};  // replaced, not appended to
      const GlyphSet got =
          onThreads(threads, [&] { return buildGlyphs(scene, f, &report, &index); });
      EXPECT_TRUE(sameBytes(got, expected));
      EXPECT_TRUE(sameBytes(index, expectedIndex));
      EXPECT_EQ(report.skippedNonFinite, expectedReport.skippedNonFinite);
      EXPECT_EQ(report.skippedNonFiniteQuantity, expectedReport.skippedNonFiniteQuantity);
      EXPECT_EQ(report.hiddenZero, expectedReport.hiddenZero);
      EXPECT_EQ(report.culledSmall, expectedReport.culledSmall);
    }
  }
}

TEST(FiltersParallel, RangesAreTheSameOnAnyThreadCount) {
  const FilteredField f = randomField(4);
  Scene scene;
  const std::optional<float> scaleTop =
      referenceQuantile(f.scaleInput, kRobustMagnitudeQuantile, true);
  for (const int threads : kThreadCounts) {
    SCOPED_TRACE(threads);
    const QuantityRanges r = onThreads(threads, [&] { return rangesOf(scene, f); });
    EXPECT_EQ(r.scaleMax, static_cast<double>(*scaleTop));
    // color_by = "magnitude" (unsigned): [0, the same quantile of |colorValue|].
    const std::optional<float> top =
        referenceQuantile(f.colorValue, kRobustMagnitudeQuantile, true);
    EXPECT_EQ(r.color.x, 0.0);
    EXPECT_EQ(r.color.y, static_cast<double>(*top));
  }
}

}  // namespace
}  // namespace gt::scene
