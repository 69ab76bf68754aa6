// The temporal filters (scene/time_series.h), frame selection (scene/data_source.h) and the
// filter chain (scene/filter_chain.h), against analytic ground truths.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "scene/data_source.h"
#include "scene/field_reader.h"
#include "scene/field_stats.h"
#include "scene/filter_chain.h"
#include "scene/quake_source.h"
#include "scene/time_series.h"

namespace gt::scene {
namespace {

// A file-like source whose timestep k holds v(x, t) = f(t) · (1, 2, 3) on a small grid, with
// t = k (time_start 0, time_step 1), and that counts its reads.
class PolynomialSource final : public DataSource {
 public:
  PolynomialSource(std::size_t count, double a, double b, double c)
      : count_(count), a_(a), b_(b), c_(c) {}
  std::optional<std::size_t> timestepCount() const override { return count_; }
  VectorField timestep(std::int64_t k) const override {
    ++reads;
    const auto t = static_cast<double>(k);
    VectorField f;
    f.grid = GridGeometry{{3, 2, 2}, glm::dvec3(0.0), glm::dvec3(1.0)};
    for (std::size_t i = 0; i < f.grid->pointCount(); ++i) {
      const glm::ivec3 ijk = f.grid->index(i);
      f.positions.emplace_back(f.grid->position(ijk.x, ijk.y, ijk.z));
      f.vectors.push_back(glm::vec3(value(t) * glm::dvec3(1.0, 2.0, 3.0)));
    }
    f.time = t;
    return f;
  }
  VectorField sample(double) const override { throw std::logic_error("file-like"); }
  double value(double t) const { return a_ + b_ * t + c_ * t * t; }
  mutable std::size_t reads = 0;

