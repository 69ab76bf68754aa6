// The whole pipeline in two calls, shared by `glyphtrace render`, the tests, the preview and
// `compare`: scene → data at time t → filters → glyph set → Embree scene → image.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "frame/prepared_frame.h"
#include "scene/filter_chain.h"
#include "scene/glyph_set.h"
#include "scene/scene.h"
#include "scene/vector_field.h"
#include "tracer/colorbar.h"
#include "tracer/film.h"
#include "tracer/image_output.h"
#include "tracer/integrator.h"
#include "tracer/renderer.h"

namespace gt::tracer {

struct RenderControl {
  int threads = 0;
  std::optional<int> tileSize;  // overrides output.tile_size (scheduling only)
  std::optional<glm::ivec2> onlyPixel;
  std::optional<int> onlySample;
  bool aovs = true;  // depth, normal and id (RenderSettings::aovs): EXR files only
  // The legend and the [annotate] overlays composited into the image; off for a figure file,
  // which draws them as vector content (tracer/annotations.h).
  bool overlays = true;
  std::function<void(const RenderProgress&)> progress;
  const std::atomic<bool>* cancel = nullptr;
};

struct RenderResult {
  std::unique_ptr<ImageFilm> film;
  RenderStats stats;
  double bvhSeconds = 0.0;
  std::vector<std::string> warnings;  // e.g. legend text the font could not show
};

// The legend of the resolved scene's glyph colours ([colorbar]); nullopt when it is off.
// Throws scene::SceneError when the glyphs have one constant colour (nothing to explain).
std::optional<annotate::ColorbarSpec> colorbarSpecFor(const scene::Scene& resolved);

// Everything one frame's render needs, built once: the Embree scene, camera, integrator and
// renderer, and the rasterised legend. Shared by renderFrame (an image in memory), renderToFile
// (tracer/render_job.h, streamed to disk) and the MPI ranks.
class FrameRenderer {
 public:
  FrameRenderer(const frame::PreparedFrame& frame, const RenderControl& control);
  ~FrameRenderer();
  const Renderer& renderer() const;
  // The sink that tiles pass through on their way to `next`: the legend composited, if any.
  TileSink& sinkFor(TileSink& next);
  double bvhSeconds() const;
  const std::vector<std::string>& warnings() const;
  int tileSize() const;

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
};

// The image file's layout from the resolved scene: pixel type, alpha, tiles, resolution.
OutputOptions outputOptionsFor(const scene::Scene& resolved, int tileSize);

// Renders the frame; with [colorbar], the legend is rasterised first (so a bad font fails
// before the render) and composited into each tile as it leaves the renderer.
RenderResult renderFrame(const frame::PreparedFrame& frame, const RenderControl& control);

// The legend as SVG, for [colorbar] svg = "...", laid out as for the frame's image size.
std::string colorbarSvgFor(const frame::PreparedFrame& frame);

// Writes the legend's own files that [colorbar] asks for (svg, pdf; atomically), laid out as for
// the frame's image size; returns the paths written. Nothing when the legend is off.
std::vector<std::filesystem::path> writeColorbarFiles(const frame::PreparedFrame& frame);

// A PDF's creation date for the frame: inputTimestamp's, ISO 8601 (UTC), so a PDF is
// reproducible.
std::string pdfDateFor(const scene::Scene& resolved);

// The image's DateTime: $SOURCE_DATE_EPOCH when set (the reproducible-builds convention), else
// the newest modification time of the scene file and `files`; 0 (1970) when there are none.
std::int64_t inputTimestamp(const scene::Scene& scene,
                            const std::vector<std::filesystem::path>& files = {});

// Provenance for the image file: version, scene hash, resolved scene and seed.
ImageMetadata metadataFor(const frame::PreparedFrame& frame);

}  // namespace gt::tracer
