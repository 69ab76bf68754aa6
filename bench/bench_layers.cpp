// bench_layers: the cost of a camera ray through L partially transparent glyphs
// (Integrator::shade's order-independent compositing, thesis §5.6) for L = 1, 2, 4, ..., 32.
//
//   bench_layers [--layers L] [--rays N] [--reps R] [--quick]
//
// Scene: a lattice of 8 × 8 × L spheres (spacing 1, radius 0.45, opacity 26/255 ≈ 0.1, flat
// colour: no AO, no light, so a layer costs its traversal and nothing else). Rays run along +z
// through the columns of the lattice, each at a random offset of up to 0.3 from its column's
// axis: every ray crosses exactly L spheres, and none of a neighbouring column. One thread.
//
// It prints the time per camera ray and the traversals (Embree intersect calls) per ray, and
// fails when a ray's colour differs from the closed form of L layers of one colour over the
// background, c·(1 − (1 − α)^L) + (1 − α)^L·bg, by more than float rounding, or when a ray
// traces other than L + 1 times (L hits, then the miss past the last layer).
// docs/performance.md ("Transparent layers") records the figures.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "scene/glyph_set.h"
#include "tracer/embree_scene.h"
#include "tracer/integrator.h"
#include "tracer/sampler.h"

namespace {

constexpr int kColumns = 8;             // the lattice is kColumns × kColumns × layers
constexpr float kRadius = 0.45f;        // spacing 1: neighbouring spheres do not touch
constexpr float kMaxOffset = 0.3f;      // a ray's distance from its column's axis, per axis
constexpr float kOpacity = 0.1f;        // packed as 26/255
constexpr double kTolerance = 1.0e-5;   // float compositing against the closed form in double
constexpr std::uint64_t kSeed = 12345;  // the rays' offsets

struct Options {
  int maxLayers = 32;
  int rays = 20000;
  int reps = 5;
};

struct Result {
  double nsPerRay = 0.0;
  double tracesPerRay = 0.0;
  double worstError = 0.0;
  bool tracesExact = true;
};

Result run(int layers, const Options& o) {
  gt::scene::GlyphSet glyphs;
  const glm::vec3 albedo(0.2f, 0.5f, 0.8f);
  const std::uint32_t color = gt::scene::packColor(albedo, kOpacity);
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < kColumns; ++j)
      for (int i = 0; i < kColumns; ++i)
        glyphs.push({static_cast<float>(i), static_cast<float>(j), static_cast<float>(k)},
                    {0.0f, 0.0f, 1.0f}, 1.0f, kRadius, color);
  gt::frame::GlyphGeometryParams params;
  params.shape = gt::scene::GlyphShape::Sphere;
  const gt::tracer::EmbreeScene scene(glyphs, params, 1);
  gt::frame::ShadingSettings shading;
  shading.flatGlyphs = true;
  shading.aoSamples = 0;
  shading.background = glm::vec3(1.0f);
  const gt::tracer::Sampler sampler(kSeed);
  const gt::tracer::Integrator integrator(scene, shading, sampler);

  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<float> offset(-kMaxOffset, kMaxOffset);
  std::uniform_int_distribution<int> column(0, kColumns - 1);
  std::vector<gt::geometry::Ray> rays;
  for (int r = 0; r < o.rays; ++r)
    rays.push_back({{static_cast<float>(column(rng)) + offset(rng),
                     static_cast<float>(column(rng)) + offset(rng), -1.0f},
                    {0.0f, 0.0f, 1.0f}});

  // The closed form, from the colour and opacity as the glyph stores them.
  const glm::vec3 c(gt::scene::unpackColor(color));
  const double alpha = gt::scene::opacityOf(color);
  const double t = std::pow(1.0 - alpha, layers);

  Result result;
  std::vector<double> seconds;
  std::uint64_t traces = 0;
  for (int rep = 0; rep < o.reps; ++rep) {
    traces = 0;
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t r = 0; r < rays.size(); ++r) {
      const gt::tracer::ShadedSample s = integrator.shade(rays[r], r, 0);
      traces += s.rays;
      result.tracesExact = result.tracesExact && s.rays == static_cast<std::uint32_t>(layers + 1);
      if (rep == 0) {
        for (int ch = 0; ch < 3; ++ch) {
          const double expected = c[ch] * (1.0 - t) + t * shading.background[ch];
          result.worstError = std::max(result.worstError, std::abs(s.rgba[ch] - expected));
        }
      }
    }
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(seconds.begin(), seconds.end());
  result.nsPerRay = seconds.front() / static_cast<double>(rays.size()) * 1.0e9;
  result.tracesPerRay = static_cast<double>(traces) / static_cast<double>(rays.size());
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> int {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_layers: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return std::atoi(argv[++i]);
    };
    if (a == "--layers")
      o.maxLayers = value();
    else if (a == "--rays")
      o.rays = value();
    else if (a == "--reps")
      o.reps = value();
    else if (a == "--quick") {
      o.rays = 2000;
      o.reps = 1;
    } else {
      std::fprintf(stderr, "usage: bench_layers [--layers L] [--rays N] [--reps R] [--quick]\n");
      return 2;
    }
  }
  if (o.maxLayers < 1 || o.maxLayers > gt::tracer::kMaxTransparentLayers - 1 || o.rays < 1 ||
      o.reps < 1) {
    std::fprintf(stderr, "bench_layers: --layers must be 1 to %d, --rays and --reps positive\n",
                 gt::tracer::kMaxTransparentLayers - 1);
    return 2;
  }
  std::printf("%d rays per case, best of %d, one thread\n", o.rays, o.reps);
  std::printf("%8s %14s %16s %14s\n", "layers", "ns / ray", "traces / ray", "max |error|");
  bool ok = true;
  for (int layers = 1; layers <= o.maxLayers; layers *= 2) {
    const Result r = run(layers, o);
    std::printf("%8d %14.0f %16.2f %14.2e\n", layers, r.nsPerRay, r.tracesPerRay, r.worstError);
    if (r.worstError > kTolerance || !r.tracesExact) {
      std::fprintf(stderr, "bench_layers: %d layers: %s\n", layers,
                   r.tracesExact ? "colour off the closed form" : "a ray traced other than L + 1");
      ok = false;
    }
    if (layers < o.maxLayers && layers * 2 > o.maxLayers) layers = o.maxLayers / 2;
  }
  return ok ? 0 : 1;
}
