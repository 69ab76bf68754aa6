#include "frame/glyph_geometry.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "scene/scene.h"

namespace gt::frame {

GlyphGeometryParams geometryParamsFor(const scene::Scene& resolved) {
  const scene::GlyphSettings& g = resolved.glyphs;
  GlyphGeometryParams p;
  p.shape = g.shape;
  p.ellipsoidRatio = static_cast<float>(g.ellipsoidRatio);
  p.cometHeadRatio = static_cast<float>(g.comet.headRatio);
  p.arrowShaftRatio = static_cast<float>(g.arrow.shaftRatio);
  p.arrowHeadLengthRatio = static_cast<float>(g.arrow.headLengthRatio);
  p.arrowHeadRadiusRatio = static_cast<float>(g.arrow.headRadiusRatio);
  p.arrowBaseAtCentre = g.arrow.base == scene::ArrowBase::AtCentre;
  p.triglyphRadiusRatio = static_cast<float>(g.triglyph.radiusRatio);
  p.triglyphTaper = static_cast<float>(g.triglyph.taper);
  p.twigLengthScale = static_cast<float>(g.twig.lengthScale.value_or(1.0));
  p.twigRadiusRatio = static_cast<float>(g.twig.radiusRatio);
  const scene::CameraSettings& cam = resolved.camera;
  if (cam.position && cam.lookAt) {
    p.eye = glm::vec3(*cam.position);
    p.towardsViewer = glm::normalize(glm::vec3(*cam.position - *cam.lookAt));
    p.squaresFaceDirection = cam.projection == scene::Projection::Orthographic;
  }
  p.cameraUp = glm::vec3(cam.up);
  p.halo = g.halo.style != scene::HaloStyle::None && g.shape != scene::GlyphShape::Twig;
  p.haloWidth = static_cast<float>(g.halo.width);
  p.haloInPixels = g.halo.units == scene::HaloUnits::Pixels;
  if (const std::optional<double> perInch = scene::unitsPerInch(g.halo.units)) {
    // A width on the print is a pixel width at the print's resolution, so the outline keeps
    // its millimetres at any dpi. The parser rejects physical units without output.dpi.
    p.haloInPixels = true;
    p.haloWidth = static_cast<float>(g.halo.width / *perInch * resolved.output.dpi.value());
  }
  p.orthographic = cam.projection == scene::Projection::Orthographic;
  const auto height = static_cast<float>(resolved.output.height);
  p.pixelFootprint =
      p.orthographic ? static_cast<float>(cam.viewHeight.value_or(1.0)) / height
                     : 2.0f * std::tan(glm::radians(static_cast<float>(cam.fov)) * 0.5f) / height;
  return p;
}

}  // namespace gt::frame
