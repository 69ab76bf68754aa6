#include "annotate/colorbar.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <glib.h>

#include "annotate/drawing.h"
#include "annotate/text.h"

namespace gt::annotate {

namespace {

using detail::drawnLabel;
using detail::linearPremultiplied;
using detail::TextInk;
using detail::TextSetter;

// ---- Limits of the spec (ColorbarSpec's comments; the scene's keys: docs/scene-format.md)
constexpr double kMaxThickness = 0.5;
constexpr double kMaxFontSize = 0.2;
constexpr double kMaxMargin = 0.5;
constexpr int kMinTickCount = 2;
constexpr int kMaxTickCount = 20;

// ---- Geometry, in ems of the label font (matplotlib's proportions for 10 pt text)
constexpr double kOutlineEm = 0.08;    // axes linewidth 0.8 pt
constexpr double kTickEm = 0.35;       // major tick length 3.5 pt
constexpr double kLabelGapEm = 0.25;   // tick to label
constexpr double kTitleGapEm = 0.45;   // title to the bar or the labels
constexpr double kPaddingEm = 0.5;     // background box around the content
constexpr double kLabelClearEm = 0.4;  // the least gap between neighbouring labels
constexpr int kMinFontPixels = 10;     // DejaVu Sans stays readable down to about here
constexpr int kMinThicknessPixels = 6;
constexpr int kMinLengthPixels = 40;
constexpr int kMinTickPixels = 2;

constexpr int kGradientStops = 256;

bool isVertical(const ColorbarSpec& s) {
  return s.orientation == scene::BarOrientation::Vertical;
}

int roundPx(double v) {
  return static_cast<int>(std::lround(v));
}

PixelRect unite(const PixelRect& a, const PixelRect& b) {
  if (a.area() <= 0) return b;
  if (b.area() <= 0) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

using detail::intersect;

PixelRect offset(const PixelRect& r, int dx, int dy) {
  return {r.x0 + dx, r.y0 + dy, r.x1 + dx, r.y1 + dy};
}

void checkRange(const char* key, double v, double lo, double hi, bool loOpen) {
  const bool ok = std::isfinite(v) && (loOpen ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    throw std::invalid_argument(std::string("colorbar.") + key + ": must be in " +
                                (loOpen ? "(" : "[") + std::to_string(lo) + ", " +
                                std::to_string(hi) + "], got " + std::to_string(v));
  }
}

void checkColor(const char* key, const glm::vec3& c) {
  for (int i = 0; i < 3; ++i) {
    if (!(c[i] >= 0.0f && c[i] <= 1.0f)) {
      throw std::invalid_argument(std::string("colorbar.") + key +
                                  ": each component must be in [0, 1], got " +
                                  std::to_string(c[i]));
    }
  }
}

void checkFiniteRange(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    throw ColorbarError("colorbar: the colour range [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "] is not finite");
  }
}

// ---- Layout

struct PlacedText {
  std::string text;         // printableText
  int x = 0, baseline = 0;  // pen origin, image pixels
  PixelRect ink;            // rounded out
};

struct Geometry {
  ColorbarLayout layout;
  PixelRect outline;
  std::vector<PixelRect> tickMarks;
  std::vector<PlacedText> texts;  // labels, then the title if any
  bool degenerate = false;        // lo == hi: one colour
  double lo = 0.0, hi = 0.0;
};

PixelRect inkRect(const TextInk& ink, int x, int baseline) {
  if (ink.empty()) return {x, baseline, x, baseline};
  return {x + static_cast<int>(std::floor(ink.x0)), baseline + static_cast<int>(std::floor(ink.y0)),
          x + static_cast<int>(std::ceil(ink.x1)), baseline + static_cast<int>(std::ceil(ink.y1))};
}

Geometry layoutColorbar(const ColorbarSpec& spec, double lo, double hi, int width, int height,
                        TextSetter& text) {
  const bool vertical = isVertical(spec);
  const double shortSide = std::min(width, height);
  const int font = text.pixelsPerEm();
  const int thick = std::max(kMinThicknessPixels, roundPx(spec.thickness * shortSide));
  const int len = std::max(kMinLengthPixels, roundPx(spec.length * (vertical ? height : width)));
  const int line = std::max(1, roundPx(kOutlineEm * font));
  const int tickLen = std::max(kMinTickPixels, roundPx(kTickEm * font));
  const int labelGap = std::max(1, roundPx(kLabelGapEm * font));
  const int titleGap = std::max(1, roundPx(kTitleGapEm * font));
  const int pad = std::max(1, roundPx(kPaddingEm * font));
  const int margin = roundPx(spec.margin * shortSide);
  const double labelClear = kLabelClearEm * font;

  Geometry g;
  g.lo = lo;
  g.hi = hi;
  g.degenerate = lo == hi;

  // Bar coordinates: the bar is [0, thick) across and [0, len) along; the value end (hi) is at
  // the top (vertical) or the right (horizontal).
  auto positionOf = [&](double v) {
    const double t = g.degenerate ? 0.5 : (v - lo) / (hi - lo);
    return vertical ? len * (1.0 - t) : len * t;
  };
  const PixelRect bar = vertical ? PixelRect{0, 0, thick, len} : PixelRect{0, 0, len, thick};
  g.outline = {bar.x0 - line, bar.y0 - line, bar.x1 + line, bar.y1 + line};
  const TextInk zero = text.measure("0");
  const double zeroMiddle = 0.5 * (zero.y0 + zero.y1);

  // Fewer ticks until the labels clear each other (narrow horizontal bars, tiny images).
  std::vector<double> ticks;
  TickLabels labels;
  std::vector<PlacedText> placed;
  for (int target = spec.tickCount; target >= kMinTickCount; --target) {
    ticks = niceTicks(lo, hi, target);
    labels = formatTicks(ticks, spec.format);
    placed.clear();
    std::vector<TextInk> inks;
    double maxAscent = 0.0;
    for (const std::string& label : labels.labels) {
      PlacedText t;
      t.text = detail::printableText(drawnLabel(label));
      inks.push_back(text.measure(t.text));
      maxAscent = std::max(maxAscent, -inks.back().y0);
      placed.push_back(std::move(t));
    }
    const int labelStart = thick + line + tickLen + labelGap;
    for (std::size_t i = 0; i < placed.size(); ++i) {
      const double p = positionOf(ticks[i]);
      PlacedText& t = placed[i];
      if (vertical) {
        t.x = labelStart;
        t.baseline = roundPx(p - zeroMiddle);
      } else {
        t.x = roundPx(p - 0.5 * (inks[i].x0 + inks[i].x1));
        t.baseline = labelStart + static_cast<int>(std::ceil(maxAscent));
      }
      t.ink = inkRect(inks[i], t.x, t.baseline);
    }
    bool clear = true;
    for (std::size_t i = 1; i < placed.size() && clear; ++i) {
      // Ticks increase, so along a vertical bar they go up and along a horizontal one right.
      const PixelRect& a = placed[i - 1].ink;
      const PixelRect& b = placed[i].ink;
      const double gap =
          vertical ? std::max(a.y0 - b.y1, b.y0 - a.y1) : std::max(b.x0 - a.x1, a.x0 - b.x1);
      clear = gap >= labelClear;
    }
    if (clear) break;
  }

  g.layout.ticks = ticks;
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    const double p = positionOf(ticks[i]);
    const int start = roundPx(p - 0.5 * line);
    // Clamped so an end tick never sticks out past the outline.
    if (vertical) {
      const int y0 = std::clamp(start, g.outline.y0, g.outline.y1 - line);
      g.tickMarks.push_back({bar.x1, y0, bar.x1 + line + tickLen, y0 + line});
    } else {
      const int x0 = std::clamp(start, g.outline.x0, g.outline.x1 - line);
      g.tickMarks.push_back({x0, bar.y1, x0 + line, bar.y1 + line + tickLen});
    }
  }

