#include "tracer/axis_labels.h"

#include <algorithm>

#include "frame/axes.h"
#include "materials/colormap.h"
#include "tracer/camera.h"
#include "tracer/colorbar.h"

namespace gt::tracer {

std::vector<annotate::AxisLabel> axisLabelsFor(const frame::PreparedFrame& frame) {
  const scene::Scene& s = frame.resolved;
  if (!s.context.axes.enabled || !frame.data) return {};
  const std::optional<frame::AxesLayout> layout = frame::axesLayoutFor(s, *frame.data);
  if (!layout) return {};
  const Camera camera(s.camera, s.output.width, s.output.height);
  const frame::Projector project = [&](const glm::dvec3& p) -> std::optional<glm::dvec2> {
    const std::optional<glm::vec2> q = camera.project(glm::vec3(p));
    if (!q) return std::nullopt;
    return glm::dvec2(*q);
  };
  return frame::axisLabels(*layout, project, frame::axisFontPixels(s));
}

annotate::OverlayList axisLabelOverlaysFor(const frame::PreparedFrame& frame) {
  const std::vector<annotate::AxisLabel> labels = axisLabelsFor(frame);
  if (labels.empty()) return {};
  const scene::Scene& s = frame.resolved;
  annotate::AxisLabelStyle style;
  style.fontPixels = frame::axisFontPixels(s);
  style.color = glm::vec3(s.context.axes.labelColor);
  return annotate::axisLabelOverlays(labels, style);
}

}  // namespace gt::tracer
