#include "annotate/report_page.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <regex>
#include <stdexcept>

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <glib.h>

#include "annotate/drawing.h"
#include "annotate/text.h"
#include "annotate/ticks.h"

namespace gt::annotate {
namespace {

using detail::TextInk;
using detail::TextSetter;

// ---- The page's geometry, in ems u (report_page.h gives the formula; change both together)
constexpr int kMinUnit = 12;           // px: DejaVu Sans stays readable down to about here
constexpr double kUnitPerHeight = 20;  // u = h / 20
constexpr double kHeaderEm = 5.0;
constexpr double kCaptionEm = 2.0;
constexpr double kGutterEm = 7.0;
constexpr double kMinPlotWidthEm = 30.0;
constexpr double kMinPlotHeightEm = 16.0;
constexpr double kTitleEm = 1.25;  // the title's font, in u
// Baselines: the title's below the top margin, the headline's below it, a caption's above its
// panel.
constexpr double kTitleBaselineEm = 1.4;
constexpr double kHeadlineBaselineEm[kHeadlineLines] = {3.0, 4.4};
constexpr double kCaptionAbovePanelEm = 0.6;

// ---- The plot, in u (matplotlib's proportions for 10 pt text, as the legend's)
constexpr int kPlotTicks = 5;
constexpr double kMarginFraction = 0.05;  // matplotlib's axes.xmargin / ymargin
constexpr double kFrameEm = 0.07;
constexpr double kSeriesEm = 0.12;
constexpr double kMarkerEm = 0.22;  // disc radius
constexpr double kTickEm = 0.35;
constexpr double kLabelGapEm = 0.25;
constexpr double kYTitleBaselineEm = 1.1;  // from the cell's left edge (rotated text)
constexpr double kYTitleGapEm = 0.4;
constexpr double kXTitleDescentEm = 0.35;
constexpr double kTopInsetEm = 0.5;
constexpr double kRightInsetEm = 1.2;
constexpr double kLegendSampleEm = 1.8;
constexpr double kLegendGapEm = 0.4;
constexpr double kLegendEntryGapEm = 1.2;

// Cairo's image surfaces are at most this many pixels a side.
constexpr int kMaxCairoSide = 32767;

const glm::vec3 kInk{0.1f};                              // sRGB: text, frame, ticks
const glm::vec3 kZeroLine{0.65f};                        // sRGB
const char* const kCreateDate = "2000-01-01T00:00:00Z";  // fixed: same page, same bytes

int roundPx(double v) {
  return static_cast<int>(std::lround(v));
}

void setSource(cairo_t* cr, const glm::vec3& srgb) {
  cairo_set_source_rgb(cr, srgb.r, srgb.g, srgb.b);
}

void check(cairo_status_t status, const char* what) {
  detail::checkCairo(status, "report", what);
}

// A range that can be mapped: a point range is widened by 5 % of its value (or 0.05).
void widen(double& lo, double& hi) {
  if (hi > lo) return;
  const double d = lo != 0.0 ? kMarginFraction * std::abs(lo) : kMarginFraction;
  lo -= d;
  hi += d;
}

void checkPage(const ReportPage& page) {
  const auto n =
      static_cast<std::size_t>(page.panelWidth) * static_cast<std::size_t>(page.panelHeight);
  for (const ReportPanel& p : page.panels)
    if (p.rgba.size() != n)
      throw std::invalid_argument("report: a panel has " + std::to_string(p.rgba.size()) +
                                  " pixels, not " + std::to_string(page.panelWidth) + " x " +
                                  std::to_string(page.panelHeight));
  if (page.headline.size() > static_cast<std::size_t>(kHeadlineLines))
    throw std::invalid_argument("report: at most " + std::to_string(kHeadlineLines) +
                                " headline lines, got " + std::to_string(page.headline.size()));
  for (const PlotSeries& s : page.plot.series)
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("report: the series \"" + s.label + "\" has " +
                                  std::to_string(s.x.size()) + " x and " +
                                  std::to_string(s.y.size()) + " y values");
}

// Both fonts of the page and what they found missing.
struct Fonts {
  explicit Fonts(int unit) : body("", unit), title("", roundPx(kTitleEm * unit)) {}
  std::vector<std::string> warnings() const {
    if (!body.missingGlyphs() && !title.missingGlyphs()) return {};
    return {"report: " + body.family() +
            " has no glyph for some characters of the page's text; they are drawn as boxes"};
  }
  TextSetter body, title;
};

// ---- The plot

struct Axes {
  PixelRect box;  // the frame's rectangle (pixels; the frame is stroked on its edges)
  double xlo = 0.0, xhi = 1.0, ylo = 0.0, yhi = 1.0;
  double x(double v) const { return box.x0 + (v - xlo) / (xhi - xlo) * box.width(); }
  double y(double v) const { return box.y1 - (v - ylo) / (yhi - ylo) * box.height(); }
};

std::string axisTitle(const std::string& title, int exponent) {
  ColorbarSpec spec;  // the legend's rule for a shared power of ten: "depth (10⁻⁴)"
  spec.title = title;
  return detail::printableText(colorbarTitle(spec, exponent));
}

void drawPlot(cairo_t* cr, const LinePlot& plot, const PixelRect& cell, int u, TextSetter& text) {
  // The data's ranges.
  double xlo = plot.xlo, xhi = plot.xhi;
  const bool ownX = !(xlo <= xhi);
  if (ownX) {
    xlo = std::numeric_limits<double>::infinity();
    xhi = -xlo;
  }
  double ylo = 0.0, yhi = 0.0;  // y = 0 is always shown
  bool anyX = false;
  for (const PlotSeries& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (ownX) {
        xlo = std::min(xlo, s.x[i]);
        xhi = std::max(xhi, s.x[i]);
      }
      anyX = true;
      ylo = std::min(ylo, s.y[i]);
      yhi = std::max(yhi, s.y[i]);
    }
  }
  if (ownX && !anyX) xlo = xhi = 0.0;
  widen(xlo, xhi);
  const double pad = kMarginFraction * (yhi - ylo);
  ylo -= pad;
  yhi += pad;
  widen(ylo, yhi);

