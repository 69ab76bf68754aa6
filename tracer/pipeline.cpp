#include "tracer/pipeline.h"

#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <mutex>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "glyphtrace/version.h"
#include "materials/colormap.h"
#include "scene/data_files.h"
#include "scene/data_source.h"
#include "scene/output_file.h"
#include "scene/scene_parser.h"
#include "tracer/annotations.h"
#include "tracer/camera.h"
#include "tracer/embree_scene.h"
#include "tracer/pixel_filter.h"
#include "tracer/sampler.h"
#include "tracer/sha256.h"

namespace gt::tracer {

std::optional<annotate::ColorbarSpec> colorbarSpecFor(const scene::Scene& resolved) {
  const scene::ColorbarSettings& c = resolved.colorbar;
  if (!c.enabled) return std::nullopt;
  if (resolved.glyphs.color)
    throw scene::SceneError(
        "colorbar: the glyphs have one constant colour (glyphs.color), so there is no colormap "
        "to explain; allowed: remove glyphs.color, or the [colorbar] table");
  annotate::ColorbarSpec spec;
  spec.enabled = true;
  spec.title = c.title.value_or(resolved.glyphs.colorBy);
  spec.units = c.units;
  spec.corner = c.corner;
  spec.orientation = c.orientation;
  spec.length = c.length;
  spec.thickness = c.thickness;
  spec.format = c.format;
  spec.background = c.background;
  // The parser has checked a scene file's keys, with their positions; a scene built in code
  // gets the same checks here.
  try {
    annotate::validateColorbarSpec(spec);
  } catch (const std::invalid_argument& e) {
    throw scene::SceneError(e.what());
  }
  return spec;
}

std::string colorbarSvgFor(const frame::PreparedFrame& frame) {
  const scene::Scene& s = frame.resolved;
  const std::optional<annotate::ColorbarSpec> spec = colorbarSpecFor(s);
  if (!spec) return {};
  const glm::dvec2 range = s.glyphs.colorRange.value_or(glm::dvec2(0.0, 1.0));
  return annotate::colorbarSvg(*spec, materials::Colormap::byName(s.glyphs.colormap), range.x,
                               range.y, s.output.width, s.output.height);
}

std::string pdfDateFor(const scene::Scene& resolved) {
  const auto t = static_cast<std::time_t>(inputTimestamp(resolved, scene::dataFilesOf(resolved)));
  std::tm tm{};
  gmtime_r(&t, &tm);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S", &tm);
  return date;
}

std::vector<std::filesystem::path> writeColorbarFiles(const frame::PreparedFrame& frame) {
  const scene::Scene& s = frame.resolved;
  std::vector<std::filesystem::path> written;
  if (!s.colorbar.enabled || (!s.colorbar.svg && !s.colorbar.pdf)) return written;
  if (s.colorbar.svg) {
    scene::writeTextFile(*s.colorbar.svg, colorbarSvgFor(frame));
    written.push_back(*s.colorbar.svg);
  }
  if (s.colorbar.pdf) {
    const std::optional<annotate::ColorbarSpec> spec = colorbarSpecFor(s);
    const glm::dvec2 range = s.glyphs.colorRange.value_or(glm::dvec2(0.0, 1.0));
    scene::writeTextFile(
        *s.colorbar.pdf,
        annotate::colorbarPdf(*spec, materials::Colormap::byName(s.glyphs.colormap), range.x,
                              range.y, s.output.width, s.output.height, pdfDateFor(s)));
    written.push_back(*s.colorbar.pdf);
  }
  return written;
}

struct FrameRenderer::Parts {
  Parts(const frame::PreparedFrame& frame, const RenderControl& control)
      : legend(control.overlays ? legendFor(frame.resolved) : std::nullopt),
        embree(frame.glyphs, frame::geometryParamsFor(frame.resolved), control.threads,
               frame.context),
        camera(frame.resolved.camera, frame.resolved.output.width, frame.resolved.output.height),
        sampler(frame.resolved.seed),
        integrator(embree, frame::shadingSettingsFor(frame.resolved), sampler),
        filter(frame.resolved.output.filter,
               static_cast<float>(frame.resolved.output.filterRadius)),
        renderer(camera, integrator, filter, sampler, settingsFor(frame.resolved, control)) {
    if (!control.overlays) return;
    const int w = frame.resolved.output.width, h = frame.resolved.output.height;
    for (const auto& overlay : annotationOverlays(frame, camera)) {
      overlays.push_back(annotate::rasterizeOverlay(*overlay, w, h));
      for (const std::string& warning : overlay->warnings()) warnings.push_back(warning);
    }
  }
  static std::optional<annotate::ColorbarRaster> legendFor(const scene::Scene& s) {
    const std::optional<annotate::ColorbarSpec> spec = colorbarSpecFor(s);
    if (!spec) return std::nullopt;
    const glm::dvec2 range = s.glyphs.colorRange.value_or(glm::dvec2(0.0, 1.0));
    return annotate::rasterizeColorbar(*spec, materials::Colormap::byName(s.glyphs.colormap),
                                       range.x, range.y, s.output.width, s.output.height);
  }
  static RenderSettings settingsFor(const scene::Scene& s, const RenderControl& control) {
    RenderSettings settings;
    settings.width = s.output.width;
    settings.height = s.output.height;
    settings.samples = s.output.samples;
    settings.tileSize = control.tileSize.value_or(s.output.tileSize);
    settings.threads = control.threads;
    settings.onlyPixel = control.onlyPixel;
    settings.onlySample = control.onlySample;
    settings.aovs = control.aovs;
    return settings;
  }

