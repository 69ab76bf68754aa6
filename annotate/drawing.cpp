#include "annotate/drawing.h"

#include <glib.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>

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

PixelRect intersect(const PixelRect& a, const PixelRect& b) {
  PixelRect r{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1),
              std::min(a.y1, b.y1)};
  if (r.x1 < r.x0) r.x1 = r.x0;
  if (r.y1 < r.y0) r.y1 = r.y0;
  return r;
}

std::vector<glm::vec4> rasterizeDrawing(const PixelRect& rect,
                                        const std::function<void(cairo_t*)>& draw,
                                        const char* prefix, const char* what) {
  std::vector<glm::vec4> rgba(static_cast<std::size_t>(std::max(rect.area(), 0)), glm::vec4(0.0f));
  const std::vector<float>& toLinear = linearPremultiplied();
  for (int ty = rect.y0; ty < rect.y1; ty += kDrawTile) {
    for (int tx = rect.x0; tx < rect.x1; tx += kDrawTile) {
      const PixelRect tile{tx, ty, std::min(tx + kDrawTile, rect.x1),
                           std::min(ty + kDrawTile, rect.y1)};
      cairo_surface_t* surface =
          cairo_image_surface_create(CAIRO_FORMAT_ARGB32, tile.width(), tile.height());
      cairo_t* cr = cairo_create(surface);
      cairo_translate(cr, -tile.x0, -tile.y0);
      try {
        draw(cr);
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
        checkCairo(status, prefix, what);
      }
      const unsigned char* data = cairo_image_surface_get_data(surface);
      const int stride = cairo_image_surface_get_stride(surface);
      for (int y = tile.y0; y < tile.y1; ++y) {
        const auto* row = reinterpret_cast<const std::uint32_t*>(
            data + static_cast<std::ptrdiff_t>(y - tile.y0) * stride);
        glm::vec4* out = &rgba[static_cast<std::size_t>(y - rect.y0) * rect.width()];
        std::uint32_t last = 0;  // most of a poster's legend is one colour: convert it once
        glm::vec4 lastLinear(0.0f);
        for (int x = tile.x0; x < tile.x1; ++x) {
          // ARGB32: premultiplied sRGB, alpha in the top byte, native-endian words. Alpha 0
          // stays transparent black, which compositing skips.
          const std::uint32_t p = row[x - tile.x0];
          if (p != last) {
            const unsigned a = p >> 24;
            const float* lut = &toLinear[a * 256];
            last = p;
            lastLinear = {lut[(p >> 16) & 0xFF], lut[(p >> 8) & 0xFF], lut[p & 0xFF],
                          static_cast<float>(a) / 255.0f};
          }
          out[x - rect.x0] = lastLinear;
        }
      }
      cairo_surface_destroy(surface);
    }
  }
  return rgba;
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