 private:
  std::size_t count_;
  double a_, b_, c_;
};

DataSettings fileAxis() {
  DataSettings d;
  d.source = DataSourceKind::Raw;  // only the axis is read by what is under test
  d.timeStart = 0.0;
  d.timeStep = 1.0;
  return d;
}

FrameTime atStep(std::int64_t k) {
  return FrameTime{k, static_cast<double>(k)};
}

TEST(FrameTime, FileSourcesLandOnTheNearestTimestep) {
  PolynomialSource source(5, 0, 1, 0);
  DataSettings d = fileAxis();
  d.timeStart = 10.0;
  d.timeStep = 0.5;
  d.time = 11.2;  // step position 2.4
  FrameTime f = resolveFrameTime(d, source);
  ASSERT_TRUE(f.timestep);
  EXPECT_EQ(*f.timestep, 2);
  EXPECT_DOUBLE_EQ(f.time, 11.0);
  d.time = 11.25;  // exactly between 2 and 3: the earlier
  EXPECT_EQ(*resolveFrameTime(d, source).timestep, 2);
  d.time = 12.2;  // 4.4: rounds to the last
  EXPECT_EQ(*resolveFrameTime(d, source).timestep, 4);
  d.time = 12.3;  // 4.6: past the last by more than half a step
  try {
    resolveFrameTime(d, source);
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(
        std::string(e.what()).find("data.time: 12.3 is outside the series; allowed: 10 to 12"),
        std::string::npos)
        << e.what();
  }
  d.timestep = 5;
  try {
    resolveFrameTime(d, source);
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(
        std::string(e.what()).find("data.timestep: 5 is past the last timestep; allowed: 0 to 4"),
        std::string::npos)
        << e.what();
  }
}

TEST(FrameTime, TheQuakeTakesItsTimeExactlyOrTheTimestepsTime) {
  const QuakeSource quake(QuakeSettings{}, 0.25, 0.01);
  DataSettings d;
  d.time = 0.3333;
  FrameTime f = resolveFrameTime(d, quake);
  EXPECT_FALSE(f.timestep);
  EXPECT_EQ(f.time, 0.3333);
  d.timestep = 7;
  d.timeStart = 0.25;
  d.timeStep = 0.01;
  f = resolveFrameTime(d, quake);
  EXPECT_EQ(*f.timestep, 7);
  EXPECT_DOUBLE_EQ(f.time, 0.32);
}

TEST(TimeSeries, AccelerationIsCentralInsideAndOneSidedAtTheEnds) {
  // v = t² · w: central differences are exact for quadratics (2t), one-sided ones give
  // (k² − (k−1)²) = 2k − 1 at the last step and 1 at the first.
  PolynomialSource source(6, 0.0, 0.0, 1.0);
  TimeSeries series(source, fileAxis());
  const glm::vec3 w(1, 2, 3);
  for (std::int64_t k = 1; k < 5; ++k) {
    const auto a = series.acceleration(atStep(k));
    for (const glm::vec3& v : a) EXPECT_EQ(v, static_cast<float>(2 * k) * w) << "k = " << k;
  }
  EXPECT_EQ(series.acceleration(atStep(0)).front(), 1.0f * w);
  EXPECT_EQ(series.acceleration(atStep(5)).front(), 9.0f * w);
  PolynomialSource single(1, 3.0, 0.0, 0.0);
  TimeSeries one(single, fileAxis());
  EXPECT_EQ(one.acceleration(atStep(0)).front(), glm::vec3(0.0f));
}

TEST(TimeSeries, DisplacementIsTheTrapezoidSumAndCostsOneStepPerFrame) {
  // v = 1 + t: the trapezoid rule is exact for linear integrands: D(k) = k + k²/2.
  PolynomialSource source(40, 1.0, 1.0, 0.0);
  TimeSeries series(source, fileAxis());
  for (std::int64_t k = 0; k < 40; ++k) {
    const auto d = series.displacement(atStep(k));
    const double expected = static_cast<double>(k) + 0.5 * static_cast<double>(k * k);
    EXPECT_EQ(d.front(), glm::vec3(glm::dvec3(expected) * glm::dvec3(1, 2, 3))) << "k = " << k;
  }
  // Forty frames in order read each timestep once, not 1 + 2 + ... + 40 times.
  EXPECT_EQ(source.reads, 40u);
  // Going back starts over from timestep 0; the result is the same.
  const auto again = series.displacement(atStep(3));
  EXPECT_EQ(again.front(), glm::vec3(glm::dvec3(7.5) * glm::dvec3(1, 2, 3)));
}

TEST(TimeSeries, HistoryBeforeTheFirstTimestepIsTheFirstTimestep) {
  PolynomialSource source(4, 0.0, 1.0, 0.0);
  TimeSeries series(source, fileAxis());
  EXPECT_EQ(series.before(atStep(1), 2)->time, 0.0);
  EXPECT_EQ(series.before(atStep(3), 2)->time, 1.0);
}

// The analytic quake, sampled on a small grid near the source so that every field term matters.
QuakeSettings smallQuake() {
  QuakeSettings q;
  q.dims = {7, 6, 5};
  q.spacing = glm::dvec3(150.0);
  return q;
}

double maxLength(const std::vector<glm::dvec3>& v) {
  double m = 0.0;
  for (const glm::dvec3& x : v) m = std::max(m, glm::length(x));
  return m;
}

TEST(TimeSeries, QuakeAccelerationMatchesTheAnalyticDerivative) {
  // Central differences err by Δ²/6 · v'''; with Δ = h/50 (h = 0.05 s, the pulse half-width)
  // that is ~1e-4 of the peak. The bound below, 2e-3 of the largest acceleration, leaves room
  // for float rounding of the velocities being differenced.
  constexpr double kStep = 0.001;
  const QuakeSettings q = smallQuake();
  const QuakeSource quake(q, 0.0, kStep);
  DataSettings d;
  d.timeStep = kStep;
  TimeSeries series(quake, d);
  const GridGeometry grid = quake.grid();
  for (const std::int64_t k : {250, 300, 420}) {
    const double t = static_cast<double>(k) * kStep;
    const auto numeric = series.acceleration(FrameTime{k, t});
    std::vector<glm::dvec3> exact;
    for (std::size_t i = 0; i < grid.pointCount(); ++i) {
      const glm::ivec3 ijk = grid.index(i);
      exact.push_back(quake.acceleration(grid.position(ijk.x, ijk.y, ijk.z), t));
    }
    const double scale = maxLength(exact);
    ASSERT_GT(scale, 0.0);
    for (std::size_t i = 0; i < exact.size(); ++i)
      EXPECT_LE(glm::length(glm::dvec3(numeric[i]) - exact[i]), 2e-3 * scale)
          << "point " << i << " at t = " << t;
  }
}

TEST(TimeSeries, QuakeAccelerationIsTheDerivativeOfTheVelocity) {
  // The analytic acceleration itself, against a Richardson-extrapolated difference of the
  // analytic velocity in double (error ~ δ⁴): an independent check of the d³S/dt³ terms.
  const QuakeSource quake(smallQuake());
  const glm::dvec3 x = quake.sourcePosition() + glm::dvec3(310.0, -170.0, 90.0);
  for (const double t : {0.2, 0.25, 0.31}) {
    const double h = 1e-4;
    const glm::dvec3 d1 = (quake.velocity(x, t + h) - quake.velocity(x, t - h)) / (2 * h);
    const glm::dvec3 d2 = (quake.velocity(x, t + 2 * h) - quake.velocity(x, t - 2 * h)) / (4 * h);
    const glm::dvec3 richardson = (4.0 * d1 - d2) / 3.0;
    const glm::dvec3 a = quake.acceleration(x, t);
    EXPECT_LE(glm::length(a - richardson), 1e-6 * glm::length(a)) << "t = " << t;
  }
}

TEST(TimeSeries, QuakeDisplacementMatchesTheAnalyticIntegral) {
  // The trapezoid rule errs by T·Δ²/12 · max|v''|: ~3e-4 of the peak for Δ = h/50 over the
  // pulse; the bound is 2e-3 of the largest displacement.
  constexpr double kStep = 0.001;
  const QuakeSettings q = smallQuake();
  const QuakeSource quake(q, 0.0, kStep);
  DataSettings d;
  d.timeStep = kStep;
  TimeSeries series(quake, d);
  const GridGeometry grid = quake.grid();
  for (const std::int64_t k : {200, 300, 400}) {
    const double t = static_cast<double>(k) * kStep;
    const auto numeric = series.displacement(FrameTime{k, t});
    std::vector<glm::dvec3> exact;
    for (std::size_t i = 0; i < grid.pointCount(); ++i) {
      const glm::ivec3 ijk = grid.index(i);
      const glm::dvec3 x = grid.position(ijk.x, ijk.y, ijk.z);
      exact.push_back(quake.displacement(x, t) - quake.displacement(x, 0.0));
    }
    const double scale = maxLength(exact);
    ASSERT_GT(scale, 0.0);
    for (std::size_t i = 0; i < exact.size(); ++i)
      EXPECT_LE(glm::length(glm::dvec3(numeric[i]) - exact[i]), 2e-3 * scale)
          << "point " << i << " at t = " << t;
  }
  // 401 timesteps read once each for the three frames in order.
  EXPECT_LE(series.reads(), 402u);
}

TEST(TimeSeries, QuakeDisplacementBetweenTimestepsAddsAPartialStep) {
  constexpr double kStep = 0.002;
  const QuakeSource quake(smallQuake(), 0.0, kStep);
  DataSettings d;
  d.timeStep = kStep;
  TimeSeries series(quake, d);
  const double t = 0.3011;  // 150.55 steps
  const auto numeric = series.displacement(FrameTime{std::nullopt, t});
  const GridGeometry grid = quake.grid();
  double scale = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < grid.pointCount(); ++i) {
    const glm::ivec3 ijk = grid.index(i);
    const glm::dvec3 x = grid.position(ijk.x, ijk.y, ijk.z);
    const glm::dvec3 exact = quake.displacement(x, t) - quake.displacement(x, 0.0);
    scale = std::max(scale, glm::length(exact));
    worst = std::max(worst, glm::length(glm::dvec3(numeric[i]) - exact));
  }
  EXPECT_LE(worst, 5e-3 * scale);
}

Scene chainScene() {
  Scene s;
  s.data.quake = smallQuake();
  s.data.timeStep = 0.002;
  s.data.timestep = 150;
  return s;
}

TEST(FilterChain, DisplacedPositionsMoveByTheExaggeratedDisplacement) {
  Scene s = chainScene();
  s.filters.displace = 25.0;
  FilterChain displaced(s);
  const FilteredField f = displaced.run();
  s.filters.displace = 0.0;
  FilterChain still(s);
  const FilteredField g = still.run();
  TimeSeries series(still.source(), s.data);
  const auto d = series.displacement(FrameTime{150, 0.3});
  ASSERT_EQ(f.field.positions.size(), d.size());
  double moved = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(f.field.positions[i], g.field.positions[i] + 25.0f * d[i]);
    moved = std::max(moved, static_cast<double>(glm::length(d[i])));
  }
  EXPECT_GT(moved, 0.0);
  // The vectors are still the velocity.
  EXPECT_EQ(f.field.vectors, g.field.vectors);
}

