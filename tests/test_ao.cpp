// Ambient occlusion against closed forms, and its convergence against random sampling.
#include <cmath>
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

}  // namespace
}  // namespace gt::tracer
