// Property tests for the comet, arrow and twig glyphs (geometry/comet.h, geometry/arrow.h,
// geometry/twig.h). Every
// expected value comes from an independent double-precision model written here: a signed
// distance-like function per solid (negative inside), built from the documented
// parameterisation, never from the code under test. Reference crossings are found by bisecting
// that function's sign, so no quadratic from the shapes is repeated here. All randomness is
// seeded std::mt19937; each test prints its worst error next to its tolerance.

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

#include "geometry/arrow.h"
#include "geometry/comet.h"
#include "geometry/ray.h"
#include "geometry/sphere.h"
#include "geometry/twig.h"
#include "geometry_test_support.h"

namespace gt::geometry {
namespace {

using namespace reference;  // tests/geometry_test_support.h

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kFloatEps = std::numeric_limits<float>::epsilon();
constexpr double kPi = std::numbers::pi;

// Rays per property: a 1-in-10⁴ failure shows up, and the suite stays fast under sanitizers.
constexpr int kRayCount = 20000;
// Origins on a sphere of 4..20 glyph sizes, aimed into a ball of 1.2 sizes (the glyphs span one
// size either way), centres scattered 10 sizes around the world origin (as in test_geometry).
constexpr double kMinOriginDistance = 4.0;
constexpr double kMaxOriginDistance = 20.0;
constexpr double kAimRadius = 1.2;
constexpr double kCentreSpread = 10.0;

double angleBetween(const dvec3& a, const dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}
struct Worst {
  double value = 0.0;
  void add(double v) { value = std::max(value, v); }
};
void report(const std::string& what, double worst, double tolerance) {
  std::printf("[ measured ] %-62s worst %.3g (tolerance %.3g)\n", what.c_str(), worst, tolerance);
}

// Distance from (x, r) to the segment (x0, r0)–(x1, r1) of the (along, radial) half-plane.
double segmentDistance(double x, double r, double x0, double r0, double x1, double r1) {
  const double ex = x1 - x0, er = r1 - r0;
  const double s = std::clamp(((x - x0) * ex + (r - r0) * er) / (ex * ex + er * er), 0.0, 1.0);
  return std::hypot(x - (x0 + s * ex), r - (r0 + s * er));
}

// ---------------------------------------------------------------------------------------------
// Reference solids.

// Comet: sphere |p − j| ≤ R on the head side of the join plane through j, spheroid
// (x/L)² + (r/R)² ≤ 1 on the tail side; j = c + (s − R)·a, R = s·ratio, L = 2s − R.
struct RefComet {
  dvec3 center, axis, join;
  double size, R, L;

  static RefComet make(const glm::vec3& c, const glm::vec3& a, float s, float ratio) {
    RefComet ref;
    ref.center = toDouble(c);
    ref.size = s;
    ref.R = double(s) * ratio;
    ref.L = 2.0 * s - ref.R;
    ref.axis = toDouble(a);
    if (glm::length(ref.axis) == 0.0) {
      ref.axis = dvec3(0, 0, 1);
      ref.L = ref.R;
      ref.join = ref.center;
    } else {
      ref.join = ref.center + (double(s) - ref.R) * ref.axis;
    }
    return ref;
  }
  double along(const dvec3& p) const { return glm::dot(p - join, axis); }
  double radial(const dvec3& p) const {
    const dvec3 rel = p - join;
    return glm::length(rel - along(p) * axis);
  }
  // Signed, in world units: exact distance on the head; on the tail (|M(p − j)| − 1)·R, which
  // is within a factor L/R of the distance and exact across the axis.
  double phi(const dvec3& p) const {
    const double x = along(p);
    if (x >= 0.0) return glm::length(p - join) - R;
    return (std::hypot(x / L, radial(p) / R) - 1.0) * R;
  }
  dvec3 normal(const dvec3& p) const {
    const double x = along(p);
    const dvec3 rel = p - join;
    if (x >= 0.0) return glm::normalize(rel);
    return glm::normalize(axis * (x / (L * L)) + (rel - x * axis) / (R * R));
  }
  double feature() const { return R; }  // the smallest length of the shape
  // Surface point: u ∈ [0, 1] runs tip (0) to join (0.5) to tail end (1).
  dvec3 surfacePoint(double u, double azimuth) const {
    const auto [e1, e2] = perpendiculars(axis);
    const dvec3 around = e1 * std::cos(azimuth) + e2 * std::sin(azimuth);
    const double polar = u * kPi;
    if (u <= 0.5) return join + axis * (R * std::cos(polar)) + around * (R * std::sin(polar));
    return join + axis * (L * std::cos(polar)) + around * (R * std::sin(polar));
  }
};

enum class Part { BaseDisc, Shaft, Annulus, Cone };
constexpr int kPartCount = 4;
constexpr std::array<const char*, kPartCount> kPartNames = {"base disc", "shaft", "annulus",
                                                            "cone"};

// Arrow: base b = c − s·a (centred) or c (at centre), x = (p − b)·a ∈ [0, 2s]; shaft r ≤ rs for
// x ∈ [0, xj], cone r ≤ rh·(2s − x)/hl for x ∈ [xj, 2s], xj = 2s − hl.
struct RefArrow {
  dvec3 center, axis, base;
  double size, rs, hl, rh, xj, length;

  static RefArrow make(const glm::vec3& c, const glm::vec3& a, float s, float shaft, float head,
                       float headRadius, ArrowBase where) {
    RefArrow ref;
    ref.center = toDouble(c);
    ref.axis = toDouble(a);
    ref.size = s;
    ref.length = 2.0 * s;
    ref.rs = double(s) * shaft;
    ref.hl = double(s) * head;
    ref.rh = double(s) * headRadius;
    ref.xj = ref.length - ref.hl;
    ref.base = ref.center - (where == ArrowBase::Centred ? double(s) : 0.0) * ref.axis;
    return ref;
  }
  double along(const dvec3& p) const { return glm::dot(p - base, axis); }
  double radial(const dvec3& p) const {
    const dvec3 rel = p - base;
    return glm::length(rel - along(p) * axis);
  }
  // Union of two convex pieces, each the max of its face distances (exact inside a face's
  // Voronoi region, a lower bound elsewhere).
  double phi(const dvec3& p) const {
    const double x = along(p), r = radial(p);
    const double k = rh / hl;
    const double shaft = std::max({r - rs, -x, x - xj});
    const double cone = std::max((r - k * (length - x)) / std::sqrt(1.0 + k * k), xj - x);
    return std::min(shaft, cone);
  }
  Part part(const dvec3& p) const {
    const double x = along(p), r = radial(p);
    const std::array<double, kPartCount> d = {
        segmentDistance(x, r, 0.0, 0.0, 0.0, rs), segmentDistance(x, r, 0.0, rs, xj, rs),
        segmentDistance(x, r, xj, rs, xj, rh), segmentDistance(x, r, xj, rh, length, 0.0)};
    return static_cast<Part>(std::min_element(d.begin(), d.end()) - d.begin());
  }
  dvec3 normal(const dvec3& p) const {
    const dvec3 rel = p - base;
    const dvec3 across = rel - along(p) * axis;
    const dvec3 radialDir = glm::length(across) > 0.0 ? glm::normalize(across) : dvec3(0.0);
    switch (part(p)) {
      case Part::BaseDisc:
      case Part::Annulus:
        return -axis;
      case Part::Shaft:
        return radialDir;
      case Part::Cone:
        return glm::normalize(radialDir * hl + axis * rh);
    }
    return axis;
  }
  // Distance in the half-plane to the nearest rim or the apex, where a face normal stops being
  // meaningful.
  double edgeDistance(const dvec3& p) const {
    const double x = along(p), r = radial(p);
    return std::min({std::hypot(x, r - rs), std::hypot(x - xj, r - rs), std::hypot(x - xj, r - rh),
                     std::hypot(x - length, r)});
  }
  double feature() const { return rs; }
  // Surface point on one part at parameter u ∈ [0, 1] along its generating segment.
  dvec3 surfacePoint(Part which, double u, double azimuth) const {
    const auto [e1, e2] = perpendiculars(axis);
    const dvec3 around = e1 * std::cos(azimuth) + e2 * std::sin(azimuth);
    double x = 0.0, r = 0.0;
    switch (which) {
      case Part::BaseDisc:
        r = u * rs;
        break;
      case Part::Shaft:
        x = u * xj, r = rs;
        break;
      case Part::Annulus:
        x = xj, r = rs + u * (rh - rs);
        break;
      case Part::Cone:
        x = xj + u * hl, r = (1.0 - u) * rh;
        break;
    }
    return base + axis * x + around * r;
  }
};

// Twig: every point within ρ of the segment p0 + [0, ℓ]·a, p0 the data point (a capsule; ℓ = 0
// is a ball). `size` is half the whole extent, ℓ/2 + ρ, so rays aim and sample as for the others.
struct RefTwig {
  dvec3 center, axis, p1;  // center = p0
  double size, radius, length;

