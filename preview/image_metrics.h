// Image comparison metrics, for the preview-versus-tracer tests and `glyphtrace compare`.
//
// | function          | definition                                                          |
// |-------------------|---------------------------------------------------------------------|
// | ssim              | Wang et al. 2004: mean SSIM over 11 × 11 Gaussian windows (σ = 1.5), |
// |                   | C1 = (0.01 L)², C2 = (0.03 L)², L = 1, windows clipped at the border |
// | rmse              | sqrt(mean((a − b)²))                                                 |
// | meanSignedError   | mean(a − b)                                                          |
// | correlation       | Pearson's r of a and b (0 when either is constant)                  |
//
// Images are single-channel, row-major, width × height; `mask` (optional, same size) selects
// the pixels that count (SSIM: windows are weighted by it).
#pragma once

#include <span>
#include <vector>

#include <glm/vec4.hpp>

namespace gt::preview {

struct GreyImage {
  int width = 0, height = 0;
  std::vector<float> values;
};

// Rec. 709 luminance of linear RGB, after the sRGB encoding (what a viewer compares).
GreyImage luminanceOf(std::span<const glm::vec4> rgba, int width, int height);

double ssim(const GreyImage& a, const GreyImage& b, std::span<const float> mask = {});
double rmse(std::span<const float> a, std::span<const float> b, std::span<const float> mask = {});
double meanSignedError(std::span<const float> a, std::span<const float> b,
                       std::span<const float> mask = {});
double correlation(std::span<const float> a, std::span<const float> b,
                   std::span<const float> mask = {});

}  // namespace gt::preview
