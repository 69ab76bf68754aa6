// The colour legend (colorbar): the colormap over the range the glyphs were coloured with, with
// "nice" ticks, labels and a title, composited into the rendered image or written as SVG.
//
// ColorbarSpec holds one field per key of a scene's [colorbar] table, the key in camelCase
// (font_size: fontSize). Every size is relative to the image, so a legend looks the same on a
// preview and on a 20,000-pixel poster; pixel minimums keep it legible on small images.
//
// | key                | default         | meaning                                            |
// |--------------------|-----------------|----------------------------------------------------|
// | enabled            | false           | off: the raster functions do nothing               |
// | title              | ""              | the quantity, e.g. "speed"                         |
// | units              | ""              | "m/s"; drawn as "title (units)"                    |
// | corner             | top-right       | top-left, top-right, bottom-left, bottom-right     |
// | orientation        | vertical        | vertical (lo at the bottom), horizontal (lo left)  |
// | length             | 0.4             | (0, 1] of the image side the bar runs along        |
// | thickness          | 0.025           | (0, 0.5] of the image's shorter side               |
// | font_size          | 0.022           | em size, (0, 0.2] of the shorter side              |
// | margin             | 0.02            | image edge to box, [0, 0.5] of the shorter side    |
// | tick_count         | 6               | ticks wanted (niceTicks' target), [2, 20]          |
// | format             | "auto"          | "auto", or one printf conversion: "%.3g", "%.1f K" |
// | background         | true            | a box behind the legend, for busy images           |
// | background_color   | [1, 1, 1]       | sRGB                                               |
// | background_opacity | 0.8             | [0, 1]                                             |
// | foreground         | [0.1, 0.1, 0.1] | sRGB of the outline, ticks and text                |
// | font               | ""              | a font file or OIIO font name; "" = DejaVu Sans    |
//
//   [colorbar]
//   enabled = true
//   title = "|v|"
//   units = "m/s"
//   corner = "top-right"
//   orientation = "vertical"
//   length = 0.4
//   thickness = 0.025
//   format = "auto"
//   background = true
//
// Ticks (niceTicks): integer multiples of a step 1, 2 or 5 × 10^k, all inside [lo, hi], their
// count closest to tickCount (a tie goes to the larger step, as matplotlib's MaxNLocator, which
// never exceeds its bin count, would choose). The ends appear only when they are such multiples:
// [0, 1] → 0, 0.2, …, 1; [-3.2e-4, 3.2e-4] → -3e-4 … 3e-4 by 1e-4; [12, 1870] → 500, 1000, 1500.
// Each tick is the double nearest to its exact decimal (0.3, never 0.30000000000000004).
//
// Labels, format "auto": each tick's exact decimal with no trailing zeros ("0", "0.2", "1").
// When the largest |tick| is below 1e-3 or at least 1e5, the labels share a power of ten, as
// matplotlib's ScalarFormatter does with power limits (-4, 5) (its default (-5, 6) is for wide
// axes; a legend's label column is narrow): [-3.2e-4, 3.2e-4] is labelled "-3" … "3" and the
// title reads "|v| (10⁻⁴ m/s)", that is, values in units of 10⁻⁴ m/s. No additive offset is ever
// used (a reader should not have to add 1000 to every label). A printf format is applied to the
// value as it is, with no common factor. The drawn labels, like matplotlib's, use the minus sign
// U+2212; tickLabels() returns ASCII '-' so the strings stay machine-readable.
//
// Degenerate ranges: a NaN or infinite end gives no ticks (and the raster and SVG functions
// throw ColorbarError); lo > hi gives the ticks of [hi, lo] (the bar then runs from lo at its
// start to hi at its end, as the glyphs were coloured); lo == hi gives the one tick lo and a bar
// of the colour those glyphs got (colormap(0), as ColorMapping maps 0/0 to 0).
//
// Compositing: the film holds linear, premultiplied RGBA (tracer/film.h), which writeImage then
// encodes; the legend is drawn in that same space, before the image is written. It is
// rasterised once (rasterizeColorbar) into a legend-sized buffer and composited "over" the
// colour of the pixels it covers: drawColorbar does it for an ImageFilm, ColorbarSink for tiles
// on their way to any other sink (the streaming writers of wall-size prints). The AOVs (depth,
// normal, AO, id) keep the scene's values: the legend is an overlay, not part of the scene.
//
// Text is drawn with OpenImageIO's render_text in DejaVu Sans
// (/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf, package fonts-dejavu-core, else the font
// named "DejaVuSans" on OIIO's font path); no usable font throws ColorbarError. OIIO 2.4's
// UTF-8 decoder keeps only the last byte of a multi-byte character, so this module sets the
// minus sign and superscripts itself from ASCII glyphs and, where OIIO decodes badly, replaces
// other non-ASCII characters with '?' and says so in the warnings (the SVG keeps them).
//
//   const ColorbarRaster legend = rasterizeColorbar(spec, colormap, lo, hi, width, height);
//   ColorbarSink sink(film, legend);   // or, after rendering: drawColorbar(film, spec, ...)
//   renderer.render(sink);
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "materials/colormap.h"
#include "tracer/film.h"

