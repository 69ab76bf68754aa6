// bench_glyphs: BVH build time, memory per glyph and ray throughput of the glyph path
// (EmbreeScene: one RTC_GEOMETRY_TYPE_USER geometry) for every glyph shape the adapter builds;
// spheres against Embree's built-in sphere primitive (RTC_GEOMETRY_TYPE_SPHERE_POINT) on the
// same glyphs and the same rays, every other shape against the glyph path's spheres on the same
// field (same centres, sizes and directions); and, with --tachyon DIR,
// a full-Renderer image plus a Tachyon scene file of the same spheres, camera and AO settings
// (bench/compare_tachyon.sh times both). docs/performance.md records the figures.
//
//   bench_glyphs [--glyphs N] [--width W] [--height H] [--ao-samples S] [--threads T]
//                [--reps R] [--quick] [--no-builtin] [--shape all|both|NAME[,NAME...]]
//   bench_glyphs --tachyon DIR [--glyphs N] [--width W] [--height H] [--ao-samples S]
//                [--threads T] [--reps R] [--ao-distance D|inf] [--no-dat]
//
// Scene: N glyphs on the first N points of an n³ lattice (n = ceil(cbrt N), spacing 1), each
// jittered by up to ±0.25 per axis, glyph size (radius of a sphere, major radius of an
// ellipsoid, half-length of comets, arrows and triglyphs, half-width of a square; a twig is
// magnitude long, radius 0.05 size) uniform in [0.25, 0.5]
// (glyph size 0.5 · spacing, scaled by a magnitude in [0.5, 1]), direction uniform on the sphere.
// Every shape is built on these same glyphs with GlyphGeometryParams' defaults; squares face the
// benchmark's eye with edges along its up vector, as geometryParamsFor sets them for a
// perspective camera. Neighbours touch or overlap, as in a dense glyph volume. Pinhole camera,
// 40° vertical field of view, looking at the centre of the cube from outside a corner.
//
// Ray test: one primary ray per pixel centre; for every hit of the glyph path, S AO rays
// (cosine-weighted hemisphere around the normal, directions from the Sampler exactly as
// Integrator::ambientVisibility draws them), up to 4 · glyph size. The rays are generated once and
// stored, so timings cover tracing only (and, as in the integrator, one EmbreeScene::spawnAt per
// hit for its S rays), and the glyph path and the built-in spheres trace the very same rays.
// The glyph path skips its own glyph (the spawn point's, tnear 0); the built-in
// spheres cannot skip a primitive without a filter callback, so their AO rays start at
// tnear = 1e-3 (world units; radii are 0.25..0.5) instead.
//
// Shapes against spheres: every shape traces its own primary hits' AO rays; the glyph path's
// spheres trace theirs (from the sphere primary hits of the same pixels), and the runs of the two
// alternate. Their ray sets differ, so the ratio is one of rays per second, not of times. The
// AO target is 0.6 × the spheres' rate.
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <time.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include "geometry/frame.h"
#include "scene/glyph_set.h"
#include "scene/scene.h"
#include "tracer/camera.h"
#include "tracer/embree_scene.h"
#include "tracer/film.h"
#include "tracer/image_output.h"
#include "tracer/integrator.h"
#include "tracer/pixel_filter.h"
#include "tracer/renderer.h"
#include "tracer/sampler.h"

