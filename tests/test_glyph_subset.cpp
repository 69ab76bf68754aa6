// [glyphs] stride and [glyphs.subsample] (scene/glyph_subset.h): the counts, the same subset for
// any thread count and in every frame, the Poisson-disk distance and coverage properties checked
// by brute force, and the stride's exact indices.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "scene/field_reader.h"
#include "scene/field_stats.h"
#include "scene/filter_chain.h"
#include "scene/glyph_builder.h"
#include "scene/glyph_subset.h"
#include "scene/scene.h"
#include "scene/scene_parser.h"

namespace gt::scene {
namespace {

constexpr int kThreadCounts[] = {1, 2, 7};

VectorField gridField(glm::ivec3 dims, glm::dvec3 spacing = glm::dvec3(1.0)) {
  VectorField f;
  f.grid = GridGeometry{.dims = dims, .origin = glm::dvec3(-3.0, 2.0, 0.5), .spacing = spacing};
  for (std::size_t i = 0; i < f.grid->pointCount(); ++i) {
    const glm::ivec3 ijk = f.grid->index(i);
    f.positions.push_back(glm::vec3(f.grid->position(ijk.x, ijk.y, ijk.z)));
    f.vectors.push_back(glm::vec3(1.0f, 0.0f, 0.0f));
  }
  return f;
}

// Scattered points in a 100 x 60 x 30 box, more than several kPointChunk, one in 101 with a NaN
// position (never kept by "uniform").
VectorField scatteredField(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  VectorField f;
  for (std::size_t i = 0; i < n; ++i) {
    glm::vec3 p(100.0f * u(rng), 60.0f * u(rng), 30.0f * u(rng));
    if (i % 101 == 7) p.y = std::numeric_limits<float>::quiet_NaN();
    f.positions.push_back(p);
    f.vectors.push_back(glm::vec3(0.0f, 1.0f, 0.0f));
  }
  return f;
}

GlyphSettings subsample(SubsampleMethod method, std::optional<std::int64_t> count,
                        std::optional<double> fraction = std::nullopt) {
  GlyphSettings g;
  g.subsample.method = method;
  g.subsample.count = count;
  g.subsample.fraction = fraction;
  g.subsample.seed = 42;
  return g;
}

std::size_t kept(const std::vector<std::uint8_t>& flags) {
  return static_cast<std::size_t>(std::count(flags.begin(), flags.end(), 1));
}

std::vector<std::uint8_t> inArena(int threads, const GlyphSettings& g, const VectorField& f) {
  tbb::task_arena arena(threads);
  std::vector<std::uint8_t> out;
  arena.execute([&] { out = glyphSubset(g, 7, f); });
  return out;
}

TEST(GlyphSubset, NothingAskedKeepsEveryPoint) {
  EXPECT_TRUE(glyphSubset(GlyphSettings{}, 1, gridField({4, 3, 2})).empty());
}

TEST(GlyphSubset, StrideKeepsExactlyTheMultiples) {
  const VectorField f = gridField({7, 5, 4});
  GlyphSettings g;
  g.stride = {2, 3, 2};
  const std::vector<std::uint8_t> flags = glyphSubset(g, 1, f);
  ASSERT_EQ(flags.size(), f.positions.size());
  std::vector<std::size_t> expected;
  for (int k = 0; k < 4; k += 2)
    for (int j = 0; j < 5; j += 3)
      for (int i = 0; i < 7; i += 2) expected.push_back((k * 5 + j) * 7 + i);
  std::sort(expected.begin(), expected.end());
  std::vector<std::size_t> got;
  for (std::size_t i = 0; i < flags.size(); ++i)
    if (flags[i]) got.push_back(i);
  EXPECT_EQ(got, expected);
  EXPECT_EQ(got.size(), 4u * 2u * 2u);
}

TEST(GlyphSubset, StrideOnScatteredPointsIsAnErrorNamingTheKey) {
  GlyphSettings g;
  g.stride = {2, 1, 1};
  try {
    glyphSubset(g, 1, scatteredField(100, 1));
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("glyphs.stride = [2, 1, 1]"), std::string::npos)
        << e.what();
  }
}

TEST(GlyphSubset, CountsOfRandomAndUniform) {
  const VectorField f = gridField({40, 30, 20});  // 24000 points
  for (const SubsampleMethod m : {SubsampleMethod::Random, SubsampleMethod::Uniform}) {
    EXPECT_EQ(kept(glyphSubset(subsample(m, 1000), 1, f)), 1000u);
    EXPECT_EQ(kept(glyphSubset(subsample(m, std::nullopt, 0.1), 1, f)), 2400u);
    EXPECT_EQ(kept(glyphSubset(subsample(m, 1), 1, f)), 1u);
    // More than there are: all of them.
    EXPECT_EQ(kept(glyphSubset(subsample(m, 100000), 1, f)), 24000u);
  }
  // After the stride: a fraction of the 20 x 15 x 10 strided points, all of them strided ones.
  GlyphSettings g = subsample(SubsampleMethod::Uniform, std::nullopt, 0.25);
  g.stride = {2, 2, 2};
  const std::vector<std::uint8_t> flags = glyphSubset(g, 1, f);
  EXPECT_EQ(kept(flags), 750u);
  for (std::size_t i = 0; i < flags.size(); ++i)
    if (flags[i]) {
      const glm::ivec3 ijk = f.grid->index(i);
      EXPECT_TRUE(ijk.x % 2 == 0 && ijk.y % 2 == 0 && ijk.z % 2 == 0) << i;
    }
}

TEST(GlyphSubset, TheSeedChangesTheSubsetAndOnlyTheSeed) {
  const VectorField f = gridField({40, 30, 20});
  for (const SubsampleMethod m : {SubsampleMethod::Random, SubsampleMethod::Uniform}) {
    GlyphSettings a = subsample(m, 500);
    GlyphSettings b = a;
    b.subsample.seed = 43;
    EXPECT_EQ(glyphSubset(a, 1, f), glyphSubset(a, 2, f));  // its own seed, not the scene's
    EXPECT_NE(glyphSubset(a, 1, f), glyphSubset(b, 1, f));
    a.subsample.seed.reset();
    EXPECT_NE(glyphSubset(a, 1, f), glyphSubset(a, 2, f));  // unset: the scene's seed
  }
}

TEST(GlyphSubset, BitIdenticalForAnyThreadCount) {
  const VectorField f = scatteredField(5 * kPointChunk + 321, 3);
  for (const SubsampleMethod m : {SubsampleMethod::Random, SubsampleMethod::Uniform}) {
    const GlyphSettings g = subsample(m, 4000);
    const std::vector<std::uint8_t> one = inArena(1, g, f);
    EXPECT_EQ(kept(one), 4000u);
    for (const int threads : kThreadCounts) EXPECT_EQ(inArena(threads, g, f), one) << threads;
  }
}

// Brute force: the smallest distance between kept points, and for every eligible point the
// distance to its nearest kept point.
struct Distances {
  double closestPair = std::numeric_limits<double>::infinity();
  std::vector<double> toNearestKept;
};

Distances distances(const std::vector<glm::vec3>& p, const std::vector<std::uint32_t>& keptIdx) {
  Distances d;
  for (std::size_t a = 0; a < keptIdx.size(); ++a)
    for (std::size_t b = a + 1; b < keptIdx.size(); ++b)
      d.closestPair = std::min(d.closestPair,
                               glm::distance(glm::dvec3(p[keptIdx[a]]), glm::dvec3(p[keptIdx[b]])));
  for (const glm::vec3& q : p) {
    if (!finite3(q)) continue;
    double best = std::numeric_limits<double>::infinity();
    for (const std::uint32_t k : keptIdx)
      best = std::min(best, glm::distance(glm::dvec3(q), glm::dvec3(p[k])));
    d.toNearestKept.push_back(best);
  }
  return d;
}

TEST(GlyphSubset, PoissonDiskKeepsItsRadiusAndCoversEveryPoint) {
  struct Case {
    VectorField field;
    std::size_t count;
  };
  const Case cases[] = {{scatteredField(30000, 5), 800},
                        {gridField({60, 40, 1}), 300},  // a flat grid: d = 2
                        {gridField({50, 30, 20}), 1500}};
  for (const Case& c : cases) {
    const PoissonDiskSubset s = poissonDiskSubset(c.field.positions, {}, c.count, 9);
    SCOPED_TRACE("count " + std::to_string(c.count) + ", r " + std::to_string(s.radius) +
                 ", cover " + std::to_string(s.cover));
    ASSERT_EQ(s.indices.size(), c.count);
    ASSERT_GT(s.radius, 0.0);
    // The search's bracket: coverage within 2·rHi, rHi within 2% of r.
    ASSERT_LE(s.cover, 2.0 * 1.02 * s.radius);
    for (const std::uint32_t i : s.indices) ASSERT_TRUE(finite3(c.field.positions[i]));
    const Distances d = distances(c.field.positions, s.indices);
    // No two kept points closer than r; every point within `cover` (about 2r) of a kept one.
    EXPECT_GE(d.closestPair, s.radius);
    EXPECT_LE(*std::max_element(d.toNearestKept.begin(), d.toNearestKept.end()), s.cover);
    // And it is a spread, not a clump: a random subset of the same size has pairs far closer.
    const std::vector<std::uint8_t> random =
        glyphSubset(subsample(SubsampleMethod::Random, std::int64_t(c.count)), 1, c.field);
    std::vector<std::uint32_t> randomIdx;
    for (std::size_t i = 0; i < random.size(); ++i)
      if (random[i] && finite3(c.field.positions[i])) randomIdx.push_back(std::uint32_t(i));
    EXPECT_LT(distances(c.field.positions, randomIdx).closestPair, 0.5 * s.radius);
  }
}

// A series on a grid: every frame draws the same points, though the values (and so the
// visibility) change from frame to frame.
TEST(GlyphSubset, ATimeSeriesKeepsTheSameSubsetInEveryFrame) {
  for (const std::string method : {"random", "uniform"}) {
    const Scene scene = parseScene(
        "seed = 3\n[data]\nsource = \"quake\"\ndims = [16, 12, 8]\ntime_step = 0.05\n"
        "[glyphs.subsample]\nmethod = \"" +
            method + "\"\nfraction = 0.2\n",
        "subset.toml");
    FilterChain chain(scene);
    std::vector<std::uint8_t> first;
    std::vector<float> firstMagnitude;
    for (const std::int64_t step : {4, 12, 20}) {
      const FilteredField frame = chain.run(step);
      ASSERT_TRUE(frame.subset);
      EXPECT_EQ(kept(*frame.subset), 307u);  // round(0.2 · 1536)
      // A fresh chain that starts at this frame chooses the same points.
      FilterChain fresh(scene);
      EXPECT_EQ(*fresh.run(step).subset, *frame.subset) << step;
      if (first.empty()) {
        first = *frame.subset;
        firstMagnitude = frame.scaleInput;
      } else {
        EXPECT_EQ(*frame.subset, first) << step;
        EXPECT_NE(frame.scaleInput, firstMagnitude);  // the values did change
      }
      // The glyphs come from the subset only.
      Scene resolved = scene;
      resolved.glyphs.magnitudeMax = 1.0;
      resolved.glyphs.size = 10.0;
      resolved.glyphs.scale = ScaleMapping::Uniform;
      std::vector<std::uint32_t> source;
      GlyphBuildReport report;
      buildGlyphs(resolved, frame, &report, &source);
      EXPECT_EQ(report.thinned, 1536u - 307u);
      for (const std::uint32_t i : source) EXPECT_EQ(frame.subset->at(i), 1) << i;
    }
  }
}

TEST(GlyphSubset, ParserNeedsOneOfCountAndFraction) {
  const auto error = [](const std::string& text) {
    try {
      parseScene(text, "s.toml");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("[glyphs.subsample]\nmethod = \"random\"\n").find("needs count or fraction"),
            std::string::npos);
  EXPECT_NE(error("[glyphs.subsample]\nmethod = \"uniform\"\ncount = 3\nfraction = 0.5\n")
                .find("glyphs.subsample.fraction"),
            std::string::npos);
  EXPECT_NE(error("[glyphs.subsample]\nfraction = 0\n").find("fraction"), std::string::npos);
  EXPECT_NE(error("[glyphs]\nstride = [0, 1, 1]\n").find("stride"), std::string::npos);
  EXPECT_EQ(error("[glyphs]\nstride = [2, 1, 3]\n[glyphs.subsample]\nmethod = \"uniform\"\n"
                  "count = 10\nseed = 5\n"),
            "");
}

}  // namespace
}  // namespace gt::scene
