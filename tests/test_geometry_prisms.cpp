// Property tests for the triglyph and square glyphs (geometry/triglyph.h, geometry/square.h).
// Every expected value comes from an independent double-precision model written here from the
// documented parameterisation: the triglyph's six vertices (with its own copy of the documented
// Duff et al. frame) and the five half-spaces spanned by them, the square's plane and axes. Never
// from the code under test. Reference crossings are found by bisecting the model's sign. All
// randomness is seeded std::mt19937; each test prints its worst error next to its tolerance.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "geometry/ray.h"
#include "geometry/square.h"
#include "geometry/triglyph.h"
#include "geometry_test_support.h"

namespace gt::geometry {
namespace {

// A typical triglyph for the cases that do not vary its proportions (the scene's defaults).
constexpr float kRatio = 0.3f;
constexpr float kTaper = 0.5f;

using namespace reference;  // tests/geometry_test_support.h

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kFloatEps = std::numeric_limits<float>::epsilon();
constexpr double kPi = std::numbers::pi;

// As in test_geometry_shapes.cpp: origins 4..20 sizes out, aimed into a ball of 1.2 sizes,
// centres scattered 10 sizes around the world origin.
constexpr int kRayCount = 20000;
constexpr double kMinOriginDistance = 4.0;
constexpr double kMaxOriginDistance = 20.0;
constexpr double kAimRadius = 1.2;
constexpr double kCentreSpread = 10.0;

double angleBetween(const dvec3& a, const dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}
double segmentDistance(const dvec3& p, const dvec3& a, const dvec3& b) {
  const dvec3 e = b - a;
  const double s = std::clamp(glm::dot(p - a, e) / glm::dot(e, e), 0.0, 1.0);
  return glm::length(p - (a + s * e));
}
struct Worst {
  double value = 0.0;
  void add(double v) { value = std::max(value, v); }
};
void report(const std::string& what, double worst, double tolerance) {
  std::printf("[ measured ] %-62s worst %.3g (tolerance %.3g)\n", what.c_str(), worst, tolerance);
}

// ---------------------------------------------------------------------------------------------
// Reference triglyph.

// Duff et al. 2017, in double, as documented in geometry/frame.h (−0 treated as +0).
std::array<dvec3, 2> duffFrame(const dvec3& n) {
  const double sign = n.z >= 0.0 ? 1.0 : -1.0;
  const double a = -1.0 / (sign + n.z);
  const double b = n.x * n.y * a;
  return {dvec3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
          dvec3(b, sign + n.y * n.y * a, -n.y)};
}

struct Plane {
  dvec3 n;   // outward unit
  double h;  // n·p ≤ h inside
};

// Vertices: tail k = c − s·a + r0·u_k, head k = c + s·a + r1·u_k, u_k = cos(2πk/3)·t +
// sin(2πk/3)·b. The five planes are spanned by vertex triples and oriented away from the
// centroid.
struct RefTriglyph {
  dvec3 center, axis;
  double size, r0, r1;
  std::array<dvec3, 6> v;
  std::array<Plane, 5> planes;  // tail cap, head cap, side 0, 1, 2: Triglyph::Face's order