namespace {

// The glyphs' grey in the Tachyon comparison, linear, in both renderers' scenes.
constexpr double kTachyonGrey = 0.8;

using gt::geometry::Ray;
using gt::scene::GlyphSet;
using gt::scene::GlyphShape;
using Clock = std::chrono::steady_clock;

constexpr float kSpacing = 1.0f;
constexpr float kGlyphSize = 0.5f * kSpacing;  // glyphs.size default: 0.5 · grid spacing
constexpr float kJitter = 0.25f * kSpacing;
constexpr float kFovDegrees = 40.0f;
constexpr float kBuiltinAoTnear = 1e-3f;
constexpr std::uint64_t kSeed = 20240601;
constexpr double kAoTargetVsSpheres = 0.6;

struct ShapeInfo {
  GlyphShape shape;
  const char* name;
};

// Every shape EmbreeScene builds (the switch in tracer/embree_scene.cpp), in enum order. The
// first is the reference the others are compared with.
constexpr ShapeInfo kShapes[] = {
    {GlyphShape::Sphere, "sphere"},     {GlyphShape::Ellipsoid, "ellipsoid"},
    {GlyphShape::Comet, "comet"},       {GlyphShape::Arrow, "arrow"},
    {GlyphShape::Triglyph, "triglyph"}, {GlyphShape::Square, "square"},
    {GlyphShape::Twig, "twig"},
};

// Every shape is the one user geometry (twigs too: capsules since 2026-12-13, Embree round
// linear curves before).
std::string glyphLabel(const std::string& name) {
  return name + ", glyph (user)";
}

const char* shapeName(GlyphShape shape) {
  for (const ShapeInfo& s : kShapes) {
    if (s.shape == shape) return s.name;
  }
  return "?";
}

struct Options {
  std::size_t glyphs = 1000000;
  int width = 960;
  int height = 540;
  int aoSamples = 16;
  int threads = 0;  // 0: hardware threads
  int reps = 3;
  bool quick = false;
  bool builtin = true;
  std::vector<GlyphShape> shapes;  // in kShapes order; default: all of them
  std::string tachyonDir;          // non-empty: comparison mode
  bool writeDat = true;            // --no-dat: keep DIR/scene.dat from an earlier run
  float aoDistance = -1.0f;        // < 0: 4 · glyph size
  float aoError = 0.0f;            // --tachyon: adaptive AO's target error (0: fixed)
  int aoMinSamples = gt::scene::AmbientOcclusionSettings{}.minSamples;
};

// Prints the usage (to stderr with `message` and exit status 2, or to stdout for --help).
[[noreturn]] void usage(const char* message) {
  std::FILE* out = message != nullptr ? stderr : stdout;
  if (message != nullptr) std::fprintf(out, "bench_glyphs: %s\n", message);
  std::fprintf(out,
               "usage: bench_glyphs [options]              build, memory and ray benchmark\n"
               "       bench_glyphs --tachyon DIR [options] full-Renderer image + Tachyon scene\n"
               "  --glyphs N          glyph count (default 1000000)\n"
               "  --width W --height H  image (default 960x540; 1920x1080 with --tachyon)\n"
               "  --ao-samples S      AO rays per hit (default 16)\n"
               "  --ao-distance D|inf AO ray length (default 2 = 4 x glyph size; inf with\n"
               "                      --tachyon, as Tachyon's AO rays are unbounded)\n"
               "  --threads T         threads for builds and parallel passes (default: all)\n"
               "  --reps R            runs of every measurement (default 3)\n"
               "  --shape all|both|NAME[,NAME...]  glyph shapes to test (default all; both:\n"
               "                      sphere,ellipsoid; names: sphere ellipsoid comet arrow\n"
               "                      triglyph square twig)\n"
               "  --no-builtin        skip Embree's built-in spheres\n"
               "  --quick             CI size: 64000 glyphs, 320x180, 4 AO samples, 2 reps\n"
               "  --no-dat            with --tachyon: keep DIR/scene.dat from an earlier run\n"
               "  --ao-error E        with --tachyon: adaptive AO (lighting.ao.error), at most\n"
               "                      --ao-samples rays a hit\n"
               "  --ao-min-samples M  with --ao-error: its pilot rays (lighting.ao.min_samples)\n");
  std::exit(message != nullptr ? 2 : 0);
}

Options parseOptions(int argc, char** argv) {
  Options o;
  bool sizeGiven = false, glyphsGiven = false, aoGiven = false, repsGiven = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    if (a == "--glyphs") {
      o.glyphs = std::stoull(next());
      glyphsGiven = true;
    } else if (a == "--width") {
      o.width = std::stoi(next());
      sizeGiven = true;
    } else if (a == "--height") {
      o.height = std::stoi(next());
      sizeGiven = true;
    } else if (a == "--ao-samples") {
      o.aoSamples = std::stoi(next());
      aoGiven = true;
    } else if (a == "--threads") {
      o.threads = std::stoi(next());
    } else if (a == "--reps") {
      o.reps = std::stoi(next());
      repsGiven = true;
    } else if (a == "--quick") {
      o.quick = true;
    } else if (a == "--no-builtin") {
      o.builtin = false;
    } else if (a == "--shape") {
      const std::string list = next();
      std::vector<bool> chosen(std::size(kShapes), false);
      for (std::size_t begin = 0; begin <= list.size();) {
        const std::size_t comma = std::min(list.find(',', begin), list.size());
        const std::string name = list.substr(begin, comma - begin);
        begin = comma + 1;
        bool known = false;
        for (std::size_t k = 0; k < std::size(kShapes); ++k) {
          const bool pick = name == "all" || name == kShapes[k].name ||
                            (name == "both" && (kShapes[k].shape == GlyphShape::Sphere ||
                                                kShapes[k].shape == GlyphShape::Ellipsoid));
          chosen[k] = chosen[k] || pick;
          known = known || pick;
        }
        if (!known) usage(("--shape: unknown shape \"" + name + "\"").c_str());
      }
      o.shapes.clear();
      for (std::size_t k = 0; k < std::size(kShapes); ++k) {
        if (chosen[k]) o.shapes.push_back(kShapes[k].shape);
      }
    } else if (a == "--tachyon") {
      o.tachyonDir = next();
    } else if (a == "--no-dat") {
      o.writeDat = false;
    } else if (a == "--ao-error") {
      o.aoError = std::stof(next());
    } else if (a == "--ao-min-samples") {
      o.aoMinSamples = std::stoi(next());
    } else if (a == "--ao-distance") {
      const std::string s = next();
      o.aoDistance = s == "inf" ? std::numeric_limits<float>::infinity() : std::stof(s);
    } else if (a == "-h" || a == "--help") {
      usage(nullptr);
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  if (o.shapes.empty()) {
    for (const ShapeInfo& s : kShapes) o.shapes.push_back(s.shape);
  }
  if (o.quick) {  // CI-sized: 1-2 s on 2 cores for every shape
    if (!glyphsGiven) o.glyphs = 64000;
    if (!sizeGiven) {
      o.width = 320;
      o.height = 180;
    }
    if (!aoGiven) o.aoSamples = 4;
    if (!repsGiven) o.reps = 2;  // two runs: enough to see a count change between runs
  }
  if (!o.tachyonDir.empty() && !sizeGiven && !o.quick) {
    o.width = 1920;
    o.height = 1080;
  }
  if (o.threads <= 0)
    o.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (o.glyphs == 0 || o.width <= 0 || o.height <= 0 || o.aoSamples < 0 || o.reps <= 0) {
    usage("glyphs, width, height and reps must be positive, ao-samples non-negative");
  }
  // Tachyon's AO rays are unbounded, so the comparison mode matches that unless told otherwise.
  if (o.aoDistance < 0.0f) {
    o.aoDistance =
        o.tachyonDir.empty() ? 4.0f * kGlyphSize : std::numeric_limits<float>::infinity();
  }
  return o;
}

// ---------------------------------------------------------------------------------------------
// Scene

int latticeSide(std::size_t n) {
  int side = static_cast<int>(std::cbrt(static_cast<double>(n)));
  while (static_cast<std::size_t>(side) * side * side < n) ++side;
  return side;
}

GlyphSet makeGlyphs(std::size_t n) {
  const int side = latticeSide(n);
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<float> jitter(-kJitter, kJitter);
  std::uniform_real_distribution<float> magnitude(0.5f, 1.0f);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  GlyphSet g;
  g.reserve(n);  // capacity == size, so bytes() is what the glyphs need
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
    g.push(c, glm::normalize(d), m, kGlyphSize * m);
  }
  return g;
}

struct View {
  glm::vec3 eye, lookAt, up;
};

View makeView(std::size_t n) {
  const float side = static_cast<float>(latticeSide(n)) * kSpacing;
  const glm::vec3 centre(0.5f * side);
  // From outside the (+x, −y, +z) corner: three faces visible, the cube fills most of the frame.
  return {centre + glm::vec3(1.2f, -1.6f, 0.9f) * (0.9f * side), centre, {0.0f, 0.0f, 1.0f}};
}

gt::tracer::Camera makeCamera(const View& v, int width, int height) {
  gt::scene::CameraSettings s;
  s.projection = gt::scene::Projection::Perspective;
  s.position = glm::dvec3(v.eye);
  s.lookAt = glm::dvec3(v.lookAt);
  s.up = glm::dvec3(v.up);
  s.fov = kFovDegrees;
  return gt::tracer::Camera(s, width, height);
}

// The adapter's defaults for every shape parameter; only the camera-facing squares need the
// view: they face the eye with edges along its up vector, as geometryParamsFor sets them for a
// perspective camera.
gt::frame::GlyphGeometryParams paramsFor(GlyphShape shape, const View& v) {
  gt::frame::GlyphGeometryParams p;
  p.shape = shape;
  p.squaresFaceDirection = false;
  p.eye = v.eye;
  p.towardsViewer = glm::normalize(v.eye - v.lookAt);
  p.cameraUp = v.up;
  return p;
}

// ---------------------------------------------------------------------------------------------
// Statistics and parallel loops

struct Stat {
  double best = 0.0, median = 0.0;
};

// Best = smallest (times); median of an even count is the upper middle value.
Stat summarise(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v.front(), v[v.size() / 2]};
}

double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double cpuSeconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Timing {
  double wall = 0.0;  // steady_clock
  double cpu = 0.0;   // CPU time: this thread's (1 thread) or the process's (several)
};

