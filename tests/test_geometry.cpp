// Property tests for the analytic glyph shapes (geometry/*.h). Every expected value comes from an
// independent double-precision model of the spheroid (implicit function, quadratic solve, surface
// parametrisation) written here, never from the code under test. All randomness is seeded
// std::mt19937, so failures reproduce exactly.
//
// Each test prints its worst observed error next to its tolerance ("[ measured ]" lines) so that
// tolerance changes can be argued from numbers rather than guessed.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "geometry/ellipsoid.h"
#include "geometry/frame.h"
#include "geometry/ray.h"
#include "geometry/sphere.h"
#include "geometry_test_support.h"

namespace gt::geometry {
namespace {

using namespace reference;  // tests/geometry_test_support.h

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kFloatEps = std::numeric_limits<float>::epsilon();

// Rays per property. Enough that a 1-in-10⁴ failure mode shows up reliably, small enough that
// the whole suite stays around a second in Release (and a minute under the sanitizers).
constexpr int kRayCount = 50000;

// Ray origins sit on a sphere of this many glyph sizes around the centre: far enough that the
// float error of the origin, not of the glyph, dominates, as it does for a camera.
constexpr double kMinOriginDistance = 4.0;
constexpr double kMaxOriginDistance = 20.0;
// Rays aim at a uniform point in a ball of this many sizes around the centre; about half of
// them hit a sphere, fewer a thin spheroid.
constexpr double kAimRadius = 1.6;
// Glyph centres are scattered this many sizes around the world origin so that absolute and
// centre-relative coordinates differ (the code subtracts the centre in float).
constexpr double kCentreSpread = 10.0;
// Thinnest spheroid tested: minor / major. The renderer's default is 0.35.
constexpr double kMinRatio = 0.1;

// ---------------------------------------------------------------------------------------------
// Independent double-precision reference.

// The spheroid {p : |M(p − c)|² = 1}, M = a aᵀ/A + (I − a aᵀ)/B, for a unit axis a.
struct RefSpheroid {
  dvec3 center;
  dvec3 axis;
  double major;
  double minor;

  dvec3 toUnit(const dvec3& v) const {
    const double along = glm::dot(v, axis);
    return axis * (along / major) + (v - axis * along) / minor;
  }
  double implicit(const dvec3& p) const {
    const dvec3 u = toUnit(p - center);
    return glm::dot(u, u) - 1.0;
  }
  // ∇F = 2 MᵀM (p − c); M is symmetric.
  dvec3 gradient(const dvec3& p) const { return 2.0 * toUnit(toUnit(p - center)); }
  // Surface point at polar angle `polar` from the axis and azimuth `azimuth` around it.
  dvec3 surfacePoint(double polar, double azimuth) const {
    const auto [u, v] = perpendiculars(axis);
    return center + axis * (major * std::cos(polar)) +
           (u * std::cos(azimuth) + v * std::sin(azimuth)) * (minor * std::sin(polar));
  }
  // Half extent along world axis i: the support function √(eᵀΣe), Σ = A²aaᵀ + B²(I − aaᵀ).
  // Only used to normalise; tightness itself is checked against surface samples.
  double halfExtent(int i) const {
    const double along = axis[i];
    return std::sqrt(major * major * along * along + minor * minor * (1.0 - along * along));
  }
};

// Parameters a test chooses for a glyph; each shape is built from them, and so is the reference.
struct Glyph {
  glm::vec3 center;
  glm::vec3 axis;  // unit, or exactly zero for the ellipsoid's sphere fallback
  float major;
  float minor;

