// Cairo helpers shared by the colour legend (colorbar.cpp), the overlays (overlay.cpp) and the
// report page (report_page.cpp).
// Internal to annotate/.
#pragma once

#include <cairo.h>

#include <string>
#include <vector>

#include "annotate/colorbar.h"

namespace gt::annotate::detail {

// A tick label as drawn: every '-' is arithmetic, so it becomes the minus sign U+2212
// (annotate/ticks.h keeps ASCII for machine-readable strings).
std::string drawnLabel(const std::string& label);

// linearPremultiplied()[a * 256 + c]: the linear, premultiplied value of an 8-bit premultiplied
// sRGB channel c under alpha a (c <= a), for converting Cairo's ARGB32 pixels.
const std::vector<float>& linearPremultiplied();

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
