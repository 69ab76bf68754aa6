// The tracer's machinery: sampler, pixel filter, camera, the Embree adapter against brute force,
// and bit-identical images for any thread count and tile size.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "geometry/arrow.h"
#include "geometry/comet.h"
#include "geometry/ellipsoid.h"
#include "geometry/frame.h"
#include "geometry/sphere.h"
#include "geometry/square.h"
#include "geometry/texture_direction.h"
#include "geometry/triglyph.h"
#include "geometry/twig.h"
#include "materials/colormap.h"
#include "materials/textures.h"
#include "tracer/camera.h"
#include "tracer/embree_scene.h"
#include "tracer/film.h"
#include "tracer/integrator.h"
#include "tracer/pixel_filter.h"
#include "tracer/renderer.h"
#include "tracer/sampler.h"

namespace gt::tracer {
namespace {

// Every glyph in one colour (linear RGB) and opacity: the filters' last word, as the tracer
// reads it from the glyph set.
void paint(scene::GlyphSet& g, const glm::vec3& linear, float opacity = 1.0f) {
  g.color.assign(g.count(), scene::packColor(linear, opacity));
}
// The colour the tracer sees for `linear` after the glyph set's 8-bit sRGB encoding.
glm::vec3 stored(const glm::vec3& linear) {
  return glm::vec3(scene::unpackColor(scene::packColor(linear, 1.0f)));
}

// --- sampler -----------------------------------------------------------------------------------

TEST(Sampler, IsAPureFunctionOfItsInputs) {
  const Sampler a(42);
  const Sampler b(42);
  for (std::uint32_t i = 0; i < 100; ++i) {
    EXPECT_EQ(a.get2D(17, i, SampleDimension::PixelFilter),
              b.get2D(17, i, SampleDimension::PixelFilter));
  }
  EXPECT_NE(a.get2D(17, 0, SampleDimension::PixelFilter),
            Sampler(43).get2D(17, 0, SampleDimension::PixelFilter));
  EXPECT_NE(a.get2D(17, 0, SampleDimension::PixelFilter),
            a.get2D(18, 0, SampleDimension::PixelFilter));
  EXPECT_NE(a.get2D(17, 0, SampleDimension::PixelFilter),
            a.get2D(17, 0, SampleDimension::AmbientOcclusion));
}

// Owen-scrambled Sobol' keeps the (0, 2)-sequence property: the first 2^k points of a pixel
// put exactly one point in each elementary interval of volume 2^-k, in particular in each of
// the 2^k columns, rows, and every 2^a × 2^(k−a) grid.
TEST(Sampler, FirstPowerOfTwoPointsAreStratified) {
  const Sampler s(9);
  for (int k : {4, 6, 8}) {
    const int n = 1 << k;
    for (std::uint64_t pixel : {0ull, 12345ull}) {
      for (int a = 0; a <= k; ++a) {
        const int cols = 1 << a;
        const int rows = 1 << (k - a);
        std::set<int> cells;
        for (int i = 0; i < n; ++i) {
          const glm::vec2 u =
              s.get2D(pixel, static_cast<std::uint32_t>(i), SampleDimension::AmbientOcclusion);
          ASSERT_GE(u.x, 0.0f);
          ASSERT_LT(u.x, 1.0f);
          cells.insert(static_cast<int>(u.x * cols) * rows + static_cast<int>(u.y * rows));
        }
        EXPECT_EQ(static_cast<int>(cells.size()), n) << "k=" << k << " a=" << a;
      }
    }
  }
}

// The table-driven generator against the textbook bit loop over the generator matrix.
TEST(Sampler, SobolDimension1MatchesItsGeneratorMatrix) {
  std::mt19937 rng(2);
  for (int i = 0; i < 100000; ++i) {
    const std::uint32_t index = i < 1000 ? static_cast<std::uint32_t>(i) : rng();
    std::uint32_t expected = 0;
    std::uint32_t bits = index;
    for (std::uint32_t v = 1u << 31; bits != 0; bits >>= 1, v ^= v >> 1) {
      if (bits & 1u) expected ^= v;
    }
    ASSERT_EQ(sobolDimension1(index), expected) << index;
  }
}

TEST(Sampler, NeighbouringPixelsAreDecorrelated) {
  const Sampler s(1);
  // Correlation of the first sample's x between pixel p and p+1 over many pixels.
  double sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0;
  constexpr int kN = 20000;
  for (int p = 0; p < kN; ++p) {
    const double x = s.get2D(p, 0, SampleDimension::PixelFilter).x;
    const double y = s.get2D(p + 1, 0, SampleDimension::PixelFilter).x;
    sx += x;
    sy += y;
    sxy += x * y;
    sxx += x * x;
    syy += y * y;
  }
  const double cov = sxy / kN - (sx / kN) * (sy / kN);
  const double corr =
      cov / std::sqrt((sxx / kN - sx * sx / kN / kN) * (syy / kN - sy * sy / kN / kN));
  EXPECT_LT(std::abs(corr), 0.03);
}

// --- pixel filter ------------------------------------------------------------------------------

TEST(PixelFilter, BoxSamplesAreUniformWithUnitWeight) {
  const PixelFilter box(scene::PixelFilter::Box, 0.5f);
  const Sampler s(3);
  double mean = 0;
  for (std::uint32_t i = 0; i < 4096; ++i) {
    const auto fs = box.sample(s.get2D(0, i, SampleDimension::PixelFilter));
    EXPECT_LE(std::abs(fs.offset.x), 0.5f);
    EXPECT_LE(std::abs(fs.offset.y), 0.5f);
    EXPECT_NEAR(fs.weight, 1.0f, 1e-4f);
    mean += fs.offset.x;
  }
  EXPECT_NEAR(mean / 4096, 0.0, 1e-3);
}

// Importance-sampled filters: Σ w·g / Σ w must converge to ∫ f g / ∫ f for any g.
TEST(PixelFilter, WeightedSamplesReproduceTheFilter) {
  for (auto kind : {scene::PixelFilter::Tent, scene::PixelFilter::Gaussian,
                    scene::PixelFilter::Mitchell, scene::PixelFilter::BlackmanHarris}) {
    const float radius = 2.0f;
    const PixelFilter filter(kind, radius);
    auto g = [](float x) { return x * x; };
    // Reference by fine quadrature.
    double num = 0, den = 0;
    constexpr int kSteps = 20000;
    for (int i = 0; i < kSteps; ++i) {
      const float x = -radius + (i + 0.5f) * 2 * radius / kSteps;
      num += filter.evaluate1D(x) * g(x);
      den += filter.evaluate1D(x);
    }
    const Sampler s(5);
    double wsum = 0, wg = 0;
    bool sawNegative = false;
    for (std::uint32_t i = 0; i < 65536; ++i) {
      const auto fs = filter.sample(s.get2D(1, i, SampleDimension::PixelFilter));
      EXPECT_LE(std::abs(fs.offset.x), radius);
      wsum += fs.weight;
      wg += fs.weight * g(fs.offset.x);
      sawNegative |= fs.weight < 0;
    }
    EXPECT_NEAR(wg / wsum, num / den, 0.01 * num / den) << static_cast<int>(kind);
    EXPECT_EQ(sawNegative, kind == scene::PixelFilter::Mitchell);
  }
}

// --- camera ------------------------------------------------------------------------------------

scene::CameraSettings testCamera(scene::Projection projection) {
  scene::CameraSettings c;
  c.projection = projection;
  c.position = glm::dvec3(10, -20, 8);
  c.lookAt = glm::dvec3(1, 2, 0.5);
  c.fov = 35;
  c.viewHeight = 12;
  return c;
}

TEST(Camera, ProjectInvertsGenerateRay) {
  for (auto proj : {scene::Projection::Perspective, scene::Projection::Orthographic}) {
    const Camera cam(testCamera(proj), 640, 360);
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> ux(0, 640), uy(0, 360), ut(1, 50);
    for (int i = 0; i < 500; ++i) {
      const glm::vec2 p(ux(rng), uy(rng));
      const geometry::Ray r = cam.generateRay(p);
      EXPECT_NEAR(glm::length(r.direction), 1.0f, 1e-6f);
      const auto back = cam.project(r.origin + ut(rng) * r.direction);
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR(back->x, p.x, 2e-3f);
      EXPECT_NEAR(back->y, p.y, 2e-3f);
    }
    const auto centre = cam.project(glm::vec3(1, 2, 0.5));
    EXPECT_NEAR(centre->x, 320.0f, 1e-3f);
    EXPECT_NEAR(centre->y, 180.0f, 1e-3f);
  }
}

TEST(Camera, UpIsUpAndFovSpansTheImage) {
  scene::CameraSettings c;
  c.position = glm::dvec3(0, -10, 0);
  c.lookAt = glm::dvec3(0, 0, 0);
  c.fov = 90;
  const Camera cam(c, 200, 100);
  // Top edge centre: 45° up from the axis.
  const geometry::Ray top = cam.generateRay({100, 0});
  EXPECT_NEAR(top.direction.z, std::sqrt(0.5f), 1e-5f);
  const auto above = cam.project(glm::vec3(0, 0, 1));
  EXPECT_LT(above->y, 50.0f);  // higher in the world is higher in the image (smaller y)
}

// --- Embree adapter against brute force ---------------------------------------------------------

scene::GlyphSet randomGlyphs(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-10, 10), u(-1, 1), sz(0.3f, 2.0f);
  scene::GlyphSet g;
  for (int i = 0; i < n; ++i) {
    glm::vec3 d(u(rng), u(rng), u(rng));
    d = glm::length(d) > 1e-3f ? glm::normalize(d) : glm::vec3(0, 0, 1);
    g.push({pos(rng), pos(rng), pos(rng)}, d, 1.0f, sz(rng));
  }
  return g;
}

template <class Shape>
void compareWithBruteForce(scene::GlyphShape kind,
                           const std::function<Shape(const scene::GlyphSet&, int)>& make,
                           frame::GlyphGeometryParams params = {}) {
  const scene::GlyphSet glyphs = randomGlyphs(300, 21);
  params.shape = kind;
  params.ellipsoidRatio = 0.4f;
  const EmbreeScene embree(glyphs, params);
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(-1, 1);
  int hits = 0;
  for (int i = 0; i < 3000; ++i) {
    const glm::vec3 o = 30.0f * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
    const glm::vec3 target(10 * u(rng), 10 * u(rng), 10 * u(rng));
    const geometry::Ray ray{o, glm::normalize(target - o)};
    float best = std::numeric_limits<float>::infinity();
    int bestGlyph = -1;
    for (int g = 0; g < static_cast<int>(glyphs.count()); ++g) {
      const auto c = make(glyphs, g).Intersect(ray, 0.0f, best);
      if (c.count > 0 && c.t[0] < best) {
        best = c.t[0];
        bestGlyph = g;
      }
    }
    const auto hit = embree.intersect(ray, 0.0f, std::numeric_limits<float>::infinity());
    ASSERT_EQ(hit.has_value(), bestGlyph >= 0) << "ray " << i;
    EXPECT_EQ(embree.occluded(ray, 0.0f, std::numeric_limits<float>::infinity()), bestGlyph >= 0);
    if (!hit) continue;
    ++hits;
    EXPECT_EQ(static_cast<int>(hit->glyph), bestGlyph);
    EXPECT_EQ(hit->t, best);
    EXPECT_NEAR(glm::length(hit->normal), 1.0f, 1e-5f);
    // Occlusion respects tMax.
    EXPECT_FALSE(embree.occluded(ray, 0.0f, best * 0.999f));
  }
  EXPECT_GT(hits, 1000);
}

TEST(EmbreeAdapter, SpheresMatchBruteForce) {
  compareWithBruteForce<geometry::Sphere>(
      scene::GlyphShape::Sphere,
      [](const scene::GlyphSet& g, int i) { return geometry::Sphere(g.center[i], g.size[i]); });
}

TEST(EmbreeAdapter, EllipsoidsMatchBruteForce) {
  compareWithBruteForce<geometry::Ellipsoid>(
      scene::GlyphShape::Ellipsoid, [](const scene::GlyphSet& g, int i) {
        return geometry::Ellipsoid(g.center[i], g.directionOf(i), g.size[i], g.size[i] * 0.4f);
      });
}

TEST(EmbreeAdapter, CometsMatchBruteForce) {
  compareWithBruteForce<geometry::Comet>(
      scene::GlyphShape::Comet, [](const scene::GlyphSet& g, int i) {
        return geometry::Comet(g.center[i], g.directionOf(i), g.size[i],
                               frame::GlyphGeometryParams{}.cometHeadRatio);
      });
}

TEST(EmbreeAdapter, ArrowsMatchBruteForce) {
  const frame::GlyphGeometryParams p;
  compareWithBruteForce<geometry::Arrow>(
      scene::GlyphShape::Arrow, [&](const scene::GlyphSet& g, int i) {
        return geometry::Arrow(g.center[i], g.directionOf(i), g.size[i], p.arrowShaftRatio,
                               p.arrowHeadLengthRatio, p.arrowHeadRadiusRatio);
      });
}

// Rays spawned on a non-convex arrow skip only its crossings at the spawn point: they never
// re-hit the glyph right where they start, but do meet its other parts.
TEST(EmbreeAdapter, ArrowRaysSkipTheirOwnSpawnPointOnly) {
  scene::GlyphSet g;
  const glm::vec3 axis = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
  g.push(glm::vec3(1000.0f, -2000.0f, 500.0f), axis, 1.0f, 10.0f);
  frame::GlyphGeometryParams p;
  p.shape = scene::GlyphShape::Arrow;
  p.arrowShaftRatio = 0.15f;
  p.arrowHeadRadiusRatio = 0.5f;
  const EmbreeScene embree(g, p);
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(-1, 1);
  int spawned = 0, reHits = 0;
  for (int i = 0; i < 20000; ++i) {
    const glm::vec3 o = g.center[0] + 60.0f * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
    const glm::vec3 target = g.center[0] + 10.0f * glm::vec3(u(rng), u(rng), u(rng));
    const geometry::Ray ray{o, glm::normalize(target - o)};
    const auto hit = embree.intersect(ray, 0.0f, std::numeric_limits<float>::infinity());
    if (!hit) continue;
    const glm::vec3 p0 = o + hit->t * ray.direction;
    glm::vec3 d(u(rng), u(rng), u(rng));
    if (glm::dot(d, hit->normal) < 0.0f) d = -d;
    if (glm::length(d) < 1e-3f) continue;
    d = glm::normalize(d);
    ++spawned;
    const auto again = embree.intersect({p0, d}, 0.0f, std::numeric_limits<float>::infinity(), 0);
    if (again) {
      ++reHits;
      EXPECT_GT(again->t, 1e-3f * 10.0f) << "self-hit at the spawn point, ray " << i;
    }
  }
  EXPECT_GT(spawned, 1000);
  EXPECT_GT(reHits, 0) << "the head never shadowed the shaft: self-occlusion lost";
}

// Secondary rays from a SpawnPoint (the start located on its arrow once, for all of them) get
// exactly the answers of rays that only name the glyph to skip, the head still shading the
// shaft; for every shape, and for a ray whose origin is not the spawn point's.
TEST(EmbreeAdapter, SpawnPointGivesTheSameOcclusion) {
  const scene::GlyphSet glyphs = randomGlyphs(300, 22);
  for (auto shape :
       {scene::GlyphShape::Arrow, scene::GlyphShape::Triglyph, scene::GlyphShape::Sphere}) {
    frame::GlyphGeometryParams params;
    params.shape = shape;
    const EmbreeScene embree(glyphs, params);
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-1, 1);
    int spawned = 0, occluded = 0;
    for (int i = 0; i < 3000; ++i) {
      const glm::vec3 o = 30.0f * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
      const glm::vec3 target(10 * u(rng), 10 * u(rng), 10 * u(rng));
      const geometry::Ray ray{o, glm::normalize(target - o)};
      const auto hit = embree.intersect(ray, 0.0f, std::numeric_limits<float>::infinity());
      if (!hit) continue;
      const glm::vec3 p = o + hit->t * ray.direction;
      const SpawnPoint from = embree.spawnAt(hit->glyph, p);
      for (int k = 0; k < 8; ++k) {
        glm::vec3 d(u(rng), u(rng), u(rng));
        if (glm::length(d) < 1e-3f) continue;
        d = glm::normalize(d);
        if (glm::dot(d, hit->normal) < 0.0f && k % 4 != 0) d = -d;  // mostly leaving
        const geometry::Ray leaving{p, d};
        const bool want = embree.occluded(leaving, 0.0f, 4.0f, hit->glyph);
        ++spawned;
        occluded += want;
        ASSERT_EQ(embree.occluded(leaving, 0.0f, 4.0f, from), want) << "ray " << i << "." << k;
        const geometry::Ray elsewhere{p + 0.5f * d, d};
        EXPECT_EQ(embree.occluded(elsewhere, 0.0f, 4.0f, from),
                  embree.occluded(elsewhere, 0.0f, 4.0f, hit->glyph))
            << "ray " << i << "." << k;
      }
    }
    EXPECT_GT(spawned, 1000);
    EXPECT_GT(occluded, 0);
  }
}