  const std::vector<double> xTicks = niceTicks(xlo, xhi, kPlotTicks);
  const std::vector<double> yTicks = niceTicks(ylo, yhi, kPlotTicks);
  const TickLabels xLabels = formatTicks(xTicks, "auto");
  const TickLabels yLabels = formatTicks(yTicks, "auto");
  std::vector<std::string> xs, ys;
  for (const std::string& l : xLabels.labels) xs.push_back(detail::drawnLabel(l));
  for (const std::string& l : yLabels.labels) ys.push_back(detail::drawnLabel(l));

  const TextInk zero = text.measure("0");
  const double zeroMiddle = 0.5 * (zero.y0 + zero.y1);
  const double tickLen = kTickEm * u, labelGap = kLabelGapEm * u;
  double widest = 0.0;
  for (const std::string& l : ys) widest = std::max(widest, text.measure(l).x1);

  Axes a;
  a.xlo = xlo;
  a.xhi = xhi;
  a.ylo = ylo;
  a.yhi = yhi;
  a.box.x0 =
      cell.x0 + roundPx((kYTitleBaselineEm + kYTitleGapEm) * u + widest + labelGap + tickLen);
  a.box.x1 = cell.x1 - roundPx(kRightInsetEm * u);
  a.box.y0 = cell.y0 + roundPx(kTopInsetEm * u);
  const double xLabelBaseline = -zero.y0;  // below the tick's end, as tall as a digit
  const double xTitleHeight = 1.2 * u;
  a.box.y1 = cell.y1 - roundPx(tickLen + labelGap + xLabelBaseline + 0.5 * u + xTitleHeight);
  if (a.box.width() < u || a.box.height() < u) return;  // no room: the cell stays empty

