// `glyphtrace preview --offscreen`'s frame and how it is written, for the command and for the
// Python module's glyphtrace.preview (docs/python.md), so both give the same pixels and file:
// the preview image as a tracer film (tracer::writeImage then writes it as `render` writes its
// films: the same formats, metadata and atomic write), the renderer its metadata names, and its
// output options. Header-only: both users link gt_preview and gt_tracer already.
//
//   const preview::HeadlessContext gl;
//   tools::OffscreenPreview p = tools::renderOffscreenPreview(frame, supersample, gl);
//   tracer::ImageMetadata metadata = tracer::metadataFor(frame);
//   metadata.extra.emplace_back("renderer", p.renderer);
//   tracer::writeImage(path, p.film, tools::previewOutputOptions(frame.resolved), metadata);
#pragma once

#include <cmath>
#include <cstddef>
#include <string>

#include "frame/prepared_frame.h"
#include "preview/gl_context.h"
#include "preview/preview_renderer.h"
#include "tracer/film.h"
#include "tracer/image_output.h"
#include "tracer/pipeline.h"

namespace gt::tools {

// The preview image as a film. The preview draws no glyph ids: every covered pixel is id 0,
// the background tracer::kBackgroundId as in a traced film.
inline tracer::ImageFilm previewFilm(const preview::PreviewImage& image) {
  tracer::ImageFilm film(image.width, image.height);
  tracer::TileBuffer tile;
  tile.rect = {0, 0, image.width, image.height};
  tile.pixels.resize(image.rgba.size());
  for (std::size_t i = 0; i < image.rgba.size(); ++i) {
    const bool background = !std::isfinite(image.depth[i]);
    tile.pixels[i] = {image.rgba[i], image.depth[i], image.normal[i], image.visibility[i],
                      background ? tracer::kBackgroundId : 0u};
  }
  film.consume(tile);
  return film;
}

struct OffscreenPreview {
  tracer::ImageFilm film;
  std::string renderer;  // the metadata's "renderer": "preview (GL version / GL renderer)"
  std::size_t glyphs = 0, gpuBytesPerGlyph = 0;
};

// `frame` drawn by the preview at its output size, supersample × supersample samples per pixel
// box-filtered. `gl` must be current on this thread.
inline OffscreenPreview renderOffscreenPreview(const frame::PreparedFrame& frame, int supersample,
                                               const preview::HeadlessContext& gl) {
  preview::PreviewRenderer renderer;
  renderer.setFrame(frame);
  renderer.render(frame.resolved, frame.resolved.output.width, frame.resolved.output.height,
                  supersample);
  return {previewFilm(renderer.read()), "preview (" + gl.description() + ")", frame.glyphs.count(),
          renderer.gpuBytesPerGlyph()};
}

// A preview frame is screen-sized: written in one strip, never tiled.
inline tracer::OutputOptions previewOutputOptions(const scene::Scene& resolved) {
  tracer::OutputOptions output = tracer::outputOptionsFor(resolved, tracer::kWholeImageStrip);
  output.tiled = false;
  return output;
}

}  // namespace gt::tools
