#include "tracer/pixel_filter.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gt::tracer {
namespace {

// Table resolution for the filter's inverse CDF: fine enough that the tabulated pdf follows
// |f| to well under 1% for every filter here.
constexpr int kTableSize = 512;
constexpr int kGuideSize = 1024;
// Gaussian: σ = radius / 3 puts the truncation at 3σ, where the tail is ~1% of the peak.
constexpr float kGaussianRadiusInSigmas = 3.0f;
// Mitchell–Netravali's recommended B = C = 1/3.
constexpr float kMitchellB = 1.0f / 3.0f;
constexpr float kMitchellC = 1.0f / 3.0f;

float mitchell1D(float x) {
  x = std::abs(x);
  const float B = kMitchellB;
  const float C = kMitchellC;
  if (x <= 1.0f) {
    return ((12 - 9 * B - 6 * C) * x * x * x + (-18 + 12 * B + 6 * C) * x * x + (6 - 2 * B)) / 6.0f;
  }
  if (x <= 2.0f) {
    return ((-B - 6 * C) * x * x * x + (6 * B + 30 * C) * x * x + (-12 * B - 48 * C) * x +
            (8 * B + 24 * C)) /
           6.0f;
  }
  return 0.0f;
}

float blackmanHarris1D(float x, float radius) {
  // 4-term window over [−r, r]; n/N = (x + r) / 2r.
  constexpr float a0 = 0.35875f, a1 = 0.48829f, a2 = 0.14128f, a3 = 0.01168f;
  const float s = (x + radius) / (2.0f * radius);
  const float tau = 2.0f * std::numbers::pi_v<float>;
  return a0 - a1 * std::cos(tau * s) + a2 * std::cos(2 * tau * s) - a3 * std::cos(3 * tau * s);
}

}  // namespace

PixelFilter::PixelFilter(scene::PixelFilter kind, float radius) : kind_(kind), radius_(radius) {
  const float sigma = radius_ / kGaussianRadiusInSigmas;
  gaussianK_ = 1.0f / (2.0f * sigma * sigma);
  gaussianTail_ = std::exp(-radius_ * radius_ * gaussianK_);
  cdf_.resize(kTableSize + 1);
  absValue_.resize(kTableSize);
  cdf_[0] = 0.0f;
  const float cell = 2.0f * radius_ / kTableSize;
  // Integrate |f| per cell with the midpoint rule at 4 sub-points: the table is the pdf.
  constexpr int kSubSamples = 4;
  double running = 0.0;
  for (int i = 0; i < kTableSize; ++i) {
    double acc = 0.0;
    for (int s = 0; s < kSubSamples; ++s) {
      const float x = -radius_ + (i + (s + 0.5f) / kSubSamples) * cell;
      acc += std::abs(evaluate1D(x));
    }
    absValue_[i] = static_cast<float>(acc / kSubSamples);
    running += absValue_[i] * cell;
    cdf_[i + 1] = static_cast<float>(running);
  }
  integralAbs_ = static_cast<float>(running);
  for (float& c : cdf_) c = static_cast<float>(c / running);
  // Guide table: the first cell whose CDF interval can hold u ∈ [k/G, (k+1)/G), so sampling
  // starts a step or two from its answer instead of binary-searching the whole CDF.
  guide_.resize(kGuideSize);
  int guideCell = 0;
  for (int k = 0; k < kGuideSize; ++k) {
    const float u = static_cast<float>(k) / kGuideSize;
    while (guideCell + 1 < kTableSize && cdf_[guideCell + 1] <= u) ++guideCell;
    guide_[k] = guideCell;
  }
}

float PixelFilter::evaluate1D(float x) const {
  const float r = radius_;
  if (std::abs(x) > r) return 0.0f;
  switch (kind_) {
    case scene::PixelFilter::Box:
      return 1.0f;
    case scene::PixelFilter::Tent:
      return 1.0f - std::abs(x) / r;
    case scene::PixelFilter::Gaussian:
      return std::max(0.0f, std::exp(-x * x * gaussianK_) - gaussianTail_);
    case scene::PixelFilter::Mitchell:
      // Mitchell is defined on [−2, 2]; stretch it to the radius.
      return mitchell1D(2.0f * x / r);
    case scene::PixelFilter::BlackmanHarris:
      return blackmanHarris1D(x, r);
  }
  return 0.0f;
}

float PixelFilter::sample1D(float u, float* weight) const {
  const int k = std::clamp(static_cast<int>(u * kGuideSize), 0, kGuideSize - 1);
  int cell = guide_[k];
  while (cell + 1 < kTableSize && cdf_[cell + 1] <= u) ++cell;
  // Skip empty cells (zero crossings of Mitchell) that upper_bound can land next to.
  while (absValue_[cell] == 0.0f && cell + 1 < kTableSize) ++cell;
  const float lo = cdf_[cell];
  const float hi = cdf_[cell + 1];
  const float frac = hi > lo ? std::clamp((u - lo) / (hi - lo), 0.0f, 1.0f) : 0.5f;
  const float width = 2.0f * radius_ / kTableSize;
  const float x = -radius_ + (cell + frac) * width;
  const float pdf = absValue_[cell] / integralAbs_;
  const float f = evaluate1D(x);
  *weight = pdf > 0.0f ? f / pdf : 0.0f;
  return x;
}

PixelFilter::Sample PixelFilter::sample(const glm::vec2& u) const {
  float wx = 0.0f;
  float wy = 0.0f;
  const float x = sample1D(u.x, &wx);
  const float y = sample1D(u.y, &wy);
  return {{x, y}, wx * wy};
}

}  // namespace gt::tracer