  static RefTriglyph make(const glm::vec3& c, const glm::vec3& a, float s, float ratio,
                          float taper) {
    RefTriglyph ref;
    ref.center = toDouble(c);
    ref.axis = toDouble(a);
    ref.size = s;
    ref.r0 = double(s) * ratio;
    ref.r1 = ref.r0 * taper;
    const auto [t, b] = duffFrame(ref.axis);
    for (int k = 0; k < 3; ++k) {
      const double angle = 2.0 * kPi * k / 3.0;
      const dvec3 u = t * std::cos(angle) + b * std::sin(angle);
      ref.v[k] = ref.center - ref.size * ref.axis + ref.r0 * u;
      ref.v[3 + k] = ref.center + ref.size * ref.axis + ref.r1 * u;
    }
    dvec3 centroid(0.0);
    for (const dvec3& p : ref.v) centroid += p / 6.0;
    auto plane = [&](const dvec3& p0, const dvec3& p1, const dvec3& p2) {
      dvec3 n = glm::normalize(glm::cross(p1 - p0, p2 - p0));
      if (glm::dot(n, centroid - p0) > 0.0) n = -n;
      return Plane{n, glm::dot(n, p0)};
    };
    ref.planes[0] = plane(ref.v[0], ref.v[1], ref.v[2]);
    ref.planes[1] = plane(ref.v[3], ref.v[4], ref.v[5]);
    for (int k = 0; k < 3; ++k) {
      ref.planes[2 + k] = plane(ref.v[k], ref.v[(k + 1) % 3], ref.v[3 + k]);
    }
    return ref;
  }
  // Max of the plane distances: exact signed distance inside, a lower bound outside.
  double phi(const dvec3& p) const {
    double best = -std::numeric_limits<double>::infinity();
    for (const Plane& q : planes) best = std::max(best, glm::dot(q.n, p) - q.h);
    return best;
  }
  int face(const dvec3& p) const {
    int best = 0;
    for (int i = 1; i < 5; ++i) {
      if (glm::dot(planes[i].n, p) - planes[i].h > glm::dot(planes[best].n, p) - planes[best].h) {
        best = i;
      }
    }
    return best;
  }
  dvec3 normal(const dvec3& p) const { return planes[face(p)].n; }
  // Distance to the nearest of the nine edges of the solid.
  double edgeDistance(const dvec3& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const int next = (k + 1) % 3;
      best =
          std::min({best, segmentDistance(p, v[k], v[next]),
                    segmentDistance(p, v[3 + k], v[3 + next]), segmentDistance(p, v[k], v[3 + k])});
    }
    return best;
  }
  double feature() const { return 0.5 * std::min(r0, r1); }  // the smaller inradius
};

struct TriCase {
  Triglyph shape;
  RefTriglyph ref;
};
TriCase makeCase(const glm::vec3& c, const glm::vec3& a, float s, float ratio, float taper) {
  return {Triglyph(c, a, s, ratio, taper), RefTriglyph::make(c, a, s, ratio, taper)};
}
// Ratios around the default 0.3, tapers from a sharp 0.2 through straight (1) to a wider head.
TriCase randomTriglyph(Rng& rng, float size, const glm::vec3& center) {
  const float ratio = float(uniform(rng, 0.15, 0.5));
  const float taper = float(uniform(rng, 0.2, 1.3));
  return makeCase(center, toFloat(randomUnit(rng)), size, ratio, taper);
}
TriCase randomCase(Rng& rng) {
  const double size = std::pow(10.0, uniform(rng, -2.0, 2.0));
  const glm::vec3 center = toFloat(randomInBall(rng) * (kCentreSpread * size));
  return randomTriglyph(rng, static_cast<float>(size), center);
}

Ray outsideRay(Rng& rng, const RefTriglyph& ref) {
  const dvec3 origin =
      ref.center +
      randomUnit(rng) * (uniform(rng, kMinOriginDistance, kMaxOriginDistance) * ref.size);
  const dvec3 target = ref.center + randomInBall(rng) * (kAimRadius * ref.size);
  return {toFloat(origin), toFloat(glm::normalize(target - origin))};
}

// Largest coordinate magnitude in play, in smallest lengths (float rounding scales with it).
double floatScale(const RefTriglyph& ref, const Ray& ray) {
  return 1.0 + (glm::length(toDouble(ray.origin)) + glm::length(ref.center)) / ref.feature();
}

// Well-conditioned crossings: gap ≥ kMinGap smallest lengths, incidence cosine ≥ kMinCos, and
// further than kMinGap smallest lengths from every edge (at an edge the reference face, and so
// the cosine, is ambiguous).
constexpr double kMinGap = 1e-2;
constexpr double kMinCos = 5e-2;
bool wellConditioned(const RefTriglyph& ref, const Ray& ray, const Crossings& got) {
  for (int k = 0; k < got.count; ++k) {
    if (k > 0 && double(got.t[k]) - got.t[k - 1] < kMinGap * ref.feature()) return false;
    const dvec3 p = pointAt(ray, got.t[k]);
    if (ref.edgeDistance(p) < kMinGap * ref.feature()) return false;
    if (std::abs(glm::dot(ref.normal(p), toDouble(ray.direction))) < kMinCos) return false;
  }
  return true;
}
double probe(const RefTriglyph& ref, const Crossings& got, int k) {
  double gap = 0.4 * ref.feature();
  if (k > 0) gap = std::min(gap, double(got.t[k]) - got.t[k - 1]);
  if (k + 1 < got.count) gap = std::min(gap, double(got.t[k + 1]) - got.t[k]);
  return 0.25 * gap;
}

// ---------------------------------------------------------------------------------------------
// Triglyph 1. Inside/outside toggles at every crossing; crossings on the surface; misses miss.

constexpr double kSurfaceUlps = 16.0;
constexpr double kMissDepthUlps = 64.0;
constexpr int kMissSamples = 512;

TEST(Triglyph, StateTogglesAtEveryCrossingAndCrossingsLieOnSurface) {
  Rng rng(0x5eed2001);
  Worst surfaceError, missDepth;
  int conditioned = 0, grazing = 0, misses = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const TriCase c = randomCase(rng);
    const Ray ray = outsideRay(rng, c.ref);
    const Crossings got = c.shape.Intersect(ray, 0.0f, kInf);
    const double unit = kFloatEps * floatScale(c.ref, ray) * c.ref.feature();
    ASSERT_GT(c.ref.phi(toDouble(ray.origin)), 0.0) << "generator put the origin inside";
    EXPECT_NE(got.count, 1) << "ray " << i << ": outside to outside crosses evenly";
    for (int k = 0; k < got.count; ++k) {
      EXPECT_GT(got.t[k], 0.0f);
      if (k > 0) {
        EXPECT_LT(got.t[k - 1], got.t[k]) << "ray " << i;
      }
      const double f = std::abs(c.ref.phi(pointAt(ray, got.t[k])));
      surfaceError.add(f / unit);
      EXPECT_LE(f, kSurfaceUlps * unit) << "ray " << i << " crossing " << k;
    }
    if (got.count == 0) {
      ++misses;
      const double tc = glm::dot(c.ref.center - toDouble(ray.origin), toDouble(ray.direction));
      for (int k = 0; k <= kMissSamples; ++k) {
        const double t = tc + c.ref.size * (2.0 * k / kMissSamples - 1.0) * 1.5;
        const double depth = -c.ref.phi(pointAt(ray, t));
        missDepth.add(depth / unit);
        EXPECT_LE(depth, kMissDepthUlps * unit) << "ray " << i << " missed a hit at t " << t;
      }
      continue;
    }
    if (!wellConditioned(c.ref, ray, got)) {
      ++grazing;
      continue;
    }
    ++conditioned;
    const double eps0 = probe(c.ref, got, 0), eps1 = probe(c.ref, got, 1);
    EXPECT_FALSE(c.ref.phi(pointAt(ray, got.t[0] - eps0)) < 0.0) << "ray " << i;
    EXPECT_TRUE(c.ref.phi(pointAt(ray, got.t[0] + eps0)) < 0.0) << "ray " << i;
    EXPECT_TRUE(c.ref.phi(pointAt(ray, 0.5 * (double(got.t[0]) + got.t[1]))) < 0.0) << "ray " << i;
    EXPECT_TRUE(c.ref.phi(pointAt(ray, got.t[1] - eps1)) < 0.0) << "ray " << i;
    EXPECT_FALSE(c.ref.phi(pointAt(ray, got.t[1] + eps1)) < 0.0) << "ray " << i;
  }
  EXPECT_GT(conditioned, kRayCount / 10);
  EXPECT_GT(misses, kRayCount / 5);
  EXPECT_GT(conditioned, 10 * grazing);
  report("triglyph: |phi(hit)| / (eps * floatScale * feature)", surfaceError.value, kSurfaceUlps);
  report("triglyph: depth inside along reported misses, same unit", missDepth.value,
         kMissDepthUlps);
  std::printf("[ measured ] triglyph: %d conditioned hits, %d grazing, %d misses\n", conditioned,
              grazing, misses);
}

// ---------------------------------------------------------------------------------------------
// Triglyph 2. Windows: crossings inside (tMin, tMax), sorted; open ends; IntersectP agrees.

TEST(Triglyph, CrossingsRespectWindowAndAreSorted) {
  Rng rng(0x5eed2002);
  int windowsWithCrossings = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const TriCase c = randomCase(rng);
    Ray ray = outsideRay(rng, c.ref);
    if (i % 3 == 0) ray.origin = toFloat(c.ref.center + randomInBall(rng) * (0.2 * c.ref.size));
    const double span = glm::length(toDouble(ray.origin) - c.ref.center) + c.ref.size;
    const float tMin = static_cast<float>(uniform(rng, -1.5, 1.5) * span);
    const float tMax = (i % 2) ? kInf : static_cast<float>(tMin + uniform(rng, -0.1, 2.0) * span);
    const Crossings got = c.shape.Intersect(ray, tMin, tMax);
    EXPECT_EQ(c.shape.IntersectP(ray, tMin, tMax), got.count > 0) << "ray " << i;
    for (int k = 0; k < got.count; ++k) {
      EXPECT_GT(got.t[k], tMin) << "ray " << i;
      EXPECT_LT(got.t[k], tMax) << "ray " << i;
      if (k > 0) {
        EXPECT_LT(got.t[k - 1], got.t[k]) << "ray " << i;
      }
    }
    if (got.count > 0) ++windowsWithCrossings;
    const Crossings all = c.shape.Intersect(ray, -kInf, kInf);
    for (int k = 0; k < all.count; ++k) {
      const Crossings after = c.shape.Intersect(ray, all.t[k], kInf);
      EXPECT_EQ(after.count, all.count - k - 1) << "ray " << i;
      if (after.count > 0) {
        EXPECT_EQ(after.t[0], all.t[k + 1]) << "ray " << i;
      }
      if (k + 1 < all.count) {
        EXPECT_FALSE(c.shape.IntersectP(ray, all.t[k], all.t[k + 1])) << "ray " << i;
      }
    }
  }
  EXPECT_GT(windowsWithCrossings, kRayCount / 10);
}

// ---------------------------------------------------------------------------------------------
// Triglyph 3. Normals: unit, outward, equal to the face normal from the vertices.

