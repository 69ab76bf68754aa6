#include "tracer/integrator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

#include "geometry/frame.h"
#include "scene/depth_cue.h"
#include "scene/glyph_builder.h"

namespace gt::tracer {
namespace {
constexpr float kInfinity = std::numeric_limits<float>::infinity();
// Below this transmittance the rest of a camera ray cannot change an 16-bit pixel.
constexpr float kOpaqueEnough = 1.0f / 65536.0f;
// Two crossings of one context object this close (relative to the distance) are one crossing of
// an edge or vertex that its primitives share: a few float ulps.
constexpr float kSameCrossing = 16.0f * std::numeric_limits<float>::epsilon();
// A transparent layer's next traversal starts this far (relative) short of the last hit, not at
// 0: every surface nearer than the hit is composited already (the skip list keeps passing them
// over), so the BVH culls them and L layers cost O(L) traversals, not O(L²). Short of the hit,
// not at it, because the interval is open and a tie (two glyphs at one distance, an edge two
// triangles share) must still be found; far more than the few ulps by which Embree's triangle
// test rounds its comparison with tnear.
constexpr float kRestartBehind = 1.0f / 4096.0f;
// Separate streams of transparency coins for AO and shadow rays of the same sample.
constexpr std::uint64_t kAmbientOcclusionSalt = 0xa0a0a0a0a0a0a0a1ULL;
constexpr std::uint64_t kShadowSalt = 0x5bd1e9955bd1e995ULL;
constexpr std::uint64_t kAmbientOcclusionPilotSalt = 0x9e3779b97f4a7c15ULL;
}  // namespace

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

Integrator::Integrator(const EmbreeScene& scene, const frame::ShadingSettings& settings,
                       const Sampler& sampler)
    : scene_(scene), settings_(settings), sampler_(sampler) {}

float Integrator::ambientVisibility(const glm::vec3& point, const glm::vec3& normal,
                                    std::uint32_t ignoreGlyph, std::uint64_t pixel,
                                    std::uint32_t sampleIndex, int samples) const {
  // Every ray starts at `point`: where that lies on its glyph is worked out once.
  return ambientVisibility(scene_.spawnAt(ignoreGlyph, point), normal, pixel, sampleIndex, samples);
}

float Integrator::ambientVisibility(const SpawnPoint& from, const glm::vec3& normal,
                                    std::uint64_t pixel, std::uint32_t sampleIndex,
                                    int samples) const {
  if (samples <= 0) return 1.0f;
  // One low-discrepancy sequence per pixel spans all camera samples, so the AO directions of
  // the whole pixel are stratified together, not just those of one camera sample.
  const int open =
      openRays(from, geometry::frameAround(normal), pixel, SampleDimension::AmbientOcclusion,
               sampleIndex * static_cast<std::uint32_t>(samples), samples, kAmbientOcclusionSalt);
  return static_cast<float>(open) / static_cast<float>(samples);
}

int Integrator::openRays(const SpawnPoint& from, const geometry::Frame& frame, std::uint64_t pixel,
                         SampleDimension dimension, std::uint32_t first, int count,
                         std::uint64_t salt) const {
  const SampleSequence directions = sampler_.sequence(pixel, dimension);
  int open = 0;
  for (int k = 0; k < count; ++k) {
    const std::uint32_t index = first + static_cast<std::uint32_t>(k);
    const glm::vec3 local = cosineHemisphere(directions.at(index));
    const glm::vec3 dir =
        frame.tangent * local.x + frame.bitangent * local.y + frame.axis * local.z;
    // The ray starts on the glyph itself: its own (convex) glyph is skipped, not offset around,
    // so touching neighbours still occlude.
    const std::uint64_t key = transmissionKey(pixel, index, salt);
    if (!scene_.occluded({from.point, dir}, 0.0f, settings_.aoDistance, from, key,
                         settings_.haloCastsAo)) {
      ++open;
    }
  }
  return open;
}

int adaptiveAoCount(int open, int pilot, float error, int most) {
  const double p = (open + 0.5) / (pilot + 1.0);
  const double e = error;
  const double needed = std::max(std::ceil(p * (1.0 - p) / (e * e)), static_cast<double>(pilot));
  // Up to a power of two: the first 2^k rays of a point are a (0, k, 2)-net, while a prefix cut
  // in between leaves strata unevenly filled; measured on bench/ao_convergence.sh's scene, the
  // uncut prefixes need 12 % fewer rays for the same RMSE (docs/performance.md).
  const double rounded = std::exp2(std::ceil(std::log2(needed)));
  return static_cast<int>(std::min(rounded, static_cast<double>(most)));
}

bool adaptiveAoPilots(float error, int pilot, int samples) {
  if (!(error > 0.0f) || pilot <= 0) return false;
  // The least variance any pilot can report is that of all rays open (or all closed): pilot
  // only where that outcome would trace fewer rays in all than fixed sampling.
  return pilot + adaptiveAoCount(pilot, pilot, error, samples) < samples;
}

Integrator::AmbientEstimate Integrator::ambientOcclusion(const glm::vec3& point,
                                                         const glm::vec3& normal,
                                                         std::uint32_t ignoreGlyph,
                                                         std::uint64_t pixel,
                                                         std::uint32_t sampleIndex) const {
  return ambientOcclusion(scene_.spawnAt(ignoreGlyph, point), normal, pixel, sampleIndex);
}

Integrator::AmbientEstimate Integrator::ambientOcclusion(const SpawnPoint& from,
                                                         const glm::vec3& normal,
                                                         std::uint64_t pixel,
                                                         std::uint32_t sampleIndex) const {
  const int samples = settings_.aoSamples;
  if (samples <= 0) return {1.0f, 0};
  const int pilot = settings_.aoMinSamples;
  if (!adaptiveAoPilots(settings_.aoError, pilot, samples)) {
    return {ambientVisibility(from, normal, pixel, sampleIndex, samples),
            static_cast<std::uint32_t>(samples)};
  }
  const geometry::Frame frame = geometry::frameAround(normal);
  const int pilotOpen =
      openRays(from, frame, pixel, SampleDimension::AmbientOcclusionPilot,
               sampleIndex * static_cast<std::uint32_t>(pilot), pilot, kAmbientOcclusionPilotSalt);
  const int n = adaptiveAoCount(pilotOpen, pilot, settings_.aoError, samples);
  // The first n of the rays fixed sampling would trace: an Owen-shuffled prefix, still
  // stratified (a (0, m, 2)-net whenever n is a power of two).
  const int open =
      openRays(from, frame, pixel, SampleDimension::AmbientOcclusion,
               sampleIndex * static_cast<std::uint32_t>(samples), n, kAmbientOcclusionSalt);
  return {static_cast<float>(open) / static_cast<float>(n), static_cast<std::uint32_t>(pilot + n)};
}

std::optional<TraceHit> Integrator::sceneHit(const geometry::Ray& ray) const {
  return scene_.intersect(ray, 0.0f, kInfinity);
}

Integrator::Surface Integrator::light(const glm::vec3& albedo, const glm::vec3& n,
                                      const SpawnPoint& from, std::uint64_t pixel,
                                      std::uint32_t sampleIndex, int bands) const {
  std::uint32_t rays = 0;
  const AmbientEstimate ao = ambientOcclusion(from, n, pixel, sampleIndex);
  const float visibility = ao.visibility;
  rays += ao.rays;
  const float occlusion = settings_.aoStrength * (1.0f - visibility);

  float nDotL = std::max(0.0f, glm::dot(n, settings_.lightDirection));
  if (bands > 0) {
    const auto b = static_cast<float>(bands);
    nDotL = std::floor(nDotL * b) / b;
  }
  float shadow = 1.0f;
  if (settings_.shadows && nDotL > 0.0f) {
    ++rays;
    const std::uint64_t key = transmissionKey(pixel, sampleIndex, kShadowSalt);
    if (scene_.occluded({from.point, settings_.lightDirection}, 0.0f, kInfinity, from, key,
                        settings_.haloCastsShadows)) {
      shadow = 0.0f;
    }
  }
  const float direct = settings_.lightIntensity * nDotL * shadow;
  if (settings_.aoLighten) {
    const glm::vec3 lit = albedo * (settings_.ambient + direct);
    return {glm::mix(lit, glm::vec3(1.0f), occlusion), visibility, rays};
  }
  return {albedo * (settings_.ambient * (1.0f - occlusion) + direct), visibility, rays};
}

Integrator::Surface Integrator::shadeGlyph(const geometry::Ray& ray, const TraceHit& hit,
                                           const glm::vec3& p, std::uint64_t pixel,
                                           std::uint32_t sampleIndex) const {
  const scene::GlyphSet& glyphs = scene_.glyphs();
  glm::vec3 n = hit.normal;
  // Seen from inside a glyph (camera within it), light the side that faces the viewer; the
  // texture still follows the glyph's own texture direction, so the poles stay where they are.
  if (glm::dot(n, ray.direction) > 0.0f) n = -n;

  const glm::vec3 base = glm::vec3(scene::unpackColor(glyphs.color[hit.glyph]));
  if (hit.halo) {
    if (!settings_.softHalo) return {settings_.haloColor, 1.0f, 0};
    const float depth = scene_.haloDepth(hit.glyph, ray);
    const float blend = depth * depth * (3.0f - 2.0f * depth);  // smoothstep
    return {glm::mix(base, settings_.haloColor, blend), 1.0f, 0};
  }
  if (settings_.flatGlyphs) return {base, 1.0f, 0};
  if (settings_.edgeWidth > 0.0f && scene_.edgeDistance(hit.glyph, p) < settings_.edgeWidth) {
    return {glm::vec3(0.0f), 1.0f, 0};  // the cel-shaded outline: black, unlit
  }
  const glm::vec3 dir = glyphs.directionOf(hit.glyph);
  // The cross texture's arms follow the same frame around the vector as the glyph geometry.
  const geometry::Frame frame =
      glm::dot(dir, dir) > 0.0f ? geometry::frameAround(dir) : geometry::Frame{};
  // Textures read the shape's texture direction, lighting the true normal: on flat caps and
  // straight sides the normal holds still over a whole face and would carry no texture.
  const glm::vec3 lookup = scene_.textureDirection(hit.glyph, p, hit.normal);
  const glm::vec3 textured = materials::textureColor(settings_.texture, settings_.textures, lookup,
                                                     dir, frame.tangent, frame.bitangent, base);
  if (!materials::isLit(settings_.texture)) return {textured, 1.0f, 0};
  return light(textured, n, scene_.spawnAt(hit.glyph, p), pixel, sampleIndex, settings_.celBands);
}

Integrator::Surface Integrator::shadeContext(const geometry::Ray& ray, const TraceHit& hit,
                                             const glm::vec3& p, std::uint64_t pixel,
                                             std::uint32_t sampleIndex) const {
  const frame::ContextObject& object = scene_.context()[hit.object];
  const glm::vec3 albedo = object.colorAt(hit.primitive, hit.uv, p);
  if (!object.lit) return {albedo, 1.0f, 0};
  // Two-sided: the side the viewer sees is lit, and its secondary rays leave from that side.
  const float side = glm::dot(hit.normal, ray.direction) > 0.0f ? -1.0f : 1.0f;
  const glm::vec3 facing = side * hit.normal;
  const glm::vec3 n = side * object.shadingNormal(hit.primitive, hit.uv, hit.normal);
  return light(albedo, n, scene_.spawnAt(hit, p, facing), pixel, sampleIndex, 0);
}

Integrator::Surface Integrator::shadeSurface(const geometry::Ray& ray, const TraceHit& hit,
                                             std::uint64_t pixel, std::uint32_t sampleIndex) const {
  const glm::vec3 p = ray.origin + hit.t * ray.direction;
  Surface s = hit.object == kNoObject ? shadeGlyph(ray, hit, p, pixel, sampleIndex)
                                      : shadeContext(ray, hit, p, pixel, sampleIndex);
  if (settings_.attenuation.enabled && !hit.halo)
    s.color *= scene::depthCueFactor(settings_.attenuation, glm::length(p - settings_.eye));
  return s;
}

ShadedSample Integrator::shade(const geometry::Ray& ray, std::uint64_t pixel,
                               std::uint32_t sampleIndex) const {
  const glm::vec4 background =
      settings_.transparent ? glm::vec4(0.0f) : glm::vec4(settings_.background, 1.0f);
  if (scene_.opaque()) {
    const auto hit = scene_.intersect(ray, 0.0f, kInfinity);
    if (!hit) return {background, 1.0f, 1};
    const Surface s = shadeSurface(ray, *hit, pixel, sampleIndex);
    return {glm::vec4(s.color, 1.0f), s.visibility, 1 + s.rays};
  }

  // Order-independent transparency: composite front to back, each glyph once (its nearest
  // crossing) and each context primitive once, in the order the ray meets them; the result
  // depends on the surfaces along the ray, not on the view's quadrant (thesis §5.6).
  std::array<SurfaceId, kMaxTransparentLayers> composited{};
  int layers = 0;
  glm::vec3 color(0.0f);
  float transmittance = 1.0f;
  float firstVisibility = 1.0f;
  std::uint32_t rays = 0;
  // The last context surface composited: a ray through an edge shared by two triangles meets
  // both at the same distance, and must see the wall once.
  std::uint32_t lastObject = kNoObject;
  float lastT = 0.0f;
  float tMin = 0.0f;
  while (layers < kMaxTransparentLayers && transmittance > kOpaqueEnough) {
    ++rays;
    const auto hit = scene_.intersect(ray, tMin, kInfinity, kNoGlyph, composited.data(), layers);
    if (!hit) break;
    tMin = hit->t - kRestartBehind * hit->t;
    if (hit->object != kNoObject && hit->object == lastObject &&
        hit->t <= lastT + kSameCrossing * std::max(lastT, 1.0f)) {
      composited[static_cast<std::size_t>(layers++)] = hit->surface();
      continue;
    }
    lastObject = hit->object;
    lastT = hit->t;
    const float alpha = scene_.opacityOf(*hit);
    const Surface s = shadeSurface(ray, *hit, pixel, sampleIndex);
    if (layers == 0) firstVisibility = s.visibility;
    rays += s.rays;
    color += transmittance * alpha * s.color;
    transmittance *= 1.0f - alpha;
    composited[static_cast<std::size_t>(layers++)] = hit->surface();
  }
  const glm::vec4 rgba(color + transmittance * glm::vec3(background),
                       1.0f - transmittance * (1.0f - background.a));
  return {rgba, firstVisibility, rays};
}

std::uint64_t Integrator::transmissionKey(std::uint64_t pixel, std::uint32_t index,
                                          std::uint64_t salt) const {
  return hashCombine(hashCombine(hashCombine(sampler_.seed(), pixel), index), salt);
}

}  // namespace gt::tracer
