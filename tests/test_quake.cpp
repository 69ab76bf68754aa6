// Physics checks of the whole-space double-couple source (scene/quake_source.h) against
// Aki & Richards, Quantitative Seismology (2nd ed.): eq. 4.29, 4.32, 4.33 and Box 4.4.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "scene/quake_source.h"

namespace gt::scene {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

double norm(const glm::dvec3& v) {
  return glm::length(v);
}

// strike 0, dip 90, rake 0: a vertical fault striking north, left-lateral (the east block moves
// north). In scene coordinates m = x y^T + y x^T, which is A&R's 4.32 case
// (fault plane x3 = 0, slip along x1) with x1 = north (y), x2 = up (z), x3 = east (x).
QuakeSettings verticalStrikeSlip() {
  QuakeSettings s;
  s.strike = 0.0;
  s.dip = 90.0;
  s.rake = 0.0;
  s.sourcePosition = glm::dvec3(0.0);
  return s;
}

// A&R 4.33 frame inside the scene for verticalStrikeSlip().
const glm::dvec3 kE1(0.0, 1.0, 0.0);
const glm::dvec3 kE2(0.0, 0.0, 1.0);
const glm::dvec3 kE3(1.0, 0.0, 0.0);

struct Spherical {
  glm::dvec3 r, theta, phi;
};

Spherical basis(double theta, double phi) {
  const double st = std::sin(theta), ct = std::cos(theta), sp = std::sin(phi), cp = std::cos(phi);
  return {st * cp * kE1 + st * sp * kE2 + ct * kE3, ct * cp * kE1 + ct * sp * kE2 - st * kE3,
          -sp * kE1 + cp * kE2};
}

// Composite Simpson on [a, b]; n even.
template <class F>
double simpson(F f, double a, double b, int n) {
  const double step = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += f(a + i * step) * (i % 2 == 1 ? 4.0 : 2.0);
  return sum * step / 3.0;
}

// ---------------------------------------------------------------------------------------------
// Source time functions

// Central differences of K, F, S and the rate against F, S, the rate and its derivative, each
// relative to the largest value the derivative takes on [t0, t1].
void checkDerivativeChain(const SourceTimeFunction1D& stf, double t0, double t1, double skipNear) {
  constexpr double kStep = 1e-6;
  constexpr int kSamples = 997;
  constexpr double kTolerance = 1e-7;
  using Fn = double (SourceTimeFunction1D::*)(double) const;
  const Fn chain[] = {&SourceTimeFunction1D::integral2, &SourceTimeFunction1D::integral,
                      &SourceTimeFunction1D::moment, &SourceTimeFunction1D::rate,
                      &SourceTimeFunction1D::rateDerivative};
  const char* names[] = {"K", "F", "S", "rate", "rateDerivative"};
  for (int level = 0; level < 4; ++level) {
    const Fn f = chain[level], df = chain[level + 1];
    double scale = 0.0;
    for (int i = 0; i <= kSamples; ++i)
      scale = std::max(scale, std::abs((stf.*df)(t0 + (t1 - t0) * i / kSamples)));
    ASSERT_GT(scale, 0.0);
    for (int i = 0; i <= kSamples; ++i) {
      const double t = t0 + (t1 - t0) * i / kSamples;
      if (std::abs(t - skipNear) < 2.0 * kStep) continue;
      const double fd = ((stf.*f)(t + kStep) - (stf.*f)(t - kStep)) / (2.0 * kStep);
      EXPECT_NEAR(fd, (stf.*df)(t), kTolerance * scale)
          << names[level] << "' = " << names[level + 1] << " at t = " << t;
    }
  }
}

TEST(QuakeStf, GaussianDerivativesAndAntiderivativesAreConsistent) {
  constexpr double h = 0.05;
  const SourceTimeFunction1D stf(SourceTimeFunction::Gaussian, h);
  checkDerivativeChain(stf, -0.2, 0.8, -1.0);  // nothing to skip
}

TEST(QuakeStf, BruneDerivativesAndAntiderivativesAreConsistent) {
  constexpr double tau = 0.05;
  const SourceTimeFunction1D stf(SourceTimeFunction::Brune, tau);
  // The moment acceleration jumps from 0 to 1/tau^2 at the onset; skip the FD across it.
  checkDerivativeChain(stf, -0.2, 1.5, 0.0);
}

TEST(QuakeStf, GaussianOnsetLimitsAndAsymptotes) {
  constexpr double h = 0.05;
  const SourceTimeFunction1D stf(SourceTimeFunction::Gaussian, h);
  const double t0 = stf.onset();
  EXPECT_DOUBLE_EQ(t0, 4.0 * h);
  const double peak = stf.rate(t0);
  EXPECT_DOUBLE_EQ(peak, 1.0 / (h * std::sqrt(kPi)));
  EXPECT_LT(stf.rate(0.0), 1e-6 * peak) << "moment released before the clock starts";
  EXPECT_GT(stf.rate(0.0), 0.0);
  EXPECT_DOUBLE_EQ(stf.moment(t0), 0.5);
  // Early: everything vanishes, with relative (not eps * |t|) accuracy in the tail.
  const double early = t0 - 8.0 * h;
  EXPECT_NEAR(stf.moment(early) / (0.5 * std::erfc(8.0)), 1.0, 1e-12);
  EXPECT_GT(stf.integral(early), 0.0);
  EXPECT_LT(stf.integral(early), 1e-28);
  EXPECT_GT(stf.integral2(early), 0.0);
  EXPECT_LT(stf.integral2(early), 1e-30);
  // Late: S = 1; F is the ramp from the pulse centre; K is the ramp squared over 2 plus half the
  // pulse variance (variance of exp(-u^2) is h^2 / 2).
  const double late = t0 + 10.0 * h;
  EXPECT_DOUBLE_EQ(stf.moment(late), 1.0);
  EXPECT_NEAR(stf.integral(late), late - t0, 1e-15);
  EXPECT_NEAR(stf.integral2(late), 0.5 * (late - t0) * (late - t0) + 0.25 * h * h, 1e-15);
  // The rate integrates to the final moment.
  const double area = simpson([&](double t) { return stf.rate(t); }, -1.0, 1.0, 4000);
  EXPECT_NEAR(area, 1.0, 1e-12);
}

TEST(QuakeStf, BruneIsCausalAndHasItsClosedForms) {
  constexpr double tau = 0.05;
  const SourceTimeFunction1D stf(SourceTimeFunction::Brune, tau);
  EXPECT_EQ(stf.onset(), 0.0);
  for (double t : {-1.0, -1e-12, 0.0}) {
    EXPECT_EQ(stf.moment(t), 0.0);
    EXPECT_EQ(stf.rate(t), 0.0);
    EXPECT_EQ(stf.rateDerivative(t), 0.0);
    EXPECT_EQ(stf.integral(t), 0.0);
    EXPECT_EQ(stf.integral2(t), 0.0);
  }
  // Just after onset each function follows its leading power of t (no cancellation noise).
  const double x = 1e-4;
  const double t = x * tau;
  // Leading two Taylor terms: S = x^2/2 - x^3/3, F/tau = x^3/6 - x^4/12, K/tau^2 = x^4/24 - x^5/60.
  EXPECT_NEAR(stf.moment(t) / (x * x / 2.0 - x * x * x / 3.0), 1.0, 1e-7);
  EXPECT_NEAR(stf.integral(t) / (tau * (x * x * x / 6.0 - x * x * x * x / 12.0)), 1.0, 1e-7);
  EXPECT_NEAR(stf.integral2(t) / (tau * tau * (std::pow(x, 4) / 24.0 - std::pow(x, 5) / 60.0)), 1.0,
              1e-7);
  // ... and joins the closed forms continuously where the evaluation switches to them.
  for (double xs : {1.0 - 1e-12, 1.0 + 1e-12}) {
    const double ts = xs * tau, ee = std::exp(-xs);
    EXPECT_NEAR(stf.moment(ts), 1.0 - (1.0 + xs) * ee, 1e-15);
    EXPECT_NEAR(stf.integral(ts), tau * (xs - 2.0 + (2.0 + xs) * ee), 1e-15 * tau);
    EXPECT_NEAR(stf.integral2(ts), tau * tau * (0.5 * xs * xs - 2.0 * xs + 3.0 - (3.0 + xs) * ee),
                1e-15 * tau * tau);
  }
  EXPECT_NEAR(stf.rateDerivative(1e-12), 1.0 / (tau * tau), 1e-6 / (tau * tau));
  // Moment rate peaks at the corner time with value 1 / (e tau).
  EXPECT_NEAR(stf.rate(tau), 1.0 / (std::numbers::e * tau), 1e-12 / tau);
  EXPECT_LT(stf.rate(0.99 * tau), stf.rate(tau));
  EXPECT_LT(stf.rate(1.01 * tau), stf.rate(tau));
  // Late: the moment-rate centroid is at 2 tau, so F -> t - 2 tau.
  const double late = 60.0 * tau;
  EXPECT_DOUBLE_EQ(stf.moment(late), 1.0);
  EXPECT_NEAR(stf.integral(late), late - 2.0 * tau, 1e-14);
  EXPECT_NEAR(stf.integral2(late), 0.5 * late * late - 2.0 * tau * late + 3.0 * tau * tau, 1e-14);
}

// ---------------------------------------------------------------------------------------------
// Moment tensor

// A&R Box 4.4 in north-east-down, divided by M0.
glm::dmat3 box44(double strike, double dip, double rake) {
  const double f = strike * kDeg, d = dip * kDeg, l = rake * kDeg;
  const double sd = std::sin(d), cd = std::cos(d), s2d = std::sin(2 * d), c2d = std::cos(2 * d);
  const double sl = std::sin(l), cl = std::cos(l);
  const double sf = std::sin(f), cf = std::cos(f), s2f = std::sin(2 * f), c2f = std::cos(2 * f);
  const double mxx = -(sd * cl * s2f + s2d * sl * sf * sf);
  const double mxy = sd * cl * c2f + 0.5 * s2d * sl * s2f;
  const double mxz = -(cd * cl * cf + c2d * sl * sf);
  const double myy = sd * cl * s2f - s2d * sl * cf * cf;
  const double myz = -(cd * cl * sf - c2d * sl * cf);
  const double mzz = s2d * sl;
  glm::dmat3 m;
  m[0] = {mxx, mxy, mxz};
  m[1] = {mxy, myy, myz};
  m[2] = {mxz, myz, mzz};
  return m;
}

TEST(QuakeTensor, MatchesAkiRichardsBox44InSceneAxes) {
  std::mt19937 rng(20240601);
  std::uniform_real_distribution<double> strikeD(0.0, 360.0), dipD(0.0, 90.0), rakeD(-180.0, 180.0);
  std::vector<glm::dvec3> cases = {{30, 60, 90},   {0, 90, 0},    {0, 45, 90},
                                   {120, 30, -90}, {200, 75, 45}, {315, 10, 170}};
  for (int i = 0; i < 50; ++i) cases.emplace_back(strikeD(rng), dipD(rng), rakeD(rng));
  for (const glm::dvec3& c : cases) {
    QuakeSettings s;
    s.strike = c.x;
    s.dip = c.y;
    s.rake = c.z;
    const glm::dmat3 m = QuakeSource(s).momentTensor();
    const glm::dmat3 ned = box44(c.x, c.y, c.z);
    // Scene x = east = NED y, scene y = north = NED x, scene z = up = -NED z.
    const auto N = [&](int i, int j) { return ned[j][i]; };
    const auto S = [&](int i, int j) { return m[j][i]; };
    SCOPED_TRACE(::testing::Message() << "strike " << c.x << " dip " << c.y << " rake " << c.z);
    constexpr double kTol = 1e-14;
    EXPECT_NEAR(S(0, 0), N(1, 1), kTol);
    EXPECT_NEAR(S(1, 1), N(0, 0), kTol);
    EXPECT_NEAR(S(2, 2), N(2, 2), kTol);
    EXPECT_NEAR(S(0, 1), N(0, 1), kTol);
    EXPECT_NEAR(S(0, 2), -N(1, 2), kTol);
    EXPECT_NEAR(S(1, 2), -N(0, 2), kTol);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_EQ(S(i, j), S(j, i));
    EXPECT_NEAR(S(0, 0) + S(1, 1) + S(2, 2), 0.0, kTol) << "a double couple changes no volume";
    // Eigenvalues (1, 0, -1): zero determinant and Frobenius norm sqrt 2.
    EXPECT_NEAR(glm::determinant(m), 0.0, kTol);
    double frob = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) frob += S(i, j) * S(i, j);
    EXPECT_NEAR(frob, 2.0, kTol);
  }
}

