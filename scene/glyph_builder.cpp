#include "scene/glyph_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <tbb/parallel_invoke.h>
#include <glm/geometric.hpp>

#include "materials/colormap.h"
#include "scene/depth_cue.h"
#include "scene/field_stats.h"
#include "scene/glyph_subset.h"
#include "scene/point_hash.h"
#include "scene/visibility_functions.h"

namespace gt::scene {
namespace {

double unitFromBits(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1p-53;  // 53 random bits in [0, 1)
}

}  // namespace

float visibility(ScaleMapping mapping, float scaleFactor, float normalizedMagnitude) {
  const float s = scaleFactor;
  const float x = std::max(normalizedMagnitude, 0.0f);
  float v = 1.0f;
  switch (mapping) {
    case ScaleMapping::Linear:
      v = s * x;
      break;
    case ScaleMapping::Power:
      v = std::pow(x, s);
      break;
    case ScaleMapping::Exponential: {
      // In double, and for s > 0 as e^{s(x−1)}·(1 − e^{−sx})/(1 − e^{−s}): e^s overflows float
      // for s > 88.7, which made every x below 1 come out as 0 or 1.
      const double sd = s;
      const double xd = x;
      v = sd > 0.0 ? static_cast<float>(std::exp(sd * (xd - 1.0)) *
                                        (std::expm1(-sd * xd) / std::expm1(-sd)))
                   : static_cast<float>(std::expm1(sd * xd) / std::expm1(sd));
      break;
    }
    case ScaleMapping::Log:
      v = std::log1p(s * x) / std::log1p(s);
      break;
    case ScaleMapping::Uniform:
    // The curve and the temporal functions need more than x (control points, history):
    // buildGlyphs evaluates them itself (scene/visibility_functions.h) and never asks here.
    case ScaleMapping::Bezier:
    case ScaleMapping::LinearHistory:
    case ScaleMapping::OrientationDifference:
      v = 1.0f;
      break;
  }
  return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 1.0f;
}

glm::vec3 jitterOffset(std::uint64_t pointIndex, std::uint64_t seed, const glm::dvec3& spacing,
                       double amount) {
  const std::uint64_t h0 = splitmix(seed ^ splitmix(pointIndex));
  const std::uint64_t h1 = splitmix(h0);
  const std::uint64_t h2 = splitmix(h1);
  const glm::dvec3 u(unitFromBits(h0), unitFromBits(h1), unitFromBits(h2));
  return glm::vec3((2.0 * u - 1.0) * amount * spacing);
}

materials::ColorMapping colorMappingFor(const Scene& resolved) {
  const GlyphSettings& g = resolved.glyphs;
  materials::ColorMapping m;
  if (g.color) {
    m.constant = materials::srgbToLinear(glm::vec3(*g.color));
    return m;
  }
  const glm::dvec2 range = g.colorRange.value_or(glm::dvec2(0.0, 1.0));
  m.colormap = &materials::Colormap::byName(g.colormap);
  m.lo = static_cast<float>(range.x);
  m.hi = static_cast<float>(range.y);
  return m;
}

GlyphSet buildGlyphs(const Scene& scene, const VectorField& field, GlyphBuildReport* report,
                     std::vector<std::uint32_t>* sourceIndex) {
  return buildGlyphs(scene, magnitudesOf(field), report, sourceIndex);
}

GlyphSet buildGlyphs(const Scene& scene, const FilteredField& frame, GlyphBuildReport* report,
                     std::vector<std::uint32_t>* sourceIndex) {
  const VectorField& field = frame.field;
  const GlyphSettings& g = scene.glyphs;
  const float baseSize = static_cast<float>(g.size.value_or(1.0));
  const double magMax = g.magnitudeMax.value_or(1.0);
  const bool jitter = g.jitter > 0.0 && field.grid.has_value();
  const bool colorJitter = g.colorJitter.amount > 0.0;
  const materials::ColorMapping coloring = colorMappingFor(scene);
  const bool opacityFromVisibility = g.visibilityTo != VisibilityTarget::Scale;
  const float constantOpacity = static_cast<float>(g.opacity);
  // §3.5's fog of science: opacity falls off with the glyph's distance from the camera.
  const DepthCueSettings& fog = scene.lighting.fog;
  const glm::dvec3 eye = scene.camera.position.value_or(glm::dvec3(0.0));
  const auto fogAt = [&](const glm::vec3& p) {
    return fog.enabled ? depthCueFactor(fog, glm::length(glm::dvec3(p) - eye)) : 1.0f;
  };

  // The visibility of point i in [0, 1] (§2.5), from the function the scene names.
  const auto visibilityAt = [&](std::size_t i) -> float {
    const double x = static_cast<double>(frame.scaleInput[i]) / magMax;
    switch (g.scale) {
      case ScaleMapping::Bezier:
        return bezierVisibility(std::abs(x), g.bezier);
      case ScaleMapping::LinearHistory:
        return linearHistoryVisibility(static_cast<double>(frame.twoBack[i]) / magMax,
                                       static_cast<double>(frame.oneBack[i]) / magMax, x,
                                       g.history);
      case ScaleMapping::OrientationDifference:
        return frame.history[i];
      default:
        return visibility(g.scale, static_cast<float>(g.scaleFactor),
                          static_cast<float>(std::abs(x)));
    }
  };

  std::vector<std::uint8_t> ownSubset;
  const std::vector<std::uint8_t>* subset = frame.subset.get();
  if (!subset) {
    ownSubset = glyphSubset(g, scene.seed, frame.data ? *frame.data : field);
    subset = &ownSubset;
  }
  const bool thinning = !subset->empty();

  // What becomes of point i: one decision, made alike in both passes below.
  enum class Fate { Thinned, NonFinite, NonFiniteQuantity, HiddenZero, Culled, Dot, Glyph };
  const auto fateOf = [&](std::size_t i, double& norm, float& vis) {
    if (thinning && (*subset)[i] == 0) return Fate::Thinned;
    const glm::vec3& v = field.vectors[i];
    if (!finite3(v) || !finite3(field.positions[i])) return Fate::NonFinite;
    if (!std::isfinite(frame.scaleInput[i]) || !std::isfinite(frame.colorValue[i]))
      return Fate::NonFiniteQuantity;
    norm = magnitudeOf(v);
    if (norm == 0.0) return g.zeroVectors == ZeroVectorLook::Hide ? Fate::HiddenZero : Fate::Dot;
    vis = visibilityAt(i);
    if (!(vis > 0.0f) || vis < static_cast<float>(g.minScale)) return Fate::Culled;
    return Fate::Glyph;
  };

  // Two passes over fixed chunks (scene/field_stats.h): the first counts each chunk's glyphs, so
  // that each chunk's place in the set is known; the second writes them there, in point order.
  // The set is the serial loop's whatever the thread count, and it is allocated once, at its
  // final size, without a per-glyph copy.
  const std::size_t n = field.vectors.size();
  const std::size_t chunks = (n + kPointChunk - 1) / kPointChunk;
  std::vector<GlyphBuildReport> reports(chunks);
  std::vector<std::size_t> start(chunks + 1, 0);
  forEachPointChunk(n, [&](std::size_t c, std::size_t begin, std::size_t end) {
    GlyphBuildReport& r = reports[c];
    std::size_t kept = 0;
    for (std::size_t i = begin; i < end; ++i) {
      double norm = 0.0;
      float vis = 0.0f;
      switch (fateOf(i, norm, vis)) {
        case Fate::Thinned:
          ++r.thinned;
          break;
        case Fate::NonFinite:
          ++r.skippedNonFinite;
          break;
        case Fate::NonFiniteQuantity:
          ++r.skippedNonFiniteQuantity;
          break;
        case Fate::HiddenZero:
          ++r.hiddenZero;
          break;
        case Fate::Culled:
          ++r.culledSmall;
          break;
        case Fate::Dot:
        case Fate::Glyph:
          ++kept;
          break;
      }
    }
    start[c + 1] = kept;
  });
  GlyphBuildReport local;
  for (std::size_t c = 0; c < chunks; ++c) {
    start[c + 1] += start[c];
    local.skippedNonFinite += reports[c].skippedNonFinite;
    local.skippedNonFiniteQuantity += reports[c].skippedNonFiniteQuantity;
    local.hiddenZero += reports[c].hiddenZero;
    local.culledSmall += reports[c].culledSmall;
    local.thinned += reports[c].thinned;
  }
  const std::size_t total = start[chunks];

  GlyphSet set;
  // The arrays are zero-filled (and their pages faulted in) side by side.
  tbb::parallel_invoke([&] { set.center.resize(total); }, [&] { set.direction.resize(total); },
                       [&] { set.size.resize(total); }, [&] { set.magnitude.resize(total); },
                       [&] { set.color.resize(total); },
                       [&] {
                         if (sourceIndex) {
                           sourceIndex->clear();
                           sourceIndex->resize(total);
                         }
                       });
  forEachPointChunk(n, [&](std::size_t c, std::size_t begin, std::size_t end) {
    std::size_t k = start[c];
    const auto put = [&](std::size_t i, const glm::vec3& p, const glm::vec3& dir, float magnitude,
                         float size, std::uint32_t rgba) {
      set.center[k] = p;
      set.direction[k] = encodeDirection(dir);
      set.size[k] = size;
      set.magnitude[k] = magnitude;
      set.color[k] = rgba;
      if (sourceIndex) (*sourceIndex)[k] = static_cast<std::uint32_t>(i);
      ++k;
    };
    for (std::size_t i = begin; i < end; ++i) {
      double norm = 0.0;
      float vis = 0.0f;
      const Fate fate = fateOf(i, norm, vis);
      if (fate != Fate::Dot && fate != Fate::Glyph) continue;
      glm::vec3 p = field.positions[i];
      if (jitter) p += jitterOffset(i, scene.seed, field.grid->spacing, g.jitter);
      const float brightness =
          colorJitter ? colorJitterFactor(i, scene.seed, g.colorJitter.amount) : 1.0f;
      if (fate == Fate::Dot) {
        // No direction, so no visibility either: a dot at the constant opacity.
        put(i, p, glm::vec3(0.0f), 0.0f, baseSize * kZeroDotScale,
            packColor(coloring(0.0f) * brightness, constantOpacity * fogAt(p)));
        continue;
      }
      const glm::vec3 colour = coloring(frame.colorValue[i]) * brightness;
      // With visibility driving opacity only, every drawn glyph keeps the full size.
      const float scale = g.visibilityTo == VisibilityTarget::Opacity ? 1.0f : vis;
      const float opacity =
          (opacityFromVisibility ? constantOpacity * vis : constantOpacity) * fogAt(p);
      put(i, p, glm::vec3(glm::dvec3(field.vectors[i]) / norm), static_cast<float>(norm),
          baseSize * scale, packColor(colour, opacity));
    }
  });
  if (report) *report = local;
  return set;
}

}  // namespace gt::scene
