// The tile scheduler: tiles run on oneTBB workers in any order; every pixel is a pure function
// of (scene, pixel, seed), so the image is bit-identical for any thread count and tile size.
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

class Renderer {
 public:
  Renderer(const Camera& camera, const Integrator& integrator, const PixelFilter& filter,
           const Sampler& sampler, const RenderSettings& settings);

  // `progress` is called after each tile, serialised (never concurrently). A set `cancel`
  // stops scheduling new tiles; tiles already running finish.
  RenderStats render(TileSink& sink,
                     const std::function<void(const RenderProgress&)>& progress = {},
                     const std::atomic<bool>* cancel = nullptr) const;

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
