// The geometry of a resolved scene's glyphs, as both renderers need it: the shape, its
// proportions (docs/scene-format.md, [glyphs]), which way squares face, and the halo shell
// (§2.2.3). The tracer builds its Embree user geometry from it, the preview its impostors.
#pragma once

#include <glm/vec3.hpp>

#include "scene/scene.h"

namespace gt::frame {

// The defaults are the scene's (scene/scene.h), narrowed: a default-constructed set of params is
// what geometryParamsFor() gives a default scene's glyphs (the twig's length scale aside, which
// the scene resolves from the data).
struct GlyphGeometryParams {
  scene::GlyphShape shape = scene::GlyphSettings{}.shape;
  float ellipsoidRatio = static_cast<float>(scene::GlyphSettings{}.ellipsoidRatio);
  float cometHeadRatio = static_cast<float>(scene::CometSettings{}.headRatio);
  float arrowShaftRatio = static_cast<float>(scene::ArrowSettings{}.shaftRatio);
  float arrowHeadLengthRatio = static_cast<float>(scene::ArrowSettings{}.headLengthRatio);
  float arrowHeadRadiusRatio = static_cast<float>(scene::ArrowSettings{}.headRadiusRatio);
  bool arrowBaseAtCentre = scene::ArrowSettings{}.base == scene::ArrowBase::AtCentre;
  float triglyphRadiusRatio = static_cast<float>(scene::TriglyphSettings{}.radiusRatio);
  float twigLengthScale = 1.0f;
  float twigRadiusRatio = static_cast<float>(scene::TwigSettings{}.radiusRatio);
  float triglyphTaper = static_cast<float>(scene::TriglyphSettings{}.taper);
  // Squares face the camera: towards `eye` (perspective), or along `towardsViewer`
  // (orthographic), with edges along the camera's up.
  bool squaresFaceDirection = false;
  glm::vec3 eye{0.0f};
  glm::vec3 towardsViewer{0.0f, 0.0f, 1.0f};
  glm::vec3 cameraUp{0.0f, 0.0f, 1.0f};
  // Halos (§2.2.3): a silhouette shell, the glyph scaled so that it reaches haloWidth further
  // (world units, or pixels at the glyph's distance when haloInPixels), hit only by rays that
  // miss the glyph itself: a band around the silhouette, exact at any resolution.
  bool halo = false;
  float haloWidth = static_cast<float>(scene::HaloSettings{}.width);
  bool haloInPixels = false;
  float pixelFootprint = 0.0f;  // world units per pixel: per unit distance (perspective) or flat
  bool orthographic = false;
};

// The geometry parameters of a resolved scene's glyphs.
GlyphGeometryParams geometryParamsFor(const scene::Scene& resolved);

}  // namespace gt::frame
