#include "tracer/renderer.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <mutex>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "tracer/parallel.h"

namespace gt::tracer {

Renderer::Renderer(const Camera& camera, const Integrator& integrator, const PixelFilter& filter,
                   const Sampler& sampler, const RenderSettings& settings)
    : camera_(camera),
      integrator_(integrator),
      filter_(filter),
      sampler_(sampler),
      settings_(settings) {}

PixelResult Renderer::renderPixel(int x, int y, std::uint64_t* rays,
                                  std::optional<int> onlySample) const {
  const auto pixel =
      static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(settings_.width) + x;
  const glm::vec2 centre(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
  std::uint64_t traced = 0;

  // Accumulate in double, always in sample order: the sum is the same whichever thread runs it.
  glm::dvec4 colorSum(0.0);
  double aoSum = 0.0;
  double weightSum = 0.0;
  const int first = onlySample.value_or(0);
  const int last = onlySample ? *onlySample + 1 : settings_.samples;
  for (int s = first; s < last; ++s) {
    const auto index = static_cast<std::uint32_t>(s);
    const PixelFilter::Sample fs =
        filter_.sample(sampler_.get2D(pixel, index, SampleDimension::PixelFilter));
    const ShadedSample shaded =
        integrator_.shade(camera_.generateRay(centre + fs.offset), pixel, index);
    colorSum += static_cast<double>(fs.weight) * glm::dvec4(shaded.rgba);
    aoSum += static_cast<double>(fs.weight) * shaded.aoVisibility;
    weightSum += fs.weight;
    traced += shaded.rays;
  }

  PixelResult result{};
  if (weightSum != 0.0) {
    // Negative-lobed filters can overshoot; colour and coverage stay in range.
    result.rgba = glm::clamp(glm::vec4(colorSum / weightSum), glm::vec4(0.0f), glm::vec4(1.0e30f));
    result.rgba.a = std::min(result.rgba.a, 1.0f);
    result.ao = std::clamp(static_cast<float>(aoSum / weightSum), 0.0f, 1.0f);
  } else {
    result.rgba = glm::vec4(0.0f);
    result.ao = 1.0f;
  }

  // AOVs come from the ray through the pixel centre: an id or a depth cannot be averaged.
  const geometry::Ray centreRay = camera_.generateRay(centre);
  std::optional<TraceHit> hit;
  if (settings_.aovs) {
    hit = integrator_.sceneHit(centreRay);
    ++traced;
  }
  if (hit) {
    const glm::vec3 p = centreRay.origin + hit->t * centreRay.direction;
    result.depth = camera_.depth(p);
    result.normal = glm::dot(hit->normal, centreRay.direction) > 0.0f ? -hit->normal : hit->normal;
    result.id = hit->object == kNoObject ? hit->glyph : contextObjectId(hit->object);
  } else {
    result.depth = std::numeric_limits<float>::infinity();
    result.normal = glm::vec3(0.0f);
    result.id = kBackgroundId;
  }
  if (rays != nullptr) *rays += traced;
  return result;
}

std::vector<TileRect> Renderer::tiles() const {
  return makeTiles(settings_.width, settings_.height, settings_.tileSize);
}

int Renderer::workerCount() const {
  return resolveThreads(settings_.threads);
}

TileBuffer Renderer::renderTile(const TileRect& rect, std::uint64_t* rays) const {
  TileBuffer buffer{rect, {}};
  buffer.pixels.resize(static_cast<std::size_t>(rect.area()));
  for (int y = rect.y0; y < rect.y1; ++y) {
    for (int x = rect.x0; x < rect.x1; ++x) {
      PixelResult& out =
          buffer.pixels[static_cast<std::size_t>(y - rect.y0) * rect.width() + (x - rect.x0)];
      if (settings_.onlyPixel && *settings_.onlyPixel != glm::ivec2(x, y)) {
        out = PixelResult{glm::vec4(0.0f), std::numeric_limits<float>::infinity(), glm::vec3(0.0f),
                          1.0f, kBackgroundId};
        continue;
      }
      out = renderPixel(x, y, rays, settings_.onlySample);
    }
  }
  return buffer;
}

RenderStats Renderer::render(TileSink& sink,
                             const std::function<void(const RenderProgress&)>& progress,
                             const std::atomic<bool>* cancel) const {
  RenderJob job;
  job.sink = &sink;
  job.progress = progress;
  job.cancel = cancel;
  return render(job);
}

RenderStats Renderer::render(const RenderJob& job) const {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<TileRect> rects = tiles();
  TileQueue ownQueue(rects.size());
  TileQueue& queue = job.queue != nullptr ? *job.queue : ownQueue;
  std::atomic<std::uint64_t> totalRays{0};
  std::atomic<std::size_t> tilesDone{0};
  std::atomic<bool> stopped{false};
  std::mutex progressMutex;

  // One iteration per tile, each taking the queue's next tile: the queue, not the loop, decides
  // the order and holds the window. A failure closes the queue, so that no iteration stays
  // blocked in it, and parallelFor rethrows it once the running tiles are done.
  parallelFor(rects.size(), workerCount(), [&](std::size_t) {
    try {
      if (job.cancel != nullptr && job.cancel->load(std::memory_order_relaxed)) {
        stopped = true;
        queue.close();
        return;
      }
      const std::optional<std::size_t> t = queue.next();
      if (!t) return;
      std::uint64_t rays = 0;
      if (!job.skip || !job.skip(*t)) job.sink->consume(renderTile(rects[*t], &rays));
      totalRays += rays;
      const std::size_t done = ++tilesDone;
      if (job.progress) {
        std::lock_guard lock(progressMutex);
        job.progress({done, rects.size(), totalRays.load()});
      }
    } catch (...) {
      queue.close();
      throw;
    }
  });

  RenderStats stats;
  stats.rays = totalRays.load();
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats.cancelled = stopped.load() || (job.cancel != nullptr && job.cancel->load());
  return stats;
}

}  // namespace gt::tracer