  RefSpheroid reference() const {
    const dvec3 a = toDouble(axis);
    const double length = glm::length(a);
    if (length == 0.0) return {toDouble(center), dvec3(0, 0, 1), minor, minor};
    return {toDouble(center), a / length, major, minor};
  }
};

struct RefRoots {
  // 1 − (closest approach of the line to the centre)², in the space where the glyph is the unit
  // sphere: the discriminant per |d'|², dimensionless, 1 through the centre, 0 tangent.
  double disc = 0.0;
  double unitDistance = 0.0;  // |M(o − c)|: the origin's distance in radii
  int count = 0;              // roots of the line (either sign of t), 0 or 2
  double t[2] = {0.0, 0.0};
  double tClosest = 0.0;  // the parameter of the point of the line nearest the centre
};

RefRoots referenceRoots(const RefSpheroid& s, const Ray& ray) {
  const dvec3 o = s.toUnit(toDouble(ray.origin) - s.center);
  const dvec3 d = s.toUnit(toDouble(ray.direction));
  const double a = glm::dot(d, d);
  const double b = glm::dot(o, d);
  const double c = glm::dot(o, o) - 1.0;
  const double disc = b * b - a * c;
  RefRoots r;
  r.disc = disc / a;
  r.unitDistance = glm::length(o);
  r.tClosest = -b / a;
  if (disc < 0.0) return r;
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  r.count = 2;
  r.t[0] = q / a;
  r.t[1] = (q != 0.0) ? c / q : 0.0;
  if (r.t[0] > r.t[1]) std::swap(r.t[0], r.t[1]);
  return r;
}

// Largest coordinate magnitude in play, in minor radii: float rounding of origin, centre and
// their difference is proportional to it, and every error bound below scales with it.
double floatScale(const Glyph& g, const Ray& ray) {
  const double magnitude = glm::length(toDouble(ray.origin)) + glm::length(toDouble(g.center));
  return 1.0 + magnitude / g.minor;
}

// Angle between two vectors, accurate for tiny angles (acos of a dot product is not).
double angleBetween(const dvec3& a, const dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// The worst value of a measured error over a test, printed so tolerances can be argued.
struct Worst {
  double value = 0.0;
  void add(double v) { value = std::max(value, v); }
};

void report(const std::string& what, double worst, double tolerance) {
  std::printf("[ measured ] %-58s worst %.3g (tolerance %.3g)\n", what.c_str(), worst, tolerance);
}

// ---------------------------------------------------------------------------------------------
// Shapes under test, behind one interface so every property runs on both.

struct SphereShape {
  using Shape = Sphere;
  static constexpr const char* kName = "sphere";
  static Glyph randomGlyph(Rng&, float size, const glm::vec3& center) {
    return {center, glm::vec3(0, 0, 1), size, size};
  }
  static Shape make(const Glyph& g) { return Sphere(g.center, g.major); }
};

struct EllipsoidShape {
  using Shape = Ellipsoid;
  static constexpr const char* kName = "ellipsoid";
  static Glyph randomGlyph(Rng& rng, float size, const glm::vec3& center) {
    const float ratio = static_cast<float>(uniform(rng, kMinRatio, 1.0));
    return {center, toFloat(randomUnit(rng)), size, size * ratio};
  }
  static Shape make(const Glyph& g) { return Ellipsoid(g.center, g.axis, g.major, g.minor); }
};

template <typename T>
class ShapeProperty : public ::testing::Test {
 protected:
  using Traits = T;
  static std::string label(const char* what) { return std::string(T::kName) + ": " + what; }

  // A glyph of random size (log-uniform over 1e-2..1e2) somewhere around the world origin.
  static Glyph randomGlyph(Rng& rng) {
    const double size = std::pow(10.0, uniform(rng, -2.0, 2.0));
    const glm::vec3 center = toFloat(randomInBall(rng) * (kCentreSpread * size));
    return T::randomGlyph(rng, static_cast<float>(size), center);
  }
};

// A ray from a sphere of radius `distance` around the glyph, aimed at a random point within
// `aim` of the centre (both in glyph sizes).
Ray aimedRay(Rng& rng, const Glyph& g, double distance, double aim) {
  const dvec3 c = toDouble(g.center);
  const dvec3 origin = c + randomUnit(rng) * (distance * g.major);
  const dvec3 target = c + randomInBall(rng) * (aim * g.major);
  return {toFloat(origin), toFloat(glm::normalize(target - origin))};
}

Ray randomOutsideRay(Rng& rng, const Glyph& g) {
  return aimedRay(rng, g, uniform(rng, kMinOriginDistance, kMaxOriginDistance), kAimRadius);
}

using ShapeTypes = ::testing::Types<SphereShape, EllipsoidShape>;
class ShapeNames {
 public:
  template <typename T>
  static std::string GetName(int) {
    return T::kName;
  }
};
TYPED_TEST_SUITE(ShapeProperty, ShapeTypes, ShapeNames);

// ---------------------------------------------------------------------------------------------
// 1. Crossings lie on the surface, and hit/miss agrees with the reference.

// A rounding error δ in t moves F by about 2δ·cos θ / B; float t carries an error of a few ulps
// of the largest coordinate, so |F| is bounded by a few ulps of floatScale (in minor radii).
constexpr double kImplicitUlps = 16.0;
// Rays this close to tangent (in the dimensionless discriminant, per unit of floatScale) are
// ill-conditioned for hit/miss: the float discriminant carries an error of a few ulps of the
// origin's unit-space distance, so its sign may legitimately differ from the reference's.
constexpr double kGrazingUlps = 64.0;
// Inside/outside probes step this fraction of the chord away from a crossing.
constexpr double kProbeFraction = 1e-2;

TYPED_TEST(ShapeProperty, CrossingsLieOnSurfaceAndAgreeWithReference) {
  using Traits = typename TestFixture::Traits;
  Rng rng(0x5eed0001);
  Worst implicitError;
  int hits = 0, compared = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const Glyph g = TestFixture::randomGlyph(rng);
    const auto shape = Traits::make(g);
    const RefSpheroid ref = g.reference();
    const Ray ray = randomOutsideRay(rng, g);
    const Crossings got = shape.Intersect(ray, 0.0f, kInf);
    const RefRoots want = referenceRoots(ref, ray);
    const double scale = floatScale(g, ray);

    for (int k = 0; k < got.count; ++k) {
      const double f = std::abs(ref.implicit(pointAt(ray, got.t[k])));
      implicitError.add(f / (kFloatEps * scale));
      EXPECT_LE(f, kImplicitUlps * kFloatEps * scale) << "ray " << i << " crossing " << k;
    }

    ASSERT_GT(ref.implicit(toDouble(ray.origin)), 0.0) << "generator put the origin inside";
    if (std::abs(want.disc) <= kGrazingUlps * kFloatEps * scale) continue;
    ++compared;
    EXPECT_EQ(got.count, want.count) << "ray " << i << " disc " << want.disc;
    if (want.count == 0) {
      // The line's nearest approach is the minimum of F along it: outside means a true miss.
      EXPECT_GT(ref.implicit(pointAt(ray, want.tClosest)), 0.0) << "ray " << i;
      continue;
    }
    ++hits;
    if (got.count != 2) continue;
    // Sample the line around the reported crossings: outside, inside, outside.
    const double chord = double(got.t[1]) - double(got.t[0]);
    EXPECT_GT(ref.implicit(pointAt(ray, got.t[0] - kProbeFraction * chord)), 0.0) << "ray " << i;
    EXPECT_LT(ref.implicit(pointAt(ray, 0.5 * (double(got.t[0]) + got.t[1]))), 0.0) << "ray " << i;
    EXPECT_GT(ref.implicit(pointAt(ray, got.t[1] + kProbeFraction * chord)), 0.0) << "ray " << i;
  }
  // The generator must exercise both outcomes, or the agreement check proves little.
  EXPECT_GT(hits, compared / 5);
  EXPECT_LT(hits, compared * 4 / 5);
  report(TestFixture::label("|F(p)| / (eps * floatScale)"), implicitError.value, kImplicitUlps);
  std::printf("[ measured ] %s: %d of %d compared rays hit, %d grazing skipped\n", Traits::kName,
              hits, compared, kRayCount - compared);
}

// ---------------------------------------------------------------------------------------------
// 2. Windows: crossings inside (tMin, tMax), sorted; IntersectP agrees with Intersect.

// Reference roots closer than this (relative to the ray's span) to a window end may fall
// either side of it in float; those rays are not compared for count.
constexpr double kWindowSlackUlps = 64.0;

// A random origin: inside the glyph a third of the time, so negative roots and windows that
// start inside are exercised.
Ray randomAnyRay(Rng& rng, const Glyph& g, const RefSpheroid& ref) {
  if (uniform(rng, 0.0, 1.0) < 1.0 / 3.0) {
    const dvec3 unit = randomInBall(rng) * 0.999;  // strictly inside, not on the surface
    const auto [u, v] = perpendiculars(ref.axis);
    const dvec3 origin =
        ref.center + ref.axis * (unit.x * ref.major) + (u * unit.y + v * unit.z) * ref.minor;
    return {toFloat(origin), toFloat(randomUnit(rng))};
  }
  return randomOutsideRay(rng, g);
}

TYPED_TEST(ShapeProperty, CrossingsRespectWindowAndAreSorted) {
  using Traits = typename TestFixture::Traits;
  Rng rng(0x5eed0002);
  int comparedWithCrossings = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const Glyph g = TestFixture::randomGlyph(rng);
    const auto shape = Traits::make(g);
    const RefSpheroid ref = g.reference();
    const Ray ray = randomAnyRay(rng, g, ref);
    const double span = glm::length(toDouble(ray.origin) - ref.center) + ref.major;

    // Windows of every kind: open-ended, starting behind the origin, inverted, empty.
    float tMin, tMax;
    switch (i % 4) {
      case 0:
        tMin = 0.0f;
        tMax = kInf;
        break;
      case 1:
        tMin = static_cast<float>(uniform(rng, -1.5, 1.5) * span);
        tMax = kInf;
        break;
      default:
        tMin = static_cast<float>(uniform(rng, -1.5, 1.5) * span);
        tMax = static_cast<float>(tMin + uniform(rng, -0.1, 2.0) * span);
        break;
    }

    const Crossings got = shape.Intersect(ray, tMin, tMax);
    ASSERT_GE(got.count, 0);
    ASSERT_LE(got.count, Crossings::kMax);
    EXPECT_EQ(shape.IntersectP(ray, tMin, tMax), got.count > 0) << "ray " << i;
    for (int k = 0; k < got.count; ++k) {
      EXPECT_GT(got.t[k], tMin) << "ray " << i;
      EXPECT_LT(got.t[k], tMax) << "ray " << i;
    }
    if (got.count == 2) {
      EXPECT_LT(got.t[0], got.t[1]) << "ray " << i;
    }

    // The window is open: a bound equal to a crossing excludes it. Random windows almost never
    // land on a crossing exactly, so probe the reported values themselves.
    const Crossings all = shape.Intersect(ray, -kInf, kInf);
    if (all.count == 2) {
      const Crossings after = shape.Intersect(ray, all.t[0], kInf);
      const Crossings before = shape.Intersect(ray, -kInf, all.t[1]);
      ASSERT_EQ(after.count, 1) << "ray " << i;
      ASSERT_EQ(before.count, 1) << "ray " << i;
      EXPECT_EQ(after.t[0], all.t[1]) << "ray " << i;
      EXPECT_EQ(before.t[0], all.t[0]) << "ray " << i;
      EXPECT_EQ(shape.Intersect(ray, all.t[0], all.t[1]).count, 0) << "ray " << i;
      EXPECT_FALSE(shape.IntersectP(ray, all.t[0], all.t[1])) << "ray " << i;
    }

    const RefRoots want = referenceRoots(ref, ray);
    const double scale = floatScale(g, ray);
    if (std::abs(want.disc) <= kGrazingUlps * kFloatEps * scale) continue;
    const double slack = kWindowSlackUlps * kFloatEps * span * scale;
    int expected = 0;
    bool ambiguous = false;
    for (int k = 0; k < want.count; ++k) {
      const double t = want.t[k];
      if (std::abs(t - tMin) <= slack || (tMax != kInf && std::abs(t - tMax) <= slack)) {
        ambiguous = true;
      }
      if (t > tMin && t < tMax) ++expected;
    }
    if (ambiguous) continue;
    EXPECT_EQ(got.count, expected) << "ray " << i << " window (" << tMin << ", " << tMax << ")";
    if (expected > 0) ++comparedWithCrossings;
  }
  EXPECT_GT(comparedWithCrossings, kRayCount / 10);
}

// ---------------------------------------------------------------------------------------------
// 3. Normals: unit, outward, along the gradient of F.

constexpr double kUnitLengthTolerance = 1e-5;
// Normal() sees a float point whose offset from the centre carries ~eps·floatScale relative
// error; the direction error is a few times that. 1e-4 rad leaves room for floatScale ~ 100.
constexpr double kNormalAngleTolerance = 1e-4;
// Normals are also checked this far (relative, radially) off the surface.
constexpr double kNearSurface = 0.05;

TYPED_TEST(ShapeProperty, NormalsAreUnitOutwardAndAlongGradient) {
  using Traits = typename TestFixture::Traits;
  Rng rng(0x5eed0003);
  Worst lengthError, angleError;
  auto check = [&](const auto& shape, const RefSpheroid& ref, const glm::vec3& p, int i) {
    const dvec3 n = toDouble(shape.Normal(p));
    const double lengthDeviation = std::abs(glm::length(n) - 1.0);
    const double angle = angleBetween(n, ref.gradient(toDouble(p)));
    lengthError.add(lengthDeviation);
    angleError.add(angle);
    EXPECT_LE(lengthDeviation, kUnitLengthTolerance) << "sample " << i;
    EXPECT_GT(glm::dot(n, toDouble(p) - ref.center), 0.0) << "sample " << i;
    EXPECT_LE(angle, kNormalAngleTolerance) << "sample " << i;
  };
  for (int i = 0; i < kRayCount; ++i) {
    const Glyph g = TestFixture::randomGlyph(rng);
    const auto shape = Traits::make(g);
    const RefSpheroid ref = g.reference();
    // Where rays actually hit, with p computed in float as the renderer does...
    const Ray ray = randomOutsideRay(rng, g);
    const Crossings got = shape.Intersect(ray, 0.0f, kInf);
    for (int k = 0; k < got.count; ++k) check(shape, ref, ray.origin + got.t[k] * ray.direction, i);
    // ...anywhere on the surface, poles and equator included, independent of Intersect...
    const double polar = std::acos(uniform(rng, -1.0, 1.0));
    const dvec3 q = ref.surfacePoint(polar, uniform(rng, 0.0, 2.0 * std::numbers::pi));
    check(shape, ref, toFloat(q), i);
    // ...and near it, as for a shading point that rounding or displacement moved off: there a
    // normal that is unit only because |p − c| happens to equal the radius would show.
    const double offSurface = uniform(rng, 1.0 - kNearSurface, 1.0 + kNearSurface);
    check(shape, ref, toFloat(ref.center + (q - ref.center) * offSurface), i);
  }
  report(TestFixture::label("normal | |n| - 1 |"), lengthError.value, kUnitLengthTolerance);
  report(TestFixture::label("normal angle to gradient of F (rad)"), angleError.value,
         kNormalAngleTolerance);
}

// ---------------------------------------------------------------------------------------------
// 4. Bounds contain every hit and are tight.

// Float hit points stray from the true surface by a few ulps of floatScale (see kImplicitUlps);
// the bounds get that much slack, in minor radii.
constexpr double kBoundsSlackUlps = 16.0;
// Surface samples must come within this fraction of each half extent.
constexpr double kTightness = 1e-3;
// Grid over (polar, azimuth): spacing π/128 puts a sample within ~0.012 rad of the extremal
// point, where the extent falls short by only ~(0.012)²/2 ≈ 7e-5 of itself.
constexpr int kPolarSteps = 128;
constexpr int kAzimuthSteps = 256;
constexpr int kTightnessGlyphs = 40;

TYPED_TEST(ShapeProperty, BoundsContainEveryHit) {
  using Traits = typename TestFixture::Traits;
  Rng rng(0x5eed0004);
  Worst overshoot;
  for (int i = 0; i < kRayCount; ++i) {
    const Glyph g = TestFixture::randomGlyph(rng);
    const auto shape = Traits::make(g);
    const Bounds3 box = shape.Bounds();
    const Ray ray = randomOutsideRay(rng, g);
    const Crossings got = shape.Intersect(ray, 0.0f, kInf);
    const double slack = kBoundsSlackUlps * kFloatEps * floatScale(g, ray) * g.minor;
    for (int k = 0; k < got.count; ++k) {
      const dvec3 p = toDouble(ray.origin + got.t[k] * ray.direction);
      for (int axis = 0; axis < 3; ++axis) {
        const double out = std::max(box.lower[axis] - p[axis], p[axis] - box.upper[axis]);
        overshoot.add(out / slack * kBoundsSlackUlps);
        EXPECT_LE(out, slack) << "ray " << i << " axis " << axis;
      }
    }
  }
  report(TestFixture::label("hit outside bounds, in eps * floatScale * B"), overshoot.value,
         kBoundsSlackUlps);
}

TYPED_TEST(ShapeProperty, BoundsAreTightForRandomAxes) {
  using Traits = typename TestFixture::Traits;
  Rng rng(0x5eed0005);
  Worst shortfall, excess;
  for (int i = 0; i < kTightnessGlyphs; ++i) {
    const Glyph g = TestFixture::randomGlyph(rng);
    const Bounds3 box = Traits::make(g).Bounds();
    const RefSpheroid ref = g.reference();
    dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (int a = 0; a <= kPolarSteps; ++a) {
      for (int b = 0; b < kAzimuthSteps; ++b) {
        const dvec3 p = ref.surfacePoint(std::numbers::pi * a / kPolarSteps,
                                         2.0 * std::numbers::pi * b / kAzimuthSteps);
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
    }
    // Float rounding of centre ± half: a few ulps of the largest coordinate.
    const double rounding = 4.0 * kFloatEps * (glm::length(ref.center) + ref.major);
    for (int axis = 0; axis < 3; ++axis) {
      const double half = ref.halfExtent(axis);
      const double upperShort = (box.upper[axis] - hi[axis]) / half;
      const double lowerShort = (lo[axis] - box.lower[axis]) / half;
      shortfall.add(std::max(upperShort, lowerShort));
      EXPECT_LE(upperShort, kTightness) << "glyph " << i << " axis " << axis;
      EXPECT_LE(lowerShort, kTightness) << "glyph " << i << " axis " << axis;
      // And the samples never poke out.
      excess.add(std::max(hi[axis] - box.upper[axis], box.lower[axis] - lo[axis]) / rounding);
      EXPECT_LE(hi[axis], box.upper[axis] + rounding) << "glyph " << i << " axis " << axis;
      EXPECT_GE(lo[axis], box.lower[axis] - rounding) << "glyph " << i << " axis " << axis;
    }
  }
  report(TestFixture::label("bounds slack beyond surface samples / half"), shortfall.value,
         kTightness);
  report(TestFixture::label("surface sample outside bounds, in 4 eps"), excess.value, 1.0);
}

TEST(Bounds, AxisAlignedEllipsoidMatchesAnalyticExtents) {
  Rng rng(0x5eed0006);
  const std::array<glm::vec3, 6> axes = {glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0),
                                         glm::vec3(0, 1, 0), glm::vec3(0, -1, 0),
                                         glm::vec3(0, 0, 1), glm::vec3(0, 0, -1)};
  for (int i = 0; i < 200; ++i) {
    const float major = static_cast<float>(std::pow(10.0, uniform(rng, -3.0, 5.0)));
    const float minor = major * static_cast<float>(uniform(rng, kMinRatio, 1.0));
    const glm::vec3 c = toFloat(randomInBall(rng) * (kCentreSpread * major));
    for (const glm::vec3& axis : axes) {
      const Bounds3 box = Ellipsoid(c, axis, major, minor).Bounds();
      for (int k = 0; k < 3; ++k) {
        const float half = axis[k] != 0.0f ? major : minor;
        EXPECT_FLOAT_EQ(box.lower[k], c[k] - half) << "axis " << k;
        EXPECT_FLOAT_EQ(box.upper[k], c[k] + half) << "axis " << k;
      }
    }
    // The zero-axis fallback is a sphere of the minor radius.
    const Bounds3 round = Ellipsoid(c, glm::vec3(0.0f), major, minor).Bounds();
    const Bounds3 sphere = Sphere(c, major).Bounds();
    for (int k = 0; k < 3; ++k) {
      EXPECT_FLOAT_EQ(round.lower[k], c[k] - minor);
      EXPECT_FLOAT_EQ(round.upper[k], c[k] + minor);
      EXPECT_FLOAT_EQ(sphere.lower[k], c[k] - major);
      EXPECT_FLOAT_EQ(sphere.upper[k], c[k] + major);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 5. Secondary rays from a float hit point, with no offset.

// Secondary rays skip crossings nearer than this many glyph sizes, as the renderer does.
constexpr double kSecondaryTMin = 1e-4;
// How far inside the surface a float hit point p = o + t·d may land, in ulps of the magnitudes
// that round (|o|, |c|, the size A) times the aspect A/B: the intersector works where the glyph is
// the unit sphere, so its error is stretched by up to A/B on the way back. Checked, not assumed.
constexpr double kSpawnDepthUlps = 4.0;
// The intersector's own rounding near the surface (|M(p − c)|² − 1 to a few ulps) acts like an
// extra depth of this many ulps of |p − c|, even for a point exactly on the surface.
constexpr double kIntersectNoiseUlps = 4.0;
// Safety factor on the exact bound "exit within depth / cos θ" (see NoSelfHitsLeavingTheSurface).
constexpr double kDepthMargin = 2.0;
// Entering rays must cross at least this much of the glyph (dimensionless discriminant) so the
// exit is well conditioned and lies far beyond kSecondaryTMin.
constexpr double kMinChordDisc = 1e-2;
// Exit distance of a continuing ray versus the reference chord, in ulps of the same magnitudes
// per unit of conditioning 1/√disc: the spawned origin is off the surface by ~kSpawnDepthUlps.
constexpr double kChordUlps = 16.0;

// An upper bound on how deep inside the surface p lies (0 if outside): with (1 − ε)² = 1 + F(p),
// p is c + (1 − ε)(q − c) for a surface point q, so it is within ε·|q − c| = ε|p − c|/(1 − ε).
double spawnDepth(const RefSpheroid& ref, const dvec3& p) {
  const double f = ref.implicit(p);
  if (f >= 0.0) return 0.0;
  const double shrink = std::sqrt(1.0 + f);
  return (1.0 - shrink) / shrink * glm::length(p - ref.center);
}

// The magnitudes whose float rounding places a hit point.
double spawnMagnitude(const Glyph& g, const Ray& ray) {
  return glm::length(toDouble(ray.origin)) + glm::length(toDouble(g.center)) + g.major;
}

// A hit point that rounded to depth δ inside a convex shape has a genuine exit within δ/cos θ
// (the tangent plane at the nearest surface point bounds the shape), so a secondary ray with
// tMin can re-hit only when cos θ < δ/tMin. Where the double reference puts the spawn point
// outside, or so shallow that δ/cos θ < tMin, the test demands no crossing at all. Grazing rays
// from a point that rounded inside may report a crossing, and then it must be that genuine exit:
// no offset-free intersector can do better (the renderer's offset must cover it).
TYPED_TEST(ShapeProperty, NoSelfHitsLeavingTheSurface) {
  using Traits = typename TestFixture::Traits;
  Rng rng(0x5eed0007);
  int strict = 0, grazing = 0, genuineReHits = 0;
  Worst depthUlps, reHitCos, reHitDistance;
  for (int i = 0; i < kRayCount; ++i) {
    const Glyph g = TestFixture::randomGlyph(rng);
    const auto shape = Traits::make(g);
    const RefSpheroid ref = g.reference();
    const Ray ray = randomOutsideRay(rng, g);
    const Crossings got = shape.Intersect(ray, 0.0f, kInf);
    const double tMin = kSecondaryTMin * g.major;
    const double depthUnit = kFloatEps * spawnMagnitude(g, ray) * g.major / g.minor;
    for (int k = 0; k < got.count; ++k) {
      const glm::vec3 p = ray.origin + got.t[k] * ray.direction;
      const double depth = spawnDepth(ref, toDouble(p));
      depthUlps.add(depth / depthUnit);
      EXPECT_LE(depth, kSpawnDepthUlps * depthUnit) << "ray " << i << " crossing " << k;

      const dvec3 n = glm::normalize(ref.gradient(toDouble(p)));
      dvec3 dir = randomUnit(rng);
      if (glm::dot(dir, n) < 0.0) dir = -dir;
      const Ray leaving{p, toFloat(dir)};
      const double cosine = glm::dot(toDouble(leaving.direction), n);
      const Crossings again = shape.Intersect(leaving, static_cast<float>(tMin), kInf);
      const double noise = kIntersectNoiseUlps * kFloatEps * glm::length(toDouble(p) - ref.center);
      if (cosine * tMin > kDepthMargin * (depth + noise)) {
        ++strict;
        EXPECT_EQ(again.count, 0) << "ray " << i << " crossing " << k << " cos " << cosine
                                  << " t/size " << again.t[0] / g.major;
        continue;
      }
      ++grazing;
      if (again.count == 0) continue;
      ++genuineReHits;
      reHitCos.add(cosine);
      reHitDistance.add(again.t[again.count - 1] / g.major);
      EXPECT_EQ(again.count, 1) << "ray " << i;
      EXPECT_LT(ref.implicit(toDouble(p)), 0.0) << "re-hit from a point outside: ray " << i;
      const double f = ref.implicit(pointAt(leaving, again.t[0]));
      EXPECT_LE(std::abs(f), kImplicitUlps * kFloatEps * floatScale(g, leaving)) << "ray " << i;
    }
  }
  // Most spawns must land in the strict regime, or the test says little.
  EXPECT_GT(strict, 4 * grazing);
  report(TestFixture::label("spawn depth inside, in eps*(|o|+|c|+A)*A/B"), depthUlps.value,
         kSpawnDepthUlps);
  std::printf(
      "[ measured ] %s: %d strict spawns, %d grazing, %d of those re-hit genuinely (worst cos "
      "%.3g, distance %.3g sizes)\n",
      Traits::kName, strict, grazing, genuineReHits, reHitCos.value, reHitDistance.value);
}

TYPED_TEST(ShapeProperty, ContinuingThroughTheSurfaceFindsOnlyTheExit) {
  using Traits = typename TestFixture::Traits;
  Rng rng(0x5eed0008);
  Worst chordError;
  int continued = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const Glyph g = TestFixture::randomGlyph(rng);
    const auto shape = Traits::make(g);
    const RefSpheroid ref = g.reference();
    const Ray ray = randomOutsideRay(rng, g);
    const RefRoots want = referenceRoots(ref, ray);
    if (want.disc < kMinChordDisc) continue;
    const Crossings got = shape.Intersect(ray, 0.0f, kInf);
    ASSERT_EQ(got.count, 2) << "ray " << i;
    const Ray inward{ray.origin + got.t[0] * ray.direction, ray.direction};
    const Crossings exit =
        shape.Intersect(inward, static_cast<float>(kSecondaryTMin * g.major), kInf);
    ++continued;
    ASSERT_EQ(exit.count, 1) << "ray " << i;
    const double unit = kFloatEps * spawnMagnitude(g, ray) / std::sqrt(want.disc);
    const double error = std::abs(exit.t[0] - (want.t[1] - want.t[0]));
    chordError.add(error / unit);
    EXPECT_LE(error, kChordUlps * unit) << "ray " << i;
  }
  EXPECT_GT(continued, kRayCount / 10);
  report(TestFixture::label("exit distance error, in eps*(|o|+|c|+A)/sqrt(disc)"), chordError.value,
         kChordUlps);
}

// ---------------------------------------------------------------------------------------------
// 6. Extreme scales.

// Relative error of t against the double reference. A root's condition number is about
// 1 + 1/√disc (disc the dimensionless discriminant), and float inputs carry relative error
// ~eps, so with disc ≥ kConditionedDisc the error should stay below ~ (1 + 100)·few·eps ≈ 3e-5
// at every scale: float is scale-invariant, and the distance-to-centre form keeps the
// discriminant's error proportional to the distance, not its square.
constexpr double kScaleRelTolerance = 1e-4;
constexpr double kConditionedDisc = 1e-4;
constexpr std::array<double, 4> kSizes = {1e-3, 1.0, 1e3, 1e5};
// Camera distance in glyph sizes: a neighbour's view, and the same seen from 1000× farther.
constexpr double kNearDistance = 4.0;
constexpr double kFarDistance = 4e3;
constexpr int kScaleRays = 5000;

// Aims a ray from near the world origin at a glyph `distance` sizes away, as a camera would.
struct ScaledCase {
  Glyph glyph;
  Ray ray;
};

template <typename Traits>
ScaledCase scaledCase(Rng& rng, double size, double distance) {
  const dvec3 origin = randomInBall(rng) * size;
  const dvec3 center = origin + randomUnit(rng) * (distance * size);
  const Glyph g = Traits::randomGlyph(rng, static_cast<float>(size), toFloat(center));
  const dvec3 target = toDouble(g.center) + randomInBall(rng) * (kAimRadius * size);
  return {g, {toFloat(origin), toFloat(glm::normalize(target - toDouble(toFloat(origin))))}};
}

// Worst relative error of t over well-conditioned hits, and the hit/miss disagreements.
struct ScaleErrors {
  double worstRel = 0.0;
  int conditionedHits = 0;
  int disagreements = 0;
};

template <typename Traits, typename IntersectFn>
ScaleErrors measureScale(std::uint32_t seed, double size, double distance, IntersectFn intersect) {
  Rng rng(seed);
  ScaleErrors e;
  for (int i = 0; i < kScaleRays; ++i) {
    const ScaledCase s = scaledCase<Traits>(rng, size, distance);
    const RefRoots want = referenceRoots(s.glyph.reference(), s.ray);
    const Crossings got = intersect(s.glyph, s.ray);
    if (std::abs(want.disc) > kGrazingUlps * kFloatEps * floatScale(s.glyph, s.ray) &&
        got.count != want.count) {
      ++e.disagreements;
    }
    if (want.disc < kConditionedDisc || got.count != 2) continue;
    ++e.conditionedHits;
    for (int k = 0; k < 2; ++k) {
      e.worstRel = std::max(e.worstRel, std::abs(got.t[k] - want.t[k]) / std::abs(want.t[k]));
    }
  }
  return e;
}

TYPED_TEST(ShapeProperty, RelativeErrorOfTStaysSmallAtEveryScale) {
  using Traits = typename TestFixture::Traits;
  auto underTest = [](const Glyph& g, const Ray& ray) {
    return Traits::make(g).Intersect(ray, 0.0f, kInf);
  };
  std::uint32_t seed = 0x5eed0100;
  for (double size : kSizes) {
    for (double distance : {kNearDistance, kFarDistance}) {
      const ScaleErrors e = measureScale<Traits>(seed++, size, distance, underTest);
      char what[64];
      std::snprintf(what, sizeof what, "size %g at %g sizes: rel err of t", size, distance);
      report(TestFixture::label(what), e.worstRel, kScaleRelTolerance);
      EXPECT_LT(e.worstRel, kScaleRelTolerance) << what;
      EXPECT_EQ(e.disagreements, 0) << what;
      EXPECT_GT(e.conditionedHits, kScaleRays / 10) << what;
    }
  }
}

// The textbook float quadratic, t = −b ∓ √(b² − c) with b = (o − c)·d and c = |o − c|² − r²: its
// discriminant is a difference of two numbers ~D² whose result is ~r², so it keeps only
// ~eps·(D/r)² of it. The code's distance-to-centre form is what this test guards.
Crossings naiveSphere(const Glyph& g, const Ray& ray) {
  const glm::vec3 oc = ray.origin - g.center;
  const float b = glm::dot(oc, ray.direction);
  const float c = glm::dot(oc, oc) - g.major * g.major;
  const float disc = b * b - c;
  Crossings out;
  if (disc < 0.0f) return out;
  const float root = std::sqrt(disc);
  out.add(-b - root);
  out.add(-b + root);
  return out;
}

// How much better the code must be than the naive form where the naive form is known to fail:
// the naive error grows like D/r, the code's does not, so at D/r = 4000 the gap is ~1000×.
constexpr double kNaiveMargin = 10.0;

TEST(Sphere, DistanceToCentreFormBeatsNaiveQuadraticForTinyGlyphSeenFromFar) {
  constexpr double kTinySize = 1e-3;
  constexpr std::uint32_t kSeed = 0x5eed0200;
  auto underTest = [](const Glyph& g, const Ray& ray) {
    return SphereShape::make(g).Intersect(ray, 0.0f, kInf);
  };
  // Same seed: both see exactly the same rays.
  const ScaleErrors ours = measureScale<SphereShape>(kSeed, kTinySize, kFarDistance, underTest);
  const ScaleErrors naive = measureScale<SphereShape>(kSeed, kTinySize, kFarDistance, naiveSphere);
  report("sphere 1e-3 at 4000 sizes: ours, rel err of t", ours.worstRel, kScaleRelTolerance);
  report("sphere 1e-3 at 4000 sizes: naive float quadratic", naive.worstRel, kScaleRelTolerance);
  std::printf("[ measured ] hit/miss disagreements: ours %d, naive %d\n", ours.disagreements,
              naive.disagreements);
  EXPECT_LT(ours.worstRel, kScaleRelTolerance);
  EXPECT_GT(naive.worstRel, kScaleRelTolerance) << "naive form no longer fails: weak test";
  EXPECT_GT(naive.worstRel, kNaiveMargin * ours.worstRel);
}

// ---------------------------------------------------------------------------------------------
// 7. Ellipsoid specifics.

// Rounding of origin and t, relative to the distance travelled.
constexpr double kAxialUlps = 32.0;

TEST(Ellipsoid, ZeroAxisBehavesAsSphereOfMinorRadius) {
  Rng rng(0x5eed0300);
  Worst relError;
  for (int i = 0; i < kRayCount; ++i) {
    const double size = std::pow(10.0, uniform(rng, -2.0, 2.0));
    const float major = static_cast<float>(size);
    const float minor = static_cast<float>(size * uniform(rng, kMinRatio, 1.0));
    const glm::vec3 c = toFloat(randomInBall(rng) * (kCentreSpread * size));
    const Ellipsoid shape(c, glm::vec3(0.0f), major, minor);
    const Glyph asSphere{c, glm::vec3(0, 0, 1), minor, minor};
    const Ray ray =
        aimedRay(rng, asSphere, uniform(rng, kMinOriginDistance, kMaxOriginDistance), kAimRadius);
    const RefRoots want = referenceRoots(asSphere.reference(), ray);
    const Crossings got = shape.Intersect(ray, 0.0f, kInf);
    const double scale = floatScale(asSphere, ray);
    if (std::abs(want.disc) <= kGrazingUlps * kFloatEps * scale) continue;
    ASSERT_EQ(got.count, want.count) << "ray " << i;
    for (int k = 0; k < got.count; ++k) {
      const double err = std::abs(got.t[k] - want.t[k]) / want.t[k];
      if (want.disc >= kConditionedDisc) relError.add(err);
      EXPECT_LE(angleBetween(toDouble(shape.Normal(ray.origin + got.t[k] * ray.direction)),
                             pointAt(ray, got.t[k]) - toDouble(c)),
                kNormalAngleTolerance);
    }
  }
  report("ellipsoid with zero axis vs sphere of minor radius: rel err t", relError.value,
         kScaleRelTolerance);
  EXPECT_LT(relError.value, kScaleRelTolerance);
}

// Ellipsoid of ratio 1 and Sphere must agree as closely as two float evaluations of the same
// sphere can: a few ulps of floatScale in t per unit discriminant conditioning.
constexpr double kSameShapeUlps = 16.0;

TEST(Ellipsoid, RatioOneMatchesSphere) {
  Rng rng(0x5eed0301);
  Worst tDifference;
  int compared = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const double size = std::pow(10.0, uniform(rng, -2.0, 2.0));
    const float r = static_cast<float>(size);
    const glm::vec3 c = toFloat(randomInBall(rng) * (kCentreSpread * size));
    const Glyph g{c, toFloat(randomUnit(rng)), r, r};
    const Ellipsoid ellipsoid(c, g.axis, r, r);
    const Sphere sphere(c, r);
    const Ray ray = randomOutsideRay(rng, g);
    const RefRoots want = referenceRoots(g.reference(), ray);
    const Crossings e = ellipsoid.Intersect(ray, 0.0f, kInf);
    const Crossings s = sphere.Intersect(ray, 0.0f, kInf);
    const double scale = floatScale(g, ray);
    if (std::abs(want.disc) <= kGrazingUlps * kFloatEps * scale) continue;
    ASSERT_EQ(e.count, s.count) << "ray " << i;
    ++compared;
    const double tolerance = kSameShapeUlps * kFloatEps * scale * r / std::sqrt(want.disc);
    for (int k = 0; k < e.count; ++k) {
      const double diff = std::abs(double(e.t[k]) - s.t[k]);
      tDifference.add(diff / tolerance * kSameShapeUlps);
      EXPECT_LE(diff, tolerance) << "ray " << i;
      EXPECT_LE(angleBetween(toDouble(ellipsoid.Normal(ray.origin + e.t[k] * ray.direction)),
                             toDouble(sphere.Normal(ray.origin + e.t[k] * ray.direction))),
                kNormalAngleTolerance);
    }
    const Bounds3 be = ellipsoid.Bounds(), bs = sphere.Bounds();
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(be.lower[k], bs.lower[k], 4 * kFloatEps * (std::abs(c[k]) + r));
      EXPECT_NEAR(be.upper[k], bs.upper[k], 4 * kFloatEps * (std::abs(c[k]) + r));
    }
  }
  EXPECT_GT(compared, kRayCount / 2);
  report("ellipsoid ratio 1 vs sphere: |t diff| in eps*floatScale*r/sqrt(disc)", tDifference.value,
         kSameShapeUlps);
}

TEST(Ellipsoid, AxialAndEquatorialHitsAtAnalyticDistance) {
  Rng rng(0x5eed0302);
  Worst axialError;
  for (int i = 0; i < kRayCount; ++i) {
    const double size = std::pow(10.0, uniform(rng, -3.0, 5.0));
    const double ratio = uniform(rng, kMinRatio, 1.0);
    const float major = static_cast<float>(size);
    const float minor = static_cast<float>(size * ratio);
    const dvec3 axis = randomUnit(rng);
    const glm::vec3 c = toFloat(randomInBall(rng) * (kCentreSpread * size));
    const Ellipsoid shape(c, toFloat(axis), major, minor);
    const double distance = size * uniform(rng, 1.5, 100.0);
    const dvec3 across = perpendiculars(axis)[0];
    // Along the axis from either end, and across it: entry at D − A (or D − B), exit at D + A.
    const std::array<std::pair<dvec3, double>, 3> cases = {std::pair{axis, double(major)},
                                                           std::pair{-axis, double(major)},
                                                           std::pair{across, double(minor)}};
    for (const auto& [direction, radius] : cases) {
      const Ray ray{toFloat(toDouble(c) + direction * distance), toFloat(-direction)};
      const Crossings got = shape.Intersect(ray, 0.0f, kInf);
      ASSERT_EQ(got.count, 2) << "case " << i;
      // Both the origin and the direction are rounded to float: ulps of the larger coordinate.
      const double tolerance =
          kAxialUlps * kFloatEps * (distance + glm::length(toDouble(c)) + radius);
      const double entry = std::abs(got.t[0] - (distance - radius));
      const double exit = std::abs(got.t[1] - (distance + radius));
      axialError.add(std::max(entry, exit) / tolerance * kAxialUlps);
      EXPECT_LE(entry, tolerance) << "case " << i << " radius " << radius;
      EXPECT_LE(exit, tolerance) << "case " << i << " radius " << radius;
      // Vertex and equator are where a wrong M² in Normal() shows most plainly. Compared with
      // the gradient at the float point: at a thin spheroid's tip the true normal turns by
      // ~δ·A/B² for a position error δ, so "equals the axis" would only test rounding.
      const glm::vec3 vertex = ray.origin + got.t[0] * ray.direction;
      const RefSpheroid ref{toDouble(c), axis, major, minor};
      EXPECT_LE(angleBetween(toDouble(shape.Normal(vertex)), ref.gradient(toDouble(vertex))),
                kNormalAngleTolerance)
          << "case " << i << " radius " << radius;
    }
  }
  report("ellipsoid axial/equatorial t - (D -+ R), in eps*(D+|c|+R)", axialError.value, kAxialUlps);
}

TEST(Shapes, DegenerateRadiiNeverHit) {
  const Ray ray{glm::vec3(0, 0, -5), glm::vec3(0, 0, 1)};
  EXPECT_EQ(Sphere(glm::vec3(0.0f), 0.0f).Intersect(ray, 0.0f, kInf).count, 0);
  EXPECT_EQ(Sphere(glm::vec3(0.0f), -1.0f).Intersect(ray, 0.0f, kInf).count, 0);
  EXPECT_EQ(
      Ellipsoid(glm::vec3(0.0f), glm::vec3(0, 0, 1), 1.0f, 0.0f).Intersect(ray, 0, kInf).count, 0);
  EXPECT_EQ(
      Ellipsoid(glm::vec3(0.0f), glm::vec3(0, 0, 1), 0.0f, 1.0f).Intersect(ray, 0, kInf).count, 0);
}

// ---------------------------------------------------------------------------------------------
// 8. Frames.

// Duff et al.'s construction is accurate to a few ulps; 1e-6 is ~8 ulps of 1.
constexpr double kFrameTolerance = 1e-6;

TEST(Frame, OrthonormalAndRightHandedForAnyAxis) {
  Rng rng(0x5eed0400);
  std::vector<glm::vec3> axes = {glm::vec3(0, 0, 1),    glm::vec3(0, 0, -1), glm::vec3(1, 0, 0),
                                 glm::vec3(-1, 0, 0),   glm::vec3(0, 1, 0),  glm::vec3(0, -1, 0),
                                 glm::vec3(1, 0, -0.0f)};  // z = −0: the northern branch
  // Just off the poles, where the original Frisvad construction lost all precision.
  for (double eps : {1e-3, 1e-5, 1e-7}) {
    for (double pole : {1.0, -1.0}) {
      axes.push_back(toFloat(glm::normalize(dvec3(eps, 0.5 * eps, pole))));
    }
  }
  for (int i = 0; i < kRayCount; ++i) axes.push_back(toFloat(randomUnit(rng)));

  Worst worst;
  for (const glm::vec3& axis : axes) {
    const Frame f = frameAround(axis);
    const dvec3 t = toDouble(f.tangent), b = toDouble(f.bitangent), n = toDouble(f.axis);
    EXPECT_EQ(f.axis, axis);
    const std::array<double, 6> deviations = {
        std::abs(glm::length(t) - 1.0), std::abs(glm::length(b) - 1.0),
        std::abs(glm::dot(t, b)),       std::abs(glm::dot(t, n)),
        std::abs(glm::dot(b, n)),       std::abs(glm::dot(glm::cross(t, b), n) - 1.0)};
    for (double d : deviations) {
      worst.add(d);
      EXPECT_LE(d, kFrameTolerance) << "axis " << axis.x << " " << axis.y << " " << axis.z;
    }
  }
  report("frame: worst orthonormality / handedness deviation", worst.value, kFrameTolerance);
}

// Duff et al.'s values at the poles, and one frame for −0 and +0 (geometry/frame.h): on the
// equator, where z = ±0 are one vector, the northern branch, written out.
TEST(Frame, PolesAndSignedZeroAreAsDocumented) {
  const Frame up = frameAround({0, 0, 1});
  EXPECT_EQ(up.tangent, glm::vec3(1, 0, 0));
  EXPECT_EQ(up.bitangent, glm::vec3(0, 1, 0));
  const Frame down = frameAround({0, 0, -1});
  EXPECT_EQ(down.tangent, glm::vec3(1, 0, 0));
  EXPECT_EQ(down.bitangent, glm::vec3(0, -1, 0));
  Rng rng(0x5eed0401);
  for (int i = 0; i < 100; ++i) {
    const double phi = uniform(rng, 0.0, 2.0 * std::numbers::pi);
    const float x = static_cast<float>(std::cos(phi)), y = static_cast<float>(std::sin(phi));
    const Frame plus = frameAround({x, y, 0.0f}), minus = frameAround({x, y, -0.0f});
    EXPECT_EQ(plus.tangent, minus.tangent) << "phi " << phi;
    EXPECT_EQ(plus.bitangent, minus.bitangent) << "phi " << phi;
    // sign = +1, a = −1: t = (1 − x², −xy, −x), b = (−xy, 1 − y², −y).
    EXPECT_NEAR(plus.tangent.x, 1.0f - x * x, 1e-6f);
    EXPECT_NEAR(plus.tangent.y, -x * y, 1e-6f);
    EXPECT_EQ(plus.tangent.z, -x);
    EXPECT_NEAR(plus.bitangent.y, 1.0f - y * y, 1e-6f);
    EXPECT_EQ(plus.bitangent.z, -y);
  }
}

}  // namespace
}  // namespace gt::geometry