using Body = std::function<std::uint64_t(std::size_t, std::size_t)>;

// Runs body(begin, end) -> count over [0, n) on `threads` threads (1: the calling thread, no
// TBB) and returns the summed count.
std::uint64_t runLoop(std::size_t n, int threads, const Body& body, Timing* t) {
  if (threads <= 1) {
    const double cpu0 = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    const auto start = Clock::now();
    const std::uint64_t count = body(0, n);
    t->wall = since(start);
    t->cpu = cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - cpu0;
    return count;
  }
  std::atomic<std::uint64_t> count{0};
  tbb::task_arena arena(threads);
  // Start the workers before the clock does: the first parallel_for of an arena pays for them.
  arena.execute([] { tbb::parallel_for(0, 1024, [](int) {}); });
  const double cpu0 = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
  const auto start = Clock::now();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        count.fetch_add(body(r.begin(), r.end()), std::memory_order_relaxed);
                      });
  });
  t->wall = since(start);
  t->cpu = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0;
  return count.load();
}

std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

// ---------------------------------------------------------------------------------------------
// Embree's built-in spheres on the same glyphs

class BuiltinSpheres {
 public:
  BuiltinSpheres(const GlyphSet& glyphs, int buildThreads) {
    const std::string config = "threads=" + std::to_string(buildThreads);
    device_ = rtcNewDevice(config.c_str());
    if (device_ == nullptr) throw std::runtime_error("Embree: cannot create a device");
    rtcSetDeviceMemoryMonitorFunction(device_, &BuiltinSpheres::monitor, this);
    const std::size_t n = glyphs.count();
    // One element of padding: Embree reads shared vertex buffers with 16-byte SIMD loads.
    vertices_.resize(n + 1);
    for (std::size_t i = 0; i < n; ++i) {
      const glm::vec3& c = glyphs.center[i];
      vertices_[i] = {c.x, c.y, c.z, glyphs.size[i]};
    }
    const auto start = Clock::now();
    scene_ = rtcNewScene(device_);
    // The same flags as EmbreeScene, so the comparison is of the primitive, not the build.
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_COMPACT);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, vertices_.data(),
                               0, sizeof(Float4), n);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene_);
    gt::tracer::throwOnEmbreeError(device_, "building the built-in sphere BVH");
    buildSeconds_ = since(start);
  }
  ~BuiltinSpheres() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  BuiltinSpheres(const BuiltinSpheres&) = delete;
  BuiltinSpheres& operator=(const BuiltinSpheres&) = delete;

  // Nearest hit's primitive in (tMin, inf), or kNoGlyph.
  std::uint32_t intersect(const Ray& ray, float tMin = 0.0f) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh{};
    fill(rh.ray, ray, tMin, std::numeric_limits<float>::infinity());
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &ctx, &rh);
    return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? gt::tracer::kNoGlyph : rh.hit.primID;
  }
  bool occluded(const Ray& ray, float tMin, float tMax) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r{};
    fill(r, ray, tMin, tMax);
    rtcOccluded1(scene_, &ctx, &r);
    return r.tfar == -std::numeric_limits<float>::infinity();
  }

  std::size_t peakBytes() const { return static_cast<std::size_t>(peak_.load()); }
  std::size_t currentBytes() const { return static_cast<std::size_t>(current_.load()); }
  std::size_t vertexBytes() const { return vertices_.capacity() * sizeof(Float4); }
  double buildSeconds() const { return buildSeconds_; }

 private:
  struct alignas(16) Float4 {
    float x, y, z, r;
  };
  static void fill(RTCRay& r, const Ray& ray, float tMin, float tMax) {
    r.org_x = ray.origin.x;
    r.org_y = ray.origin.y;
    r.org_z = ray.origin.z;
    r.dir_x = ray.direction.x;
    r.dir_y = ray.direction.y;
    r.dir_z = ray.direction.z;
    r.tnear = tMin;
    r.tfar = tMax;
    r.mask = 0xffffffffu;
    r.flags = 0;
    r.time = 0.0f;
  }
  static bool monitor(void* self, ssize_t bytes, bool /*post*/) {
    auto* s = static_cast<BuiltinSpheres*>(self);
    const std::int64_t now = s->current_.fetch_add(bytes) + bytes;
    std::int64_t peak = s->peak_.load();
    while (now > peak && !s->peak_.compare_exchange_weak(peak, now)) {
    }
    return true;
  }

  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<Float4> vertices_;
  std::atomic<std::int64_t> current_{0};
  std::atomic<std::int64_t> peak_{0};
  double buildSeconds_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// Rays

struct AoRay {
  Ray ray;
  std::uint32_t glyph;
};

std::vector<Ray> primaryRays(const gt::tracer::Camera& camera, int width, int height) {
  std::vector<Ray> rays;
  rays.reserve(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      rays.push_back(
          camera.generateRay({static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f}));
    }
  }
  return rays;
}

// Consecutive AO rays of one hit share their start, which the timed loops, like
// Integrator::ambientVisibility, locate on its glyph once (EmbreeScene::spawnAt).
bool sameStart(const AoRay& a, const AoRay& b) {
  return a.glyph == b.glyph && a.ray.origin == b.ray.origin;
}

// The AO rays of Integrator::ambientVisibility for camera sample 0 of every hit pixel.
std::vector<AoRay> aoRays(const std::vector<Ray>& primary,
                          const std::vector<std::optional<gt::tracer::TraceHit>>& hits,
                          int samples) {
  const gt::tracer::Sampler sampler(kSeed);
  std::vector<AoRay> out;
  std::size_t hitCount = 0;
  for (const auto& h : hits) hitCount += h.has_value();
  out.reserve(hitCount * static_cast<std::size_t>(samples));
  for (std::size_t p = 0; p < primary.size(); ++p) {
    if (!hits[p]) continue;
    const Ray& r = primary[p];
    const glm::vec3 point = r.origin + hits[p]->t * r.direction;
    glm::vec3 n = hits[p]->normal;
    if (glm::dot(n, r.direction) > 0.0f) n = -n;
    const gt::geometry::Frame frame = gt::geometry::frameAround(n);
    const gt::tracer::SampleSequence directions =
        sampler.sequence(p, gt::tracer::SampleDimension::AmbientOcclusion);
    for (int k = 0; k < samples; ++k) {
      const glm::vec3 local =
          gt::tracer::cosineHemisphere(directions.at(static_cast<std::uint32_t>(k)));
      const glm::vec3 dir =
          frame.tangent * local.x + frame.bitangent * local.y + frame.axis * local.z;
      out.push_back({{point, dir}, hits[p]->glyph});
    }
  }
  return out;
}