TEST(FilterChain, OrientationFromAccelerationAndDisplacement) {
  Scene s = chainScene();
  FilterChain velocity(s);
  TimeSeries series(velocity.source(), s.data);
  const FrameTime ft{150, 0.3};
  s.filters.orientation = OrientationSource::Acceleration;
  EXPECT_EQ(FilterChain(s).run().field.vectors, series.acceleration(ft));
  s.filters.orientation = OrientationSource::Displacement;
  EXPECT_EQ(FilterChain(s).run().field.vectors, series.displacement(ft));
}

TEST(TimeSeries, LinearHistoryOfALinearRampInTheSeriesIsZero) {
  // §2.5.3: a value that changes linearly in time is perfectly predicted, so r = c = 0.
  PolynomialSource ramp(6, 0.5, 0.25, 0.0);
  TimeSeries series(ramp, fileAxis());
  const auto two = series.before(atStep(4), 2);
  const auto one = series.before(atStep(4), 1);
  const auto now = series.data(atStep(4));
  for (std::size_t i = 0; i < now->vectors.size(); ++i) {
    const double m = 1.0 / glm::length(glm::dvec3(now->vectors.front()));
    // Zero up to the float rounding of the stored vectors.
    EXPECT_NEAR(
        linearHistoryVisibility(glm::length(two->vectors[i]) * m, glm::length(one->vectors[i]) * m,
                                glm::length(now->vectors[i]) * m),
        0.0f, 1e-6f);
  }
}

