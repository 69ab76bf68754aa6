#include "scene/filters.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "materials/colormap.h"
#include "scene/visibility_functions.h"

namespace gt::scene {
namespace {

// Default view: from the south-west and above, the usual oblique look at a seismic volume.
const glm::dvec3 kDefaultViewFrom{-1.0, -2.0, 1.2};
// Room left around the data when framing it.
constexpr double kFramingMargin = 1.08;

bool finite3(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::uint64_t splitmix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double unitFromBits(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1p-53;  // 53 random bits in [0, 1)
}

// |v| in double: squaring float components below ~1e-19 or above ~1e19 leaves float range, which
// made tiny vectors zero vectors and huge ones of infinite magnitude (and zero direction).
double magnitudeOf(const glm::vec3& v) {
  return glm::length(glm::dvec3(v));
}

}  // namespace

FieldStats computeStats(const VectorField& field) {
  FieldStats s;
  s.count = field.vectors.size();
  float lo = std::numeric_limits<float>::infinity();
  std::vector<float> magnitudes;
  magnitudes.reserve(field.vectors.size());
  float hi = 0.0f;
  glm::vec3 lower(std::numeric_limits<float>::infinity());
  glm::vec3 upper(-std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < field.vectors.size(); ++i) {
    const glm::vec3& v = field.vectors[i];
    const glm::vec3& p = field.positions[i];
    if (!finite3(v) || !finite3(p)) {
      ++s.nonFinite;
      continue;
    }
    lower = glm::min(lower, p);
    upper = glm::max(upper, p);
    const float m = static_cast<float>(magnitudeOf(v));
    if (m == 0.0f) {
      ++s.zero;
      continue;
    }
    lo = std::min(lo, m);
    hi = std::max(hi, m);
    magnitudes.push_back(m);
  }
  if (hi > 0.0f) {
    s.minMagnitude = lo;
    s.maxMagnitude = hi;
    const auto k = static_cast<std::size_t>(
        std::floor(kRobustMagnitudeQuantile * static_cast<double>(magnitudes.size() - 1)));
    std::nth_element(magnitudes.begin(), magnitudes.begin() + static_cast<std::ptrdiff_t>(k),
                     magnitudes.end());
    s.robustMaxMagnitude = magnitudes[k];
  }
  if (lower.x <= upper.x) {
    s.lower = lower;
    s.upper = upper;
  }
  return s;
}

namespace {

// The kRobustMagnitudeQuantile (and, for `low`, 1 − it) quantile of the finite values, or
// nullopt when there are none. `absolute` takes |value| and leaves out zeros.
std::optional<double> quantileOf(const std::vector<float>& values, bool absolute, bool low) {
  std::vector<float> kept;
  kept.reserve(values.size());
  for (const float v : values) {
    if (!std::isfinite(v)) continue;
    if (absolute) {
      if (v != 0.0f) kept.push_back(std::abs(v));
    } else {
      kept.push_back(v);
    }
  }
  if (kept.empty()) return std::nullopt;
  const double q = low ? 1.0 - kRobustMagnitudeQuantile : kRobustMagnitudeQuantile;
  const auto k = static_cast<std::size_t>(std::floor(q * static_cast<double>(kept.size() - 1)));
  std::nth_element(kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(k), kept.end());
  return kept[k];
}

bool isBuiltInQuantity(const std::string& name) {
  return name == "magnitude" || name == "x" || name == "y" || name == "z" || name == "divergence" ||
         name == "curl" || name == "gradient";
}

}  // namespace

void QuantityRanges::merge(const QuantityRanges& other) {
  scaleMax = std::max(scaleMax, other.scaleMax);
  color = {std::min(color.x, other.color.x), std::max(color.y, other.color.y)};
}

QuantityRanges rangesOf(const Scene& scene, const FilteredField& frame) {
  QuantityRanges r;
  r.scaleMax = quantileOf(frame.scaleInput, /*absolute=*/true, /*low=*/false).value_or(1.0);
  const std::string& by = scene.glyphs.colorBy;
  if (!isBuiltInQuantity(by)) {
    const auto lo = quantileOf(frame.colorValue, false, true);
    const auto hi = quantileOf(frame.colorValue, false, false);
    r.color = lo && hi && *lo < *hi ? glm::dvec2(*lo, *hi)
                                    : glm::dvec2(lo.value_or(0.0), lo.value_or(0.0) + 1.0);
  } else {
    const double top = quantileOf(frame.colorValue, true, false).value_or(1.0);
    r.color = isSignedQuantity(by) ? glm::dvec2(-top, top) : glm::dvec2(0.0, top);
  }
  return r;
}

FilteredField magnitudesOf(const VectorField& field) {
  FilteredField f;
  f.field = field;
  f.scaleInput.resize(field.vectors.size());
  for (std::size_t i = 0; i < field.vectors.size(); ++i)
    f.scaleInput[i] = static_cast<float>(magnitudeOf(field.vectors[i]));
  f.colorValue = f.scaleInput;
  return f;
}

void resolveDefaults(Scene& scene, const VectorField& field, const FieldStats& stats) {
  const FilteredField frame = magnitudesOf(field);
  resolveDefaults(scene, frame, stats, rangesOf(scene, frame));
}

void resolveDefaults(Scene& scene, const FilteredField& frame, const FieldStats& stats,
                     const QuantityRanges& ranges) {
  const VectorField& field = frame.field;
  GlyphSettings& g = scene.glyphs;
  if (!g.size) {
    double spacing = 1.0;
    if (field.grid) {
      spacing = std::min({field.grid->spacing.x, field.grid->spacing.y, field.grid->spacing.z});
    } else if (stats.count > 0) {
      // Scattered points: the mean spacing of a uniform cloud filling the bounds.
      const glm::dvec3 extent = glm::dvec3(stats.upper - stats.lower);
      const double volume =
          std::max(extent.x, 1e-30) * std::max(extent.y, 1e-30) * std::max(extent.z, 1e-30);
      spacing = std::cbrt(volume / static_cast<double>(stats.count));
    }
    g.size = kDefaultSizePerSpacing * spacing;
  }
  if (!g.magnitudeMax) g.magnitudeMax = ranges.scaleMax > 0.0 ? ranges.scaleMax : 1.0;
  if (!g.colorRange) g.colorRange = ranges.color;
  if (!g.twig.lengthScale) g.twig.lengthScale = 2.0 * *g.size / *g.magnitudeMax;
  if (!scene.lighting.ao.distance) {
    scene.lighting.ao.distance = kDefaultAoDistancePerSize * *g.size;
  }

  CameraSettings& cam = scene.camera;
  const glm::dvec3 lower = glm::dvec3(stats.lower) - *g.size;
  const glm::dvec3 upper = glm::dvec3(stats.upper) + *g.size;
  const glm::dvec3 centre = 0.5 * (lower + upper);
  if (!cam.lookAt) cam.lookAt = centre;
  // A sphere around look_at that holds the data: larger when the user aimed off-centre.
  const double radius =
      std::max(0.5 * glm::length(upper - lower) + glm::length(*cam.lookAt - centre), 1e-6);
  const double aspect =
      static_cast<double>(scene.output.width) / static_cast<double>(scene.output.height);
  if (cam.projection == Projection::Perspective) {
    if (!cam.position) {
      const double halfV = glm::radians(cam.fov) * 0.5;
      const double halfH = std::atan(std::tan(halfV) * aspect);
      const double distance = kFramingMargin * radius / std::sin(std::min(halfV, halfH));
      cam.position = *cam.lookAt + glm::normalize(kDefaultViewFrom) * distance;
    }
  } else {
    if (!cam.viewHeight) cam.viewHeight = 2.0 * kFramingMargin * radius / std::min(1.0, aspect);
    if (!cam.position) cam.position = *cam.lookAt + glm::normalize(kDefaultViewFrom) * 4.0 * radius;
  }
  resolveDepthCue(scene.lighting.fog, *cam.position, lower, upper);
  resolveDepthCue(scene.lighting.attenuation, *cam.position, lower, upper);
}

void resolveDepthCue(DepthCueSettings& cue, const glm::dvec3& eye, const glm::dvec3& lower,
                     const glm::dvec3& upper) {
  if (!cue.enabled || (cue.start && cue.end)) return;
  const double nearest = glm::length(eye - glm::clamp(eye, lower, upper));
  double farthest = nearest;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 corner(c & 1 ? upper.x : lower.x, c & 2 ? upper.y : lower.y,
                            c & 4 ? upper.z : lower.z);
    farthest = std::max(farthest, glm::length(eye - corner));
  }
  if (!cue.start) cue.start = cue.end ? std::min(nearest, 0.5 * *cue.end) : nearest;
  if (!cue.end) {
    // A start given beyond the data still needs a falloff of some depth: the data's own.
    const double depth = std::max(farthest - nearest, 1e-9 * std::max(1.0, *cue.start));
    cue.end = farthest > *cue.start ? farthest : *cue.start + depth;
  }
}

float depthCueFactor(const DepthCueSettings& cue, double distance) {
  if (!cue.enabled) return 1.0f;
  const double start = cue.start.value_or(0.0);
  const double end = std::max(cue.end.value_or(start + 1.0), start);
  const double w = end > start ? std::clamp((distance - start) / (end - start), 0.0, 1.0)
                               : (distance > start ? 1.0 : 0.0);
  return static_cast<float>(1.0 - w * (1.0 - cue.minimum));
}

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

