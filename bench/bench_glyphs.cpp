// bench_glyphs: BVH build time, memory per glyph and ray throughput of the glyph path
// (EmbreeScene: one RTC_GEOMETRY_TYPE_USER geometry) against Embree's built-in sphere primitive
// (RTC_GEOMETRY_TYPE_SPHERE_POINT) on the same glyphs and the same rays; and, with --tachyon DIR,
// a full-Renderer image plus a Tachyon scene file of the same spheres, camera and AO settings
// (bench/compare_tachyon.sh times both). docs/performance.md records the figures.
//
//   bench_glyphs [--glyphs N] [--width W] [--height H] [--ao-samples S] [--threads T]
//                [--reps R] [--quick] [--no-builtin] [--shape sphere|ellipsoid|both]
//   bench_glyphs --tachyon DIR [--glyphs N] [--width W] [--height H] [--ao-samples S]
//                [--threads T] [--reps R] [--ao-distance D|inf] [--no-dat]
//
// Scene: N glyphs on the first N points of an n³ lattice (n = ceil(cbrt N), spacing 1), each
// jittered by up to ±0.25 per axis, radius (major radius for ellipsoids) uniform in [0.25, 0.5]
// (glyph size 0.5 · spacing, scaled by a magnitude in [0.5, 1]), direction uniform on the sphere.
// Neighbours touch or overlap, as in a dense glyph volume. Pinhole camera, 40° vertical field of
// view, looking at the centre of the cube from outside a corner.
//
// Ray test: one primary ray per pixel centre; for every hit of the glyph path, S AO rays
// (cosine-weighted hemisphere around the normal, directions from the Sampler exactly as
// Integrator::ambientVisibility draws them), up to 4 · glyph size. The rays are generated once and
// stored, so timings cover tracing only, and the glyph path and the built-in spheres trace the
// very same rays. The glyph path skips its own glyph (ignoreGlyph, tnear 0); the built-in
// spheres cannot skip a primitive without a filter callback, so their AO rays start at
// tnear = 1e-3 (world units; radii are 0.25..0.5) instead.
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

