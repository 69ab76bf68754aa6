// The memory a render will need, estimated before any of it is allocated: a render that would
// run out of memory hours in (or be killed by the kernel's OOM killer, losing everything) is
// refused at once, with what would fit instead.
//
// | part        | estimate                                                                 |
// |-------------|--------------------------------------------------------------------------|
// | data        | the frame's field and glyph set, already resident (exact)                |
// | bvh         | kBvhPeakBytesPerGlyph per glyph (twice with halos), per triangle, segment|
// | image       | tiled: the tile window; scanline: every strip the window reaches into    |
// | workers     | one tile of PixelResults per worker thread                               |
// | checkpoint  | its tile index, 12 bytes per tile                                        |
//
// The per-primitive constants are Embree's measured peak during the build (bench_glyphs,
// docs/performance.md) rounded up; bench_print checks the estimate against the peak RSS.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "tracer/pipeline.h"

namespace gt::tracer {

// Embree's peak while building, per primitive, rounded up from docs/performance.md (glyphs:
// 120 bytes per sphere at the peak, less the 28 of the glyph set itself).
inline constexpr std::size_t kBvhPeakBytesPerGlyph = 96;
inline constexpr std::size_t kBvhPeakBytesPerTriangle = 160;
inline constexpr std::size_t kBvhPeakBytesPerSegment = 160;
// A process's fixed cost beyond its data: code, libraries, TBB and Embree start-up, the legend.
inline constexpr std::size_t kBaseProcessBytes = std::size_t{96} << 20;

struct ImageLayout {
  int width = 0, height = 0, tileSize = 0;
  bool tiled = false;
  std::size_t filePixelBytes = 0;  // uncompressed bytes per pixel in the file
  std::size_t windowTiles = 0;     // the tile queue's window
  int threads = 1;
  bool checkpoint = true;
};

struct MemoryEstimate {
  std::size_t data = 0, bvh = 0, image = 0, workers = 0, checkpoint = 0, base = 0;
  std::size_t total() const { return data + bvh + image + workers + checkpoint + base; }
  // "2.1 GiB (data 1.2 GiB, BVH 640 MiB, image buffers 180 MiB, ...)"
  std::string describe() const;
};

MemoryEstimate estimateMemory(const frame::PreparedFrame& frame, const ImageLayout& layout);

// What the image buffers would be for this layout (the part a tiled file makes small).
std::size_t imageBufferBytes(const ImageLayout& layout);

// The memory this machine can give: MemAvailable from /proc/meminfo plus what this process
// already holds (the data is resident), or nullopt when it cannot tell.
std::optional<std::size_t> availableMemory();

// "12GiB", "512 MiB", "2.5G", "800M" or plain bytes; throws std::invalid_argument naming
// `what` and the allowed suffixes.
std::size_t parseByteSize(const std::string& text, const std::string& what);
std::string formatBytes(std::size_t bytes);

// Throws OutputError when the estimate exceeds `limit` (--max-memory) or what is available,
// saying what would fit: fewer glyphs, a tiled format, a smaller tile cache.
void checkMemory(const MemoryEstimate& estimate, const frame::PreparedFrame& frame,
                 const ImageLayout& layout, std::optional<std::size_t> limit);

}  // namespace gt::tracer
