// The labels of [context.axes] in the render: frame/axes.h places them for the frame's camera
// (tracer::Camera's projection, the one that traced the ticks), annotate/axis_labels.h draws
// them, and ColorbarSink composites the raster into the film, like the legend.
#pragma once

#include <optional>
#include <vector>

#include "annotate/axis_labels.h"
#include "frame/prepared_frame.h"

namespace gt::tracer {

// The labels of a prepared frame as the tracer's camera sees them; empty when the axes are off.
std::vector<annotate::AxisLabel> axisLabelsFor(const frame::PreparedFrame& frame);

// Their raster over the output image; nullopt when there are none. Throws ColorbarError for a
// font that cannot be loaded.
std::optional<annotate::ColorbarRaster> axisLabelRaster(const frame::PreparedFrame& frame);

}  // namespace gt::tracer
