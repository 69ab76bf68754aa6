// Tests for the visibility functions of thesis §2.5.2–§2.5.4, colour jitter (§3.4) and the
// derived fields of §1.2.4 (scene/visibility_functions.h, scene/derived_fields.h). References
// are computed independently of the implementation: Bézier curves from the explicit Bernstein
// sum inverted by plain bisection, the thesis's equations written out literally, and derivatives
// of analytic fields by hand.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vector_relational.hpp>

#include "scene/derived_fields.h"
#include "scene/glyph_builder.h"
#include "scene/vector_field.h"
#include "scene/visibility_functions.h"

namespace gt::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// ============================================================================================
// §2.5.2 Bézier

BezierParams curve(std::vector<glm::dvec2> points) {
  BezierParams p;
  p.points = std::move(points);
  return p;
}

long double binomial(int n, int k) {
  long double r = 1.0L;
  for (int i = 1; i <= k; ++i) r = r * static_cast<long double>(n - k + i) / i;
  return r;
}

// B(t) = Σ C(n, i) (1 − t)^(n−i) t^i P_i, literally.
glm::dvec2 bernstein(const std::vector<glm::dvec2>& p, long double t) {
  const int n = static_cast<int>(p.size()) - 1;
  std::vector<long double> tPow(p.size(), 1.0L);  // t^i
  std::vector<long double> sPow(p.size(), 1.0L);  // (1 − t)^i
  for (int i = 1; i <= n; ++i) {
    tPow[i] = tPow[i - 1] * t;
    sPow[i] = sPow[i - 1] * (1.0L - t);
  }
  long double x = 0.0L;
  long double y = 0.0L;
  for (int i = 0; i <= n; ++i) {
    const long double b = binomial(n, i) * sPow[n - i] * tPow[i];
    x += b * p[i].x;
    y += b * p[i].y;
  }
  return {static_cast<double>(x), static_cast<double>(y)};
}

// y where x(t) = x, by bisection of the Bernstein form (x(t) is increasing); 70 halvings reach
// long double's 64-bit precision.
double referenceBezier(const std::vector<glm::dvec2>& p, double x) {
  long double lo = 0.0L;
  long double hi = 1.0L;
  for (int i = 0; i < 70; ++i) {
    const long double mid = 0.5L * (lo + hi);
    (bernstein(p, mid).x < x ? lo : hi) = mid;
  }
  return bernstein(p, 0.5L * (lo + hi)).y;
}

// Valid curves of every degree, including flat stretches and vertical tangents (repeated x).
std::vector<std::vector<glm::dvec2>> sampleCurves() {
  std::vector<std::vector<glm::dvec2>> curves = {
      {{0, 0}, {1, 1}},
      {{0, 1}, {1, 0}},
      {{0, 0}, {0.5, 0.1}, {1, 1}},
      {{0, 0}, {0.4, 0.05}, {0.7, 0.9}, {1, 1}},
      {{0, 0}, {0, 1}, {1, 1}},                  // x = t²: vertical tangent at 0
      {{0, 0}, {1, 0}, {1, 1}},                  // vertical tangent at 1
      {{0, 0.2}, {0, 0.9}, {0, 0.1}, {1, 0.5}},  // x = t³, y wiggles
      {{0, 0}, {0.3, 0.3}, {0.3, 0.3}, {0.3, 0.9}, {1, 1}},
      {{0, 0}, {0.1, 1}, {0.2, 0}, {0.5, 1}, {0.6, 0}, {0.9, 1}, {1, 0}},
  };
  std::mt19937 rng(20240601);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 2; n <= static_cast<int>(kBezierMaxPoints); ++n) {
    for (int rep = 0; rep < 4; ++rep) {
      std::vector<double> xs(static_cast<std::size_t>(n));
      xs.front() = 0.0;
      xs.back() = 1.0;
      for (int i = 1; i < n - 1; ++i) xs[static_cast<std::size_t>(i)] = u(rng);
      std::sort(xs.begin(), xs.end());
      std::vector<glm::dvec2> pts;
      for (double x : xs) pts.push_back({x, u(rng)});
      curves.push_back(pts);
    }
  }
  return curves;
}

TEST(Bezier, ValidatorAcceptsMonotoneCurvesInTheUnitSquare) {
  EXPECT_EQ(validateBezier(BezierParams{}), "");
  for (const auto& c : sampleCurves()) EXPECT_EQ(validateBezier(curve(c)), "");
}

TEST(Bezier, ValidatorRejectsBadControlPoints) {
  struct Case {
    std::vector<glm::dvec2> points;
    std::string mention;  // a word the message must hold
  };
  const std::vector<Case> cases = {
      {{}, "got 0"},
      {{{0, 0}}, "got 1"},
      {std::vector<glm::dvec2>(9, glm::dvec2(0.5)), "got 9"},
      {{{0, 0}, {0.5, std::nan("")}, {1, 1}}, "control point 2 is not finite"},
      {{{0, 0}, {0.5, 1.2}, {1, 1}}, "unit square"},
      {{{0, -0.1}, {1, 1}}, "unit square"},
      {{{0, 0}, {1.5, 0.5}, {1, 1}}, "unit square"},
      {{{0.1, 0}, {1, 1}}, "x = 0"},
      {{{0, 0}, {0.9, 1}}, "x = 1"},
      {{{0, 0}, {0.6, 0.5}, {0.4, 0.5}, {1, 1}}, "control point 3"},  // doubles back
      {{{0, 0}, {1, 0.5}, {0.9, 0.6}, {1, 1}}, "must not decrease"},
  };
  for (const Case& c : cases) {
    const std::string message = validateBezier(curve(c.points));
    EXPECT_NE(message.find(c.mention), std::string::npos)
        << "message '" << message << "' lacks '" << c.mention << "'";
  }
}