  GlyphBuildReport local;
  GlyphSet set;
  if (sourceIndex) sourceIndex->clear();
  set.reserve(field.vectors.size());
  for (std::size_t i = 0; i < field.vectors.size(); ++i) {
    const glm::vec3& v = field.vectors[i];
    glm::vec3 p = field.positions[i];
    if (!finite3(v) || !finite3(p)) {
      ++local.skippedNonFinite;
      continue;
    }
    if (!std::isfinite(frame.scaleInput[i]) || !std::isfinite(frame.colorValue[i])) {
      ++local.skippedNonFiniteQuantity;
      continue;
    }
    if (jitter) p += jitterOffset(i, scene.seed, field.grid->spacing, g.jitter);
    const float brightness =
        colorJitter ? colorJitterFactor(i, scene.seed, g.colorJitter.amount) : 1.0f;
    const glm::vec3 colour = coloring(frame.colorValue[i]) * brightness;
    const double norm = magnitudeOf(v);
    const float magnitude = static_cast<float>(norm);
    if (norm == 0.0) {
      if (g.zeroVectors == ZeroVectorLook::Hide) {
        ++local.hiddenZero;
        continue;
      }
      // No direction, so no visibility either: a dot at the constant opacity.
      set.push(p, glm::vec3(0.0f), 0.0f, baseSize * kZeroDotScale,
               packColor(coloring(0.0f) * brightness, constantOpacity * fogAt(p)));
      if (sourceIndex) sourceIndex->push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    const float vis = visibilityAt(i);
    if (!(vis > 0.0f) || vis < static_cast<float>(g.minScale)) {
      ++local.culledSmall;
      continue;
    }
    // With visibility driving opacity only, every drawn glyph keeps the full size.
    const float scale = g.visibilityTo == VisibilityTarget::Opacity ? 1.0f : vis;
    const float opacity =
        (opacityFromVisibility ? constantOpacity * vis : constantOpacity) * fogAt(p);
    set.push(p, glm::vec3(glm::dvec3(v) / norm), magnitude, baseSize * scale,
             packColor(colour, opacity));
    if (sourceIndex) sourceIndex->push_back(static_cast<std::uint32_t>(i));
  }
  if (report) *report = local;
  return set;
}

}  // namespace gt::scene
