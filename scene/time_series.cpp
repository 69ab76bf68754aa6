#include "scene/time_series.h"

#include <algorithm>
#include <cmath>

#include <string>

#include <tbb/parallel_for.h>

#include "scene/field_reader.h"

namespace gt::scene {
namespace {

// Step positions this close to a whole number are that timestep: times are written in decimal
// and time_start + k * time_step rarely reproduces them bit for bit.
constexpr double kWholeStepTolerance = 1e-9;

std::vector<glm::vec3> toFloat(const std::vector<glm::dvec3>& v) {
  std::vector<glm::vec3> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = glm::vec3(v[i]);
  return out;
}

}  // namespace

TimeSeries::TimeSeries(const DataSource& source, const DataSettings& settings)
    : source_(source),
      timeStart_(settings.timeStart),
      timeStep_(settings.timeStep),
      count_(source.timestepCount()) {}

double TimeSeries::stepPosition(const FrameTime& frame) const {
  if (frame.timestep) return static_cast<double>(*frame.timestep);
  const double u = (frame.time - timeStart_) / timeStep_;
  const double whole = std::round(u);
  return std::abs(u - whole) < kWholeStepTolerance ? whole : u;
}

std::shared_ptr<const VectorField> TimeSeries::step(std::int64_t k) {
  if (count_) k = std::clamp<std::int64_t>(k, 0, static_cast<std::int64_t>(*count_) - 1);
  if (const auto it = kept_.find(k); it != kept_.end()) {
    std::erase(keptOrder_, k);
    keptOrder_.push_back(k);
    return it->second;
  }
  auto field = std::make_shared<const VectorField>(source_.timestep(k));
  ++reads_;
  if (kept_.size() == kKeptTimesteps) {
    kept_.erase(keptOrder_.front());
    keptOrder_.erase(keptOrder_.begin());
  }
  kept_.emplace(k, field);
  keptOrder_.push_back(k);
  return field;
}

std::shared_ptr<const VectorField> TimeSeries::at(double u) {
  if (u == std::floor(u)) return step(static_cast<std::int64_t>(u));
  return std::make_shared<const VectorField>(source_.sample(timeStart_ + u * timeStep_));
}

std::shared_ptr<const VectorField> TimeSeries::data(const FrameTime& frame) {
  if (!frame.timestep && !count_) {
    const double u = stepPosition(frame);
    // The exact time asked for, not the nearest step: an analytic still shows its own instant.
    if (u != std::floor(u)) return std::make_shared<const VectorField>(source_.sample(frame.time));
  }
  return at(stepPosition(frame));
}

std::shared_ptr<const VectorField> TimeSeries::before(const FrameTime& frame, int back) {
  const double u = stepPosition(frame) - back;
  return at(count_ ? std::max(u, 0.0) : u);
}

std::vector<glm::vec3> TimeSeries::acceleration(const FrameTime& frame) {
  const double u = stepPosition(frame);
  double lo = u - 1.0;
  double hi = u + 1.0;
  if (count_) {
    const double last = static_cast<double>(*count_) - 1.0;
    lo = std::max(lo, 0.0);
    hi = std::min(hi, last);
  }
  const auto a = at(lo);
  const auto b = at(hi);
  std::vector<glm::vec3> out(a->vectors.size(), glm::vec3(0.0f));
  if (hi == lo) return out;  // a single timestep has no rate of change
  const double inverse = 1.0 / ((hi - lo) * timeStep_);
  tbb::parallel_for(std::size_t{0}, out.size(), [&](std::size_t i) {
    out[i] = glm::vec3((glm::dvec3(b->vectors[i]) - glm::dvec3(a->vectors[i])) * inverse);
  });
  return out;
}

std::vector<glm::vec3> TimeSeries::displacement(const FrameTime& frame) {
  const double u = stepPosition(frame);
  const double halfStep = 0.5 * timeStep_;
  const auto accumulate = [](std::vector<glm::dvec3>& sum, const VectorField& a,
                             const VectorField& b, double weight) {
    tbb::parallel_for(std::size_t{0}, sum.size(), [&](std::size_t i) {
      sum[i] += weight * (glm::dvec3(a.vectors[i]) + glm::dvec3(b.vectors[i]));
    });
  };
  if (u < 0.0) {
    // Before time_start: minus the integral from t up to time_start, not cached (rare).
    const auto first = step(0);
    std::vector<glm::dvec3> sum(first->vectors.size(), glm::dvec3(0.0));
    double upper = 0.0;
    while (upper > u) {
      const double lower = std::max(upper - 1.0, u);
      accumulate(sum, *at(lower), *at(upper), -(upper - lower) * halfStep);
      upper = lower;
    }
    return toFloat(sum);
  }
  const auto whole = static_cast<std::int64_t>(std::floor(u));
  if (count_ && whole >= static_cast<std::int64_t>(*count_))
    throw DataError("data: timestep " + std::to_string(whole) + " is past the series' last");
  if (cachedStep_ < 0 || cachedStep_ > whole) {
    cachedStep_ = 0;
    cachedDisplacement_.assign(step(0)->vectors.size(), glm::dvec3(0.0));
  }
  while (cachedStep_ < whole) {
    const auto a = step(cachedStep_);
    const auto b = step(cachedStep_ + 1);
    accumulate(cachedDisplacement_, *a, *b, halfStep);
    ++cachedStep_;
  }
  const double fraction = u - static_cast<double>(whole);
  if (fraction == 0.0) return toFloat(cachedDisplacement_);
  std::vector<glm::dvec3> partial = cachedDisplacement_;
  accumulate(partial, *step(whole), *at(u), fraction * halfStep);
  return toFloat(partial);
}

}  // namespace gt::scene