TEST(EmbreeAdapter, TriglyphsMatchBruteForce) {
  compareWithBruteForce<geometry::Triglyph>(
      scene::GlyphShape::Triglyph, [](const scene::GlyphSet& g, int i) {
        const frame::GlyphGeometryParams p;
        return geometry::Triglyph(g.center[i], g.directionOf(i), g.size[i], p.triglyphRadiusRatio,
                                  p.triglyphTaper);
      });
}

// Twigs are capsules intersected by the glyph kernel (thicker and longer than the default here,
// so that enough rays hit them).
TEST(EmbreeAdapter, TwigsMatchBruteForce) {
  frame::GlyphGeometryParams p;
  p.twigLengthScale = 3.0f;
  p.twigRadiusRatio = 0.3f;
  compareWithBruteForce<geometry::Twig>(
      scene::GlyphShape::Twig,
      [&](const scene::GlyphSet& g, int i) {
        return geometry::Twig(g.center[i], g.directionOf(i), p.twigLengthScale * g.magnitude[i],
                              g.size[i] * p.twigRadiusRatio);
      },
      p);
}

TEST(EmbreeAdapter, SquaresMatchBruteForce) {
  compareWithBruteForce<geometry::Square>(
      scene::GlyphShape::Square, [](const scene::GlyphSet& g, int i) {
        const frame::GlyphGeometryParams p;  // eye at the origin, up +z
        return geometry::Square(g.center[i], g.size[i],
                                geometry::Square::facingFrom(g.center[i], p.eye), p.cameraUp);
      });
}

