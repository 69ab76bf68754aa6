#include "preview/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "materials/colormap.h"

namespace gt::preview {
namespace {

// Wang et al.'s constants for a dynamic range L = 1.
constexpr double kC1 = 0.01 * 0.01;
constexpr double kC2 = 0.03 * 0.03;
constexpr int kWindowRadius = 5;  // 11 × 11
constexpr double kWindowSigma = 1.5;

void requireSameSize(std::size_t a, std::size_t b, std::size_t mask) {
  if (a != b || (mask != 0 && mask != a))
    throw std::invalid_argument("image metrics: the images (and mask) differ in size");
}

double weightAt(std::span<const float> mask, std::size_t i) {
  return mask.empty() ? 1.0 : static_cast<double>(mask[i]);
}

}  // namespace

GreyImage luminanceOf(std::span<const glm::vec4> rgba, int width, int height) {
  GreyImage out{width, height, std::vector<float>(rgba.size())};
  for (std::size_t i = 0; i < rgba.size(); ++i) {
    const glm::vec4& c = rgba[i];
    const auto encode = [](float v) { return materials::linearToSrgb(std::clamp(v, 0.0f, 1.0f)); };
    out.values[i] = 0.2126f * encode(c.r) + 0.7152f * encode(c.g) + 0.0722f * encode(c.b);
  }
  return out;
}

double ssim(const GreyImage& a, const GreyImage& b, std::span<const float> mask) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("ssim: the images differ in size");
  requireSameSize(a.values.size(), b.values.size(), mask.size());
  double kernel[2 * kWindowRadius + 1];
  for (int k = -kWindowRadius; k <= kWindowRadius; ++k)
    kernel[k + kWindowRadius] = std::exp(-0.5 * k * k / (kWindowSigma * kWindowSigma));
  double total = 0.0, totalWeight = 0.0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const std::size_t centre = static_cast<std::size_t>(y) * a.width + x;
      const double w0 = weightAt(mask, centre);
      if (w0 <= 0.0) continue;
      double sw = 0, ma = 0, mb = 0, aa = 0, bb = 0, ab = 0;
      for (int dy = -kWindowRadius; dy <= kWindowRadius; ++dy) {
        const int yy = y + dy;
        if (yy < 0 || yy >= a.height) continue;
        for (int dx = -kWindowRadius; dx <= kWindowRadius; ++dx) {
          const int xx = x + dx;
          if (xx < 0 || xx >= a.width) continue;
          const std::size_t i = static_cast<std::size_t>(yy) * a.width + xx;
          const double w = kernel[dy + kWindowRadius] * kernel[dx + kWindowRadius];
          const double va = a.values[i], vb = b.values[i];
          sw += w;
          ma += w * va;
          mb += w * vb;
          aa += w * va * va;
          bb += w * vb * vb;
          ab += w * va * vb;
        }
      }
      ma /= sw;
      mb /= sw;
      const double varA = std::max(aa / sw - ma * ma, 0.0);
      const double varB = std::max(bb / sw - mb * mb, 0.0);
      const double cov = ab / sw - ma * mb;
      const double s = ((2 * ma * mb + kC1) * (2 * cov + kC2)) /
                       ((ma * ma + mb * mb + kC1) * (varA + varB + kC2));
      total += w0 * s;
      totalWeight += w0;
    }
  }
  return totalWeight > 0.0 ? total / totalWeight : 1.0;
}

double rmse(std::span<const float> a, std::span<const float> b, std::span<const float> mask) {
  requireSameSize(a.size(), b.size(), mask.size());
  double sum = 0.0, weight = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double w = weightAt(mask, i), d = static_cast<double>(a[i]) - b[i];
    sum += w * d * d;
    weight += w;
  }
  return weight > 0.0 ? std::sqrt(sum / weight) : 0.0;
}

double meanSignedError(std::span<const float> a, std::span<const float> b,
                       std::span<const float> mask) {
  requireSameSize(a.size(), b.size(), mask.size());
  double sum = 0.0, weight = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double w = weightAt(mask, i);
    sum += w * (static_cast<double>(a[i]) - b[i]);
    weight += w;
  }
  return weight > 0.0 ? sum / weight : 0.0;
}

double correlation(std::span<const float> a, std::span<const float> b,
                   std::span<const float> mask) {
  requireSameSize(a.size(), b.size(), mask.size());
  double sw = 0, ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double w = weightAt(mask, i);
    sw += w;
    ma += w * a[i];
    mb += w * b[i];
  }
  if (sw <= 0.0) return 0.0;
  ma /= sw;
  mb /= sw;
  double aa = 0, bb = 0, ab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double w = weightAt(mask, i), da = a[i] - ma, db = b[i] - mb;
    aa += w * da * da;
    bb += w * db * db;
    ab += w * da * db;
  }
  return aa > 0.0 && bb > 0.0 ? ab / std::sqrt(aa * bb) : 0.0;
}

}  // namespace gt::preview
