#include "scene/quake_source.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace gt::scene {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadiansPerDegree = kPi / 180.0;

// The Gaussian moment-rate pulse is centred this many half-widths after t = 0. At t = 0 the rate
// is then exp(-16) = 1.1e-7 of its peak, so a scene that starts its clock at 0 misses no
// visible part of the rupture, and the wavefield at t = 0 is zero for display purposes.
constexpr double kGaussianOnsetHalfWidths = 4.0;
// Beyond |u| = 27, exp(-u^2) and erfc(|u|) are below 1e-316 (denormal or zero): the pulse is
// over or not yet begun. Returning the ramp there also keeps inf * 0 out of the tails when t / h
// overflows for a tiny duration.
constexpr double kGaussianNegligibleU = 27.0;
// Brune near onset, x = t / tau < 1: S, F and K start as x^2 / 2, x^3 / 6, x^4 / 24, which the
// closed forms reach only by cancelling terms of order 1; their Taylor series converge fast there
// (terms ~ k x^k / k!) and keep full relative accuracy. Past x = 1 the closed forms are fine.
constexpr double kBruneSeriesBelow = 1.0;
constexpr int kBruneSeriesTerms = 24;  // last term <= 24 / 24! = 4e-23 of an O(1e-2) sum
// Brune's ramp-plus-tail split is used from one corner time on. Earlier the tails (up to 2 tau,
// 3 tau^2) would cancel against the ramp down to the tiny S, F, K just after onset, which the
// direct values, still small there, give without cancellation.
constexpr double kBruneSplitCornerTimes = 1.0;
// The field is singular at the source. Half the smallest spacing is the largest radius whose
// ball can hold at most one grid point (two grid points are at least one spacing apart), so the
// clamp changes only the source's own grid point or the one point nearest it, never the pattern
// between grid points; without it that point's 1/r^4 near field would swamp the colour range.
constexpr double kRegularisationFraction = 0.5;

}  // namespace

SourceTimeFunction1D::SourceTimeFunction1D(SourceTimeFunction kind, double duration)
    : kind_(kind), duration_(duration) {
  if (kind_ == SourceTimeFunction::Gaussian) {
    onset_ = kGaussianOnsetHalfWidths * duration_;
    split_ = onset_;
  } else {
    onset_ = 0.0;
    split_ = kBruneSplitCornerTimes * duration_;
  }
}