// The runs of one pass (say, AO rays on 2 threads) for the glyph path of one shape and for its
// peer: built-in spheres on the same rays (spheres), or the glyph path's spheres on their own
// rays of the same kind (every other shape). Runs alternate glyph, peer, glyph, peer, ... so
// that a burst of load from other processes on a shared machine hits both about equally, and run
// r of one is compared with run r of the other.
struct PairedPass {
  std::uint64_t rays = 0, peerRays = 0;
  int threads = 1;
  std::vector<Timing> glyph, peer;
  std::uint64_t glyphCount = 0, peerCount = 0;  // hits or occluded rays (same every run)
  bool countsChanged = false;
};

PairedPass runPaired(std::size_t n, std::size_t peerN, int threads, int reps, const Body& glyph,
                     const Body* peer) {
  PairedPass p;
  p.rays = n;
  p.peerRays = peerN;
  p.threads = threads;
  for (int r = 0; r < reps; ++r) {
    Timing t;
    const std::uint64_t g = runLoop(n, threads, glyph, &t);
    p.countsChanged |= r > 0 && g != p.glyphCount;
    p.glyphCount = g;
    p.glyph.push_back(t);
    if (peer != nullptr) {
      const std::uint64_t b = runLoop(peerN, threads, *peer, &t);
      p.countsChanged |= r > 0 && b != p.peerCount;
      p.peerCount = b;
      p.peer.push_back(t);
    }
  }
  return p;
}

// Mrays/s per thread from wall time: {best, median}.
Stat rate(const std::vector<Timing>& runs, std::uint64_t rays, int threads) {
  std::vector<double> wall;
  for (const Timing& t : runs) wall.push_back(t.wall);
  const Stat s = summarise(wall);
  const double k = static_cast<double>(rays) / threads * 1e-6;
  return {k / s.best, k / s.median};
}

// Best Mrays/s per thread from CPU time (immune to the thread being descheduled).
double cpuRate(const std::vector<Timing>& runs, std::uint64_t rays) {
  double best = std::numeric_limits<double>::infinity();
  for (const Timing& t : runs) best = std::min(best, t.cpu);
  return static_cast<double>(rays) * 1e-6 / best;
}

// Throughput ratio glyph / peer in rays per second: {best vs best, median of the per-pair
// ratios}. With the same rays (built-in spheres) it is the inverse ratio of the times.
Stat ratio(const PairedPass& p) {
  std::vector<double> g, b, pairs;
  const double k = static_cast<double>(p.rays) / static_cast<double>(p.peerRays);
  for (std::size_t r = 0; r < p.glyph.size(); ++r) {
    g.push_back(p.glyph[r].wall);
    b.push_back(p.peer[r].wall);
    pairs.push_back(k * p.peer[r].wall / p.glyph[r].wall);
  }
  const Stat pr = summarise(pairs);
  return {k * summarise(b).best / summarise(g).best, pr.median};
}

double cpuRatio(const PairedPass& p) {
  return cpuRate(p.glyph, p.rays) / cpuRate(p.peer, p.peerRays);
}

// Share of the threads' wall time that was CPU time (1.0: the pass had its cores to itself).
double utilisation(const std::vector<Timing>& runs, int threads) {
  std::vector<double> u;
  for (const Timing& t : runs) u.push_back(t.cpu / (t.wall * threads));
  return summarise(u).median;
}

// ---------------------------------------------------------------------------------------------
// Reports

void printMachine() {
  std::string model = "unknown";
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  }
  RTCDevice d = rtcNewDevice(nullptr);
  const auto version = rtcGetDeviceProperty(d, RTC_DEVICE_PROPERTY_VERSION);
  const auto tasking = rtcGetDeviceProperty(d, RTC_DEVICE_PROPERTY_TASKING_SYSTEM);
  rtcReleaseDevice(d);
  std::printf("machine: %s, %u hardware threads, load average %s; Embree %lld.%lld.%lld (%s)\n",
              model.c_str(), std::thread::hardware_concurrency(), loadAverage().c_str(),
              static_cast<long long>(version / 10000), static_cast<long long>(version / 100 % 100),
              static_cast<long long>(version % 100),
              tasking == 1 ? "TBB tasking" : (tasking == 0 ? "internal tasking" : "other tasking"));
}

struct BuildRow {
  std::string name;
  Stat seconds;
  double dataBytes = 0, peakBytes = 0, residentBytes = 0;  // per glyph
};

void printBuildTable(const std::vector<BuildRow>& rows, int threads, int reps) {
  std::printf(
      "\nBVH build, %d build threads (seconds: best / median of %d; B/gl = bytes per glyph)\n",
      threads, reps);
  std::printf("  %-24s %16s %10s %12s %11s %16s\n", "geometry", "build s", "data B/gl",
              "Embree peak", "total peak", "Embree resident");
  for (const auto& r : rows) {
    std::printf("  %-24s %7.3f / %6.3f %10.1f %12.1f %11.1f %16.1f\n", r.name.c_str(),
                r.seconds.best, r.seconds.median, r.dataBytes, r.peakBytes,
                r.dataBytes + r.peakBytes, r.residentBytes);
  }
  std::printf(
      "  data: GlyphSet::bytes() (glyph path) or the float4 vertex array (built-in spheres).\n"
      "  Embree peak / resident: Embree's memory monitor, highest during the build / after it.\n"
      "  total peak = data + Embree peak (target <= 128 B/glyph).\n");
}

// What a shape's passes alternate with: Embree's built-in spheres on the same rays (spheres), the
// glyph path's spheres on their own rays (every other shape), or nothing.
enum class Peer { None, Builtin, Spheres };

struct ShapeResult {
  std::string name;
  BuildRow build;
  PairedPass primary1, primaryN, ao1, aoN;
  Peer peer = Peer::None;
  std::uint64_t primaryMismatch = 0;  // built-in: pixels whose nearest glyph differs
  std::uint64_t aoMismatch = 0;       // built-in: AO rays whose occluded bit differs
  std::uint64_t aoSelfHits = 0;       // ... because the built-in ray hit its own sphere
  std::uint64_t referenceHits = 0;    // spheres: their primary hits when their AO rays were made
};

std::string peerLabel(const ShapeResult& r) {
  return r.peer == Peer::Builtin ? r.name + ", built-in" : "  spheres, glyph (ref.)";
}

