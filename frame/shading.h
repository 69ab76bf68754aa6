// How a resolved scene's surfaces are shaded, as both renderers need it: the texture (§2.2),
// lighting and AO, halos (§2.2.3), the squares' flat colour (§2.1.1), the triglyphs' cel bands
// (§2.1.6), depth cues (§3.5, §3.6). The keys are documented in docs/scene-format.md.
#pragma once

#include <glm/vec3.hpp>

#include "materials/textures.h"
#include "scene/scene.h"

namespace gt::frame {

struct ShadingSettings {
  materials::TextureKind texture = materials::TextureKind::Dipole;
  materials::TextureParams textures{materials::kEllipsoidDipole, {}, {}};
  float ambient = 0.6f;
  int aoSamples = 16;
  float aoDistance = 1.0f;
  float aoStrength = 1.0f;
  // Adaptive AO (tracer/integrator.h): the target standard error, 0 for fixed sampling.
  float aoError = 0.0f;
  int aoMinSamples = scene::AmbientOcclusionSettings{}.minSamples;
  glm::vec3 lightDirection{0.0f, 0.0f, 1.0f};  // unit, towards the light
  float lightIntensity = 0.7f;
  bool shadows = false;
  glm::vec3 background{1.0f};  // linear RGB
  // Squares (§2.1.1) are one flat colour, whatever the texture.
  bool flatGlyphs = false;
  // Triglyphs (§2.1.6) are cel-shaded: n·l in this many bands (0: smooth), with dark edges
  // where the hit is within edgeWidth (a fraction of the glyph size) of a face's edge.
  int celBands = 0;
  // Halos (§2.2.3): hard = the halo colour, soft = a blend from the glyph's colour at the
  // silhouette to the halo colour at the halo's outer edge. By default they hide what lies
  // behind them but neither cast AO nor shadows.
  bool softHalo = false;
  glm::vec3 haloColor{0.0f};
  bool haloCastsAo = false;
  bool haloCastsShadows = false;
  float edgeWidth = 0.0f;
  bool transparent = false;
  bool aoLighten = false;
  scene::DepthCueSettings attenuation;  // resolved: start and end set when enabled
  glm::vec3 eye{0.0f};                  // the camera position, for attenuation
};

ShadingSettings shadingSettingsFor(const scene::Scene& resolved);

}  // namespace gt::frame