  PixelRect content = g.outline;
  for (const PixelRect& t : g.tickMarks) content = unite(content, t);
  for (const PlacedText& t : placed) content = unite(content, t.ink);

  const std::string title = detail::printableText(colorbarTitle(spec, labels.exponent));
  std::optional<PlacedText> titleText;
  if (!title.empty()) {
    PlacedText t;
    t.text = title;
    const TextInk ink = text.measure(t.text);
    if (vertical) {
      t.x = g.outline.x0 - static_cast<int>(std::floor(ink.x0));
      t.baseline = content.y0 - titleGap - static_cast<int>(std::ceil(ink.y1));
    } else {
      t.x = roundPx(0.5 * len - 0.5 * (ink.x0 + ink.x1));
      t.baseline = g.outline.y0 - titleGap - static_cast<int>(std::ceil(ink.y1));
    }
    t.ink = inkRect(ink, t.x, t.baseline);
    content = unite(content, t.ink);
    titleText = std::move(t);
  }

  const PixelRect local{content.x0 - pad, content.y0 - pad, content.x1 + pad, content.y1 + pad};
  const bool left =
      spec.corner == scene::Corner::TopLeft || spec.corner == scene::Corner::BottomLeft;
  const bool top = spec.corner == scene::Corner::TopLeft || spec.corner == scene::Corner::TopRight;
  const int dx = left ? margin - local.x0 : width - margin - local.x1;
  const int dy = top ? margin - local.y0 : height - margin - local.y1;