constexpr double kUnitLengthTolerance = 1e-5;
// The normal is a per-face constant: only the frame's and normalisation's float rounding.
constexpr double kNormalAngleTolerance = 1e-5;
// p ± kStep·n must be outside/inside: kStep smallest lengths, far above a hit point's float
// error. Points within kEdgeClearance·kStep of an edge are not probed (another face is nearer).
constexpr double kStep = 1e-2;
constexpr double kEdgeClearance = 2.0;

TEST(Triglyph, NormalsAreUnitOutwardAndTheFaceNormal) {
  Rng rng(0x5eed2003);
  Worst lengthError, angleError;
  int probed = 0;
  std::array<int, 5> perFace{};
  for (int i = 0; i < kRayCount; ++i) {
    const TriCase c = randomCase(rng);
    const Ray ray = outsideRay(rng, c.ref);
    const Crossings got = c.shape.Intersect(ray, 0.0f, kInf);
    for (int k = 0; k < got.count; ++k) {
      const glm::vec3 p = ray.origin + got.t[k] * ray.direction;
      const dvec3 pd = toDouble(p);
      const dvec3 n = toDouble(c.shape.Normal(p));
      lengthError.add(std::abs(glm::length(n) - 1.0));
      EXPECT_LE(std::abs(glm::length(n) - 1.0), kUnitLengthTolerance) << "ray " << i;
      const double step = kStep * c.ref.feature();
      if (c.ref.edgeDistance(pd) < kEdgeClearance * step) continue;
      ++probed;
      const int face = c.ref.face(pd);
      ++perFace[face];
      EXPECT_EQ(int(c.shape.FaceAt(p)), face) << "ray " << i;
      const double angle = angleBetween(n, c.ref.planes[face].n);
      angleError.add(angle);
      EXPECT_LE(angle, kNormalAngleTolerance) << "ray " << i << " crossing " << k;
      EXPECT_GT(c.ref.phi(pd + step * n), 0.0) << "ray " << i << " crossing " << k;
      EXPECT_LT(c.ref.phi(pd - step * n), 0.0) << "ray " << i << " crossing " << k;
    }
  }
  EXPECT_GT(probed, kRayCount / 4);
  for (int f = 0; f < 5; ++f) EXPECT_GT(perFace[f], probed / 50) << "face " << f;
  report("triglyph: normal | |n| - 1 |", lengthError.value, kUnitLengthTolerance);
  report("triglyph: normal angle to the face normal from vertices (rad)", angleError.value,
         kNormalAngleTolerance);
}

// ---------------------------------------------------------------------------------------------
// Triglyph 4. Bounds contain every hit and touch the vertices.

constexpr double kBoundsSlackUlps = 16.0;
// The box is min/max of float vertices c + offset: each off the exact vertex by a few ulps of
// |c| + s.
constexpr double kVertexUlps = 4.0;

TEST(Triglyph, BoundsContainEveryHitAndTouchTheVertices) {
  Rng rng(0x5eed2004);
  Worst overshoot, vertexGap;
  for (int i = 0; i < kRayCount; ++i) {
    const TriCase c = randomCase(rng);
    const Bounds3 box = c.shape.Bounds();
    const Ray ray = outsideRay(rng, c.ref);
    const Crossings got = c.shape.Intersect(ray, 0.0f, kInf);
    const double slack = kBoundsSlackUlps * kFloatEps * floatScale(c.ref, ray) * c.ref.feature();
    for (int k = 0; k < got.count; ++k) {
      const dvec3 p = toDouble(ray.origin + got.t[k] * ray.direction);
      for (int axis = 0; axis < 3; ++axis) {
        const double out = std::max(box.lower[axis] - p[axis], p[axis] - box.upper[axis]);
        overshoot.add(out / slack * kBoundsSlackUlps);
        EXPECT_LE(out, slack) << "ray " << i << " axis " << axis;
      }
    }
    // The box is exactly that of the reference vertices.
    dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (const dvec3& v : c.ref.v) lo = glm::min(lo, v), hi = glm::max(hi, v);
    const double unit = kFloatEps * (glm::length(c.ref.center) + c.ref.size);
    for (int axis = 0; axis < 3; ++axis) {
      const double gap =
          std::max(std::abs(box.lower[axis] - lo[axis]), std::abs(box.upper[axis] - hi[axis]));
      vertexGap.add(gap / unit);
      EXPECT_LE(gap, kVertexUlps * unit) << "glyph " << i << " axis " << axis;
    }
  }
  report("triglyph: hit outside bounds, in eps * floatScale * feature", overshoot.value,
         kBoundsSlackUlps);
  report("triglyph: bounds vs reference vertex box, in eps * (|c| + s)", vertexGap.value,
         kVertexUlps);
}

// ---------------------------------------------------------------------------------------------
// Triglyph 5. Convex: rays leaving a surface point into the outward hemisphere cross nothing.

// As in test_geometry_shapes.cpp: a spawn point rounded δ inside may find its genuine exit
// within δ/cos θ, so a re-hit is allowed only where cos θ·tMin ≤ kDepthMargin·(δ + noise).
constexpr double kSecondaryTMin = 1e-4;
constexpr double kIntersectNoiseUlps = 8.0;
constexpr double kDepthMargin = 2.0;

TEST(Triglyph, ConvexNoSelfHitsLeavingTheSurface) {
  Rng rng(0x5eed2005);
  int strict = 0, grazing = 0, genuine = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const TriCase c = randomCase(rng);
    const Ray ray = outsideRay(rng, c.ref);
    const Crossings got = c.shape.Intersect(ray, 0.0f, kInf);
    const double tMin = kSecondaryTMin * c.ref.size;
    for (int k = 0; k < got.count; ++k) {
      const glm::vec3 p = ray.origin + got.t[k] * ray.direction;
      const dvec3 pd = toDouble(p);
      const dvec3 n = c.ref.normal(pd);
      dvec3 dir = randomUnit(rng);
      if (glm::dot(dir, n) < 0.0) dir = -dir;
      const Ray leaving{p, toFloat(dir)};
      const double cosine = glm::dot(toDouble(leaving.direction), n);
      const double depth = std::max(0.0, -c.ref.phi(pd));
      const double noise =
          kIntersectNoiseUlps * kFloatEps * (glm::length(pd - c.ref.center) + c.ref.size);
      const Crossings again = c.shape.Intersect(leaving, static_cast<float>(tMin), kInf);
      // Near an edge the outward hemisphere of one face points into the other's: not convexity.
      if (c.ref.edgeDistance(pd) > kEdgeClearance * kStep * c.ref.feature() &&
          cosine * tMin > kDepthMargin * (depth + noise)) {
        ++strict;
        EXPECT_EQ(again.count, 0) << "ray " << i << " crossing " << k << " cos " << cosine;
        continue;
      }
      ++grazing;
      if (again.count == 0) continue;
      ++genuine;
      EXPECT_EQ(again.count, 1) << "ray " << i;
    }
  }
  EXPECT_GT(strict, 4 * grazing);
  std::printf("[ measured ] triglyph: %d strict spawns, %d grazing, %d genuine re-hits\n", strict,
              grazing, genuine);
}

// ---------------------------------------------------------------------------------------------
// Triglyph 6. Taper: straight sides at 1, the head cap smaller than the tail cap by `taper`.

// Per-face constants from a float frame: a few eps.
constexpr double kDirectionTolerance = 1e-5;