TEST(Bezier, PassesThroughItsEndPointsAndClampsOutsideThem) {
  for (const auto& c : sampleCurves()) {
    const BezierParams p = curve(c);
    EXPECT_FLOAT_EQ(bezierVisibility(0.0, p), static_cast<float>(c.front().y));
    EXPECT_FLOAT_EQ(bezierVisibility(1.0, p), static_cast<float>(c.back().y));
    EXPECT_FLOAT_EQ(bezierVisibility(-3.0, p), static_cast<float>(c.front().y));
    EXPECT_FLOAT_EQ(bezierVisibility(7.0, p), static_cast<float>(c.back().y));
    EXPECT_FLOAT_EQ(bezierVisibility(std::numeric_limits<double>::infinity(), p),
                    static_cast<float>(c.back().y));
    EXPECT_EQ(bezierVisibility(std::nan(""), p), 0.0f);
  }
}

TEST(Bezier, CollinearControlPointsGiveAStraightLine) {
  // On y = 0.2 + 0.6 x, unevenly spaced (so x(t) is far from linear in t).
  std::vector<glm::dvec2> pts;
  for (double x : {0.0, 0.02, 0.03, 0.6, 0.61, 0.95, 1.0}) pts.push_back({x, 0.2 + 0.6 * x});
  ASSERT_EQ(validateBezier(curve(pts)), "");
  for (int i = 0; i <= 1000; ++i) {
    const double x = i / 1000.0;
    EXPECT_NEAR(bezierVisibility(x, curve(pts)), 0.2 + 0.6 * x, 1e-6) << "x = " << x;
  }
  // The default is the identity.
  for (double x : {0.0, 0.125, 0.3, 0.77, 1.0}) EXPECT_NEAR(bezierVisibility(x), x, 1e-7);
}

TEST(Bezier, MatchesTheBernsteinFormInvertedByBisection) {
  for (const auto& c : sampleCurves()) {
    for (int i = 0; i <= 200; ++i) {
      const double x = i / 200.0;
      EXPECT_NEAR(bezierVisibility(x, curve(c)), referenceBezier(c, x), 2e-6)
          << "curve of " << c.size() << " points, x = " << x;
    }
  }
}

TEST(Bezier, DegreeOneIsLinearInterpolation) {
  const BezierParams p = curve({{0, 0.9}, {1, 0.3}});
  for (double x : {0.0, 0.1, 0.25, 0.5, 0.8, 1.0}) {
    EXPECT_NEAR(bezierVisibility(x, p), 0.9 + (0.3 - 0.9) * x, 1e-7);
  }
}

TEST(Bezier, NonDecreasingYGivesANonDecreasingVisibility) {
  const BezierParams p = curve({{0, 0}, {0.1, 0.6}, {0.2, 0.6}, {0.9, 0.65}, {1, 1}});
  float last = -1.0f;
  for (int i = 0; i <= 4000; ++i) {
    const float v = bezierVisibility(i / 4000.0, p);
    EXPECT_GE(v, last - 1e-7f) << i;
    last = v;
  }
}

// ============================================================================================
// §2.5.3 Linear history

// The thesis's equations, one by one: t_1 two steps back at x = 0, t_0 one back at x = 1.
double thesisLinearHistory(double t1, double t0, double t2, double p, double s, double c) {
  const double m = (t1 - t0) / (0.0 - 1.0);
  const double b = t1;
  const double predicted = m * 2.0 + b;
  const double d = t2 - predicted;
  const double r = std::pow(std::abs(d), p) * s + c;
  return std::clamp(r, 0.0, 1.0);
}

TEST(LinearHistory, PredictionIsTheLineThroughTheTwoPriorTimesteps) {
  EXPECT_EQ(linearHistoryPrediction(1.0, 2.0), 3.0);
  EXPECT_EQ(linearHistoryPrediction(0.5, 0.25), 0.0);
  EXPECT_EQ(linearHistoryPrediction(0.3, 0.3), 0.3);
}

TEST(LinearHistory, ALinearRampGivesZero) {
  const std::vector<LinearHistoryParams> params = {{}, {2.0, 5.0, 0.0}, {0.5, 40.0, 0.0}};
  for (const LinearHistoryParams& p : params) {
    // Dyadic values: the prediction is exact, so the result is exactly 0.
    EXPECT_EQ(linearHistoryVisibility(0.25, 0.375, 0.5, p), 0.0f);
    EXPECT_EQ(linearHistoryVisibility(0.75, 0.5, 0.25, p), 0.0f);
    EXPECT_EQ(linearHistoryVisibility(0.5, 0.5, 0.5, p), 0.0f);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = u(rng);
    const double slope = u(rng) - 0.5;
    EXPECT_NEAR(linearHistoryVisibility(a, a + slope, a + 2.0 * slope), 0.0, 1e-12);
  }
}

TEST(LinearHistory, AKinkIsVisible) {
  // Rising, then flat: predicted 0.3, observed 0.2.
  EXPECT_NEAR(linearHistoryVisibility(0.1, 0.2, 0.2), 0.1, 1e-7);
  EXPECT_NEAR(linearHistoryVisibility(0.1, 0.2, 0.2, {1.0, 3.0, 0.0}), 0.3, 1e-7);
  // Falling, then rising again (a reflection): |d| = 0.4.
  EXPECT_NEAR(linearHistoryVisibility(0.5, 0.3, 0.5, {2.0, 5.0, 0.0}), 5.0 * 0.16, 1e-6);
}

