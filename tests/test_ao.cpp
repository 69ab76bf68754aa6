// Ambient occlusion against closed forms, and its convergence against random sampling.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "geometry/frame.h"
#include "geometry/sphere.h"
#include "tracer/embree_scene.h"
#include "tracer/integrator.h"
#include "tracer/sampler.h"

namespace gt::tracer {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

scene::GlyphSet singleGlyph(const glm::vec3& centre, const glm::vec3& dir, float size) {
  scene::GlyphSet g;
  g.push(centre, dir, 1.0f, size);
  return g;
}

frame::ShadingSettings unboundedAo() {
  frame::ShadingSettings s;
  s.aoDistance = std::numeric_limits<float>::infinity();
  return s;
}

// A sphere of radius R whose centre is at distance d, at angle θ from the normal, entirely above
// the horizon: its cosine-weighted occlusion is exactly (R/d)² cos θ (the form factor of a
// sphere seen from a differential area).
struct OccluderCase {
  float radiusOverDistance;
  float thetaDegrees;
};

class SphereOccluder : public ::testing::TestWithParam<OccluderCase> {};

TEST_P(SphereOccluder, MatchesFormFactor) {
  const OccluderCase c = GetParam();
  const float d = 10.0f;
  const float R = c.radiusOverDistance * d;
  const float theta = c.thetaDegrees * kPi / 180.0f;
  ASSERT_LT(theta + std::asin(c.radiusOverDistance), kPi / 2) << "occluder must be above horizon";
  // Tilt the receiver's normal too, so nothing relies on the normal being +z.
  const glm::vec3 normal = glm::normalize(glm::vec3(0.3f, -0.2f, 1.0f));
  const geometry::Frame f = geometry::frameAround(normal);
  const glm::vec3 toSphere = std::sin(theta) * f.tangent + std::cos(theta) * f.axis;
  const glm::vec3 receiver(1.0f, 2.0f, 3.0f);
  const scene::GlyphSet glyphs = singleGlyph(receiver + d * toSphere, glm::vec3(0, 0, 1), R);
  const EmbreeScene scene(glyphs, {scene::GlyphShape::Sphere, 1.0f});
  const Sampler sampler(7);
  const Integrator integrator(scene, unboundedAo(), sampler);

  constexpr int kSamples = 1024;
  constexpr int kPixels = 64;
  double occlusion = 0.0;
  for (int p = 0; p < kPixels; ++p) {
    occlusion += 1.0 - integrator.ambientVisibility(receiver, normal, kNoGlyph, p, 0, kSamples);
  }
  occlusion /= kPixels;
  const double expected = c.radiusOverDistance * c.radiusOverDistance * std::cos(theta);
  // 65536 stratified rays: the estimate is good to well under 1% of the occluded fraction.
  EXPECT_NEAR(occlusion, expected, 0.01 * expected + 2e-4)
      << "R/d = " << c.radiusOverDistance << ", theta = " << c.thetaDegrees;
}

INSTANTIATE_TEST_SUITE_P(Tilted, SphereOccluder,
                         ::testing::Values(OccluderCase{0.3f, 30.0f}, OccluderCase{0.5f, 20.0f},
                                           OccluderCase{0.2f, 60.0f}, OccluderCase{0.4f, 45.0f}),
                         [](const ::testing::TestParamInfo<OccluderCase>& info) {
                           return "RoverD" +
                                  std::to_string(
                                      static_cast<int>(info.param.radiusOverDistance * 100)) +
                                  "pct_theta" +
                                  std::to_string(static_cast<int>(info.param.thetaDegrees)) + "deg";
                         });

// A partly opaque occluder blocks each AO ray with probability equal to its opacity (the coin
// is a function of the ray and the glyph), so the occlusion is opacity × (R/d)² cos θ.
TEST(AmbientOcclusion, PartlyOpaqueOccluderScalesTheFormFactor) {
  const float d = 10.0f, R = 4.0f, theta = 30.0f * kPi / 180.0f;
  scene::GlyphSet glyphs;
  // Opacity 0.4 is stored exactly: 102 / 255.
  glyphs.push(d * glm::vec3(std::sin(theta), 0.0f, std::cos(theta)), glm::vec3(0, 0, 1), 0.4f, R,
              scene::packColor(glm::vec3(1.0f), 0.4f));
  const EmbreeScene scene(glyphs, {scene::GlyphShape::Sphere, 1.0f});
  const Sampler sampler(2);
  const Integrator integrator(scene, unboundedAo(), sampler);
  double occlusion = 0.0;
  constexpr int kPixels = 64;
  for (int p = 0; p < kPixels; ++p) {
    occlusion +=
        1.0 - integrator.ambientVisibility(glm::vec3(0), glm::vec3(0, 0, 1), kNoGlyph, p, 0, 1024);
  }
  occlusion /= kPixels;
  const double expected = 0.4 * (R / d) * (R / d) * std::cos(theta);
  // 65536 rays, each a Bernoulli(0.4) coin on top of the geometry: a few 1e-3 of noise.
  EXPECT_NEAR(occlusion, expected, 0.03 * expected);
  // The same pixel and sample give the same answer every time.
  EXPECT_EQ(integrator.ambientVisibility(glm::vec3(0), glm::vec3(0, 0, 1), kNoGlyph, 7, 3, 64),
            integrator.ambientVisibility(glm::vec3(0), glm::vec3(0, 0, 1), kNoGlyph, 7, 3, 64));
}

TEST(AmbientOcclusion, OccluderBeyondDistanceDoesNotCount) {
  const glm::vec3 normal(0, 0, 1);
  const scene::GlyphSet glyphs = singleGlyph(glm::vec3(0, 0, 10), glm::vec3(0, 0, 1), 3.0f);
  const EmbreeScene scene(glyphs, {scene::GlyphShape::Sphere, 1.0f});
  const Sampler sampler(1);
  frame::ShadingSettings s;
  s.aoDistance = 6.9f;  // the sphere's nearest point is at 7
  const Integrator near(scene, s, sampler);
  EXPECT_EQ(near.ambientVisibility(glm::vec3(0), normal, kNoGlyph, 0, 0, 512), 1.0f);
  s.aoDistance = 7.5f;
  const Integrator far(scene, s, sampler);
  EXPECT_LT(far.ambientVisibility(glm::vec3(0), normal, kNoGlyph, 0, 0, 512), 1.0f);
}

// An isolated convex glyph cannot occlude itself: rays leave into the outward hemisphere.
TEST(AmbientOcclusion, IsolatedConvexGlyphHasNoSelfOcclusion) {
  for (const auto shape :
       {scene::GlyphShape::Sphere, scene::GlyphShape::Ellipsoid, scene::GlyphShape::Comet}) {
    const glm::vec3 dir = glm::normalize(glm::vec3(1, 2, -0.5f));
    const scene::GlyphSet glyphs = singleGlyph(glm::vec3(5, -3, 2), dir, 2.0f);
    frame::GlyphGeometryParams params;
    params.shape = shape;
    params.ellipsoidRatio = 0.3f;
    const EmbreeScene scene(glyphs, params);
    const Sampler sampler(3);
    frame::ShadingSettings settings = unboundedAo();
    settings.aoSamples = 64;
    const Integrator integrator(scene, settings, sampler);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    int hits = 0;
    for (int i = 0; i < 400; ++i) {
      const glm::vec3 origin =
          glm::vec3(5, -3, 2) + 20.0f * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
      const glm::vec3 target = glm::vec3(5, -3, 2) + glm::vec3(u(rng), u(rng), u(rng));
      const geometry::Ray ray{origin, glm::normalize(target - origin)};
      const ShadedSample s = integrator.shade(ray, static_cast<std::uint64_t>(i), 0);
      if (s.rays <= 1) continue;  // missed
      ++hits;
      EXPECT_EQ(s.aoVisibility, 1.0f) << "ray " << i;
    }
    EXPECT_GT(hits, 100);
  }
}

// Error against the closed form, RMS over many pixels, for n AO rays.
double rmsError(SamplerKind kind, int n) {
  const glm::vec3 normal(0, 0, 1);
  const float theta = 35.0f * kPi / 180.0f;
  const float d = 10.0f;
  const float R = 4.0f;
  const scene::GlyphSet glyphs =
      singleGlyph(d * glm::vec3(std::sin(theta), 0.0f, std::cos(theta)), glm::vec3(0, 0, 1), R);
  const EmbreeScene scene(glyphs, {scene::GlyphShape::Sphere, 1.0f});
  const Sampler sampler(5, kind);
  const Integrator integrator(scene, unboundedAo(), sampler);
  const double expected = (R / d) * (R / d) * std::cos(theta);
  constexpr int kPixels = 400;
  double sum = 0.0;
  for (int p = 0; p < kPixels; ++p) {
    const double e =
        (1.0 - integrator.ambientVisibility(glm::vec3(0), normal, kNoGlyph, p, 0, n)) - expected;
    sum += e * e;
  }
  return std::sqrt(sum / kPixels);
}

TEST(AmbientOcclusion, ErrorShrinksFasterThanRandomSampling) {
  const double sobolFew = rmsError(SamplerKind::Sobol, 16);
  const double sobolMany = rmsError(SamplerKind::Sobol, 256);
  const double randomFew = rmsError(SamplerKind::Independent, 16);
  const double randomMany = rmsError(SamplerKind::Independent, 256);
  // Random sampling: error ∝ n^-1/2, a factor of 4 for 16× the rays. Scrambled Sobol' on a
  // discontinuous (visibility) integrand approaches n^-3/4, a factor of 8.
  const double randomGain = randomFew / randomMany;
  const double sobolGain = sobolFew / sobolMany;
  EXPECT_NEAR(randomGain, 4.0, 1.0);
  EXPECT_GT(sobolGain, 1.4 * randomGain);
  EXPECT_LT(sobolMany, 0.6 * randomMany);
}

// --- adaptive AO ---------------------------------------------------------------------------------

frame::ShadingSettings adaptiveAo(int samples, float error, int minSamples) {
  frame::ShadingSettings s = unboundedAo();
  s.aoSamples = samples;
  s.aoError = error;
  s.aoMinSamples = minSamples;
  return s;
}

TEST(AdaptiveAo, CountFollowsTheAgrestiCoullVariance) {
  constexpr int kPilot = 8, kMost = 1000;
  for (const float error : {0.02f, 0.05f, 0.1f, 0.3f}) {
    for (int open = 0; open <= kPilot; ++open) {
      const int n = adaptiveAoCount(open, kPilot, error, kMost);
      EXPECT_GE(n, kPilot);
      EXPECT_LE(n, kMost);
      // Symmetric in open and closed, as visibility and occlusion are.
      EXPECT_EQ(n, adaptiveAoCount(kPilot - open, kPilot, error, kMost));
      // A power of two (a whole net of the point's rays) unless clamped.
      if (n < kMost) {
        EXPECT_EQ(n & (n - 1), 0) << n;
      }
      // The count meets the target under the estimated variance, and half as many would not
      // (unless the pilot's size is the floor).
      const double p = (open + 0.5) / (kPilot + 1.0);
      const double v = p * (1.0 - p);
      if (n < kMost) {
        EXPECT_LE(std::sqrt(v / n), error * (1.0 + 1e-6));
      }
      if (n / 2 >= kPilot) {
        EXPECT_GT(std::sqrt(v / (n / 2)), error);
      }
      // A tighter target never needs fewer rays.
      EXPECT_GE(adaptiveAoCount(open, kPilot, error / 2, kMost), n);
    }
    // An undecided pilot needs no fewer rays than a unanimous one.
    EXPECT_GE(adaptiveAoCount(kPilot / 2, kPilot, error, kMost),
              adaptiveAoCount(kPilot, kPilot, error, kMost));
  }
  // ... and more where the target is tight: the half ray each way keeps a unanimous pilot's
  // variance above 0 without making it the largest.
  EXPECT_GT(adaptiveAoCount(kPilot / 2, kPilot, 0.02f, kMost),
            adaptiveAoCount(kPilot, kPilot, 0.02f, kMost));
  EXPECT_GT(adaptiveAoCount(kPilot, kPilot, 0.02f, kMost), kPilot) << "unanimity is not proof";
  // No pilot where none could save a ray: error 0, a tiny error, or too few samples.
  EXPECT_FALSE(adaptiveAoPilots(0.0f, 4, 64));
  EXPECT_FALSE(adaptiveAoPilots(1e-4f, 4, 64));
  EXPECT_FALSE(adaptiveAoPilots(0.1f, 4, 7));
  EXPECT_TRUE(adaptiveAoPilots(0.1f, 4, 64));
}

// With a target error too small for any pilot to save a ray, adaptive AO is fixed sampling,
// bit for bit, ray for ray.
TEST(AdaptiveAo, TinyErrorIsFixedSamplingExactly) {
  const scene::GlyphSet glyphs = singleGlyph(glm::vec3(0, 0, 1), glm::vec3(0, 0, 1), 1.0f);
  const EmbreeScene scene(glyphs, {scene::GlyphShape::Sphere, 1.0f});
  const Sampler sampler(13);
  const Integrator fixed(scene, adaptiveAo(64, 0.0f, 4), sampler);
  const Integrator tiny(scene, adaptiveAo(64, 1e-4f, 4), sampler);
  int partly = 0;
  for (int p = 0; p < 200; ++p) {
    const glm::vec3 point(0.02f * static_cast<float>(p), 0.3f, 0.0f);
    for (std::uint32_t sample = 0; sample < 3; ++sample) {
      const auto a = fixed.ambientOcclusion(point, glm::vec3(0, 0, 1), kNoGlyph, p, sample);
      const auto b = tiny.ambientOcclusion(point, glm::vec3(0, 0, 1), kNoGlyph, p, sample);
      ASSERT_EQ(std::memcmp(&a.visibility, &b.visibility, sizeof(float)), 0) << p;
      ASSERT_EQ(a.visibility,
                fixed.ambientVisibility(point, glm::vec3(0, 0, 1), kNoGlyph, p, sample, 64));
      ASSERT_EQ(a.rays, 64u);
      ASSERT_EQ(b.rays, 64u);
      partly += a.visibility > 0.0f && a.visibility < 1.0f;
    }
  }
  EXPECT_GT(partly, 300) << "the points should be partly occluded";
}

// A sphere of radius R resting on a plane: a point of the plane at distance x from the contact
// point sees the sphere's centre at distance d = √(x² + R²) and cos θ = R / d, so its occlusion
// is (R/d)² cos θ = R³ / (x² + R²)^1.5 (the form factor above).
double sphereOnPlaneOcclusion(double x, double R) {
  return R * R * R / std::pow(x * x + R * R, 1.5);
}

struct BiasStats {
  double meanError = 0.0;    // mean of (estimate − truth) over the trials
  double standardError = 0;  // of that mean
  double meanRays = 0.0;     // AO rays per estimate, pilot included
};

// `trials` independent estimates (one pixel each: its own scrambles) at distance x, by `estimate`.
template <class Estimate>
BiasStats biasAt(double x, double R, int trials, std::uint64_t firstPixel, Estimate estimate) {
  const double truth = 1.0 - sphereOnPlaneOcclusion(x, R);
  double sum = 0.0, sumSq = 0.0, rays = 0.0;
  for (int t = 0; t < trials; ++t) {
    // Round the contact point, so that every azimuth is seen.
    const double phi = 2.0 * std::numbers::pi * t / trials;
    const glm::vec3 point(static_cast<float>(x * std::cos(phi)),
                          static_cast<float>(x * std::sin(phi)), 0.0f);
    const Integrator::AmbientEstimate a =
        estimate(point, firstPixel + static_cast<std::uint64_t>(t));
    const double e = a.visibility - truth;
    sum += e;
    sumSq += e * e;
    rays += a.rays;
  }
  BiasStats b;
  b.meanError = sum / trials;
  const double variance = std::max(0.0, sumSq / trials - b.meanError * b.meanError);
  b.standardError = std::sqrt(variance / (trials - 1));
  b.meanRays = rays / trials;
  return b;
}

// The pilot-then-estimate scheme against the closed form: no bias beyond the noise, while it
// saves rays. The same pilot averaged into the estimate (the obvious scheme) is biased, and the
// test tells: the bound below has the power to see a bias of that size.
TEST(AdaptiveAo, SphereOnPlaneStaysUnbiased) {
  constexpr double kR = 1.0;
  constexpr int kSamples = 64, kMin = 4, kTrials = 4096;
  constexpr float kError = 0.1f;
  const scene::GlyphSet glyphs = singleGlyph(glm::vec3(0, 0, kR), glm::vec3(0, 0, 1), kR);
  const EmbreeScene scene(glyphs, {scene::GlyphShape::Sphere, 1.0f});
  const Sampler sampler(21);
  const Integrator integrator(scene, adaptiveAo(kSamples, kError, kMin), sampler);
  const glm::vec3 up(0, 0, 1);
  std::uint64_t pixel = 0;
  double worstNaive = 0.0;
  for (const double x : {0.5, 1.0, 2.0, 3.0}) {
    const BiasStats adaptive =
        biasAt(x, kR, kTrials, pixel, [&](const glm::vec3& p, std::uint64_t px) {
          return integrator.ambientOcclusion(p, up, kNoGlyph, px, 0);
        });
    // The pilot reused: the first kMin of the point's own rays choose n, then the mean of its
    // first n rays (sample 0: ambientVisibility's rays are then prefixes of one sequence).
    const BiasStats naive =
        biasAt(x, kR, kTrials, pixel, [&](const glm::vec3& p, std::uint64_t px) {
          const float pilot = integrator.ambientVisibility(p, up, kNoGlyph, px, 0, kMin);
          const int open = static_cast<int>(std::lround(pilot * kMin));
          const int n = adaptiveAoCount(open, kMin, kError, kSamples);
          return Integrator::AmbientEstimate{
              integrator.ambientVisibility(p, up, kNoGlyph, px, 0, n),
              static_cast<std::uint32_t>(n)};
        });
    pixel += kTrials;
    std::printf("x = %.1f: adaptive bias %+.5f ± %.5f, %.1f rays; pilot reused %+.5f ± %.5f\n", x,
                adaptive.meanError, adaptive.standardError, adaptive.meanRays, naive.meanError,
                naive.standardError);
    EXPECT_LT(std::abs(adaptive.meanError), 4.0 * adaptive.standardError + 1e-4) << "x = " << x;
    EXPECT_LT(adaptive.meanRays, kSamples) << "x = " << x;
    worstNaive = std::max(worstNaive, std::abs(naive.meanError) / naive.standardError);
  }
  EXPECT_GT(worstNaive, 4.0) << "the bound cannot see the reused pilot's bias";
}

}  // namespace
}  // namespace gt::tracer
