// The film: what a render produces, tile by tile.
//
// The renderer hands each finished tile to a TileSink. Tiles are disjoint and each pixel is
// final when its tile is (no splatting across tile borders), so a sink may write a tile to disk
// at once and forget it: the image-sized ImageFilm here is one sink, and the streaming sinks for
// wall-size prints are others.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace gt::tracer {

struct TileRect {
  int x0, y0, x1, y1;  // half-open pixel rectangle
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  int area() const { return width() * height(); }
};

// Per-pixel results: the filtered colour and the AOVs that EXR carries.
struct PixelResult {
  glm::vec4 rgba;    // linear, premultiplied
  float depth;       // distance along the viewing axis to the centre ray's hit; +inf if none
  glm::vec3 normal;  // at the centre ray's hit; 0 for background
  float ao;          // filtered AO visibility, 1 = unoccluded
  std::uint32_t id;  // glyph index at the centre ray, contextObjectId(k), or kBackgroundId
};

inline constexpr std::uint32_t kBackgroundId = 0xffffffffu;  // -1 as a signed 32-bit integer
// Context object k (frame/context.h) counts down from just below the background: −2 − k as a
// signed integer, far from any glyph index.
constexpr std::uint32_t contextObjectId(std::uint32_t object) {
  return kBackgroundId - 1 - object;
}

struct TileBuffer {
  TileRect rect;
  std::vector<PixelResult> pixels;  // row-major within the tile
  const PixelResult& at(int x, int y) const {
    return pixels[static_cast<std::size_t>(y - rect.y0) * rect.width() + (x - rect.x0)];
  }
};

class TileSink {
 public:
  virtual ~TileSink() = default;
  // Called from worker threads, once per tile, in no particular order.
  virtual void consume(const TileBuffer& tile) = 0;
};

// Keeps the whole image in memory.
class ImageFilm final : public TileSink {
 public:
  ImageFilm(int width, int height);
  void consume(const TileBuffer& tile) override;

  int width() const { return width_; }
  int height() const { return height_; }
  const PixelResult& at(int x, int y) const {
    return pixels_[static_cast<std::size_t>(y) * width_ + x];
  }

 private:
  int width_, height_;
  std::vector<PixelResult> pixels_;
};

// The tiles of a width × height image, row-major.
std::vector<TileRect> makeTiles(int width, int height, int tileSize);

}  // namespace gt::tracer