TEST(LinearHistory, MatchesTheThesisFormulaAtChosenPoints) {
  const std::array<double, 6> values = {0.0, 0.05, 0.2, 0.5, 0.9, 1.0};
  const std::vector<LinearHistoryParams> params = {
      {}, {2.0, 4.0, 0.0}, {0.5, 1.0, 0.1}, {1.5, 10.0, -0.2}, {3.0, 100.0, 0.05}};
  for (const LinearHistoryParams& p : params) {
    for (double t1 : values) {
      for (double t0 : values) {
        for (double t2 : values) {
          EXPECT_NEAR(linearHistoryVisibility(t1, t0, t2, p),
                      thesisLinearHistory(t1, t0, t2, p.p, p.s, p.c), 1e-6)
              << "t1=" << t1 << " t0=" << t0 << " t2=" << t2 << " p=" << p.p << " s=" << p.s
              << " c=" << p.c;
        }
      }
    }
  }
}

TEST(LinearHistory, OffsetAndClamping) {
  // Missing history (all three equal) gives c.
  EXPECT_NEAR(linearHistoryVisibility(0.4, 0.4, 0.4, {1.0, 1.0, 0.25}), 0.25, 1e-7);
  // Negative c hides small surprises, big ones still show.
  EXPECT_EQ(linearHistoryVisibility(0.1, 0.2, 0.25, {1.0, 1.0, -0.1}), 0.0f);
  EXPECT_NEAR(linearHistoryVisibility(0.1, 0.2, 0.8, {1.0, 1.0, -0.1}), 0.4, 1e-6);
  // Large gains saturate at 1.
  EXPECT_EQ(linearHistoryVisibility(0.0, 0.0, 0.9, {1.0, 100.0, 0.0}), 1.0f);
  // A negative d with fractional p uses |d|^p, not NaN.
  EXPECT_NEAR(linearHistoryVisibility(0.0, 0.5, 0.75, {0.5, 1.0, 0.0}), std::sqrt(0.25), 1e-7);
}

TEST(LinearHistory, NonFiniteInputHidesTheGlyph) {
  EXPECT_EQ(linearHistoryVisibility(std::nan(""), 0.2, 0.3), 0.0f);
  EXPECT_EQ(linearHistoryVisibility(0.1, 0.2, std::nan("")), 0.0f);
  // ∞ · 0 is NaN: hidden, not c.
  EXPECT_EQ(
      linearHistoryVisibility(0.1, 0.2, std::numeric_limits<double>::infinity(), {1.0, 0.0, 0.5}),
      0.0f);
}

TEST(LinearHistory, ValidatorChecksPSAndC) {
  EXPECT_EQ(validateLinearHistory({}), "");
  EXPECT_EQ(validateLinearHistory({0.25, 0.0, -1.0}), "");
  for (const LinearHistoryParams& bad :
       std::vector<LinearHistoryParams>{{0.0, 1.0, 0.0},
                                        {-1.0, 1.0, 0.0},
                                        {std::nan(""), 1.0, 0.0},
                                        {1.0, -0.5, 0.0},
                                        {1.0, std::numeric_limits<double>::infinity(), 0.0},
                                        {1.0, 1.0, std::nan("")}}) {
    EXPECT_NE(validateLinearHistory(bad), "") << bad.p << " " << bad.s << " " << bad.c;
  }
}

// ============================================================================================
// §2.5.4 Orientation difference

const OrientationDifferenceParams kSpherical{OrientationMetric::Spherical};
const OrientationDifferenceParams kAngle{OrientationMetric::Angle};

// The thesis's conversion, with arctan(y/x) put in its quadrant by hand.
void thesisAngles(const glm::dvec3& v, double& phi, double& theta) {
  const double r = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  phi = std::acos(v.z / r);
  if (v.x == 0.0) {
    theta = v.y > 0.0 ? kPi / 2 : (v.y < 0.0 ? -kPi / 2 : 0.0);
  } else {
    theta = std::atan(v.y / v.x);
    if (v.x < 0.0) theta += v.y >= 0.0 ? kPi : -kPi;
  }
}

double thesisOrientation(const glm::dvec3& previous, const glm::dvec3& current) {
  double phiP, thetaP, phi, theta;
  thesisAngles(previous, phiP, thetaP);
  thesisAngles(current, phi, theta);
  double dTheta = theta - thetaP;
  // Shortest way round.
  while (dTheta > kPi) dTheta -= 2 * kPi;
  while (dTheta < -kPi) dTheta += 2 * kPi;
  const double dPhi = phi - phiP;
  return std::sqrt(dPhi * dPhi + dTheta * dTheta) / (kPi * std::sqrt(2.0));
}

std::vector<glm::vec3> randomVectors(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<glm::vec3> v;
  while (static_cast<int>(v.size()) < n) {
    const glm::vec3 w(g(rng), g(rng), g(rng));
    if (glm::length(w) > 1e-3f) v.push_back(w);
  }
  return v;
}

TEST(OrientationDifference, ThePiSqrtTwoConstant) {
  EXPECT_DOUBLE_EQ(kOrientationSphericalMax, kPi * std::sqrt(2.0));
}

TEST(OrientationDifference, SphericalAnglesAreTheThesisConversion) {
  for (const glm::vec3& v : randomVectors(500, 1)) {
    const auto a = sphericalAngles(v);
    ASSERT_TRUE(a);
    double phi, theta;
    thesisAngles(glm::dvec3(v), phi, theta);
    EXPECT_NEAR(a->polar, phi, 1e-7);
    EXPECT_NEAR(a->azimuth, theta, 1e-12);
  }
  EXPECT_FALSE(sphericalAngles(glm::vec3(0.0f)));
  EXPECT_FALSE(sphericalAngles(glm::vec3(kNaN, 0.0f, 1.0f)));
  EXPECT_FALSE(sphericalAngles(glm::vec3(0.0f, kInf, 1.0f)));
}

