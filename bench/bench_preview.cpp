// bench_preview: frames per second of the GL preview (preview::PreviewRenderer) for every glyph
// shape, with SSAO off and on, on whatever GL the headless EGL context gets (Mesa's llvmpipe on
// a machine without a GPU), and the bytes each glyph takes on the GPU. docs/performance.md
// records the figures ("GL preview (llvmpipe)").
//
//   bench_preview [--width W] [--height H] [--glyphs N[,N...]] [--frames F]
//                 [--shape all|NAME[,NAME...]] [--ssao off,hemisphere[,thesis]] [--quick]
//
// | option   | default               | meaning                                                |
// |----------|-----------------------|--------------------------------------------------------|
// | --width  | 1920                  | frame width (pixels; supersample 1)                    |
// | --height | 1080                  | frame height                                           |
// | --glyphs | 100000,1000000        | glyph counts                                           |
// | --frames | 3                     | timed frames per configuration, after one untimed one |
// | --shape  | all                   | sphere, ellipsoid, comet, arrow, triglyph, square, twig |
// | --ssao   | off,hemisphere        | occlusion: none, or preview.ssao.method (or thesis)   |
// | --quick  |                       | 256x144, 8000 glyphs, 2 frames: a CI-sized run         |
//
// Scene: bench_glyphs's (bench/bench_glyphs.cpp): N glyphs on the first N points of an n³
// lattice (spacing 1) jittered by up to ±0.25 per axis, size 0.5 · magnitude with the magnitude
// uniform in [0.5, 1], directions uniform on the sphere, a colour ramp over the magnitude;
// dipole texture, the shapes' default parameters, a 40° perspective camera outside a corner of
// the cube looking at its centre. SSAO on: lighting.ao.samples = 16, ao.distance = 2 (4 glyph
// sizes, as bench_glyphs's AO rays), preview.ssao's defaults for the method.
//
// What is timed: PreviewRenderer::render (glyph pass, SSAO when on, composite) between two
// glFinish calls, at supersample 1; one untimed frame first (llvmpipe compiles each shader
// variant at its first draw). Uploading the glyphs (setFrame) is timed once per configuration
// and reported apart; reading the image back is not timed. fps = 1 / frame seconds, best and
// median of the F frames. Fragments / pixel: the fragment shader invocations of the untimed
// frame (GL_ARB_pipeline_statistics_query, as the driver counts them; every pass, the
// full-screen ones included) over the frame's pixels; "n/a" where the GL has no such query.
//
// Bytes per glyph: the instance record each glyph takes in the GL buffer (preview/glyph_buffer.h);
// the framebuffers (a fixed cost per pixel, not per glyph) are listed apart.
//
// The run fails (exit 3) when a frame draws no glyph, when two renders of the same frame differ
// in any pixel, or when a glyph takes more than 32 bytes on the GPU; so --quick is a test as
// well as a timing.
#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "preview/gl_context.h"
#include "preview/preview_renderer.h"
#include "scene/glyph_set.h"
#include "scene/scene.h"
#include "tracer/pipeline.h"

namespace {

using gt::scene::GlyphShape;
using Clock = std::chrono::steady_clock;

constexpr float kSpacing = 1.0f;
constexpr float kGlyphSize = 0.5f * kSpacing;
constexpr float kJitter = 0.25f * kSpacing;
constexpr double kFovDegrees = 40.0;
constexpr double kAoDistance = 4.0 * kGlyphSize;
constexpr int kAoSamples = 16;
constexpr std::uint64_t kSeed = 20240601;  // bench_glyphs's
constexpr std::size_t kMaxBytesPerGlyph = 32;

struct ShapeInfo {
  GlyphShape shape;
  const char* name;
};
constexpr ShapeInfo kShapes[] = {
    {GlyphShape::Sphere, "sphere"},     {GlyphShape::Ellipsoid, "ellipsoid"},
    {GlyphShape::Comet, "comet"},       {GlyphShape::Arrow, "arrow"},
    {GlyphShape::Triglyph, "triglyph"}, {GlyphShape::Square, "square"},
    {GlyphShape::Twig, "twig"},
};

enum class Occlusion { Off, Hemisphere, Thesis };
const char* occlusionName(Occlusion o) {
  return o == Occlusion::Off ? "off" : (o == Occlusion::Hemisphere ? "hemisphere" : "thesis");
}

struct Options {
  int width = 1920, height = 1080;
  std::vector<std::size_t> glyphs{100000, 1000000};
  int frames = 3;
  std::vector<ShapeInfo> shapes{std::begin(kShapes), std::end(kShapes)};
  std::vector<Occlusion> occlusion{Occlusion::Off, Occlusion::Hemisphere};
  bool quick = false;
};

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    if (comma > start) out.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "bench_preview: %s\n"
               "usage: bench_preview [--width W] [--height H] [--glyphs N[,N...]] [--frames F]\n"
               "                     [--shape all|NAME[,NAME...]] [--ssao off,hemisphere,thesis]\n"
               "                     [--quick]\n",
               why);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  bool sized = false, counted = false, framed = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    if (a == "--width") {
      o.width = std::stoi(value());
      sized = true;
    } else if (a == "--height") {
      o.height = std::stoi(value());
      sized = true;
    } else if (a == "--glyphs") {
      o.glyphs.clear();
      for (const std::string& n : splitList(value())) o.glyphs.push_back(std::stoull(n));
      counted = true;
    } else if (a == "--frames") {
      o.frames = std::stoi(value());
      framed = true;
    } else if (a == "--shape") {
      const std::string v = value();
      if (v != "all") {
        o.shapes.clear();
        for (const std::string& name : splitList(v)) {
          const auto* it = std::find_if(std::begin(kShapes), std::end(kShapes),
                                        [&](const ShapeInfo& s) { return name == s.name; });
          if (it == std::end(kShapes)) usage(("unknown shape " + name).c_str());
          o.shapes.push_back(*it);
        }
      }
    } else if (a == "--ssao") {
      o.occlusion.clear();
      for (const std::string& name : splitList(value())) {
        if (name == "off") {
          o.occlusion.push_back(Occlusion::Off);
        } else if (name == "hemisphere" || name == "on") {
          o.occlusion.push_back(Occlusion::Hemisphere);
        } else if (name == "thesis") {
          o.occlusion.push_back(Occlusion::Thesis);
        } else {
          usage(("unknown --ssao value " + name).c_str());
        }
      }
    } else if (a == "--quick") {
      o.quick = true;
    } else if (a == "--help" || a == "-h") {
      usage("the options");
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  if (o.quick) {
    if (!sized) o.width = 256, o.height = 144;
    if (!counted) o.glyphs = {8000};
    if (!framed) o.frames = 2;
  }
  if (o.width < 1 || o.height < 1 || o.frames < 1 || o.glyphs.empty() || o.shapes.empty() ||
      o.occlusion.empty())
    usage("sizes, counts and frames must be positive, and the lists not empty");
  return o;
}