// Squares face the camera with edges along its axes: each covers an axis-aligned square of
// pixels, from a head-on and from an oblique view.
TEST(EmbreeAdapter, SquaresFaceTheCamera) {
  for (const glm::dvec3 eye : {glm::dvec3(0, -10, 0), glm::dvec3(6, -5, 7)}) {
    scene::Scene s;
    s.camera.position = eye;
    s.camera.lookAt = glm::dvec3(0);
    s.camera.fov = 20;
    s.glyphs.shape = scene::GlyphShape::Square;
    scene::GlyphSet g;
    g.push(glm::vec3(0), glm::vec3(1, 0, 0), 1.0f, 1.0f);
    const EmbreeScene embree(g, frame::geometryParamsFor(s));
    const int n = 101;
    const Camera camera(s.camera, n, n);
    int x0 = n, x1 = -1, y0 = n, y1 = -1, covered = 0;
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        if (!embree.intersect(camera.generateRay({x + 0.5f, y + 0.5f}), 0, 1e9f)) continue;
        ++covered;
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    }
    const int w = x1 - x0 + 1, h = y1 - y0 + 1;
    EXPECT_NEAR(w, h, 1) << "not square on the image";
    EXPECT_EQ(covered, w * h) << "not axis-aligned on the image";
    // Side 2 at distance |eye| with a 20° field of view over 101 pixels.
    const double expected = 2.0 / (glm::length(eye) * std::tan(glm::radians(10.0))) * n / 2.0;
    EXPECT_NEAR(w, expected, 2.0);
  }
}

// A twig is a round tube from the data point p0 to p0 + s·v: length s·|v|, sign kept.
TEST(Twig, RunsFromTheDataPointForLengthScaleTimesMagnitude) {
  const float s = 2.5f, magnitude = 1.6f, size = 1.0f;
  frame::GlyphGeometryParams params;
  params.shape = scene::GlyphShape::Twig;
  params.twigLengthScale = s;
  params.twigRadiusRatio = 0.05f;
  const float radius = size * params.twigRadiusRatio;
  scene::GlyphSet g;
  g.push(glm::vec3(1, 2, 3), glm::vec3(1, 0, 0), magnitude, size);
  const EmbreeScene embree(g, params);
  const float length = s * magnitude;  // 4
  auto hitsAt = [&](float x) {
    return embree.intersect({{1.0f + x, -10.0f, 3.0f}, {0, 1, 0}}, 0, 1e9f).has_value();
  };
  for (float x = 0.0f; x <= length; x += length / 40) EXPECT_TRUE(hitsAt(x)) << x;
  EXPECT_FALSE(hitsAt(length + 2.0f * radius));
  EXPECT_FALSE(hitsAt(-2.0f * radius)) << "the twig must start at the data point";
  const auto hit = embree.intersect({{2.0f, -10.0f, 3.0f}, {0, 1, 0}}, 0, 1e9f);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(glm::length(hit->normal), 1.0f, 1e-5f);
  EXPECT_NEAR(hit->t, 12.0f - radius, 1e-3f);
  EXPECT_LT(hit->normal.y, -0.99f);
  // AO rays leaving the twig skip it, as for every convex glyph.
  const glm::vec3 p(2.0f, 2.0f - radius, 3.0f);
  const Sampler sampler(1);
  frame::ShadingSettings shading;
  shading.aoDistance = 100.0f;
  const Integrator integrator(embree, shading, sampler);
  EXPECT_EQ(integrator.ambientVisibility(p, hit->normal, 0, 0, 0, 256), 1.0f);
}

// Halos (§2.2.3) are silhouette shells: a ray passing within the halo width of a glyph's
// silhouette meets the halo, one that meets the glyph sees the glyph, one farther out misses.
TEST(Halo, IsABandAroundTheSilhouetteThatHidesWhatIsBehind) {
  for (auto shape :
       {scene::GlyphShape::Sphere, scene::GlyphShape::Ellipsoid, scene::GlyphShape::Comet}) {
    frame::GlyphGeometryParams params;
    params.shape = shape;
    params.ellipsoidRatio = 1.0f;  // a spheroid of ratio 1 is a sphere: the same band
    params.halo = true;
    params.haloWidth = 0.2f;  // of the size
    scene::GlyphSet g;
    g.push(glm::vec3(0), glm::vec3(0, 0, 1), 1.0f, 2.0f);
    g.push(glm::vec3(0, 10, 0), glm::vec3(0, 0, 1), 1.0f, 5.0f);  // behind, seen through the band
    const EmbreeScene embree(g, params);
    auto at = [&](float x) { return embree.intersect({{x, -10.0f, 0.0f}, {0, 1, 0}}, 0, 1e9f); };
    if (shape != scene::GlyphShape::Comet) {
      const auto inside = at(1.9f);
      ASSERT_TRUE(inside);
      EXPECT_FALSE(inside->halo);
      EXPECT_EQ(inside->glyph, 0u);
      const auto band = at(2.3f);  // between 2 and 2 · 1.2
      ASSERT_TRUE(band);
      EXPECT_TRUE(band->halo) << static_cast<int>(shape);
      EXPECT_EQ(band->glyph, 0u) << "the halo hides the glyph behind it";
      const auto outside = at(2.5f);
      ASSERT_TRUE(outside);
      EXPECT_EQ(outside->glyph, 1u);
      EXPECT_FALSE(outside->halo && outside->glyph == 0u);
      // Soft halos: the depth grows from the silhouette to the outer edge.
      const float d1 = embree.haloDepth(0, {{2.05f, -10.0f, 0.0f}, {0, 1, 0}});
      const float d2 = embree.haloDepth(0, {{2.35f, -10.0f, 0.0f}, {0, 1, 0}});
      EXPECT_NEAR(d1, 0.125f, 0.01f);
      EXPECT_NEAR(d2, 0.875f, 0.01f);
    }
    // Halo rays are not occluders unless asked: AO and shadow rays pass through the band.
    const geometry::Ray grazing{{2.2f, -10.0f, 0.0f}, {0, 1, 0}};
    EXPECT_FALSE(embree.occluded(grazing, 0.0f, 12.0f, kNoGlyph, 0, false));
    EXPECT_TRUE(embree.occluded(grazing, 0.0f, 12.0f, kNoGlyph, 0, true) ||
                shape == scene::GlyphShape::Comet);
  }
}

