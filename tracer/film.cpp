#include "tracer/film.h"

#include <algorithm>
#include <limits>

namespace gt::tracer {

ImageFilm::ImageFilm(int width, int height)
    : width_(width),
      height_(height),
      pixels_(static_cast<std::size_t>(width) * height,
              PixelResult{glm::vec4(0.0f), std::numeric_limits<float>::infinity(), glm::vec3(0.0f),
                          1.0f, kBackgroundId}) {}

void ImageFilm::consume(const TileBuffer& tile) {
  // Tiles are disjoint, so concurrent calls write disjoint memory: no lock needed.
  for (int y = tile.rect.y0; y < tile.rect.y1; ++y) {
    const auto src =
        tile.pixels.begin() + static_cast<std::ptrdiff_t>(y - tile.rect.y0) * tile.rect.width();
    std::copy(src, src + tile.rect.width(),
              pixels_.begin() + static_cast<std::ptrdiff_t>(y) * width_ + tile.rect.x0);
  }
}

std::vector<TileRect> makeTiles(int width, int height, int tileSize) {
  std::vector<TileRect> tiles;
  for (int y = 0; y < height; y += tileSize) {
    for (int x = 0; x < width; x += tileSize) {
      tiles.push_back({x, y, std::min(x + tileSize, width), std::min(y + tileSize, height)});
    }
  }
  return tiles;
}

}  // namespace gt::tracer
