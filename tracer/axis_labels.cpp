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

std::optional<annotate::AxisLabelRasters> axisLabelRasters(const frame::PreparedFrame& frame) {
  const std::vector<annotate::AxisLabel> labels = axisLabelsFor(frame);
  if (labels.empty()) return std::nullopt;
  const scene::Scene& s = frame.resolved;
  annotate::AxisLabelStyle style;
  style.fontPixels = frame::axisFontPixels(s);
  style.color = glm::vec3(s.context.axes.labelColor);
  annotate::AxisLabelRasters rasters =
      annotate::rasterizeAxisLabels(labels, style, s.output.width, s.output.height);
  if (rasters.labels.empty() && rasters.warnings.empty()) return std::nullopt;
  return rasters;
}

void AxisLabelSink::consume(const TileBuffer& tile) {
  const auto overlaps = [&](const annotate::PixelRect& r) {
    return r.x0 < tile.rect.x1 && tile.rect.x0 < r.x1 && r.y0 < tile.rect.y1 && tile.rect.y0 < r.y1;
  };
  if (std::none_of(rasters_.labels.begin(), rasters_.labels.end(),
                   [&](const annotate::ColorbarRaster& r) { return overlaps(r.rect); })) {
    next_.consume(tile);
    return;
  }
  TileBuffer copy = tile;
  for (const annotate::ColorbarRaster& r : rasters_.labels)
    if (overlaps(r.rect)) compositeColorbar(r, copy);
  next_.consume(copy);
}

}  // namespace gt::tracer
