// The geometry of a resolved scene's glyphs, as both renderers need it: the shape, its
// proportions (docs/scene-format.md, [glyphs]), which way squares face, and the halo shell
// (§2.2.3). The tracer builds its Embree user geometry from it, the preview its impostors.
#pragma once

#include <glm/vec3.hpp>

#include "scene/scene.h"

namespace gt::frame {

struct GlyphGeometryParams {
  scene::GlyphShape shape = scene::GlyphShape::Ellipsoid;
  float ellipsoidRatio = 0.35f;
  float cometHeadRatio = 0.35f;
  float arrowShaftRatio = 0.12f;
  float arrowHeadLengthRatio = 0.6f;
  float arrowHeadRadiusRatio = 0.3f;
  bool arrowBaseAtCentre = false;
  float triglyphRadiusRatio = 0.3f;
  float twigLengthScale = 1.0f;
  float twigRadiusRatio = 0.05f;
  float triglyphTaper = 0.5f;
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
  float haloWidth = 0.1f;
  bool haloInPixels = false;
  float pixelFootprint = 0.0f;  // world units per pixel: per unit distance (perspective) or flat
  bool orthographic = false;
};

// The geometry parameters of a resolved scene's glyphs.
GlyphGeometryParams geometryParamsFor(const scene::Scene& resolved);

}  // namespace gt::frame