// Pixel-wide halos are as wide on the image wherever the glyph is.
TEST(Halo, PixelWidthStaysTheSameAtAnyDistance) {
  scene::Scene s;
  s.output.width = s.output.height = 400;
  s.camera.position = glm::dvec3(0, -20, 0);
  s.camera.lookAt = glm::dvec3(0);
  s.camera.fov = 30;
  s.glyphs.shape = scene::GlyphShape::Sphere;
  s.glyphs.halo.style = scene::HaloStyle::Hard;
  s.glyphs.halo.units = scene::HaloUnits::Pixels;
  s.glyphs.halo.width = 4.0;
  const Camera camera(s.camera, 400, 400);
  for (const float y : {0.0f, 40.0f}) {
    scene::GlyphSet g;
    g.push(glm::vec3(0, y, 0), glm::vec3(0, 0, 1), 1.0f, 1.0f);
    const EmbreeScene embree(g, frame::geometryParamsFor(s));
    int halo = 0;
    for (int x = 200; x < 400; ++x) {  // along the row through the centre
      const auto hit = embree.intersect(camera.generateRay({x + 0.5f, 200.5f}), 0, 1e9f);
      halo += hit && hit->halo;
    }
    EXPECT_NEAR(halo, 4, 1) << "glyph at distance " << 20 + y;
  }
}

TEST(EmbreeAdapter, CoincidentGlyphsResolveToTheLowerIndex) {
  scene::GlyphSet g;
  for (int i = 0; i < 8; ++i) g.push(glm::vec3(0), glm::vec3(0, 0, 1), 1, 1);
  const EmbreeScene embree(g, {scene::GlyphShape::Sphere, 1.0f});
  const auto hit = embree.intersect({{0, 0, -5}, {0, 0, 1}}, 0, 100);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->glyph, 0u);
  EXPECT_FLOAT_EQ(hit->t, 4.0f);
}

TEST(EmbreeAdapter, IgnoredGlyphIsSkipped) {
  scene::GlyphSet g;
  g.push(glm::vec3(0), glm::vec3(0, 0, 1), 1, 1);
  g.push(glm::vec3(0, 0, 5), glm::vec3(0, 0, 1), 1, 1);
  const EmbreeScene embree(g, {scene::GlyphShape::Sphere, 1.0f});
  const auto hit = embree.intersect({{0, 0, 0.999f}, {0, 0, 1}}, 0, 100, 0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->glyph, 1u);
}

TEST(EmbreeAdapter, EmptyGlyphSetHitsNothing) {
  const scene::GlyphSet g;
  const EmbreeScene embree(g, {scene::GlyphShape::Ellipsoid, 0.3f});
  EXPECT_FALSE(embree.intersect({{0, 0, 0}, {0, 0, 1}}, 0, 100));
  EXPECT_FALSE(embree.occluded({{0, 0, 0}, {0, 0, 1}}, 0, 100));
}

// --- reproducibility -----------------------------------------------------------------------------

// AO rays per camera sample; with error > 0, adaptive AO (tracer/integrator.h).
struct AoSampling {
  int samples = 4;
  float error = 0.0f;
  int minSamples = 4;
};

std::vector<PixelResult> renderWith(const scene::GlyphSet& glyphs, int threads, int tileSize,
                                    scene::GlyphShape shape, float opacity = 1.0f,
                                    AoSampling ao = {}, std::uint64_t* rays = nullptr) {
  scene::GlyphSet painted = glyphs;
  paint(painted, glm::vec3(0.8f), opacity);
  const EmbreeScene embree(painted, {shape, 0.35f}, threads);
  scene::CameraSettings c;
  c.position = glm::dvec3(25, -30, 18);
  c.lookAt = glm::dvec3(0, 0, 0);
  c.fov = 45;
  const int w = 72, h = 40;
  const Camera camera(c, w, h);
  const Sampler sampler(99);
  frame::ShadingSettings shading;
  shading.aoSamples = ao.samples;
  shading.aoError = ao.error;
  shading.aoMinSamples = ao.minSamples;
  shading.aoDistance = 6.0f;
  shading.shadows = true;
  const Integrator integrator(embree, shading, sampler);
  const PixelFilter filter(scene::PixelFilter::Gaussian, 1.5f);
  RenderSettings rs;
  rs.width = w;
  rs.height = h;
  rs.samples = 3;
  rs.tileSize = tileSize;
  rs.threads = threads;
  const Renderer renderer(camera, integrator, filter, sampler, rs);
  ImageFilm film(w, h);
  const RenderStats stats = renderer.render(film);
  if (rays != nullptr) *rays = stats.rays;
  std::vector<PixelResult> out;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.push_back(film.at(x, y));
  return out;
}

bool bitIdentical(const std::vector<PixelResult>& a, const std::vector<PixelResult>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a[i].rgba, &b[i].rgba, sizeof a[i].rgba) != 0) return false;
    if (std::memcmp(&a[i].depth, &b[i].depth, sizeof(float)) != 0) return false;
    if (std::memcmp(&a[i].normal, &b[i].normal, sizeof a[i].normal) != 0) return false;
    if (std::memcmp(&a[i].ao, &b[i].ao, sizeof(float)) != 0) return false;
    if (a[i].id != b[i].id) return false;
  }
  return true;
}

TEST(Reproducibility, BitIdenticalForAnyThreadCountAndTileSize) {
  const scene::GlyphSet glyphs = randomGlyphs(2000, 5);
  for (auto shape : {scene::GlyphShape::Sphere, scene::GlyphShape::Ellipsoid}) {
    const auto reference = renderWith(glyphs, 1, 16, shape);
    EXPECT_TRUE(bitIdentical(reference, renderWith(glyphs, 2, 16, shape)));
    EXPECT_TRUE(bitIdentical(reference, renderWith(glyphs, 2, 7, shape)));
    EXPECT_TRUE(bitIdentical(reference, renderWith(glyphs, 1, 64, shape)));
    // The image is not trivially constant: glyphs, background and AO all show.
    std::set<std::uint32_t> ids;
    float minAo = 1.0f;
    for (const auto& p : reference) {
      ids.insert(p.id);
      minAo = std::min(minAo, p.ao);
    }
    EXPECT_GT(ids.size(), 50u);
    EXPECT_TRUE(ids.count(kBackgroundId));
    EXPECT_LT(minAo, 0.9f);
  }
}

// Adaptive AO decides each point's ray count from that point's own rays only, so the image is
// still a pure function of the scene: the same bits for any thread count and tile size.
TEST(Reproducibility, AdaptiveAoIsBitIdenticalForAnyThreadCountAndTileSize) {
  const scene::GlyphSet glyphs = randomGlyphs(2000, 5);
  const AoSampling adaptive{.samples = 32, .error = 0.1f, .minSamples = 4};
  const auto shape = scene::GlyphShape::Sphere;
  const auto reference = renderWith(glyphs, 1, 16, shape, 1.0f, adaptive);
  EXPECT_TRUE(bitIdentical(reference, renderWith(glyphs, 2, 16, shape, 1.0f, adaptive)));
  EXPECT_TRUE(bitIdentical(reference, renderWith(glyphs, 5, 16, shape, 1.0f, adaptive)));
  EXPECT_TRUE(bitIdentical(reference, renderWith(glyphs, 2, 7, shape, 1.0f, adaptive)));
  EXPECT_TRUE(bitIdentical(reference, renderWith(glyphs, 5, 7, shape, 1.0f, adaptive)));
  EXPECT_FALSE(bitIdentical(reference, renderWith(glyphs, 1, 16, shape, 1.0f, {.samples = 32})))
      << "adaptive AO changed nothing";
}

