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

FrameSequence::FrameSequence(const scene::Scene& scene) : scene_(scene), chain_(scene) {}

PreparedFrame FrameSequence::prepare(std::optional<std::int64_t> timestep) {
  PreparedFrame frame;
  frame.resolved = scene_;
  scene::FilteredField filtered = chain_.run(timestep);
  // The timestep actually shown, so the resolved scene in the image names it whether it came
  // from --frames, [data] timestep or the nearest timestep to [data] time.
  if (filtered.time.timestep) frame.resolved.data.timestep = filtered.time.timestep;
  frame.resolved.data.time = filtered.time.time;
  frame.stats = scene::computeStats(filtered.field);
  if (const auto& grid = filtered.field.grid; grid && grid->pointCount() > 0) {
    // Frame the grid itself, not the displaced points: the default camera must hold still
    // while the glyphs move.
    frame.stats.lower = glm::vec3(grid->origin);
    frame.stats.upper =
        glm::vec3(grid->position(grid->dims.x - 1, grid->dims.y - 1, grid->dims.z - 1));
    const glm::vec3 lo = glm::min(frame.stats.lower, frame.stats.upper);
    frame.stats.upper = glm::max(frame.stats.lower, frame.stats.upper);
    frame.stats.lower = lo;
  }
  scene::QuantityRanges ranges;
  if (scene_.glyphs.autoRange == scene::AutoRange::Series) {
    if (!seriesRanges_) {
      // A chain of its own, stepping forward through every timestep (its displacement cache
      // makes that one step each), leaves this chain's caches for the frames.
      scene::FilterChain all(scene_);
      const std::size_t count = all.source().timestepCount().value_or(1);
      for (std::size_t k = 0; k < count; ++k) {
        const scene::QuantityRanges r =
            scene::rangesOf(scene_, all.run(static_cast<std::int64_t>(k)));
        if (k == 0)
          seriesRanges_ = r;
        else
          seriesRanges_->merge(r);
      }
    }
    ranges = *seriesRanges_;
  } else {
    ranges = scene::rangesOf(scene_, filtered);
  }
  scene::resolveDefaults(frame.resolved, filtered, frame.stats, ranges);
  frame.glyphs = scene::buildGlyphs(frame.resolved, filtered, &frame.report);
  frame.field = std::move(filtered.field);
  frame.data = std::move(filtered.data);
  if (frame.data) frame.context = buildContext(frame.resolved, *frame.data, frame.field);
  return frame;
}

PreparedFrame prepareFrame(const scene::Scene& scene) {
  return FrameSequence(scene).prepare();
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
  out.aoLighten = s.lighting.ao.mode == scene::AoMode::Lighten;
  out.attenuation = s.lighting.attenuation;
  out.eye = glm::vec3(s.camera.position.value_or(glm::dvec3(0.0)));
  return out;
}

std::optional<ColorbarSpec> colorbarSpecFor(const scene::Scene& resolved) {
  const scene::ColorbarSettings& c = resolved.colorbar;
  if (!c.enabled) return std::nullopt;
  if (resolved.glyphs.color)
    throw scene::SceneError(
        "colorbar: the glyphs have one constant colour (glyphs.color), so there is no colormap "
        "to explain; allowed: remove glyphs.color, or the [colorbar] table");
  ColorbarSpec spec;
  spec.enabled = true;
  spec.title = c.title.value_or(resolved.glyphs.colorBy);
  spec.units = c.units;
  switch (c.corner) {
    case scene::Corner::TopLeft:
      spec.corner = ColorbarCorner::TopLeft;
      break;
    case scene::Corner::TopRight:
      spec.corner = ColorbarCorner::TopRight;
      break;
    case scene::Corner::BottomLeft:
      spec.corner = ColorbarCorner::BottomLeft;
      break;
    case scene::Corner::BottomRight:
      spec.corner = ColorbarCorner::BottomRight;
      break;
  }
  spec.orientation = c.orientation == scene::BarOrientation::Vertical
                         ? ColorbarOrientation::Vertical
                         : ColorbarOrientation::Horizontal;
  spec.length = c.length;
  spec.thickness = c.thickness;
  spec.format = c.format;
  spec.background = c.background;
  try {
    validateColorbarSpec(spec);
  } catch (const std::invalid_argument& e) {
    throw scene::SceneError(e.what());
  }
  return spec;
}

std::string colorbarSvgFor(const PreparedFrame& frame) {
  const scene::Scene& s = frame.resolved;
  const std::optional<ColorbarSpec> spec = colorbarSpecFor(s);
  if (!spec) return {};
  const glm::dvec2 range = s.glyphs.colorRange.value_or(glm::dvec2(0.0, 1.0));
  return colorbarSvg(*spec, materials::Colormap::byName(s.glyphs.colormap), range.x, range.y,
                     s.output.width, s.output.height);
}

RenderResult renderFrame(const PreparedFrame& frame, const RenderControl& control) {
  const scene::Scene& s = frame.resolved;
  const EmbreeScene embree(frame.glyphs, geometryParamsFor(s), control.threads, frame.context);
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
  if (const std::optional<ColorbarSpec> legend = colorbarSpecFor(s)) {
    const glm::dvec2 range = s.glyphs.colorRange.value_or(glm::dvec2(0.0, 1.0));
    const ColorbarRaster raster =
        rasterizeColorbar(*legend, materials::Colormap::byName(s.glyphs.colormap), range.x, range.y,
                          s.output.width, s.output.height);
    result.warnings = raster.warnings;
    ColorbarSink sink(*result.film, raster);
    result.stats = renderer.render(sink, control.progress, control.cancel);
  } else {
    result.stats = renderer.render(*result.film, control.progress, control.cancel);
  }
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
