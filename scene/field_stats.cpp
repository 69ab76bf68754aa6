#include "scene/field_stats.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace gt::scene {

FieldStats computeStats(const VectorField& field) {
  FieldStats s;
  s.count = field.vectors.size();
  float lo = std::numeric_limits<float>::infinity();
  std::vector<float> magnitudes;
  magnitudes.reserve(field.vectors.size());
  float hi = 0.0f;
  glm::vec3 lower(std::numeric_limits<float>::infinity());
  glm::vec3 upper(-std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < field.vectors.size(); ++i) {
    const glm::vec3& v = field.vectors[i];
    const glm::vec3& p = field.positions[i];
    if (!finite3(v) || !finite3(p)) {
      ++s.nonFinite;
      continue;
    }
    lower = glm::min(lower, p);
    upper = glm::max(upper, p);
    const float m = static_cast<float>(magnitudeOf(v));
    if (m == 0.0f) {
      ++s.zero;
      continue;
    }
    lo = std::min(lo, m);
    hi = std::max(hi, m);
    magnitudes.push_back(m);
  }
  if (hi > 0.0f) {
    s.minMagnitude = lo;
    s.maxMagnitude = hi;
    const auto k = static_cast<std::size_t>(
        std::floor(kRobustMagnitudeQuantile * static_cast<double>(magnitudes.size() - 1)));
    std::nth_element(magnitudes.begin(), magnitudes.begin() + static_cast<std::ptrdiff_t>(k),
                     magnitudes.end());
    s.robustMaxMagnitude = magnitudes[k];
  }
  if (lower.x <= upper.x) {
    s.lower = lower;
    s.upper = upper;
  }
  return s;
}

namespace {

// The kRobustMagnitudeQuantile (and, for `low`, 1 − it) quantile of the finite values, or
// nullopt when there are none. `absolute` takes |value| and leaves out zeros.
std::optional<double> quantileOf(const std::vector<float>& values, bool absolute, bool low) {
  std::vector<float> kept;
  kept.reserve(values.size());
  for (const float v : values) {
    if (!std::isfinite(v)) continue;
    if (absolute) {
      if (v != 0.0f) kept.push_back(std::abs(v));
    } else {
      kept.push_back(v);
    }
  }
  if (kept.empty()) return std::nullopt;
  const double q = low ? 1.0 - kRobustMagnitudeQuantile : kRobustMagnitudeQuantile;
  const auto k = static_cast<std::size_t>(std::floor(q * static_cast<double>(kept.size() - 1)));
  std::nth_element(kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(k), kept.end());
  return kept[k];
}

bool isBuiltInQuantity(const std::string& name) {
  return name == "magnitude" || name == "x" || name == "y" || name == "z" || name == "divergence" ||
         name == "curl" || name == "gradient";
}

}  // namespace

void QuantityRanges::merge(const QuantityRanges& other) {
  scaleMax = std::max(scaleMax, other.scaleMax);
  color = {std::min(color.x, other.color.x), std::max(color.y, other.color.y)};
}

QuantityRanges rangesOf(const Scene& scene, const FilteredField& frame) {
  QuantityRanges r;
  r.scaleMax = quantileOf(frame.scaleInput, /*absolute=*/true, /*low=*/false).value_or(1.0);
  const std::string& by = scene.glyphs.colorBy;
  if (!isBuiltInQuantity(by)) {
    const auto lo = quantileOf(frame.colorValue, false, true);
    const auto hi = quantileOf(frame.colorValue, false, false);
    r.color = lo && hi && *lo < *hi ? glm::dvec2(*lo, *hi)
                                    : glm::dvec2(lo.value_or(0.0), lo.value_or(0.0) + 1.0);
  } else {
    const double top = quantileOf(frame.colorValue, true, false).value_or(1.0);
    r.color = isSignedQuantity(by) ? glm::dvec2(-top, top) : glm::dvec2(0.0, top);
  }
  return r;
}

FilteredField magnitudesOf(const VectorField& field) {
  FilteredField f;
  f.field = field;
  f.scaleInput.resize(field.vectors.size());
  for (std::size_t i = 0; i < field.vectors.size(); ++i)
    f.scaleInput[i] = static_cast<float>(magnitudeOf(field.vectors[i]));
  f.colorValue = f.scaleInput;
  return f;
}

}  // namespace gt::scene