// On a sparse scene most points see no occluder, and their unanimous pilots cut their rays;
// the image's AO stays close to fixed sampling's.
TEST(Reproducibility, AdaptiveAoTracesFewerRaysOnAnOpenScene) {
  const scene::GlyphSet glyphs = randomGlyphs(150, 8);
  const auto shape = scene::GlyphShape::Sphere;
  std::uint64_t fixedRays = 0, adaptiveRays = 0, tinyRays = 0;
  const auto fixed = renderWith(glyphs, 2, 16, shape, 1.0f, {.samples = 64}, &fixedRays);
  const auto adaptive = renderWith(glyphs, 2, 16, shape, 1.0f,
                                   {.samples = 64, .error = 0.15f, .minSamples = 4}, &adaptiveRays);
  const auto tiny = renderWith(glyphs, 2, 16, shape, 1.0f,
                               {.samples = 64, .error = 1e-4f, .minSamples = 4}, &tinyRays);
  EXPECT_TRUE(bitIdentical(fixed, tiny)) << "a tiny error must be fixed sampling";
  EXPECT_EQ(fixedRays, tinyRays);
  std::printf("rays: fixed %llu, adaptive %llu\n", static_cast<unsigned long long>(fixedRays),
              static_cast<unsigned long long>(adaptiveRays));
  EXPECT_LT(static_cast<double>(adaptiveRays), 0.5 * static_cast<double>(fixedRays));
  double fixedAo = 0.0, adaptiveAo = 0.0;
  int hits = 0, occluded = 0;
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    if (fixed[i].id == kBackgroundId) continue;
    ++hits;
    occluded += fixed[i].ao < 0.95f;
    fixedAo += fixed[i].ao;
    adaptiveAo += adaptive[i].ao;
  }
  ASSERT_GT(hits, 200);
  EXPECT_GT(occluded, 10) << "some AO must show";
  EXPECT_NEAR(adaptiveAo / hits, fixedAo / hits, 0.01);
}

TEST(Reproducibility, TransparentGlyphsAreBitIdenticalToo) {
  const scene::GlyphSet glyphs = randomGlyphs(2000, 7);
  constexpr float kOpacity = 0.6f;
  const auto reference = renderWith(glyphs, 1, 16, scene::GlyphShape::Ellipsoid, kOpacity);
  EXPECT_TRUE(
      bitIdentical(reference, renderWith(glyphs, 2, 9, scene::GlyphShape::Ellipsoid, kOpacity)));
  EXPECT_FALSE(bitIdentical(reference, renderWith(glyphs, 1, 16, scene::GlyphShape::Ellipsoid)))
      << "opacity changed nothing";
}

TEST(Reproducibility, SinglePixelDebugRenderMatchesFullRender) {
  const scene::GlyphSet glyphs = randomGlyphs(500, 6);
  const EmbreeScene embree(glyphs, {scene::GlyphShape::Ellipsoid, 0.35f});
  scene::CameraSettings c;
  c.position = glm::dvec3(25, -30, 18);
  c.lookAt = glm::dvec3(0);
  const Camera camera(c, 32, 32);
  const Sampler sampler(1);
  const Integrator integrator(embree, frame::ShadingSettings{}, sampler);
  const PixelFilter filter(scene::PixelFilter::Box, 0.5f);
  RenderSettings rs;
  rs.width = rs.height = 32;
  rs.samples = 4;
  const Renderer full(camera, integrator, filter, sampler, rs);
  ImageFilm film(32, 32);
  full.render(film);
  rs.onlyPixel = glm::ivec2(13, 17);
  const Renderer one(camera, integrator, filter, sampler, rs);
  ImageFilm single(32, 32);
  one.render(single);
  EXPECT_EQ(std::memcmp(&film.at(13, 17).rgba, &single.at(13, 17).rgba, sizeof(glm::vec4)), 0);
  EXPECT_EQ(single.at(0, 0).id, kBackgroundId);
  // Averaging the four single-sample renders by their weights gives the full pixel back.
  const PixelResult p = full.renderPixel(13, 17);
  EXPECT_EQ(std::memcmp(&p.rgba, &film.at(13, 17).rgba, sizeof(glm::vec4)), 0);
}

// The dipole seen through the whole tracer: a glyph whose vector points at the camera shows its
// bright pole in the middle of its image; pointing away, its dark pole. Both shapes, their own
// thesis constants.
TEST(Dipole, BrightPoleTowardsTheVectorDarkPoleAway) {
  for (auto shape : {scene::GlyphShape::Sphere, scene::GlyphShape::Ellipsoid}) {
    float centre[2] = {0, 0};
    for (int facing = 0; facing < 2; ++facing) {
      const glm::vec3 towardsCamera(0, -1, 0);
      scene::GlyphSet g;
      g.push(glm::vec3(0), facing == 0 ? towardsCamera : -towardsCamera, 1.0f, 1.0f);
      paint(g, glm::vec3(0.5f, 0.3f, 0.2f));
      const EmbreeScene embree(g, {shape, 0.35f});
      scene::CameraSettings c;
      c.position = glm::dvec3(0, -5, 0);
      c.lookAt = glm::dvec3(0);
      c.fov = 30;
      const Camera camera(c, 33, 33);
      const Sampler sampler(0);
      frame::ShadingSettings s;
      s.textures.dipole = shape == scene::GlyphShape::Sphere ? materials::kSphereDipole
                                                             : materials::kEllipsoidDipole;
      s.lightDirection = glm::vec3(0, -1, 0);  // light from the camera: no shading asymmetry
      const Integrator integrator(embree, s, sampler);
      const PixelFilter filter(scene::PixelFilter::Box, 0.5f);
      RenderSettings rs;
      rs.width = rs.height = 33;
      rs.samples = 4;
      const Renderer renderer(camera, integrator, filter, sampler, rs);
      const PixelResult p = renderer.renderPixel(16, 16);
      ASSERT_EQ(p.id, 0u);
      centre[facing] = 0.2126f * p.rgba.r + 0.7152f * p.rgba.g + 0.0722f * p.rgba.b;
    }
    EXPECT_GT(centre[0], 0.7f) << "bright pole, shape " << static_cast<int>(shape);
    EXPECT_LT(centre[1], 0.01f) << "dark pole, shape " << static_cast<int>(shape);
  }
}

// Rings through the whole tracer: a sphere whose vector points at the camera shows the ring
// cap (x = v·n > 0.97) at its centre and the base colour between the bands.
TEST(Rings, CapFacesTheVector) {
  scene::GlyphSet g;
  g.push(glm::vec3(0), glm::vec3(0, -1, 0), 1.0f, 1.0f);
  paint(g, glm::vec3(0.8f));
  const EmbreeScene embree(g, {scene::GlyphShape::Sphere, 1.0f});
  scene::CameraSettings c;
  c.position = glm::dvec3(0, -5, 0);
  c.lookAt = glm::dvec3(0);
  c.fov = 30;
  const Camera camera(c, 65, 65);
  const Sampler sampler(0);
  frame::ShadingSettings s;
  s.texture = materials::TextureKind::Rings;
  s.textures.rings.color = glm::vec3(0.0f, 0.0f, 1.0f);
  s.lightDirection = glm::vec3(0, -1, 0);
  s.aoSamples = 0;
  const Integrator integrator(embree, s, sampler);
  const geometry::Ray centre = camera.generateRay({32.5f, 32.5f});
  const ShadedSample atPole = integrator.shade(centre, 0, 0);
  EXPECT_GT(atPole.rgba.b, 0.5f);
  EXPECT_LT(atPole.rgba.r, 0.05f);
  // Where v·n = 0.45 (between the bands (-0.05, 0.25) and (0.63, 0.75)): the base grey. On a unit
  // sphere seen along -v that is at distance sqrt(1 - 0.45²) from the axis.
  const float offAxis = std::sqrt(1.0f - 0.45f * 0.45f);
  const auto px = camera.project(glm::vec3(offAxis, -0.45f, 0.0f));
  ASSERT_TRUE(px.has_value());
  const ShadedSample between = integrator.shade(camera.generateRay(*px), 0, 0);
  EXPECT_NEAR(between.rgba.r, between.rgba.b, 1e-4f);
  EXPECT_GT(between.rgba.r, 0.2f);
}

