#include "preview/window_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "scene/output_file.h"
#include "scene/scene_file_edit.h"
#include "scene/scene_parser.h"

namespace gt::preview {
namespace fs = std::filesystem;
namespace {

// The eye never comes closer to look_at than this fraction of its distance before a zoom.
constexpr double kMinZoomFactor = 1e-6;

glm::dvec3 unitUp(const scene::CameraSettings& c) {
  const double length = glm::length(c.up);
  return length > 0.0 ? c.up / length : glm::dvec3(0.0, 0.0, 1.0);
}

// Any unit vector perpendicular to `axis` (unit).
glm::dvec3 perpendicular(const glm::dvec3& axis) {
  const glm::dvec3 other =
      std::abs(axis.x) < 0.9 ? glm::dvec3(1.0, 0.0, 0.0) : glm::dvec3(0.0, 1.0, 0.0);
  return glm::normalize(glm::cross(axis, other));
}

// What a Redraw edit may change, copied from `src` to `dst`. view_height and ao.distance go
// only where both have one or both lack one (a default appearing or disappearing needs the
// frame resolved again).
void copyRedrawFields(scene::Scene& dst, const scene::Scene& src) {
  dst.camera = src.camera;
  scene::LightingSettings& l = dst.lighting;
  l.ambient = src.lighting.ambient;
  l.light = src.lighting.light;
  l.ao.samples = src.lighting.ao.samples;
  l.ao.strength = src.lighting.ao.strength;
  l.ao.mode = src.lighting.ao.mode;
  l.ao.error = src.lighting.ao.error;  // adaptive AO: how many rays, never what the frame holds
  l.ao.minSamples = src.lighting.ao.minSamples;
  if (l.ao.distance.has_value() == src.lighting.ao.distance.has_value())
    l.ao.distance = src.lighting.ao.distance;
  scene::OutputSettings& o = dst.output;
  o.file = src.output.file;
  o.samples = src.output.samples;
  o.filter = src.output.filter;
  o.filterRadius = src.output.filterRadius;
  o.background = src.output.background;
  o.transparent = src.output.transparent;
  o.pixelType = src.output.pixelType;
  o.tileSize = src.output.tileSize;
  dst.colorbar = src.colorbar;
  dst.preview = src.preview;  // drawing only; its defaults are the renderer's
}

bool explicitFor(const scene::CameraSettings& c) {
  return c.position && c.lookAt &&
         (c.projection == scene::Projection::Perspective || c.viewHeight.has_value());
}

// A camera edit the prepared frame cannot follow by a redraw: a default appearing or going
// (framed on the data again), fog (each glyph's opacity depends on its distance to the eye), or
// attenuation whose range is fitted to the eye, or axes (their edges are chosen for the camera,
// frame/axes.h, when the frame's context objects are built).
bool cameraNeedsPrepare(const scene::Scene& before, const scene::Scene& after) {
  if (before.camera == after.camera) return false;
  if (after.context.axes.enabled) return true;
  const scene::CameraSettings &a = before.camera, &b = after.camera;
  if (a.position.has_value() != b.position.has_value() ||
      a.lookAt.has_value() != b.lookAt.has_value() || !explicitFor(b))
    return true;
  const scene::DepthCueSettings& att = after.lighting.attenuation;
  return after.lighting.fog.enabled || (att.enabled && !(att.start && att.end));
}

}  // namespace

scene::CameraSettings explicitCamera(const scene::CameraSettings& edited,
                                     const scene::CameraSettings& resolved) {
  scene::CameraSettings c = edited;
  if (!c.position) c.position = resolved.position;
  if (!c.lookAt) c.lookAt = resolved.lookAt;
  // view_height belongs to orthographic cameras only (the parser rejects it otherwise).
  if (c.projection == scene::Projection::Orthographic && !c.viewHeight)
    c.viewHeight = resolved.viewHeight;
  return c;
}

void orbit(scene::CameraSettings& c, double dx, double dy) {
  const glm::dvec3 target = c.lookAt.value();
  glm::dvec3 offset = c.position.value() - target;
  const double distance = glm::length(offset);
  if (!(distance > 0.0)) return;
  const glm::dvec3 up = unitUp(c);
  // Polar angle from up, and the horizontal direction (perpendicular to up).
  glm::dvec3 horizontal = offset - glm::dot(offset, up) * up;
  const double horizontalLength = glm::length(horizontal);
  horizontal =
      horizontalLength > 1e-12 * distance ? horizontal / horizontalLength : perpendicular(up);
  const double polar = std::acos(std::clamp(glm::dot(offset / distance, up), -1.0, 1.0));
  // Turn about up (Rodrigues, the horizontal direction only).
  const double yaw = glm::radians(-dx * kOrbitDegreesPerPixel);
  horizontal = horizontal * std::cos(yaw) + glm::cross(up, horizontal) * std::sin(yaw);
  const double pole = glm::radians(kOrbitPoleDegrees);
  const double newPolar =
      std::clamp(polar - glm::radians(dy * kOrbitDegreesPerPixel), pole, std::numbers::pi - pole);
  offset = distance * (std::sin(newPolar) * horizontal + std::cos(newPolar) * up);
  c.position = target + offset;
}

void pan(scene::CameraSettings& c, double dx, double dy, double viewportHeight) {
  const glm::dvec3 eye = c.position.value(), target = c.lookAt.value();
  const double distance = glm::length(target - eye);
  if (!(distance > 0.0) || !(viewportHeight > 0.0)) return;
  const glm::dvec3 forward = (target - eye) / distance;
  const glm::dvec3 crossed = glm::cross(forward, unitUp(c));
  if (!(glm::length(crossed) > 0.0)) return;
  const glm::dvec3 right = glm::normalize(crossed);
  const glm::dvec3 imageUp = glm::cross(right, forward);
  const double halfHeight = c.projection == scene::Projection::Orthographic
                                ? 0.5 * c.viewHeight.value()
                                : distance * std::tan(glm::radians(c.fov) * 0.5);
  const double worldPerPixel = 2.0 * halfHeight / viewportHeight;
  const glm::dvec3 move = (-dx * right + dy * imageUp) * worldPerPixel;
  c.position = eye + move;
  c.lookAt = target + move;
}

void zoom(scene::CameraSettings& c, double steps) {
  const double factor = std::max(std::pow(kZoomPerWheelStep, steps), kMinZoomFactor);
  if (c.projection == scene::Projection::Orthographic) {
    c.viewHeight = c.viewHeight.value() * factor;
    return;
  }
  const glm::dvec3 target = c.lookAt.value();
  c.position = target + (c.position.value() - target) * factor;
}

void setProjection(scene::CameraSettings& c, scene::Projection projection) {
  if (c.projection == projection) return;
  const glm::dvec3 target = c.lookAt.value();
  const glm::dvec3 offset = c.position.value() - target;
  const double distance = glm::length(offset);
  const double tanHalf = std::tan(glm::radians(c.fov) * 0.5);
  if (projection == scene::Projection::Orthographic) {
    c.viewHeight = 2.0 * distance * tanHalf;
  } else {
    if (c.viewHeight && distance > 0.0)
      c.position = target + offset / distance * (0.5 * *c.viewHeight / tanHalf);
    c.viewHeight.reset();  // the parser takes view_height with "orthographic" only
  }
  c.projection = projection;
}

EditKind classifyEdit(const scene::Scene& beforeEdit, const scene::Scene& after) {
  // Where the scene came from is no setting (validated() gives each edit its own text).
  scene::Scene before = beforeEdit;
  before.sourcePath = after.sourcePath;
  before.sourceText = after.sourceText;
  if (before == after) return EditKind::None;
  scene::Scene rest = after;
  copyRedrawFields(rest, before);
  const bool cameraPrepare = cameraNeedsPrepare(before, after);
  if (rest == before) return cameraPrepare ? EditKind::Prepare : EditKind::Redraw;
  rest.data.time = before.data.time;
  rest.data.timestep = before.data.timestep;
  if (rest == before) return cameraPrepare ? EditKind::Prepare : EditKind::Time;
  return EditKind::Prepare;
}

void applyRedrawEdits(scene::Scene& resolved, const scene::Scene& edited) {
  const scene::CameraSettings camera = resolved.camera;
  const std::optional<double> aoDistance = resolved.lighting.ao.distance;
  copyRedrawFields(resolved, edited);
  if (!explicitFor(edited.camera)) resolved.camera = camera;
  resolved.lighting.ao.distance =
      edited.lighting.ao.distance ? edited.lighting.ao.distance : aoDistance;
}

scene::Scene validated(const scene::Scene& edited) {
  const std::string text = scene::toToml(edited);
  const fs::path baseDir =
      edited.sourcePath.empty() ? fs::path() : fs::absolute(edited.sourcePath).parent_path();
  scene::Scene out = scene::parseScene(text, kEditedSceneName, {}, baseDir);
  out.sourcePath = edited.sourcePath;
  return out;
}

SavedScene saveScene(const scene::Scene& scene, const fs::path& path, const std::string& fileText) {
  const fs::path baseDir = fs::absolute(path).parent_path();
  SavedScene out;
  out.text = scene::toToml(scene);
  scene::parseScene(out.text, path.string(), {}, baseDir);
  if (fileText.empty()) {
    out.rewritten = "no file text to keep";
  } else {
    try {
      out.text = scene::editSceneText(fileText, scene, path.string(), baseDir);
    } catch (const scene::SceneError& e) {
      out.rewritten = e.what();
    }
  }
  scene::writeTextFile(path, out.text);
  return out;
}

}  // namespace gt::preview
