#include "annotate/drawing.h"

#include <glib.h>

#include "materials/colormap.h"

namespace gt::annotate::detail {

std::string drawnLabel(const std::string& label) {
  std::string out;
  for (char c : label) {
    if (c == '-') {
      out += "\xE2\x88\x92";  // U+2212
    } else {
      out += c;
    }
  }
  return out;
}

const std::vector<float>& linearPremultiplied() {
  static const std::vector<float> table = [] {
    std::vector<float> t(256 * 256, 0.0f);
    for (int a = 1; a < 256; ++a) {
      const float alpha = static_cast<float>(a) / 255.0f;
      for (int c = 0; c <= a; ++c)
        t[a * 256 + c] =
            materials::srgbToLinear(static_cast<float>(c) / static_cast<float>(a)) * alpha;
    }
    return t;
  }();
  return table;
}

void checkCairo(cairo_status_t status, const char* prefix, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw ColorbarError(std::string(prefix) + ": " + what + ": " + cairo_status_to_string(status));
}

std::string xmlEscaped(const std::string& text) {
  gchar* e = g_markup_escape_text(text.c_str(), static_cast<gssize>(text.size()));
  std::string out(e);
  g_free(e);
  return out;
}

cairo_status_t appendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace gt::annotate::detail