// Transparency (§2.7, §5.6): a half-opaque glyph in front of an opaque one gives the 50/50 blend
// of their colours, from any view direction; seen from the other side only the opaque glyph
// shows. Opacity comes from visibility: magnitude 0.5 → opacity 0.5, magnitude 1 → 1.
TEST(Transparency, HalfOpaqueGlyphBlendsWithWhatIsBehindFromEveryDirection) {
  std::mt19937 rng(31);
  std::normal_distribution<float> n(0.0f, 1.0f);
  const materials::Colormap& cm = materials::Colormap::byName("viridis");
  for (int trial = 0; trial < 12; ++trial) {
    const glm::vec3 u = glm::normalize(glm::vec3(n(rng), n(rng), n(rng)));
    scene::GlyphSet g;
    // Glyph 0: half opaque, nearer the eye; glyph 1: opaque, behind it. Colours and opacity
    // as the filters store them (8-bit sRGB, 8-bit alpha: 0.5 is stored as 128/255).
    g.push(3.0f * u, glm::vec3(0, 0, 1), 0.5f, 1.0f, scene::packColor(cm(0.5f), 0.5f));
    g.push(-3.0f * u, glm::vec3(0, 0, 1), 1.0f, 1.0f, scene::packColor(cm(1.0f), 1.0f));
    const glm::vec4 near = scene::unpackColor(g.color[0]);
    const glm::vec4 far = scene::unpackColor(g.color[1]);
    const EmbreeScene embree(g, {scene::GlyphShape::Sphere, 1.0f});
    const Sampler sampler(0);
    frame::ShadingSettings s;
    s.texture = materials::TextureKind::Flat;
    const Integrator integrator(embree, s, sampler);
    const glm::vec3 expected = near.a * glm::vec3(near) + (1.0f - near.a) * glm::vec3(far);
    const ShadedSample front = integrator.shade({20.0f * u, -u}, 0, 0);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(front.rgba[c], expected[c], 1e-5f) << trial;
    EXPECT_FLOAT_EQ(front.rgba.a, 1.0f);
    const ShadedSample back = integrator.shade({-20.0f * u, u}, 0, 0);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.rgba[c], far[c], 1e-5f) << trial;
    // With a transparent background and only the half-opaque glyph on the ray: alpha 0.5.
    frame::ShadingSettings t = s;
    t.transparent = true;
    const Integrator overNothing(embree, t, sampler);
    const glm::vec3 side = glm::normalize(glm::cross(u, glm::vec3(0.3f, 0.5f, 0.7f)));
    const ShadedSample alone = overNothing.shade({3.0f * u + 20.0f * side, -side}, 0, 0);
    EXPECT_NEAR(alone.rgba.a, near.a, 1e-6f);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(alone.rgba[c], near.a * near[c], 1e-5f);
  }
}

// Triglyphs are cel-shaded with dark edges: with AO and ambient off, their lit pixels take only
// the celBands + 1 levels of quantised n·l, and their face edges are black.
TEST(Triglyph, CelShadedWithDarkEdges) {
  scene::GlyphSet g;
  g.push(glm::vec3(0), glm::normalize(glm::vec3(1, 0.3f, 0.4f)), 1.0f, 2.0f);
  paint(g, glm::vec3(1.0f));
  frame::GlyphGeometryParams params;
  params.shape = scene::GlyphShape::Triglyph;
  params.triglyphRadiusRatio = 0.5f;
  const EmbreeScene embree(g, params);
  scene::CameraSettings c;
  c.position = glm::dvec3(7, -5, 4);
  c.lookAt = glm::dvec3(0);
  c.fov = 35;
  const int n = 120;
  const Camera camera(c, n, n);
  const Sampler sampler(0);
  frame::ShadingSettings s;
  s.texture = materials::TextureKind::Diffuse;
  s.ambient = 0.0f;
  s.aoSamples = 0;
  s.lightIntensity = 1.0f;
  s.lightDirection = glm::normalize(glm::vec3(0.2f, -1.0f, 0.6f));
  s.celBands = 3;
  s.edgeWidth = 0.05f;
  const Integrator integrator(embree, s, sampler);
  std::set<float> levels;
  int edges = 0, hits = 0;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const geometry::Ray ray = camera.generateRay({x + 0.5f, y + 0.5f});
      const auto hit = embree.intersect(ray, 0, 1e9f);
      if (!hit) continue;
      ++hits;
      const ShadedSample px = integrator.shade(ray, 0, 0);
      if (embree.edgeDistance(0, ray.origin + hit->t * ray.direction) < s.edgeWidth) {
        ++edges;
        EXPECT_EQ(px.rgba.r, 0.0f);
      } else {
        levels.insert(px.rgba.r);
      }
    }
  }
  EXPECT_GT(hits, 500);
  EXPECT_GT(edges, 20);
  EXPECT_LE(levels.size(), 4u);
  EXPECT_GE(levels.size(), 2u) << *levels.begin();
  for (float l : levels) EXPECT_NEAR(l * 3.0f, std::round(l * 3.0f), 1e-5f) << l;
}

// The smooth shapes carry the textures' defining properties, seen through the tracer from an
// oblique view: the dipole's brightest pixel has its normal towards +v and its darkest towards
// −v, the cross's arm colour appears only where the normal leans to +v, and on the sphere and
// ellipsoid those pixels also lie on the +v / −v half of the glyph. (Their texture direction is
// the normal, as in the thesis; the flat-capped shapes follow in the next test.)
TEST(TexturesOnEveryShape, DipoleAndCrossFollowTheVector) {
  const glm::vec3 v = glm::normalize(glm::vec3(1.0f, 0.2f, 0.1f));
  const glm::vec3 side = glm::normalize(glm::cross(v, glm::vec3(0, 0, 1)));
  // Arrows and triglyphs end in flat caps facing ±v, which no single view shows together.
  for (auto shape :
       {scene::GlyphShape::Sphere, scene::GlyphShape::Ellipsoid, scene::GlyphShape::Comet}) {
    const bool smooth = shape == scene::GlyphShape::Sphere || shape == scene::GlyphShape::Ellipsoid;
    frame::GlyphGeometryParams params;
    params.shape = shape;
    params.triglyphRadiusRatio = 0.6f;
    params.arrowShaftRatio = 0.3f;
    params.arrowHeadRadiusRatio = 0.6f;
    scene::GlyphSet g;
    g.push(glm::vec3(0), v, 1.0f, 1.0f);
    paint(g, glm::vec3(0.4f, 0.3f, 0.5f));
    const EmbreeScene embree(g, params);
    scene::CameraSettings c;
    c.position = glm::dvec3(6.0f * glm::normalize(0.6f * v + side + glm::vec3(0, 0, 0.3f)));
    c.lookAt = glm::dvec3(0);
    c.fov = 30;
    const int n = 96;
    const Camera camera(c, n, n);
    const Sampler sampler(0);
    for (auto texture : {materials::TextureKind::Dipole, materials::TextureKind::Cross}) {
      frame::ShadingSettings s;
      s.texture = texture;
      s.aoSamples = 0;
      s.ambient = 1.0f;
      s.lightIntensity = 0.0f;  // the texture alone
      const Integrator integrator(embree, s, sampler);
      const glm::vec3 arm =
          glm::clamp(0.45f * stored(glm::vec3(0.4f, 0.3f, 0.5f)) + 0.65f, 0.0f, 1.0f);
      float brightest = -1.0f, darkest = 2.0f;
      float brightAxial = 0.0f, darkAxial = 0.0f, brightLean = 0.0f, darkLean = 0.0f;
      int armPixels = 0, armPixelsLeaningBack = 0;
      for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
          const geometry::Ray ray = camera.generateRay({x + 0.5f, y + 0.5f});
          const auto hit = embree.intersect(ray, 0, 1e9f);
          if (!hit) continue;
          const float axial = glm::dot(ray.origin + hit->t * ray.direction, v);
          const float lean = glm::dot(hit->normal, v);
          const glm::vec3 col(integrator.shade(ray, 0, 0).rgba);
          const float lum = col.r + col.g + col.b;
          if (lum > brightest) brightest = lum, brightAxial = axial, brightLean = lean;
          if (lum < darkest) darkest = lum, darkAxial = axial, darkLean = lean;
          if (glm::length(col - arm) < 1e-4f) {
            ++armPixels;
            armPixelsLeaningBack += lean < 0.0f;
          }
        }
      }
      const int id = static_cast<int>(shape);
      if (texture == materials::TextureKind::Dipole) {
        EXPECT_GT(brightLean, 0.0f) << "shape " << id;
        EXPECT_LT(darkLean, 0.0f) << "shape " << id;
        if (smooth) {
          EXPECT_GT(brightAxial, 0.0f) << "dipole bright end not at +v, shape " << id;
          EXPECT_LT(darkAxial, 0.0f) << "dipole dark end not at -v, shape " << id;
        }
      } else {
        EXPECT_GT(armPixels, 0) << "no cross arms, shape " << id;
        EXPECT_EQ(armPixelsLeaningBack, 0)
            << "cross arms where the normal leans back, shape " << id;
        EXPECT_LT(darkLean, 0.0f) << "cross tail spot, shape " << id;
        if (smooth) {
          EXPECT_LT(darkAxial, 0.0f) << "cross tail spot not at -v, shape " << id;
        }
      }
    }
  }
}

