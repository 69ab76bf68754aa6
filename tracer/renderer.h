// The tile scheduler: worker threads take tiles from a TileQueue in increasing order (dynamic
// scheduling, so a slow tile never holds up the others) and hand each finished tile to a sink.
// Every pixel is a pure function of (scene, pixel, seed), so the image is bit-identical for any
// thread count, tile size, tile order or process count.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>

#include <glm/vec2.hpp>

#include "tracer/camera.h"
#include "tracer/film.h"
#include "tracer/integrator.h"
#include "tracer/pixel_filter.h"
#include "tracer/tile_queue.h"

namespace gt::tracer {

struct RenderSettings {
  int width = 0;
  int height = 0;
  int samples = 1;
  int tileSize = 32;
  int threads = 0;  // 0 = all hardware threads
  // Debugging (pbrt's --pixel/--sample): render only this pixel, and only this one sample
  // when `onlySample` is set; every other pixel is left as background.
  std::optional<glm::ivec2> onlyPixel;
  std::optional<int> onlySample;
  // Depth, normal and id from a ray through each pixel centre: only EXR files keep them, and
  // without them a pixel costs one ray fewer.
  bool aovs = true;
};

struct RenderProgress {
  std::size_t tilesDone;
  std::size_t tilesTotal;
  std::uint64_t rays;
};

struct RenderStats {
  std::uint64_t rays = 0;
  double seconds = 0.0;
  bool cancelled = false;
};

// One render's plumbing beyond the pixels. `queue` decides which tile goes next (default: all of
// them in order, unbounded); `skip` returns true for a tile it has delivered itself (resuming
// from a checkpoint), which then is not rendered and not passed to the sink.
struct RenderJob {
  TileSink* sink = nullptr;
  TileQueue* queue = nullptr;
  std::function<bool(std::size_t tile)> skip;
  std::function<void(const RenderProgress&)> progress;
  const std::atomic<bool>* cancel = nullptr;
};

class Renderer {
 public:
  Renderer(const Camera& camera, const Integrator& integrator, const PixelFilter& filter,
           const Sampler& sampler, const RenderSettings& settings);

  // `progress` is called after each tile, serialised (never concurrently). A set `cancel`
  // stops scheduling new tiles; tiles already running finish.
  RenderStats render(TileSink& sink,
                     const std::function<void(const RenderProgress&)>& progress = {},
                     const std::atomic<bool>* cancel = nullptr) const;
  // The same with the job's queue and skip test. An exception from the sink or `skip` (a
  // failed write) stops every worker and is rethrown here, after they have all finished.
  RenderStats render(const RenderJob& job) const;

  // The tiles of this render, row-major; tile k of render() is tiles()[k].
  std::vector<TileRect> tiles() const;
  // Every pixel of one tile, as render() computes it.
  TileBuffer renderTile(const TileRect& rect, std::uint64_t* rays = nullptr) const;
  int workerCount() const;

  // One pixel, all samples (or just `onlySample`): what the tiles compute for it.
  PixelResult renderPixel(int x, int y, std::uint64_t* rays = nullptr,
                          std::optional<int> onlySample = std::nullopt) const;

 private:
  const Camera& camera_;
  const Integrator& integrator_;
  const PixelFilter& filter_;
  const Sampler& sampler_;
  RenderSettings settings_;
};

}  // namespace gt::tracer
