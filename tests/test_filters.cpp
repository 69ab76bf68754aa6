// Tests for the filter stage (scene/field_stats.h, scene/scene_defaults.h, scene/glyph_builder.h):
// visibility mappings, jitter, glyph building, field statistics and data-dependent defaults.
// Expectations are derived independently (double precision formulas, a hand-written pinhole
// camera), never copied from the implementation.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "materials/colormap.h"
#include "scene/field_stats.h"
#include "scene/glyph_builder.h"
#include "scene/glyph_set.h"
#include "scene/scene.h"
#include "scene/scene_defaults.h"
#include "scene/vector_field.h"

namespace gt::scene {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kPi = 3.14159265358979323846;

constexpr std::array<ScaleMapping, 5> kMappings = {ScaleMapping::Linear, ScaleMapping::Power,
                                                   ScaleMapping::Exponential, ScaleMapping::Log,
                                                   ScaleMapping::Uniform};
// Scale factors the parser accepts (any positive number), from gentle to extreme.
constexpr std::array<double, 10> kFactors = {0.1,  0.5,  1.0,  2.0,   3.0,
                                             10.0, 50.0, 90.0, 100.0, 200.0};

std::string name(ScaleMapping m) {
  switch (m) {
    case ScaleMapping::Linear:
      return "linear";
    case ScaleMapping::Power:
      return "power";
    case ScaleMapping::Exponential:
      return "exponential";
    case ScaleMapping::Log:
      return "log";
    case ScaleMapping::Uniform:
      return "uniform";
    default:  // the curve and temporal functions are tested in test_visibility_functions
      break;
  }
  return "?";
}

std::string label(ScaleMapping m, double s, double x) {
  return name(m) + " s=" + std::to_string(s) + " x=" + std::to_string(x);
}

// The header's table, literally, in double (long double for the exponential so e^s cannot
// overflow for the factors used here).
double expectedVisibility(ScaleMapping m, double s, double x) {
  x = std::max(x, 0.0);
  double v = 1.0;
  switch (m) {
    case ScaleMapping::Linear:
      v = s * x;
      break;
    case ScaleMapping::Power:
      v = std::pow(x, s);
      break;
    case ScaleMapping::Exponential: {
      const long double ls = s;
      const long double lx = x;
      v = static_cast<double>((std::exp(ls * lx) - 1.0L) / (std::exp(ls) - 1.0L));
      break;
    }
    case ScaleMapping::Log:
      v = std::log(s * x + 1.0) / std::log(s + 1.0);
      break;
    default:
      break;
    case ScaleMapping::Uniform:
      v = 1.0;
      break;
  }
  return std::clamp(v, 0.0, 1.0);
}

bool finite3(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

double length(const glm::vec3& v) {
  return glm::length(glm::dvec3(v));
}

// IEC 61966-2-1 decoding, written out here in double.
double decodeSrgb(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

void expectVecNear(const glm::vec3& a, const glm::vec3& b, double tol, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

// Glyph directions are stored octahedrally in 2 × 16 bits: within 1e-4 of the true unit vector.
constexpr double kDirectionTolerance = 1e-4;

// The glyph set plus what the tests read beside it: each glyph's data point, its decoded
// direction and its mapped colour (the set stores neither colour nor source index).
struct Tracked : GlyphSet {
  std::vector<std::uint32_t> sourceIndex;
  std::vector<glm::vec3> direction;  // decoded; hides the encoded GlyphSet::direction
  std::vector<glm::vec3> color;
};

Tracked track(const Scene& scene, const VectorField& field, GlyphBuildReport* report = nullptr) {
  Tracked t;
  static_cast<GlyphSet&>(t) = buildGlyphs(scene, field, report, &t.sourceIndex);
  const materials::ColorMapping coloring = colorMappingFor(scene);
  for (std::size_t g = 0; g < t.count(); ++g) {
    t.direction.push_back(t.directionOf(g));
    t.color.push_back(coloring(t.magnitude[g]));
  }
  return t;
}

// A field on a regular grid; point (i, j, k) at origin + (i, j, k) * spacing, i fastest.
VectorField gridField(const glm::ivec3& dims, const glm::dvec3& origin, const glm::dvec3& spacing,
                      std::uint32_t seed) {
  VectorField f;
  f.grid = GridGeometry{dims, origin, spacing};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> comp(-1.0f, 1.0f);
  for (int k = 0; k < dims.z; ++k) {
    for (int j = 0; j < dims.y; ++j) {
      for (int i = 0; i < dims.x; ++i) {
        f.positions.emplace_back(f.grid->position(i, j, k));
        glm::vec3 v;
        do {
          v = glm::vec3(comp(rng), comp(rng), comp(rng));
        } while (glm::length(v) < 1e-3f);
        f.vectors.push_back(v);
      }
    }
  }
  return f;
}

// A scattered field (no grid) with the given vectors at random positions.
VectorField scatteredField(const std::vector<glm::vec3>& vectors, std::uint32_t seed) {
  VectorField f;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-5.0f, 5.0f);
  for (const glm::vec3& v : vectors) {
    f.positions.emplace_back(pos(rng), pos(rng), pos(rng));
    f.vectors.push_back(v);
  }
  return f;
}

// A scene whose glyph defaults are all given explicitly, so buildGlyphs needs no resolution.
Scene explicitScene() {
  Scene s;
  s.glyphs.size = 0.3;
  s.glyphs.magnitudeMax = 2.0;
  s.glyphs.colorRange = glm::dvec2(0.0, 2.0);
  s.glyphs.scale = ScaleMapping::Uniform;
  return s;
}

// ---------------------------------------------------------------------------------------------
// visibility()

TEST(Visibility, MatchesHeaderFormulas) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> xs;
  for (int i = 0; i <= 200; ++i) xs.push_back(i / 200.0);
  for (int i = 0; i < 200; ++i) xs.push_back(unit(rng));
  for (int i = 0; i < 50; ++i) xs.push_back(1.0 + 2.0 * unit(rng));  // past magnitude_max
  for (double e = -12; e <= 0; e += 1) xs.push_back(std::pow(10.0, e));
  for (ScaleMapping m : kMappings) {
    for (double s : kFactors) {
      for (double xd : xs) {
        const float x = static_cast<float>(xd);
        // Compare with the formula at the float argument actually passed.
        const double expected = expectedVisibility(m, static_cast<float>(s), x);
        const float got = visibility(m, static_cast<float>(s), x);
        EXPECT_NEAR(got, expected, 2e-6 + 2e-5 * expected) << label(m, s, xd);
      }
    }
  }
}

TEST(Visibility, HandPickedValues) {
  // A few values worked out by hand, independent of any formula code.
  EXPECT_NEAR(visibility(ScaleMapping::Linear, 1.0f, 0.25f), 0.25, 1e-7);
  EXPECT_NEAR(visibility(ScaleMapping::Linear, 0.5f, 1.0f), 0.5, 1e-7);
  EXPECT_NEAR(visibility(ScaleMapping::Power, 2.0f, 0.5f), 0.25, 1e-7);
  EXPECT_NEAR(visibility(ScaleMapping::Power, 0.5f, 0.25f), 0.5, 1e-7);
  // (e^{ln 3 · 0.5} − 1) / (e^{ln 3} − 1) = (√3 − 1) / 2.
  EXPECT_NEAR(visibility(ScaleMapping::Exponential, static_cast<float>(std::log(3.0)), 0.5f),
              (std::sqrt(3.0) - 1.0) / 2.0, 1e-6);
  // log(3·(1/3) + 1) / log(3 + 1) = log 2 / log 4 = 1/2.
  EXPECT_NEAR(visibility(ScaleMapping::Log, 3.0f, 1.0f / 3.0f), 0.5, 1e-6);
  EXPECT_EQ(visibility(ScaleMapping::Uniform, 7.0f, 0.1f), 1.0f);
}

TEST(Visibility, Endpoints) {
  for (double sd : kFactors) {
    const float s = static_cast<float>(sd);
    // x = 0: nothing visible, except uniform.
    EXPECT_EQ(visibility(ScaleMapping::Linear, s, 0.0f), 0.0f) << sd;
    EXPECT_EQ(visibility(ScaleMapping::Power, s, 0.0f), 0.0f) << sd;
    EXPECT_EQ(visibility(ScaleMapping::Exponential, s, 0.0f), 0.0f) << sd;
    EXPECT_EQ(visibility(ScaleMapping::Log, s, 0.0f), 0.0f) << sd;
    EXPECT_EQ(visibility(ScaleMapping::Uniform, s, 0.0f), 1.0f) << sd;
    // x = 1: full size for the normalised mappings.
    EXPECT_NEAR(visibility(ScaleMapping::Power, s, 1.0f), 1.0, 1e-6) << sd;
    EXPECT_NEAR(visibility(ScaleMapping::Exponential, s, 1.0f), 1.0, 1e-6) << sd;
    EXPECT_NEAR(visibility(ScaleMapping::Log, s, 1.0f), 1.0, 1e-6) << sd;
    EXPECT_EQ(visibility(ScaleMapping::Uniform, s, 1.0f), 1.0f) << sd;
    // Linear is a gain: s·x, clamped to [0, 1].
    EXPECT_NEAR(visibility(ScaleMapping::Linear, s, 1.0f), std::min(1.0, double(s)), 1e-6) << sd;
    EXPECT_NEAR(visibility(ScaleMapping::Linear, s, 0.3f), std::min(1.0, double(s) * 0.3), 1e-6)
        << sd;
    EXPECT_EQ(visibility(ScaleMapping::Linear, s, 1e6f), 1.0f) << sd;
  }
  // Negative normalised magnitudes cannot happen for |v|, but must not go below 0.
  for (ScaleMapping m : kMappings) {
    const float v = visibility(m, 2.0f, -0.5f);
    EXPECT_GE(v, 0.0f) << name(m);
    EXPECT_LE(v, 1.0f) << name(m);
  }
}

TEST(Visibility, MonotoneInMagnitude) {
  std::vector<float> xs;
  xs.push_back(0.0f);
  xs.push_back(std::numeric_limits<float>::denorm_min());
  xs.push_back(std::numeric_limits<float>::min());
  for (int e = -30; e <= -4; ++e) xs.push_back(std::pow(10.0f, static_cast<float>(e)));
  for (int i = 1; i <= 4000; ++i) xs.push_back(static_cast<float>(i) / 2000.0f);  // to 2
  for (float x : {3.0f, 10.0f, 1e3f, 1e10f, 1e30f, std::numeric_limits<float>::max(), kInf}) {
    xs.push_back(x);
  }
  ASSERT_TRUE(std::is_sorted(xs.begin(), xs.end()));
  for (ScaleMapping m : kMappings) {
    for (double sd : kFactors) {
      const float s = static_cast<float>(sd);
      float previous = visibility(m, s, xs.front());
      for (std::size_t i = 1; i < xs.size(); ++i) {
        const float v = visibility(m, s, xs[i]);
        ASSERT_GE(v, previous) << label(m, sd, xs[i]) << " after x=" << xs[i - 1];
        previous = v;
      }
      // At x = inf the normalised mappings are saturated.
      EXPECT_EQ(visibility(m, s, kInf), 1.0f) << name(m) << " s=" << sd;
    }
  }
}

TEST(Visibility, FiniteAndInUnitIntervalForExtremeInputs) {
  const std::array<float, 7> xs = {0.0f,
                                   std::numeric_limits<float>::denorm_min(),
                                   std::numeric_limits<float>::min(),
                                   1.0f,
                                   1e30f,
                                   std::numeric_limits<float>::max(),
                                   kInf};
  const std::array<float, 6> factors = {1e-6f, 0.1f, 1.0f, 2.0f, 100.0f, 1e6f};
  for (ScaleMapping m : kMappings) {
    for (float s : factors) {
      for (float x : xs) {
        const float v = visibility(m, s, x);
        EXPECT_TRUE(std::isfinite(v)) << label(m, s, x);
        EXPECT_GE(v, 0.0f) << label(m, s, x);
        EXPECT_LE(v, 1.0f) << label(m, s, x);
      }
    }
  }
}

TEST(Visibility, NaNInputDoesNotYieldNaN) {
  for (ScaleMapping m : kMappings) {
    for (double s : kFactors) {
      const float v = visibility(m, static_cast<float>(s), kNaN);
      EXPECT_FALSE(std::isnan(v)) << name(m) << " s=" << s;
      EXPECT_GE(v, 0.0f) << name(m) << " s=" << s;
      EXPECT_LE(v, 1.0f) << name(m) << " s=" << s;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// jitterOffset()

TEST(Jitter, Deterministic) {
  const glm::dvec3 spacing(1.0, 3.0, 0.25);
  for (std::uint64_t i : {0ull, 1ull, 17ull, 123456789ull, ~0ull}) {
    for (std::uint64_t seed : {0ull, 1ull, 42ull, 0xdeadbeefull}) {
      const glm::vec3 a = jitterOffset(i, seed, spacing, 0.4);
      const glm::vec3 b = jitterOffset(i, seed, spacing, 0.4);
      EXPECT_EQ(a.x, b.x);
      EXPECT_EQ(a.y, b.y);
      EXPECT_EQ(a.z, b.z);
    }
  }
}

TEST(Jitter, DependsOnSeedAndIndex) {
  const glm::dvec3 spacing(1.0, 1.0, 1.0);
  for (std::uint64_t i = 0; i < 1000; ++i) {
    const glm::vec3 a = jitterOffset(i, 1, spacing, 0.5);
    const glm::vec3 b = jitterOffset(i, 2, spacing, 0.5);
    const glm::vec3 c = jitterOffset(i + 1, 1, spacing, 0.5);
    EXPECT_NE(a, b) << "seed change, index " << i;
    EXPECT_NE(a, c) << "index change, index " << i;
    // Each component moves, not just one of them.
    EXPECT_NE(a.x, b.x) << i;
    EXPECT_NE(a.y, b.y) << i;
    EXPECT_NE(a.z, b.z) << i;
  }
  // Neither argument is simply dropped: swapping them changes the offset too.
  int same = 0;
  for (std::uint64_t i = 0; i < 100; ++i) {
    for (std::uint64_t j = i + 1; j < 100; j += 7) {
      if (jitterOffset(i, j, spacing, 0.5) == jitterOffset(j, i, spacing, 0.5)) ++same;
    }
  }
  EXPECT_EQ(same, 0);
}

TEST(Jitter, ZeroAmountIsNoOffset) {
  const glm::vec3 o = jitterOffset(5, 9, glm::dvec3(2.0, 3.0, 4.0), 0.0);
  EXPECT_EQ(o, glm::vec3(0.0f));
}

TEST(Jitter, WithinBoundsCoversRangeAndCentred) {
  const glm::dvec3 spacing(1.0, 3.0, 0.25);
  constexpr int kN = 20000;
  for (double amount : {0.1, 0.5, 1.0}) {
    for (std::uint64_t seed : {0ull, 7ull}) {
      glm::dvec3 lo(1e30), hi(-1e30), sum(0.0), sumSq(0.0);
      double sumXY = 0.0, sumYZ = 0.0;
      for (int i = 0; i < kN; ++i) {
        const glm::vec3 o = jitterOffset(static_cast<std::uint64_t>(i), seed, spacing, amount);
        const glm::dvec3 u = glm::dvec3(o) / (amount * spacing);  // in [−1, 1]
        for (int a = 0; a < 3; ++a) {
          const float bound = static_cast<float>(amount * spacing[a]);
          ASSERT_LE(std::abs(o[a]), bound) << "axis " << a << " index " << i;
        }
        lo = glm::min(lo, u);
        hi = glm::max(hi, u);
        sum += u;
        sumSq += u * u;
        sumXY += u.x * u.y;
        sumYZ += u.y * u.z;
      }
      for (int a = 0; a < 3; ++a) {
        const std::string what = "amount " + std::to_string(amount) + " axis " + std::to_string(a);
        EXPECT_LE(lo[a], -0.9) << what;
        EXPECT_GE(hi[a], 0.9) << what;
        const double mean = sum[a] / kN;
        EXPECT_NEAR(mean, 0.0, 0.03) << what;
        // Uniform on [−1, 1]: variance 1/3.
        EXPECT_NEAR(sumSq[a] / kN - mean * mean, 1.0 / 3.0, 0.03) << what;
      }
      // The axes are independent draws, not one number reused.
      EXPECT_NEAR(sumXY / kN, 0.0, 0.03);
      EXPECT_NEAR(sumYZ / kN, 0.0, 0.03);
    }
  }
}

// Jitter through buildGlyphs on an anisotropic grid: with jitter = 0.5 a glyph stays within
// ±0.5 spacing of its grid point along each axis, and uses most of that room.
TEST(Jitter, HalfCellKeepsGlyphInsideItsCell) {
  const glm::dvec3 spacing(2.0, 0.5, 1.25);
  const glm::dvec3 origin(-3.0, 10.0, 100.0);
  const VectorField field = gridField({14, 11, 9}, origin, spacing, 99);
  Scene scene = explicitScene();
  scene.seed = 31337;
  scene.glyphs.jitter = 0.5;
  GlyphBuildReport report;
  const Tracked set = track(scene, field, &report);
  ASSERT_EQ(set.count(), field.vectors.size());
  glm::dvec3 maxDelta(0.0);
  for (std::size_t g = 0; g < set.count(); ++g) {
    const std::uint32_t src = set.sourceIndex[g];
    ASSERT_LT(src, field.vectors.size());
    const glm::ivec3 ijk = field.grid->index(src);
    const glm::dvec3 gridPoint = field.grid->position(ijk.x, ijk.y, ijk.z);
    const glm::dvec3 delta = glm::dvec3(set.center[g]) - gridPoint;
    for (int a = 0; a < 3; ++a) {
      // Float positions: allow a few ulps of the coordinate on top of the half cell.
      const double slack = 4.0 * std::abs(gridPoint[a]) * std::numeric_limits<float>::epsilon();
      ASSERT_LE(std::abs(delta[a]), 0.5 * spacing[a] + slack)
          << "glyph " << g << " axis " << a << " source " << src;
    }
    maxDelta = glm::max(maxDelta, glm::abs(delta));
    // The offset is the documented per-point jitter.
    const glm::vec3 expected =
        field.positions[src] + jitterOffset(src, scene.seed, spacing, scene.glyphs.jitter);
    expectVecNear(set.center[g], expected, 1e-4, "glyph " + std::to_string(g));
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_GE(maxDelta[a], 0.9 * 0.5 * spacing[a]) << "axis " << a;
  }

  // A different seed moves the glyphs differently; no jitter leaves them on the grid.
  Scene other = scene;
  other.seed = 31338;
  const Tracked moved = track(other, field);
  ASSERT_EQ(moved.count(), set.count());
  std::size_t differing = 0;
  for (std::size_t g = 0; g < set.count(); ++g) differing += moved.center[g] != set.center[g];
  EXPECT_GT(differing, set.count() * 9 / 10);

  Scene still = scene;
  still.glyphs.jitter = 0.0;
  const Tracked onGrid = track(still, field);
  ASSERT_EQ(onGrid.count(), field.vectors.size());
  for (std::size_t g = 0; g < onGrid.count(); ++g) {
    EXPECT_EQ(onGrid.center[g], field.positions[onGrid.sourceIndex[g]]) << g;
  }
}

// ---------------------------------------------------------------------------------------------
// buildGlyphs()

TEST(BuildGlyphs, SkipsAndCountsNonFinite) {
  VectorField f;
  auto add = [&](glm::vec3 p, glm::vec3 v) {
    f.positions.push_back(p);
    f.vectors.push_back(v);
  };
  add({0, 0, 0}, {1, 0, 0});           // 0 drawn
  add({1, 0, 0}, {kNaN, 0, 0});        // 1 NaN vector
  add({2, 0, 0}, {0, kInf, 0});        // 2 +Inf vector
  add({3, 0, 0}, {0, 0, -kInf});       // 3 −Inf vector
  add({4, kNaN, 0}, {0, 1, 0});        // 4 NaN position
  add({5, 0, 0}, {0, 0, 2});           // 5 drawn
  add({6, 0, 0}, {0, 0, 0});           // 6 zero, hidden by default
  add({kInf, 0, 0}, {1, 1, 0});        // 7 Inf position
  add({8, 0, 0}, {kNaN, kNaN, kNaN});  // 8 all NaN
  add({9, 0, 0}, {0.5f, 0.5f, 0.5f});  // 9 drawn

  const Scene scene = explicitScene();
  GlyphBuildReport report;
  const Tracked set = track(scene, f, &report);
  EXPECT_EQ(report.skippedNonFinite, 6u);
  EXPECT_EQ(report.hiddenZero, 1u);
  EXPECT_EQ(report.culledSmall, 0u);
  ASSERT_EQ(set.count(), 3u);
  EXPECT_EQ(set.sourceIndex, (std::vector<std::uint32_t>{0, 5, 9}));
  for (std::size_t g = 0; g < set.count(); ++g) {
    EXPECT_TRUE(finite3(set.center[g])) << g;
    EXPECT_TRUE(finite3(set.direction[g])) << g;
    EXPECT_TRUE(finite3(set.color[g])) << g;
    EXPECT_TRUE(std::isfinite(set.size[g])) << g;
    EXPECT_TRUE(std::isfinite(set.magnitude[g])) << g;
  }
  // The report pointer is optional.
  EXPECT_EQ(buildGlyphs(scene, f).count(), 3u);
}

TEST(BuildGlyphs, ZeroVectorsHiddenByDefault) {
  const VectorField f =
      scatteredField({{1, 0, 0}, {0, 0, 0}, {-0.0f, 0.0f, -0.0f}, {0, 2, 0}, {0, 0, 0}}, 5);
  Scene scene = explicitScene();
  ASSERT_EQ(scene.glyphs.zeroVectors, ZeroVectorLook::Hide);
  GlyphBuildReport report;
  const Tracked set = track(scene, f, &report);
  EXPECT_EQ(report.hiddenZero, 3u);
  EXPECT_EQ(report.skippedNonFinite, 0u);
  EXPECT_EQ(report.culledSmall, 0u);
  EXPECT_EQ(set.sourceIndex, (std::vector<std::uint32_t>{0, 3}));
}

TEST(BuildGlyphs, ZeroVectorsAsDots) {
  const VectorField f =
      scatteredField({{1, 0, 0}, {0, 0, 0}, {-0.0f, 0.0f, -0.0f}, {0, 2, 0}, {0, 0, 0}}, 5);
  for (const std::string& map : materials::Colormap::names()) {
    Scene scene = explicitScene();
    scene.glyphs.zeroVectors = ZeroVectorLook::Dot;
    scene.glyphs.colormap = map;
    scene.glyphs.size = 0.8;
    scene.glyphs.colorRange = glm::dvec2(0.5, 2.0);  // magnitude 0 lies below: colormap(0)
    scene.glyphs.scale = ScaleMapping::Linear;
    GlyphBuildReport report;
    const Tracked set = track(scene, f, &report);
    EXPECT_EQ(report.hiddenZero, 0u) << map;
    ASSERT_EQ(set.count(), 5u) << map;
    const glm::vec3 zeroColour = materials::Colormap::byName(map)(0.0f);
    std::size_t dots = 0;
    for (std::size_t g = 0; g < set.count(); ++g) {
      const std::uint32_t src = set.sourceIndex[g];
      EXPECT_EQ(set.center[g], f.positions[src]);
      EXPECT_TRUE(finite3(set.color[g])) << map << " " << g;
      if (length(f.vectors[src]) != 0.0) continue;
      ++dots;
      // Exactly zero, so the tracer draws an isotropic glyph (no −0 tricks: compare as values).
      EXPECT_EQ(set.direction[g].x, 0.0f);
      EXPECT_EQ(set.direction[g].y, 0.0f);
      EXPECT_EQ(set.direction[g].z, 0.0f);
      EXPECT_EQ(set.magnitude[g], 0.0f);
      EXPECT_FLOAT_EQ(set.size[g], kZeroDotScale * 0.8f) << map;
      expectVecNear(set.color[g], zeroColour, 1e-6, map + " dot colour");
    }
    EXPECT_EQ(dots, 3u) << map;
  }
}

TEST(BuildGlyphs, DirectionsUnitAndSourceIndexPointsBack) {
  std::mt19937 rng(2024);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  std::uniform_real_distribution<float> logMag(-3.0f, 3.0f);
  std::vector<glm::vec3> vectors;
  for (int i = 0; i < 3000; ++i) {
    glm::vec3 d(gauss(rng), gauss(rng), gauss(rng));
    if (glm::length(d) < 1e-3f) d = glm::vec3(1, 0, 0);
    vectors.push_back(glm::normalize(d) * std::pow(10.0f, logMag(rng)));
  }
  const VectorField f = scatteredField(vectors, 77);
  Scene scene = explicitScene();  // uniform: nothing culled
  const Tracked set = track(scene, f);
  ASSERT_EQ(set.count(), f.vectors.size());
  ASSERT_EQ(set.direction.size(), set.count());
  ASSERT_EQ(set.magnitude.size(), set.count());
  ASSERT_EQ(set.size.size(), set.count());
  ASSERT_EQ(set.color.size(), set.count());
  ASSERT_EQ(set.sourceIndex.size(), set.count());
  std::set<std::uint32_t> seen;
  for (std::size_t g = 0; g < set.count(); ++g) {
    const std::uint32_t src = set.sourceIndex[g];
    ASSERT_LT(src, f.vectors.size());
    EXPECT_TRUE(seen.insert(src).second) << "source " << src << " drawn twice";
    EXPECT_EQ(set.center[g], f.positions[src]) << g;
    const double m = length(f.vectors[src]);
    EXPECT_NEAR(set.magnitude[g], m, 1e-6 * m) << g;
    EXPECT_NEAR(length(set.direction[g]), 1.0, 1e-6) << g;
    const glm::dvec3 expectedDir = glm::dvec3(f.vectors[src]) / m;
    expectVecNear(set.direction[g], glm::vec3(expectedDir), kDirectionTolerance,
                  "direction " + std::to_string(g));
  }
}

// A field's units should not decide which glyphs exist: magnitudes far from 1 (whose squares
// leave float range) are still non-zero vectors with unit directions.
TEST(BuildGlyphs, ExtremeButFiniteMagnitudes) {
  const std::vector<glm::vec3> vectors = {
      {1e-25f, 0, 0}, {0, 3e-30f, 4e-30f}, {0, 0, -1e-40f},  // subnormal
      {1e25f, 0, 0},  {0, -3e30f, 4e30f},  {1, 2, 2}};
  const VectorField f = scatteredField(vectors, 3);
  const FieldStats stats = computeStats(f);
  EXPECT_EQ(stats.zero, 0u);
  EXPECT_EQ(stats.nonFinite, 0u);
  EXPECT_NEAR(stats.minMagnitude, 1e-40, 1e-40 * 1e-3);
  EXPECT_NEAR(stats.maxMagnitude, 5e30, 5e30 * 1e-6);

  Scene scene;
  scene.glyphs.scale = ScaleMapping::Uniform;
  resolveDefaults(scene, f, stats);
  GlyphBuildReport report;
  const Tracked set = track(scene, f, &report);
  EXPECT_EQ(report.hiddenZero, 0u);
  EXPECT_EQ(report.skippedNonFinite, 0u);
  ASSERT_EQ(set.count(), vectors.size());
  for (std::size_t g = 0; g < set.count(); ++g) {
    const glm::vec3& v = f.vectors[set.sourceIndex[g]];
    const double m = length(v);
    EXPECT_NEAR(set.magnitude[g], m, 1e-5 * m) << g;
    EXPECT_NEAR(length(set.direction[g]), 1.0, 1e-6) << g;
    expectVecNear(set.direction[g], glm::vec3(glm::dvec3(v) / m), kDirectionTolerance,
                  std::to_string(g));
    EXPECT_TRUE(finite3(set.color[g])) << g;
    EXPECT_GT(set.size[g], 0.0f) << g;
  }
}

TEST(BuildGlyphs, SizeIsSizeTimesVisibility) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> mag(0.02f, 2.5f);  // magnitude_max is 2
  std::vector<glm::vec3> vectors;
  for (int i = 0; i < 300; ++i) vectors.push_back(glm::vec3(0.6f, -0.8f, 0.0f) * mag(rng));
  const VectorField f = scatteredField(vectors, 9);
  for (ScaleMapping m : kMappings) {
    for (double s : {0.5, 1.0, 2.0, 5.0}) {
      Scene scene = explicitScene();
      scene.glyphs.scale = m;
      scene.glyphs.scaleFactor = s;
      GlyphBuildReport report;
      const Tracked set = track(scene, f, &report);
      ASSERT_EQ(set.count() + report.culledSmall, f.vectors.size()) << name(m);
      EXPECT_EQ(report.culledSmall, 0u) << name(m) << " s=" << s;
      for (std::size_t g = 0; g < set.count(); ++g) {
        const float magnitude = static_cast<float>(length(f.vectors[set.sourceIndex[g]]));
        const double expected =
            0.3 * expectedVisibility(m, s, static_cast<double>(magnitude / 2.0f));
        EXPECT_NEAR(set.size[g], expected, 1e-6 + 2e-5 * expected) << label(m, s, magnitude / 2.0);
      }
    }
  }
}

TEST(BuildGlyphs, MinScaleCulls) {
  // Linear, s = 1, magnitude_max = 1: visibility = min(|v|, 1).
  const std::vector<float> mags = {0.1f, 0.2f, 0.25f, 0.3f, 0.9f, 1.5f};
  std::vector<glm::vec3> vectors;
  for (float m : mags) vectors.emplace_back(0.0f, m, 0.0f);
  const VectorField f = scatteredField(vectors, 4);
  Scene scene = explicitScene();
  scene.glyphs.scale = ScaleMapping::Linear;
  scene.glyphs.scaleFactor = 1.0;
  scene.glyphs.magnitudeMax = 1.0;
  scene.glyphs.size = 2.0;
  scene.glyphs.minScale = 0.25;
  GlyphBuildReport report;
  const Tracked set = track(scene, f, &report);
  EXPECT_EQ(report.culledSmall, 2u);
  EXPECT_EQ(report.hiddenZero, 0u);
  // Exactly at min_scale is not "below" it: kept.
  ASSERT_EQ(set.sourceIndex, (std::vector<std::uint32_t>{2, 3, 4, 5}));
  for (std::size_t g = 0; g < set.count(); ++g) {
    const double m = mags[set.sourceIndex[g]];
    EXPECT_NEAR(set.size[g], 2.0 * std::min(m, 1.0), 1e-6) << g;
    EXPECT_GE(set.size[g], 0.25f * 2.0f) << g;
  }

  // With min_scale = 0 nothing is culled by the threshold, but no drawn glyph has size 0, even
  // when the mapping underflows (x^200 for x = 0.05).
  scene.glyphs.minScale = 0.0;
  scene.glyphs.scale = ScaleMapping::Power;
  scene.glyphs.scaleFactor = 200.0;
  const Tracked all = track(scene, f, &report);
  EXPECT_EQ(all.count() + report.culledSmall, mags.size());
  for (std::size_t g = 0; g < all.count(); ++g) EXPECT_GT(all.size[g], 0.0f) << g;
}

TEST(BuildGlyphs, ColormapEndpointsAndMidpoint) {
  // Magnitudes exactly representable: 0.5, 2, 1.25 (the middle of [0.5, 2]), below and above.
  const std::vector<glm::vec3> vectors = {
      {0.5f, 0, 0}, {0, 2.0f, 0}, {0, 0, 1.25f}, {0.25f, 0, 0}, {0, 3.0f, 0}};
  const VectorField f = scatteredField(vectors, 6);
  for (const std::string& map : materials::Colormap::names()) {
    const materials::Colormap& cm = materials::Colormap::byName(map);
    const glm::vec3 c0 = cm(0.0f);
    const glm::vec3 c1 = cm(1.0f);
    ASSERT_GT(glm::length(c1 - c0), 0.05f) << map << ": endpoints must differ for this test";
    Scene scene = explicitScene();
    scene.glyphs.colormap = map;
    scene.glyphs.colorRange = glm::dvec2(0.5, 2.0);
    const Tracked set = track(scene, f);
    ASSERT_EQ(set.count(), vectors.size()) << map;
    const std::array<glm::vec3, 5> expected = {c0, c1, cm(0.5f), c0, c1};
    for (std::size_t g = 0; g < set.count(); ++g) {
      expectVecNear(set.color[g], expected[set.sourceIndex[g]], 1e-6,
                    map + " source " + std::to_string(set.sourceIndex[g]));
    }
  }
}

// The 99.5th-percentile magnitude, computed here by sorting (the code uses nth_element).
double robustMax(const VectorField& f) {
  std::vector<double> m;
  for (const glm::vec3& v : f.vectors) {
    if (finite3(v) && length(v) > 0.0) m.push_back(static_cast<float>(length(v)));
  }
  std::sort(m.begin(), m.end());
  return m[static_cast<std::size_t>(std::floor(kRobustMagnitudeQuantile * (m.size() - 1)))];
}

TEST(BuildGlyphs, DefaultColorRangeRunsFromZeroToTheRobustMaximum) {
  VectorField f = gridField({8, 7, 6}, glm::dvec3(0.0), glm::dvec3(1.0), 55);
  // One wild outlier must not compress everybody else's colours.
  f.vectors[17] = glm::vec3(1e6f, 0.0f, 0.0f);
  const double top = robustMax(f);
  std::size_t iMax = 0;
  for (std::size_t i = 0; i < f.vectors.size(); ++i) {
    if (i != 17 && length(f.vectors[i]) > length(f.vectors[iMax])) iMax = i;
  }
  f.vectors[3] = glm::vec3(0.0f, 1e-30f, 0.0f);  // nearly zero: the bottom of the map
  const std::size_t iMin = 3;
  Scene scene;
  scene.glyphs.colormap = "plasma";
  scene.glyphs.scale = ScaleMapping::Uniform;
  resolveDefaults(scene, f, computeStats(f));
  const Tracked set = track(scene, f);
  ASSERT_EQ(set.count(), f.vectors.size());
  const materials::Colormap& cm = materials::Colormap::byName("plasma");
  for (std::size_t g = 0; g < set.count(); ++g) {
    if (set.sourceIndex[g] == iMin) expectVecNear(set.color[g], cm(0.0f), 1e-5, "min");
    if (set.sourceIndex[g] == iMax) expectVecNear(set.color[g], cm(1.0f), 1e-5, "max");
    if (set.sourceIndex[g] == 17) expectVecNear(set.color[g], cm(1.0f), 1e-5, "outlier");
    // Below the robust top, colours follow magnitude / top.
    if (set.magnitude[g] < top) {
      expectVecNear(set.color[g], cm(static_cast<float>(set.magnitude[g] / top)), 1e-5, "mid");
    }
  }
}

TEST(BuildGlyphs, ConstantColourDecodedFromSrgb) {
  const glm::dvec3 srgb(0.02, 0.5, 1.0);  // one component below the linear-segment knee
  const VectorField f = scatteredField({{1, 0, 0}, {0, 0, 0}, {0, 0.3f, 0}, {0, 0, 2}}, 12);
  Scene scene = explicitScene();
  scene.glyphs.color = srgb;
  scene.glyphs.zeroVectors = ZeroVectorLook::Dot;
  const Tracked set = track(scene, f);
  ASSERT_EQ(set.count(), 4u);
  const glm::vec3 viaLibrary = materials::srgbToLinear(glm::vec3(srgb));
  const glm::vec3 byHand(decodeSrgb(srgb.x), decodeSrgb(srgb.y), decodeSrgb(srgb.z));
  ASSERT_NEAR(byHand.y, 0.2140, 1e-4);  // sanity: mid-grey sRGB is ~21% linear
  for (std::size_t g = 0; g < set.count(); ++g) {
    EXPECT_EQ(set.color[g], viaLibrary) << g;
    expectVecNear(set.color[g], byHand, 1e-6, "constant colour " + std::to_string(g));
  }
}

// ---------------------------------------------------------------------------------------------
// computeStats()

TEST(ComputeStats, CountsMagnitudesAndBounds) {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<float> pos(-10.0f, 10.0f);
  std::uniform_real_distribution<float> comp(-2.0f, 2.0f);
  std::uniform_int_distribution<int> kind(0, 19);
  VectorField f;
  std::size_t nonFinite = 0, zero = 0;
  double lo = 1e300, hi = 0.0;
  glm::dvec3 lower(1e300), upper(-1e300);
  for (int i = 0; i < 5000; ++i) {
    glm::vec3 p(pos(rng), pos(rng), pos(rng));
    glm::vec3 v(comp(rng), comp(rng), comp(rng));
    const int k = kind(rng);
    if (k == 0) v.y = kNaN;
    if (k == 1) v.z = -kInf;
    if (k == 2) v = glm::vec3(0.0f);
    if (k == 3) p.x = kNaN;
    if (k == 4) p.z = kInf;
    if (k == 5) {
      // A far-out point whose vector is non-finite: its position is finite, but it is never
      // drawn. Keep it inside the other points' hull so the bounds do not depend on whether
      // such points count.
      p *= 0.1f;
      v.x = kInf;
    }
    f.positions.push_back(p);
    f.vectors.push_back(v);
    if (!finite3(p) || !finite3(v)) {
      ++nonFinite;
      continue;
    }
    lower = glm::min(lower, glm::dvec3(p));
    upper = glm::max(upper, glm::dvec3(p));
    const double m = length(v);
    if (m == 0.0) {
      ++zero;
      continue;
    }
    lo = std::min(lo, m);
    hi = std::max(hi, m);
  }
  ASSERT_GT(nonFinite, 0u);
  ASSERT_GT(zero, 0u);
  const FieldStats s = computeStats(f);
  EXPECT_EQ(s.count, f.vectors.size());
  EXPECT_EQ(s.nonFinite, nonFinite);
  EXPECT_EQ(s.zero, zero);
  EXPECT_NEAR(s.minMagnitude, lo, 1e-6 * lo);
  EXPECT_NEAR(s.maxMagnitude, hi, 1e-6 * hi);
  EXPECT_GT(s.minMagnitude, 0.0f);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(s.lower[a], static_cast<float>(lower[a])) << a;
    EXPECT_EQ(s.upper[a], static_cast<float>(upper[a])) << a;
  }
}

TEST(ComputeStats, EmptyAndDegenerateFields) {
  const FieldStats empty = computeStats(VectorField{});
  EXPECT_EQ(empty.count, 0u);
  EXPECT_EQ(empty.nonFinite, 0u);
  EXPECT_EQ(empty.zero, 0u);
  EXPECT_EQ(empty.minMagnitude, 0.0f);
  EXPECT_EQ(empty.maxMagnitude, 0.0f);
  EXPECT_TRUE(finite3(empty.lower));
  EXPECT_TRUE(finite3(empty.upper));

  const VectorField zeros = scatteredField({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, 1);
  const FieldStats z = computeStats(zeros);
  EXPECT_EQ(z.count, 3u);
  EXPECT_EQ(z.zero, 3u);
  EXPECT_EQ(z.minMagnitude, 0.0f);
  EXPECT_EQ(z.maxMagnitude, 0.0f);
  for (const glm::vec3& p : zeros.positions) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(z.lower[a], p[a]);
      EXPECT_GE(z.upper[a], p[a]);
    }
  }

  VectorField allBad = scatteredField({{kNaN, 0, 0}, {0, kInf, 0}}, 2);
  const FieldStats b = computeStats(allBad);
  EXPECT_EQ(b.nonFinite, 2u);
  EXPECT_EQ(b.maxMagnitude, 0.0f);
  EXPECT_TRUE(finite3(b.lower));
  EXPECT_TRUE(finite3(b.upper));

  const VectorField single = scatteredField({{0, 3, 4}}, 8);
  const FieldStats one = computeStats(single);
  EXPECT_FLOAT_EQ(one.minMagnitude, 5.0f);
  EXPECT_FLOAT_EQ(one.maxMagnitude, 5.0f);
  EXPECT_EQ(one.lower, single.positions[0]);
  EXPECT_EQ(one.upper, single.positions[0]);
}

// ---------------------------------------------------------------------------------------------
// resolveDefaults()

TEST(ResolveDefaults, FillsDataDependentDefaults) {
  const glm::dvec3 spacing(2.0, 0.5, 1.25);
  const VectorField f = gridField({10, 12, 8}, glm::dvec3(5.0, -2.0, 0.0), spacing, 17);
  const FieldStats stats = computeStats(f);
  Scene scene;
  resolveDefaults(scene, f, stats);
  ASSERT_TRUE(scene.glyphs.size.has_value());
  EXPECT_DOUBLE_EQ(*scene.glyphs.size, 0.5 * 0.5);  // half the smallest spacing
  ASSERT_TRUE(scene.glyphs.magnitudeMax.has_value());
  EXPECT_DOUBLE_EQ(*scene.glyphs.magnitudeMax, robustMax(f));
  ASSERT_TRUE(scene.glyphs.colorRange.has_value());
  EXPECT_DOUBLE_EQ(scene.glyphs.colorRange->x, 0.0);
  EXPECT_DOUBLE_EQ(scene.glyphs.colorRange->y, robustMax(f));
  ASSERT_TRUE(scene.lighting.ao.distance.has_value());
  EXPECT_DOUBLE_EQ(*scene.lighting.ao.distance, 4.0 * 0.25);
  EXPECT_TRUE(scene.camera.position.has_value());
  EXPECT_TRUE(scene.camera.lookAt.has_value());

  // Independent check of the data range the stats claim.
  double lo = 1e300, hi = 0.0;
  for (const glm::vec3& v : f.vectors) {
    lo = std::min(lo, length(v));
    hi = std::max(hi, length(v));
  }
  EXPECT_NEAR(stats.minMagnitude, lo, 1e-6 * lo);
  EXPECT_NEAR(stats.maxMagnitude, hi, 1e-6 * hi);
  EXPECT_LE(*scene.glyphs.magnitudeMax, hi);

  // Resolving again changes nothing.
  Scene again = scene;
  resolveDefaults(again, f, stats);
  EXPECT_EQ(again, scene);
}

TEST(ResolveDefaults, LeavesUserValuesUntouched) {
  const VectorField f = gridField({6, 6, 6}, glm::dvec3(0.0), glm::dvec3(1.0), 3);
  const FieldStats stats = computeStats(f);
  Scene scene;
  scene.glyphs.size = 0.7;
  scene.glyphs.magnitudeMax = 3.0;
  scene.glyphs.colorRange = glm::dvec2(0.1, 0.2);
  scene.lighting.ao.distance = 9.0;
  scene.glyphs.twig.lengthScale = 5.0;
  scene.camera.position = glm::dvec3(10.0, 20.0, 30.0);
  scene.camera.lookAt = glm::dvec3(1.0, 2.0, 3.0);
  const Scene before = scene;
  resolveDefaults(scene, f, stats);
  EXPECT_EQ(scene, before);

  Scene ortho = before;
  ortho.camera.projection = Projection::Orthographic;
  ortho.camera.viewHeight = 12.5;
  const Scene orthoBefore = ortho;
  resolveDefaults(ortho, f, stats);
  EXPECT_EQ(ortho, orthoBefore);

  // AO distance follows a user-set size.
  Scene sizeOnly;
  sizeOnly.glyphs.size = 0.7;
  resolveDefaults(sizeOnly, f, stats);
  EXPECT_DOUBLE_EQ(*sizeOnly.glyphs.size, 0.7);
  EXPECT_DOUBLE_EQ(*sizeOnly.lighting.ao.distance, 4.0 * 0.7);
  EXPECT_DOUBLE_EQ(*sizeOnly.glyphs.magnitudeMax, robustMax(f));
  // A twig of the largest (robust) magnitude is as long as the other shapes: 2 · size.
  EXPECT_DOUBLE_EQ(*sizeOnly.glyphs.twig.lengthScale, 2.0 * 0.7 / robustMax(f));
}

struct Frame {
  glm::dvec3 forward, right, up;
};

Frame cameraFrame(const CameraSettings& cam) {
  Frame fr;
  fr.forward = glm::normalize(*cam.lookAt - *cam.position);
  fr.right = glm::normalize(glm::cross(fr.forward, cam.up));
  fr.up = glm::cross(fr.right, fr.forward);
  return fr;
}

std::array<glm::dvec3, 8> expandedCorners(const FieldStats& stats, double size) {
  const glm::dvec3 lo = glm::dvec3(stats.lower) - size;
  const glm::dvec3 hi = glm::dvec3(stats.upper) + size;
  std::array<glm::dvec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    c[i] = glm::dvec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  }
  return c;
}

struct Dataset {
  std::string what;
  VectorField field;
};

std::vector<Dataset> framingDatasets() {
  std::vector<Dataset> d;
  d.push_back({"quake-like block", gridField({56, 34, 24}, glm::dvec3(0.0), glm::dvec3(100.0), 1)});
  d.push_back({"flat sheet", gridField({40, 30, 1}, glm::dvec3(-7, 3, 2), glm::dvec3(0.5), 2)});
  d.push_back({"long rod", gridField({200, 2, 2}, glm::dvec3(1e3, 0, -50), {1.0, 0.2, 0.3}, 3)});
  d.push_back({"tall column", gridField({3, 3, 60}, glm::dvec3(0.0), {2.0, 2.0, 0.1}, 4)});
  d.push_back({"single point", gridField({1, 1, 1}, glm::dvec3(4, 5, 6), glm::dvec3(1.0), 5)});
  return d;
}

TEST(ResolveDefaults, PerspectiveFramingContainsData) {
  const std::array<glm::ivec2, 6> sizes = {glm::ivec2{1920, 1080}, {1080, 1920}, {1000, 1000},
                                           {3000, 1000},           {400, 1200},  {64, 48}};
  const std::array<double, 7> fovs = {5.0, 10.0, 25.0, 40.0, 70.0, 110.0, 170.0};
  const std::array<glm::dvec3, 2> ups = {glm::dvec3(0, 0, 1), glm::dvec3(0, 1, 0)};
  for (const Dataset& data : framingDatasets()) {
    const FieldStats stats = computeStats(data.field);
    for (glm::ivec2 wh : sizes) {
      for (double fov : fovs) {
        for (const glm::dvec3& up : ups) {
          Scene scene;
          scene.output.width = wh.x;
          scene.output.height = wh.y;
          scene.camera.fov = fov;
          scene.camera.up = up;
          resolveDefaults(scene, data.field, stats);
          const std::string what = data.what + " " + std::to_string(wh.x) + "x" +
                                   std::to_string(wh.y) + " fov " + std::to_string(fov);
          ASSERT_TRUE(scene.camera.position && scene.camera.lookAt) << what;
          const CameraSettings& cam = scene.camera;
          const Frame fr = cameraFrame(cam);
          const double aspect = static_cast<double>(wh.x) / wh.y;
          const double tanV = std::tan(fov * kPi / 360.0);
          const double tanH = tanV * aspect;
          double fill = 0.0;  // largest normalised image coordinate reached
          for (const glm::dvec3& corner : expandedCorners(stats, *scene.glyphs.size)) {
            const glm::dvec3 d = corner - *cam.position;
            const double z = glm::dot(d, fr.forward);
            ASSERT_GT(z, 0.0) << what << ": corner behind the camera";
            const double x = glm::dot(d, fr.right) / z;
            const double y = glm::dot(d, fr.up) / z;
            EXPECT_LE(std::abs(x), tanH) << what << ": corner outside horizontally";
            EXPECT_LE(std::abs(y), tanV) << what << ": corner outside vertically";
            fill = std::max({fill, std::abs(x) / tanH, std::abs(y) / tanV});
          }
          // Not absurdly far away either (only meaningful for moderate fields of view).
          if (fov <= 70.0 && aspect <= 2.0 && aspect >= 0.5) {
            EXPECT_GT(fill, 0.25) << what << ": data framed far too small";
          }
        }
      }
    }
  }
}

TEST(ResolveDefaults, OrthographicViewHeightContainsData) {
  const std::array<glm::ivec2, 5> sizes = {
      glm::ivec2{1920, 1080}, {1080, 1920}, {1000, 1000}, {3000, 1000}, {400, 1200}};
  for (const Dataset& data : framingDatasets()) {
    const FieldStats stats = computeStats(data.field);
    for (glm::ivec2 wh : sizes) {
      Scene scene;
      scene.output.width = wh.x;
      scene.output.height = wh.y;
      scene.camera.projection = Projection::Orthographic;
      resolveDefaults(scene, data.field, stats);
      const std::string what = data.what + " " + std::to_string(wh.x) + "x" + std::to_string(wh.y);
      ASSERT_TRUE(scene.camera.viewHeight && scene.camera.position && scene.camera.lookAt) << what;
      const CameraSettings& cam = scene.camera;
      const Frame fr = cameraFrame(cam);
      const double aspect = static_cast<double>(wh.x) / wh.y;
      const double halfV = 0.5 * *cam.viewHeight;
      const double halfH = halfV * aspect;
      double fill = 0.0;
      for (const glm::dvec3& corner : expandedCorners(stats, *scene.glyphs.size)) {
        const glm::dvec3 d = corner - *cam.position;
        EXPECT_GT(glm::dot(d, fr.forward), 0.0) << what << ": corner behind the camera";
        const double x = glm::dot(d, fr.right);
        const double y = glm::dot(d, fr.up);
        EXPECT_LE(std::abs(x), halfH) << what;
        EXPECT_LE(std::abs(y), halfV) << what;
        fill = std::max({fill, std::abs(x) / halfH, std::abs(y) / halfV});
      }
      if (aspect <= 2.0 && aspect >= 0.5) {
        EXPECT_GT(fill, 0.25) << what;
      }
    }
  }
}

}  // namespace
}  // namespace gt::scene