void printRayTable(const std::vector<ShapeResult>& rows, int threads, int reps) {
  std::printf(
      "\nRay throughput, Mrays/s per thread, wall clock (best / median of %d; the runs of each\n"
      "shape alternate with its peer's: built-in spheres for spheres, the glyph path's spheres\n"
      "(ref.) for every other shape)\n",
      reps);
  const std::string nthr = std::to_string(threads) + " thr, per thr";
  std::printf("  %-24s %16s %17s %16s %17s\n", "geometry", "primary 1 thr", nthr.c_str(),
              "AO 1 thr", nthr.c_str());
  const auto line = [](const std::string& name, Stat a, Stat b, Stat c, Stat d, const char* tail) {
    std::printf("  %-24s %7.3f / %6.3f  %7.3f / %6.3f  %7.3f / %6.3f  %7.3f / %6.3f%s\n",
                name.c_str(), a.best, a.median, b.best, b.median, c.best, c.median, d.best,
                d.median, tail);
  };
  for (const auto& r : rows) {
    line(glyphLabel(r.name), rate(r.primary1.glyph, r.primary1.rays, 1),
         rate(r.primaryN.glyph, r.primaryN.rays, threads), rate(r.ao1.glyph, r.ao1.rays, 1),
         rate(r.aoN.glyph, r.aoN.rays, threads), "");
    if (r.peer == Peer::None) continue;
    line(peerLabel(r), rate(r.primary1.peer, r.primary1.peerRays, 1),
         rate(r.primaryN.peer, r.primaryN.peerRays, threads), rate(r.ao1.peer, r.ao1.peerRays, 1),
         rate(r.aoN.peer, r.aoN.peerRays, threads), "");
    const bool b = r.peer == Peer::Builtin;
    line(b ? "ratio glyph / built-in" : "ratio " + r.name + " / spheres", ratio(r.primary1),
         ratio(r.primaryN), ratio(r.ao1), ratio(r.aoN),
         b ? "  (target >= 0.9)" : "  (AO target >= 0.6)");
  }
  std::printf(
      "  ratio: of rays per second, best vs best / median of the per-pair ratios. Built-in\n"
      "  spheres trace the glyph path's very rays; the spheres (ref.) trace the primary rays and\n"
      "  the AO rays of their own hits, in runs alternating with the shape above them.\n");

  std::printf(
      "\nSingle thread, from thread CPU time (best of %d; not slowed by being descheduled)\n",
      reps);
  std::printf("  %-24s %12s %12s\n", "geometry", "primary", "AO");
  for (const auto& r : rows) {
    const std::string g = glyphLabel(r.name);
    std::printf("  %-24s %12.3f %12.3f\n", g.c_str(), cpuRate(r.primary1.glyph, r.primary1.rays),
                cpuRate(r.ao1.glyph, r.ao1.rays));
    if (r.peer == Peer::None) continue;
    std::printf("  %-24s %12.3f %12.3f\n", peerLabel(r).c_str(),
                cpuRate(r.primary1.peer, r.primary1.peerRays), cpuRate(r.ao1.peer, r.ao1.peerRays));
    const std::string rn =
        r.peer == Peer::Builtin ? "ratio glyph / built-in" : "ratio " + r.name + " / spheres";
    std::printf("  %-24s %12.3f %12.3f\n", rn.c_str(), cpuRatio(r.primary1), cpuRatio(r.ao1));
  }
  std::printf(
      "\nCPU time / (wall time x %d threads) in the %d-thread passes, median (below 100%%:\n"
      "other processes took the cores, and per-thread figures above are low)\n",
      threads, threads);
  for (const auto& r : rows) {
    std::printf("  %-24s primary %3.0f%%   AO %3.0f%%\n", (glyphLabel(r.name)).c_str(),
                100.0 * utilisation(r.primaryN.glyph, threads),
                100.0 * utilisation(r.aoN.glyph, threads));
    if (r.peer == Peer::None) continue;
    std::printf("  %-24s primary %3.0f%%   AO %3.0f%%\n", peerLabel(r).c_str(),
                100.0 * utilisation(r.primaryN.peer, threads),
                100.0 * utilisation(r.aoN.peer, threads));
  }
}

// The one table per shape: build, memory, throughput, and AO against spheres on the same field.
void printShapeTable(const std::vector<ShapeResult>& rows, int threads, int reps) {
  std::printf(
      "\nEvery shape on the same field (glyph path, GlyphGeometryParams defaults). build: best /\n"
      "median of %d, %d build threads; B/gl: bytes per glyph, GlyphSet + Embree, at the build's\n"
      "peak and after it; rays: Mrays/s per thread, best of %d (wall clock); AO / spheres: best "
      "vs\n"
      "best / median of the per-pair ratios, against the glyph path's spheres in alternating "
      "runs\n",
      reps, threads, reps);
  const std::string pn = "prim " + std::to_string(threads) + "t";
  const std::string an = "AO " + std::to_string(threads) + "t";
  const std::string rn = "AO/sph " + std::to_string(threads) + " thr";
  std::printf("  %-10s %15s %8s %8s %7s %7s %7s %7s %15s %15s  %s\n", "shape", "build s", "B/gl pk",
              "B/gl res", "prim 1t", pn.c_str(), "AO 1t", an.c_str(), "AO/sph 1 thr", rn.c_str(),
              "AO >= 0.6x spheres");
  for (const auto& r : rows) {
    std::printf("  %-10s %6.3f / %6.3f %8.1f %8.1f %7.3f %7.3f %7.3f %7.3f", r.name.c_str(),
                r.build.seconds.best, r.build.seconds.median, r.build.dataBytes + r.build.peakBytes,
                r.build.dataBytes + r.build.residentBytes,
                rate(r.primary1.glyph, r.primary1.rays, 1).best,
                rate(r.primaryN.glyph, r.primaryN.rays, threads).best,
                rate(r.ao1.glyph, r.ao1.rays, 1).best, rate(r.aoN.glyph, r.aoN.rays, threads).best);
    if (r.peer != Peer::Spheres) {
      std::printf(" %15s %15s  %s\n", "1", "1", r.name == "sphere" ? "(reference)" : "-");
      continue;
    }
    const Stat a1 = ratio(r.ao1), aN = ratio(r.aoN);
    const bool met = std::min({a1.best, a1.median, aN.best, aN.median}) >= kAoTargetVsSpheres;
    std::printf(" %6.3f / %6.3f %6.3f / %6.3f  %s\n", a1.best, a1.median, aN.best, aN.median,
                met ? "met" : "MISSED");
  }
  std::printf(
      "  met: all four AO ratios >= %.1f; the spheres row is the reference (against Embree's\n"
      "  built-in spheres in the tables above).\n",
      kAoTargetVsSpheres);
}

