#include "annotate/axis_labels.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/common.hpp>

#include "annotate/text.h"
#include "materials/colormap.h"

namespace gt::annotate {

using detail::TextInk;
using detail::TextSetter;

glm::dvec2 labelPen(const AxisLabel& label, double inkX0, double inkY0, double inkX1,
                    double inkY1) {
  const glm::dvec2 d = label.anchorDirection;
  const double halfW = 0.5 * (inkX1 - inkX0);
  const double halfH = 0.5 * (inkY1 - inkY0);
  // The support distance of the box along d: the box then touches the anchor from d's side.
  const glm::dvec2 centre = label.pixel + d * (halfW * std::abs(d.x) + halfH * std::abs(d.y));
  return centre - glm::dvec2(0.5 * (inkX0 + inkX1), 0.5 * (inkY0 + inkY1));
}

namespace {

// Pens rounded to whole pixels, as text.h's glyph positions are: the ink boxes measured are then
// exactly the drawn ones.
glm::dvec2 roundedPen(TextSetter& text, const AxisLabel& label, TextInk* inkOut = nullptr) {
  const std::string printable = detail::printableText(label.text);
  const TextInk ink = text.measure(printable);
  if (inkOut != nullptr) *inkOut = ink;
  return glm::round(labelPen(label, ink.x0, ink.y0, ink.x1, ink.y1));
}

}  // namespace

namespace {

void drawWith(TextSetter& text, cairo_t* cr, const std::vector<AxisLabel>& labels,
              const AxisLabelStyle& style) {
  cairo_set_source_rgb(cr, style.color.r, style.color.g, style.color.b);
  for (const AxisLabel& label : labels) {
    const glm::dvec2 pen = roundedPen(text, label);
    text.draw(cr, detail::printableText(label.text), pen.x, pen.y);
  }
}

// One label over its own ink box (one pixel wider for antialiasing), clipped to the image.
ColorbarRaster rasterizeOne(TextSetter& text, const AxisLabel& label, const AxisLabelStyle& style,
                            int width, int height) {
  ColorbarRaster raster;
  TextInk ink;
  const glm::dvec2 pen = roundedPen(text, label, &ink);
  if (ink.empty()) return raster;
  const PixelRect rect{std::max(0, static_cast<int>(std::floor(pen.x + ink.x0 - 1.0))),
                       std::max(0, static_cast<int>(std::floor(pen.y + ink.y0 - 1.0))),
                       std::min(width, static_cast<int>(std::ceil(pen.x + ink.x1 + 1.0))),
                       std::min(height, static_cast<int>(std::ceil(pen.y + ink.y1 + 1.0)))};
  if (rect.width() <= 0 || rect.height() <= 0) return raster;
  raster.rect = rect;
  raster.rgba.assign(static_cast<std::size_t>(rect.area()), glm::vec4(0.0f));
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, rect.width(), rect.height());
  cairo_t* cr = cairo_create(surface);
  cairo_translate(cr, -rect.x0, -rect.y0);
  drawWith(text, cr, {label}, style);
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    throw ColorbarError(std::string("context.axes: cannot draw the labels: ") +
                        cairo_status_to_string(status));
  }
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < rect.height(); ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < rect.width(); ++x) {
      // ARGB32: premultiplied sRGB, alpha in the top byte; unpremultiply, decode, premultiply.
      const std::uint32_t p = row[x];
      const unsigned a = p >> 24;
      if (a == 0) continue;  // stays transparent black: compositing skips it
      const float alpha = static_cast<float>(a) / 255.0f;
      const auto channel = [&](unsigned c) {
        return materials::srgbToLinear(static_cast<float>(c) / static_cast<float>(a)) * alpha;
      };
      raster.rgba[static_cast<std::size_t>(y) * static_cast<std::size_t>(rect.width()) +
                  static_cast<std::size_t>(x)] = {
          channel((p >> 16) & 0xFF), channel((p >> 8) & 0xFF), channel(p & 0xFF), alpha};
    }
  }
  cairo_surface_destroy(surface);
  return raster;
}

}  // namespace

void drawAxisLabels(cairo_t* cr, const std::vector<AxisLabel>& labels,
                    const AxisLabelStyle& style) {
  if (labels.empty()) return;
  TextSetter text(style.font, style.fontPixels);
  drawWith(text, cr, labels, style);
}

AxisLabelRasters rasterizeAxisLabels(const std::vector<AxisLabel>& labels,
                                     const AxisLabelStyle& style, int width, int height) {
  AxisLabelRasters out;
  if (labels.empty()) return out;
  TextSetter text(style.font, style.fontPixels);
  for (const AxisLabel& label : labels) {
    ColorbarRaster r = rasterizeOne(text, label, style, width, height);
    if (!r.empty()) out.labels.push_back(std::move(r));
  }
  if (text.missingGlyphs())
    out.warnings.push_back("context.axes: the font " + text.family() +
                           " lacks some characters of the labels; they are drawn as boxes");
  return out;
}

}  // namespace gt::annotate