TEST(OrientationDifference, EqualDirectionsGiveZero) {
  for (const glm::vec3& v : randomVectors(300, 2)) {
    EXPECT_EQ(orientationDifferenceVisibility(v, v, kSpherical), 0.0f);
    EXPECT_NEAR(orientationDifferenceVisibility(v, v, kAngle), 0.0f, 1e-7f);
    // Magnitude does not matter, only direction.
    EXPECT_NEAR(orientationDifferenceVisibility(v, 3.5f * v, kSpherical), 0.0f, 1e-6f);
    EXPECT_NEAR(orientationDifferenceVisibility(v, 0.25f * v, kAngle), 0.0f, 1e-6f);
  }
}

TEST(OrientationDifference, SphericalMatchesTheThesisFormula) {
  const auto a = randomVectors(400, 3);
  const auto b = randomVectors(400, 4);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(orientationDifferenceVisibility(a[i], b[i]),
                thesisOrientation(glm::dvec3(a[i]), glm::dvec3(b[i])), 1e-6)
        << i;
  }
  // Chosen points: +x to +y is a quarter turn in θ only; +x to +z a quarter turn in φ only.
  const double quarter = (kPi / 2) / (kPi * std::sqrt(2.0));
  EXPECT_NEAR(orientationDifferenceVisibility({1, 0, 0}, {0, 1, 0}), quarter, 1e-7);
  EXPECT_NEAR(orientationDifferenceVisibility({1, 0, 0}, {0, 0, 1}), quarter, 1e-7);
  EXPECT_NEAR(orientationDifferenceVisibility({1, 0, 0}, {0, 1, 1}),
              std::hypot(kPi / 4, kPi / 2) / (kPi * std::sqrt(2.0)), 1e-7);
}

TEST(OrientationDifference, OppositeDirectionsAreMaximalForTheAngleMetric) {
  const auto vs = randomVectors(200, 5);
  const auto ws = randomVectors(200, 6);
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const glm::vec3 v = vs[i];
    EXPECT_NEAR(orientationDifferenceVisibility(v, -v, kAngle), 1.0f, 1e-6f);
    EXPECT_LE(orientationDifferenceVisibility(v, ws[i], kAngle),
              orientationDifferenceVisibility(v, -v, kAngle));
    // Against an independent angle: acos of the normalized dot product, in double.
    const glm::dvec3 a = glm::normalize(glm::dvec3(v));
    const glm::dvec3 b = glm::normalize(glm::dvec3(ws[i]));
    EXPECT_NEAR(orientationDifferenceVisibility(v, ws[i], kAngle),
                std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0)) / kPi, 1e-5);
  }
}

TEST(OrientationDifference, OppositeDirectionsUnderTheSphericalMetric) {
  // Opposite: φ' = π − φ and θ' = θ ± π, so mag = sqrt((π − 2φ)² + π²): from 1/√2 for
  // horizontal vectors towards 1 near the poles.
  for (const glm::vec3& v : randomVectors(300, 7)) {
    double phi, theta;
    thesisAngles(glm::dvec3(v), phi, theta);
    const double expected = std::hypot(kPi - 2 * phi, kPi) / (kPi * std::sqrt(2.0));
    EXPECT_NEAR(orientationDifferenceVisibility(v, -v), expected, 1e-6);
    EXPECT_GE(orientationDifferenceVisibility(v, -v), 1.0 / std::sqrt(2.0) - 1e-6);
  }
  EXPECT_NEAR(orientationDifferenceVisibility({1, 2, 0}, {-1, -2, 0}), 1.0 / std::sqrt(2.0), 1e-7);
  EXPECT_GT(orientationDifferenceVisibility({1e-3f, 0, 1}, {-1e-3f, 0, -1}), 0.999f);
  // The pole artefact the header documents: nearly equal vectors across the z axis.
  EXPECT_NEAR(orientationDifferenceVisibility({1e-4f, 0, 1}, {-1e-4f, 0, 1}), 1.0 / std::sqrt(2.0),
              1e-4);
  EXPECT_LT(orientationDifferenceVisibility({1e-4f, 0, 1}, {-1e-4f, 0, 1}, kAngle), 1e-3f);
}

TEST(OrientationDifference, SymmetricAcrossTheAzimuthWrap) {
  // θ = π − δ and −π + δ are 2δ apart the short way, as are δ and −δ.
  for (double delta : {1e-3, 0.01, 0.1, 0.5, 1.0}) {
    for (double z : {-0.7, 0.0, 0.3}) {
      const glm::vec3 a(std::cos(kPi - delta), std::sin(kPi - delta), z);
      const glm::vec3 b(std::cos(-kPi + delta), std::sin(-kPi + delta), z);
      const glm::vec3 c(std::cos(delta), std::sin(delta), z);
      const glm::vec3 d(std::cos(-delta), std::sin(-delta), z);
      const float across = orientationDifferenceVisibility(a, b);
      EXPECT_NEAR(across, 2 * delta / (kPi * std::sqrt(2.0)), 1e-6) << delta;
      EXPECT_NEAR(across, orientationDifferenceVisibility(c, d), 1e-6) << delta;
      EXPECT_EQ(across, orientationDifferenceVisibility(b, a));
    }
  }
  // Exactly on the cut: atan2 gives +π for y = +0 and −π for y = −0; both are one direction.
  EXPECT_EQ(orientationDifferenceVisibility({-1, 0.0f, 0}, {-1, -0.0f, 0}), 0.0f);
  EXPECT_EQ(orientationDifferenceVisibility({-0.0f, -0.0f, 1}, {0, 0, 1}), 0.0f);
}