  const double frame = std::max(1.0, kFrameEm * u);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);

  // y = 0, under the data.
  if (ylo < 0.0 && yhi > 0.0) {
    setSource(cr, kZeroLine);
    cairo_set_line_width(cr, frame);
    cairo_move_to(cr, a.box.x0, a.y(0.0));
    cairo_line_to(cr, a.box.x1, a.y(0.0));
    cairo_stroke(cr);
  }

  // The series: a polyline through the finite points, then the discs.
  const double seriesWidth = std::max(1.5, kSeriesEm * u);
  const double marker = std::max(2.0, kMarkerEm * u);
  for (const PlotSeries& s : plot.series) {
    setSource(cr, s.color);
    cairo_set_line_width(cr, seriesWidth);
    bool drawing = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        drawing = false;
        continue;
      }
      if (drawing) {
        cairo_line_to(cr, a.x(s.x[i]), a.y(s.y[i]));
      } else {
        cairo_move_to(cr, a.x(s.x[i]), a.y(s.y[i]));
      }
      drawing = true;
    }
    cairo_stroke(cr);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      cairo_new_sub_path(cr);
      cairo_arc(cr, a.x(s.x[i]), a.y(s.y[i]), marker, 0.0, 2.0 * std::numbers::pi);
    }
    cairo_fill(cr);
  }

  // The frame, the ticks (one path per axis, outward) and their labels.
  setSource(cr, kInk);
  cairo_set_line_width(cr, frame);
  cairo_rectangle(cr, a.box.x0, a.box.y0, a.box.width(), a.box.height());
  cairo_stroke(cr);
  for (const double v : xTicks) {
    cairo_move_to(cr, a.x(v), a.box.y1);
    cairo_line_to(cr, a.x(v), a.box.y1 + tickLen);
  }
  cairo_stroke(cr);
  for (const double v : yTicks) {
    cairo_move_to(cr, a.box.x0 - tickLen, a.y(v));
    cairo_line_to(cr, a.box.x0, a.y(v));
  }
  cairo_stroke(cr);
  for (std::size_t i = 0; i < xTicks.size(); ++i) {
    const TextInk ink = text.measure(xs[i]);
    text.draw(cr, xs[i], a.x(xTicks[i]) - 0.5 * (ink.x0 + ink.x1),
              a.box.y1 + tickLen + labelGap + xLabelBaseline);
  }
  for (std::size_t i = 0; i < yTicks.size(); ++i) {
    const TextInk ink = text.measure(ys[i]);
    text.draw(cr, ys[i], a.box.x0 - tickLen - labelGap - ink.x1, a.y(yTicks[i]) - zeroMiddle);
  }

  // The axis titles: x centred under the axes, y rotated and centred beside them.
  const std::string xTitle = axisTitle(plot.xTitle, xLabels.exponent);
  const TextInk xInk = text.measure(xTitle);
  text.draw(cr, xTitle, 0.5 * (a.box.x0 + a.box.x1) - 0.5 * (xInk.x0 + xInk.x1),
            cell.y1 - kXTitleDescentEm * u);
  const std::string yTitle = axisTitle(plot.yTitle, yLabels.exponent);
  const TextInk yInk = text.measure(yTitle);
  cairo_save(cr);
  cairo_translate(cr, cell.x0 + kYTitleBaselineEm * u,
                  0.5 * (a.box.y0 + a.box.y1) + 0.5 * (yInk.x0 + yInk.x1));
  cairo_rotate(cr, -0.5 * std::numbers::pi);
  text.draw(cr, yTitle, 0.0, 0.0);
  cairo_restore(cr);

  // The legend, right-aligned in the caption band above the cell.
  const double baseline = cell.y0 - kCaptionAbovePanelEm * u;
  double right = cell.x1;
  for (auto s = plot.series.rbegin(); s != plot.series.rend(); ++s) {
    const std::string label = detail::printableText(s->label);
    const TextInk ink = text.measure(label);
    const double textX = right - ink.advance;
    setSource(cr, kInk);
    text.draw(cr, label, textX, baseline);
    const double x1 = textX - kLegendGapEm * u, x0 = x1 - kLegendSampleEm * u;
    const double y = baseline + zeroMiddle;
    setSource(cr, s->color);
    cairo_set_line_width(cr, seriesWidth);
    cairo_move_to(cr, x0, y);
    cairo_line_to(cr, x1, y);
    cairo_stroke(cr);
    cairo_arc(cr, 0.5 * (x0 + x1), y, marker, 0.0, 2.0 * std::numbers::pi);
    cairo_fill(cr);
    right = x0 - kLegendEntryGapEm * u;
  }
}