TEST(Triglyph, TaperOneGivesSideFacesParallelToTheAxis) {
  Rng rng(0x5eed2006);
  Worst worst;
  for (int i = 0; i < 1000; ++i) {
    const TriCase c =
        makeCase(toFloat(randomInBall(rng) * 10.0), toFloat(randomUnit(rng)), 1.0f, 0.3f, 1.0f);
    for (int k = 0; k < 3; ++k) {
      // Shape: the normal at the middle of side face k (found from the reference vertices).
      const dvec3 mid =
          0.25 * (c.ref.v[k] + c.ref.v[(k + 1) % 3] + c.ref.v[3 + k] + c.ref.v[3 + (k + 1) % 3]);
      const double along = std::abs(glm::dot(toDouble(c.shape.Normal(toFloat(mid))), c.ref.axis));
      worst.add(along);
      EXPECT_LE(along, kDirectionTolerance) << "glyph " << i << " side " << k;
      // Opposite side normals: the three side faces are parallel to the axis, so their normals
      // span only the plane across it.
      EXPECT_LE(std::abs(glm::dot(toDouble(c.shape.FaceNormal(Triglyph::Face(2 + k))), c.ref.axis)),
                kDirectionTolerance);
    }
  }
  report("triglyph taper 1: |side normal . axis|", worst.value, kDirectionTolerance);
  // And with the default taper the sides lean towards the head (outward normal · a > 0).
  const Triglyph tapered(glm::vec3(0), glm::vec3(0, 0, 1), 1.0f, kRatio, kTaper);
  for (int k = 0; k < 3; ++k) EXPECT_GT(tapered.FaceNormal(Triglyph::Face(2 + k)).z, 0.01f);
}

// Rays across the axis towards vertex 0's direction u_0 (from the test's own frame), through the
// axis at x along it: they enter through the side face opposite vertex 0 (inradius R(x)/2) and
// leave at the lateral edge of vertex 0 (circumradius R(x)), so the chord is 1.5·R(x). R at
// x = ±(1 − δ)·s extrapolated to the caps gives r0 and r1.
constexpr double kTaperTolerance = 1e-4;
constexpr double kCapInset = 1e-3;

TEST(Triglyph, HeadCapIsSmallerThanTailCapByTaper) {
  Rng rng(0x5eed2007);
  Worst ratioError, radiusError;
  for (int i = 0; i < 2000; ++i) {
    const double size = std::pow(10.0, uniform(rng, -3.0, 5.0));
    const float ratio = float(uniform(rng, 0.15, 0.5));
    const float taper = float(uniform(rng, 0.2, 1.3));
    const glm::vec3 centre = toFloat(randomInBall(rng) * (kCentreSpread * size));
    const TriCase c = makeCase(centre, toFloat(randomUnit(rng)), float(size), ratio, taper);
    const auto [t, b] = duffFrame(c.ref.axis);
    auto radiusAt = [&](double x) {
      const dvec3 through = c.ref.center + x * c.ref.axis;
      const dvec3 origin = through - 4.0 * size * t;
      const Ray ray{toFloat(origin), toFloat(t)};
      const Crossings got = c.shape.Intersect(ray, 0.0f, kInf);
      EXPECT_EQ(got.count, 2) << "glyph " << i << " x " << x;
      if (got.count != 2) return std::nan("");
      return (double(got.t[1]) - got.t[0]) / 1.5;
    };
    const double x = (1.0 - kCapInset) * size;
    const double tailInside = radiusAt(-x), headInside = radiusAt(x);
    // Linear in x: extrapolate the last kCapInset to the caps.
    const double slope = (headInside - tailInside) / (2.0 * x);
    const double tail = tailInside - slope * (size - x), head = headInside + slope * (size - x);
    const double error = std::abs(head / tail - double(taper));
    ratioError.add(error);
    EXPECT_LE(error, kTaperTolerance) << "glyph " << i;
    const double r0Error = std::abs(tail - c.ref.r0) / c.ref.r0;
    radiusError.add(r0Error);
    EXPECT_LE(r0Error, kTaperTolerance) << "glyph " << i;
    // The head is the +a end.
    EXPECT_NEAR(glm::dot(toDouble(c.shape.Vertex(3)) - c.ref.center, c.ref.axis), size,
                1e-5 * (size + glm::length(c.ref.center)));
  }
  report("triglyph: |r1 / r0 - taper| from chords", ratioError.value, kTaperTolerance);
  report("triglyph: |r0 - s * radius_ratio| / r0 from chords", radiusError.value, kTaperTolerance);
}

// ---------------------------------------------------------------------------------------------
// Triglyph 7. Orientation is a function of the axis alone, and the documented one.

constexpr double kOrientationUlps = 8.0;

TEST(Triglyph, OrientationDependsOnlyOnTheAxis) {
  Rng rng(0x5eed2008);
  Worst sameAxis, documented;
  for (int i = 0; i < 5000; ++i) {
    const glm::vec3 axis = toFloat(randomUnit(rng));
    const float size = float(std::pow(10.0, uniform(rng, -2.0, 2.0)));
    const glm::vec3 c1 = toFloat(randomInBall(rng) * (kCentreSpread * size));
    const glm::vec3 c2 = toFloat(randomInBall(rng) * (kCentreSpread * size));
    const Triglyph a(c1, axis, size, kRatio, kTaper), b(c2, axis, size, kRatio, kTaper);
    const RefTriglyph ref = RefTriglyph::make(c1, axis, size, 0.3f, 0.5f);
    const double unit = kFloatEps * (glm::length(toDouble(c1)) + glm::length(toDouble(c2)) + size);
    for (int k = 0; k < Triglyph::kVertexCount; ++k) {
      const dvec3 ra = toDouble(a.Vertex(k)) - toDouble(c1);
      const dvec3 rb = toDouble(b.Vertex(k)) - toDouble(c2);
      sameAxis.add(glm::length(ra - rb) / unit);
      EXPECT_LE(glm::length(ra - rb), kOrientationUlps * unit) << "axis " << i << " vertex " << k;
      const double off = glm::length(toDouble(a.Vertex(k)) - ref.v[k]);
      documented.add(off / unit);
      EXPECT_LE(off, kOrientationUlps * unit) << "axis " << i << " vertex " << k;
    }
  }
  // −0 and +0 are the same vector: the same triglyph (Duff's copysign would tell them apart).
  const Triglyph plus(glm::vec3(0), glm::vec3(1, 0, 0.0f), 1.0f, kRatio, kTaper);
  const Triglyph minus(glm::vec3(0), glm::vec3(1, 0, -0.0f), 1.0f, kRatio, kTaper);
  for (int k = 0; k < Triglyph::kVertexCount; ++k) {
    EXPECT_EQ(plus.Vertex(k), minus.Vertex(k)) << "vertex " << k;
  }
  report("triglyph: vertices - centre, two centres, in eps * (|c1|+|c2|+s)", sameAxis.value,
         kOrientationUlps);
  report("triglyph: vertices vs documented frame, same unit", documented.value, kOrientationUlps);
}

// ---------------------------------------------------------------------------------------------
// Triglyph 8. EdgeDistance: 0 on the edges, growing into the faces, known at the centroids.

constexpr double kEdgeDistanceTolerance = 1e-5;  // in sizes