TEST(OrientationDifference, IsSymmetricAndInTheUnitInterval) {
  const auto a = randomVectors(500, 8);
  const auto b = randomVectors(500, 9);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (const auto& p : {kSpherical, kAngle}) {
      const float v = orientationDifferenceVisibility(a[i], b[i], p);
      EXPECT_GE(v, 0.0f);
      EXPECT_LE(v, 1.0f);
      EXPECT_NEAR(v, orientationDifferenceVisibility(b[i], a[i], p), 1e-6f);
    }
  }
}

TEST(OrientationDifference, ZeroOrNonFiniteVectorsGiveZero) {
  const glm::vec3 v(0.3f, -0.2f, 0.9f);
  for (const auto& p : {kSpherical, kAngle}) {
    EXPECT_EQ(orientationDifferenceVisibility(glm::vec3(0.0f), v, p), 0.0f);
    EXPECT_EQ(orientationDifferenceVisibility(v, glm::vec3(0.0f), p), 0.0f);
    EXPECT_EQ(orientationDifferenceVisibility(glm::vec3(0.0f), glm::vec3(0.0f), p), 0.0f);
    EXPECT_EQ(orientationDifferenceVisibility({kNaN, 0, 1}, v, p), 0.0f);
    EXPECT_EQ(orientationDifferenceVisibility(v, {0, kInf, 1}, p), 0.0f);
  }
  // Tiny but non-zero vectors still have a direction (no threshold).
  EXPECT_NEAR(orientationDifferenceVisibility({1e-30f, 0, 0}, {-1e-30f, 0, 0}, kAngle), 1.0f,
              1e-6f);
}

// ============================================================================================
// §3.4 Colour jitter

constexpr int kJitterSamples = 100000;

TEST(ColorJitter, IsAPureFunctionOfIndexAndSeed) {
  for (std::uint64_t i : {0ull, 1ull, 17ull, 123456789ull, ~0ull}) {
    const float a = colorJitterFactor(i, 42, 0.2);
    colorJitterFactor(i + 1, 43, 0.5);  // no hidden state
    EXPECT_EQ(a, colorJitterFactor(i, 42, 0.2));
    EXPECT_NE(a, colorJitterFactor(i, 43, 0.2)) << i;
    EXPECT_EQ(colorJitterFactor(i, 42, 0.0), 1.0f);
  }
  const glm::ivec3 cell(3, -4, 5);
  EXPECT_EQ(colorJitterFactor(cell, 9, 0.3), colorJitterFactor(cell, 9, 0.3));
  EXPECT_NE(colorJitterFactor(cell, 9, 0.3), colorJitterFactor(cell, 10, 0.3));
  EXPECT_EQ(colorJitterFactor(cell, 9, 0.0), 1.0f);
}

TEST(ColorJitter, AmountScalesOneNoisePattern) {
  for (std::uint64_t i = 0; i < 100; ++i) {
    const double u1 = (colorJitterFactor(i, 5, 0.1) - 1.0) / 0.1;
    const double u2 = (colorJitterFactor(i, 5, 0.8) - 1.0) / 0.8;
    EXPECT_NEAR(u1, u2, 1e-5) << i;
  }
}

struct Moments {
  double mean = 0, sd = 0, min = 1e9, max = -1e9;
};

Moments moments(const std::function<float(int)>& f, int n) {
  Moments m;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = f(i);
    sum += v;
    sum2 += v * v;
    m.min = std::min(m.min, v);
    m.max = std::max(m.max, v);
  }
  m.mean = sum / n;
  m.sd = std::sqrt(sum2 / n - m.mean * m.mean);
  return m;
}

TEST(ColorJitter, UniformAroundOneWithinTheAmount) {
  for (double amount : {0.05, 0.3, 1.0}) {
    for (std::uint64_t seed : {0ull, 1ull, 0xdeadbeefull}) {
      const Moments m = moments(
          [&](int i) { return colorJitterFactor(static_cast<std::uint64_t>(i), seed, amount); },
          kJitterSamples);
      const double sdUniform = amount / std::sqrt(3.0);  // of 1 + amount·U(−1, 1)
      EXPECT_GE(m.min, 1.0 - amount);
      EXPECT_LE(m.max, 1.0 + amount);
      EXPECT_LT(m.min, 1.0 - 0.99 * amount);  // not constant: it fills the range
      EXPECT_GT(m.max, 1.0 + 0.99 * amount);
      EXPECT_NEAR(m.mean, 1.0, 5.0 * sdUniform / std::sqrt(kJitterSamples));
      EXPECT_NEAR(m.sd, sdUniform, 0.02 * sdUniform);
    }
  }
  EXPECT_GE(colorJitterFactor(std::uint64_t{7}, 0, 1.0), 0.0f);
}

TEST(ColorJitter, HistogramIsFlat) {
  constexpr int kBins = 20;
  std::array<int, kBins> count{};
  for (int i = 0; i < kJitterSamples; ++i) {
    const double u = (colorJitterFactor(static_cast<std::uint64_t>(i), 3, 0.5) - 0.5);  // [0, 1]
    ++count[static_cast<std::size_t>(std::min(kBins - 1, static_cast<int>(u * kBins)))];
  }
  const double expected = static_cast<double>(kJitterSamples) / kBins;
  double chi2 = 0;
  for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 43.8);  // χ²(19) at p = 0.999
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const auto n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(ColorJitter, NeighboursAndPositionJitterAreUncorrelated) {
  // 5σ for n samples is 5/√n ≈ 0.016.
  std::vector<double> here, next, offsetX, gridHere, gridNextI, gridNextK;
  for (int i = 0; i < kJitterSamples; ++i) {
    const auto idx = static_cast<std::uint64_t>(i);
    here.push_back(colorJitterFactor(idx, 11, 0.5));
    next.push_back(colorJitterFactor(idx + 1, 11, 0.5));
    offsetX.push_back(jitterOffset(idx, 11, glm::dvec3(1.0), 0.5).x);
    const glm::ivec3 cell(i % 50, (i / 50) % 40, i / 2000);
    gridHere.push_back(colorJitterFactor(cell, 11, 0.5));
    gridNextI.push_back(colorJitterFactor(cell + glm::ivec3(1, 0, 0), 11, 0.5));
    gridNextK.push_back(colorJitterFactor(cell + glm::ivec3(0, 0, 1), 11, 0.5));
  }
  EXPECT_LT(std::abs(correlation(here, next)), 0.016);
  EXPECT_LT(std::abs(correlation(here, offsetX)), 0.016);
  EXPECT_LT(std::abs(correlation(gridHere, gridNextI)), 0.016);
  EXPECT_LT(std::abs(correlation(gridHere, gridNextK)), 0.016);
  EXPECT_LT(std::abs(correlation(here, gridHere)), 0.016);
}