namespace gt::scene {
namespace {

// ---------------------------------------------------------------------------------------------
// The glyph set's octahedral direction encoding.

TEST(GlyphSetDirections, RoundTripWithinTheQuantisationBound) {
  std::mt19937 rng(77);
  std::normal_distribution<double> n(0.0, 1.0);
  double worst = 0.0;
  std::vector<glm::dvec3> cases = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0},
                                   {0, 0, 1}, {0, 0, -1}, {1, 1, 1}, {-1, -1, -1}};
  for (int i = 0; i < 200000; ++i) cases.emplace_back(n(rng), n(rng), n(rng));
  for (const glm::dvec3& raw : cases) {
    const glm::dvec3 v = glm::normalize(raw);
    const std::uint32_t code = encodeDirection(glm::vec3(v));
    ASSERT_NE(code, kZeroDirection);
    const glm::dvec3 back(decodeDirection(code));
    EXPECT_NEAR(glm::length(back), 1.0, 1e-6);
    worst = std::max(worst, glm::length(back - v));
  }
  // 16 bits over [−1, 1] on the octahedron: half a quantum (1.5e-5) stretched by at most ~4 where
  // the octahedron is most oblique to the sphere; measured 6.3e-5 (0.0036°).
  EXPECT_LT(worst, kDirectionTolerance) << worst;
}