  g.layout.box = offset(local, dx, dy);
  g.layout.bar = offset(bar, dx, dy);
  g.layout.outlineWidth = line;
  g.layout.fontPixels = font;
  g.outline = offset(g.outline, dx, dy);
  for (PixelRect& t : g.tickMarks) t = offset(t, dx, dy);
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    g.layout.tickPositions.push_back(positionOf(ticks[i]) + (vertical ? dy : dx));
  }
  auto finish = [&](PlacedText& t) {
    t.x += dx;
    t.baseline += dy;
    t.ink = offset(t.ink, dx, dy);
  };
  for (PlacedText& t : placed) {
    finish(t);
    g.layout.labels.push_back(t.text);
    g.layout.labelBoxes.push_back(t.ink);
    g.layout.labelPens.push_back({t.x, t.baseline});
  }
  g.texts = std::move(placed);
  if (titleText) {
    finish(*titleText);
    g.layout.title = title;
    g.layout.titleBox = titleText->ink;
    g.layout.titlePen = {titleText->x, titleText->baseline};
    g.texts.push_back(std::move(*titleText));
  }
  return g;
}

// Everything that layout and drawing need, for either surface.
struct Legend {
  Legend(const ColorbarSpec& spec, double lo, double hi, int width, int height)
      : text(spec.font, fontPixels(spec, width, height)) {
    validateColorbarSpec(spec);
    checkFiniteRange(lo, hi);
    geometry = layoutColorbar(spec, lo, hi, width, height, text);
  }
  static int fontPixels(const ColorbarSpec& spec, int width, int height) {
    validateColorbarSpec(spec);
    if (width <= 0 || height <= 0) {
      throw std::invalid_argument("colorbar: image size " + std::to_string(width) + " x " +
                                  std::to_string(height) + " is not positive");
    }
    return std::max(kMinFontPixels, roundPx(spec.fontSize * std::min(width, height)));
  }
  std::vector<std::string> warnings() const {
    if (!text.missingGlyphs()) return {};
    return {"colorbar: " + text.family() +
            " has no glyph for some characters of the title or labels; they are drawn as boxes"};
  }
  TextSetter text;
  Geometry geometry;
};

// The colormap coordinate of the bar pixel `i` (0 at the start, lo) of `len`.
float barCoordinate(int i, int len) {
  return static_cast<float>((i + 0.5) / len);
}

