// Overlays: everything drawn over the render after it (text labels, scale bars, the orientation
// mark, the colour legend), as one list of drawings that each go to any cairo_t. The same list
// is rasterised and composited into the film (tracer/colorbar.h's OverlaySink), or drawn as
// vector content over the embedded render in a PDF or SVG figure (vectorFigure below).
//
// Adding a kind is one class: the caller resolves everything that needs the camera or the scene
// (tracer/annotations.h projects points and turns lengths into pixels), so an overlay holds only
// image-pixel geometry and text, and implements three things:
//   bounds()  the pixels it may ink (a raster of that size is drawn; clipped to the image);
//   draw(cr)  the drawing, in image pixels (x right, y down, origin at the top-left corner), in
//             sRGB colours (Cairo blends in display space, as the legend does);
//   strings() its text with where it was set, for an SVG's <text> elements.
// Text goes through detail::TextSetter (annotate/text.h: one font file, reproducible layout).
//
//   annotate::OverlayList list;
//   list.push_back(std::make_unique<annotate::TextOverlay>(spec, width, height));
//   for (auto& o : list) rasters.push_back(annotate::rasterizeOverlay(*o, width, height));
//   scene::writeBinaryFile(path, annotate::vectorFigure(VectorFormat::Pdf, image, list, dpi));
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "scene/scene.h"

using cairo_t = struct _cairo;

namespace gt::annotate {

struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // half-open, image pixels
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  int area() const { return width() * height(); }
};

// A string as set: pen at (x, baseline), `pixels` per em.
struct PlacedString {
  std::string text;
  double x = 0.0, baseline = 0.0;
  int pixels = 0;
};

class Overlay {
 public:
  virtual ~Overlay() = default;
  virtual PixelRect bounds() const = 0;
  virtual void draw(cairo_t* cr) const = 0;
  virtual std::vector<PlacedString> strings() const = 0;
  virtual std::vector<std::string> warnings() const { return {}; }
};
using OverlayList = std::vector<std::unique_ptr<const Overlay>>;

// A label: its ink box at a corner (`margin` from both edges) or centred on `center`, with an
// optional leader line from the box's edge to `leaderTo`.
struct TextSpec {
  std::string text;  // UTF-8, one line
  int pixels = 16;   // em size
  glm::dvec3 color{0.1};
  bool background = false;
  std::optional<scene::Corner> corner;  // unset: centred on `center`
  double margin = 0.0;
  glm::dvec2 center{0.0};
  std::optional<glm::dvec2> leaderTo;
};

// A scale bar `barPixels` long at a corner, its label centred on it (above the bar in the
// bottom corners, below it in the top ones).
struct ScalebarSpec {
  double barPixels = 100.0;
  double thickness = 4.0;
  int pixels = 14;  // the label's em size
  std::string label;
  scene::Corner corner = scene::Corner::BottomLeft;
  double margin = 0.0;
  glm::dvec3 color{0.1};
  bool background = false;
};

// Arrows from one origin in a corner: each `direction` is a world axis as the image shows it
// (x right, y down; length 1 for an axis parallel to the image, shorter as it turns toward the
// viewer), drawn `size` pixels long at length 1, far ones first.
struct OrientationArrow {
  glm::dvec2 direction{0.0};
  double depth = 0.0;  // toward the viewer < 0 < away: drawing order
  std::string label;
  glm::dvec3 color{0.1};
};
struct OrientationSpec {
  std::vector<OrientationArrow> arrows;
  scene::Corner corner = scene::Corner::BottomRight;
  double margin = 0.0;
  double size = 60.0;
  int pixels = 18;  // labels' em size
  glm::dvec3 labelColor{0.1};
};

// Each throws ColorbarError (annotate/colorbar.h) when the font cannot be loaded.
std::unique_ptr<const Overlay> textOverlay(const TextSpec& spec, int width, int height);
std::unique_ptr<const Overlay> scalebarOverlay(const ScalebarSpec& spec, int width, int height);
std::unique_ptr<const Overlay> orientationOverlay(const OrientationSpec& spec, int width,
                                                  int height);

// `inner`, laid out for an image of box's size, moved to `box` on a larger page and clipped to
// it (as the smaller image would clip it): a panel's annotations, or a figure's letters and
// legend, on the page of a panel figure (tracer/figure.h).
std::unique_ptr<const Overlay> placedOverlay(std::unique_ptr<const Overlay> inner, PixelRect box);

// An overlay's raster: linear, premultiplied RGBA over rect = bounds ∩ image, transparent black
// where it has no ink, in the film's space (tracer/film.h).
struct OverlayRaster {
  PixelRect rect;
  std::vector<glm::vec4> rgba;  // row-major over rect
  bool empty() const { return rect.area() <= 0; }
};
OverlayRaster rasterizeOverlay(const Overlay& overlay, int width, int height);

// A figure file: the render as an embedded lossless raster (`rgba`: 8-bit sRGB, unassociated
// alpha, row-major, width × height × 4, as the PNG would hold it) with every overlay drawn over
// it as vector content. The page is width × height pixels at `dpi` (72/dpi pt per pixel; 1 pt
// per pixel without a dpi). PDF keeps text as text (selectable, found by pdftotext). Cairo 1.16
// writes SVG text as glyph outlines, so each string is added as a transparent <text> element at
// its pen position too (selectable and searchable, drawn by the outlines), and all of them into
// the <desc>. `date`: the PDF's creation and modification date, ISO 8601, for reproducible files.
enum class VectorFormat { Pdf, Svg };
std::string vectorFigure(VectorFormat format, int width, int height,
                         const std::vector<std::uint8_t>& rgba, const OverlayList& overlays,
                         std::optional<double> dpi, const std::string& date);

}  // namespace gt::annotate