TEST(FilterChain, QuantitiesForColourAndScale) {
  Scene s = chainScene();
  s.glyphs.colorBy = "z";
  s.glyphs.scaleBy = "curl";
  FilterChain chain(s);
  const FilteredField f = chain.run();
  ASSERT_EQ(f.colorValue.size(), f.field.vectors.size());
  for (std::size_t i = 0; i < f.colorValue.size(); ++i)
    EXPECT_EQ(f.colorValue[i], f.field.vectors[i].z);
  // The default colour range of a signed quantity is symmetric about zero.
  const QuantityRanges r = rangesOf(s, f);
  EXPECT_EQ(r.color.x, -r.color.y);
  EXPECT_GT(r.color.y, 0.0);
  // A quake has no file scalars: naming one lists what is allowed.
  s.glyphs.colorBy = "density";
  try {
    FilterChain(s).run();
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("no quantity named \"density\"; allowed: \"magnitude\""),
              std::string::npos)
        << e.what();
  }
}

TEST(QuakeBasin, TheVsFloorIsovalueIsTheBowlAndRockIsFasterEverywhere) {
  QuakeSettings q = smallQuake();
  q.dims = {21, 17, 11};
  q.spacing = glm::dvec3(100.0);
  q.basin.enabled = true;
  const QuakeSource quake(q);
  const BasinSettings& b = q.basin;
  // Grid: x in [0, 2000], y in [0, 1600], z in [0, 1000]; top face z = 1000.
  const glm::dvec2 centre(1000.0, 800.0);
  const glm::dvec2 radii = kBasinRadiusFraction * glm::dvec2(2000.0, 1600.0);
  const double depth = kBasinDepthFraction * 1000.0;
  EXPECT_DOUBLE_EQ(quake.basinVs({centre.x, centre.y, 1000.0}), b.vsSurface);
  EXPECT_NEAR(quake.basinVs({centre.x, centre.y, 1000.0 - depth + 1e-9}), b.vsFloor, 1e-3);
  // Half way down at the centre: half way between the sediment speeds.
  EXPECT_DOUBLE_EQ(quake.basinVs({centre.x, centre.y, 1000.0 - 0.5 * depth}),
                   0.5 * (b.vsSurface + b.vsFloor));
  // Just outside the rim, at the surface: rock.
  EXPECT_DOUBLE_EQ(quake.basinVs({centre.x + radii.x * 1.001, centre.y, 1000.0}), b.vsRock);
  // The bottom face is the medium's own speed.
  EXPECT_DOUBLE_EQ(quake.basinVs({0.0, 0.0, 0.0}), q.vs);
  // Every grid point: below vs_floor exactly when inside the bowl.
  const VectorField f = quake.sample(0.3);
  ASSERT_EQ(f.scalars.size(), 1u);
  EXPECT_EQ(f.scalars[0].name, "vs");
  for (std::size_t i = 0; i < f.positions.size(); ++i) {
    const glm::dvec3 x(f.positions[i]);
    const glm::dvec2 u = (glm::dvec2(x) - centre) / radii;
    const double floorDepth = depth * std::sqrt(std::max(0.0, 1.0 - glm::dot(u, u)));
    const bool inside = 1000.0 - x.z < floorDepth;
    EXPECT_EQ(f.scalars[0].values[i] < b.vsFloor, inside) << "point " << i;
  }
}

TEST(QuakeBasin, VsIsAQuantityForColour) {
  Scene s = chainScene();
  s.data.quake.basin.enabled = true;
  s.glyphs.colorBy = "vs";
  FilterChain chain(s);
  const FilteredField f = chain.run();
  ASSERT_FALSE(f.field.scalars.empty());
  EXPECT_EQ(f.colorValue, f.field.scalars[0].values);
  const QuantityRanges r = rangesOf(s, f);
  EXPECT_GE(r.color.x, s.data.quake.basin.vsSurface);
  EXPECT_LE(r.color.y, s.data.quake.vs);
}

}  // namespace
}  // namespace gt::scene