// Returns false when a count changed between runs, or the glyph path and the built-in spheres
// disagree on more than 0.1 % of the primary rays or (own-sphere hits aside) of the AO rays, or
// the reference spheres' hits differ from theirs when their AO rays were made.
bool printSanity(const std::vector<ShapeResult>& rows) {
  bool ok = true;
  std::printf(
      "\nSanity (hit and occlusion counts must not change between runs or thread counts)\n");
  for (const auto& r : rows) {
    const PairedPass& p = r.primary1;
    const PairedPass& a = r.ao1;
    const bool changed =
        r.primary1.countsChanged || r.primaryN.countsChanged || r.ao1.countsChanged ||
        r.aoN.countsChanged || r.primary1.glyphCount != r.primaryN.glyphCount ||
        r.ao1.glyphCount != r.aoN.glyphCount || r.primary1.peerCount != r.primaryN.peerCount ||
        r.ao1.peerCount != r.aoN.peerCount;
    std::printf(
        "  %-10s glyph path: %llu primary rays, %llu hits (%.1f%%); %llu AO rays, %llu occluded "
        "(%.2f%%)%s\n",
        r.name.c_str(), static_cast<unsigned long long>(p.rays),
        static_cast<unsigned long long>(p.glyphCount), 100.0 * p.glyphCount / p.rays,
        static_cast<unsigned long long>(a.rays), static_cast<unsigned long long>(a.glyphCount),
        a.rays ? 100.0 * a.glyphCount / a.rays : 0.0, changed ? "  COUNTS CHANGED!" : "");
    ok &= !changed;
    if (r.peer == Peer::Spheres) {
      const bool same = p.peerCount == r.referenceHits;
      ok &= same;
      std::printf("  %-10s spheres (ref.): %llu hits, %llu AO rays, %llu occluded%s\n", "",
                  static_cast<unsigned long long>(p.peerCount),
                  static_cast<unsigned long long>(a.peerRays),
                  static_cast<unsigned long long>(a.peerCount),
                  same ? "" : "  HITS DIFFER FROM THE REFERENCE'S!");
    }
    if (r.peer != Peer::Builtin) continue;
    ok &= r.primaryMismatch * 1000 <= p.rays && (r.aoMismatch - r.aoSelfHits) * 1000 <= a.rays;
    std::printf(
        "  %-10s built-in:   %llu hits (%+lld), %llu pixels with a different nearest glyph; "
        "%llu occluded (%+lld)\n",
        "", static_cast<unsigned long long>(p.peerCount),
        static_cast<long long>(p.peerCount) - static_cast<long long>(p.glyphCount),
        static_cast<unsigned long long>(r.primaryMismatch),
        static_cast<unsigned long long>(a.peerCount),
        static_cast<long long>(a.peerCount) - static_cast<long long>(a.glyphCount));
    std::printf(
        "  %-10s AO rays that disagree: %llu (%.4f%%), of which %llu are built-in hits on the "
        "ray's own sphere (built-in AO tnear %g)\n",
        "", static_cast<unsigned long long>(r.aoMismatch),
        a.rays ? 100.0 * static_cast<double>(r.aoMismatch) / a.rays : 0.0,
        static_cast<unsigned long long>(r.aoSelfHits), kBuiltinAoTnear);
  }
  return ok;
}

// ---------------------------------------------------------------------------------------------
// Benchmark mode

// The glyph path's spheres as the reference of every other shape: their scene, and the AO rays
// of their own primary hits.
struct SphereReference {
  const gt::tracer::EmbreeScene* scene = nullptr;
  std::uint64_t hits = 0;
  std::vector<AoRay> ao;
};

SphereReference makeReference(const gt::tracer::EmbreeScene& spheres,
                              const std::vector<Ray>& primary, int samples) {
  SphereReference ref;
  ref.scene = &spheres;
  std::vector<std::optional<gt::tracer::TraceHit>> hits(primary.size());
  for (std::size_t i = 0; i < primary.size(); ++i) {
    hits[i] = spheres.intersect(primary[i], 0.0f, std::numeric_limits<float>::infinity());
    ref.hits += hits[i].has_value();
  }
  ref.ao = aoRays(primary, hits, samples);
  return ref;
}

// The ray test of one shape against built-in spheres (same rays) or the reference spheres
// (their own rays), or neither.
ShapeResult rayTest(const Options& o, const std::string& name, const gt::tracer::EmbreeScene& scene,
                    const BuiltinSpheres* builtin, const SphereReference* reference,
                    const std::vector<Ray>& primary) {
  ShapeResult res;
  res.name = name;
  res.peer =
      builtin != nullptr ? Peer::Builtin : (reference != nullptr ? Peer::Spheres : Peer::None);
  if (reference != nullptr) res.referenceHits = reference->hits;
  const std::size_t np = primary.size();
  const int T = o.threads;
  constexpr float kInf = std::numeric_limits<float>::infinity();

  std::vector<std::optional<gt::tracer::TraceHit>> hits(np);
  std::vector<std::optional<gt::tracer::TraceHit>> refHits(reference != nullptr ? np : 0);
  std::vector<std::uint32_t> ids(builtin != nullptr ? np : 0);
  const Body glyphPrimary = [&](std::size_t b, std::size_t e) {
    std::uint64_t c = 0;
    for (std::size_t i = b; i < e; ++i) {
      hits[i] = scene.intersect(primary[i], 0.0f, kInf);
      c += hits[i].has_value();
    }
    return c;
  };
  const Body builtinPrimary = [&](std::size_t b, std::size_t e) {
    std::uint64_t c = 0;
    for (std::size_t i = b; i < e; ++i) {
      ids[i] = builtin->intersect(primary[i]);
      c += ids[i] != gt::tracer::kNoGlyph;
    }
    return c;
  };
  const Body referencePrimary = [&](std::size_t b, std::size_t e) {
    std::uint64_t c = 0;
    for (std::size_t i = b; i < e; ++i) {
      refHits[i] = reference->scene->intersect(primary[i], 0.0f, kInf);
      c += refHits[i].has_value();
    }
    return c;
  };
  const Body* bp = builtin != nullptr     ? &builtinPrimary
                   : reference != nullptr ? &referencePrimary
                                          : nullptr;
  res.primary1 = runPaired(np, np, 1, o.reps, glyphPrimary, bp);
  res.primaryN = runPaired(np, np, T, o.reps, glyphPrimary, bp);
  if (builtin != nullptr) {
    for (std::size_t i = 0; i < np; ++i) {
      res.primaryMismatch += (hits[i] ? hits[i]->glyph : gt::tracer::kNoGlyph) != ids[i];
    }
  }

  const std::vector<AoRay> ao = aoRays(primary, hits, o.aoSamples);
  const std::size_t na = ao.size();
  const std::size_t nr = reference != nullptr ? reference->ao.size() : 0;
  const float aoDist = o.aoDistance;
  std::vector<std::uint8_t> glyphOccluded(na), builtinOccluded(builtin != nullptr ? na : 0),
      refOccluded(nr);
  const Body glyphAo = [&](std::size_t b, std::size_t e) {
    std::uint64_t c = 0;
    gt::tracer::SpawnPoint from;
    for (std::size_t i = b; i < e; ++i) {
      if (i == b || !sameStart(ao[i], ao[i - 1]))
        from = scene.spawnAt(ao[i].glyph, ao[i].ray.origin);
      glyphOccluded[i] = scene.occluded(ao[i].ray, 0.0f, aoDist, from);
      c += glyphOccluded[i];
    }
    return c;
  };
  const Body builtinAo = [&](std::size_t b, std::size_t e) {
    std::uint64_t c = 0;
    for (std::size_t i = b; i < e; ++i) {
      builtinOccluded[i] = builtin->occluded(ao[i].ray, kBuiltinAoTnear, aoDist);
      c += builtinOccluded[i];
    }
    return c;
  };
  const Body referenceAo = [&](std::size_t b, std::size_t e) {
    std::uint64_t c = 0;
    gt::tracer::SpawnPoint from;
    for (std::size_t i = b; i < e; ++i) {
      const AoRay& r = reference->ao[i];
      if (i == b || !sameStart(r, reference->ao[i - 1])) {
        from = reference->scene->spawnAt(r.glyph, r.ray.origin);
      }
      refOccluded[i] = reference->scene->occluded(r.ray, 0.0f, aoDist, from);
      c += refOccluded[i];
    }
    return c;
  };
  const Body* ba = builtin != nullptr ? &builtinAo : reference != nullptr ? &referenceAo : nullptr;
  const std::size_t peerAo = builtin != nullptr ? na : nr;
  res.ao1 = runPaired(na, peerAo, 1, o.reps, glyphAo, ba);
  res.aoN = runPaired(na, peerAo, T, o.reps, glyphAo, ba);
  if (builtin != nullptr) {
    // Where the two disagree, is the built-in ray hitting the sphere it starts on?
    for (std::size_t i = 0; i < na; ++i) {
      if (glyphOccluded[i] == builtinOccluded[i]) continue;
      ++res.aoMismatch;
      if (builtinOccluded[i] && builtin->intersect(ao[i].ray, kBuiltinAoTnear) == ao[i].glyph) {
        ++res.aoSelfHits;
      }
    }
  }
  return res;
}