// The shapes with flat caps, straight sides or a thin body (arrow, triglyph, twig) take their
// textures from the axial projection (geometry/texture_direction.h): x = v·d is the hit point's
// position along the glyph, t = (p − m)·v / h (m the middle of its extent, h half of it), and
// the cross's azimuth is the point's own about the axis. Seen through the tracer from the head
// end and from the tail end, with the texture alone on screen (no light, no AO):
//  - dipole: every pixel is the dipole of §5.4.1 at x = t, so the glyph brightens steadily from
//    black at the tail to its brightest at +v;
//  - rings: a pixel is ring-coloured exactly when t lies in one of the thesis's intervals, and
//    every interval the view reaches shows;
//  - cross: on the head end (t > 0) a pixel carries the arm colour exactly when its azimuth is
//    within θε of ±tangent or ±bitangent of frameAround(v); the tail end past the spot's angle
//    is the black spot; the head cap of a triglyph (t = 1, no azimuth) is where the arms meet.
// Pixels within kTextureMargin of a band's edge (in t, or in azimuth) may round either way and
// are not classified. Everything expected is computed here from the documented geometry.
constexpr float kTextureMargin = 2e-3f;
constexpr float kTextureColorTolerance = 2e-3f;

struct AxialGlyph {
  scene::GlyphShape shape;
  frame::GlyphGeometryParams params;
  glm::vec3 middle;  // of the extent along v
  float halfExtent;
};

TEST(TexturesOnEveryShape, FlatCappedShapesFollowTheAxis) {
  const glm::vec3 v = glm::normalize(glm::vec3(1.0f, 0.2f, 0.1f));
  const glm::vec3 side = glm::normalize(glm::cross(v, glm::vec3(0, 0, 1)));
  const geometry::Frame frame = geometry::frameAround(v);
  const float size = 1.0f;
  std::vector<AxialGlyph> glyphs;
  {
    frame::GlyphGeometryParams p;
    p.shape = scene::GlyphShape::Arrow;
    p.arrowShaftRatio = 0.3f;
    p.arrowHeadRadiusRatio = 0.6f;
    glyphs.push_back({p.shape, p, glm::vec3(0.0f), size});  // centred: c ± s·v
  }
  {
    frame::GlyphGeometryParams p;
    p.shape = scene::GlyphShape::Triglyph;
    p.triglyphRadiusRatio = 0.6f;
    glyphs.push_back({p.shape, p, glm::vec3(0.0f), size});  // caps at c ± s·v
  }
  {
    frame::GlyphGeometryParams p;
    p.shape = scene::GlyphShape::Twig;
    p.twigLengthScale = 2.0f;  // magnitude 1: from c to c + 2·v
    p.twigRadiusRatio = 0.3f;
    const float half = 0.5f * p.twigLengthScale;
    glyphs.push_back({p.shape, p, half * v, half + p.twigRadiusRatio * size});
  }
  const glm::vec3 base = stored(glm::vec3(0.4f, 0.3f, 0.5f));
  const materials::DipoleParams dp = materials::kEllipsoidDipole;
  const materials::CrossParams cp;
  const materials::RingParams rp;
  const glm::vec3 arm = glm::clamp(cp.armScale * base + cp.armLift, 0.0f, 1.0f);
  const float spotEdge = -std::cos(cp.spotAngle);
  const auto dipoleAt = [&](float x) {
    const float attenuated = std::pow(std::abs(x), dp.exponent);
    const float is = x < 0.0f ? -attenuated : attenuated;
    return glm::clamp(dp.ka * base + glm::vec3(dp.kd * x + dp.ks * is), 0.0f, 1.0f);
  };
  for (const AxialGlyph& glyph : glyphs) {
    const int id = static_cast<int>(glyph.shape);
    scene::GlyphSet g;
    g.push(glm::vec3(0), v, 1.0f, size);
    paint(g, base);
    const EmbreeScene embree(g, glyph.params);
    float tLow = 1.0f, tHigh = -1.0f, brightestT = 0.0f, darkestT = 0.0f;
    float brightest = -1.0f, darkest = 4.0f;
    int dipolePixels = 0, armPixels = 0, spotPixels = 0, capPixels = 0;
    std::array<int, materials::kMaxRings> ringPixels{};
    std::array<int, 4> perArm{};  // ±tangent, ±bitangent
    for (const float facing : {1.0f, -1.0f}) {
      scene::CameraSettings c;
      c.position = glm::dvec3(
          glyph.middle + 6.0f * glm::normalize(0.6f * facing * v + side + glm::vec3(0, 0, 0.3f)));
      c.lookAt = glm::dvec3(glyph.middle);
      c.fov = 30;
      const int n = 96;
      const Camera camera(c, n, n);
      const Sampler sampler(0);
      for (auto texture : {materials::TextureKind::Dipole, materials::TextureKind::Rings,
                           materials::TextureKind::Cross}) {
        frame::ShadingSettings s;
        s.texture = texture;
        s.textures.dipole = dp;
        s.aoSamples = 0;
        s.ambient = 1.0f;
        s.lightIntensity = 0.0f;  // the texture alone
        const Integrator integrator(embree, s, sampler);
        for (int y = 0; y < n; ++y) {
          for (int x = 0; x < n; ++x) {
            const geometry::Ray ray = camera.generateRay({x + 0.5f, y + 0.5f});
            const auto hit = embree.intersect(ray, 0, 1e9f);
            if (!hit) continue;
            const glm::vec3 rel = ray.origin + hit->t * ray.direction - glyph.middle;
            const float along = glm::dot(rel, v);
            const float t = std::clamp(along / glyph.halfExtent, -1.0f, 1.0f);
            const glm::vec3 across = rel - along * v;
            const float py = std::abs(glm::dot(across, frame.tangent));
            const float pz = std::abs(glm::dot(across, frame.bitangent));
            const float offAxis = std::atan2(std::min(py, pz), std::max(py, pz));
            const glm::vec3 col(integrator.shade(ray, 0, 0).rgba);
            const auto is = [&](const glm::vec3& want) {
              return glm::length(col - want) < kTextureColorTolerance;
            };
            tLow = std::min(tLow, t);
            tHigh = std::max(tHigh, t);
            if (texture == materials::TextureKind::Dipole) {
              ++dipolePixels;
              EXPECT_TRUE(is(dipoleAt(t))) << "dipole at t " << t << ", shape " << id;
              const float lum = col.r + col.g + col.b;
              if (lum > brightest) brightest = lum, brightestT = t;
              if (lum < darkest) darkest = lum, darkestT = t;
            } else if (texture == materials::TextureKind::Rings) {
              int inside = -1;
              bool nearEdge = false;
              for (std::size_t k = 0; k < rp.count; ++k) {
                const materials::RingInterval& ring = rp.intervals[k];
                if (t > ring.lo && t < ring.hi) inside = static_cast<int>(k);
                nearEdge = nearEdge || std::abs(t - ring.lo) < kTextureMargin ||
                           std::abs(t - ring.hi) < kTextureMargin;
              }
              if (nearEdge) continue;
              if (inside >= 0) ++ringPixels[static_cast<std::size_t>(inside)];
              EXPECT_TRUE(is(inside >= 0 ? rp.color : base))
                  << "rings at t " << t << " (interval " << inside << "), shape " << id;
            } else {
              if (glyph.shape == scene::GlyphShape::Triglyph &&
                  std::abs(along - glyph.halfExtent) < 0.5f * geometry::kPoleBand * size) {
                ++capPixels;
                EXPECT_TRUE(is(arm)) << "head cap: where the arms meet, t " << t;
                continue;
              }
              if (t > 1.0f - kTextureMargin) continue;  // the tip: no azimuth to speak of
              if (t > kTextureMargin) {
                if (std::abs(offAxis - cp.armAngle) < kTextureMargin) continue;
                const bool onArm = offAxis < cp.armAngle;
                armPixels += onArm;
                if (onArm) {
                  const float ty = glm::dot(across, frame.tangent);
                  const float tz = glm::dot(across, frame.bitangent);
                  ++perArm[py > pz ? (ty > 0.0f ? 0 : 1) : (tz > 0.0f ? 2 : 3)];
                }
                EXPECT_TRUE(is(onArm ? arm : base))
                    << "cross at t " << t << ", azimuth " << offAxis << ", shape " << id;
              } else if (t < -kTextureMargin) {
                if (std::abs(t - spotEdge) < kTextureMargin) continue;
                const bool inSpot = t < spotEdge;
                spotPixels += inSpot;
                EXPECT_TRUE(is(inSpot ? cp.spotColor : base))
                    << "tail at t " << t << ", shape " << id;
              }
            }
          }
        }
      }
    }
    // The views reach both ends, the dipole really ranges from black to its bright end, and
    // every band shows.
    EXPECT_LT(tLow, -0.95f) << "shape " << id;
    EXPECT_GT(tHigh, 0.95f) << "shape " << id;
    EXPECT_GT(dipolePixels, 500) << "shape " << id;
    EXPECT_GT(brightestT, 0.9f) << "dipole bright end not at +v, shape " << id;
    EXPECT_LT(darkestT, -0.5f) << "dipole dark end not at -v, shape " << id;
    EXPECT_GT(brightest - darkest, 1.5f) << "shape " << id;
    for (std::size_t k = 0; k < rp.count; ++k) {
      EXPECT_GT(ringPixels[k], 0) << "ring " << k << " missing, shape " << id;
    }
    EXPECT_GT(armPixels, 20) << "no cross arms, shape " << id;
    EXPECT_GE(std::count_if(perArm.begin(), perArm.end(), [](int k) { return k > 0; }), 2)
        << "fewer than two of the four arms seen, shape " << id;
    std::printf(
        "[ measured ] shape %d: t in [%.3f, %.3f]; %d dipole pixels; rings %d %d %d; "
        "arms %d %d %d %d; spot %d; head cap %d\n",
        id, tLow, tHigh, dipolePixels, ringPixels[0], ringPixels[1], ringPixels[2], perArm[0],
        perArm[1], perArm[2], perArm[3], spotPixels, capPixels);
    EXPECT_GT(spotPixels, 20) << "no tail spot, shape " << id;
    if (glyph.shape == scene::GlyphShape::Triglyph) {
      EXPECT_GT(capPixels, 0) << "head cap not seen";
    }
  }
}

