// The colour legend (colorbar): the colormap over the range the glyphs were coloured with, with
// nice ticks (annotate/ticks.h), labels and a title. One drawing, through Cairo and Pango, goes
// to two surfaces: an image, composited into the render (tracer/colorbar.h), and an SVG.
//
// The keys of a scene's [colorbar] table, their defaults, ranges and meaning are documented in
// docs/scene-format.md; tracer/pipeline.cpp maps them onto ColorbarSpec. The spec's other fields
// have no scene key: programs set them (the SSAO comparison figure, tools/occlusion_compare).
// Every size is a fraction of the image, so a legend looks the same on a preview and on a
// 20,000-pixel poster; pixel minimums keep it legible on small images.
//
// Labels are drawn with the minus sign U+2212 (as matplotlib's are) and the shared power of ten
// goes into the title's parentheses: [-3.2e-4, 3.2e-4] in m/s is labelled "−3" … "3" under the
// title "|v| (10⁻⁴ m/s)". Text is DejaVu Sans (fonts-dejavu-core), found and set reproducibly
// (annotate/text.h says how); characters DejaVu Sans lacks are drawn as boxes, with a warning.
//
// Degenerate ranges: a NaN or infinite end throws ColorbarError; lo > hi gives the ticks of
// [hi, lo] (the bar then runs from lo at its start to hi at its end, as the glyphs were
// coloured); lo == hi gives the one tick lo, mid-bar, and a bar of the colour those glyphs got
// (colormap(0), as ColorMapping maps 0/0 to 0).
//
//   const ColorbarRaster legend = rasterizeColorbar(spec, colormap, lo, hi, width, height);
//   tracer::ColorbarSink sink(film, legend);   // or tracer::drawColorbar(film, spec, ...)
//   writeTextFile("legend.svg", colorbarSvg(spec, colormap, lo, hi, width, height));
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "annotate/overlay.h"
#include "annotate/ticks.h"
#include "materials/colormap.h"
#include "scene/scene.h"

namespace gt::annotate {

class ColorbarError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ColorbarSpec {
  // [colorbar] keys (docs/scene-format.md).
  bool enabled = false;
  std::string title;
  std::string units;
  scene::Corner corner = scene::Corner::TopRight;
  scene::BarOrientation orientation = scene::BarOrientation::Vertical;
  double length = 0.4;
  double thickness = 0.025;
  std::string format = "auto";
  bool background = true;
  // No scene key.
  double fontSize = 0.022;  // em size, (0, 0.2] of the image's shorter side
  double margin = 0.02;     // image edge to box, [0, 0.5] of the shorter side
  int tickCount = 6;        // ticks wanted (niceTicks' target), [2, 20]
  glm::vec3 backgroundColor{1.0f};
  float backgroundOpacity = 0.8f;  // [0, 1]
  glm::vec3 foreground{0.1f};      // sRGB of the outline, ticks and text
  std::string font;                // a font file; "" = DejaVu Sans
};

// Throws std::invalid_argument naming the key ("colorbar.length"), the range and the value.
// The scene parser checks the scene's keys with file positions; this is for specs built in code.
void validateColorbarSpec(const ColorbarSpec& spec);

// "title (units)", with the shared power of ten in the parentheses: "|v| (10⁻⁴ m/s)" (UTF-8).
// Either part may be empty: "|v|", "(m/s)", "|v| (10⁻⁴)", "".
std::string colorbarTitle(const ColorbarSpec& spec, int exponent);

struct Pen {
  int x = 0, baseline = 0;  // the start of a text's baseline, image pixels
};

// Where everything went, in image pixels, for callers that must keep other overlays clear of
// the legend, and for tests. The SVG has the same layout, shifted so that box starts at 0, 0.
struct ColorbarLayout {
  PixelRect box;  // the whole legend (the background box), before clipping to the image
  PixelRect bar;  // the gradient, inside the outline
  int outlineWidth = 0;
  int fontPixels = 0;
  // Along the bar: position of value v is bar start + t·length with t = (v - lo) / (hi - lo),
  // the start being the bottom edge (vertical) or the left edge (horizontal).
  std::vector<double> ticks;          // values
  std::vector<double> tickPositions;  // image coordinate along the bar (y or x)
  std::vector<std::string> labels;    // as drawn (UTF-8, with U+2212)
  std::vector<PixelRect> labelBoxes;  // ink boxes, rounded out to whole pixels
  std::vector<Pen> labelPens;         // where each label's text starts
  std::string title;                  // as drawn, "" if none
  PixelRect titleBox;                 // ink box; empty if no title
  Pen titlePen;
};

struct ColorbarRaster {
  PixelRect rect;               // box ∩ image; empty when the spec is disabled
  std::vector<glm::vec4> rgba;  // linear, premultiplied, row-major over rect
  ColorbarLayout layout;
  std::vector<std::string> warnings;  // e.g. characters the font lacks
  bool empty() const { return rect.area() <= 0; }
};

// Rasterises the legend for an image of width × height pixels. Throws ColorbarError for a
// non-finite range or a font that cannot be loaded, std::invalid_argument for a bad spec. Call
// it before rendering: a bad spec or a missing font then fails before hours of work, not after.
ColorbarRaster rasterizeColorbar(const ColorbarSpec& spec, const materials::Colormap& colormap,
                                 double lo, double hi, int width, int height);

// The same legend as a standalone SVG document (the legend box only, origin at its top-left),
// laid out as for an image of width × height pixels, 1 SVG unit = 1 pixel. The bar is a
// <linearGradient> of 256 stops; the text is glyph outlines, so the SVG looks the same in any
// viewer, with or without the font; the title and the labels are also in its <title> and <desc>.
// Ignores spec.enabled (asking for it is the request). Throws as rasterizeColorbar does.
std::string colorbarSvg(const ColorbarSpec& spec, const materials::Colormap& colormap, double lo,
                        double hi, int width = 1000, int height = 1000);

// The same legend as a standalone PDF page of the legend box (1 pt = 1 pixel), its text as
// selectable text. `date`: the PDF's creation and modification date (ISO 8601), "" for none.
std::string colorbarPdf(const ColorbarSpec& spec, const materials::Colormap& colormap, double lo,
                        double hi, int width, int height, const std::string& date);

// The same legend as one entry of an overlay list (annotate/overlay.h), for vector figures: the
// bar is the 256-stop gradient the SVG has. The raster composited into renders stays
// rasterizeColorbar's, whose bar is exact at any pixel depth. Throws as rasterizeColorbar does.
std::unique_ptr<const Overlay> colorbarOverlay(const ColorbarSpec& spec,
                                               const materials::Colormap& colormap, double lo,
                                               double hi, int width, int height);

}  // namespace gt::annotate