TEST(GlyphSetDirections, ZeroIsReservedAndNeverProduced) {
  EXPECT_EQ(encodeDirection(glm::vec3(0.0f)), kZeroDirection);
  EXPECT_EQ(encodeDirection(glm::vec3(-0.0f, 0.0f, -0.0f)), kZeroDirection);
  EXPECT_EQ(decodeDirection(kZeroDirection), glm::vec3(0.0f));
  // The one real direction whose code would be all ones (−1/32767, −1/32767 on the folded
  // octahedron, i.e. almost straight down) still decodes to a unit vector near it.
  const glm::vec3 nearlyDown = glm::normalize(glm::vec3(-1e-5f, -1e-5f, -1.0f));
  const std::uint32_t code = encodeDirection(nearlyDown);
  EXPECT_NE(code, kZeroDirection);
  EXPECT_LT(glm::length(decodeDirection(code) - nearlyDown), 1e-3f);
}

TEST(GlyphSetDirections, TwentyEightBytesPerGlyph) {
  GlyphSet set;
  set.reserve(1000);
  for (int i = 0; i < 1000; ++i)
    set.push(glm::vec3(static_cast<float>(i)), glm::vec3(1, 0, 0), 1.0f, 1.0f, kOpaqueWhite);
  EXPECT_EQ(set.bytes(), 1000u * 28u);
}