TEST(ColorJitter, GridCellsGetDistinctFactors) {
  std::set<float> seen;
  for (int k = -5; k < 5; ++k) {
    for (int j = 0; j < 20; ++j) {
      for (int i = 0; i < 20; ++i) seen.insert(colorJitterFactor(glm::ivec3(i, j, k), 1, 0.5));
    }
  }
  EXPECT_GT(seen.size(), 3990u);  // 4000 cells; 24-bit floats may rarely coincide
}

TEST(ColorJitter, ValidatorChecksTheAmount) {
  EXPECT_EQ(validateColorJitter({}), "");
  EXPECT_EQ(validateColorJitter({1.0}), "");
  EXPECT_EQ(validateColorJitter({0.1}), "");
  EXPECT_NE(validateColorJitter({-0.01}), "");
  EXPECT_NE(validateColorJitter({1.5}), "");
  EXPECT_NE(validateColorJitter({std::nan("")}), "");
}

// ============================================================================================
// §1.2.4 Derived fields

GridGeometry makeGrid(glm::ivec3 dims, glm::dvec3 spacing, glm::dvec3 origin) {
  GridGeometry g;
  g.dims = dims;
  g.spacing = spacing;
  g.origin = origin;
  return g;
}

std::vector<glm::vec3> sampleField(const GridGeometry& g,
                                   const std::function<glm::dvec3(const glm::dvec3&)>& f) {
  std::vector<glm::vec3> v;
  for (int k = 0; k < g.dims.z; ++k) {
    for (int j = 0; j < g.dims.y; ++j) {
      for (int i = 0; i < g.dims.x; ++i) v.push_back(glm::vec3(f(g.position(i, j, k))));
    }
  }
  return v;
}

void expectNear(const glm::vec3& got, const glm::dvec3& want, double tol, const std::string& at) {
  EXPECT_NEAR(got.x, want.x, tol) << at;
  EXPECT_NEAR(got.y, want.y, tol) << at;
  EXPECT_NEAR(got.z, want.z, tol) << at;
}

std::string where(const GridGeometry& g, std::size_t c) {
  const glm::ivec3 q = g.index(c);
  return "at (" + std::to_string(q.x) + ", " + std::to_string(q.y) + ", " + std::to_string(q.z) +
         ")";
}

// Anisotropic and off-origin, with a different number of samples along each axis.
const GridGeometry kGrid = makeGrid({5, 6, 7}, {0.5, 0.25, 2.0}, {-1.0, 2.0, 0.5});

TEST(DerivedFields, RigidRotationHasCurlTwiceOmegaEverywhere) {
  const glm::dvec3 omega(0.3, -0.7, 1.1);
  const glm::dvec3 centre(0.2, 2.5, 6.0);
  const auto v =
      sampleField(kGrid, [&](const glm::dvec3& r) { return glm::cross(omega, r - centre); });
  const auto c = curl(kGrid, v);
  const auto d = divergence(kGrid, v);
  ASSERT_EQ(c.size(), v.size());
  ASSERT_EQ(d.size(), v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    expectNear(c[i], 2.0 * omega, 2e-5, where(kGrid, i));
    EXPECT_NEAR(d[i], 0.0, 2e-5) << where(kGrid, i);
  }
}

TEST(DerivedFields, RadialFieldHasDivergenceThree) {
  const auto v = sampleField(kGrid, [](const glm::dvec3& r) { return r; });
  const auto c = curl(kGrid, v);
  const auto d = divergence(kGrid, v);
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_NEAR(d[i], 3.0, 2e-5) << where(kGrid, i);
    expectNear(c[i], glm::dvec3(0.0), 2e-5, where(kGrid, i));
  }
}

TEST(DerivedFields, JacobianOfALinearFieldIsItsMatrix) {
  // v = A r + b with A[row][col] written row-major here: v_i = Σ_j A_ij r_j.
  const double a[3][3] = {{0.5, -1.0, 2.0}, {0.25, 3.0, -0.75}, {-2.0, 0.125, 1.5}};
  const glm::dvec3 b(1.0, -2.0, 0.5);
  const auto v = sampleField(kGrid, [&](const glm::dvec3& r) {
    return glm::dvec3(a[0][0] * r.x + a[0][1] * r.y + a[0][2] * r.z,
                      a[1][0] * r.x + a[1][1] * r.y + a[1][2] * r.z,
                      a[2][0] * r.x + a[2][1] * r.y + a[2][2] * r.z) +
           b;
  });
  const auto jac = jacobian(kGrid, v);
  for (std::size_t c = 0; c < v.size(); ++c) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(jac[c][j][i], a[i][j], 1e-4)
            << "∂v_" << i << "/∂x_" << j << " " << where(kGrid, c);
      }
    }
  }
}