TEST(QuakeTensor, KnownMechanismsPointTheRightWay) {
  // Vertical strike-slip striking north: pure x-y couple.
  const glm::dmat3 ss = QuakeSource(verticalStrikeSlip()).momentTensor();
  const glm::dmat3 expected(0, 1, 0, 1, 0, 0, 0, 0, 0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(ss[i][j], expected[i][j], 1e-15);
  // Thrust on a 45-degree north-striking fault: east-west shortening, vertical extension.
  QuakeSettings thrust;
  thrust.strike = 0.0;
  thrust.dip = 45.0;
  thrust.rake = 90.0;
  const glm::dmat3 t = QuakeSource(thrust).momentTensor();
  EXPECT_NEAR(t[0][0], -1.0, 1e-15);
  EXPECT_NEAR(t[2][2], 1.0, 1e-15);
  EXPECT_NEAR(t[1][1], 0.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Geometry defaults

TEST(QuakeSourceSetup, DefaultSourceIsGridCentreAndRegularisationIsHalfSmallestSpacing) {
  QuakeSettings s;
  s.dims = {5, 4, 3};
  s.origin = {10.0, -20.0, 5.0};
  s.spacing = {2.0, 3.0, 4.0};
  const QuakeSource q(s);
  EXPECT_EQ(q.sourcePosition(), glm::dvec3(14.0, -15.5, 9.0));
  EXPECT_DOUBLE_EQ(q.regularisationRadius(), 1.0);
  EXPECT_EQ(q.grid().dims, s.dims);
  EXPECT_EQ(q.grid().origin, s.origin);
  EXPECT_EQ(q.grid().spacing, s.spacing);
}

TEST(QuakeSourceSetup, SampleIsTheVelocityOnTheGridIFastest) {
  QuakeSettings s;
  s.dims = {6, 5, 4};
  s.stf = SourceTimeFunction::Brune;
  const QuakeSource q(s);
  constexpr double kTime = 0.12;
  const VectorField f = q.sample(kTime);
  ASSERT_TRUE(f.grid.has_value());
  EXPECT_EQ(f.grid->dims, s.dims);
  EXPECT_EQ(f.time, kTime);
  ASSERT_EQ(f.positions.size(), 120u);
  ASSERT_EQ(f.vectors.size(), 120u);
  double largest = 0.0;
  for (std::size_t n = 0; n < f.positions.size(); ++n) {
    const glm::ivec3 ijk(n % 6, (n / 6) % 5, n / 30);
    const glm::dvec3 x = q.grid().position(ijk.x, ijk.y, ijk.z);
    EXPECT_EQ(f.positions[n], glm::vec3(x));
    EXPECT_EQ(f.vectors[n], glm::vec3(q.velocity(x, kTime)));
    largest = std::max(largest, double(glm::length(f.vectors[n])));
  }
  EXPECT_GT(largest, 0.0) << "the P wave has reached the small grid by t = 0.12 s";
}

// ---------------------------------------------------------------------------------------------
// Eq. 4.29 reduces to eq. 4.32 for the A&R double couple

TEST(QuakeField, ReducesToAkiRichards432ForVerticalStrikeSlip) {
  const QuakeSettings s = verticalStrikeSlip();
  const QuakeSource q(s);
  const SourceTimeFunction1D stf(s.stf, s.duration);
  const double alpha = s.vp, beta = s.vs;
  const double scale = s.moment / (4.0 * kPi * s.density);
  constexpr int kSimpsonIntervals = 4000;
  std::mt19937 rng(4032);
  std::uniform_real_distribution<double> thetaD(0.05, kPi - 0.05), phiD(0.0, 2.0 * kPi);
  for (double r : {120.0, 600.0, 3000.0}) {
    for (int dir = 0; dir < 4; ++dir) {
      const double theta = thetaD(rng), phi = phiD(rng);
      const Spherical e = basis(theta, phi);
      const double s2tcp = std::sin(2 * theta) * std::cos(phi);
      const glm::dvec3 fs =
          std::cos(2 * theta) * std::cos(phi) * e.theta - std::cos(theta) * std::sin(phi) * e.phi;
      const glm::dvec3 aN = 9.0 * s2tcp * e.r - 6.0 * fs;
      const glm::dvec3 aIP = 4.0 * s2tcp * e.r - 2.0 * fs;
      const glm::dvec3 aIS = -3.0 * s2tcp * e.r + 3.0 * fs;
      const glm::dvec3 aFP = s2tcp * e.r;
      const glm::dvec3 aFS = fs;
      const glm::dvec3 x = r * e.r;
      const double a = r / alpha, b = r / beta;
      std::vector<glm::dvec3> got, want, gotV, wantV;
      for (int it = 0; it <= 40; ++it) {
        const double t = (b + stf.onset() + 6.0 * s.duration) * it / 40.0;
        // Near-field integral by quadrature, independent of the by-parts form in the source.
        const double near =
            simpson([&](double tau) { return tau * stf.moment(t - tau); }, a, b, kSimpsonIntervals);
        const double nearV =
            simpson([&](double tau) { return tau * stf.rate(t - tau); }, a, b, kSimpsonIntervals);
        want.push_back(scale * (aN * near / std::pow(r, 4) +
                                aIP * stf.moment(t - a) / (alpha * alpha * r * r) +
                                aIS * stf.moment(t - b) / (beta * beta * r * r) +
                                aFP * stf.rate(t - a) / (alpha * alpha * alpha * r) +
                                aFS * stf.rate(t - b) / (beta * beta * beta * r)));
        wantV.push_back(scale * (aN * nearV / std::pow(r, 4) +
                                 aIP * stf.rate(t - a) / (alpha * alpha * r * r) +
                                 aIS * stf.rate(t - b) / (beta * beta * r * r) +
                                 aFP * stf.rateDerivative(t - a) / (alpha * alpha * alpha * r) +
                                 aFS * stf.rateDerivative(t - b) / (beta * beta * beta * r)));
        got.push_back(q.displacement(x, t));
        gotV.push_back(q.velocity(x, t));
      }
      double peak = 0.0, peakV = 0.0;
      for (std::size_t i = 0; i < want.size(); ++i) {
        peak = std::max(peak, norm(want[i]));
        peakV = std::max(peakV, norm(wantV[i]));
      }
      ASSERT_GT(peak, 0.0);
      for (std::size_t i = 0; i < want.size(); ++i) {
        EXPECT_LT(norm(got[i] - want[i]), 1e-8 * peak) << "r " << r << " sample " << i;
        EXPECT_LT(norm(gotV[i] - wantV[i]), 1e-8 * peakV) << "r " << r << " sample " << i;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Arrivals

struct Trace {
  std::vector<double> t;
  std::vector<glm::dvec3> v, u;
};

Trace record(const QuakeSource& q, const glm::dvec3& x, double t0, double t1, double dt) {
  Trace tr;
  const int steps = static_cast<int>((t1 - t0) / dt);
  for (int i = 0; i <= steps; ++i) {
    const double t = t0 + i * dt;
    tr.t.push_back(t);
    tr.v.push_back(q.velocity(x, t));
    tr.u.push_back(q.displacement(x, t));
  }
  return tr;
}

double peakOf(const std::vector<glm::dvec3>& v, std::size_t* at = nullptr) {
  double best = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (norm(v[i]) > best) {
      best = norm(v[i]);
      if (at) *at = i;
    }
  return best;
}

double firstAbove(const Trace& tr, double threshold) {
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (norm(tr.v[i]) > threshold) return tr.t[i];
  return INFINITY;
}

constexpr double kFarDistance = 100e3;  // many wavelengths for a 10 ms source
constexpr double kTraceStep = 1e-4;

TEST(QuakeArrivals, BruneFieldIsExactlyZeroBeforeP) {
  QuakeSettings s = verticalStrikeSlip();
  s.stf = SourceTimeFunction::Brune;
  const QuakeSource q(s);
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> c(-3000.0, 3000.0), frac(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const glm::dvec3 x(c(rng), c(rng), c(rng));
    const double tp = std::max(norm(x), q.regularisationRadius()) / s.vp;
    for (double t : {tp * frac(rng), tp * (1.0 - 1e-9)}) {
      EXPECT_EQ(q.displacement(x, t), glm::dvec3(0.0));
      EXPECT_EQ(q.velocity(x, t), glm::dvec3(0.0));
    }
    // ... and not a moment later.
    EXPECT_GT(norm(q.displacement(x, tp + 0.01)), 0.0);
  }
}

TEST(QuakeArrivals, PulsesArriveAtRAlphaAndRBetaOnTheirRays) {
  QuakeSettings s = verticalStrikeSlip();
  s.stf = SourceTimeFunction::Brune;
  s.duration = 0.01;
  const QuakeSource q(s);
  const double tp = kFarDistance / s.vp, ts = kFarDistance / s.vs;

  // Along (x + y)/sqrt 2 the far-field S pattern vanishes and P is maximal.
  const glm::dvec3 pRay = kFarDistance * glm::normalize(glm::dvec3(1.0, 1.0, 0.0));
  const Trace p = record(q, pRay, tp - 0.05, ts + 0.1, kTraceStep);
  std::size_t pAt = 0;
  const double pPeak = peakOf(p.v, &pAt);
  ASSERT_GT(pPeak, 0.0);
  for (std::size_t i = 0; i < p.t.size() && p.t[i] < tp - 1e-9; ++i)
    EXPECT_EQ(p.v[i], glm::dvec3(0.0));
  // Brune's moment acceleration is largest right at onset, so the P peak is the first sample.
  EXPECT_NEAR(firstAbove(p, 1e-3 * pPeak), tp, kTraceStep);
  EXPECT_NEAR(p.t[pAt], tp, kTraceStep);
  EXPECT_GT(std::abs(glm::dot(glm::normalize(p.v[pAt]), glm::normalize(pRay))), 0.9999)
      << "P is longitudinal";
  double afterS = 0.0;
  for (std::size_t i = 0; i < p.t.size(); ++i)
    if (p.t[i] > ts - kTraceStep) afterS = std::max(afterS, norm(p.v[i]));
  EXPECT_LT(afterS, 1e-2 * pPeak) << "no S pulse where the S pattern is nodal";

  // Along x (fault normal, theta = 0) P is nodal and S is maximal, polarised along the slip.
  const glm::dvec3 sRay = kFarDistance * kE3;
  const Trace sv = record(q, sRay, tp - 0.05, ts + 0.1, kTraceStep);
  std::size_t sAt = 0;
  const double sPeak = peakOf(sv.v, &sAt);
  ASSERT_GT(sPeak, 0.0);
  for (std::size_t i = 0; i < sv.t.size() && sv.t[i] < tp - 1e-9; ++i)
    EXPECT_EQ(sv.v[i], glm::dvec3(0.0));
  double beforeS = 0.0;
  for (std::size_t i = 0; i < sv.t.size(); ++i)
    if (sv.t[i] < ts - kTraceStep) beforeS = std::max(beforeS, norm(sv.v[i]));
  EXPECT_GT(beforeS, 0.0) << "near and intermediate terms do move the ground before S";
  EXPECT_LT(beforeS, 1e-2 * sPeak) << "no P pulse where the P pattern is nodal";
  EXPECT_NEAR(firstAbove(sv, 1e-2 * sPeak), ts, kTraceStep);
  EXPECT_NEAR(sv.t[sAt], ts, kTraceStep);
  EXPECT_GT(std::abs(glm::dot(glm::normalize(sv.v[sAt]), kE1)), 0.9999) << "S polarised along slip";
  // S carries more energy than P: far-field amplitude ratio (alpha / beta)^3 at equal pattern.
  EXPECT_NEAR(sPeak / pPeak, std::pow(s.vp / s.vs, 3.0), 0.02 * std::pow(s.vp / s.vs, 3.0));
}

TEST(QuakeArrivals, GaussianDisplacementPulsesPeakAtTravelTimePlusOnset) {
  QuakeSettings s = verticalStrikeSlip();
  s.duration = 0.01;
  const QuakeSource q(s);
  const double t0 = SourceTimeFunction1D(s.stf, s.duration).onset();
  const double tp = kFarDistance / s.vp, ts = kFarDistance / s.vs;
  const glm::dvec3 pRay = kFarDistance * glm::normalize(glm::dvec3(1.0, -1.0, 0.0));
  const Trace p = record(q, pRay, tp, tp + 2.0 * t0, kTraceStep);
  std::size_t at = 0;
  peakOf(p.u, &at);
  EXPECT_NEAR(p.t[at], tp + t0, kTraceStep);
  const Trace sv = record(q, kFarDistance * kE3, ts, ts + 2.0 * t0, kTraceStep);
  peakOf(sv.u, &at);
  EXPECT_NEAR(sv.t[at], ts + t0, kTraceStep);
  // Velocity is the derivative of a Gaussian: its peaks sit h / sqrt 2 either side.
  peakOf(p.v, &at);
  EXPECT_NEAR(std::abs(p.t[at] - (tp + t0)), s.duration / std::sqrt(2.0), kTraceStep);
}

// ---------------------------------------------------------------------------------------------
// Radiation pattern

TEST(QuakeField, FarFieldPFollowsSin2ThetaCosPhiWithNodalPlanes) {
  QuakeSettings s = verticalStrikeSlip();
  s.duration = 0.01;
  const QuakeSource q(s);
  constexpr double kR = 400e3;
  const double t0 = SourceTimeFunction1D(s.stf, s.duration).onset();
  // At the P moment-rate peak, long before S (49 s later): far P dominates; A&R 4.33 amplitude.
  const double t = kR / s.vp + t0;
  const double amplitude =
      s.moment / (4.0 * kPi * s.density * std::pow(s.vp, 3) * kR) / (s.duration * std::sqrt(kPi));
  int checkedRatios = 0, checkedNodes = 0;
  for (int it = 0; it <= 36; ++it) {
    for (int ip = 0; ip < 72; ++ip) {
      const double theta = it * 5.0 * kDeg, phi = ip * 5.0 * kDeg;
      const Spherical e = basis(theta, phi);
      const glm::dvec3 u = q.displacement(kR * e.r, t);
      const double pattern = std::sin(2 * theta) * std::cos(phi);
      const double radial = glm::dot(u, e.r);
      const glm::dvec3 transverse = u - radial * e.r;
      EXPECT_LT(norm(transverse), 1e-3 * amplitude) << "P is longitudinal";
      if (std::abs(pattern) > 0.05) {
        EXPECT_NEAR(radial / (amplitude * pattern), 1.0, 0.01)
            << "theta " << it * 5 << " phi " << ip * 5;
        ++checkedRatios;
      }
      // Fault plane (theta = 90) and auxiliary plane (phi = +-90, which contains theta = 0).
      if (it == 18 || ip == 18 || ip == 54 || it == 0 || it == 36) {
        EXPECT_LT(norm(u), 1e-3 * amplitude) << "nodal at theta " << it * 5 << " phi " << ip * 5;
        ++checkedNodes;
      }
    }
  }
  EXPECT_GT(checkedRatios, 1500);
  EXPECT_GT(checkedNodes, 250);
}

// ---------------------------------------------------------------------------------------------
// Velocity and displacement agree; symmetry; static offset

TEST(QuakeField, VelocityIsTheTimeDerivativeOfDisplacement) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), angle(0.0, 360.0), frac(0.0, 1.0);
  std::uniform_real_distribution<double> logR(std::log(5.0), std::log(5000.0));
  constexpr double kFdStep = 1e-5;
  constexpr int kPoints = 150;
  constexpr int kTimesPerPoint = 6;
  int checked = 0;
  for (SourceTimeFunction kind : {SourceTimeFunction::Gaussian, SourceTimeFunction::Brune}) {
    for (int n = 0; n < kPoints; ++n) {
      QuakeSettings s;
      s.stf = kind;
      s.strike = angle(rng);
      s.dip = angle(rng) / 4.0;
      s.rake = angle(rng) - 180.0;
      const QuakeSource q(s);
      glm::dvec3 dir(unit(rng), unit(rng), unit(rng));
      if (norm(dir) < 1e-3) continue;
      const double r = std::exp(logR(rng));
      const glm::dvec3 x = q.sourcePosition() + r * glm::normalize(dir);
      const double re = std::max(r, q.regularisationRadius());
      const double tp = re / s.vp, ts = re / s.vs;
      const double tEnd = ts + 12.0 * s.duration;
      double peak = 0.0;
      for (int i = 0; i <= 600; ++i) peak = std::max(peak, norm(q.velocity(x, tEnd * i / 600.0)));
      ASSERT_GT(peak, 0.0);
      for (int m = 0; m < kTimesPerPoint; ++m) {
        const double t = tp - 0.02 + (tEnd - tp + 0.02) * frac(rng);
        // Brune's moment acceleration jumps at each front; the FD straddling it is not a test.
        if (kind == SourceTimeFunction::Brune &&
            (std::abs(t - tp) < 3 * kFdStep || std::abs(t - ts) < 3 * kFdStep))
          continue;
        const glm::dvec3 fd =
            (q.displacement(x, t + kFdStep) - q.displacement(x, t - kFdStep)) / (2.0 * kFdStep);
        EXPECT_LT(norm(fd - q.velocity(x, t)), 1e-4 * peak)
            << "r " << r << " t " << t << " stf " << static_cast<int>(kind);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1500);
}

TEST(QuakeField, DoubleCoupleFieldIsOddUnderReflectionThroughTheSource) {
  QuakeSettings s;
  const QuakeSource q(s);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> c(-2500.0, 2500.0), time(0.0, 1.2);
  for (int i = 0; i < 500; ++i) {
    const glm::dvec3 d(c(rng), c(rng), c(rng) * 0.4);
    const double t = time(rng);
    const glm::dvec3 plus = q.displacement(q.sourcePosition() + d, t);
    const glm::dvec3 minus = q.displacement(q.sourcePosition() - d, t);
    EXPECT_LE(norm(plus + minus), 1e-9 * norm(plus) + 1e-300);
    const glm::dvec3 vPlus = q.velocity(q.sourcePosition() + d, t);
    const glm::dvec3 vMinus = q.velocity(q.sourcePosition() - d, t);
    EXPECT_LE(norm(vPlus + vMinus), 1e-9 * norm(vPlus) + 1e-300);
  }
}

// After both waves pass, the ground keeps a static offset ~ 1/r^2; from 4.32 with S = 1:
// u = M0/(4 pi rho r^2) [ (3/(2 beta^2) - 1/(2 alpha^2)) sin2theta cosphi r + A^FS / alpha^2 ].
// Checked at late times (where a naive by-parts near-field cancels t^2 terms) and close in.
TEST(QuakeField, LateDisplacementIsTheStaticOffsetAndVelocityVanishes) {
  for (SourceTimeFunction kind : {SourceTimeFunction::Gaussian, SourceTimeFunction::Brune}) {
    QuakeSettings s = verticalStrikeSlip();
    s.stf = kind;
    s.spacing = {1.0, 1.0, 1.0};
    const QuakeSource q(s);
    const double alpha = s.vp, beta = s.vs;
    for (double r : {0.6, 5.0, 80.0, 1500.0}) {
      const double theta = 1.1, phi = 0.4;
      const Spherical e = basis(theta, phi);
      const glm::dvec3 fs =
          std::cos(2 * theta) * std::cos(phi) * e.theta - std::cos(theta) * std::sin(phi) * e.phi;
      const glm::dvec3 want = s.moment / (4.0 * kPi * s.density * r * r) *
                              ((1.5 / (beta * beta) - 0.5 / (alpha * alpha)) * std::sin(2 * theta) *
                                   std::cos(phi) * e.r +
                               fs / (alpha * alpha));
      const double ts = r / beta;
      const double peakV = norm(q.velocity(r * e.r, ts + 4.0 * s.duration));
      for (double late : {3.0, 30.0, 1e3, 1e5}) {
        const double t = ts + late;
        EXPECT_LT(norm(q.displacement(r * e.r, t) - want), 1e-9 * norm(want))
            << "r " << r << " t " << t << " stf " << static_cast<int>(kind);
        EXPECT_LT(norm(q.velocity(r * e.r, t)), 1e-12 * peakV);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Finite everywhere

bool allFinite(const VectorField& f) {
  for (const glm::vec3& v : f.vectors)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return false;
  for (const glm::vec3& p : f.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
  return true;
}

TEST(QuakeFinite, DefaultGridIsFiniteAtAllTimes) {
  for (SourceTimeFunction kind : {SourceTimeFunction::Gaussian, SourceTimeFunction::Brune}) {
    QuakeSettings s;
    s.stf = kind;
    const QuakeSource q(s);
    for (double t : {-1.0, 0.0, 0.05, 0.2, 0.35, 1.0, 3.0, 1e4}) {
      const VectorField f = q.sample(t);
      EXPECT_EQ(f.vectors.size(), 56u * 34u * 24u);
      EXPECT_TRUE(allFinite(f)) << "t " << t;
    }
  }
}

TEST(QuakeFinite, SourceOnAGridPointGivesZeroThereAndFiniteNeighbours) {
  for (SourceTimeFunction kind : {SourceTimeFunction::Gaussian, SourceTimeFunction::Brune}) {
    QuakeSettings s;
    s.stf = kind;
    s.sourcePosition = GridGeometry{s.dims, s.origin, s.spacing}.position(20, 17, 11);
    const QuakeSource q(s);
    const std::size_t at = 20 + 56 * (17 + 34 * 11);
    for (double t : {0.0, 0.2, 0.35, 2.0}) {
      const VectorField f = q.sample(t);
      EXPECT_TRUE(allFinite(f));
      EXPECT_EQ(f.vectors[at], glm::vec3(0.0f));
      EXPECT_EQ(f.positions[at], glm::vec3(*s.sourcePosition));
    }
    EXPECT_GT(glm::length(q.sample(0.2).vectors[at + 1]), 0.0f);
  }
}

TEST(QuakeFinite, RegularisedNearTheSourceAndZeroAtIt) {
  const QuakeSettings s;
  const QuakeSource q(s);
  const glm::dvec3 src = q.sourcePosition();
  const glm::dvec3 dir = glm::normalize(glm::dvec3(0.3, -0.8, 0.5));
  for (double t : {0.1, 0.2, 0.3}) {
    EXPECT_EQ(q.displacement(src, t), glm::dvec3(0.0));
    EXPECT_EQ(q.velocity(src, t), glm::dvec3(0.0));
    // Points inside the sphere see the field on it in their own direction (the direction the
    // rounded position really has: at 1e-9 m from a source near x = 2750 that is ~1e-4 off).
    for (double r : {0.5 * q.regularisationRadius(), 1e-3, 1e-9}) {
      const glm::dvec3 x = src + r * dir;
      const glm::dvec3 onSphere =
          q.velocity(src + q.regularisationRadius() * glm::normalize(x - src), t);
      ASSERT_GT(norm(onSphere), 0.0);
      EXPECT_LT(norm(q.velocity(x, t) - onSphere), 1e-9 * norm(onSphere)) << "r " << r;
    }
  }
  // Offsets far below double resolution of the position still give a direction, not 0/0.
  const QuakeSource atOrigin(verticalStrikeSlip());
  for (double r : {1e-9, 1e-200, 1e-310}) {
    const glm::dvec3 v = atOrigin.velocity(r * dir, 0.2);
    EXPECT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) << r;
    EXPECT_GT(norm(v), 0.0) << r;
  }
}

TEST(QuakeFinite, ExtremeButValidParametersStayFinite) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> c(-4000.0, 4000.0), time(-1.0, 10.0);
  std::vector<QuakeSettings> cases;
  for (double duration : {1e-9, 1e-3, 10.0, 1e4}) {
    for (double ratio : {1.0 + 1e-12, 1.7, 100.0}) {
      for (SourceTimeFunction kind : {SourceTimeFunction::Gaussian, SourceTimeFunction::Brune}) {
        QuakeSettings s;
        s.stf = kind;
        s.duration = duration;
        s.vs = 3000.0;
        s.vp = s.vs * ratio;
        s.density = duration < 1e-6 ? 1.0 : 1e5;
        cases.push_back(s);
      }
    }
  }
  for (const QuakeSettings& s : cases) {
    const QuakeSource q(s);
    for (int i = 0; i < 200; ++i) {
      const glm::dvec3 x =
          q.sourcePosition() + glm::dvec3(c(rng), c(rng), c(rng)) * (i % 4 == 0 ? 1e-6 : 1.0);
      const double t = i % 5 == 0 ? x.x / s.vs : time(rng);
      for (const glm::dvec3& v : {q.displacement(x, t), q.velocity(x, t)})
        ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z))
            << "duration " << s.duration << " vp/vs " << s.vp / s.vs;
    }
  }
}

// Valid for the parser (every value positive, vs < vp) yet far outside double's comfortable
// range: intermediates overflow or underflow in double. The answer may saturate to +-inf where
// it truly exceeds the double range, but it is never NaN.
TEST(QuakeFinite, AbsurdButValidParametersNeverGiveNaN) {
  std::vector<QuakeSettings> cases;
  const auto add = [&](auto change) {
    for (SourceTimeFunction kind : {SourceTimeFunction::Gaussian, SourceTimeFunction::Brune}) {
      QuakeSettings s;
      s.stf = kind;
      change(s);
      cases.push_back(s);
    }
  };
  add([](QuakeSettings& s) { s.duration = 1e-300; });
  add([](QuakeSettings& s) { s.duration = 1e300; });
  add([](QuakeSettings& s) { s.density = 1e-300; });
  add([](QuakeSettings& s) { s.moment = 1e300; });
  add([](QuakeSettings& s) {
    s.vs = 1e-300;
    s.vp = 2e-300;
  });
  add([](QuakeSettings& s) {
    s.vs = 1.0;
    s.vp = 1e300;
  });
  add([](QuakeSettings& s) { s.spacing = glm::dvec3(1e-300); });
  add([](QuakeSettings& s) {
    s.spacing = glm::dvec3(1e300);
    s.dims = {3, 3, 3};
  });
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), logT(-300.0, 300.0);
  for (const QuakeSettings& s : cases) {
    const QuakeSource q(s);
    const double scaleR = std::max(q.regularisationRadius(), 1.0);
    for (int i = 0; i < 200; ++i) {
      const glm::dvec3 x =
          q.sourcePosition() + glm::dvec3(unit(rng), unit(rng), unit(rng)) * scaleR * 3.0;
      const double t = (i % 2 == 0 ? 1.0 : -1.0) * std::pow(10.0, logT(rng));
      for (const glm::dvec3& v : {q.displacement(x, t), q.velocity(x, t)})
        ASSERT_FALSE(std::isnan(v.x) || std::isnan(v.y) || std::isnan(v.z))
            << "duration " << s.duration << " density " << s.density << " vs " << s.vs
            << " spacing " << s.spacing.x << " t " << t;
    }
    for (const glm::vec3& v : q.sample(s.duration).vectors)
      ASSERT_FALSE(std::isnan(v.x) || std::isnan(v.y) || std::isnan(v.z));
  }
}

// Where double overflows only inside (M0 / (4 pi rho) = 8e308 here) but the field itself is
// representable, the extended-range evaluation gives it exactly: u scales with M0 / rho.
TEST(QuakeFinite, OverflowingIntermediatesStillGiveTheScaledField) {
  const QuakeSettings base;
  QuakeSettings huge = base;
  huge.moment = 1e300;
  huge.density = 1e-10;
  const double factor = (huge.moment / base.moment) * (base.density / huge.density);  // 2.7e298
  const QuakeSource q(base), h(huge);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> c(-2000.0, 2000.0), time(0.1, 1.0);
  int checked = 0;
  for (int i = 0; i < 100; ++i) {
    const glm::dvec3 x = q.sourcePosition() + glm::dvec3(c(rng), c(rng), c(rng));
    const double t = time(rng);
    const glm::dvec3 u = q.displacement(x, t), v = q.velocity(x, t);
    if (norm(u) == 0.0 || norm(v) == 0.0 || norm(u) > 1e-3 * DBL_MAX / factor ||
        norm(v) > 1e-3 * DBL_MAX / factor)
      continue;
    // Compare after dividing by the factor: squaring 1e295 for a norm would overflow.
    EXPECT_LT(norm(h.displacement(x, t) / factor - u), 1e-12 * norm(u));
    EXPECT_LT(norm(h.velocity(x, t) / factor - v), 1e-12 * norm(v));
    ++checked;
  }
  EXPECT_GT(checked, 80);
}

}  // namespace
}  // namespace gt::scene
