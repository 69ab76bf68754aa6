// Cairo helpers shared by the colour legend (colorbar.cpp), the overlays (overlay.cpp) and the
// report page (report_page.cpp).
// Internal to annotate/.
#pragma once

#include <cairo.h>

#include <functional>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "annotate/colorbar.h"

namespace gt::annotate::detail {

// A tick label as drawn: every '-' is arithmetic, so it becomes the minus sign U+2212
// (annotate/ticks.h keeps ASCII for machine-readable strings).
std::string drawnLabel(const std::string& label);

// linearPremultiplied()[a * 256 + c]: the linear, premultiplied value of an 8-bit premultiplied
// sRGB channel c under alpha a (c <= a), for converting Cairo's ARGB32 pixels.
const std::vector<float>& linearPremultiplied();

// rect ∩ another rect (empty, not negative, when they miss).
PixelRect intersect(const PixelRect& a, const PixelRect& b);

// `draw` (in image pixels) rasterised over `rect` into linear, premultiplied RGBA, row-major over
// rect, transparent black where it has no ink: the film's space (tracer/film.h). Drawn in tiles
// of at most kDrawTile pixels a side, since Cairo's image surfaces are at most 32767 pixels a
// side (a legend on a 65536-pixel print), which also bounds the 8-bit buffer. Throws
// ColorbarError "PREFIX: WHAT: ..." when Cairo fails.
inline constexpr int kDrawTile = 4096;
std::vector<glm::vec4> rasterizeDrawing(const PixelRect& rect,
                                        const std::function<void(cairo_t*)>& draw,
                                        const char* prefix, const char* what);

// Throws ColorbarError "PREFIX: WHAT: <cairo's reason>" unless status is success.
void checkCairo(cairo_status_t status, const char* prefix, const char* what);

// Text escaped for XML (an SVG's <title>, <desc> and <text>).
std::string xmlEscaped(const std::string& text);

// A cairo_write_func_t that appends to the std::string `closure` (vector surfaces to memory).
cairo_status_t appendToString(void* closure, const unsigned char* data, unsigned int length);

// The legend drawn into cr, laid out (in cr's user space) as for an image of width × height
// pixels, exactly as rasterizeColorbar and colorbarSvg draw it. Throws as they do.
struct DrawnLegend {
  ColorbarLayout layout;
  std::vector<std::string> warnings;
};
DrawnLegend drawColorbar(cairo_t* cr, const ColorbarSpec& spec, const materials::Colormap& colormap,
                         double lo, double hi, int width, int height);

}  // namespace gt::annotate::detail