TEST(Triglyph, EdgeDistanceIsZeroOnEdgesAndGrowsIntoFaces) {
  Rng rng(0x5eed2009);
  Worst onEdge, inward;
  for (int i = 0; i < 2000; ++i) {
    const TriCase c = randomCase(rng);
    const double s = c.ref.size;
    const double unitSizes = 8.0 * kFloatEps * (glm::length(c.ref.center) / s + 1.0);
    const std::array<std::array<int, 2>, 9> edges = {
        {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}, {0, 3}, {1, 4}, {2, 5}}};
    for (const auto& e : edges) {
      const dvec3 a = c.ref.v[e[0]], b = c.ref.v[e[1]];
      const dvec3 p = a + uniform(rng, 0.0, 1.0) * (b - a);
      const double d = c.shape.EdgeDistance(toFloat(p));
      onEdge.add(d / unitSizes);
      EXPECT_LE(d, unitSizes) << "glyph " << i;
      // Step into each face holding this edge, perpendicular to the edge within the face:
      // EdgeDistance = step / s while no other edge is nearer (steps ≤ 0.1 of the face's
      // smallest length, taken from the edge's middle third).
      const dvec3 mid = a + uniform(rng, 0.4, 0.6) * (b - a);
      for (int f = 0; f < 5; ++f) {
        const Plane& plane = c.ref.planes[f];
        if (std::abs(glm::dot(plane.n, a) - plane.h) > 1e-9 * (s + glm::length(c.ref.center)) ||
            std::abs(glm::dot(plane.n, b) - plane.h) > 1e-9 * (s + glm::length(c.ref.center))) {
          continue;  // the edge is not on this face
        }
        dvec3 in = glm::normalize(glm::cross(plane.n, b - a));
        dvec3 centroid(0.0);
        for (const dvec3& v : c.ref.v) centroid += v / 6.0;
        if (glm::dot(in, centroid - mid) < 0.0) in = -in;
        double previous = 0.0;
        for (const double fraction : {0.02, 0.05, 0.1}) {
          const double step = fraction * c.ref.feature();
          const double got = c.shape.EdgeDistance(toFloat(mid + step * in));
          inward.add(std::abs(got - step / s));
          EXPECT_NEAR(got, step / s, kEdgeDistanceTolerance + unitSizes) << "glyph " << i;
          EXPECT_GT(got, previous) << "glyph " << i;
          previous = got;
        }
      }
    }
  }
  report("triglyph: EdgeDistance on edges, in 8 eps * (|c|/s + 1)", onEdge.value, 1.0);
  report("triglyph: |EdgeDistance - step/s| stepping into faces", inward.value,
         kEdgeDistanceTolerance);

  // Centroids, by hand. Caps: an equilateral triangle's centroid is its inradius r/2 from every
  // edge. Side face of the default (s = 1, r0 = 0.3, r1 = 0.15): a trapezoid with parallel
  // sides L0 = √3·0.3 and L1 = √3·0.15, height H = √(2² + ((0.3 − 0.15)/2)²) = √4.005625; its
  // area centroid is H·(L0 + 2L1)/(3(L0 + L1)) = (4/9)·H from the tail edge, where the half
  // width is w = L0/2 − (L0 − L1)/2·(4/9) = 0.2020726, so the lateral edges, leaning by
  // (L0 − L1)/2 = 0.1299038 over H, are w·H/√(H² + 0.1299038²) = 0.2016508 away: nearer than
  // the head edge (5/9)·H = 1.1119 and the tail edge. Straight (taper 1): a 2 × √3·0.3
  // rectangle, nearest edges the long ones at √3·0.3/2 = 0.2598076.
  const Triglyph glyph(glm::vec3(3, -2, 7), toFloat(glm::normalize(dvec3(1, 2, -2))), 1.0f, kRatio,
                       kTaper);
  const Triglyph straight(glm::vec3(3, -2, 7), toFloat(glm::normalize(dvec3(1, 2, -2))), 1.0f, 0.3f,
                          1.0f);
  auto capCentroid = [](const Triglyph& g, int first) {
    return (g.Vertex(first) + g.Vertex(first + 1) + g.Vertex(first + 2)) / 3.0f;
  };
  EXPECT_NEAR(glyph.EdgeDistance(capCentroid(glyph, 0)), 0.15, 1e-5);
  EXPECT_NEAR(glyph.EdgeDistance(capCentroid(glyph, 3)), 0.075, 1e-5);
  for (int k = 0; k < 3; ++k) {
    const int next = (k + 1) % 3;
    // Area centroid of the trapezoid: the tail edge's middle moved (4/9)·H up the face.
    const glm::vec3 tailMid = 0.5f * (glyph.Vertex(k) + glyph.Vertex(next));
    const glm::vec3 headMid = 0.5f * (glyph.Vertex(3 + k) + glyph.Vertex(3 + next));
    const glm::vec3 centroid = tailMid + (4.0f / 9.0f) * (headMid - tailMid);
    EXPECT_EQ(int(glyph.FaceAt(centroid)), 2 + k);
    EXPECT_NEAR(glyph.EdgeDistance(centroid), 0.2016508, 1e-5) << "side " << k;
    const glm::vec3 middle = 0.25f * (straight.Vertex(k) + straight.Vertex(next) +
                                      straight.Vertex(3 + k) + straight.Vertex(3 + next));
    EXPECT_NEAR(straight.EdgeDistance(middle), 0.2598076, 1e-5) << "side " << k;
  }
}

// ---------------------------------------------------------------------------------------------
// Triglyph 9. Extreme scales: t against crossings bisected on the reference.

constexpr double kScaleRelTolerance = 1e-4;
constexpr std::array<double, 4> kSizes = {1e-3, 1.0, 1e3, 1e5};
constexpr double kNearDistance = 4.0;
constexpr double kFarDistance = 4e3;
constexpr int kScaleRays = 4000;
constexpr int kBisections = 80;
constexpr double kScaleMissDepth = 1e-2;

double bisectCrossing(const RefTriglyph& ref, const Ray& ray, double t, double width) {
  double a = t - width, b = t + width;
  const bool insideA = ref.phi(pointAt(ray, a)) < 0.0;
  if ((ref.phi(pointAt(ray, b)) < 0.0) == insideA) return std::nan("");
  for (int k = 0; k < kBisections; ++k) {
    const double m = 0.5 * (a + b);
    ((ref.phi(pointAt(ray, m)) < 0.0) == insideA ? a : b) = m;
  }
  return 0.5 * (a + b);
}