glm::vec3 barColor(const materials::Colormap& colormap, float t, bool degenerate) {
  // lo == hi: every glyph got the colour of 0 / 0, which the colormap maps to its start.
  return degenerate ? colormap(0.0f) : colormap(t);
}

glm::vec3 srgbOf(const glm::vec3& linear) {
  return {materials::linearToSrgb(linear.r), materials::linearToSrgb(linear.g),
          materials::linearToSrgb(linear.b)};
}

void setSource(cairo_t* cr, const glm::vec3& srgb, double alpha = 1.0) {
  cairo_set_source_rgba(cr, srgb.r, srgb.g, srgb.b, alpha);
}

void fillRect(cairo_t* cr, const PixelRect& r) {
  cairo_rectangle(cr, r.x0, r.y0, r.width(), r.height());
  cairo_fill(cr);
}

// The one drawing of the legend, in image coordinates, for both surfaces. Cairo colours are
// sRGB-encoded values: the image surface holds 8-bit sRGB and text is blended there, in
// display space, as fonts are designed and proofed (blended in linear light, dark text on a
// light box looks thin).
void drawLegend(cairo_t* cr, const Legend& legend, const ColorbarSpec& spec,
                const materials::Colormap& colormap, TextSetter& text) {
  const Geometry& g = legend.geometry;
  if (spec.background) {
    setSource(cr, spec.backgroundColor, spec.backgroundOpacity);
    fillRect(cr, g.layout.box);
  }
  setSource(cr, spec.foreground);
  fillRect(cr, g.outline);

  const PixelRect& bar = g.layout.bar;
  if (g.degenerate) {
    setSource(cr, srgbOf(barColor(colormap, 0.0f, true)));
  } else {
    // SVG interpolates stops in sRGB, the colormap in linear light; 256 stops keep the two
    // within 8-bit rounding of each other (and hit a 256-entry table's entries exactly).
    cairo_pattern_t* gradient = isVertical(spec)
                                    ? cairo_pattern_create_linear(0.0, bar.y1, 0.0, bar.y0)
                                    : cairo_pattern_create_linear(bar.x0, 0.0, bar.x1, 0.0);
    for (int i = 0; i < kGradientStops; ++i) {
      const double t = static_cast<double>(i) / (kGradientStops - 1);
      const glm::vec3 c = srgbOf(colormap(static_cast<float>(t)));
      cairo_pattern_add_color_stop_rgb(gradient, t, c.r, c.g, c.b);
    }
    cairo_set_source(cr, gradient);
    cairo_pattern_destroy(gradient);
  }
  fillRect(cr, bar);

  setSource(cr, spec.foreground);
  for (const PixelRect& t : g.tickMarks) fillRect(cr, t);
  for (const PlacedText& t : g.texts) text.draw(cr, t.text, t.x, t.baseline);
}

void check(cairo_status_t status, const char* what) {
  detail::checkCairo(status, "colorbar", what);
}

// The shortest text that reads back as v.
std::string shortest(double v) {
  std::array<char, 32> buf{};
  const auto end = std::to_chars(buf.data(), buf.data() + buf.size(), v).ptr;
  return std::string(buf.data(), end);
}

}  // namespace

// ---- Public: spec

void validateColorbarSpec(const ColorbarSpec& spec) {
  checkRange("length", spec.length, 0.0, 1.0, true);
  checkRange("thickness", spec.thickness, 0.0, kMaxThickness, true);
  checkRange("font_size", spec.fontSize, 0.0, kMaxFontSize, true);
  checkRange("margin", spec.margin, 0.0, kMaxMargin, false);
  checkRange("background_opacity", spec.backgroundOpacity, 0.0, 1.0, false);
  if (spec.tickCount < kMinTickCount || spec.tickCount > kMaxTickCount) {
    throw std::invalid_argument(
        "colorbar.tick_count: must be in [" + std::to_string(kMinTickCount) + ", " +
        std::to_string(kMaxTickCount) + "], got " + std::to_string(spec.tickCount));
  }
  checkColor("background_color", spec.backgroundColor);
  checkColor("foreground", spec.foreground);
  validateTickFormat(spec.format);
}

