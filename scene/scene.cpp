#include "scene/scene.h"

namespace gt::scene {

DipoleSettings defaultDipole(GlyphShape shape) {
  // Thesis §5.4.1 publishes one tuned set per shape; the values are copied, not derived.
  switch (shape) {
    case GlyphShape::Sphere:
      return {.exponent = 10.0, .ka = 0.8, .kd = 0.3, .ks = 0.8};
    case GlyphShape::Ellipsoid:
    // The thesis tuned only spheres and ellipsoids; the comet is a thin ellipsoid (§2.1.4)
    // and the arrow as elongated, so both take the ellipsoid's set.
    case GlyphShape::Comet:
    case GlyphShape::Arrow:
    case GlyphShape::Triglyph:
    case GlyphShape::Square:
    case GlyphShape::Twig:
      break;
  }
  return {.exponent = 100.0, .ka = 0.7, .kd = 0.4, .ks = 0.6};
}

std::optional<double> unitsPerInch(HaloUnits units) {
  switch (units) {
    case HaloUnits::Millimetres:
      return kMillimetresPerInch;
    case HaloUnits::Points:
      return kPointsPerInch;
    case HaloUnits::Inches:
      return 1.0;
    case HaloUnits::Size:
    case HaloUnits::Pixels:
      break;
  }
  return std::nullopt;
}

std::optional<double> unitsPerInch(LengthUnits units) {
  switch (units) {
    case LengthUnits::Millimetres:
      return kMillimetresPerInch;
    case LengthUnits::Points:
      return kPointsPerInch;
    case LengthUnits::Inches:
      return 1.0;
    case LengthUnits::Pixels:
      break;
  }
  return std::nullopt;
}

}  // namespace gt::scene
