#include "tracer/integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

#include "geometry/frame.h"

namespace gt::tracer {
namespace {
constexpr float kInfinity = std::numeric_limits<float>::infinity();
}

glm::vec3 cosineHemisphere(const glm::vec2& u) {
  // Shirley–Chiu concentric map keeps the sampler's stratification intact on the disk.
  const float a = 2.0f * u.x - 1.0f;
  const float b = 2.0f * u.y - 1.0f;
  float r = 0.0f;
  float phi = 0.0f;
  constexpr float kQuarterPi = std::numbers::pi_v<float> / 4.0f;
  if (a == 0.0f && b == 0.0f) {
    r = 0.0f;
  } else if (std::abs(a) > std::abs(b)) {
    r = a;
    phi = kQuarterPi * (b / a);
  } else {
    r = b;
    phi = 2.0f * kQuarterPi - kQuarterPi * (a / b);
  }
  const float x = r * std::cos(phi);
  const float y = r * std::sin(phi);
  return {x, y, std::sqrt(std::max(0.0f, 1.0f - x * x - y * y))};
}

Integrator::Integrator(const EmbreeScene& scene, const ShadingSettings& settings,
                       const Sampler& sampler)
    : scene_(scene), settings_(settings), sampler_(sampler) {}

float Integrator::ambientVisibility(const glm::vec3& point, const glm::vec3& normal,
                                    std::uint32_t ignoreGlyph, std::uint64_t pixel,
                                    std::uint32_t sampleIndex, int samples) const {
  if (samples <= 0) return 1.0f;
  const geometry::Frame frame = geometry::frameAround(normal);
  const SampleSequence directions = sampler_.sequence(pixel, SampleDimension::AmbientOcclusion);
  int open = 0;
  for (int k = 0; k < samples; ++k) {
    // One low-discrepancy sequence per pixel spans all camera samples, so the AO directions of
    // the whole pixel are stratified together, not just those of one camera sample.
    const auto index = sampleIndex * static_cast<std::uint32_t>(samples) + k;
    const glm::vec3 local = cosineHemisphere(directions.at(index));
    const glm::vec3 dir =
        frame.tangent * local.x + frame.bitangent * local.y + frame.axis * local.z;
    // The ray starts on the glyph itself: its own (convex) glyph is skipped, not offset around,
    // so touching neighbours still occlude.
    if (!scene_.occluded({point, dir}, 0.0f, settings_.aoDistance, ignoreGlyph)) ++open;
  }
  return static_cast<float>(open) / static_cast<float>(samples);
}

std::optional<TraceHit> Integrator::sceneHit(const geometry::Ray& ray) const {
  return scene_.intersect(ray, 0.0f, kInfinity);
}

ShadedSample Integrator::shade(const geometry::Ray& ray, std::uint64_t pixel,
                               std::uint32_t sampleIndex) const {
  const auto hit = scene_.intersect(ray, 0.0f, kInfinity);
  if (!hit) {
    const glm::vec4 bg =
        settings_.transparent ? glm::vec4(0.0f) : glm::vec4(settings_.background, 1.0f);
    return {bg, 1.0f, 1};
  }
  const scene::GlyphSet& glyphs = scene_.glyphs();
  const glm::vec3 p = ray.origin + hit->t * ray.direction;
  glm::vec3 n = hit->normal;
  // Seen from inside a glyph (camera within it), light the side that faces the viewer; the
  // texture still follows the outward normal, so the poles stay where they are.
  if (glm::dot(n, ray.direction) > 0.0f) n = -n;

  const glm::vec3 base = settings_.coloring(glyphs.magnitude[hit->glyph]);
  const glm::vec3 dir = glyphs.directionOf(hit->glyph);
  // The cross texture's arms follow the same frame around the vector as the glyph geometry.
  const geometry::Frame frame =
      glm::dot(dir, dir) > 0.0f ? geometry::frameAround(dir) : geometry::Frame{};
  const glm::vec3 textured =
      materials::textureColor(settings_.texture, settings_.textures, hit->normal, dir,
                              frame.tangent, frame.bitangent, base);
  if (!materials::isLit(settings_.texture)) return {glm::vec4(textured, 1.0f), 1.0f, 1};

  std::uint32_t rays = 1;
  const float visibility =
      ambientVisibility(p, n, hit->glyph, pixel, sampleIndex, settings_.aoSamples);
  rays += static_cast<std::uint32_t>(std::max(settings_.aoSamples, 0));
  const float ao = 1.0f - settings_.aoStrength * (1.0f - visibility);

  const float nDotL = std::max(0.0f, glm::dot(n, settings_.lightDirection));
  float shadow = 1.0f;
  if (settings_.shadows && nDotL > 0.0f) {
    ++rays;
    if (scene_.occluded({p, settings_.lightDirection}, 0.0f, kInfinity, hit->glyph)) shadow = 0.0f;
  }
  const glm::vec3 color =
      textured * (settings_.ambient * ao + settings_.lightIntensity * nDotL * shadow);
  return {glm::vec4(color, 1.0f), visibility, rays};
}

}  // namespace gt::tracer
