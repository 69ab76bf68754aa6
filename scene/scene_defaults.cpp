#include "scene/scene_defaults.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "scene/depth_cue.h"
#include "scene/scene_parser.h"

namespace gt::scene {

namespace {

std::string vecText(const glm::dvec3& v) {
  std::ostringstream out;
  out << "[" << v.x << ", " << v.y << ", " << v.z << "]";
  return out.str();
}

// The parser checks a camera given whole; one whose look_at defaults to the data's centre (or
// whose position is chosen from it) is checked here, once the centre is known: a position at
// the centre, or an up along the view, leaves no camera frame (NaN rays, found by
// fuzz_scene_render). The message names what was defaulted.
void checkResolvedCamera(const Scene& scene, const glm::dvec3& centre) {
  const CameraSettings& cam = scene.camera;
  const std::string where = scene.sourcePath.empty() ? "" : scene.sourcePath.string() + ": ";
  const glm::dvec3 view = *cam.lookAt - *cam.position;
  if (view == glm::dvec3(0.0))
    throw SceneError(where + "camera.position " + vecText(*cam.position) +
                         " is the data's centre, where camera.look_at points when it is not "
                         "given; allowed: a position away from it, or a camera.look_at",
                     {scene.sourcePath.string(), 0, 0, "camera.position"});
  if (glm::length(glm::cross(glm::normalize(cam.up), glm::normalize(view))) < kMinUpViewSine)
    throw SceneError(where + "camera.up " + vecText(cam.up) +
                         " is parallel to the view direction from camera.position to the data's "
                         "centre " +
                         vecText(centre) +
                         "; allowed: another camera.up, or a "
                         "camera.look_at",
                     {scene.sourcePath.string(), 0, 0, "camera.up"});
}

}  // namespace
namespace {

// Default view: from the south-west and above, the usual oblique look at a seismic volume.
const glm::dvec3 kDefaultViewFrom{-1.0, -2.0, 1.2};
// Room left around the data when framing it.
constexpr double kFramingMargin = 1.08;

}  // namespace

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
  checkResolvedCamera(scene, centre);
  resolveDepthCue(scene.lighting.fog, *cam.position, lower, upper);
  resolveDepthCue(scene.lighting.attenuation, *cam.position, lower, upper);
}

}  // namespace gt::scene