// ---- The page

// A panel as Cairo's 8-bit sRGB image (opaque), for the vector surfaces.
cairo_surface_t* panelSurface(const ReportPanel& panel, int w, int h) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  check(cairo_surface_status(s), "cannot make a panel's image");
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  const auto byte = [](float linear) {
    return static_cast<std::uint32_t>(
        std::lround(255.0f * materials::linearToSrgb(std::clamp(linear, 0.0f, 1.0f))));
  };
  for (int y = 0; y < h; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < w; ++x) {
      const glm::vec4& c = panel.rgba[static_cast<std::size_t>(y) * w + x];
      row[x] = 0xFF000000u | byte(c.r) << 16 | byte(c.g) << 8 | byte(c.b);
    }
  }
  cairo_surface_mark_dirty(s);
  return s;
}

void drawPanels(cairo_t* cr, const ReportPage& page, const ReportLayout& layout) {
  for (int p = 0; p < kReportPanels; ++p) {
    cairo_surface_t* image =
        panelSurface(page.panels[static_cast<std::size_t>(p)], page.panelWidth, page.panelHeight);
    const PixelRect& r = layout.panels[static_cast<std::size_t>(p)];
    cairo_save(cr);
    cairo_set_source_surface(cr, image, r.x0, r.y0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_rectangle(cr, r.x0, r.y0, r.width(), r.height());
    cairo_fill(cr);
    cairo_restore(cr);
    cairo_surface_destroy(image);
  }
}

// Everything but the panels, in page pixels; returns the warnings.
std::vector<std::string> drawPage(cairo_t* cr, const ReportPage& page, const ReportLayout& layout) {
  const int u = layout.unit;
  Fonts fonts(u);
  setSource(cr, kInk);
  fonts.title.draw(cr, detail::printableText(page.title), u, u + roundPx(kTitleBaselineEm * u));
  for (std::size_t i = 0; i < page.headline.size(); ++i)
    fonts.body.draw(cr, detail::printableText(page.headline[i]), u,
                    u + roundPx(kHeadlineBaselineEm[i] * u));
  for (int p = 0; p < kReportPanels; ++p) {
    const PixelRect& r = layout.panels[static_cast<std::size_t>(p)];
    fonts.body.draw(cr, detail::printableText(page.panels[static_cast<std::size_t>(p)].caption),
                    r.x0, r.y0 - roundPx(kCaptionAbovePanelEm * u));
  }

  std::vector<std::string> warnings;
  if (page.colormap != nullptr) {
    // Laid out as for an image the gutter's size, its font the page's.
    const PixelRect& g = layout.gutter;
    const double shortSide = std::min(g.width(), g.height());
    ColorbarSpec spec;
    spec.enabled = true;
    spec.corner = scene::Corner::TopLeft;
    spec.orientation = scene::BarOrientation::Vertical;
    spec.length = 0.8;
    spec.thickness = std::min(0.5, 0.8 * u / shortSide);
    spec.fontSize = std::min(0.2, u / shortSide);
    spec.margin = std::min(0.5, 0.25 * u / shortSide);
    spec.tickCount = 5;
    spec.background = false;
    spec.foreground = kInk;
    cairo_save(cr);
    cairo_translate(cr, g.x0, g.y0);
    warnings = detail::drawColorbar(cr, spec, *page.colormap, page.colorLo, page.colorHi, g.width(),
                                    g.height())
                   .warnings;
    cairo_restore(cr);
  }
  drawPlot(cr, page.plot, layout.plot, u, fonts.body);
  for (std::string& w : fonts.warnings()) warnings.push_back(std::move(w));
  return warnings;
}

// Cairo numbers surfaces and images process-wide (<g id="surface438">, <image id="image12">):
// renumbered in order of first use, the file is the same for the same page whatever was drawn
// before it.
std::string renumberIds(const std::string& svg) {
  static const std::regex id(R"((surface|image|source)(\d+))");
  std::map<std::string, int> seen[3];
  std::string out;
  auto last = svg.cbegin();
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), id); it != std::sregex_iterator();
       ++it) {
    const std::smatch& m = *it;
    const std::string kind = m[1];
    const int k = kind == "surface" ? 0 : kind == "image" ? 1 : 2;
    const auto [entry, added] = seen[k].emplace(m[2], static_cast<int>(seen[k].size()) + 1);
    out.append(last, m[0].first);
    out += kind + std::to_string(entry->second);
    last = m[0].second;
  }
  out.append(last, svg.cend());
  return out;
}

}  // namespace

