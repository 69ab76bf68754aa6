// The text of [context.axes]: tick values and axis titles placed beside the ray-traced ticks
// (frame/axes.h computes where), drawn after the render through Cairo and Pango with the
// legend's TextSetter (annotate/text.h: the same fonts, hinting and rounding, so the same text
// gives the same pixels on every run).
//
// A label is anchored at a pixel and pushed to one side of it: its ink box is centred at
//     pixel + anchorDirection · (w/2 · |d.x| + h/2 · |d.y|)
// (w × h the ink box, d the unit anchorDirection): the box lies in the half-plane beyond the
// line through the anchor across d and touches that line (w/2·|d.x| + h/2·|d.y| is the box's
// support distance along d), its centre on the ray from the anchor along d. A label is right of
// its tick when d = (1, 0), above it when d = (0, −1), and beyond the corner nearest the tick
// along diagonals. frame/axes.h points d away from the projected box centre, so labels never
// sit on the box.
//
//   cairo_t* cr = ...;                          // any Cairo surface, pixels as user units
//   drawAxisLabels(cr, labels, style);
//   OverlayList list = axisLabelOverlays(labels, style);  // the overlay list (annotate/overlay.h)
#pragma once

#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "annotate/colorbar.h"
#include "annotate/overlay.h"

using cairo_t = struct _cairo;

namespace gt::annotate {

struct AxisLabel {
  std::string text;                 // UTF-8, as drawn (U+2212 minus signs)
  glm::dvec2 pixel{0.0};            // the anchor, image pixels (y down)
  glm::dvec2 anchorDirection{0.0};  // unit: the side of the anchor the text goes to
  bool title = false;               // an axis title, not a tick value
};

struct AxisLabelStyle {
  int fontPixels = 20;    // em size in pixels (the scene's font_size at the output's dpi)
  glm::vec3 color{0.1f};  // sRGB
  std::string font;       // a font file; "" = DejaVu Sans
};

// Where drawAxisLabels puts a label of ink box `ink` (relative to the pen, y down): the pen.
glm::dvec2 labelPen(const AxisLabel& label, double inkX0, double inkY0, double inkX1, double inkY1);

// Draws every label in cr's user space (image pixels), in style.color. Throws ColorbarError for
// a font that cannot be loaded.
void drawAxisLabels(cairo_t* cr, const std::vector<AxisLabel>& labels, const AxisLabelStyle& style);

// One overlay per label (annotate/overlay.h), drawn as drawAxisLabels draws it: rasterised,
// each covers its own ink box, so a wall print's labels cost their own pixels, never the whole
// image's; in a PDF or SVG figure they are text. Throws ColorbarError for a font that cannot be
// loaded. The first overlay carries the warning when the font lacks characters of the labels.
OverlayList axisLabelOverlays(const std::vector<AxisLabel>& labels, const AxisLabelStyle& style);

}  // namespace gt::annotate
