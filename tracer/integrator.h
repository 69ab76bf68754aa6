// The shading integrator: texture colour × (ambient × AO + light × n·l × shadow), for glyphs
// and for context objects alike (those with texture = "diffuse"; "flat" ones show their
// colour). Context surfaces are two-sided: they are lit on the side the viewer sees.
//
// Ambient occlusion is true, ray-traced AO: cosine-weighted hemisphere rays up to a maximum
// distance, directions from the Owen-scrambled Sobol' sampler, so the estimate of the
// cosine-weighted visible fraction converges faster than with random directions. The AO term
// is 1 − strength · (1 − visibility). With ao.mode = "lighten" (§5.5.1's print-friendly AO)
// occlusion instead blends the lit colour towards white by strength · (1 − visibility), so
// crevices turn pale rather than dark and spend no ink.
//
// Adaptive AO (lighting.ao.error = E, docs/rendering.md): a point first traces min_samples pilot
// rays from a scramble of their own; their open count sets how many AO rays n the estimate
// needs for a standard error E; the visibility is then the mean of the first n of the point's
// usual AO rays, which are the same rays fixed sampling traces. The pilot only chooses n and is
// not averaged in: n is then independent of the rays it counts, so the estimate stays unbiased
// (averaging the pilot in biases it, e.g. toward 1 where the pilot happened to see no occluder).
// Everything is keyed by (pixel, sample, dimension, seed), so images stay bit-identical.
//
// Light attenuation (§3.6) scales the shaded colour of every surface point (halos excepted) by
// scene::depthCueFactor at its distance from the camera position: the camera carries the light.
//
// The keys and their defaults: docs/scene-format.md, [lighting] (generated from the schema).
#pragma once

#include <cstdint>
#include <optional>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "frame/shading.h"
#include "geometry/frame.h"
#include "geometry/ray.h"
#include "materials/colormap.h"
#include "materials/textures.h"
#include "tracer/embree_scene.h"
#include "tracer/sampler.h"

namespace gt::tracer {

struct ShadedSample {
  glm::vec4 rgba;      // linear, premultiplied by alpha
  float aoVisibility;  // 1 = unoccluded; background counts as 1
  std::uint32_t rays;  // rays traced for this sample, for the rays/s figure
};

class Integrator {
 public:
  Integrator(const EmbreeScene& scene, const frame::ShadingSettings& settings,
             const Sampler& sampler);

  ShadedSample shade(const geometry::Ray& ray, std::uint64_t pixel,
                     std::uint32_t sampleIndex) const;

  // Cosine-weighted fraction of the hemisphere around `normal` that is open up to the AO
  // distance, estimated with `samples` rays keyed by (pixel, sampleIndex).
  float ambientVisibility(const glm::vec3& point, const glm::vec3& normal,
                          std::uint32_t ignoreGlyph, std::uint64_t pixel, std::uint32_t sampleIndex,
                          int samples) const;
  // The same from a spawn point (EmbreeScene::spawnAt): its rays start at from.point.
  float ambientVisibility(const SpawnPoint& from, const glm::vec3& normal, std::uint64_t pixel,
                          std::uint32_t sampleIndex, int samples) const;

  // The AO visibility with the settings' fixed or adaptive sampling, and the AO rays it took.
  struct AmbientEstimate {
    float visibility;
    std::uint32_t rays;
  };
  AmbientEstimate ambientOcclusion(const glm::vec3& point, const glm::vec3& normal,
                                   std::uint32_t ignoreGlyph, std::uint64_t pixel,
                                   std::uint32_t sampleIndex) const;
  AmbientEstimate ambientOcclusion(const SpawnPoint& from, const glm::vec3& normal,
                                   std::uint64_t pixel, std::uint32_t sampleIndex) const;

  // One surface's colour, AO visibility and the secondary rays it took.
  struct Surface {
    glm::vec3 color;
    float visibility;
    std::uint32_t rays;
  };
  Surface shadeSurface(const geometry::Ray& ray, const TraceHit& hit, std::uint64_t pixel,
                       std::uint32_t sampleIndex) const;

  // The nearest surface along a ray, for the AOVs.
  std::optional<TraceHit> sceneHit(const geometry::Ray& ray) const;

  const frame::ShadingSettings& settings() const { return settings_; }

 private:
  Surface shadeGlyph(const geometry::Ray& ray, const TraceHit& hit, const glm::vec3& p,
                     std::uint64_t pixel, std::uint32_t sampleIndex) const;
  Surface shadeContext(const geometry::Ray& ray, const TraceHit& hit, const glm::vec3& p,
                       std::uint64_t pixel, std::uint32_t sampleIndex) const;
  // albedo × (ambient × AO + light × n·l × shadow), or its lighten twin, with n facing the
  // viewer and the secondary rays leaving from `from`; `bands` > 0 cel-shades n·l.
  Surface light(const glm::vec3& albedo, const glm::vec3& n, const SpawnPoint& from,
                std::uint64_t pixel, std::uint32_t sampleIndex, int bands) const;
  // How many of `count` AO rays from `from` are open, the rays' directions being the points
  // first, first + 1, ... of the pixel's `dimension` sequence.
  int openRays(const SpawnPoint& from, const geometry::Frame& frame, std::uint64_t pixel,
               SampleDimension dimension, std::uint32_t first, int count, std::uint64_t salt) const;
  // The seed of the transparency coins of one secondary ray (tracer/embree_scene.h).
  std::uint64_t transmissionKey(std::uint64_t pixel, std::uint32_t index, std::uint64_t salt) const;

  const EmbreeScene& scene_;
  frame::ShadingSettings settings_;
  const Sampler& sampler_;
};

// Adaptive AO's main ray count for a standard error `error`, from `open` of `pilot` pilot
// rays: ⌈v / error²⌉ with the Agresti–Coull (z = 1) variance v = p̃(1 − p̃), p̃ = (open + ½) /
// (pilot + 1), at least `pilot`, rounded up to a power of two, at most `most`. Binary
// visibility makes the plain sample variance 0 after a few equal rays; the half ray each way
// keeps v > 0 (docs/rendering.md).
int adaptiveAoCount(int open, int pilot, float error, int most);
// Whether a point with these settings traces a pilot: only when some pilot outcome would trace
// fewer rays in all than `samples` (error = 0 is fixed sampling, pilot-free).
bool adaptiveAoPilots(float error, int pilot, int samples);

// Malley's method: a concentric-disk point lifted to the hemisphere around +z.
glm::vec3 cosineHemisphere(const glm::vec2& u);

}  // namespace gt::tracer