template <class Real>
SourceTimeFunction1D::Values<Real> SourceTimeFunction1D::evaluate(Real t) const {
  constexpr Real kInvSqrtPi = std::numbers::inv_sqrtpi_v<Real>;
  Values<Real> v;
  const Real h = duration_;
  if (kind_ == SourceTimeFunction::Gaussian) {
    // A step / ramp at the pulse centre plus tails built from erfc(|u|), even or odd in u, so
    // both tails keep full relative accuracy: erf-based forms would leave eps * |t - t0| of noise
    // before the onset, where the field must stay quiet. K is normalised to K(-inf) = 0; after
    // the centre K = dt^2 / 2 + h^2 / 4 - tailK (h^2 / 4: half the variance h^2 / 2 of the pulse).
    const Real dt = t - onset_;
    const Real u = dt / h;
    const Real au = std::abs(u);
    v.late = t > split_;
    const Real ramp = v.late ? dt : 0.0;
    const Real quadratic = v.late ? 0.5 * dt * dt + 0.25 * h * h : 0.0;
    if (!(au < kGaussianNegligibleU)) {
      v.moment = v.late ? 1.0 : 0.0;
      v.integral = ramp;
      v.integral2 = quadratic;
      return v;
    }
    const Real g = std::exp(-u * u);
    const Real ec = std::erfc(au);
    const Real tailS = 0.5 * ec;
    const Real tailF = 0.5 * h * (g * kInvSqrtPi - au * ec);
    const Real tailK = 0.5 * h * h * ((2.0 * u * u + 1.0) * 0.25 * ec - 0.5 * au * g * kInvSqrtPi);
    v.rate = g * kInvSqrtPi / h;
    v.rateDerivative = -2.0 * u * g * kInvSqrtPi / (h * h);
    v.rateSecondDerivative = (4.0 * u * u - 2.0) * g * kInvSqrtPi / (h * h * h);
    if (v.late) {
      v.moment = 1.0 - tailS;
      v.integral = ramp + tailF;
      v.integral2 = quadratic - tailK;
      v.tailMoment = -tailS;
      v.tailIntegral = tailF;
      v.tailIntegral2 = -tailK;
    } else {
      v.moment = tailS;
      v.integral = tailF;
      v.integral2 = tailK;
    }
    return v;
  }
  // Brune: causal, so everything is exactly zero up to t = 0.
  if (!(t > 0.0)) return v;
  const Real x = t / h;
  const Real e = std::exp(-x);
  v.rate = x * e / h;
  v.rateDerivative = (1.0 - x) * e / (h * h);
  v.rateSecondDerivative = (x - 2.0) * e / (h * h * h);
  if (x < kBruneSeriesBelow) {
    // S = sum_{k>=2} (-1)^k (k-1) x^k/k!, F/tau = sum_{k>=3} (-1)^(k+1) (k-2) x^k/k!,
    // K/tau^2 = sum_{k>=4} (-1)^k (k-3) x^k/k!  (expand e^-x in the closed forms below).
    Real term = -x;  // (-1)^k x^k / k!, from k = 1
    Real sumS = 0.0, sumF = 0.0, sumK = 0.0;
    for (int k = 2; k <= kBruneSeriesTerms; ++k) {
      term *= -x / k;
      sumS += (k - 1) * term;
      sumF -= (k - 2) * term;  // zero at k = 2
      if (k >= 4) sumK += (k - 3) * term;
    }
    v.moment = sumS;
    v.integral = h * sumF;
    v.integral2 = h * h * sumK;
  } else {
    v.moment = 1.0 - (1.0 + x) * e;
    v.integral = h * (x - 2.0 + (2.0 + x) * e);
    v.integral2 = h * h * (0.5 * x * x - 2.0 * x + 3.0 - (3.0 + x) * e);
  }
  // Ramp of the finished source: S = 1, F = t - 2 tau (2 tau: the moment-rate centroid),
  // K = t^2/2 - 2 tau t + 3 tau^2; the tails are what the e^-x terms add to it.
  v.late = t >= split_;
  if (v.late) {
    v.tailMoment = -(1.0 + x) * e;
    v.tailIntegral = h * (2.0 + x) * e;
    v.tailIntegral2 = -h * h * (3.0 + x) * e;
  }
  return v;
}

double SourceTimeFunction1D::moment(double t) const {
  return evaluate<double>(t).moment;
}
double SourceTimeFunction1D::rate(double t) const {
  return evaluate<double>(t).rate;
}
double SourceTimeFunction1D::rateDerivative(double t) const {
  return evaluate<double>(t).rateDerivative;
}
double SourceTimeFunction1D::rateSecondDerivative(double t) const {
  return evaluate<double>(t).rateSecondDerivative;
}
double SourceTimeFunction1D::integral(double t) const {
  return evaluate<double>(t).integral;
}
double SourceTimeFunction1D::integral2(double t) const {
  return evaluate<double>(t).integral2;
}
double SourceTimeFunction1D::onset() const {
  return onset_;
}

QuakeSource::QuakeSource(const QuakeSettings& settings, double timeStart, double timeStep)
    : settings_(settings),
      stf_(settings.stf, settings.duration),
      timeStart_(timeStart),
      timeStep_(timeStep) {
  const double strike = settings.strike * kRadiansPerDegree;
  const double dip = settings.dip * kRadiansPerDegree;
  const double rake = settings.rake * kRadiansPerDegree;
  // Fault normal and slip in Aki & Richards' north-east-down frame (eq. 4.88, Box 4.4).
  const glm::dvec3 normalNed(-std::sin(dip) * std::sin(strike), std::sin(dip) * std::cos(strike),
                             -std::cos(dip));
  const glm::dvec3 slipNed(
      std::cos(rake) * std::cos(strike) + std::cos(dip) * std::sin(rake) * std::sin(strike),
      std::cos(rake) * std::sin(strike) - std::cos(dip) * std::sin(rake) * std::cos(strike),
      -std::sin(rake) * std::sin(dip));
  // North-east-down to east-north-up is a proper rotation, so the tensor transforms with it.
  const auto toScene = [](const glm::dvec3& ned) { return glm::dvec3(ned.y, ned.x, -ned.z); };
  const glm::dvec3 normal = toScene(normalNed);
  const glm::dvec3 slip = toScene(slipNed);
  unitMoment_ = glm::outerProduct(slip, normal) + glm::outerProduct(normal, slip);

  const GridGeometry g = grid();
  source_ = settings.sourcePosition.value_or(g.origin +
                                             glm::dvec3(g.dims - glm::ivec3(1)) * g.spacing * 0.5);
  rMin_ = kRegularisationFraction * std::min({g.spacing.x, g.spacing.y, g.spacing.z});
}