TEST(GlyphSetColors, PackedColourRoundTripsWithinOneSrgbStep) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) {
    const glm::vec3 linear(unit(rng), unit(rng), unit(rng));
    const float opacity = unit(rng);
    const glm::vec4 back = unpackColor(packColor(linear, opacity));
    for (int c = 0; c < 3; ++c) {
      // Rounding to 8 bits moves the sRGB-encoded value by at most half a step.
      const float srgb = materials::linearToSrgb(linear[c]);
      EXPECT_NEAR(materials::linearToSrgb(back[c]), srgb, 0.5f / 255.0f + 1e-6f);
    }
    EXPECT_NEAR(back.a, opacity, 0.5f / 255.0f + 1e-6f);
  }
  // The ends are exact, and out-of-range input is clamped, never wrapped.
  EXPECT_EQ(unpackColor(packColor(glm::vec3(0.0f), 0.0f)), glm::vec4(0.0f));
  EXPECT_EQ(unpackColor(packColor(glm::vec3(1.0f), 1.0f)), glm::vec4(1.0f));
  EXPECT_EQ(unpackColor(packColor(glm::vec3(-3.0f, 7.0f, NAN), 2.0f)),
            glm::vec4(0.0f, 1.0f, 0.0f, 1.0f));
}

}  // namespace
}  // namespace gt::scene