ReportLayout reportLayout(int w, int h) {
  if (w <= 0 || h <= 0)
    throw std::invalid_argument("report: panel size " + std::to_string(w) + " x " +
                                std::to_string(h) + " is not positive");
  ReportLayout L;
  const int u = std::max(kMinUnit, roundPx(h / kUnitPerHeight));
  const auto em = [u](double n) { return roundPx(n * u); };
  L.unit = u;
  const int gutter = em(kGutterEm);
  const int plotWidth = std::max(w + gutter, em(kMinPlotWidthEm));
  const int plotHeight = std::max(h, em(kMinPlotHeightEm));
  const int caption = em(kCaptionEm);
  const int x[3] = {u, u + w + u, u + 2 * (w + u)};
  const int y0 = u + em(kHeaderEm) + caption;
  const int y1 = y0 + h + u + caption;
  for (int p = 0; p < kReportPanels; ++p) {
    const int col = p % 3, top = p < 3 ? y0 : y1;
    L.panels[static_cast<std::size_t>(p)] = {x[col], top, x[col] + w, top + h};
  }
  L.gutter = {x[2] + w, y0, x[2] + w + gutter, y0 + h};
  L.plot = {x[2], y1, x[2] + plotWidth, y1 + plotHeight};
  L.width = x[2] + plotWidth + u;
  L.height = y1 + plotHeight + u;
  return L;
}

ReportRaster rasterizeReport(const ReportPage& page) {
  checkPage(page);
  ReportRaster out;
  out.layout = reportLayout(page.panelWidth, page.panelHeight);
  const ReportLayout& L = out.layout;
  if (L.width > kMaxCairoSide || L.height > kMaxCairoSide)
    throw ColorbarError("report: the page would be " + std::to_string(L.width) + " x " +
                        std::to_string(L.height) + " pixels, more than Cairo's " +
                        std::to_string(kMaxCairoSide) + " a side; use smaller panels");

  // The panels at their full precision on a white page; everything else drawn by Cairo on a
  // transparent layer and composited over it (no drawing overlaps a panel).
  out.rgba.assign(static_cast<std::size_t>(L.width) * L.height, glm::vec4(1.0f));
  for (int p = 0; p < kReportPanels; ++p) {
    const PixelRect& r = L.panels[static_cast<std::size_t>(p)];
    const std::vector<glm::vec4>& src = page.panels[static_cast<std::size_t>(p)].rgba;
    for (int y = 0; y < r.height(); ++y)
      std::copy_n(src.begin() + static_cast<std::ptrdiff_t>(y) * r.width(), r.width(),
                  out.rgba.begin() + static_cast<std::ptrdiff_t>(r.y0 + y) * L.width + r.x0);
  }
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, L.width, L.height);
  cairo_t* cr = cairo_create(surface);
  try {
    out.warnings = drawPage(cr, page, L);
  } catch (...) {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
    throw;
  }
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    check(status, "cannot draw the page");
  }
  const std::vector<float>& toLinear = detail::linearPremultiplied();
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < L.height; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < L.width; ++x) {
      const std::uint32_t p = row[x];  // ARGB32: premultiplied, alpha in the top byte
      const unsigned a = p >> 24;
      if (a == 0) continue;
      const float* lut = &toLinear[a * 256];
      const glm::vec4 top{lut[(p >> 16) & 0xFF], lut[(p >> 8) & 0xFF], lut[p & 0xFF],
                          static_cast<float>(a) / 255.0f};
      glm::vec4& under = out.rgba[static_cast<std::size_t>(y) * L.width + x];
      under = top + (1.0f - top.a) * under;
    }
  }
  cairo_surface_destroy(surface);
  return out;
}

