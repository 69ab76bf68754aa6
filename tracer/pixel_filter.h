// Pixel reconstruction filters, applied by importance sampling: each camera sample's offset
// from the pixel centre is drawn from the (tabulated) filter itself and weighted by
// f(x) / pdf(x), which is ±1 for exact sampling (pbrt-v4's FilterSampler). Every pixel is thus
// computed from its own samples only: tiles never exchange splats, which keeps images
// bit-identical for any tile size and lets finished tiles stream straight to disk.
//
// The filters' shapes: docs/rendering.md, "Pixel filter and samples"; the keys (output.filter,
// output.filter_radius): docs/scene-format.md.
#pragma once

#include <vector>

#include <glm/vec2.hpp>

#include "scene/scene.h"

namespace gt::tracer {

class PixelFilter {
 public:
  PixelFilter(scene::PixelFilter kind, float radius);

  float evaluate1D(float x) const;  // separable: f(x, y) = f(x) f(y)

  struct Sample {
    glm::vec2 offset;  // pixels from the pixel centre
    float weight;      // f / pdf: accumulate Σ w·L and Σ w, divide at the end
  };
  Sample sample(const glm::vec2& u) const;

  float radius() const { return radius_; }

 private:
  float sample1D(float u, float* weight) const;

  scene::PixelFilter kind_;
  float radius_;
  // Piecewise-constant distribution of |f| over [−r, r].
  std::vector<float> cdf_;
  std::vector<float> absValue_;
  std::vector<int> guide_;
  float integralAbs_ = 0.0f;
  float gaussianK_ = 0.0f;     // 1 / 2σ²
  float gaussianTail_ = 0.0f;  // exp(−r²/2σ²), subtracted so the filter reaches 0 at r
};

}  // namespace gt::tracer
