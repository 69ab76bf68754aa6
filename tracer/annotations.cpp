#include "tracer/annotations.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <glm/geometric.hpp>

#include "annotate/colorbar.h"
#include "materials/colormap.h"
#include "scene/label_text.h"
#include "scene/output_file.h"
#include "scene/scene_parser.h"
#include "tracer/axis_labels.h"
#include "tracer/image_output.h"

namespace gt::tracer {
namespace {

// Pixels per unit of an annotation table's sizes.
double pixelsPer(scene::LengthUnits units, const scene::Scene& s) {
  const std::optional<double> perInch = scene::unitsPerInch(units);
  if (!perInch) return 1.0;
  // The parser refuses physical units without a dpi; a scene built in code gets 1 px per unit.
  return s.output.dpi ? *s.output.dpi / *perInch : 1.0;
}

int fontPixels(double size, double perUnit) {
  return std::max(1, static_cast<int>(std::lround(size * perUnit)));
}

scene::LabelValues valuesOf(const frame::PreparedFrame& frame) {
  return scene::LabelValues(frame.resolved, frame.stats.minMagnitude, frame.stats.maxMagnitude,
                            frame.frameNumber);
}

// The world axes (or north) as the image shows them: x right, y down, length 1 when parallel
// to the image plane (an orthographic view's projection of the unit vector; the triad is a
// direction, so perspective's foreshortening at one point is left out).
glm::dvec2 onImage(const glm::dvec3& axis, const Camera& camera) {
  return {glm::dot(axis, glm::dvec3(camera.right())), -glm::dot(axis, glm::dvec3(camera.up()))};
}

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

annotate::OverlayList annotationOverlays(const frame::PreparedFrame& frame, const Camera& camera) {
  const scene::Scene& s = frame.resolved;
  const int w = s.output.width, h = s.output.height;
  // The axes' labels first, under the annotations (tracer/axis_labels.h).
  annotate::OverlayList list = axisLabelOverlaysFor(frame);
  if (s.annotate.texts.empty() && s.annotate.scalebars.empty() && !s.annotate.orientation.enabled)
    return list;
  scene::LabelValues values = valuesOf(frame);

  for (const scene::TextLabelSettings& t : s.annotate.texts) {
    const double px = pixelsPer(t.units, s);
    annotate::TextSpec spec;
    spec.text = values.expand(scene::parseLabelTemplate(t.text));
    spec.pixels = fontPixels(t.size, px);
    spec.color = t.color;
    spec.background = t.background;
    spec.margin = t.margin * px;
    if (t.at) {
      const std::optional<glm::vec2> p = camera.project(glm::vec3(*t.at));
      if (!p) continue;  // behind the camera: hidden, as the point is
      const glm::dvec2 anchor(*p);
      spec.center = anchor + glm::dvec2(t.offset.x, -t.offset.y) * px;
      if (t.leader) spec.leaderTo = anchor;
    } else {
      spec.corner = t.corner;
    }
    list.push_back(annotate::textOverlay(spec, w, h));
  }

  for (const scene::ScalebarSettings& b : s.annotate.scalebars) {
    const double px = pixelsPer(b.units, s);
    // Pixels per world unit: one unit along the image's x at the bar's point projects to this
    // many pixels; orthographic views have the same scale everywhere (height / view_height).
    const glm::dvec3 at = b.at.value_or(s.camera.lookAt.value_or(glm::dvec3(0.0)));
    const std::optional<glm::vec2> p0 = camera.project(glm::vec3(at));
    const std::optional<glm::vec2> p1 = camera.project(glm::vec3(at) + camera.right());
    double perWorld = 0.0;
    if (s.camera.projection == scene::Projection::Orthographic)
      perWorld = h / s.camera.viewHeight.value_or(1.0);
    else if (p0 && p1)
      perWorld = glm::length(glm::dvec2(*p1) - glm::dvec2(*p0));
    else
      throw scene::SceneError(
          "annotate.scalebar: its point at is behind the camera, so the bar "
          "has no scale; allowed: a point in front of the camera");
    values.set("length", b.length);
    annotate::ScalebarSpec spec;
    spec.barPixels = b.length * perWorld;
    spec.thickness = b.thickness * px;
    spec.pixels = fontPixels(b.size, px);
    spec.label = values.expand(scene::parseLabelTemplate(b.label, {"length"}));
    spec.corner = b.corner;
    spec.margin = b.margin * px;
    spec.color = b.color;
    spec.background = b.background;
    list.push_back(annotate::scalebarOverlay(spec, w, h));
  }

  if (const scene::OrientationSettings& o = s.annotate.orientation; o.enabled) {
    const double px = pixelsPer(o.units, s);
    annotate::OrientationSpec spec;
    spec.corner = o.corner;
    spec.margin = o.margin * px;
    spec.size = o.size * px;
    spec.pixels = fontPixels(o.size * scene::kOrientationLabelSize, px);
    spec.labelColor = o.color;
    const glm::dvec3 forward(camera.forward());
    if (o.style == scene::OrientationStyle::Triad) {
      // The usual colours of x, y and z (red, green, blue), as in ParaView and VTK.
      const glm::dvec3 axes[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
      const char* const names[] = {"x", "y", "z"};
      const glm::dvec3 colors[] = {{0.84, 0.15, 0.16}, {0.17, 0.63, 0.17}, {0.12, 0.47, 0.71}};
      for (int i = 0; i < 3; ++i)
        spec.arrows.push_back(
            {onImage(axes[i], camera), glm::dot(axes[i], forward), names[i], colors[i]});
    } else {
      const glm::dvec3 north = glm::normalize(o.north);
      glm::dvec2 d = onImage(north, camera);
      // A north arrow is full length whatever the tilt: it shows a direction on the map.
      if (glm::length(d) > 1e-9) d = glm::normalize(d);
      spec.arrows.push_back({d, 0.0, "N", o.color});
    }
    list.push_back(annotate::orientationOverlay(spec, w, h));
  }
  return list;
}

bool isVectorFigurePath(const std::filesystem::path& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".pdf" || ext == ".svg";
}

VectorFigureParts renderVectorFigureParts(const frame::PreparedFrame& frame,
                                          const RenderControl& control) {
  const scene::Scene& s = frame.resolved;
  const int w = s.output.width, h = s.output.height;
  VectorFigureParts parts;
  parts.width = w;
  parts.height = h;
  // Overlays first: a bad font fails before the render.
  if (const std::optional<annotate::ColorbarSpec> legend = colorbarSpecFor(s)) {
    const glm::dvec2 range = s.glyphs.colorRange.value_or(glm::dvec2(0.0, 1.0));
    parts.overlays.push_back(annotate::colorbarOverlay(
        *legend, materials::Colormap::byName(s.glyphs.colormap), range.x, range.y, w, h));
  }
  const Camera camera(s.camera, w, h);
  for (auto& o : annotationOverlays(frame, camera)) parts.overlays.push_back(std::move(o));

  RenderControl bare = control;
  bare.overlays = false;  // the raster is the render; the overlays are vector content
  bare.aovs = false;
  FileRenderResult& result = parts.result;
  RenderResult r = renderFrame(frame, bare);
  result.stats = r.stats;
  result.bvhSeconds = r.bvhSeconds;
  if (r.stats.cancelled) return parts;
  for (const auto& o : parts.overlays)
    for (const std::string& warning : o->warnings()) result.warnings.push_back(warning);

  // The raster as an 8-bit PNG of the same scene would hold it: one encoder for both.
  OutputOptions options = outputOptionsFor(s, w);
  options.pixelType = scene::PixelType::UInt8;
  options.tiled = false;
  TileBuffer all{{0, 0, w, h}, {}};
  all.pixels.reserve(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) all.pixels.push_back(r.film->at(x, y));
  const std::vector<unsigned char> encoded = encodeForFile("figure.png", options, all);
  const int channels = s.output.transparent ? 4 : 3;
  parts.rgba.assign(static_cast<std::size_t>(w) * h * 4, 255);
  for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h; ++i)
    for (int c = 0; c < channels; ++c) parts.rgba[i * 4 + c] = encoded[i * channels + c];
  result.tiles = 1;
  return parts;
}

FileRenderResult renderVectorFigure(const frame::PreparedFrame& frame, const RenderControl& control,
                                    const std::filesystem::path& output) {
  const scene::Scene& s = frame.resolved;
  VectorFigureParts parts = renderVectorFigureParts(frame, control);
  if (parts.result.stats.cancelled) return parts.result;
  const annotate::VectorFormat format =
      lowerExtension(output) == ".svg" ? annotate::VectorFormat::Svg : annotate::VectorFormat::Pdf;
  scene::writeTextFile(output, annotate::vectorFigure(format, parts.width, parts.height, parts.rgba,
                                                      parts.overlays, s.output.dpi, pdfDateFor(s)));
  return parts.result;
}

}  // namespace gt::tracer