  // Legend first: a bad font fails before the BVH is built, not after.
  std::optional<annotate::ColorbarRaster> legend;
  EmbreeScene embree;
  Camera camera;
  Sampler sampler;
  Integrator integrator;
  PixelFilter filter;
  Renderer renderer;
  std::unique_ptr<ColorbarSink> legendSink;
  std::vector<annotate::OverlayRaster> overlays;  // axis labels, [annotate]; over the legend
  std::unique_ptr<OverlaySink> overlaySink;
  std::vector<std::string> warnings;  // the legend's, then the overlays'
  int tileSize = 0;
};

FrameRenderer::FrameRenderer(const frame::PreparedFrame& frame, const RenderControl& control)
    : parts_(std::make_unique<Parts>(frame, control)) {
  if (parts_->legend)
    parts_->warnings.insert(parts_->warnings.begin(), parts_->legend->warnings.begin(),
                            parts_->legend->warnings.end());
  parts_->tileSize = control.tileSize.value_or(frame.resolved.output.tileSize);
}
FrameRenderer::~FrameRenderer() = default;
const Renderer& FrameRenderer::renderer() const {
  return parts_->renderer;
}
double FrameRenderer::bvhSeconds() const {
  return parts_->embree.buildSeconds();
}
int FrameRenderer::tileSize() const {
  return parts_->tileSize;
}
const std::vector<std::string>& FrameRenderer::warnings() const {
  return parts_->warnings;
}
TileSink& FrameRenderer::sinkFor(TileSink& next) {
  // The legend goes on first, the annotations over it: the legend's sink feeds theirs.
  TileSink* sink = &next;
  if (!parts_->overlays.empty()) {
    parts_->overlaySink = std::make_unique<OverlaySink>(*sink, parts_->overlays);
    sink = parts_->overlaySink.get();
  }
  if (parts_->legend) {
    parts_->legendSink = std::make_unique<ColorbarSink>(*sink, *parts_->legend);
    sink = parts_->legendSink.get();
  }
  return *sink;
}

OutputOptions outputOptionsFor(const scene::Scene& resolved, int tileSize) {
  OutputOptions o;
  o.pixelType = resolved.output.pixelType;
  o.transparent = resolved.output.transparent;
  o.tileSize = tileSize;
  o.tiled = resolved.output.tiled;
  o.dpi = resolved.output.dpi;
  return o;
}

RenderResult renderFrame(const frame::PreparedFrame& frame, const RenderControl& control) {
  const scene::Scene& s = frame.resolved;
  FrameRenderer parts(frame, control);
  RenderResult result;
  result.film = std::make_unique<ImageFilm>(s.output.width, s.output.height);
  result.bvhSeconds = parts.bvhSeconds();
  result.warnings = parts.warnings();
  result.stats =
      parts.renderer().render(parts.sinkFor(*result.film), control.progress, control.cancel);
  return result;
}

std::int64_t inputTimestamp(const scene::Scene& scene,
                            const std::vector<std::filesystem::path>& files) {
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH"); epoch != nullptr && *epoch != 0) {
    char* end = nullptr;
    const long long seconds = std::strtoll(epoch, &end, 10);
    if (end != nullptr && *end == 0 && seconds >= 0) return seconds;
  }
  std::optional<std::int64_t> newest;
  auto consider = [&](const std::filesystem::path& p) {
    struct stat st {};
    if (p.empty() || ::stat(p.c_str(), &st) != 0) return;
    newest = std::max<std::int64_t>(newest.value_or(0), st.st_mtime);
  };
  consider(scene.sourcePath);
  for (const std::filesystem::path& f : files) consider(f);
  // A scene built in code from no file has no time of its own: the epoch, never the clock.
  return newest.value_or(0);
}

ImageMetadata metadataFor(const frame::PreparedFrame& frame) {
  ImageMetadata m;
  const std::vector<std::filesystem::path> dataFiles = scene::dataFilesOf(frame.resolved);
  m.timestamp = inputTimestamp(frame.resolved, dataFiles);
  m.version = kVersion;
  m.sceneSha256 = sha256Hex(frame.resolved.sourceText);
  m.resolvedScene = scene::toToml(frame.resolved);
  m.seed = frame.resolved.seed;
  // The data files' hashes, one "<sha256>  <path>" line each (sha256sum's format, so
  // `sha256sum -c` reads it too), for `glyphtrace verify`. A --frames run hashes the same files
  // for many frames (a displacement reads timesteps 0 to k), so each file is hashed once per
  // process while its size and modification time stay the same.
  struct Hashed {
    std::uintmax_t size;
    std::filesystem::file_time_type modified;
    std::string hex;
  };
  static std::mutex cacheMutex;
  static std::map<std::filesystem::path, Hashed> cache;
  std::string lines;
  for (const std::filesystem::path& file : dataFiles) {
    const std::uintmax_t size = std::filesystem::file_size(file);
    const std::filesystem::file_time_type modified = std::filesystem::last_write_time(file);
    std::string hex;
    {
      const std::lock_guard lock(cacheMutex);
      if (const auto it = cache.find(file);
          it != cache.end() && it->second.size == size && it->second.modified == modified)
        hex = it->second.hex;
    }
    if (hex.empty()) {
      hex = sha256FileHex(file);
      const std::lock_guard lock(cacheMutex);
      cache[file] = {size, modified, hex};
    }
    lines.append(lines.empty() ? "" : "\n").append(hex).append("  ").append(file.string());
  }
  if (!lines.empty()) m.extra.emplace_back("data_files", lines);
  // Only frames with labels: images without them keep the metadata they always had.
  const scene::AnnotateSettings& a = frame.resolved.annotate;
  if (!a.texts.empty() || !a.scalebars.empty())
    m.extra.emplace_back(kFrameKey, std::to_string(frame.frameNumber));
  return m;
}

}  // namespace gt::tracer
