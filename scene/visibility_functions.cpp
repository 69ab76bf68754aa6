// Visibility functions of thesis §2.5.2–§2.5.4 and colour jitter of §3.4; see the header for
// the formulas, parameters and proposed scene keys.
#include "scene/visibility_functions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "scene/point_hash.h"

namespace gt::scene {
namespace {

// Finite results in [0, 1]; anything else hides the glyph (header: non-finite gives 0).
float unitOrZero(double v) {
  return std::isfinite(v) ? static_cast<float>(std::clamp(v, 0.0, 1.0)) : 0.0f;
}

std::string describe(const glm::dvec2& p) {
  std::ostringstream s;
  s << '(' << p.x << ", " << p.y << ')';
  return s.str();
}

// ---- Bézier ----

struct CurvePoint {
  glm::dvec2 position;
  glm::dvec2 derivative;  // d/dt
};

// de Casteljau: stable for t in [0, 1] (convex combinations only), and its second-to-last
// level gives the derivative n·(Q1 − Q0) for free, which Newton's method needs.
CurvePoint evaluate(const std::vector<glm::dvec2>& points, double t) {
  std::array<glm::dvec2, kBezierMaxPoints> q{};
  const std::size_t count = std::min(points.size(), kBezierMaxPoints);
  std::copy_n(points.begin(), count, q.begin());
  if (count == 1) return {q[0], glm::dvec2(0.0)};
  for (std::size_t level = count - 1; level > 1; --level) {
    for (std::size_t i = 0; i < level; ++i) q[i] = (1.0 - t) * q[i] + t * q[i + 1];
  }
  return {(1.0 - t) * q[0] + t * q[1], static_cast<double>(count - 1) * (q[1] - q[0])};
}

// ---- hashing ----

// Separates colour jitter's stream from jitterOffset's splitmix(seed ^ splitmix(index)), which
// would otherwise make a glyph's brightness a function of its x offset.
constexpr std::uint64_t kColorJitterStream = 0xc0104a7e5b1e2d3fULL;

float factorFromHash(std::uint64_t h, double amount) {
  // Midpoints of 2^53 equal cells: u is symmetric about 0 on (−1, 1), so the mean factor is 1.
  const double u01 = (static_cast<double>(h >> 11) + 0.5) * 0x1p-53;
  return static_cast<float>(1.0 + amount * (2.0 * u01 - 1.0));
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string validateBezier(const BezierParams& params) {
  const std::vector<glm::dvec2>& p = params.points;
  if (p.size() < kBezierMinPoints || p.size() > kBezierMaxPoints) {
    return "a Bézier visibility curve needs " + std::to_string(kBezierMinPoints) + " to " +
           std::to_string(kBezierMaxPoints) + " control points, got " + std::to_string(p.size());
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string which = "control point " + std::to_string(i + 1);
    if (!std::isfinite(p[i].x) || !std::isfinite(p[i].y)) return which + " is not finite";
    if (p[i].x < 0.0 || p[i].x > 1.0 || p[i].y < 0.0 || p[i].y > 1.0) {
      return which + " " + describe(p[i]) +
             " lies outside the unit square: x (normalized magnitude) and y (visibility) must "
             "be in [0, 1]";
    }
  }
  if (p.front().x != 0.0) {
    return "the first control point " + describe(p.front()) +
           " must have x = 0, so that the curve starts at magnitude 0";
  }
  if (p.back().x != 1.0) {
    return "the last control point " + describe(p.back()) +
           " must have x = 1, so that the curve ends at magnitude_max";
  }
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (p[i].x < p[i - 1].x) {
      return "control point " + std::to_string(i + 1) + " " + describe(p[i]) +
             " lies left of control point " + std::to_string(i) + " " + describe(p[i - 1]) +
             ": x must not decrease from one control point to the next, or the curve could "
             "give one magnitude two visibilities";
    }
  }
  return "";
}

float bezierVisibility(double normalizedMagnitude, const BezierParams& params) {
  const std::vector<glm::dvec2>& points = params.points;
  if (points.empty() || std::isnan(normalizedMagnitude)) return 0.0f;
  const double x = std::clamp(normalizedMagnitude, 0.0, 1.0);
  if (x <= points.front().x) return unitOrZero(points.front().y);
  if (x >= points.back().x) return unitOrZero(points.back().y);

  // x(t) is increasing with x(0) < x < x(1): keep [lo, hi] bracketing the root, take Newton's
  // step when it stays inside, bisect otherwise. t = x starts at the root for an evenly spaced
  // (linear) x and close to it for most sketches.
  double lo = 0.0;
  double hi = 1.0;
  double t = x;
  constexpr int kMaxIterations = 100;  // bisection alone reaches 1e-30 in 100
  constexpr double kTolerance = 1e-15;
  for (int it = 0; it < kMaxIterations; ++it) {
    const CurvePoint c = evaluate(points, t);
    const double f = c.position.x - x;
    if (std::abs(f) <= kTolerance) break;
    (f < 0.0 ? lo : hi) = t;
    if (hi - lo <= kTolerance) break;
    const double newton = t - f / c.derivative.x;
    t = (newton > lo && newton < hi) ? newton : 0.5 * (lo + hi);
  }
  return unitOrZero(evaluate(points, t).position.y);
}

// ---------------------------------------------------------------------------------------------

std::string validateLinearHistory(const LinearHistoryParams& params) {
  if (!std::isfinite(params.p) || !(params.p > 0.0)) {
    return "the linear-history exponent p must be a finite number > 0, got " +
           std::to_string(params.p);
  }
  if (!std::isfinite(params.s) || params.s < 0.0) {
    return "the linear-history gain s must be a finite number >= 0, got " +
           std::to_string(params.s);
  }
  if (!std::isfinite(params.c)) {
    return "the linear-history offset c must be finite, got " + std::to_string(params.c);
  }
  return "";
}

double linearHistoryPrediction(double twoBack, double oneBack) {
  return 2.0 * oneBack - twoBack;
}

float linearHistoryVisibility(double twoBack, double oneBack, double current,
                              const LinearHistoryParams& params) {
  const double d = current - linearHistoryPrediction(twoBack, oneBack);
  return unitOrZero(std::pow(std::abs(d), params.p) * params.s + params.c);
}

// ---------------------------------------------------------------------------------------------

std::optional<SphericalAngles> sphericalAngles(const glm::vec3& v) {
  // + 0.0 turns x = −0 into +0: atan2(±0, −0) is ±π where atan2(±0, +0) is ±0, which would
  // make the undefined azimuth of (0, 0, z) depend on the sign of a zero.
  const double x = static_cast<double>(v.x) + 0.0;
  const double y = static_cast<double>(v.y);
  const double z = static_cast<double>(v.z);
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return std::nullopt;
  if (x == 0.0 && y == 0.0 && z == 0.0) return std::nullopt;
  return SphericalAngles{std::atan2(std::hypot(x, y), z), std::atan2(y, x)};
}

float orientationDifferenceVisibility(const glm::vec3& previous, const glm::vec3& current,
                                      const OrientationDifferenceParams& params) {
  const std::optional<SphericalAngles> a = sphericalAngles(previous);
  const std::optional<SphericalAngles> b = sphericalAngles(current);
  if (!a || !b) return 0.0f;
  if (params.metric == OrientationMetric::Angle) {
    const glm::dvec3 p(previous);
    const glm::dvec3 q(current);
    // atan2(|p × q|, p · q): accurate for nearly equal and nearly opposite vectors alike,
    // where acos of the normalized dot product loses half the digits.
    const glm::dvec3 cross(p.y * q.z - p.z * q.y, p.z * q.x - p.x * q.z, p.x * q.y - p.y * q.x);
    const double angle =
        std::atan2(std::hypot(cross.x, cross.y, cross.z), p.x * q.x + p.y * q.y + p.z * q.z);
    return unitOrZero(angle / std::numbers::pi);
  }
  const double dPolar = b->polar - a->polar;
  double dAzimuth = std::abs(b->azimuth - a->azimuth);  // in [0, 2π]
  if (dAzimuth > std::numbers::pi) dAzimuth = 2.0 * std::numbers::pi - dAzimuth;
  return unitOrZero(std::hypot(dPolar, dAzimuth) / kOrientationSphericalMax);
}

// ---------------------------------------------------------------------------------------------

std::string validateColorJitter(const ColorJitterParams& params) {
  if (!std::isfinite(params.amount) || params.amount < 0.0 ||
      params.amount > kColorJitterMaxAmount) {
    return "color_jitter must be in [0, 1] (the brightness varies by up to ± that fraction), "
           "got " +
           std::to_string(params.amount);
  }
  return "";
}

float colorJitterFactor(std::uint64_t pointIndex, std::uint64_t seed, double amount) {
  return factorFromHash(splitmix(splitmix(pointIndex) ^ splitmix(seed ^ kColorJitterStream)),
                        amount);
}

float colorJitterFactor(const glm::ivec3& gridIndex, std::uint64_t seed, double amount) {
  // Chained hashes rather than (i, j, k) packed into one word, which would wrap on large grids.
  std::uint64_t h = splitmix(seed ^ kColorJitterStream);
  h = splitmix(h ^ static_cast<std::uint32_t>(gridIndex.x));
  h = splitmix(h ^ static_cast<std::uint32_t>(gridIndex.y));
  h = splitmix(h ^ static_cast<std::uint32_t>(gridIndex.z));
  return factorFromHash(h, amount);
}

}  // namespace gt::scene
