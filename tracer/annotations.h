// The scene's [annotate] tables as overlays (annotate/overlay.h): the camera projects label
// points and scale-bar depths, the print's dpi turns sizes into pixels, and each label's
// placeholders are filled with the frame's values (scene/label_text.h). Also the figure files:
// -o figure.pdf or figure.svg writes the render as an embedded raster under every overlay
// (the colour legend included) as vector content.
#pragma once

#include <filesystem>

#include "annotate/overlay.h"
#include "frame/prepared_frame.h"
#include "tracer/camera.h"
#include "tracer/pipeline.h"
#include "tracer/render_job.h"

namespace gt::tracer {

// [[annotate.text]], [[annotate.scalebar]] and [annotate.orientation], in that order (the
// colour legend is not among them). Throws scene::SceneError for a perspective scale bar whose
// point is behind the camera, annotate::ColorbarError when the font cannot be loaded.
annotate::OverlayList annotationOverlays(const frame::PreparedFrame& frame, const Camera& camera);

// Whether `path` names a figure file (.pdf, .svg) rather than an image.
bool isVectorFigurePath(const std::filesystem::path& path);

// What a figure file holds: the render without overlays as 8-bit sRGB RGBA (as vectorFigure
// takes it) and the legend and annotations as overlays, in the frame's image pixels. `result`
// has the render's statistics and the overlays' warnings; rgba is empty when it was cancelled.
struct VectorFigureParts {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  annotate::OverlayList overlays;
  FileRenderResult result;
};
VectorFigureParts renderVectorFigureParts(const frame::PreparedFrame& frame,
                                          const RenderControl& control);

// Renders the frame and writes it as a figure file (atomically): the render without overlays
// as a lossless raster, then the legend and the annotations as vector content. No checkpoint.
FileRenderResult renderVectorFigure(const frame::PreparedFrame& frame, const RenderControl& control,
                                    const std::filesystem::path& output);

}  // namespace gt::tracer
