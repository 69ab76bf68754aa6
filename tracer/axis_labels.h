// The labels of [context.axes] in the render: frame/axes.h places them for the frame's camera
// (tracer::Camera's projection, the one that traced the ticks), annotate/axis_labels.h draws
// them as overlays of the frame's overlay list (annotate/overlay.h).
#pragma once

#include <optional>
#include <vector>

#include "annotate/axis_labels.h"
#include "frame/prepared_frame.h"
#include "tracer/film.h"

namespace gt::tracer {

// The labels of a prepared frame as the tracer's camera sees them; empty when the axes are off.
std::vector<annotate::AxisLabel> axisLabelsFor(const frame::PreparedFrame& frame);

// Their overlays (annotate/axis_labels.h), one per label; empty when there are none. Throws
// ColorbarError for a font that cannot be loaded. annotationOverlays (tracer/annotations.h) puts
// them first in the frame's overlay list, so they are composited into the film like every
// overlay and are text in a PDF or SVG figure.
annotate::OverlayList axisLabelOverlaysFor(const frame::PreparedFrame& frame);

}  // namespace gt::tracer