int latticeSide(std::size_t n) {
  int side = static_cast<int>(std::cbrt(static_cast<double>(n)));
  while (static_cast<std::size_t>(side) * side * side < n) ++side;
  return side;
}

// bench_glyphs's makeGlyphs, with a colour ramp over the magnitude.
gt::scene::GlyphSet makeGlyphs(std::size_t n) {
  const int side = latticeSide(n);
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<float> jitter(-kJitter, kJitter);
  std::uniform_real_distribution<float> magnitude(0.5f, 1.0f);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  gt::scene::GlyphSet g;
  g.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = static_cast<int>(i % side);
    const auto y = static_cast<int>((i / side) % side);
    const auto z = static_cast<int>(i / (static_cast<std::size_t>(side) * side));
    const glm::vec3 c((static_cast<float>(x) + 0.5f) * kSpacing + jitter(rng),
                      (static_cast<float>(y) + 0.5f) * kSpacing + jitter(rng),
                      (static_cast<float>(z) + 0.5f) * kSpacing + jitter(rng));
    glm::vec3 d;
    do {
      d = glm::vec3(unit(rng), unit(rng), unit(rng));
    } while (glm::dot(d, d) > 1.0f || glm::dot(d, d) < 1e-6f);
    const float m = magnitude(rng);
    const float t = 2.0f * (m - 0.5f);  // 0 … 1
    const glm::vec3 colour(0.2f + 0.7f * t, 0.3f + 0.4f * (1.0f - t), 0.9f - 0.7f * t);
    g.push(c, glm::normalize(d), m, kGlyphSize * m, gt::scene::packColor(colour, 1.0f));
  }
  return g;
}

// The resolved scene of the benchmark: what PreviewRenderer reads of it.
gt::scene::Scene makeScene(GlyphShape shape, std::size_t n, Occlusion occlusion, const Options& o) {
  gt::scene::Scene s;
  const double side = static_cast<double>(latticeSide(n)) * kSpacing;
  const glm::dvec3 centre(0.5 * side);
  s.camera.projection = gt::scene::Projection::Perspective;
  s.camera.position = centre + glm::dvec3(1.2, -1.6, 0.9) * (0.9 * side);
  s.camera.lookAt = centre;
  s.camera.up = {0.0, 0.0, 1.0};
  s.camera.fov = kFovDegrees;
  s.glyphs.shape = shape;
  s.glyphs.texture = gt::scene::Texture::Dipole;
  s.glyphs.size = kGlyphSize;
  s.glyphs.twig.lengthScale = 2.0 * kGlyphSize;  // 2 · size / magnitude_max (1)
  s.output.width = o.width;
  s.output.height = o.height;
  s.lighting.ao.samples = occlusion == Occlusion::Off ? 0 : kAoSamples;
  s.lighting.ao.distance = kAoDistance;
  s.preview.ssao.enabled = occlusion != Occlusion::Off;
  s.preview.ssao.method = occlusion == Occlusion::Thesis ? gt::scene::SsaoMethod::Thesis
                                                         : gt::scene::SsaoMethod::Hemisphere;
  return s;
}

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Stat {
  double best = 0.0, median = 0.0;
};
// Of times: best = smallest; the median of an even count is the upper middle value.
Stat summarise(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v.front(), v[v.size() / 2]};
}

