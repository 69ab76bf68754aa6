// A report page: five raster panels and a line plot in a 2 × 3 grid under a title and a
// headline, drawn once through Cairo and Pango onto an image (composited over the panels at
// their full precision), a PDF surface and an SVG surface. The SSAO comparison
// (tools/occlusion_compare.h) is its user; docs/preview.md shows the page.
//
//     title (1.25 em)
//     headline lines (up to kHeadlineLines)
//     caption 0            caption 1            caption 2
//     [panel 0  w × h]     [panel 1  w × h]     [panel 2  w × h][colorbar]
//     caption 3            caption 4            legend of the plot
//     [panel 3  w × h]     [panel 4  w × h]     [plot                     ]
//
// Every size derives from the panels' w × h and the em u = max(12, round(h / 20)) pixels:
// margins and gaps u, a header of 5u, a caption band of 2u above each cell, a colorbar gutter
// of 7u, the plot's cell (w + 7u) wide (at least 30u) and as high as the panels (at least 16u).
// So the page is  2u + 2w + max(w + 7u, 30u) + 2u  by  2u + 5u + (2u + h) + u + (2u + max(h, 16u)):
// 640 × 360 panels (u = 18) give 2118 × 936, 96 × 64 (u = 12) 600 × 400 (reportLayout).
//
// The plot: each series is a polyline through its finite points (a NaN y leaves a gap), with a
// disc at each point, over axes x ∈ [xlo, xhi] (the data's x range: the series' own extent
// unless xRange is given) and y ∈ the range of the finite values and 0, widened by 5 % each way
// (matplotlib's margins); ticks are niceTicks of each range (about 5), labelled as
// annotate/ticks.h formats them, a shared power of ten going into the axis title. A thin grey
// line marks y = 0. The legend (a line sample and the series' label) sits in the plot's caption
// band, right-aligned, so it never hides a point.
//
// Vector files: 1 page pixel = 1 SVG px = 0.75 PDF pt (96 pixels per inch, CSS's), so the SVG
// (width W px) and the PDF (0.75 W × 0.75 H pt) are the same physical size. The panels are
// embedded as 8-bit sRGB images (nearest-neighbour, not smoothed, when a viewer zooms); lines and
// text are vectors; the PDF keeps the text as text (a subset of DejaVu Sans, searchable and
// copyable), the SVG as glyph outlines with the page's words in its <title> and <desc>. The same
// page gives the same bytes: the PDF's creation date is fixed, Cairo's process-wide ids in the
// SVG are renumbered.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "annotate/colorbar.h"

namespace gt::annotate {

inline constexpr int kReportPanels = 5;
inline constexpr int kHeadlineLines = 2;
// 1 page pixel in PDF points.
inline constexpr double kPdfPointsPerPixel = 0.75;

struct ReportPanel {
  std::string caption;
  std::vector<glm::vec4> rgba;  // linear, premultiplied, opaque; w × h, top row first
};

struct PlotSeries {
  std::string label;
  glm::vec3 color{0.0f};  // sRGB
  std::vector<double> x, y;
};

struct LinePlot {
  std::string xTitle, yTitle;
  std::vector<PlotSeries> series;
  // The x axis' range; lo > hi (the default): the series' own extent.
  double xlo = 1.0, xhi = 0.0;
};

struct ReportPage {
  int panelWidth = 0, panelHeight = 0;
  std::string title;
  std::vector<std::string> headline;              // at most kHeadlineLines lines
  std::array<ReportPanel, kReportPanels> panels;  // row-major cells; the sixth is the plot
  // The colorbar of panels[2], in the gutter to its right; none when colormap is null.
  const materials::Colormap* colormap = nullptr;
  double colorLo = 0.0, colorHi = 1.0;
  LinePlot plot;
};

struct ReportLayout {
  int width = 0, height = 0;  // the page, pixels
  int unit = 0;               // the em u
  std::array<PixelRect, kReportPanels> panels;
  PixelRect gutter;  // the colorbar's strip beside panels[2]
  PixelRect plot;    // the sixth cell, below its caption band
};
// Throws std::invalid_argument for a panel size that is not positive.
ReportLayout reportLayout(int panelWidth, int panelHeight);

struct ReportRaster {
  ReportLayout layout;
  std::vector<glm::vec4> rgba;        // linear, premultiplied, opaque, top row first
  std::vector<std::string> warnings;  // e.g. characters the font lacks
};

// Throws std::invalid_argument for a malformed page (a panel of the wrong size, series of
// unequal lengths, too many headline lines), ColorbarError when Cairo fails or the page is too
// large for a Cairo image surface (32767 pixels a side).
ReportRaster rasterizeReport(const ReportPage& page);
std::string reportPdf(const ReportPage& page);
std::string reportSvg(const ReportPage& page);

}  // namespace gt::annotate