  static RefTwig make(const glm::vec3& c, const glm::vec3& a, float length, float radius) {
    RefTwig ref;
    ref.center = toDouble(c);
    ref.axis = toDouble(a);
    ref.length = length;
    ref.radius = radius;
    ref.p1 = ref.center + ref.length * ref.axis;
    ref.size = 0.5 * ref.length + ref.radius;
    return ref;
  }
  dvec3 nearest(const dvec3& p) const {
    return center + clampAlong(glm::dot(p - center, axis)) * axis;
  }
  double clampAlong(double x) const { return std::clamp(x, 0.0, length); }
  double phi(const dvec3& p) const { return glm::length(p - nearest(p)) - radius; }
  dvec3 normal(const dvec3& p) const { return glm::normalize(p - nearest(p)); }
  double feature() const { return radius; }
  // Surface point: u ∈ [0, 1] runs over the tail hemisphere (to 1/4), the side (to 3/4) and the
  // head hemisphere.
  dvec3 surfacePoint(double u, double azimuth) const {
    const auto [e1, e2] = perpendiculars(axis);
    const dvec3 around = e1 * std::cos(azimuth) + e2 * std::sin(azimuth);
    if (u < 0.25) {
      const double polar = 2.0 * kPi * u;  // 0 at the tail's tip, π/2 at the rim
      return center + radius * (-std::cos(polar) * axis + std::sin(polar) * around);
    }
    if (u > 0.75) {
      const double polar = 2.0 * kPi * (1.0 - u);
      return p1 + radius * (std::cos(polar) * axis + std::sin(polar) * around);
    }
    return center + (2.0 * (u - 0.25) * length) * axis + radius * around;
  }
};

// ---------------------------------------------------------------------------------------------
// Shapes under test, behind one interface so the common properties run on all three.

struct CometShape {
  static constexpr const char* kName = "comet";
  using Ref = RefComet;
  struct Case {
    Comet shape;
    RefComet ref;
  };
  static Case make(const glm::vec3& c, const glm::vec3& a, float s, float ratio) {
    return {Comet(c, a, s, ratio), RefComet::make(c, a, s, ratio)};
  }
  // Head ratios from a needle-like 0.15 up to the sphere limit 1.
  static Case random(Rng& rng, float size, const glm::vec3& center) {
    return make(center, toFloat(randomUnit(rng)), size, float(uniform(rng, 0.15, 1.0)));
  }
};

struct ArrowShape {
  static constexpr const char* kName = "arrow";
  using Ref = RefArrow;
  struct Case {
    Arrow shape;
    RefArrow ref;
  };
  static Case make(const glm::vec3& c, const glm::vec3& a, float s, float shaft, float head,
                   float headRadius, ArrowBase where) {
    return {Arrow(c, a, s, shaft, head, headRadius, where),
            RefArrow::make(c, a, s, shaft, head, headRadius, where)};
  }
  // Ratios around the defaults (0.12, 0.6, 0.3); the head is always wider than the shaft.
  static Case random(Rng& rng, float size, const glm::vec3& center) {
    const float shaft = float(uniform(rng, 0.06, 0.2));
    const float head = float(uniform(rng, 0.3, 1.0));
    const float headRadius = shaft * float(uniform(rng, 1.5, 3.0));
    const ArrowBase where = uniform(rng, 0.0, 1.0) < 0.5 ? ArrowBase::Centred : ArrowBase::AtCentre;
    return make(center, toFloat(randomUnit(rng)), size, shaft, head, headRadius, where);
  }
};

struct TwigShape {
  static constexpr const char* kName = "twig";
  using Ref = RefTwig;
  struct Case {
    Twig shape;
    RefTwig ref;
  };
  static Case make(const glm::vec3& c, const glm::vec3& a, float length, float radius) {
    return {Twig(c, a, length, radius), RefTwig::make(c, a, length, radius)};
  }
  // `size` is the glyph size: lengths of 1–2 sizes (magnitudes up to the largest), tubes of
  // 0.1–0.3 sizes, fatter than the default 0.05 so that enough random rays hit them.
  static Case random(Rng& rng, float size, const glm::vec3& center) {
    const float length = size * float(uniform(rng, 1.0, 2.0));
    const float radius = size * float(uniform(rng, 0.1, 0.3));
    return make(center, toFloat(randomUnit(rng)), length, radius);
  }
};

// The point the rays aim around: the middle of the glyph's extent.
dvec3 middle(const RefComet& ref) {
  return ref.center;
}
dvec3 middle(const RefArrow& ref) {
  return ref.base + ref.size * ref.axis;
}
dvec3 middle(const RefTwig& ref) {
  return 0.5 * (ref.center + ref.p1);
}

template <typename Traits>
typename Traits::Case randomCase(Rng& rng) {
  const double size = std::pow(10.0, uniform(rng, -2.0, 2.0));
  const glm::vec3 center = toFloat(randomInBall(rng) * (kCentreSpread * size));
  return Traits::random(rng, static_cast<float>(size), center);
}

template <typename Ref>
Ray outsideRay(Rng& rng, const Ref& ref) {
  const dvec3 c = middle(ref);
  const dvec3 origin =
      c + randomUnit(rng) * (uniform(rng, kMinOriginDistance, kMaxOriginDistance) * ref.size);
  const dvec3 target = c + randomInBall(rng) * (kAimRadius * ref.size);
  return {toFloat(origin), toFloat(glm::normalize(target - origin))};
}

// Largest coordinate magnitude in play, in units of the shape's smallest length: float
// rounding of origin, centre and their difference is proportional to it.
template <typename Ref>
double floatScale(const Ref& ref, const Ray& ray) {
  return 1.0 + (glm::length(toDouble(ray.origin)) + glm::length(ref.center)) / ref.feature();
}

// Crossings of a ray whose consecutive gaps are all at least kMinGap smallest-lengths and whose
// incidence cosines (reference normal) are at least kMinCos: well-conditioned, so probes a
// fraction of a gap away must see the state the crossing implies. Anything else is grazing.
constexpr double kMinGap = 1e-2;
constexpr double kMinCos = 5e-2;
template <typename Ref, typename C>
bool wellConditioned(const Ref& ref, const Ray& ray, const C& got) {
  for (int k = 0; k < got.count; ++k) {
    if (k > 0 && double(got.t[k]) - got.t[k - 1] < kMinGap * ref.feature()) return false;
    const double cosine = glm::dot(ref.normal(pointAt(ray, got.t[k])), toDouble(ray.direction));
    if (std::abs(cosine) < kMinCos) return false;
  }
  return true;
}

// Probe distance around crossing k: a quarter of the nearer gap, capped at a tenth of the
// smallest length; the outer side of the first and last crossing counts as an open gap.
template <typename Ref, typename C>
double probe(const Ref& ref, const C& got, int k) {
  double gap = 0.4 * ref.feature();
  if (k > 0) gap = std::min(gap, double(got.t[k]) - got.t[k - 1]);
  if (k + 1 < got.count) gap = std::min(gap, double(got.t[k + 1]) - got.t[k]);
  return 0.25 * gap;
}

template <typename T>
class ShapeProperty : public ::testing::Test {
 protected:
  static std::string label(const char* what) { return std::string(T::kName) + ": " + what; }
};
using ShapeTypes = ::testing::Types<CometShape, ArrowShape, TwigShape>;
class ShapeNames {
 public:
  template <typename T>
  static std::string GetName(int) {
    return T::kName;
  }
};
TYPED_TEST_SUITE(ShapeProperty, ShapeTypes, ShapeNames);

// ---------------------------------------------------------------------------------------------
// 1. Inside/outside toggles at every crossing; crossings on the surface; misses really miss.

// A float hit point is off the true surface by a few ulps of floatScale (in smallest lengths).
constexpr double kSurfaceUlps = 16.0;
// A ray reported as a miss may still pass this deep inside (in ulps of floatScale): grazing.
constexpr double kMissDepthUlps = 64.0;
// Misses are checked by sampling the line this densely over the glyph's reach.
constexpr int kMissSamples = 512;

TYPED_TEST(ShapeProperty, StateTogglesAtEveryCrossingAndCrossingsLieOnSurface) {
  using Traits = TypeParam;
  Rng rng(0x5eed1001);
  Worst surfaceError, missDepth;
  int conditioned = 0, grazing = 0, misses = 0, maxCount = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const auto c = randomCase<Traits>(rng);
    const Ray ray = outsideRay(rng, c.ref);
    const auto got = c.shape.Intersect(ray, 0.0f, kInf);
    const double scale = floatScale(c.ref, ray);
    const double unit = kFloatEps * scale * c.ref.feature();
    ASSERT_GT(c.ref.phi(toDouble(ray.origin)), 0.0) << "generator put the origin inside";
    maxCount = std::max(maxCount, got.count);
    EXPECT_EQ(got.count % 2, 0) << "ray " << i << ": outside to outside crosses evenly";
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
      const double tc = glm::dot(middle(c.ref) - toDouble(ray.origin), toDouble(ray.direction));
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
    for (int k = 0; k < got.count; ++k) {
      const double eps = probe(c.ref, got, k);
      const bool entering = k % 2 == 0;
      EXPECT_EQ(c.ref.phi(pointAt(ray, got.t[k] - eps)) < 0.0, !entering)
          << "ray " << i << " " << k;
      EXPECT_EQ(c.ref.phi(pointAt(ray, got.t[k] + eps)) < 0.0, entering) << "ray " << i << " " << k;
      if (k + 1 < got.count) {
        const double mid = 0.5 * (double(got.t[k]) + got.t[k + 1]);
        EXPECT_EQ(c.ref.phi(pointAt(ray, mid)) < 0.0, entering) << "ray " << i << " gap " << k;
      }
    }
  }
  // The arrow is thin (shaft 0.06–0.2 s), so only ~15% of rays hit it.
  EXPECT_GT(conditioned, kRayCount / 10);
  EXPECT_GT(misses, kRayCount / 5);
  EXPECT_GT(conditioned, 10 * grazing);
  report(TestFixture::label("|phi(hit)| / (eps * floatScale * feature)"), surfaceError.value,
         kSurfaceUlps);
  report(TestFixture::label("depth inside along reported misses, same unit"), missDepth.value,
         kMissDepthUlps);
  std::printf("[ measured ] %s: %d conditioned hits, %d grazing, %d misses, up to %d crossings\n",
              Traits::kName, conditioned, grazing, misses, maxCount);
}

// ---------------------------------------------------------------------------------------------
// 2. Windows: crossings inside (tMin, tMax), sorted; open ends; IntersectP agrees.

TYPED_TEST(ShapeProperty, CrossingsRespectWindowAndAreSorted) {
  using Traits = TypeParam;
  Rng rng(0x5eed1002);
  int windowsWithCrossings = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const auto c = randomCase<Traits>(rng);
    // A third of the origins start next to the glyph's middle, often inside it.
    Ray ray = outsideRay(rng, c.ref);
    if (i % 3 == 0) {
      ray.origin = toFloat(middle(c.ref) + randomInBall(rng) * (0.5 * c.ref.size));
    }
    const double span = glm::length(toDouble(ray.origin) - middle(c.ref)) + c.ref.size;
    const float tMin = static_cast<float>(uniform(rng, -1.5, 1.5) * span);
    const float tMax = (i % 2) ? kInf : static_cast<float>(tMin + uniform(rng, -0.1, 2.0) * span);
    const auto got = c.shape.Intersect(ray, tMin, tMax);
    EXPECT_EQ(c.shape.IntersectP(ray, tMin, tMax), got.count > 0) << "ray " << i;
    for (int k = 0; k < got.count; ++k) {
      EXPECT_GT(got.t[k], tMin) << "ray " << i;
      EXPECT_LT(got.t[k], tMax) << "ray " << i;
      if (k > 0) {
        EXPECT_LT(got.t[k - 1], got.t[k]) << "ray " << i;
      }
    }
    if (got.count > 0) ++windowsWithCrossings;
    // Open window: a bound equal to a crossing excludes it, and a window between two
    // consecutive crossings holds none.
    const auto all = c.shape.Intersect(ray, -kInf, kInf);
    for (int k = 0; k < all.count; ++k) {
      const auto after = c.shape.Intersect(ray, all.t[k], kInf);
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
// 3. Normals: unit, outward by the reference, along the reference face normal.

constexpr double kUnitLengthTolerance = 1e-5;
// Normal() sees a float point off by ~eps·floatScale smallest-lengths; its direction error is a
// few times that, and floatScale here reaches a few hundred.
constexpr double kNormalAngleTolerance = 1e-3;
// p ± kStep·n must be outside/inside: kStep smallest-lengths, well above a hit point's float
// error (kSurfaceUlps·eps·floatScale ≲ 1e-3) and below any curvature radius. Points within
// kEdgeClearance·kStep of a rim or apex are not probed: the other face is within the step.
constexpr double kStep = 1e-2;
constexpr double kEdgeClearance = 2.0;

double edgeDistance(const RefComet&, const dvec3&) {
  return std::numeric_limits<double>::infinity();  // smooth: no edges
}
double edgeDistance(const RefArrow& ref, const dvec3& p) {
  return ref.edgeDistance(p);
}
double edgeDistance(const RefTwig&, const dvec3&) {
  return std::numeric_limits<double>::infinity();  // C1 where the side meets the ends
}

TYPED_TEST(ShapeProperty, NormalsAreUnitAndOutward) {
  using Traits = TypeParam;
  Rng rng(0x5eed1003);
  Worst lengthError, angleError;
  int probed = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const auto c = randomCase<Traits>(rng);
    const Ray ray = outsideRay(rng, c.ref);
    const auto got = c.shape.Intersect(ray, 0.0f, kInf);
    for (int k = 0; k < got.count; ++k) {
      const glm::vec3 p = ray.origin + got.t[k] * ray.direction;
      const dvec3 pd = toDouble(p);
      const dvec3 n = toDouble(c.shape.Normal(p));
      lengthError.add(std::abs(glm::length(n) - 1.0));
      EXPECT_LE(std::abs(glm::length(n) - 1.0), kUnitLengthTolerance) << "ray " << i;
      const double step = kStep * c.ref.feature();
      if (edgeDistance(c.ref, pd) < kEdgeClearance * step) continue;
      ++probed;
      const double angle = angleBetween(n, c.ref.normal(pd));
      angleError.add(angle);
      EXPECT_LE(angle, kNormalAngleTolerance) << "ray " << i << " crossing " << k;
      EXPECT_GT(c.ref.phi(pd + step * n), 0.0) << "ray " << i << " crossing " << k;
      EXPECT_LT(c.ref.phi(pd - step * n), 0.0) << "ray " << i << " crossing " << k;
    }
  }
  EXPECT_GT(probed, kRayCount / 4);
  report(TestFixture::label("normal | |n| - 1 |"), lengthError.value, kUnitLengthTolerance);
  report(TestFixture::label("normal angle to reference face normal (rad)"), angleError.value,
         kNormalAngleTolerance);
}

// ---------------------------------------------------------------------------------------------
// 4. Bounds contain every hit and are tight.

constexpr double kBoundsSlackUlps = 16.0;
// The bounds are exact formulas, so surface samples must come within this fraction of each
// half extent (the brief's floor is 1e-2). Grid spacing π/256 in azimuth and 1/256 along each
// generator leaves a shortfall of ~(π/256)²/2 ≈ 8e-5 at worst.
constexpr double kTightness = 1e-3;
constexpr int kAlongSteps = 256;
constexpr int kAzimuthSteps = 512;
constexpr int kTightnessGlyphs = 30;

template <typename F>
void forSurfaceSamples(const RefComet& ref, F&& f) {
  for (int u = 0; u <= kAlongSteps; ++u) {
    for (int v = 0; v < kAzimuthSteps; ++v) {
      f(ref.surfacePoint(double(u) / kAlongSteps, 2.0 * kPi * v / kAzimuthSteps));
    }
  }
}
template <typename F>
void forSurfaceSamples(const RefTwig& ref, F&& f) {
  for (int u = 0; u <= kAlongSteps; ++u) {
    for (int v = 0; v < kAzimuthSteps; ++v) {
      f(ref.surfacePoint(double(u) / kAlongSteps, 2.0 * kPi * v / kAzimuthSteps));
    }
  }
}
template <typename F>
void forSurfaceSamples(const RefArrow& ref, F&& f) {
  for (int part = 0; part < kPartCount; ++part) {
    for (int u = 0; u <= kAlongSteps; u += 16) {  // the extremes are on the rims: u ∈ {0, 1}
      for (int v = 0; v < kAzimuthSteps; ++v) {
        f(ref.surfacePoint(Part(part), double(u) / kAlongSteps, 2.0 * kPi * v / kAzimuthSteps));
      }
    }
  }
}

TYPED_TEST(ShapeProperty, BoundsContainEveryHitAndAreTight) {
  using Traits = TypeParam;
  Rng rng(0x5eed1004);
  Worst overshoot, shortfall;
  for (int i = 0; i < kRayCount; ++i) {
    const auto c = randomCase<Traits>(rng);
    const Bounds3 box = c.shape.Bounds();
    const Ray ray = outsideRay(rng, c.ref);
    const auto got = c.shape.Intersect(ray, 0.0f, kInf);
    const double slack = kBoundsSlackUlps * kFloatEps * floatScale(c.ref, ray) * c.ref.feature();
    for (int k = 0; k < got.count; ++k) {
      const dvec3 p = toDouble(ray.origin + got.t[k] * ray.direction);
      for (int axis = 0; axis < 3; ++axis) {
        const double out = std::max(box.lower[axis] - p[axis], p[axis] - box.upper[axis]);
        overshoot.add(out / slack * kBoundsSlackUlps);
        EXPECT_LE(out, slack) << "ray " << i << " axis " << axis;
      }
    }
  }
  for (int i = 0; i < kTightnessGlyphs; ++i) {
    const auto c = randomCase<Traits>(rng);
    const Bounds3 box = c.shape.Bounds();
    dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    forSurfaceSamples(c.ref, [&](const dvec3& p) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    });
    const double rounding = 4.0 * kFloatEps * (glm::length(c.ref.center) + 2.0 * c.ref.size);
    for (int axis = 0; axis < 3; ++axis) {
      const double half = 0.5 * (box.upper[axis] - box.lower[axis]);
      const double worse = std::max(box.upper[axis] - hi[axis], lo[axis] - box.lower[axis]);
      shortfall.add(worse / half);
      EXPECT_LE(worse, kTightness * half) << "glyph " << i << " axis " << axis;
      EXPECT_LE(hi[axis], box.upper[axis] + rounding) << "glyph " << i << " axis " << axis;
      EXPECT_GE(lo[axis], box.lower[axis] - rounding) << "glyph " << i << " axis " << axis;
    }
  }
  report(TestFixture::label("hit outside bounds, in eps * floatScale * feature"), overshoot.value,
         kBoundsSlackUlps);
  report(TestFixture::label("bounds beyond surface samples / half extent"), shortfall.value,
         kTightness);
}

// ---------------------------------------------------------------------------------------------
// 5. Extreme scales: t against crossings found by bisecting the reference's sign.

// Float is scale-invariant and both shapes solve relative to the glyph, so a well-conditioned
// root (incidence cos ≥ kMinCos) carries a relative error of a few eps/kMinCos ≈ 1e-5.
constexpr double kScaleRelTolerance = 1e-4;
constexpr std::array<double, 4> kSizes = {1e-3, 1.0, 1e3, 1e5};
constexpr double kNearDistance = 4.0;
constexpr double kFarDistance = 4e3;
constexpr int kScaleRays = 4000;
constexpr int kBisections = 80;
// A reported miss at these distances may pass at most this many smallest-lengths deep.
constexpr double kScaleMissDepth = 1e-2;

// The crossing of the reference surface nearest `t`, bracketed within `width`; NaN if the sign
// of phi does not change there.
template <typename Ref>
double bisectCrossing(const Ref& ref, const Ray& ray, double t, double width) {
  double a = t - width, b = t + width;
  const bool insideA = ref.phi(pointAt(ray, a)) < 0.0;
  if ((ref.phi(pointAt(ray, b)) < 0.0) == insideA) return std::nan("");
  for (int k = 0; k < kBisections; ++k) {
    const double m = 0.5 * (a + b);
    ((ref.phi(pointAt(ray, m)) < 0.0) == insideA ? a : b) = m;
  }
  return 0.5 * (a + b);
}

TYPED_TEST(ShapeProperty, RelativeErrorOfTStaysSmallAtEveryScale) {
  using Traits = TypeParam;
  std::uint32_t seed = 0x5eed1100;
  for (double size : kSizes) {
    for (double distance : {kNearDistance, kFarDistance}) {
      Rng rng(seed++);
      Worst rel;
      int compared = 0, missedHits = 0;
      for (int i = 0; i < kScaleRays; ++i) {
        const dvec3 origin = randomInBall(rng) * size;
        const dvec3 centre = origin + randomUnit(rng) * (distance * size);
        const auto c = Traits::random(rng, float(size), toFloat(centre));
        const dvec3 target = middle(c.ref) + randomInBall(rng) * (kAimRadius * size);
        const glm::vec3 o = toFloat(origin);
        const Ray ray{o, toFloat(glm::normalize(target - toDouble(o)))};
        const auto got = c.shape.Intersect(ray, 0.0f, kInf);
        if (got.count == 0) {
          const double tc = glm::dot(middle(c.ref) - toDouble(o), toDouble(ray.direction));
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
      std::snprintf(what, sizeof what, "size %g at %g sizes: rel err of t", size, distance);
      report(TestFixture::label(what), rel.value, kScaleRelTolerance);
      EXPECT_EQ(missedHits, 0) << what;
      EXPECT_GT(compared, kScaleRays / 10) << what;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 6. Comet: the join, convexity, the zero axis.

// Fan across the join plane: rays whose closest approach to the axis lies within kFanReach·R of
// the join, tilted up to kFanTilt out of the plane, passing anywhere up to kFanRadius·R off the
// axis. The reference decides hit/miss by the minimum of phi over kFanSamples points of the
// line; lines whose minimum is within kFanGrazing·R of zero are grazing and not compared.
constexpr int kFanRays = 20000;
constexpr double kFanReach = 0.05;
constexpr double kFanTilt = 0.3;
constexpr double kFanRadius = 1.1;
constexpr int kFanSamples = 4000;
constexpr double kFanGrazing = 1e-3;

TEST(Comet, JoinHasNoCrack) {
  Rng rng(0x5eed1201);
  int disagreements = 0, hits = 0, compared = 0;
  for (int i = 0; i < kFanRays; ++i) {
    const auto c = randomCase<CometShape>(rng);
    const RefComet& ref = c.ref;
    const auto [u, v] = perpendiculars(ref.axis);
    const double azimuth = uniform(rng, 0.0, 2.0 * kPi);
    const dvec3 out = u * std::cos(azimuth) + v * std::sin(azimuth);
    const dvec3 side = glm::cross(ref.axis, out);
    const dvec3 closest = ref.join + ref.axis * (uniform(rng, -kFanReach, kFanReach) * ref.R) +
                          out * (uniform(rng, 0.0, kFanRadius) * ref.R);
    const dvec3 dir = glm::normalize(side + ref.axis * uniform(rng, -kFanTilt, kFanTilt));
    const dvec3 origin = closest - dir * (4.0 * ref.size);
    const Ray ray{toFloat(origin), toFloat(dir)};
    double lowest = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= kFanSamples; ++k) {
      lowest = std::min(lowest, ref.phi(pointAt(ray, 8.0 * ref.size * k / kFanSamples)));
    }
    if (std::abs(lowest) < kFanGrazing * ref.R) continue;
    ++compared;
    const bool want = lowest < 0.0;
    hits += want;
    if (c.shape.IntersectP(ray, 0.0f, kInf) != want) ++disagreements;
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(hits, compared / 2);
  std::printf("[ measured ] comet join fan: %d disagreements of %d compared (%d hits)\n",
              disagreements, compared, hits);
}

// Just either side of the join, kJoinOffset·R along the axis: the normals must agree as the
// surface is C1 there (a C0 join, e.g. a tail of the wrong radius, jumps by tens of degrees).
constexpr double kJoinOffset = 1e-4;
constexpr double kJoinAngleTolerance = 1e-3;

TEST(Comet, NormalIsContinuousAcrossTheJoin) {
  Rng rng(0x5eed1202);
  Worst jump;
  for (int i = 0; i < 2000; ++i) {
    const auto c = randomCase<CometShape>(rng);
    const RefComet& ref = c.ref;
    const auto [u, v] = perpendiculars(ref.axis);
    const double azimuth = uniform(rng, 0.0, 2.0 * kPi);
    const dvec3 out = u * std::cos(azimuth) + v * std::sin(azimuth);
    const double x = kJoinOffset * ref.R;
    const dvec3 head = ref.join + ref.axis * x + out * std::sqrt(ref.R * ref.R - x * x);
    const dvec3 tail =
        ref.join - ref.axis * x + out * (ref.R * std::sqrt(1.0 - (x / ref.L) * (x / ref.L)));
    const double angle = angleBetween(toDouble(c.shape.Normal(toFloat(head))),
                                      toDouble(c.shape.Normal(toFloat(tail))));
    jump.add(angle);
    EXPECT_LT(angle, kJoinAngleTolerance) << "glyph " << i;
  }
  report("comet: normal jump across the join (rad)", jump.value, kJoinAngleTolerance);
}

// Secondary rays from float hit points leave through the outward hemisphere. A convex solid is
// never re-entered; a point that rounded depth δ inside may find its genuine exit within
// δ/cos θ, so with tMin = kSecondaryTMin sizes a re-hit is allowed only where
// cos θ·tMin ≤ kDepthMargin·(δ + noise) and the reference puts the spawn point inside.
constexpr double kSecondaryTMin = 1e-4;
constexpr double kIntersectNoiseUlps = 8.0;
constexpr double kDepthMargin = 2.0;

TEST(Comet, ConvexNoSelfHitsLeavingTheSurface) {
  Rng rng(0x5eed1203);
  int strict = 0, grazing = 0, genuine = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const auto c = randomCase<CometShape>(rng);
    const Ray ray = outsideRay(rng, c.ref);
    const auto got = c.shape.Intersect(ray, 0.0f, kInf);
    const double tMin = kSecondaryTMin * c.ref.size;
    for (int k = 0; k < got.count; ++k) {
      const glm::vec3 p = ray.origin + got.t[k] * ray.direction;
      const dvec3 pd = toDouble(p);
      const dvec3 n = c.ref.normal(pd);
      dvec3 dir = randomUnit(rng);
      if (glm::dot(dir, n) < 0.0) dir = -dir;
      const Ray leaving{p, toFloat(dir)};
      const double cosine = glm::dot(toDouble(leaving.direction), n);
      const double depth = std::max(0.0, -c.ref.phi(pd)) * c.ref.L / c.ref.R;
      const double noise =
          kIntersectNoiseUlps * kFloatEps * (glm::length(pd - c.ref.center) + c.ref.size);
      const auto again = c.shape.Intersect(leaving, static_cast<float>(tMin), kInf);
      if (cosine * tMin > kDepthMargin * (depth + noise)) {
        ++strict;
        EXPECT_EQ(again.count, 0) << "ray " << i << " crossing " << k << " cos " << cosine;
        continue;
      }
      ++grazing;
      if (again.count == 0) continue;
      ++genuine;
      EXPECT_EQ(again.count, 1) << "ray " << i;
      EXPECT_LT(c.ref.phi(pd), 0.0) << "re-hit from a point outside: ray " << i;
    }
  }
  EXPECT_GT(strict, 4 * grazing);
  std::printf("[ measured ] comet: %d strict spawns, %d grazing, %d genuine re-hits\n", strict,
              grazing, genuine);
}

// The documented fallback: a sphere of radius R = size·ratio at the centre. It runs the sphere's
// own code path (the tail is skipped when it is no longer than the head), so t is bit-identical.
constexpr double kSphereMatchUlps = 0.0;

TEST(Comet, ZeroAxisIsSphereOfHeadRadius) {
  Rng rng(0x5eed1204);
  Worst error;
  for (int i = 0; i < kRayCount / 4; ++i) {
    const double size = std::pow(10.0, uniform(rng, -3.0, 5.0));
    const float ratio = float(uniform(rng, 0.15, 1.0));
    const glm::vec3 centre = toFloat(randomInBall(rng) * (kCentreSpread * size));
    const Comet comet(centre, glm::vec3(0.0f), float(size), ratio);
    const float radius = float(size) * ratio;
    const Sphere sphere(centre, radius);
    const Ray ray = outsideRay(rng, RefComet::make(centre, glm::vec3(0.0f), float(size), ratio));
    const auto got = comet.Intersect(ray, 0.0f, kInf);
    const auto want = sphere.Intersect(ray, 0.0f, kInf);
    ASSERT_EQ(got.count, want.count) << "ray " << i;
    for (int k = 0; k < got.count; ++k) {
      const double e = std::abs(double(got.t[k]) - want.t[k]) / (kFloatEps * want.t[k]);
      error.add(e);
      EXPECT_LE(e, kSphereMatchUlps) << "ray " << i;
      const glm::vec3 p = ray.origin + got.t[k] * ray.direction;
      EXPECT_LT(angleBetween(toDouble(comet.Normal(p)), toDouble(sphere.Normal(p))),
                kNormalAngleTolerance);
    }
    const Bounds3 a = comet.Bounds(), b = sphere.Bounds();
    for (int k = 0; k < 3; ++k) {
      EXPECT_FLOAT_EQ(a.lower[k], b.lower[k]);
      EXPECT_FLOAT_EQ(a.upper[k], b.upper[k]);
    }
  }
  report("comet zero axis vs sphere: |dt| in eps * t", error.value, kSphereMatchUlps);
}

TEST(Comet, DegenerateParametersNeverHit) {
  const Ray ray{glm::vec3(0, 0, -5), glm::vec3(0, 0, 1)};
  for (const Comet& c : {Comet(glm::vec3(0), glm::vec3(0, 0, 1), 0.0f, 0.35f),
                         Comet(glm::vec3(0), glm::vec3(0, 0, 1), 1.0f, 0.0f),
                         Comet(glm::vec3(0), glm::vec3(0, 0, 1), -1.0f, 0.35f)}) {
    EXPECT_EQ(c.Intersect(ray, -kInf, kInf).count, 0);
  }
}

// ---------------------------------------------------------------------------------------------
// 7. Arrow: closed, every part hit, the two base placements, the zero axis.

// Each part must take at least this share of the crossings of random rays, or a part's test
// could be dead code and the toggle test would not notice.
constexpr double kMinPartShare = 0.01;

TEST(Arrow, ClosedAndEveryPartIsHit) {
  Rng rng(0x5eed1301);
  std::array<int, kPartCount> perPart{};
  int total = 0, fourCrossings = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const auto c = randomCase<ArrowShape>(rng);
    const Ray ray = outsideRay(rng, c.ref);
    const auto got = c.shape.Intersect(ray, 0.0f, kInf);
    EXPECT_EQ(got.count % 2, 0) << "ray " << i;
    fourCrossings += got.count == 4;
    for (int k = 0; k < got.count; ++k) {
      const dvec3 p = pointAt(ray, got.t[k]);
      const Part part = c.ref.part(p);
      ++perPart[int(part)];
      ++total;
      // The shape's own part identification agrees away from the rims.
      if (c.ref.edgeDistance(p) > kEdgeClearance * kStep * c.ref.feature()) {
        EXPECT_EQ(int(c.shape.PartAt(toFloat(p))), int(part)) << "ray " << i;
      }
    }
  }
  for (int part = 0; part < kPartCount; ++part) {
    std::printf("[ measured ] arrow: %-9s %6d of %d crossings\n", kPartNames[part], perPart[part],
                total);
    EXPECT_GT(perPart[part], kMinPartShare * total) << kPartNames[part];
  }
  EXPECT_GT(fourCrossings, 0);
  std::printf("[ measured ] arrow: %d rays with four crossings\n", fourCrossings);
}

// AtCentre at c equals Centred at c + s·a; the two differ only by float rounding of the shifted
// centre, a few ulps of |c| + s, which moves t by as much.
constexpr double kShiftUlps = 8.0;

TEST(Arrow, AtCentreIsCentredShiftedBySizeAlongAxis) {
  Rng rng(0x5eed1302);
  Worst error;
  int compared = 0;
  for (int i = 0; i < kRayCount / 2; ++i) {
    const double size = std::pow(10.0, uniform(rng, -2.0, 2.0));
    const glm::vec3 centre = toFloat(randomInBall(rng) * (kCentreSpread * size));
    const glm::vec3 axis = toFloat(randomUnit(rng));
    const float s = float(size);
    const Arrow atCentre(centre, axis, s, 0.12f, 0.6f, 0.3f, ArrowBase::AtCentre);
    const Arrow centred(centre + s * axis, axis, s, 0.12f, 0.6f, 0.3f);
    const RefArrow ref = RefArrow::make(centre, axis, s, 0.12f, 0.6f, 0.3f, ArrowBase::AtCentre);
    const Ray ray = outsideRay(rng, ref);
    const auto a = atCentre.Intersect(ray, 0.0f, kInf);
    const auto b = centred.Intersect(ray, 0.0f, kInf);
    if (!wellConditioned(ref, ray, a)) continue;
    ++compared;
    ASSERT_EQ(a.count, b.count) << "ray " << i;
    const double unit = kFloatEps * (glm::length(toDouble(centre)) + size) / kMinCos;
    for (int k = 0; k < a.count; ++k) {
      const double e = std::abs(double(a.t[k]) - b.t[k]) / unit;
      error.add(e);
      EXPECT_LE(e, kShiftUlps) << "ray " << i;
    }
    const Bounds3 ba = atCentre.Bounds(), bb = centred.Bounds();
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(ba.lower[k], bb.lower[k], kShiftUlps * unit * kMinCos);
      EXPECT_NEAR(ba.upper[k], bb.upper[k], kShiftUlps * unit * kMinCos);
    }
    // And AtCentre really starts at the centre: the base disc's middle is c.
    EXPECT_EQ(int(atCentre.PartAt(centre)), int(Arrow::Part::BaseDisc));
  }
  EXPECT_GT(compared, kRayCount / 4);
  report("arrow AtCentre vs shifted Centred: |dt| in eps*(|c|+s)/cos", error.value, kShiftUlps);
}

TEST(Arrow, ZeroAxisNeverHitsAndHasPointBounds) {
  Rng rng(0x5eed1303);
  for (int i = 0; i < 1000; ++i) {
    const glm::vec3 centre = toFloat(randomInBall(rng) * kCentreSpread);
    const Arrow arrow(centre, glm::vec3(0.0f), 1.0f, 0.12f, 0.6f, 0.3f);
    const Ray ray{toFloat(toDouble(centre) + randomInBall(rng)), toFloat(randomUnit(rng))};
    EXPECT_EQ(arrow.Intersect(ray, -kInf, kInf).count, 0);
    EXPECT_FALSE(arrow.IntersectP(ray, -kInf, kInf));
    const Bounds3 box = arrow.Bounds();
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(box.lower[k], centre[k]);
      EXPECT_EQ(box.upper[k], centre[k]);
    }
  }
}

// Secondary rays from the arrow's own surface, as the adapter traces them: IntersectFromSurface
// must find every crossing Intersect finds past the spawn point's rounding, bit for bit, for
// rays in any direction from hit points and from surface samples (rims and the shaft–annulus
// corner included). It may drop only what no surface explains: the exit, just past tMin, of a
// start that rounded inside a piece the ray leaves (outward by the reference normal, within
// kDepthMargin·(depth + noise)/cos of the start), which Intersect reports.
constexpr double kSpawnToleranceUlps = 64.0;  // the adapter's kSelfHitUlps
// A dropped crossing is Intersect's rounding if the reference has the ray outside at this many
// points up to this multiple of its distance.
constexpr int kSpuriousSamples = 64;
constexpr double kSpuriousReach = 1.5;

TEST(Arrow, IntersectFromSurfaceFindsWhatIntersectFinds) {
  Rng rng(0x5eed1305);
  int compared = 0, reHits = 0, dropped = 0, spurious = 0, rimStarts = 0;
  const auto check = [&](const ArrowShape::Case& c, const glm::vec3& p, int i) {
    const dvec3 pd = toDouble(p);
    const dvec3 n = c.ref.normal(pd);
    dvec3 dir = randomUnit(rng);
    if (uniform(rng, 0.0, 1.0) < 0.75 && glm::dot(dir, n) < 0.0) dir = -dir;  // mostly leaving
    const Ray leaving{p, toFloat(dir)};
    const glm::vec3 o = glm::abs(p);
    const float tolerance = float(kSecondaryTMin * c.ref.size +
                                  kSpawnToleranceUlps * kFloatEps * std::max({o.x, o.y, o.z}));
    const auto all = c.shape.Intersect(leaving, tolerance, kInf);
    const auto got = c.shape.IntersectFromSurface(leaving, tolerance, kInf, tolerance);
    ++compared;
    rimStarts += c.ref.edgeDistance(pd) < 1e-3 * c.ref.feature();
    reHits += got.count > 0;
    // `got` must be `all` with at most its first crossing dropped, and only a rounding exit.
    const int skip = all.count - got.count;
    ASSERT_TRUE(skip == 0 || skip == 1) << "ray " << i << ": " << all.count << " vs " << got.count;
    for (int k = 0; k < got.count; ++k) {
      EXPECT_EQ(got.t[k], all.t[k + skip]) << "ray " << i << " crossing " << k;
    }
    if (skip == 0) return;
    ++dropped;
    // Either the reference has the ray outside all the way past the dropped crossing, which was
    // then Intersect's own rounding (a line through the apex region is ill-conditioned) ...
    const dvec3 along = toDouble(leaving.direction);
    const double tDrop = all.t[0];
    bool outside = true;
    for (int k = 1; k <= kSpuriousSamples && outside; ++k) {
      const double t = tolerance + (kSpuriousReach * tDrop - tolerance) * k / kSpuriousSamples;
      outside = c.ref.phi(pd + t * along) > 0.0;
    }
    if (outside) {
      ++spurious;
      return;
    }
    // ... or it is the exit of a start that rounded inside a piece the ray leaves.
    const double cosine = glm::dot(along, n);
    const double depth = std::max(0.0, -c.ref.phi(pd));
    const double noise =
        kIntersectNoiseUlps * kFloatEps * (glm::length(pd - c.ref.center) + c.ref.size);
    EXPECT_GT(cosine, 0.0) << "dropped a crossing of an entering ray " << i;
    EXPECT_LT(c.ref.phi(pd), 0.0) << "dropped a crossing from a start outside, ray " << i;
    EXPECT_LE(tDrop * cosine, kDepthMargin * (depth + noise))
        << "dropped a genuine crossing, ray " << i << " t " << tDrop;
  };
  for (int i = 0; i < kRayCount; ++i) {
    const auto c = randomCase<ArrowShape>(rng);
    const Ray ray = outsideRay(rng, c.ref);
    const auto hits = c.shape.Intersect(ray, 0.0f, kInf);
    for (int k = 0; k < hits.count; ++k) check(c, ray.origin + hits.t[k] * ray.direction, i);
    // A surface sample, a quarter of them on a rim or at the corner (u = 0 or 1).
    const auto part = static_cast<Part>(i % kPartCount);
    const double u = i % 4 == 0 ? double(i / 4 % 2) : uniform(rng, 0.0, 1.0);
    check(c, toFloat(c.ref.surfacePoint(part, u, uniform(rng, 0.0, 2.0 * kPi))), i);
  }
  EXPECT_GT(reHits, compared / 100) << "the head never shadowed the shaft: re-hits lost";
  EXPECT_GT(rimStarts, compared / 20);
  std::printf(
      "[ measured ] arrow: %d spawned rays, %d re-hits, %d from rims; dropped %d "
      "crossings, %d of them Intersect's rounding\n",
      compared, reHits, rimStarts, dropped, spurious);
}

// The axial texture direction: unit, v·d = the position along the arrow (−1 at the base disc,
// +1 at the apex), and the azimuth of the point about the axis; on the axis, the nearer pole.
// Float rounding of the point relative to the centre, per unit of float scale: a few eps for
// length and position, more for the azimuth, which is ill-conditioned near the apex (a point
// 1e-3 smallest lengths off the axis is the closest compared).
constexpr double kTextureDirectionTolerance = 1e-6;
constexpr double kAzimuthTolerance = 1e-4;
constexpr double kAxisClearance = 1e-3;  // smallest lengths off the axis, for the azimuth
constexpr double kPoleClearance = 1e-3;  // |d across the axis|, for the azimuth

TEST(Arrow, TextureDirectionIsTheAxialProjection) {
  Rng rng(0x5eed1306);
  Worst unit, along, azimuth;
  for (int i = 0; i < kRayCount / 4; ++i) {
    const auto c = randomCase<ArrowShape>(rng);
    const auto part = static_cast<Part>(i % kPartCount);
    const dvec3 p = c.ref.surfacePoint(part, uniform(rng, 0.0, 1.0), uniform(rng, 0.0, 2.0 * kPi));
    const dvec3 d = toDouble(c.shape.TextureDirection(toFloat(p)));
    const dvec3 rel = p - middle(c.ref);
    const double x = glm::dot(rel, c.ref.axis);
    const dvec3 across = rel - x * c.ref.axis;
    const double scale = 1.0 + glm::length(c.ref.center) / c.ref.feature();
    const double tol = kTextureDirectionTolerance * scale;
    unit.add(std::abs(glm::length(d) - 1.0));
    EXPECT_NEAR(glm::length(d), 1.0, kTextureDirectionTolerance);
    const double t = std::clamp(x / c.ref.size, -1.0, 1.0);
    along.add(std::abs(glm::dot(d, c.ref.axis) - t) / scale);
    EXPECT_NEAR(glm::dot(d, c.ref.axis), t, tol) << "part " << kPartNames[int(part)];
    const dvec3 dAcross = d - glm::dot(d, c.ref.axis) * c.ref.axis;
    if (glm::length(across) > kAxisClearance * c.ref.feature() &&
        glm::length(dAcross) > kPoleClearance) {
      const double angle = angleBetween(dAcross, across);
      azimuth.add(angle / scale);
      EXPECT_LT(angle, kAzimuthTolerance * scale) << "part " << kPartNames[int(part)];
    }
  }
  report("arrow: |d| - 1", unit.value, kTextureDirectionTolerance);
  report("arrow: v.d vs the position along the arrow, per float scale", along.value,
         kTextureDirectionTolerance);
  report("arrow: azimuth of d vs the point's (rad), per float scale", azimuth.value,
         kAzimuthTolerance);
  // The poles: the base disc's centre and the apex.
  const Arrow arrow(glm::vec3(3, -2, 1), glm::vec3(0, 0, 1), 2.0f, 0.12f, 0.6f, 0.3f);
  EXPECT_EQ(arrow.TextureDirection(glm::vec3(3, -2, -1)), glm::vec3(0, 0, -1));
  EXPECT_EQ(arrow.TextureDirection(glm::vec3(3, -2, 3)), glm::vec3(0, 0, 1));
}

// BoundingRadius holds every surface point of the arrow, both base placements, from the
// parameters alone; the relative rounding of the reference's points, a few eps, is the slack.
constexpr double kBoundingTolerance = 1e-6;

TEST(Arrow, BoundingRadiusHoldsTheWholeArrow) {
  Rng rng(0x5eed1307);
  Worst fill;
  for (int i = 0; i < kRayCount / 4; ++i) {
    const double size = std::pow(10.0, uniform(rng, -2.0, 2.0));
    const auto c = ArrowShape::random(rng, float(size), glm::vec3(0.0f));
    const bool centred = glm::length(c.ref.base - c.ref.center) > 0.5 * c.ref.size;
    const double bound =
        Arrow::BoundingRadius(float(size), float(c.ref.rs / size), float(c.ref.rh / size),
                              centred ? ArrowBase::Centred : ArrowBase::AtCentre);
    const auto part = static_cast<Part>(i % kPartCount);
    const dvec3 p = c.ref.surfacePoint(part, uniform(rng, 0.0, 1.0), uniform(rng, 0.0, 2.0 * kPi));
    const double distance = glm::length(p - c.ref.center);
    fill.add(distance / bound);
    EXPECT_LE(distance, bound * (1.0 + kBoundingTolerance)) << "part " << kPartNames[int(part)];
  }
  std::printf("[ measured ] arrow: farthest surface sample at %.4f of BoundingRadius\n",
              fill.value);
}

// Along the axis the arrow is a known stack: base disc at 0, apex at 2s.
TEST(Arrow, AxialRayHitsBaseAndApex) {
  const float s = 2.0f;
  const Arrow arrow(glm::vec3(0), glm::vec3(0, 0, 1), s, 0.12f, 0.6f, 0.3f);
  const auto got = arrow.Intersect({glm::vec3(0, 0, -10), glm::vec3(0, 0, 1)}, 0.0f, kInf);
  ASSERT_EQ(got.count, 2);
  EXPECT_FLOAT_EQ(got.t[0], 10.0f - s);
  EXPECT_FLOAT_EQ(got.t[1], 10.0f + s);
  // Parallel to the axis between shaft and head radius: enters at the annulus, leaves the cone.
  const float r = 0.2f * s;  // between 0.12·s and 0.3·s
  const auto side = arrow.Intersect({glm::vec3(r, 0, -10), glm::vec3(0, 0, 1)}, 0.0f, kInf);
  ASSERT_EQ(side.count, 2);
  const float join = 2.0f * s - 0.6f * s;
  EXPECT_FLOAT_EQ(side.t[0], 10.0f - s + join);
  EXPECT_NEAR(side.t[1], 10.0f + s - 0.6f * s * r / (0.3f * s), 1e-5f);
}

// ---------------------------------------------------------------------------------------------
// 8. Twig: convex, the ball it degenerates to, its texture direction.

// As for the comet, except that a grazing re-hit may also start within the intersector's own
// noise outside the surface: the cylinder's chord is found from the line's distance to the
// axis, which carries that much rounding, so a line that close may show a sliver of chord.

TEST(Twig, ConvexNoSelfHitsLeavingTheSurface) {
  Rng rng(0x5eed1401);
  int strict = 0, grazing = 0, genuine = 0;
  for (int i = 0; i < kRayCount; ++i) {
    const auto c = randomCase<TwigShape>(rng);
    const Ray ray = outsideRay(rng, c.ref);
    const auto got = c.shape.Intersect(ray, 0.0f, kInf);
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
          kIntersectNoiseUlps * kFloatEps * (glm::length(pd - middle(c.ref)) + c.ref.size);
      const auto again = c.shape.Intersect(leaving, static_cast<float>(tMin), kInf);
      if (cosine * tMin > kDepthMargin * (depth + noise)) {
        ++strict;
        EXPECT_EQ(again.count, 0) << "ray " << i << " crossing " << k << " cos " << cosine;
        continue;
      }
      ++grazing;
      if (again.count == 0) continue;
      ++genuine;
      EXPECT_EQ(again.count, 1) << "ray " << i;
      EXPECT_LT(c.ref.phi(pd), noise) << "re-hit from a point outside: ray " << i;
    }
  }
  EXPECT_GT(strict, 4 * grazing);
  std::printf("[ measured ] twig: %d strict spawns, %d grazing, %d genuine re-hits\n", strict,
              grazing, genuine);
}

// A zero vector, or a zero length, leaves the ball of the tube's radius at the data point: the
// same crossings as the Sphere, to the rounding of the two forms (a few ulps of floatScale per
// unit of the discriminant's conditioning, as for RatioOneMatchesSphere in test_geometry).
constexpr double kBallMatchUlps = 16.0;

TEST(Twig, ZeroVectorIsABallAtTheDataPoint) {
  Rng rng(0x5eed1402);
  Worst error;
  int compared = 0;
  for (int i = 0; i < kRayCount / 4; ++i) {
    const double size = std::pow(10.0, uniform(rng, -2.0, 2.0));
    const glm::vec3 centre = toFloat(randomInBall(rng) * (kCentreSpread * size));
    const float radius = float(size * uniform(rng, 0.1, 0.3));
    const Twig twig = i % 2 ? Twig(centre, glm::vec3(0.0f), float(size), radius)
                            : Twig(centre, toFloat(randomUnit(rng)), 0.0f, radius);
    const Sphere ball(centre, radius);
    const RefTwig ref = RefTwig::make(centre, glm::vec3(0, 0, 1), 0.0f, radius);
    const Ray ray = outsideRay(rng, ref);
    const auto a = twig.Intersect(ray, 0.0f, kInf);
    const auto b = ball.Intersect(ray, 0.0f, kInf);
    if (!wellConditioned(ref, ray, b)) continue;
    ++compared;
    ASSERT_EQ(a.count, b.count) << "ray " << i;
    const double unit = kFloatEps * floatScale(ref, ray) * radius / kMinCos;
    for (int k = 0; k < a.count; ++k) {
      const double e = std::abs(double(a.t[k]) - b.t[k]) / unit;
      error.add(e);
      EXPECT_LE(e, kBallMatchUlps) << "ray " << i;
    }
  }
  EXPECT_GT(compared, kRayCount / 16);
  report("twig of no length vs Sphere: |dt| in eps*floatScale*radius/cos", error.value,
         kBallMatchUlps);
}

// The axial texture direction: unit, v·d = the position along the whole tube over half its
// extent (−1 at the tip of the tail's round end, +1 at the head's), the point's own azimuth.
TEST(Twig, TextureDirectionIsTheAxialProjection) {
  Rng rng(0x5eed1403);
  Worst unit, along, azimuth;
  for (int i = 0; i < kRayCount / 4; ++i) {
    const auto c = randomCase<TwigShape>(rng);
    const dvec3 p = c.ref.surfacePoint(uniform(rng, 0.0, 1.0), uniform(rng, 0.0, 2.0 * kPi));
    const dvec3 d = toDouble(c.shape.TextureDirection(toFloat(p)));
    const dvec3 rel = p - middle(c.ref);
    const double x = glm::dot(rel, c.ref.axis);
    const dvec3 across = rel - x * c.ref.axis;
    const double scale = 1.0 + glm::length(c.ref.center) / c.ref.feature();
    unit.add(std::abs(glm::length(d) - 1.0));
    EXPECT_NEAR(glm::length(d), 1.0, kTextureDirectionTolerance);
    const double t = std::clamp(x / c.ref.size, -1.0, 1.0);
    along.add(std::abs(glm::dot(d, c.ref.axis) - t) / scale);
    EXPECT_NEAR(glm::dot(d, c.ref.axis), t, kTextureDirectionTolerance * scale) << "ray " << i;
    const dvec3 dAcross = d - glm::dot(d, c.ref.axis) * c.ref.axis;
    if (glm::length(across) > kAxisClearance * c.ref.feature() &&
        glm::length(dAcross) > kPoleClearance) {
      const double angle = angleBetween(dAcross, across);
      azimuth.add(angle / scale);
      EXPECT_LT(angle, kAzimuthTolerance * scale) << "ray " << i;
    }
  }
  report("twig: |d| - 1", unit.value, kTextureDirectionTolerance);
  report("twig: v.d vs the position along the tube, per float scale", along.value,
         kTextureDirectionTolerance);
  report("twig: azimuth of d vs the point's (rad), per float scale", azimuth.value,
         kAzimuthTolerance);
  // The tips of the round ends are the poles.
  const Twig twig(glm::vec3(1, 2, 3), glm::vec3(0, 0, -1), 4.0f, 0.5f);
  EXPECT_EQ(twig.TextureDirection(glm::vec3(1, 2, -1.5f)), glm::vec3(0, 0, -1));
  EXPECT_EQ(twig.TextureDirection(glm::vec3(1, 2, 3.5f)), glm::vec3(0, 0, 1));
}

}  // namespace
}  // namespace gt::geometry