GridGeometry QuakeSource::grid() const {
  return GridGeometry{settings_.dims, settings_.origin, settings_.spacing};
}

// A&R eq. 4.29 with the moment tensor contracted against the direction once: with w = m gamma,
// c = gamma . w and tr = trace(m), every term is a combination of gamma and w, e.g.
// (6 g_n g_p g_q - g_n d_pq - g_p d_nq - g_q d_np) m_pq = (6c - tr) gamma_n - 2 w_n.
template <int Derivative, class Real>
glm::vec<3, Real> QuakeSource::fieldIn(const glm::dvec3& x, double time) const {
  static_assert(Derivative >= 0 && Derivative <= 2);
  using Vec = glm::vec<3, Real>;
  const glm::dvec3 d = x - source_;
  // Normalise through the largest component so that even a denormal offset yields a unit
  // direction instead of underflowing to 0/0.
  const double largest = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)});
  if (largest == 0.0) return Vec(0);
  const glm::dvec3 scaled = d / largest;
  const double scaledLength = glm::length(scaled);
  const Vec gamma = Vec(scaled / scaledLength);
  const Real r = std::max(largest * scaledLength, rMin_);

  const glm::mat<3, 3, Real> m(unitMoment_);
  const Vec w = m * gamma;
  const Real c = glm::dot(gamma, w);
  const Real tr = m[0][0] + m[1][1] + m[2][2];
  const Vec nearPattern = (Real(15) * c - Real(3) * tr) * gamma - Real(6) * w;
  const Vec interPPattern = (Real(6) * c - tr) * gamma - Real(2) * w;
  const Vec interSPattern = -((Real(6) * c - tr) * gamma - Real(3) * w);
  const Vec farPPattern = c * gamma;
  const Vec farSPattern = w - c * gamma;

  const Real alpha = settings_.vp;
  const Real beta = settings_.vs;
  const Real a = r / alpha;
  const Real b = r / beta;
  const auto p = stf_.evaluate<Real>(time - a);
  const auto s = stf_.evaluate<Real>(time - b);

  // The near-field lag integral I = int_a^b tau S(t - tau) dtau is, by parts,
  // a F(t-a) - b F(t-b) + K(t-a) - K(t-b); its time derivative replaces F by S and K by F.
  // Once both ends of the window are late, the ramp parts of S, F, K integrate exactly to
  // (b^2 - a^2) / 2 (and 0 for the derivative), and only the tails enter: the direct form would
  // cancel F, K ~ t^2 down to a result ~ b^2, losing all digits at large t.
  const bool late = s.late;  // implies p.late: t - a >= t - b
  Real nearHistory, interP, interS, farP, farS;
  if constexpr (Derivative == 0) {
    nearHistory = late ? 0.5 * (b - a) * (b + a) + (a * p.tailIntegral - b * s.tailIntegral) +
                             (p.tailIntegral2 - s.tailIntegral2)
                       : a * p.integral - b * s.integral + (p.integral2 - s.integral2);
    interP = p.moment;
    interS = s.moment;
    farP = p.rate;
    farS = s.rate;
  } else if constexpr (Derivative == 1) {
    nearHistory = late ? (a * p.tailMoment - b * s.tailMoment) + (p.tailIntegral - s.tailIntegral)
                       : a * p.moment - b * s.moment + (p.integral - s.integral);
    interP = p.rate;
    interS = s.rate;
    farP = p.rateDerivative;
    farS = s.rateDerivative;
  } else {
    // Once more: F becomes S and S becomes its rate; late, S = 1 + tail and the ones cancel.
    nearHistory =
        a * p.rate - b * s.rate + (late ? p.tailMoment - s.tailMoment : p.moment - s.moment);
    interP = p.rateDerivative;
    interS = s.rateDerivative;
    farP = p.rateSecondDerivative;
    farS = s.rateSecondDerivative;
  }

  const Real r2 = r * r;
  const Real scale = settings_.moment / (Real(4) * std::numbers::pi_v<Real> * settings_.density);
  return scale * (nearPattern * (nearHistory / (r2 * r2)) +
                  interPPattern * (interP / (alpha * alpha * r2)) +
                  interSPattern * (interS / (beta * beta * r2)) +
                  farPPattern * (farP / (alpha * alpha * alpha * r)) +
                  farSPattern * (farS / (beta * beta * beta * r)));
}