TEST(Triglyph, RelativeErrorOfTStaysSmallAtEveryScale) {
  std::uint32_t seed = 0x5eed2100;
  for (double size : kSizes) {
    for (double distance : {kNearDistance, kFarDistance}) {
      Rng rng(seed++);
      Worst rel;
      int compared = 0, missedHits = 0;
      for (int i = 0; i < kScaleRays; ++i) {
        const dvec3 origin = randomInBall(rng) * size;
        const dvec3 centre = origin + randomUnit(rng) * (distance * size);
        const TriCase c = randomTriglyph(rng, float(size), toFloat(centre));
        const dvec3 target = c.ref.center + randomInBall(rng) * (kAimRadius * size);
        const glm::vec3 o = toFloat(origin);
        const Ray ray{o, toFloat(glm::normalize(target - toDouble(o)))};
        const Crossings got = c.shape.Intersect(ray, 0.0f, kInf);
        if (got.count == 0) {
          const double tc = glm::dot(c.ref.center - toDouble(o), toDouble(ray.direction));
          for (int k = 0; k <= kMissSamples; ++k) {
            const double t = tc + size * (2.0 * k / kMissSamples - 1.0) * 1.5;
            if (-c.ref.phi(pointAt(ray, t)) > kScaleMissDepth * c.ref.feature()) {
              ++missedHits;
              break;
            }
          }
          continue;
        }
        if (!wellConditioned(c.ref, ray, got)) continue;
        ++compared;
        for (int k = 0; k < got.count; ++k) {
          const double want = bisectCrossing(c.ref, ray, got.t[k], probe(c.ref, got, k));
          const double error = std::isnan(want) ? 1.0 : std::abs(got.t[k] - want) / std::abs(want);
          rel.add(error);
          EXPECT_LT(error, kScaleRelTolerance) << "size " << size << " ray " << i;
        }
      }
      char what[80];
      std::snprintf(what, sizeof what, "triglyph size %g at %g sizes: rel err of t", size,
                    distance);
      report(what, rel.value, kScaleRelTolerance);
      EXPECT_EQ(missedHits, 0) << what;
      EXPECT_GT(compared, kScaleRays / 10) << what;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Triglyph 10. Zero axis and degenerate parameters: never hit, point bounds.

TEST(Triglyph, ZeroAxisAndDegenerateParametersNeverHit) {
  Rng rng(0x5eed2010);
  for (int i = 0; i < 1000; ++i) {
    const glm::vec3 centre = toFloat(randomInBall(rng) * kCentreSpread);
    const glm::vec3 axis = toFloat(randomUnit(rng));
    for (const Triglyph& g :
         {Triglyph(centre, glm::vec3(0.0f), 1.0f, kRatio, kTaper),
          Triglyph(centre, axis, 0.0f, kRatio, kTaper),
          Triglyph(centre, axis, -1.0f, kRatio, kTaper), Triglyph(centre, axis, 1.0f, 0.0f, kTaper),
          Triglyph(centre, axis, 1.0f, 0.3f, 0.0f), Triglyph(centre, axis, 1.0f, 0.3f, -0.5f)}) {
      const Ray ray{toFloat(toDouble(centre) + 0.1 * randomInBall(rng)), toFloat(randomUnit(rng))};
      EXPECT_TRUE(g.empty());
      EXPECT_EQ(g.Intersect(ray, -kInf, kInf).count, 0);
      EXPECT_FALSE(g.IntersectP(ray, -kInf, kInf));
      const Bounds3 box = g.Bounds();
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(box.lower[k], centre[k]);
        EXPECT_EQ(box.upper[k], centre[k]);
      }
    }
  }
}

// Along the axis: tail cap at c − s·a, head cap at c + s·a.
TEST(Triglyph, AxialRayHitsBothCaps) {
  const Triglyph g(glm::vec3(0), glm::vec3(0, 0, 1), 2.0f, kRatio, kTaper);
  const Crossings got = g.Intersect({glm::vec3(0, 0, -10), glm::vec3(0, 0, 1)}, 0.0f, kInf);
  ASSERT_EQ(got.count, 2);
  EXPECT_FLOAT_EQ(got.t[0], 8.0f);
  EXPECT_FLOAT_EQ(got.t[1], 12.0f);
  EXPECT_EQ(g.Normal(glm::vec3(0, 0, -2)), glm::vec3(0, 0, -1));
  EXPECT_EQ(g.Normal(glm::vec3(0, 0, 2)), glm::vec3(0, 0, 1));
}

// ---------------------------------------------------------------------------------------------
// Triglyph 11. Texture direction and bounding ball.

// The axial texture direction at hit points: unit, v·d = the position along the axis over the
// half-length (−1 on the tail cap, +1 on the head cap, the same on every side face), and the
// point's own azimuth about the axis. Float rounding of the hit point relative to the centre,
// per unit of float scale: a few eps, the azimuth compared only this far (in smallest lengths)
// off the axis.
constexpr double kTextureDirectionTolerance = 1e-6;
constexpr double kAzimuthTolerance = 1e-6;
constexpr double kAxisClearance = 1e-2;

TEST(Triglyph, TextureDirectionIsTheAxialProjection) {
  Rng rng(0x5eed2311);
  Worst unit, along, azimuth;
  int caps = 0, sides = 0;
  for (int i = 0; i < kRayCount / 2; ++i) {
    const TriCase c = randomCase(rng);
    const Ray ray = outsideRay(rng, c.ref);
    const Crossings got = c.shape.Intersect(ray, 0.0f, kInf);
    for (int k = 0; k < got.count; ++k) {
      const glm::vec3 p = ray.origin + got.t[k] * ray.direction;
      const dvec3 rel = toDouble(p) - c.ref.center;
      const double x = glm::dot(rel, c.ref.axis);
      const dvec3 across = rel - x * c.ref.axis;
      const dvec3 d = toDouble(c.shape.TextureDirection(p));
      const double scale = floatScale(c.ref, ray);
      unit.add(std::abs(glm::length(d) - 1.0));
      EXPECT_NEAR(glm::length(d), 1.0, kTextureDirectionTolerance) << "ray " << i;
      const double t = std::clamp(x / c.ref.size, -1.0, 1.0);
      along.add(std::abs(glm::dot(d, c.ref.axis) - t) / scale);
      EXPECT_NEAR(glm::dot(d, c.ref.axis), t, kTextureDirectionTolerance * scale) << "ray " << i;
      const int face = c.ref.face(toDouble(p));
      (face < 2 ? caps : sides)++;
      if (face >= 2 && glm::length(across) > kAxisClearance * c.ref.feature()) {
        const double angle = angleBetween(d - glm::dot(d, c.ref.axis) * c.ref.axis, across);
        azimuth.add(angle / scale);
        EXPECT_LT(angle, kAzimuthTolerance * scale) << "ray " << i;
      }
    }
  }
  EXPECT_GT(caps, 0);
  EXPECT_GT(sides, caps);
  report("triglyph: |d| - 1", unit.value, kTextureDirectionTolerance);
  report("triglyph: v.d vs the position along the axis, per float scale", along.value,
         kTextureDirectionTolerance);
  report("triglyph: azimuth of d vs the point's (rad), per float scale", azimuth.value,
         kAzimuthTolerance);
}

// BoundingRadius holds all six vertices (so the whole convex solid) and is reached by the
// wider cap's: the relative rounding of a vertex offset, a few eps.
constexpr double kBoundingTolerance = 1e-6;

TEST(Triglyph, BoundingRadiusHoldsEveryVertexAndIsReached) {
  Rng rng(0x5eed2312);
  Worst slack;
  for (int i = 0; i < kRayCount / 20; ++i) {
    const double size = std::pow(10.0, uniform(rng, -2.0, 2.0));
    const float ratio = float(uniform(rng, 0.15, 0.5));
    const float taper = float(uniform(rng, 0.2, 1.3));
    const RefTriglyph ref =
        RefTriglyph::make(glm::vec3(0.0f), toFloat(randomUnit(rng)), float(size), ratio, taper);
    const double bound = Triglyph::BoundingRadius(float(size), ratio, taper);
    double farthest = 0.0;
    for (const dvec3& v : ref.v) farthest = std::max(farthest, glm::length(v - ref.center));
    EXPECT_LE(farthest, bound * (1.0 + kBoundingTolerance)) << "glyph " << i;
    slack.add(std::abs(bound / farthest - 1.0));
    EXPECT_NEAR(bound / farthest, 1.0, kBoundingTolerance) << "glyph " << i;
  }
  report("triglyph: BoundingRadius / farthest vertex - 1", slack.value, kBoundingTolerance);
}

// ---------------------------------------------------------------------------------------------
// Square. Reference: n = facing, right = normalize(U × n), up = n × right, in double.

struct RefSquare {
  dvec3 center, n, right, up;
  double size;
  static RefSquare make(const glm::vec3& c, float s, const glm::vec3& facing,
                        const glm::vec3& cameraUp) {
    RefSquare ref;
    ref.center = toDouble(c);
    ref.size = s;
    ref.n = glm::normalize(toDouble(facing));
    ref.right = glm::normalize(glm::cross(toDouble(cameraUp), ref.n));
    ref.up = glm::cross(ref.n, ref.right);
    return ref;
  }
  dvec3 at(double x, double y) const { return center + x * right + y * up; }
};

struct SquareCase {
  Square shape;
  RefSquare ref;
};
SquareCase randomSquare(Rng& rng, double size) {
  const glm::vec3 centre = toFloat(randomInBall(rng) * (kCentreSpread * size));
  const glm::vec3 facing = toFloat(randomUnit(rng));
  glm::vec3 up;
  do {
    up = toFloat(randomUnit(rng));
  } while (std::abs(glm::dot(up, facing)) > 0.95f);  // not near the fallback
  return {Square(centre, float(size), facing, up),
          RefSquare::make(centre, float(size), facing, up)};
}
double randomSize(Rng& rng) {
  return std::pow(10.0, uniform(rng, -3.0, 5.0));
}

// A ray from 4..20 sizes away towards local (x, y) of the plane. Hit points carry the float
// error of origin − centre, ~eps·(|o| + |c|); kSquareUlps of that decides on/off the plane and
// in/out of the square.
constexpr double kSquareUlps = 16.0;
constexpr double kMinSquareCos = 5e-2;

TEST(Square, CrossingIsOnThePlaneAndWithinTheSquare) {
  Rng rng(0x5eed3001);
  Worst planeError, localError;
  int hits = 0, misses = 0, decided = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const double size = randomSize(rng);
    const SquareCase c = randomSquare(rng, size);
    dvec3 origin;
    do {
      origin = c.ref.center +
               randomUnit(rng) * (uniform(rng, kMinOriginDistance, kMaxOriginDistance) * size);
    } while (std::abs(glm::dot(glm::normalize(origin - c.ref.center), c.ref.n)) < 0.1);
    const dvec3 target = c.ref.at(uniform(rng, -1.5, 1.5) * size, uniform(rng, -1.5, 1.5) * size);
    const Ray ray{toFloat(origin), toFloat(glm::normalize(target - origin))};
    const Crossings got = c.shape.Intersect(ray, 0.0f, kInf);
    ASSERT_LE(got.count, 1);
    const double unit =
        kFloatEps * (glm::length(toDouble(ray.origin)) + glm::length(c.ref.center) + size);
    // The reference crossing of the float ray with the plane.
    const dvec3 o = toDouble(ray.origin), d = toDouble(ray.direction);
    const double rate = glm::dot(c.ref.n, d);
    const double tWant = glm::dot(c.ref.n, c.ref.center - o) / rate;
    const dvec3 q = o + tWant * d - c.ref.center;
    const double x = glm::dot(q, c.ref.right), y = glm::dot(q, c.ref.up);
    const double margin = kSquareUlps * unit / std::abs(rate);
    const double outside = std::max(std::abs(x), std::abs(y)) - size;
    if (std::abs(outside) > margin && std::abs(rate) > kMinSquareCos) {
      ++decided;
      EXPECT_EQ(got.count, outside < 0.0 ? 1 : 0) << "ray " << i;
    }
    if (got.count == 0) {
      ++misses;
      continue;
    }
    ++hits;
    const dvec3 p = pointAt(ray, got.t[0]);
    const double off = std::abs(glm::dot(c.ref.n, p - c.ref.center));
    planeError.add(off / unit);
    EXPECT_LE(off, kSquareUlps * unit) << "ray " << i;
    const double beyond = std::max(std::abs(glm::dot(p - c.ref.center, c.ref.right)),
                                   std::abs(glm::dot(p - c.ref.center, c.ref.up))) -
                          size;
    localError.add(std::max(0.0, beyond) / margin * kSquareUlps);
    EXPECT_LE(beyond, margin) << "ray " << i;
    EXPECT_EQ(c.shape.Normal(toFloat(p)), c.shape.normal());
  }
  EXPECT_GT(hits, kRayCount / 5);
  EXPECT_GT(misses, kRayCount / 5);
  EXPECT_GT(decided, 9 * kRayCount / 10);
  report("square: |n . (hit - c)| in eps * (|o| + |c| + s)", planeError.value, kSquareUlps);
  report("square: hit beyond the edge, same unit / cos", localError.value, kSquareUlps);
}

// Rays along −n aimed just outside each edge and corner (by kJustOutside of the size) miss;
// just inside hit. These are the camera's projected right/up directions from the reference, so
// a square rotated in its plane by more than ~kJustOutside rad fails here too.
constexpr double kJustOutside = 1e-3;

TEST(Square, JustOutsideMissesJustInsideHitsAlongCameraAxes) {
  Rng rng(0x5eed3002);
  for (int i = 0; i < 5000; ++i) {
    const double size = randomSize(rng);
    const SquareCase c = randomSquare(rng, size);
    for (const double scale : {1.0 - kJustOutside, 1.0 + kJustOutside}) {
      const bool inside = scale < 1.0;
      for (const auto& [x, y] : std::array<std::array<double, 2>, 8>{
               {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}}}) {
        const dvec3 target = c.ref.at(x * scale * size, y * scale * size);
        // Tilted a little so the ray is not exactly along n.
        const dvec3 dir = glm::normalize(-c.ref.n + 0.3 * randomInBall(rng));
        const Ray ray{toFloat(target - dir * (5.0 * size)), toFloat(dir)};
        EXPECT_EQ(c.shape.IntersectP(ray, 0.0f, kInf), inside)
            << "square " << i << " at (" << x << ", " << y << ") scale " << scale;
      }
    }
  }
}