int runBenchmark(const Options& o) {
  const auto programStart = Clock::now();
  printMachine();
  const int side = latticeSide(o.glyphs);
  std::string shapeList;
  for (const GlyphShape s : o.shapes)
    shapeList += std::string(shapeList.empty() ? "" : ", ") + shapeName(s);
  std::printf(
      "scene: %zu glyphs on a %d^3 lattice (spacing 1, jitter +-%.2f), size %.2f..%.2f, random\n"
      "       directions; shapes: %s (GlyphGeometryParams defaults; squares face the eye)\n",
      o.glyphs, side, kJitter, 0.5f * kGlyphSize, kGlyphSize, shapeList.c_str());
  std::printf(
      "rays:  %dx%d pinhole (fov %.0f), 1 primary ray per pixel centre; %d AO rays per hit up to\n"
      "       %.2f; %d threads; %d runs of everything\n",
      o.width, o.height, kFovDegrees, o.aoSamples, o.aoDistance, o.threads, o.reps);
  std::fflush(stdout);

  const GlyphSet glyphs = makeGlyphs(o.glyphs);
  const double n = static_cast<double>(glyphs.count());
  const View view = makeView(o.glyphs);
  const gt::tracer::Camera camera = makeCamera(view, o.width, o.height);
  const std::vector<Ray> primary = primaryRays(camera, o.width, o.height);
  const bool wantSphere =
      std::find(o.shapes.begin(), o.shapes.end(), GlyphShape::Sphere) != o.shapes.end();
  const bool wantOthers = std::any_of(o.shapes.begin(), o.shapes.end(),
                                      [](GlyphShape s) { return s != GlyphShape::Sphere; });

  std::vector<BuildRow> buildRows;
  std::vector<ShapeResult> rayRows;

  std::unique_ptr<BuiltinSpheres> builtin;
  if (wantSphere && o.builtin) {
    std::vector<double> times;
    for (int r = 0; r < o.reps; ++r) {
      builtin.reset();
      builtin = std::make_unique<BuiltinSpheres>(glyphs, o.threads);
      times.push_back(builtin->buildSeconds());
    }
    buildRows.push_back({"sphere, built-in", summarise(times), builtin->vertexBytes() / n,
                         builtin->peakBytes() / n, builtin->currentBytes() / n});
  }

  // Builds `reps` times, keeps the last scene.
  const auto build = [&](GlyphShape shape, int reps, BuildRow* row) {
    const gt::frame::GlyphGeometryParams params = paramsFor(shape, view);
    std::unique_ptr<gt::tracer::EmbreeScene> scene;
    std::vector<double> times;
    for (int r = 0; r < reps; ++r) {
      scene.reset();
      scene = std::make_unique<gt::tracer::EmbreeScene>(glyphs, params, o.threads);
      times.push_back(scene->buildSeconds());
    }
    *row = {glyphLabel(shapeName(shape)), summarise(times), glyphs.bytes() / n,
            scene->peakEmbreeBytes() / n, scene->currentEmbreeBytes() / n};
    return scene;
  };

  // The glyph path's spheres: measured when asked for, and the reference of every other shape.
  BuildRow sphereBuild;
  const std::unique_ptr<gt::tracer::EmbreeScene> spheres =
      build(GlyphShape::Sphere, wantSphere ? o.reps : 1, &sphereBuild);
  if (wantSphere) {
    buildRows.push_back(sphereBuild);
    std::printf("  ... sphere built, tracing\n");
    std::fflush(stdout);
    rayRows.push_back(rayTest(o, "sphere", *spheres, builtin.get(), nullptr, primary));
    rayRows.back().build = sphereBuild;
  }
  builtin.reset();
  SphereReference reference;
  if (wantOthers) reference = makeReference(*spheres, primary, o.aoSamples);

  for (const GlyphShape shape : o.shapes) {
    if (shape == GlyphShape::Sphere) continue;
    BuildRow row;
    const std::unique_ptr<gt::tracer::EmbreeScene> scene = build(shape, o.reps, &row);
    buildRows.push_back(row);
    std::printf("  ... %s built, tracing\n", shapeName(shape));
    std::fflush(stdout);
    rayRows.push_back(rayTest(o, shapeName(shape), *scene, nullptr, &reference, primary));
    rayRows.back().build = row;
  }

  printBuildTable(buildRows, o.threads, o.reps);
  printRayTable(rayRows, o.threads, o.reps);
  printShapeTable(rayRows, o.threads, o.reps);
  const bool ok = printSanity(rayRows);
  std::printf("\ntotal wall time %.1f s; load average at the end %s\n", since(programStart),
              loadAverage().c_str());
  if (!ok) std::fprintf(stderr, "bench_glyphs: sanity check failed (see above)\n");
  return ok ? 0 : 3;
}

// ---------------------------------------------------------------------------------------------
// Tachyon comparison mode: a full-Renderer image, and a Tachyon scene of the same spheres.

