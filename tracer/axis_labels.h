// The labels of [context.axes] in the render: frame/axes.h places them for the frame's camera
// (tracer::Camera's projection, the one that traced the ticks), annotate/axis_labels.h draws
// them, and AxisLabelSink composites their rasters into the film, as ColorbarSink does the
// legend's.
#pragma once

#include <optional>
#include <vector>

#include "annotate/axis_labels.h"
#include "frame/prepared_frame.h"
#include "tracer/film.h"

namespace gt::tracer {

// The labels of a prepared frame as the tracer's camera sees them; empty when the axes are off.
std::vector<annotate::AxisLabel> axisLabelsFor(const frame::PreparedFrame& frame);

// Their rasters over the output image; nullopt when there are none. Throws ColorbarError for a
// font that cannot be loaded.
std::optional<annotate::AxisLabelRasters> axisLabelRasters(const frame::PreparedFrame& frame);

// Composites every label raster into each tile on its way to `next` (tracer/colorbar.h's
// compositeColorbar, label after label); tiles that miss them pass through untouched.
// Thread-safe as TileSink requires; the rasters and `next` must outlive the sink.
class AxisLabelSink final : public TileSink {
 public:
  AxisLabelSink(TileSink& next, const annotate::AxisLabelRasters& rasters)
      : next_(next), rasters_(rasters) {}
  void consume(const TileBuffer& tile) override;

 private:
  TileSink& next_;
  const annotate::AxisLabelRasters& rasters_;
};

}  // namespace gt::tracer
