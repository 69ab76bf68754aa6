#include "tracer/colorbar.h"

#include <algorithm>
#include <vector>

namespace gt::tracer {
namespace {

TileRect overlap(const annotate::PixelRect& a, const TileRect& b) {
  TileRect r{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1),
             std::min(a.y1, b.y1)};
  if (r.x1 < r.x0) r.x1 = r.x0;
  if (r.y1 < r.y0) r.y1 = r.y0;
  return r;
}

// "Over" rgba (row-major over rect) onto the part of `tile` it covers.
void composite(const annotate::PixelRect& rect, const std::vector<glm::vec4>& rgba,
               TileBuffer& tile) {
  const TileRect r = overlap(rect, tile.rect);
  for (int y = r.y0; y < r.y1; ++y) {
    for (int x = r.x0; x < r.x1; ++x) {
      const glm::vec4& src =
          rgba[static_cast<std::size_t>(y - rect.y0) * rect.width() + (x - rect.x0)];
      // Untouched legend pixels leave the image bit-identical (not merely equal in value).
      if (src == glm::vec4(0.0f)) continue;
      PixelResult& dst =
          tile.pixels[static_cast<std::size_t>(y - tile.rect.y0) * tile.rect.width() +
                      (x - tile.rect.x0)];
      dst.rgba = src + dst.rgba * (1.0f - src.a);
    }
  }
}

}  // namespace

void compositeColorbar(const annotate::ColorbarRaster& raster, TileBuffer& tile) {
  composite(raster.rect, raster.rgba, tile);
}

void compositeOverlay(const annotate::OverlayRaster& raster, TileBuffer& tile) {
  composite(raster.rect, raster.rgba, tile);
}

void OverlaySink::consume(const TileBuffer& tile) {
  const bool touched = std::ranges::any_of(rasters_, [&](const annotate::OverlayRaster& r) {
    return overlap(r.rect, tile.rect).area() > 0;
  });
  if (!touched) {
    next_.consume(tile);
    return;
  }
  TileBuffer copy = tile;
  for (const annotate::OverlayRaster& r : rasters_) compositeOverlay(r, copy);
  next_.consume(copy);
}

std::vector<std::string> drawColorbar(ImageFilm& film, const annotate::ColorbarSpec& spec,
                                      const materials::Colormap& colormap, double lo, double hi) {
  if (!spec.enabled) return {};
  const annotate::ColorbarRaster raster =
      annotate::rasterizeColorbar(spec, colormap, lo, hi, film.width(), film.height());
  if (raster.empty()) return raster.warnings;
  // ImageFilm is written through consume() only, so the legend goes in as one more tile.
  const annotate::PixelRect& rect = raster.rect;
  TileBuffer tile{{rect.x0, rect.y0, rect.x1, rect.y1}, {}};
  tile.pixels.reserve(static_cast<std::size_t>(rect.area()));
  for (int y = rect.y0; y < rect.y1; ++y)
    for (int x = rect.x0; x < rect.x1; ++x) tile.pixels.push_back(film.at(x, y));
  compositeColorbar(raster, tile);
  film.consume(tile);
  return raster.warnings;
}

void ColorbarSink::consume(const TileBuffer& tile) {
  if (overlap(raster_.rect, tile.rect).area() <= 0) {
    next_.consume(tile);
    return;
  }
  TileBuffer copy = tile;
  compositeColorbar(raster_, copy);
  next_.consume(copy);
}

}  // namespace gt::tracer