// Edges parallel to the camera's right and up projected onto the plane.
constexpr double kAxisAngleTolerance = 1e-5;

TEST(Square, EdgesAreTheCameraRightAndUpProjected) {
  Rng rng(0x5eed3003);
  Worst worst;
  for (int i = 0; i < 5000; ++i) {
    const SquareCase c = randomSquare(rng, randomSize(rng));
    const dvec3 bottom = toDouble(c.shape.Corner(1)) - toDouble(c.shape.Corner(0));
    const dvec3 side = toDouble(c.shape.Corner(3)) - toDouble(c.shape.Corner(0));
    const double a = angleBetween(bottom, c.ref.right), b = angleBetween(side, c.ref.up);
    // The corners are c + offsets in float: their difference carries ~eps·|c| / s in angle.
    const double tolerance =
        kAxisAngleTolerance + 8.0 * kFloatEps * glm::length(c.ref.center) / c.ref.size;
    worst.add(std::max(a, b) / tolerance * kAxisAngleTolerance);
    EXPECT_LE(a, tolerance) << "square " << i;
    EXPECT_LE(b, tolerance) << "square " << i;
    EXPECT_LE(angleBetween(toDouble(c.shape.right()), c.ref.right), kAxisAngleTolerance);
    EXPECT_LE(angleBetween(toDouble(c.shape.up()), c.ref.up), kAxisAngleTolerance);
    EXPECT_LE(angleBetween(toDouble(c.shape.normal()), c.ref.n), kAxisAngleTolerance);
  }
  report("square: edge vs camera right/up projected (rad, scaled)", worst.value,
         kAxisAngleTolerance);
  // A camera at +z looking down −z with up +y sees an axis-aligned square.
  const Square sq(glm::vec3(0), 1.0f, glm::vec3(0, 0, 1), glm::vec3(0, 1, 0));
  EXPECT_EQ(sq.right(), glm::vec3(1, 0, 0));
  EXPECT_EQ(sq.up(), glm::vec3(0, 1, 0));
  // Up parallel to the facing: the documented frameAround fallback, still orthonormal.
  const Square fallback(glm::vec3(0), 1.0f, glm::vec3(0, 0, 1), glm::vec3(0, 0, 2));
  EXPECT_NEAR(glm::dot(fallback.right(), fallback.up()), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(fallback.right(), fallback.normal()), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(fallback.right()), 1.0f, 1e-6f);
  const Square threeArg(glm::vec3(0), 1.0f, glm::vec3(0, 0, 1));
  EXPECT_EQ(threeArg.right(), fallback.right());
}