bool sameImage(const gt::preview::PreviewImage& a, const gt::preview::PreviewImage& b) {
  return a.rgba.size() == b.rgba.size() &&
         std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(glm::vec4)) == 0 &&
         std::memcmp(a.visibility.data(), b.visibility.data(),
                     a.visibility.size() * sizeof(float)) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  int failures = 0;
  try {
    gt::preview::HeadlessContext gl;
    gt::preview::PreviewRenderer renderer;
    std::printf("GL: %s\n", gl.description().c_str());
    std::printf(
        "frame %dx%d, supersample 1, %d timed frames after 1 untimed; dipole texture; "
        "SSAO: %d samples, distance %.1f\n",
        o.width, o.height, o.frames, kAoSamples, kAoDistance);
    const std::size_t bytesPerGlyph = renderer.gpuBytesPerGlyph();
    // The glyph pass's and composite's targets (preview_renderer.cpp: ambient and direct
    // RGBA16F, normal + depth RGBA32F, depth 32F, visibility R16F, final RGBA32F).
    constexpr std::size_t kTargetBytesPerPixel = 8 + 8 + 16 + 4 + 2 + 16;
    std::printf(
        "GPU bytes per glyph: %zu (instance record); framebuffers: %zu bytes per pixel, "
        "%.1f MB at %dx%d, SSAO's own targets not counted\n",
        bytesPerGlyph, kTargetBytesPerPixel,
        static_cast<double>(kTargetBytesPerPixel) * o.width * o.height / 1e6, o.width, o.height);
    if (bytesPerGlyph > kMaxBytesPerGlyph) {
      std::fprintf(stderr, "FAIL: %zu bytes per glyph on the GPU (at most %zu)\n", bytesPerGlyph,
                   kMaxBytesPerGlyph);
      ++failures;
    }
    const bool countsFragments = epoxy_has_gl_extension("GL_ARB_pipeline_statistics_query");
    std::printf(
        "\n| shape | glyphs | SSAO | best fps | median fps | best ms | median ms | "
        "upload ms | covered | fragments / pixel |\n");
    std::printf("| --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
    for (const std::size_t n : o.glyphs) {
      gt::frame::PreparedFrame frame;
      frame.glyphs = makeGlyphs(n);
      for (const ShapeInfo& shape : o.shapes) {
        for (const Occlusion occlusion : o.occlusion) {
          frame.resolved = makeScene(shape.shape, n, occlusion, o);
          glFinish();
          Clock::time_point start = Clock::now();
          renderer.setFrame(frame);
          glFinish();
          const double upload = secondsSince(start);
          // The untimed frame, read back: what every timed frame draws; with the fragment
          // shader invocations it took, where the GL counts them.
          unsigned query = 0;
          if (countsFragments) {
            glGenQueries(1, &query);
            glBeginQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB, query);
          }
          renderer.render(frame.resolved, o.width, o.height, 1);
          GLuint64 fragments = 0;
          if (countsFragments) {
            glEndQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB);
            glGetQueryObjectui64v(query, GL_QUERY_RESULT, &fragments);
            glDeleteQueries(1, &query);
          }
          const gt::preview::PreviewImage first = renderer.read();
          std::vector<double> times;
          for (int f = 0; f < o.frames; ++f) {
            glFinish();
            start = Clock::now();
            renderer.render(frame.resolved, o.width, o.height, 1);
            glFinish();
            times.push_back(secondsSince(start));
          }
          const gt::preview::PreviewImage last = renderer.read();
          const auto covered = std::count_if(first.depth.begin(), first.depth.end(),
                                             [](float d) { return std::isfinite(d); });
          const double coverage = static_cast<double>(covered) / first.depth.size();
          const Stat t = summarise(times);
          char perPixel[32] = "n/a";
          if (countsFragments)
            std::snprintf(perPixel, sizeof perPixel, "%.1f",
                          static_cast<double>(fragments) / static_cast<double>(first.depth.size()));
          std::printf("| %s | %zu | %s | %.3f | %.3f | %.0f | %.0f | %.1f | %.0f%% | %s |\n",
                      shape.name, n, occlusionName(occlusion), 1.0 / t.best, 1.0 / t.median,
                      1e3 * t.best, 1e3 * t.median, 1e3 * upload, 100.0 * coverage, perPixel);
          std::fflush(stdout);
          if (covered == 0) {
            std::fprintf(stderr, "FAIL: %s, %zu glyphs, SSAO %s: no glyph drawn\n", shape.name, n,
                         occlusionName(occlusion));
            ++failures;
          }
          if (!sameImage(first, last)) {
            std::fprintf(stderr, "FAIL: %s, %zu glyphs, SSAO %s: two renders of one frame differ\n",
                         shape.name, n, occlusionName(occlusion));
            ++failures;
          }
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_preview: %s\n", e.what());
    return 1;
  }
  if (failures > 0) {
    std::fprintf(stderr, "bench_preview: %d check(s) failed\n", failures);
    return 3;
  }
  return 0;
}
