// Text for the legend through Pango (layout, shaping) and Cairo (drawing), the same on an image
// surface and on an SVG surface. Internal to annotate/: the public API is colorbar.h.
//
// Reproducibility: the same text gives the same pixels on every run and for every user.
// - The font is looked up in a private fontconfig configuration that holds only the font file
//   (DejaVu Sans unless the spec names another file). No system or user configuration file is
//   read, so no rule in ~/.config/fontconfig or FONTCONFIG_FILE can substitute another font or
//   switch hinting, antialiasing or subpixel rendering; only the file itself matters.
// - The Cairo font options are all set: greyscale antialiasing, no hinting, unhinted metrics,
//   so a glyph's shape and advance scale with its size (a poster's legend is the preview's,
//   larger). The language is fixed ("en"), not taken from the locale.
// - Glyph positions are rounded to whole pixels: Cairo 1.16's image backend puts each glyph on
//   a whole pixel anyway, so rounding them in the layout places every glyph at the same spot in
//   the render and in the SVG, and the measured ink boxes are the drawn ones.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

using cairo_t = struct _cairo;
using PangoContext = struct _PangoContext;
using PangoFontMap = struct _PangoFontMap;
using PangoLayout = struct _PangoLayout;

namespace gt::annotate::detail {

// An ink box relative to the pen origin on the baseline (y grows downward), and the advance,
// in pixels.
struct TextInk {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  double advance = 0.0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

// Valid UTF-8 on one line: invalid bytes become U+FFFD, control characters and line or
// paragraph separators a space (a newline would start a second line).
std::string printableText(std::string_view utf8);

// Sets text in one font at one size. Not thread-safe: one per legend.
class TextSetter {
 public:
  // `fontFile` empty: DejaVu Sans. Throws ColorbarError when the file is missing or not a font.
  TextSetter(const std::string& fontFile, int pixelsPerEm);
  ~TextSetter();
  TextSetter(const TextSetter&) = delete;
  TextSetter& operator=(const TextSetter&) = delete;

  // `text` must be printableText's.
  TextInk measure(const std::string& text);
  // Draws with the pen at (x, baseline) in cr's user space, in cr's current source.
  void draw(cairo_t* cr, const std::string& text, double x, double baseline);
  // Whether any text set so far had characters the font lacks (drawn as boxes).
  bool missingGlyphs() const { return missingGlyphs_; }
  const std::string& family() const { return family_; }
  int pixelsPerEm() const { return pixelsPerEm_; }

 private:
  PangoLayout* layoutOf(const std::string& text);

  std::string family_;
  int pixelsPerEm_ = 0;
  PangoFontMap* fontMap_ = nullptr;
  PangoContext* context_ = nullptr;
  std::map<std::string, PangoLayout*> layouts_;
  bool missingGlyphs_ = false;
};

}  // namespace gt::annotate::detail