std::string colorbarTitle(const ColorbarSpec& spec, int exponent) {
  static const char* const kSuperscriptDigits[] = {
      "\xE2\x81\xB0", "\xC2\xB9",     "\xC2\xB2",     "\xC2\xB3",     "\xE2\x81\xB4",
      "\xE2\x81\xB5", "\xE2\x81\xB6", "\xE2\x81\xB7", "\xE2\x81\xB8", "\xE2\x81\xB9"};
  std::string inner;
  if (exponent != 0) {
    inner = "10";
    for (char c : std::to_string(exponent))
      inner += c == '-' ? "\xE2\x81\xBB" : kSuperscriptDigits[c - '0'];  // U+207B: superscript −
  }
  if (!spec.units.empty()) {
    if (!inner.empty()) inner += ' ';
    inner += spec.units;
  }
  std::string title = spec.title;
  if (!inner.empty()) {
    if (!title.empty()) title += ' ';
    title += "(" + inner + ")";
  }
  return title;
}

// ---- Public: raster

ColorbarRaster rasterizeColorbar(const ColorbarSpec& spec, const materials::Colormap& colormap,
                                 double lo, double hi, int width, int height) {
  ColorbarRaster raster;
  if (!spec.enabled) return raster;
  Legend legend(spec, lo, hi, width, height);
  const Geometry& g = legend.geometry;
  raster.layout = g.layout;
  raster.warnings = legend.warnings();
  const PixelRect rect = intersect(g.layout.box, PixelRect{0, 0, width, height});
  raster.rect = rect;
  if (rect.area() <= 0) return raster;
  raster.rgba = detail::rasterizeDrawing(
      rect, [&](cairo_t* cr) { drawLegend(cr, legend, spec, colormap, legend.text); }, "colorbar",
      "cannot draw the legend");
  const PixelRect& bar = g.layout.bar;
  const bool vertical = isVertical(spec);
  const int len = vertical ? bar.height() : bar.width();
  // The bar, opaque and on whole pixels, at the colormap's full precision: the 8-bit surface
  // would quantise the gradient of a 16-bit or EXR print.
  const PixelRect clipped = intersect(bar, rect);
  for (int y = clipped.y0; y < clipped.y1; ++y) {
    for (int x = clipped.x0; x < clipped.x1; ++x) {
      // The start (lo) is the bottom row or the left column.
      const int i = vertical ? bar.y1 - 1 - y : x - bar.x0;
      raster.rgba[static_cast<std::size_t>(y - rect.y0) * rect.width() + (x - rect.x0)] =
          glm::vec4(barColor(colormap, barCoordinate(i, len), g.degenerate), 1.0f);
    }
  }
  return raster;
}

// ---- Public: PDF

std::string colorbarPdf(const ColorbarSpec& spec, const materials::Colormap& colormap, double lo,
                        double hi, int width, int height, const std::string& date) {
  Legend legend(spec, lo, hi, width, height);
  const PixelRect& box = legend.geometry.layout.box;
  std::string pdf;
  cairo_surface_t* surface =
      cairo_pdf_surface_create_for_stream(detail::appendToString, &pdf, box.width(), box.height());
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "glyphtrace");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE,
                                 legend.geometry.layout.title.c_str());
  if (!date.empty()) {
    cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, date.c_str());
    cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_MOD_DATE, date.c_str());
  }
  cairo_t* cr = cairo_create(surface);
  cairo_translate(cr, -box.x0, -box.y0);
  drawLegend(cr, legend, spec, colormap, legend.text);
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t written = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  check(drawn, "cannot draw the PDF legend");
  check(written, "cannot write the PDF legend");
  return pdf;
}

// ---- Public: overlay

