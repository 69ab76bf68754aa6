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
  // The seed of the transparency coins of one secondary ray (tracer/embree_scene.h).
  std::uint64_t transmissionKey(std::uint64_t pixel, std::uint32_t index, std::uint64_t salt) const;

  const EmbreeScene& scene_;
  frame::ShadingSettings settings_;
  const Sampler& sampler_;
};

// Malley's method: a concentric-disk point lifted to the hemisphere around +z.
glm::vec3 cosineHemisphere(const glm::vec2& u);

}  // namespace gt::tracer