struct Options {
  std::size_t glyphs = 1000000;
  int width = 960;
  int height = 540;
  int aoSamples = 16;
  int threads = 0;  // 0: hardware threads
  int reps = 3;
  bool quick = false;
  bool builtin = true;
  bool sphere = true;
  bool ellipsoid = true;
  std::string tachyonDir;    // non-empty: comparison mode
  bool writeDat = true;      // --no-dat: keep DIR/scene.dat from an earlier run
  float aoDistance = -1.0f;  // < 0: 4 · glyph size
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
               "  --shape sphere|ellipsoid|both   glyph shapes to test (default both)\n"
               "  --no-builtin        skip Embree's built-in spheres\n"
               "  --quick             CI size: 64000 glyphs, 320x180, 8 AO samples\n"
               "  --no-dat            with --tachyon: keep DIR/scene.dat from an earlier run\n");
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
      const std::string s = next();
      o.sphere = s == "sphere" || s == "both";
      o.ellipsoid = s == "ellipsoid" || s == "both";
      if (!o.sphere && !o.ellipsoid) usage("--shape takes sphere, ellipsoid or both");
    } else if (a == "--tachyon") {
      o.tachyonDir = next();
    } else if (a == "--no-dat") {
      o.writeDat = false;
    } else if (a == "--ao-distance") {
      const std::string s = next();
      o.aoDistance = s == "inf" ? std::numeric_limits<float>::infinity() : std::stof(s);
    } else if (a == "-h" || a == "--help") {
      usage(nullptr);
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  if (o.quick) {  // CI-sized: well under 10 s on 2 cores
    if (!glyphsGiven) o.glyphs = 64000;
    if (!sizeGiven) {
      o.width = 320;
      o.height = 180;
    }
    if (!aoGiven) o.aoSamples = 8;
    if (!repsGiven) o.reps = 3;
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

// The runs of one pass (say, AO rays on 2 threads) for the glyph path and for built-in spheres.
// Runs alternate glyph, built-in, glyph, built-in, ... so that a burst of load from other
// processes on a shared machine hits both about equally, and run r of one is compared with run
// r of the other.
struct PairedPass {
  std::uint64_t rays = 0;
  int threads = 1;
  std::vector<Timing> glyph, builtin;
  std::uint64_t glyphCount = 0, builtinCount = 0;  // hits or occluded rays (same every run)
  bool countsChanged = false;
};

PairedPass runPaired(std::size_t n, int threads, int reps, const Body& glyph, const Body* builtin) {
  PairedPass p;
  p.rays = n;
  p.threads = threads;
  for (int r = 0; r < reps; ++r) {
    Timing t;
    const std::uint64_t g = runLoop(n, threads, glyph, &t);
    p.countsChanged |= r > 0 && g != p.glyphCount;
    p.glyphCount = g;
    p.glyph.push_back(t);
    if (builtin != nullptr) {
      const std::uint64_t b = runLoop(n, threads, *builtin, &t);
      p.countsChanged |= r > 0 && b != p.builtinCount;
      p.builtinCount = b;
      p.builtin.push_back(t);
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

// Throughput ratio glyph / built-in: {best vs best, median of the per-pair ratios}.
Stat ratio(const PairedPass& p) {
  std::vector<double> g, b, pairs;
  for (std::size_t r = 0; r < p.glyph.size(); ++r) {
    g.push_back(p.glyph[r].wall);
    b.push_back(p.builtin[r].wall);
    pairs.push_back(p.builtin[r].wall / p.glyph[r].wall);
  }
  const Stat pr = summarise(pairs);
  return {summarise(b).best / summarise(g).best, pr.median};
}

double cpuRatio(const PairedPass& p) {
  return cpuRate(p.glyph, p.rays) / cpuRate(p.builtin, p.rays);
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

struct ShapeResult {
  std::string name;
  PairedPass primary1, primaryN, ao1, aoN;
  bool hasBuiltin = false;
  std::uint64_t primaryMismatch = 0;  // pixels whose nearest glyph differs
  std::uint64_t aoMismatch = 0;       // AO rays whose occluded bit differs
  std::uint64_t aoSelfHits = 0;       // ... because the built-in ray hit its own sphere
};

void printRayTable(const std::vector<ShapeResult>& rows, int threads, int reps) {
  std::printf(
      "\nRay throughput, Mrays/s per thread, wall clock (best / median of %d; runs of the glyph\n"
      "path and of built-in spheres alternate)\n",
      reps);
  const std::string nthr = std::to_string(threads) + " thr, per thr";
  std::printf("  %-24s %16s %17s %16s %17s\n", "geometry", "primary 1 thr", nthr.c_str(),
              "AO 1 thr", nthr.c_str());
  const auto line = [](const char* name, Stat a, Stat b, Stat c, Stat d, const char* tail) {
    std::printf("  %-24s %7.3f / %6.3f  %7.3f / %6.3f  %7.3f / %6.3f  %7.3f / %6.3f%s\n", name,
                a.best, a.median, b.best, b.median, c.best, c.median, d.best, d.median, tail);
  };
  for (const auto& r : rows) {
    const std::string g = r.name + ", glyph (user)";
    line(g.c_str(), rate(r.primary1.glyph, r.primary1.rays, 1),
         rate(r.primaryN.glyph, r.primaryN.rays, threads), rate(r.ao1.glyph, r.ao1.rays, 1),
         rate(r.aoN.glyph, r.aoN.rays, threads), "");
    if (!r.hasBuiltin) continue;
    const std::string b = r.name + ", built-in";
    line(b.c_str(), rate(r.primary1.builtin, r.primary1.rays, 1),
         rate(r.primaryN.builtin, r.primaryN.rays, threads), rate(r.ao1.builtin, r.ao1.rays, 1),
         rate(r.aoN.builtin, r.aoN.rays, threads), "");
    line("ratio glyph / built-in", ratio(r.primary1), ratio(r.primaryN), ratio(r.ao1), ratio(r.aoN),
         "  (target >= 0.9)");
  }
  std::printf(
      "  ratio: best vs best / median of the per-pair ratios. Same rays, so the ratio of\n"
      "  throughputs is the inverse ratio of times.\n");

  std::printf(
      "\nSingle thread, from thread CPU time (best of %d; not slowed by being descheduled)\n",
      reps);
  std::printf("  %-24s %12s %12s\n", "geometry", "primary", "AO");
  for (const auto& r : rows) {
    const std::string g = r.name + ", glyph (user)";
    std::printf("  %-24s %12.3f %12.3f\n", g.c_str(), cpuRate(r.primary1.glyph, r.primary1.rays),
                cpuRate(r.ao1.glyph, r.ao1.rays));
    if (!r.hasBuiltin) continue;
    const std::string b = r.name + ", built-in";
    std::printf("  %-24s %12.3f %12.3f\n", b.c_str(), cpuRate(r.primary1.builtin, r.primary1.rays),
                cpuRate(r.ao1.builtin, r.ao1.rays));
    std::printf("  %-24s %12.3f %12.3f\n", "ratio glyph / built-in", cpuRatio(r.primary1),
                cpuRatio(r.ao1));
  }
  std::printf(
      "\nCPU time / (wall time x %d threads) in the %d-thread passes, median (below 100%%:\n"
      "other processes took the cores, and per-thread figures above are low)\n",
      threads, threads);
  for (const auto& r : rows) {
    std::printf("  %-24s primary %3.0f%%   AO %3.0f%%\n", (r.name + ", glyph (user)").c_str(),
                100.0 * utilisation(r.primaryN.glyph, threads),
                100.0 * utilisation(r.aoN.glyph, threads));
    if (!r.hasBuiltin) continue;
    std::printf("  %-24s primary %3.0f%%   AO %3.0f%%\n", (r.name + ", built-in").c_str(),
                100.0 * utilisation(r.primaryN.builtin, threads),
                100.0 * utilisation(r.aoN.builtin, threads));
  }
}

// Returns false when a count changed between runs, or the glyph path and the built-in spheres
// disagree on more than 0.1 % of the primary rays or (own-sphere hits aside) of the AO rays.
bool printSanity(const std::vector<ShapeResult>& rows) {
  bool ok = true;
  std::printf(
      "\nSanity (hit and occlusion counts must not change between runs or thread counts)\n");
  for (const auto& r : rows) {
    const PairedPass& p = r.primary1;
    const PairedPass& a = r.ao1;
    const bool changed = r.primary1.countsChanged || r.primaryN.countsChanged ||
                         r.ao1.countsChanged || r.aoN.countsChanged ||
                         r.primary1.glyphCount != r.primaryN.glyphCount ||
                         r.ao1.glyphCount != r.aoN.glyphCount ||
                         r.primary1.builtinCount != r.primaryN.builtinCount ||
                         r.ao1.builtinCount != r.aoN.builtinCount;
    std::printf(
        "  %-10s glyph path: %llu primary rays, %llu hits (%.1f%%); %llu AO rays, %llu occluded "
        "(%.2f%%)%s\n",
        r.name.c_str(), static_cast<unsigned long long>(p.rays),
        static_cast<unsigned long long>(p.glyphCount), 100.0 * p.glyphCount / p.rays,
        static_cast<unsigned long long>(a.rays), static_cast<unsigned long long>(a.glyphCount),
        a.rays ? 100.0 * a.glyphCount / a.rays : 0.0, changed ? "  COUNTS CHANGED!" : "");
    ok &= !changed;
    if (!r.hasBuiltin) continue;
    ok &= r.primaryMismatch * 1000 <= p.rays && (r.aoMismatch - r.aoSelfHits) * 1000 <= a.rays;
    std::printf(
        "  %-10s built-in:   %llu hits (%+lld), %llu pixels with a different nearest glyph; "
        "%llu occluded (%+lld)\n",
        "", static_cast<unsigned long long>(p.builtinCount),
        static_cast<long long>(p.builtinCount) - static_cast<long long>(p.glyphCount),
        static_cast<unsigned long long>(r.primaryMismatch),
        static_cast<unsigned long long>(a.builtinCount),
        static_cast<long long>(a.builtinCount) - static_cast<long long>(a.glyphCount));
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

ShapeResult rayTest(const Options& o, const std::string& name, const gt::tracer::EmbreeScene& scene,
                    const BuiltinSpheres* builtin, const std::vector<Ray>& primary) {
  ShapeResult res;
  res.name = name;
  res.hasBuiltin = builtin != nullptr;
  const std::size_t np = primary.size();
  const int T = o.threads;
  constexpr float kInf = std::numeric_limits<float>::infinity();

  std::vector<std::optional<gt::tracer::TraceHit>> hits(np);
  std::vector<std::uint32_t> ids(np);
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
  const Body* bp = builtin != nullptr ? &builtinPrimary : nullptr;
  res.primary1 = runPaired(np, 1, o.reps, glyphPrimary, bp);
  res.primaryN = runPaired(np, T, o.reps, glyphPrimary, bp);
  if (builtin != nullptr) {
    for (std::size_t i = 0; i < np; ++i) {
      res.primaryMismatch += (hits[i] ? hits[i]->glyph : gt::tracer::kNoGlyph) != ids[i];
    }
  }

  const std::vector<AoRay> ao = aoRays(primary, hits, o.aoSamples);
  const std::size_t na = ao.size();
  const float aoDist = o.aoDistance;
  std::vector<std::uint8_t> glyphOccluded(na), builtinOccluded(na);
  const Body glyphAo = [&](std::size_t b, std::size_t e) {
    std::uint64_t c = 0;
    for (std::size_t i = b; i < e; ++i) {
      glyphOccluded[i] = scene.occluded(ao[i].ray, 0.0f, aoDist, ao[i].glyph);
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
  const Body* ba = builtin != nullptr ? &builtinAo : nullptr;
  res.ao1 = runPaired(na, 1, o.reps, glyphAo, ba);
  res.aoN = runPaired(na, T, o.reps, glyphAo, ba);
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
  std::printf(
      "scene: %zu glyphs on a %d^3 lattice (spacing 1, jitter +-%.2f), radius %.2f..%.2f, random\n"
      "       directions; ellipsoids: major radius as above, minor = 0.35 major\n",
      o.glyphs, side, kJitter, 0.5f * kGlyphSize, kGlyphSize);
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

  std::vector<BuildRow> buildRows;
  std::vector<ShapeResult> rayRows;

  std::unique_ptr<BuiltinSpheres> builtin;
  if (o.sphere && o.builtin) {
    std::vector<double> times;
    for (int r = 0; r < o.reps; ++r) {
      builtin.reset();
      builtin = std::make_unique<BuiltinSpheres>(glyphs, o.threads);
      times.push_back(builtin->buildSeconds());
    }
    buildRows.push_back({"sphere, built-in", summarise(times), builtin->vertexBytes() / n,
                         builtin->peakBytes() / n, builtin->currentBytes() / n});
  }

  for (const GlyphShape shape : {GlyphShape::Sphere, GlyphShape::Ellipsoid}) {
    const bool isSphere = shape == GlyphShape::Sphere;
    if (isSphere ? !o.sphere : !o.ellipsoid) continue;
    gt::tracer::GlyphGeometryParams params;
    params.shape = shape;
    std::unique_ptr<gt::tracer::EmbreeScene> scene;
    std::vector<double> times;
    for (int r = 0; r < o.reps; ++r) {
      scene.reset();
      scene = std::make_unique<gt::tracer::EmbreeScene>(glyphs, params, o.threads);
      times.push_back(scene->buildSeconds());
    }
    const std::string name = isSphere ? "sphere" : "ellipsoid";
    buildRows.push_back({name + ", glyph (user)", summarise(times), glyphs.bytes() / n,
                         scene->peakEmbreeBytes() / n, scene->currentEmbreeBytes() / n});
    std::printf("  ... %s built, tracing\n", name.c_str());
    std::fflush(stdout);
    rayRows.push_back(rayTest(o, name, *scene, isSphere ? builtin.get() : nullptr, primary));
  }

  printBuildTable(buildRows, o.threads, o.reps);
  printRayTable(rayRows, o.threads, o.reps);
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
  const GlyphSet glyphs = makeGlyphs(o.glyphs);
  const View view = makeView(o.glyphs);
  const gt::tracer::Camera camera = makeCamera(view, o.width, o.height);

  const auto writeStart = Clock::now();
  if (o.writeDat) writeTachyonScene(dir / "scene.dat", glyphs, view, o);
  const double writeSeconds = since(writeStart);

  gt::tracer::GlyphGeometryParams params;
  params.shape = GlyphShape::Sphere;
  std::vector<double> buildTimes, renderTimes;
  std::unique_ptr<gt::tracer::EmbreeScene> scene;
  for (int r = 0; r < o.reps; ++r) {
    scene.reset();
    scene = std::make_unique<gt::tracer::EmbreeScene>(glyphs, params, o.threads);
    buildTimes.push_back(scene->buildSeconds());
  }

  gt::tracer::ShadingSettings shading;
  shading.texture = gt::materials::TextureKind::Diffuse;  // base colour, lit: AO only
  shading.ambient = 1.0f;                                 // colour = base · AO visibility
  shading.coloring.constant = glm::vec3(kTachyonGrey);    // Tachyon's TEXDEF COLOR
  shading.aoSamples = o.aoSamples;
  shading.aoDistance = o.aoDistance;
  shading.aoStrength = 1.0f;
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
