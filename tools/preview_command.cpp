#include "tools/preview_command.h"

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "preview/gl_context.h"
#include "preview/window.h"
#include "scene/scene_parser.h"
#include "tools/offscreen_preview.h"
#include "tracer/image_output.h"
#include "tracer/pipeline.h"

namespace gt::tools {
namespace fs = std::filesystem;

namespace {

// The window's Render (Ctrl+R): the tracer, which the preview library does not link.
preview::TracedImage traceForWindow(const frame::PreparedFrame& frame, int threads,
                                    const std::atomic<bool>& cancel,
                                    const std::function<void(std::size_t, std::size_t)>& progress) {
  tracer::RenderControl control;
  control.threads = threads;
  control.cancel = &cancel;
  control.progress = [&progress](const tracer::RenderProgress& p) {
    progress(p.tilesDone, p.tilesTotal);
  };
  tracer::RenderResult result = tracer::renderFrame(frame, control);
  preview::TracedImage image;
  image.seconds = result.stats.seconds;
  image.cancelled = result.stats.cancelled;
  image.warnings = std::move(result.warnings);
  if (result.film && !image.cancelled) {
    const tracer::ImageFilm& film = *result.film;
    image.width = film.width();
    image.height = film.height();
    image.rgba.reserve(static_cast<std::size_t>(image.width) * image.height);
    for (int y = 0; y < film.height(); ++y)
      for (int x = 0; x < film.width(); ++x) image.rgba.push_back(film.at(x, y).rgba);
  }
  return image;
}

}  // namespace

int runPreview(const PreviewOptions& o) {
  try {
    std::vector<scene::Override> overrides;
    for (const std::string& s : o.sets) overrides.push_back(scene::parseOverride(s));
    if (o.width) overrides.push_back({"output.width", std::to_string(*o.width)});
    if (o.height) overrides.push_back({"output.height", std::to_string(*o.height)});
    scene::Scene scene = scene::loadScene(o.scene, overrides);
    if (o.offscreen.empty()) {
      preview::WindowOptions window;
      window.trace = traceForWindow;
      window.sceneFile = fs::absolute(o.scene);
      window.quiet = o.quiet;
      return preview::runWindow(scene, window);
    }
    scene.output.file = fs::absolute(o.offscreen);
    const fs::path outputPath = scene.output.file;
    tracer::checkOutputWritable(outputPath);
    tracer::resolvePixelType(tracer::formatForPath(outputPath), scene.output.pixelType);

    frame::PreparedFrame frame = frame::prepareFrame(scene);
    const preview::HeadlessContext gl;
    const OffscreenPreview preview = renderOffscreenPreview(frame, o.supersample, gl);
    tracer::ImageMetadata metadata = tracer::metadataFor(frame);
    metadata.extra.emplace_back("renderer", preview.renderer);
    tracer::writeImage(outputPath, preview.film, previewOutputOptions(frame.resolved), metadata);
    if (!o.quiet) {
      std::fprintf(stderr, "glyphtrace: preview of %zu glyphs (%zu bytes each on the GPU) on %s\n",
                   preview.glyphs, preview.gpuBytesPerGlyph, gl.description().c_str());
      std::fprintf(stderr, "glyphtrace: wrote %s\n", outputPath.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  }
  return 1;
}

}  // namespace gt::tools