// Tachyon's camera is left-handed (right = up × view) where glyphtrace's is right-handed
// (right = view × up), so the same numbers would give a mirrored image. The scene file mirrors
// the whole world (x -> -x): the mirror image of the mirrored world is glyphtrace's image.
void writeTachyonScene(const std::filesystem::path& path, const GlyphSet& g, const View& v,
                       const Options& o) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path.string());
  const glm::vec3 mirror(-1.0f, 1.0f, 1.0f);
  const glm::vec3 eye = v.eye * mirror;
  const glm::vec3 view = glm::normalize(v.lookAt - v.eye) * mirror;
  const glm::vec3 up = v.up * mirror;
  // Tachyon's image plane is 1/zoom high at distance 1: zoom = 1 / (2 tan(fov/2)).
  const double zoom = 0.5 / std::tan(kFovDegrees * 0.5 * 3.14159265358979323846 / 180.0);
  std::fprintf(f,
               "# bench_glyphs --tachyon: %zu spheres, %dx%d, %d AO samples, 1 sample/pixel.\n"
               "# World mirrored in x to match glyphtrace's right-handed camera.\n"
               "# Tachyon AO rays are unbounded (maxdist FHUGE): there is no distance setting.\n"
               "BEGIN_SCENE\n"
               "RESOLUTION %d %d\n"
               "SHADER_MODE FULL\n"
               "  AMBIENT_OCCLUSION\n"
               "    AMBIENT_COLOR 1 1 1\n"
               "    RESCALE_DIRECT 0\n"
               "    SAMPLES %d\n"
               "END_SHADER_MODE\n"
               "CAMERA\n"
               "  PROJECTION PERSPECTIVE\n"
               "  ZOOM %.9g\n"
               "  ASPECTRATIO 1\n"
               "  ANTIALIASING 0\n"
               "  RAYDEPTH 6\n"
               "  CENTER %.9g %.9g %.9g\n"
               "  VIEWDIR %.9g %.9g %.9g\n"
               "  UPDIR %.9g %.9g %.9g\n"
               "END_CAMERA\n"
               "BACKGROUND 1 1 1\n"
               "TEXDEF glyph AMBIENT 0 DIFFUSE 1 SPECULAR 0 OPACITY 1 COLOR %g %g %g "
               "TEXFUNC 0\n",
               g.count(), o.width, o.height, o.aoSamples, o.width, o.height, o.aoSamples, zoom,
               eye.x, eye.y, eye.z, view.x, view.y, view.z, up.x, up.y, up.z, kTachyonGrey,
               kTachyonGrey, kTachyonGrey);
  for (std::size_t i = 0; i < g.count(); ++i) {
    const glm::vec3 c = g.center[i] * mirror;
    std::fprintf(f, "SPHERE CENTER %.9g %.9g %.9g RAD %.9g glyph\n", c.x, c.y, c.z, g.size[i]);
  }
  std::fprintf(f, "END_SCENE\n");
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path.string());
}

int runTachyonMode(const Options& o) {
  namespace fs = std::filesystem;
  const fs::path dir(o.tachyonDir);
  fs::create_directories(dir);
  GlyphSet glyphs = makeGlyphs(o.glyphs);
  // Tachyon's TEXDEF COLOR, linear; the glyph set stores it as sRGB8 (within half a step).
  glyphs.color.assign(glyphs.count(),
                      gt::scene::packColor(glm::vec3(static_cast<float>(kTachyonGrey)), 1.0f));
  const View view = makeView(o.glyphs);
  const gt::tracer::Camera camera = makeCamera(view, o.width, o.height);

  const auto writeStart = Clock::now();
  if (o.writeDat) writeTachyonScene(dir / "scene.dat", glyphs, view, o);
  const double writeSeconds = since(writeStart);

  gt::frame::GlyphGeometryParams params;
  params.shape = GlyphShape::Sphere;
  std::vector<double> buildTimes, renderTimes;
  std::unique_ptr<gt::tracer::EmbreeScene> scene;
  for (int r = 0; r < o.reps; ++r) {
    scene.reset();
    scene = std::make_unique<gt::tracer::EmbreeScene>(glyphs, params, o.threads);
    buildTimes.push_back(scene->buildSeconds());
  }

  gt::frame::ShadingSettings shading;
  shading.texture = gt::materials::TextureKind::Diffuse;  // base colour, lit: AO only
  shading.ambient = 1.0f;                                 // colour = base · AO visibility
  shading.aoSamples = o.aoSamples;
  shading.aoDistance = o.aoDistance;
  shading.aoStrength = 1.0f;
  shading.aoError = o.aoError;
  shading.aoMinSamples = o.aoMinSamples;
  shading.lightIntensity = 0.0f;  // no direct light: Tachyon's scene has none either
  shading.shadows = false;
  shading.background = glm::vec3(1.0f);
  const gt::tracer::Sampler sampler(kSeed);
  const gt::tracer::Integrator integrator(*scene, shading, sampler);
  const gt::tracer::PixelFilter filter(gt::scene::PixelFilter::Box, 0.5f);
  gt::tracer::RenderSettings rs;
  rs.width = o.width;
  rs.height = o.height;
  rs.samples = 1;
  rs.threads = o.threads;
  const gt::tracer::Renderer renderer(camera, integrator, filter, sampler, rs);

  std::unique_ptr<gt::tracer::ImageFilm> film;
  std::uint64_t rays = 0;
  for (int r = 0; r < o.reps; ++r) {
    film = std::make_unique<gt::tracer::ImageFilm>(o.width, o.height);
    const gt::tracer::RenderStats stats = renderer.render(*film);
    renderTimes.push_back(stats.seconds);
    rays = stats.rays;
  }
  gt::tracer::ImageMetadata meta;
  meta.version = "bench";
  meta.seed = kSeed;
  // PNG to look at; EXR (linear, like Tachyon's output) to compare pixel values.
  gt::tracer::writeImage(dir / "glyphtrace.png", *film, {}, meta);
  gt::tracer::writeImage(dir / "glyphtrace.exr", *film, {}, meta);

  std::uint64_t hitPixels = 0;
  for (int y = 0; y < o.height; ++y) {
    for (int x = 0; x < o.width; ++x) hitPixels += film->at(x, y).id != gt::tracer::kBackgroundId;
  }
  const Stat build = summarise(buildTimes);
  const Stat render = summarise(renderTimes);
  // key=value lines for bench/compare_tachyon.sh.
  std::printf(
      "glyphs=%zu\nwidth=%d\nheight=%d\nao_samples=%d\nao_distance=%g\nthreads=%d\nreps=%d\n",
      glyphs.count(), o.width, o.height, o.aoSamples, o.aoDistance, o.threads, o.reps);
  std::printf("dat_write_seconds=%.3f\n", writeSeconds);
  std::printf("glyphtrace_build_best=%.4f\nglyphtrace_build_median=%.4f\n", build.best,
              build.median);
  std::printf("glyphtrace_render_best=%.4f\nglyphtrace_render_median=%.4f\n", render.best,
              render.median);
  std::printf("glyphtrace_rays=%llu\nglyphtrace_hit_pixels=%llu\n",
              static_cast<unsigned long long>(rays), static_cast<unsigned long long>(hitPixels));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parseOptions(argc, argv);
    return o.tachyonDir.empty() ? runBenchmark(o) : runTachyonMode(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_glyphs: %s\n", e.what());
    return 1;
  }
}
