#include "tracer/pipeline.h"

#include <algorithm>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "glyphtrace/version.h"
#include "materials/colormap.h"
#include "scene/data_source.h"
#include "scene/scene_parser.h"
#include "tracer/camera.h"
#include "tracer/embree_scene.h"
#include "tracer/pixel_filter.h"
#include "tracer/sampler.h"
#include "tracer/sha256.h"

namespace gt::tracer {

PreparedFrame prepareFrame(const scene::Scene& scene) {
  PreparedFrame frame;
  frame.resolved = scene;
  const auto source = scene::makeDataSource(scene.data);
  frame.field = source->sample(scene.data.time);
  frame.stats = scene::computeStats(frame.field);
  scene::resolveDefaults(frame.resolved, frame.field, frame.stats);
  frame.glyphs = scene::buildGlyphs(frame.resolved, frame.field, &frame.report);
  return frame;
}

namespace {
// Three tones (shadow, mid, lit), the usual cel look of the triglyphs in Figure 2.6.
constexpr int kTriglyphCelBands = 3;
}  // namespace

ShadingSettings shadingSettingsFor(const scene::Scene& resolved) {
  const scene::Scene& s = resolved;
  ShadingSettings out;
  switch (s.glyphs.texture) {
    case scene::Texture::Flat:
      out.texture = materials::TextureKind::Flat;
      break;
    case scene::Texture::Diffuse:
      out.texture = materials::TextureKind::Diffuse;
      break;
    case scene::Texture::Dipole:
      out.texture = materials::TextureKind::Dipole;
      break;
    case scene::Texture::Cross:
      out.texture = materials::TextureKind::Cross;
      break;
    case scene::Texture::Rings:
      out.texture = materials::TextureKind::Rings;
      break;
  }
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
  out.coloring = scene::colorMappingFor(s);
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
  out.lightDirection = glm::normalize(glm::vec3(s.lighting.light.direction));
  out.lightIntensity = static_cast<float>(s.lighting.light.intensity);
  out.shadows = s.lighting.light.shadows;
  out.background = materials::srgbToLinear(glm::vec3(s.output.background));
  out.transparent = s.output.transparent;
  return out;
}

RenderResult renderFrame(const PreparedFrame& frame, const RenderControl& control) {
  const scene::Scene& s = frame.resolved;
  const EmbreeScene embree(frame.glyphs, geometryParamsFor(s), control.threads,
                           opacityMappingFor(s.glyphs));
  const Camera camera(s.camera, s.output.width, s.output.height);
  const Sampler sampler(s.seed);
  const Integrator integrator(embree, shadingSettingsFor(s), sampler);
  const PixelFilter filter(s.output.filter, static_cast<float>(s.output.filterRadius));
  RenderSettings settings;
  settings.width = s.output.width;
  settings.height = s.output.height;
  settings.samples = s.output.samples;
  settings.tileSize = control.tileSize.value_or(s.output.tileSize);
  settings.threads = control.threads;
  settings.onlyPixel = control.onlyPixel;
  settings.onlySample = control.onlySample;
  const Renderer renderer(camera, integrator, filter, sampler, settings);

  RenderResult result;
  result.film = std::make_unique<ImageFilm>(s.output.width, s.output.height);
  result.bvhSeconds = embree.buildSeconds();
  result.stats = renderer.render(*result.film, control.progress, control.cancel);
  return result;
}

ImageMetadata metadataFor(const PreparedFrame& frame) {
  ImageMetadata m;
  m.version = kVersion;
  m.sceneSha256 = sha256Hex(frame.resolved.sourceText);
  m.resolvedScene = scene::toToml(frame.resolved);
  m.seed = frame.resolved.seed;
  return m;
}

}  // namespace gt::tracer