namespace gt::tracer {

class ColorbarError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ColorbarCorner { TopLeft, TopRight, BottomLeft, BottomRight };
enum class ColorbarOrientation { Vertical, Horizontal };

struct ColorbarSpec {
  bool enabled = false;
  std::string title;
  std::string units;
  ColorbarCorner corner = ColorbarCorner::TopRight;
  ColorbarOrientation orientation = ColorbarOrientation::Vertical;
  double length = 0.4;
  double thickness = 0.025;
  double fontSize = 0.022;
  double margin = 0.02;
  int tickCount = 6;
  std::string format = "auto";
  bool background = true;
  glm::vec3 backgroundColor{1.0f};
  float backgroundOpacity = 0.8f;
  glm::vec3 foreground{0.1f};
  std::string font;
};

// Throws std::invalid_argument naming the TOML key, the allowed range and the value found.
void validateColorbarSpec(const ColorbarSpec& spec);
// Throws std::invalid_argument unless `format` is "auto" or text with exactly one conversion
// %[flags][width][.precision](f|F|e|E|g|G|a|A) ("%%" for a literal percent sign).
void validateTickFormat(std::string_view format);

// Accepts the names of the table above ("top-right", "vertical"); throws std::invalid_argument
// listing them otherwise. The scene parser's half of the TOML mapping.
ColorbarCorner colorbarCornerFromString(std::string_view name);
ColorbarOrientation colorbarOrientationFromString(std::string_view name);

// Nice tick values in increasing order (see the top of this file). targetCount is clamped to
// [2, 50].
std::vector<double> niceTicks(double lo, double hi, int targetCount);

struct TickLabels {
  std::vector<std::string> labels;  // one per tick, already divided by 10^exponent
  int exponent = 0;                 // the shared power of ten; 0 for printf formats
};
// Throws std::invalid_argument for a bad format (validateTickFormat).
TickLabels formatTicks(std::span<const double> ticks, std::string_view format);
std::vector<std::string> tickLabels(std::span<const double> ticks, std::string_view format);

// "title (units)", with the shared power of ten in the parentheses: "|v| (10⁻⁴ m/s)" (UTF-8).
// Either part may be empty: "|v|", "(m/s)", "|v| (10⁻⁴)", "".
std::string colorbarTitle(const ColorbarSpec& spec, int exponent);

// Where everything went, in image pixels (rectangles half-open), for callers that must keep
// other overlays clear of the legend, and for tests.
struct ColorbarLayout {
  TileRect box;  // the whole legend (the background box), before clipping to the image
  TileRect bar;  // the gradient, inside the outline
  int outlineWidth = 0;
  int fontPixels = 0;
  // Along the bar: position of value v is bar start + t·length with t = (v - lo) / (hi - lo),
  // the start being the bottom edge (vertical) or the left edge (horizontal).
  std::vector<double> ticks;          // values
  std::vector<double> tickPositions;  // image coordinate along the bar (y or x)
  std::vector<std::string> labels;    // as drawn (UTF-8, with U+2212)
  std::vector<TileRect> labelBoxes;   // ink boxes
  std::string title;                  // as drawn, "" if none
  TileRect titleBox{0, 0, 0, 0};      // ink box; empty if no title
};

struct ColorbarRaster {
  TileRect rect{0, 0, 0, 0};    // box ∩ image; empty when the spec is disabled
  std::vector<glm::vec4> rgba;  // linear, premultiplied, row-major over rect
  ColorbarLayout layout;
  std::vector<std::string> warnings;  // e.g. characters the font path could not draw
  bool empty() const { return rect.area() <= 0; }
};

// Rasterises the legend for an image of width × height pixels. Throws ColorbarError for a
// non-finite range or when no font can be loaded, std::invalid_argument for a bad spec. About a
// second for a 20,000 × 15,000 poster (mostly filling the box's 17 megapixels; the text takes a
// tenth of it), next to nothing for a screen-sized image, so call it before rendering: a bad
// spec or a missing font then fails before hours of work, not after.
ColorbarRaster rasterizeColorbar(const ColorbarSpec& spec, const materials::Colormap& colormap,
                                 double lo, double hi, int width, int height);

// "Over" the raster onto the part of `tile` it covers; pixels outside it stay bit-identical.
void compositeColorbar(const ColorbarRaster& raster, TileBuffer& tile);

// Rasterises and composites into a finished film; does nothing when !spec.enabled. Returns the
// raster's warnings.
std::vector<std::string> drawColorbar(ImageFilm& film, const ColorbarSpec& spec,
                                      const materials::Colormap& colormap, double lo, double hi);

// Composites the legend into each tile on its way to `next`; tiles that miss the legend pass
// through untouched. Thread-safe as TileSink requires (the raster is only read); the raster and
// `next` must outlive the sink.
class ColorbarSink final : public TileSink {
 public:
  ColorbarSink(TileSink& next, const ColorbarRaster& raster) : next_(next), raster_(raster) {}
  void consume(const TileBuffer& tile) override;

 private:
  TileSink& next_;
  const ColorbarRaster& raster_;
};

// The same legend as a standalone SVG document (the legend box only, origin at its top-left),
// laid out as for an image of width × height pixels, 1 SVG unit = 1 pixel. The gradient is a
// <linearGradient> of 256 stops; text is SVG <text> in font-family "DejaVu Sans", ASCII-only
// output with character references. Ignores spec.enabled (asking for it is the request).
// Throws as rasterizeColorbar does, except that it needs no font file.
std::string colorbarSvg(const ColorbarSpec& spec, const materials::Colormap& colormap, double lo,
                        double hi, int width = 1000, int height = 1000);

}  // namespace gt::tracer