TEST(Robustness, ZeroDirectionGlyphsShadeFinite) {
  scene::GlyphSet g;
  g.push(glm::vec3(0), glm::vec3(0), 0.0f, 8.0f);
  for (auto shape : {scene::GlyphShape::Sphere, scene::GlyphShape::Ellipsoid}) {
    const auto pixels = renderWith(g, 1, 16, shape);
    int covered = 0;
    for (const auto& p : pixels) {
      for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(p.rgba[c]));
      covered += p.id == 0;
    }
    EXPECT_GT(covered, 0);
  }
}

// --- transparent layers and the Embree contract ---------------------------------------------

// L spheres of one colour and opacity on the z axis, 2 apart (or all at the origin), seen along
// +z with a flat texture: the composite is c·(1 − (1 − α)^L) + (1 − α)^L·bg, α as stored.
struct Layers {
  scene::GlyphSet glyphs;
  std::uint32_t color;
  explicit Layers(int count, float spacing = 2.0f, float opacity = 0.1f)
      : color(scene::packColor(glm::vec3(0.2f, 0.5f, 0.8f), opacity)) {
    for (int i = 0; i < count; ++i)
      glyphs.push({0.0f, 0.0f, spacing * static_cast<float>(i)}, {0, 0, 1}, 1.0f, 0.5f, color);
  }
  glm::vec3 expected(int composited) const {
    const glm::vec3 c(scene::unpackColor(color));
    const double t = std::pow(1.0 - scene::opacityOf(color), composited);
    return glm::vec3(c) * static_cast<float>(1.0 - t) + glm::vec3(static_cast<float>(t));
  }
};

ShadedSample shadeAlongZ(const Layers& layers) {
  const EmbreeScene embree(layers.glyphs, {scene::GlyphShape::Sphere, 1.0f});
  const Sampler sampler(0);
  frame::ShadingSettings s;
  s.texture = materials::TextureKind::Flat;
  s.background = glm::vec3(1.0f);
  const Integrator integrator(embree, s, sampler);
  return integrator.shade({{0.05f, -0.03f, -10.0f}, {0, 0, 1}}, 0, 0);
}

TEST(Transparency, ManyLayersCompositeToTheClosedForm) {
  for (const int count : {1, 2, 7, 32, 40}) {
    const ShadedSample s = shadeAlongZ(Layers(count));
    const glm::vec3 expected = Layers(count).expected(count);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.rgba[c], expected[c], 1e-5f) << count;
    EXPECT_FLOAT_EQ(s.rgba.a, 1.0f);
    // One traversal per layer and the miss past the last: no layer is found twice.
    EXPECT_EQ(s.rays, static_cast<std::uint32_t>(count + 1)) << count;
  }
  // Past kMaxTransparentLayers the rest of the ray is dropped (no miss traced either).
  const int many = kMaxTransparentLayers + 6;
  const ShadedSample capped = shadeAlongZ(Layers(many));
  const glm::vec3 expected = Layers(many).expected(kMaxTransparentLayers);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(capped.rgba[c], expected[c], 1e-5f);
  EXPECT_EQ(capped.rays, static_cast<std::uint32_t>(kMaxTransparentLayers));
}

// Coincident glyphs meet the ray at one distance: each is still composited once, so a layer's
// next traversal must start short of the last hit, not at it.
TEST(Transparency, CoincidentLayersAreEachCompositedOnce) {
  for (const int count : {2, 3, 5}) {
    const Layers layers(count, 0.0f, 0.5f);
    const ShadedSample s = shadeAlongZ(layers);
    const glm::vec3 expected = layers.expected(count);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.rgba[c], expected[c], 1e-5f) << count;
    EXPECT_EQ(s.rays, static_cast<std::uint32_t>(count + 1)) << count;
  }
}

// The glyph kernels take single rays. Given a packet they must not throw through Embree (not
// part of its contract): they count the refusal and return, and the packet query comes back.
TEST(EmbreeAdapter, APacketIsRefusedByTheKernelsNotThrownThroughEmbree) {
  scene::GlyphSet g;
  g.push(glm::vec3(0), glm::vec3(0, 0, 1), 1, 1);
  const EmbreeScene embree(g, {scene::GlyphShape::Sphere, 1.0f});
  const geometry::Ray ray{{0, 0, -5}, {0, 0, 1}};
  int refused = 0;
  EXPECT_NO_THROW(refused = embree.packetRefusalsForTest(ray));
  EXPECT_GT(refused, 0) << "the packet never reached a glyph kernel";
  // Single-ray queries are unaffected: the refusal lived in that query's context only.
  const auto hit = embree.intersect(ray, 0, 100);
  ASSERT_TRUE(hit);
  EXPECT_FLOAT_EQ(hit->t, 4.0f);
  EXPECT_TRUE(embree.occluded(ray, 0, 100));
}

}  // namespace
}  // namespace gt::tracer