// Facing the viewer: rays from the eye to random points of the square hit it at |point − eye|,
// on its front (the normal points back along the ray, towards the eye).
constexpr double kEyeRelTolerance = 1e-5;

TEST(Square, FacesTheViewerAndRaysFromTheEyeHitAtTheExpectedT) {
  Rng rng(0x5eed3004);
  Worst rel;
  for (int i = 0; i < kRayCount; ++i) {
    const double size = randomSize(rng);
    const glm::vec3 centre = toFloat(randomInBall(rng) * (kCentreSpread * size));
    const glm::vec3 eye =
        toFloat(toDouble(centre) + randomUnit(rng) * (uniform(rng, 3.0, 4e3) * size));
    glm::vec3 up;
    do {
      up = toFloat(randomUnit(rng));
    } while (std::abs(glm::dot(up, glm::normalize(eye - centre))) > 0.95f);
    const glm::vec3 facing = Square::facingFrom(centre, eye);
    EXPECT_NEAR(glm::length(facing), 1.0f, 1e-6f);
    const Square sq(centre, float(size), facing, up);
    const RefSquare ref = RefSquare::make(centre, float(size), facing, up);
    EXPECT_GT(glm::dot(toDouble(sq.normal()), toDouble(eye) - ref.center), 0.0);
    const dvec3 target = ref.at(uniform(rng, -0.99, 0.99) * size, uniform(rng, -0.99, 0.99) * size);
    const dvec3 e = toDouble(eye);
    const Ray ray{eye, toFloat(glm::normalize(target - e))};
    const Crossings got = sq.Intersect(ray, 0.0f, kInf);
    ASSERT_EQ(got.count, 1) << "ray " << i;
    // Where the float ray meets the reference plane.
    const double want = glm::dot(ref.n, ref.center - e) / glm::dot(ref.n, toDouble(ray.direction));
    const double error = std::abs(got.t[0] - want) / want;
    rel.add(error);
    EXPECT_LE(error, kEyeRelTolerance) << "ray " << i;
    EXPECT_LT(glm::dot(sq.Normal(ray.origin), ray.direction), 0.0f) << "ray " << i;
    EXPECT_EQ(sq.FacingNormal(ray.direction), sq.normal());
    // Two-sided: from behind it is hit as well, and FacingNormal turns towards that side.
    const Ray back{toFloat(target + (target - e)), toFloat(glm::normalize(e - target))};
    EXPECT_TRUE(sq.IntersectP(back, 0.0f, kInf)) << "ray " << i;
    EXPECT_EQ(sq.FacingNormal(back.direction), -sq.normal());
  }
  report("square: rel err of t from the eye", rel.value, kEyeRelTolerance);
  EXPECT_EQ(Square::facingFrom(glm::vec3(1, 2, 3), glm::vec3(1, 2, 3)), glm::vec3(0.0f));
  // Orthographic: facing = −view direction; every square parallel to the image plane.
  const Square ortho(glm::vec3(5, 0, 0), 1.0f, -glm::vec3(0, 0, -1), glm::vec3(0, 1, 0));
  const Crossings got = ortho.Intersect({glm::vec3(5.5f, 0.5f, 10), glm::vec3(0, 0, -1)}, 0, kInf);
  ASSERT_EQ(got.count, 1);
  EXPECT_FLOAT_EQ(got.t[0], 10.0f);
}

constexpr double kSquareBoundsUlps = 4.0;

TEST(Square, BoundsAreTheBoxOfTheCorners) {
  Rng rng(0x5eed3005);
  Worst worst;
  for (int i = 0; i < 5000; ++i) {
    const double size = randomSize(rng);
    const SquareCase c = randomSquare(rng, size);
    const Bounds3 box = c.shape.Bounds();
    dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (const double x : {-size, size}) {
      for (const double y : {-size, size}) {
        lo = glm::min(lo, c.ref.at(x, y));
        hi = glm::max(hi, c.ref.at(x, y));
      }
    }
    const double unit = kFloatEps * (glm::length(c.ref.center) + size);
    for (int k = 0; k < 3; ++k) {
      const double gap = std::max(std::abs(box.lower[k] - lo[k]), std::abs(box.upper[k] - hi[k]));
      worst.add(gap / unit);
      EXPECT_LE(gap, kSquareBoundsUlps * unit) << "square " << i << " axis " << k;
    }
  }
  report("square: bounds vs reference corner box, in eps * (|c| + s)", worst.value,
         kSquareBoundsUlps);
}

TEST(Square, DegenerateNeverHits) {
  const Ray ray{glm::vec3(0, 0, 5), glm::vec3(0, 0, -1)};
  for (const Square& sq :
       {Square(glm::vec3(0), 1.0f, glm::vec3(0.0f)), Square(glm::vec3(0), 0.0f, glm::vec3(0, 0, 1)),
        Square(glm::vec3(0), -1.0f, glm::vec3(0, 0, 1))}) {
    EXPECT_TRUE(sq.empty());
    EXPECT_EQ(sq.Intersect(ray, -kInf, kInf).count, 0);
    const Bounds3 box = sq.Bounds();
    EXPECT_EQ(box.lower, glm::vec3(0.0f));
    EXPECT_EQ(box.upper, glm::vec3(0.0f));
  }
  // A ray in the plane never crosses the square.
  const Square sq(glm::vec3(0), 1.0f, glm::vec3(0, 0, 1));
  EXPECT_EQ(sq.Intersect({glm::vec3(-5, 0, 0), glm::vec3(1, 0, 0)}, -kInf, kInf).count, 0);
}

}  // namespace
}  // namespace gt::geometry
