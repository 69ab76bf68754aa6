#include "frame/shading.h"

#include <algorithm>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "materials/colormap.h"

namespace gt::frame {
namespace {
// Three tones (shadow, mid, lit), the usual cel look of the triglyphs in Figure 2.6.
constexpr int kTriglyphCelBands = 3;
}  // namespace

ShadingSettings shadingSettingsFor(const scene::Scene& resolved) {
  const scene::Scene& s = resolved;
  ShadingSettings out;
  out.texture = s.glyphs.texture;
  const scene::DipoleSettings& d = s.glyphs.dipole;
  out.textures.dipole = {static_cast<float>(d.exponent), static_cast<float>(d.ka),
                         static_cast<float>(d.kd), static_cast<float>(d.ks)};
  out.textures.cross.armAngle = static_cast<float>(glm::radians(s.glyphs.cross.armAngle));
  out.textures.cross.spotAngle = static_cast<float>(glm::radians(s.glyphs.cross.spotAngle));
  const std::vector<glm::dvec2>& bands = s.glyphs.rings.intervals;
  out.textures.rings.count = std::min(bands.size(), materials::kMaxRings);
  for (std::size_t i = 0; i < out.textures.rings.count; ++i) {
    out.textures.rings.intervals[i] = {static_cast<float>(bands[i].x),
                                       static_cast<float>(bands[i].y)};
  }
  out.textures.rings.color = materials::srgbToLinear(glm::vec3(s.glyphs.rings.color));
  out.flatGlyphs = s.glyphs.shape == scene::GlyphShape::Square;
  out.softHalo = s.glyphs.halo.style == scene::HaloStyle::Soft;
  out.haloColor = materials::srgbToLinear(glm::vec3(s.glyphs.halo.color));
  out.haloCastsAo = s.glyphs.halo.castsAo;
  out.haloCastsShadows = s.glyphs.halo.castsShadows;
  if (s.glyphs.shape == scene::GlyphShape::Triglyph) {
    out.celBands = kTriglyphCelBands;
    out.edgeWidth = static_cast<float>(s.glyphs.triglyph.edgeWidth);
  }
  out.ambient = static_cast<float>(s.lighting.ambient);
  out.aoSamples = s.lighting.ao.samples;
  out.aoDistance = static_cast<float>(s.lighting.ao.distance.value_or(1.0));
  out.aoStrength = static_cast<float>(s.lighting.ao.strength);
  out.aoError = static_cast<float>(s.lighting.ao.error.value_or(0.0));
  out.aoMinSamples = s.lighting.ao.minSamples;
  out.lightDirection = glm::normalize(glm::vec3(s.lighting.light.direction));
  out.lightIntensity = static_cast<float>(s.lighting.light.intensity);
  out.shadows = s.lighting.light.shadows;
  out.background = materials::srgbToLinear(glm::vec3(s.output.background));
  out.transparent = s.output.transparent;
  out.aoLighten = s.lighting.ao.mode == scene::AoMode::Lighten;
  out.attenuation = s.lighting.attenuation;
  out.eye = glm::vec3(s.camera.position.value_or(glm::dvec3(0.0)));
  return out;
}

}  // namespace gt::frame