namespace {

// The page on a vector surface: white, the panels, the rest; in page pixels scaled by `scale`.
void drawVector(cairo_surface_t* surface, const ReportPage& page, const ReportLayout& L,
                double scale) {
  cairo_t* cr = cairo_create(surface);
  cairo_scale(cr, scale, scale);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_rectangle(cr, 0, 0, L.width, L.height);
  cairo_fill(cr);
  try {
    drawPanels(cr, page, L);
    drawPage(cr, page, L);
  } catch (...) {
    cairo_destroy(cr);
    throw;
  }
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  check(status, "cannot draw the page");
}

void finish(cairo_surface_t* surface) {
  cairo_surface_finish(surface);
  const cairo_status_t status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  check(status, "cannot write the page");
}

}  // namespace

std::string reportPdf(const ReportPage& page) {
  checkPage(page);
  const ReportLayout L = reportLayout(page.panelWidth, page.panelHeight);
  std::string pdf;
  cairo_surface_t* surface = cairo_pdf_surface_create_for_stream(
      detail::appendToString, &pdf, kPdfPointsPerPixel * L.width, kPdfPointsPerPixel * L.height);
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE,
                                 detail::printableText(page.title).c_str());
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "glyphtrace");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, kCreateDate);
  try {
    drawVector(surface, page, L, kPdfPointsPerPixel);
  } catch (...) {
    cairo_surface_destroy(surface);
    throw;
  }
  finish(surface);
  return pdf;
}

std::string reportSvg(const ReportPage& page) {
  checkPage(page);
  const ReportLayout L = reportLayout(page.panelWidth, page.panelHeight);
  std::string svg;
  cairo_surface_t* surface =
      cairo_svg_surface_create_for_stream(detail::appendToString, &svg, L.width, L.height);
  cairo_svg_surface_restrict_to_version(surface, CAIRO_SVG_VERSION_1_1);
  cairo_svg_surface_set_document_unit(surface, CAIRO_SVG_UNIT_PX);
  try {
    drawVector(surface, page, L, 1.0);
  } catch (...) {
    cairo_surface_destroy(surface);
    throw;
  }
  finish(surface);
  svg = renumberIds(svg);

  // The text is glyph outlines; its words go into <title> and <desc> too, for search, screen
  // readers and the reader of the file.
  std::string desc;
  for (const std::string& line : page.headline) desc += detail::printableText(line) + "\n";
  for (const ReportPanel& p : page.panels) desc += detail::printableText(p.caption) + "\n";
  const std::string meta = "<title>" + detail::xmlEscaped(detail::printableText(page.title)) +
                           "</title>\n<desc>" + detail::xmlEscaped(desc) + "</desc>\n";
  const std::size_t root = svg.find("<svg");
  const std::size_t rootEnd = root == std::string::npos ? root : svg.find('>', root);
  if (rootEnd == std::string::npos) throw ColorbarError("report: Cairo wrote no SVG element");
  svg.insert(rootEnd + 1, "\n" + meta);
  return svg;
}

}  // namespace gt::annotate