// A field of degree 2 in each coordinate: every stencil (central and one-sided) is exact, so
// the error is float rounding only; a first-order stencil anywhere would be off by O(h).
glm::dvec3 quadratic(const glm::dvec3& r) {
  return {r.x * r.x + 2.0 * r.y * r.z, 3.0 * r.y * r.y - r.x * r.z, r.z * r.z + 0.5 * r.x * r.y};
}

TEST(DerivedFields, QuadraticFieldsAreDifferentiatedExactly) {
  const auto v = sampleField(kGrid, quadratic);
  const auto c = curl(kGrid, v);
  const auto d = divergence(kGrid, v);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const glm::dvec3 r = kGrid.position(kGrid.index(i).x, kGrid.index(i).y, kGrid.index(i).z);
    // ∂v_z/∂y − ∂v_y/∂z, ∂v_x/∂z − ∂v_z/∂x, ∂v_y/∂x − ∂v_x/∂y
    const glm::dvec3 wantCurl(0.5 * r.x - (-r.x), 2.0 * r.y - 0.5 * r.y, -r.z - 2.0 * r.z);
    const double wantDiv = 2.0 * r.x + 6.0 * r.y + 2.0 * r.z;
    // |v| reaches ~250 on this grid: float rounding of ~1.5e-5 per sample over h = 0.25.
    expectNear(c[i], wantCurl, 5e-4, where(kGrid, i));
    EXPECT_NEAR(d[i], wantDiv, 5e-4) << where(kGrid, i);
  }
}

// Max |error| of the curl and divergence of a smooth field on [0, 1]³ with n samples per axis,
// separately over interior points and over points on the surface.
struct Errors {
  double interior = 0;
  double boundary = 0;
};

Errors smoothFieldErrors(int n) {
  const GridGeometry g = makeGrid(glm::ivec3(n), glm::dvec3(1.0 / (n - 1)), glm::dvec3(0.0));
  const auto f = [](const glm::dvec3& r) {
    return glm::dvec3(std::sin(2 * r.x) + std::sin(3 * r.y), std::sin(2 * r.y) + std::sin(3 * r.z),
                      std::sin(2 * r.z) + std::sin(3 * r.x));
  };
  const auto v = sampleField(g, f);
  const auto c = curl(g, v);
  const auto d = divergence(g, v);
  Errors e;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const glm::ivec3 q = g.index(i);
    const glm::dvec3 r = g.position(q.x, q.y, q.z);
    const glm::dvec3 wantCurl(-3 * std::cos(3 * r.z), -3 * std::cos(3 * r.x),
                              -3 * std::cos(3 * r.y));
    const double wantDiv = 2 * (std::cos(2 * r.x) + std::cos(2 * r.y) + std::cos(2 * r.z));
    const double err = std::max({std::abs(c[i].x - wantCurl.x), std::abs(c[i].y - wantCurl.y),
                                 std::abs(c[i].z - wantCurl.z), std::abs(d[i] - wantDiv)});
    const bool surface =
        glm::any(glm::equal(q, glm::ivec3(0))) || glm::any(glm::equal(q, glm::ivec3(n - 1)));
    (surface ? e.boundary : e.interior) = std::max(surface ? e.boundary : e.interior, err);
  }
  return e;
}

TEST(DerivedFields, SecondOrderInsideAndOnTheSurface) {
  const Errors coarse = smoothFieldErrors(9);
  const Errors fine = smoothFieldErrors(17);
  // Halving h divides a second-order error by 4 (a first-order one by 2).
  EXPECT_GT(coarse.interior / fine.interior, 3.5) << coarse.interior << " " << fine.interior;
  EXPECT_LT(coarse.interior / fine.interior, 4.5);
  EXPECT_GT(coarse.boundary / fine.boundary, 3.5) << coarse.boundary << " " << fine.boundary;
  EXPECT_LT(coarse.boundary / fine.boundary, 4.5);
  EXPECT_LT(fine.interior, 0.03);
  EXPECT_LT(fine.boundary, 0.06);
}

TEST(DerivedFields, ThinAxes) {
  // dims 1 along x: no derivative along x (0). dims 2 along z: (f_1 − f_0)/h, exact for linear.
  const GridGeometry g = makeGrid({1, 4, 2}, {1.0, 0.5, 3.0}, {2.0, 0.0, -1.0});
  const auto v = sampleField(g, [](const glm::dvec3& r) {
    return glm::dvec3(2.0 * r.y - r.z + 7.0 * r.x, 0.5 * r.z, -3.0 * r.y + r.x * r.x);
  });
  const auto jac = jacobian(g, v);
  const auto c = curl(g, v);
  const auto d = divergence(g, v);
  for (std::size_t i = 0; i < v.size(); ++i) {
    // Columns ∂v/∂x = 0 (not the field's 7 and 2x: a one-sample axis carries no variation).
    expectNear(jac[i][0], glm::dvec3(0.0), 0.0, where(g, i));
    expectNear(jac[i][1], glm::dvec3(2.0, 0.0, -3.0), 1e-5, where(g, i));
    expectNear(jac[i][2], glm::dvec3(-1.0, 0.5, 0.0), 1e-5, where(g, i));
    expectNear(c[i], glm::dvec3(-3.0 - 0.5, -1.0 - 0.0, 0.0 - 2.0), 1e-5, where(g, i));
    EXPECT_NEAR(d[i], 0.0, 1e-5) << where(g, i);
  }
  // A single point: everything 0.
  const GridGeometry one = makeGrid({1, 1, 1}, glm::dvec3(1.0), glm::dvec3(0.0));
  const std::vector<glm::vec3> single = {{1, 2, 3}};
  EXPECT_EQ(curl(one, single)[0], glm::vec3(0.0f));
  EXPECT_EQ(divergence(one, single)[0], 0.0f);
}