namespace {
class ColorbarOverlay final : public Overlay {
 public:
  ColorbarOverlay(const ColorbarSpec& spec, const materials::Colormap& colormap, double lo,
                  double hi, int width, int height)
      : spec_(spec), colormap_(colormap), legend_(spec, lo, hi, width, height) {}
  PixelRect bounds() const override { return legend_.geometry.layout.box; }
  void draw(cairo_t* cr) const override { drawLegend(cr, legend_, spec_, colormap_, legend_.text); }
  std::vector<PlacedString> strings() const override {
    std::vector<PlacedString> out;
    for (const PlacedText& t : legend_.geometry.texts)
      out.push_back({t.text, static_cast<double>(t.x), static_cast<double>(t.baseline),
                     legend_.text.pixelsPerEm()});
    return out;
  }
  std::vector<std::string> warnings() const override { return legend_.warnings(); }

 private:
  ColorbarSpec spec_;
  materials::Colormap colormap_;
  mutable Legend legend_;  // its TextSetter caches layouts as it draws
};
}  // namespace

std::unique_ptr<const Overlay> colorbarOverlay(const ColorbarSpec& spec,
                                               const materials::Colormap& colormap, double lo,
                                               double hi, int width, int height) {
  return std::make_unique<ColorbarOverlay>(spec, colormap, lo, hi, width, height);
}

// ---- Public: SVG

std::string colorbarSvg(const ColorbarSpec& spec, const materials::Colormap& colormap, double lo,
                        double hi, int width, int height) {
  Legend legend(spec, lo, hi, width, height);
  const ColorbarLayout& layout = legend.geometry.layout;
  const PixelRect& box = layout.box;
  std::string svg;
  cairo_surface_t* surface =
      cairo_svg_surface_create_for_stream(detail::appendToString, &svg, box.width(), box.height());
  cairo_svg_surface_restrict_to_version(surface, CAIRO_SVG_VERSION_1_1);
  cairo_svg_surface_set_document_unit(surface, CAIRO_SVG_UNIT_PX);
  cairo_t* cr = cairo_create(surface);
  cairo_translate(cr, -box.x0, -box.y0);
  drawLegend(cr, legend, spec, colormap, legend.text);
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t written = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  check(drawn, "cannot draw the SVG legend");
  check(written, "cannot write the SVG legend");

  // The text is glyph outlines; its words go into <title> and <desc> too, for search, screen
  // readers and the reader of the file (SVG puts them first in the root element).
  std::string labels;
  for (const std::string& l : layout.labels) labels += (labels.empty() ? "" : ", ") + l;
  const std::string meta =
      "<title>" + detail::xmlEscaped(layout.title) + "</title>\n<desc>" +
      detail::xmlEscaped("glyphtrace colour legend: " + std::string(colormap.name()) + " over [" +
                         shortest(lo) + ", " + shortest(hi) + "]; labels " + labels) +
      "</desc>\n";
  // Cairo numbers its surfaces process-wide (<g id="surface438">); a fixed name keeps the
  // file the same for the same scene, whatever was drawn before it.
  if (const std::size_t id = svg.find("<g id=\"surface"); id != std::string::npos) {
    const std::size_t end = svg.find('"', id + 7);
    if (end != std::string::npos) svg.replace(id, end + 1 - id, "<g id=\"legend\"");
  }
  const std::size_t root = svg.find("<svg");
  const std::size_t rootEnd = root == std::string::npos ? root : svg.find('>', root);
  if (rootEnd == std::string::npos) throw ColorbarError("colorbar: Cairo wrote no SVG element");
  svg.insert(rootEnd + 1, "\n" + meta);
  return svg;
}

}  // namespace gt::annotate

namespace gt::annotate::detail {

DrawnLegend drawColorbar(cairo_t* cr, const ColorbarSpec& spec, const materials::Colormap& colormap,
                         double lo, double hi, int width, int height) {
  Legend legend(spec, lo, hi, width, height);
  drawLegend(cr, legend, spec, colormap, legend.text);
  return {legend.geometry.layout, legend.warnings()};
}

}  // namespace gt::annotate::detail