template <int Derivative>
glm::dvec3 QuakeSource::field(const glm::dvec3& x, double time) const {
  const glm::dvec3 u = fieldIn<Derivative, double>(x, time);
  if (std::isfinite(u.x) && std::isfinite(u.y) && std::isfinite(u.z)) return u;
  // Beyond +-DBL_MAX the cast gives +-inf; it never gives NaN.
  return glm::dvec3(fieldIn<Derivative, long double>(x, time));
}

glm::dvec3 QuakeSource::displacement(const glm::dvec3& x, double time) const {
  return field<0>(x, time);
}

glm::dvec3 QuakeSource::velocity(const glm::dvec3& x, double time) const {
  return field<1>(x, time);
}

glm::dvec3 QuakeSource::acceleration(const glm::dvec3& x, double time) const {
  return field<2>(x, time);
}

VectorField QuakeSource::sample(double time) const {
  const GridGeometry g = grid();
  VectorField out;
  out.positions.resize(g.pointCount());
  out.vectors.resize(g.pointCount());
  // Each point is independent and written to its own slot: the result does not depend on how
  // the planes are split among threads.
  tbb::parallel_for(0, g.dims.z, [&](int k) {
    std::size_t index = static_cast<std::size_t>(k) * static_cast<std::size_t>(g.dims.x) *
                        static_cast<std::size_t>(g.dims.y);
    for (int j = 0; j < g.dims.y; ++j) {
      for (int i = 0; i < g.dims.x; ++i, ++index) {
        const glm::dvec3 x = g.position(i, j, k);
        out.positions[index] = glm::vec3(x);
        out.vectors[index] = glm::vec3(field<1>(x, time));
      }
    }
  });
  if (settings_.basin.enabled) {
    NamedScalar vs{"vs", std::vector<float>(g.pointCount())};
    tbb::parallel_for(std::size_t{0}, g.pointCount(), [&](std::size_t i) {
      vs.values[i] = static_cast<float>(basinVs(glm::dvec3(out.positions[i])));
    });
    out.scalars.push_back(std::move(vs));
  }
  out.grid = g;
  out.time = time;
  return out;
}

double QuakeSource::basinVs(const glm::dvec3& x) const {
  const BasinSettings& b = settings_.basin;
  const GridGeometry g = grid();
  const glm::dvec3 top = g.position(g.dims.x - 1, g.dims.y - 1, g.dims.z - 1);
  const glm::dvec3 extent = glm::abs(top - g.origin);
  const glm::dvec2 centre = b.center.value_or(0.5 * (glm::dvec2(g.origin) + glm::dvec2(top)));
  const glm::dvec2 radii = b.radii.value_or(kBasinRadiusFraction * glm::dvec2(extent));
  const double bowlDepth = b.depth.value_or(kBasinDepthFraction * extent.z);
  const double below = std::max(std::max(top.z, g.origin.z) - x.z, 0.0);
  const glm::dvec2 u = (glm::dvec2(x) - centre) / glm::max(radii, glm::dvec2(1e-300));
  const double floorDepth = bowlDepth * std::sqrt(std::max(0.0, 1.0 - glm::dot(u, u)));
  if (below < floorDepth) return b.vsSurface + (b.vsFloor - b.vsSurface) * (below / floorDepth);
  const double fraction = extent.z > 0.0 ? below / extent.z : 0.0;
  return b.vsRock + (settings_.vs - b.vsRock) * fraction;
}

VectorField QuakeSource::timestep(std::int64_t k) const {
  return sample(timeStart_ + static_cast<double>(k) * timeStep_);
}

}  // namespace gt::scene