TEST(DerivedFields, GradientOfAScalarAndOfTheMagnitude) {
  const auto f = [](const glm::dvec3& r) {
    return 10.0 + 2.0 * r.x - r.y + 0.5 * r.z + 0.25 * r.x * r.x;  // > 0 on kGrid
  };
  const auto grad = [](const glm::dvec3& r) { return glm::dvec3(2.0 + 0.5 * r.x, -1.0, 0.5); };
  std::vector<float> scalars;
  for (const glm::vec3& s :
       sampleField(kGrid, [&](const glm::dvec3& r) { return glm::dvec3(f(r)); })) {
    scalars.push_back(s.x);
  }
  // |v| = f for v = f·(0.6, 0, 0.8).
  const auto v =
      sampleField(kGrid, [&](const glm::dvec3& r) { return f(r) * glm::dvec3(0.6, 0, 0.8); });
  const auto gs = gradient(kGrid, scalars);
  const auto gm = magnitudeGradient(kGrid, v);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const glm::ivec3 q = kGrid.index(i);
    const glm::dvec3 want = grad(kGrid.position(q.x, q.y, q.z));
    expectNear(gs[i], want, 1e-4, where(kGrid, i));
    expectNear(gm[i], want, 1e-4, where(kGrid, i));
  }
}

TEST(DerivedFields, NaNReachesExactlyThePointsWhoseStencilsReadIt) {
  const GridGeometry g = makeGrid({6, 6, 6}, {1.0, 0.5, 2.0}, glm::dvec3(0.0));
  auto v = sampleField(g, [](const glm::dvec3& r) { return glm::dvec3(r.y, r.z * r.x, -r.x); });
  const glm::ivec3 hole(1, 1, 4);
  const auto holeIndex = static_cast<std::size_t>(hole.x + 6 * (hole.y + 6 * hole.z));
  v[holeIndex] = glm::vec3(kNaN);
  std::vector<float> scalars(v.size(), 1.0f);
  scalars[holeIndex] = kNaN;

  // The header's stencils: along an axis of n = 6 samples, q reads q ± 1 inside, 0..2 at 0
  // and 3..5 at 5.
  const auto reads = [](int q, int p) {
    if (q == 0) return p <= 2;
    if (q == 5) return p >= 3;
    return std::abs(q - p) == 1;
  };
  const auto c = curl(g, v);
  const auto d = divergence(g, v);
  const auto jac = jacobian(g, v);
  const auto gs = gradient(g, scalars);
  const auto gm = magnitudeGradient(g, v);
  int expectedNaN = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const glm::ivec3 q = g.index(i);
    const bool self = q == hole;
    const bool readX = q.y == hole.y && q.z == hole.z && reads(q.x, hole.x);
    const bool readY = q.x == hole.x && q.z == hole.z && reads(q.y, hole.y);
    const bool readZ = q.x == hole.x && q.y == hole.y && reads(q.z, hole.z);
    const bool nan = self || readX || readY || readZ;
    expectedNaN += nan;
    const bool curlNaN = std::isnan(c[i].x) || std::isnan(c[i].y) || std::isnan(c[i].z);
    EXPECT_EQ(curlNaN, nan) << where(g, i);
    EXPECT_EQ(std::isnan(d[i]), nan) << where(g, i);
    EXPECT_EQ(std::isnan(gs[i].x) || std::isnan(gs[i].y) || std::isnan(gs[i].z), nan)
        << where(g, i);
    EXPECT_EQ(std::isnan(gm[i].x) || std::isnan(gm[i].y) || std::isnan(gm[i].z), nan)
        << where(g, i);
    if (self) {
      for (int col = 0; col < 3; ++col) {
        for (int row = 0; row < 3; ++row) EXPECT_TRUE(std::isnan(jac[i][col][row]));
      }
    }
    // Along a line through the hole, only the derivative along that line is NaN.
    if (readX && !self) {
      EXPECT_TRUE(std::isnan(jac[i][0].x));
      EXPECT_FALSE(std::isnan(jac[i][1].x));
      EXPECT_FALSE(std::isnan(c[i].x));  // ∂v_z/∂y − ∂v_y/∂z: no x derivative
    }
  }
  // Three lines of 6 through (1, 1, 4): x reads 0..2, y reads 0..2, z reads 3..5; the hole
  // itself counted once.
  EXPECT_EQ(expectedNaN, 7);
}

TEST(DerivedFields, SizeMismatchThrowsAndEmptyGridsAreEmpty) {
  const std::vector<glm::vec3> three(3, glm::vec3(1.0f));
  const GridGeometry g = makeGrid({2, 2, 1}, glm::dvec3(1.0), glm::dvec3(0.0));
  EXPECT_THROW(curl(g, three), std::invalid_argument);
  EXPECT_THROW(divergence(g, three), std::invalid_argument);
  EXPECT_THROW(jacobian(g, three), std::invalid_argument);
  EXPECT_THROW(magnitudeGradient(g, three), std::invalid_argument);
  EXPECT_THROW(gradient(g, std::vector<float>(5)), std::invalid_argument);
  const GridGeometry negative = makeGrid({-1, 2, 1}, glm::dvec3(1.0), glm::dvec3(0.0));
  EXPECT_THROW(curl(negative, std::vector<glm::vec3>{}), std::invalid_argument);
  const GridGeometry empty = makeGrid({0, 3, 3}, glm::dvec3(1.0), glm::dvec3(0.0));
  EXPECT_TRUE(curl(empty, std::vector<glm::vec3>{}).empty());
  EXPECT_TRUE(divergence(empty, std::vector<glm::vec3>{}).empty());
}

}  // namespace
}  // namespace gt::scene
