// bench_context: what each kind of context object (frame/context.h) costs the ambient-occlusion
// rays of a glyph scene, as AO rays per second relative to the glyphs alone, measured in the
// same run; with each variant's BVH build time, Embree memory and context primitive count.
// docs/performance.md records the figures.
//
//   bench_context [--width W] [--height H] [--repeats R] [--threads T] [--ao-samples S]
//                 [--scene FILE] [--quick] [--probes]
//
// | option       | default             | meaning                                            |
// |--------------|---------------------|----------------------------------------------------|
// | --width      | 480                 | image width (primary rays, one per pixel centre)   |
// | --height     | 270                 | image height                                       |
// | --repeats    | 9                   | rounds of every measurement (--reps: the same)     |
// | --threads    | all                 | threads of the parallel passes and of the builds   |
// | --ao-samples | the scene's (16)    | AO rays per shading point                          |
// | --scene      | examples/basin.toml | the scene; it must have basin.toml's context       |
// | --quick      |                     | 160x90, 4 AO samples, 2 repeats: a CI-sized run    |
// | --probes     |                     | add the probe variants below                       |
//
// Scene: examples/basin.toml (loaded with scene::loadScene, output size overridden), prepared
// once with frame::prepareFrame: its glyphs (dipole ellipsoids), and every context object
// below, built by frame::buildContext. The variants share those very glyphs and objects; each
// gets its own EmbreeScene with the glyphs and a subset of the objects:
//   glyphs only              no context (the reference)
//   isosurface, opaque       basin.toml's vs = 2500 m/s surface with opacity 1
//   isosurface, 0.45         the same surface at basin.toml's opacity 0.45
//   kelp lattice             basin.toml's [[context.lattice]] (kelp, density 10, radius 0.1)
//   full lattice             the same with kind = "full"
//   slice                    basin.toml's [[context.slice]] (z = 600 m, |v| through magma)
//   box                      basin.toml's [context.box]
//   colour plane             a [[context.plane]] of one colour (kind "color") one glyph size
//                            below the grid's floor, reaching a quarter of the grid's extent
//                            beyond it in x and y (a ground or map plane under the basin)
//   all                      basin.toml's own set (isosurface 0.45, kelp, slice, box) + plane
// and, with --probes, variants that tell a geometry type's fixed cost from its primitives':
//   1 far triangle / segment / quad   one primitive of that Embree type, a glyph size across,
//                            ten grid heights above the grid, where no ray meets it
//   box, edges cut in 100    the box with each edge cut into 100 segments (short, tight
//                            boxes) instead of one long one
//
// What is timed: Integrator::ambientVisibility only (S cosine-weighted AO rays of one shading
// point up to lighting.ao.distance, Sobol' directions, transparency coins, EmbreeScene::
// occluded), over a fixed list of shading points found before the clock starts. Primary rays,
// texturing and shadow rays are not timed. Two lists per variant:
//   same rays  the glyphs-only scene's shading points (the nearest glyph at every pixel centre,
//              camera sample 0), traced in each variant's BVH: the very same AO rays, so the
//              ratio is one of times, and what it shows is the cost of the context objects
//              as occluders (BVH depth, Embree's triangle / curve / quad tests, the context
//              filter on every candidate, transparency coins).
//   own hits   the variant's own shading points: every surface the integrator shades for camera
//              sample 0 at each pixel centre: the nearest one where all is opaque, every
//              composited layer (up to the transmittance cut-off) where something is
//              semi-transparent; context surfaces included, unlit ("flat") ones left out as the
//              integrator leaves them. The ray sets differ, so the ratio is one of rays/s.
// Runs alternate: glyphs only, variant 1, glyphs only, variant 2, ... and every ratio is the
// variant's run against the glyphs-only run just before it (best vs best / median of those
// per-pair ratios). Rays/s = shading points × S / wall seconds; on T threads, per thread.
//
// The run fails (exit 3) when an AO result changes between runs or thread counts, when the same
// AO rays see more sky with context objects than without (occluders only ever add), or when, on
// every 7th pixel, the AO visibility Integrator::shade reports differs from that of the shading
// point timed for the pixel's nearest surface; so --quick is a test as well as a timing.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <time.h>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include "frame/context.h"
#include "geometry/ray.h"
#include "materials/textures.h"
#include "scene/scene.h"
#include "scene/scene_parser.h"
#include "tracer/camera.h"
#include "tracer/embree_scene.h"
#include "tracer/integrator.h"
#include "tracer/pipeline.h"
#include "tracer/sampler.h"

#ifndef GT_EXAMPLES_DIR
#define GT_EXAMPLES_DIR "examples"
#endif

namespace {

using gt::frame::ContextObject;
using gt::geometry::Ray;
using gt::tracer::EmbreeScene;
using gt::tracer::Integrator;
using gt::tracer::SpawnPoint;
using Clock = std::chrono::steady_clock;

// The colour plane: this far beyond the grid in x and y (a fraction of its extent), one glyph
// size below its floor.
constexpr double kPlaneMargin = 0.25;
const glm::dvec3 kPlaneColor{0.55, 0.60, 0.50};
// The integrator's transmittance cut-off (tracer/integrator.cpp): below it a camera ray stops.
constexpr float kOpaqueEnough = 1.0f / 65536.0f;
// The integrator cross-check shades every this many-th pixel (a prime, so not whole columns).
constexpr std::size_t kCheckStride = 7;
// --probes: the box's edges cut into this many segments each.
constexpr int kProbePieces = 100;

struct Options {
  int width = 480;
  int height = 270;
  int reps = 9;
  int threads = 0;     // 0: hardware threads
  int aoSamples = -1;  // < 0: the scene's
  std::string scene = GT_EXAMPLES_DIR "/basin.toml";
  bool quick = false;
  bool probes = false;
};

[[noreturn]] void usage(const char* message) {
  std::FILE* out = message != nullptr ? stderr : stdout;
  if (message != nullptr) std::fprintf(out, "bench_context: %s\n", message);
  std::fprintf(out,
               "usage: bench_context [options]\n"
               "  --width W --height H  image (default 480x270; 1 primary ray per pixel centre)\n"
               "  --repeats R         rounds of every measurement (default 9; --reps too)\n"
               "  --threads T         threads of the parallel passes and builds (default: all)\n"
               "  --ao-samples S      AO rays per shading point (default: the scene's)\n"
               "  --scene FILE        scene with basin.toml's context (default %s)\n"
               "  --quick             CI size: 160x90, 4 AO samples, 2 repeats\n"
               "  --probes            add the probe variants (see the head of bench_context.cpp)\n",
               GT_EXAMPLES_DIR "/basin.toml");
  std::exit(message != nullptr ? 2 : 0);
}

int positive(const std::string& flag, const std::string& value) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || v <= 0) usage((flag + " needs a positive integer").c_str());
  return v;
}

Options parseOptions(int argc, char** argv) {
  Options o;
  bool sizeGiven = false, repsGiven = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    if (a == "--width") {
      o.width = positive(a, next());
      sizeGiven = true;
    } else if (a == "--height") {
      o.height = positive(a, next());
      sizeGiven = true;
    } else if (a == "--repeats" || a == "--reps") {
      o.reps = positive(a, next());
      repsGiven = true;
    } else if (a == "--threads") {
      o.threads = positive(a, next());
    } else if (a == "--ao-samples") {
      o.aoSamples = positive(a, next());
    } else if (a == "--scene") {
      o.scene = next();
    } else if (a == "--quick") {
      o.quick = true;
    } else if (a == "--probes") {
      o.probes = true;
    } else if (a == "-h" || a == "--help") {
      usage(nullptr);
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  if (o.quick) {
    if (!sizeGiven) {
      o.width = 160;
      o.height = 90;
    }
    if (o.aoSamples < 0) o.aoSamples = 4;
    if (!repsGiven) o.reps = 2;  // two: enough to see a result change between runs
  }
  if (o.threads <= 0)
    o.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (o.aoSamples > 65535) usage("--ao-samples: at most 65535");
  return o;
}

// ---------------------------------------------------------------------------------------------
// Statistics and loops (as bench_glyphs)

struct Stat {
  double best = 0.0, median = 0.0;
};

// Best = smallest; the median of an even count is the upper middle value.
Stat smallest(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v.front(), v[v.size() / 2]};
}

// Best = largest (rates, ratios); the median as above.
Stat largest(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v.back(), v[v.size() / 2]};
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

// body(begin, end) -> count over [0, n): on the calling thread alone (threads 1, no TBB) or in
// `arena`. Returns the summed count.
std::uint64_t runLoop(std::size_t n, int threads, tbb::task_arena& arena, const Body& body,
                      Timing* t) {
  if (threads <= 1) {
    const double cpu0 = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    const auto start = Clock::now();
    const std::uint64_t count = body(0, n);
    t->wall = since(start);
    t->cpu = cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - cpu0;
    return count;
  }
  std::atomic<std::uint64_t> count{0};
  // Wake the workers before the clock starts.
  arena.execute([] { tbb::parallel_for(0, 1024, [](int) {}); });
  const double cpu0 = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
  const auto start = Clock::now();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256),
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

std::string cpuModel() {
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------
// Scene and variants

// One shading point as the integrator's light() sees it: where its AO rays start, the normal
// facing the viewer, and the pixel that keys its directions and coins.
struct ShadingPoint {
  SpawnPoint from;
  glm::vec3 normal;
  std::uint64_t pixel;
};

// What a variant's AO pass produced, run after run.
struct Pass {
  std::vector<Timing> runs;
  std::vector<Timing> reference;  // the glyphs-only run just before each (same thread count)
  std::uint64_t open = 0;         // unoccluded rays, every run alike
  bool counted = false;
  bool changed = false;
  std::vector<std::uint16_t> perPoint;  // unoccluded rays of each shading point, last run
};

enum PassKind { kSameRays = 0, kOwnHits = 1 };

struct Variant {
  std::string name;
  std::vector<ContextObject> objects;
  std::unique_ptr<EmbreeScene> scene;
  std::unique_ptr<Integrator> integrator;
  std::vector<double> buildSeconds;
  std::size_t embreeBytes = 0;
  std::vector<ShadingPoint> own;
  std::vector<std::int32_t> firstOfPixel;  // own[] index of a pixel's nearest surface, or -1
  std::size_t ownOnContext = 0;
  Pass pass[2][2];  // [PassKind][0: 1 thread, 1: T threads]
};

std::size_t primitivesOf(const ContextObject& o) {
  switch (o.kind) {
    case ContextObject::Kind::Mesh:
      return o.mesh.triangleCount();
    case ContextObject::Kind::Tubes:
      return o.radius > 0.0f ? o.tubes.segmentStarts.size() : 0;
    case ContextObject::Kind::Quad:
      return 1;
  }
  return 0;
}

std::string primitiveText(const std::vector<ContextObject>& objects) {
  std::size_t tris = 0, segs = 0, quads = 0;
  for (const ContextObject& o : objects) {
    const std::size_t n = primitivesOf(o);
    switch (o.kind) {
      case ContextObject::Kind::Mesh:
        tris += n;
        break;
      case ContextObject::Kind::Tubes:
        segs += n;
        break;
      case ContextObject::Kind::Quad:
        quads += n;
        break;
    }
  }
  std::string s;
  const auto add = [&](std::size_t n, const char* what) {
    if (n == 0) return;
    s += (s.empty() ? "" : " + ") + std::to_string(n) + " " + what;
  };
  add(tris, "tri");
  add(segs, "seg");
  add(quads, quads == 1 ? "quad" : "quads");
  return s.empty() ? "0" : s;
}

const ContextObject& find(const std::vector<ContextObject>& objects, const std::string& label) {
  for (const ContextObject& o : objects) {
    if (o.label == label) return o;
  }
  throw std::runtime_error("the prepared frame has no " + label);
}

// Every surface Integrator::shade lights for camera sample 0 of each pixel centre, in the
// order it meets them (tracer/integrator.cpp: shade, shadeGlyph, shadeContext).
void findShadingPoints(Variant& v, const gt::frame::ShadingSettings& shading,
                       const std::vector<Ray>& primary) {
  const EmbreeScene& scene = *v.scene;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  v.own.clear();
  v.firstOfPixel.assign(primary.size(), -1);
  v.ownOnContext = 0;
  for (std::size_t px = 0; px < primary.size(); ++px) {
    const Ray& ray = primary[px];
    std::array<gt::tracer::SurfaceId, gt::tracer::kMaxTransparentLayers> composited{};
    int layers = 0;
    float transmittance = 1.0f;
    while (layers < gt::tracer::kMaxTransparentLayers && transmittance > kOpaqueEnough) {
      const auto hit = scene.opaque() ? scene.intersect(ray, 0.0f, kInf)
                                      : scene.intersect(ray, 0.0f, kInf, gt::tracer::kNoGlyph,
                                                        composited.data(), layers);
      if (!hit) break;
      const glm::vec3 p = ray.origin + hit->t * ray.direction;
      if (hit->object == gt::tracer::kNoObject) {
        const bool lit =
            !hit->halo && !shading.flatGlyphs &&
            !(shading.edgeWidth > 0.0f && scene.edgeDistance(hit->glyph, p) < shading.edgeWidth) &&
            gt::materials::isLit(shading.texture);
        if (lit) {
          glm::vec3 n = hit->normal;
          if (glm::dot(n, ray.direction) > 0.0f) n = -n;
          if (layers == 0) v.firstOfPixel[px] = static_cast<std::int32_t>(v.own.size());
          v.own.push_back({scene.spawnAt(hit->glyph, p), n, px});
        }
      } else {
        const ContextObject& object = scene.context()[hit->object];
        if (object.lit) {
          const float side = glm::dot(hit->normal, ray.direction) > 0.0f ? -1.0f : 1.0f;
          const glm::vec3 facing = side * hit->normal;
          const glm::vec3 n = side * object.shadingNormal(hit->primitive, hit->uv, hit->normal);
          if (layers == 0) v.firstOfPixel[px] = static_cast<std::int32_t>(v.own.size());
          v.own.push_back({scene.spawnAt(*hit, p, facing), n, px});
          ++v.ownOnContext;
        }
      }
      if (scene.opaque()) break;
      transmittance *= 1.0f - scene.opacityOf(*hit);
      composited[static_cast<std::size_t>(layers++)] = hit->surface();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Reports

struct RateStats {
  Stat rate;              // Mrays/s (per thread), best / median
  Stat ratio;             // vs glyphs only: best vs best / median of the per-pair ratios
  double cpuRatio = 0.0;  // best vs best from CPU time
  double utilisation = 0.0;
};

double mrays(std::size_t points, int samples) {
  return static_cast<double>(points) * samples * 1e-6;
}

RateStats statsOf(const Pass& p, std::size_t points, std::size_t referencePoints, int samples,
                  int threads) {
  RateStats s;
  const double k = mrays(points, samples) / threads;
  const double kr = mrays(referencePoints, samples) / threads;
  std::vector<double> rates, refRates, pairs, cpu, refCpu, util;
  for (std::size_t r = 0; r < p.runs.size(); ++r) {
    rates.push_back(k / p.runs[r].wall);
    cpu.push_back(k * threads / p.runs[r].cpu);
    util.push_back(p.runs[r].cpu / (p.runs[r].wall * threads));
    if (r < p.reference.size()) {
      refRates.push_back(kr / p.reference[r].wall);
      refCpu.push_back(kr * threads / p.reference[r].cpu);
      pairs.push_back(rates.back() / refRates.back());
    }
  }
  s.rate = largest(rates);
  if (!pairs.empty()) {
    s.ratio = {s.rate.best / largest(refRates).best, largest(pairs).median};
    s.cpuRatio = largest(cpu).best / largest(refCpu).best;
  }
  s.utilisation = largest(util).median;
  return s;
}

// The glyphs-only reference: every run it made, in all the pairs.
RateStats referenceStats(const std::vector<Variant>& vs, int kind, int t, int samples,
                         int threads) {
  Pass all;
  for (std::size_t i = 1; i < vs.size(); ++i) {
    const Pass& p = vs[i].pass[kind][t];
    all.runs.insert(all.runs.end(), p.reference.begin(), p.reference.end());
  }
  return statsOf(all, vs[0].own.size(), 0, samples, threads);
}

std::string cell(Stat s, const char* format = "%.3f / %.3f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, s.best, s.median);
  return buf;
}

std::string percent(std::uint64_t part, std::uint64_t whole) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", whole > 0 ? 100.0 * part / whole : 0.0);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parseOptions(argc, argv);
    const auto programStart = Clock::now();
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    std::printf("machine: %s, %u hardware threads, load average %s\n", cpuModel().c_str(), hw,
                loadAverage().c_str());
    std::fflush(stdout);

    // The scene: basin.toml at the benchmark's size, with both lattice kinds.
    gt::scene::Scene scene = gt::scene::loadScene(
        o.scene,
        {{"output.width", std::to_string(o.width)}, {"output.height", std::to_string(o.height)}});
    gt::scene::ContextSettings& c = scene.context;
    if (c.isosurfaces.empty() || c.lattices.empty() || c.slices.empty() || !c.box.enabled)
      throw std::runtime_error(o.scene +
                               ": needs an isosurface, a lattice, a slice and a box (as "
                               "examples/basin.toml)");
    c.isosurfaces.resize(1);
    c.slices.resize(1);
    c.lattices.resize(1);
    c.lattices[0].kind = gt::scene::LatticeKind::Kelp;
    c.lattices.push_back(c.lattices[0]);
    c.lattices[1].kind = gt::scene::LatticeKind::Full;
    c.planes.clear();

    const auto prepStart = Clock::now();
    const gt::frame::PreparedFrame frame = gt::frame::prepareFrame(scene);
    const double prepSeconds = since(prepStart);
    if (!frame.data || !frame.data->grid) throw std::runtime_error("the data have no grid");

    // The colour plane under the grid, built as a scene's [[context.plane]] would be.
    const gt::scene::GridGeometry& g = *frame.data->grid;
    const glm::dvec3 lo = glm::min(g.origin, g.position(g.dims.x - 1, g.dims.y - 1, g.dims.z - 1));
    const glm::dvec3 hi = glm::max(g.origin, g.position(g.dims.x - 1, g.dims.y - 1, g.dims.z - 1));
    const double glyphSize = frame.resolved.glyphs.size.value_or(1.0);
    gt::scene::Scene withPlane = frame.resolved;
    withPlane.context = {};
    gt::scene::PlaneSettings plane;
    plane.kind = gt::scene::PlaneKind::Color;
    plane.color = kPlaneColor;
    const glm::dvec3 margin = kPlaneMargin * (hi - lo);
    plane.origin = {lo.x - margin.x, lo.y - margin.y, lo.z - glyphSize};
    plane.edgeU = {hi.x - lo.x + 2.0 * margin.x, 0.0, 0.0};
    plane.edgeV = {0.0, hi.y - lo.y + 2.0 * margin.y, 0.0};
    withPlane.context.planes.push_back(plane);
    const std::vector<ContextObject> planeObjects =
        gt::frame::buildContext(withPlane, *frame.data, frame.field);

    const std::vector<ContextObject>& pool = frame.context;
    const ContextObject& iso = find(pool, "context.isosurface[0]");
    ContextObject isoOpaque = iso;
    isoOpaque.opacity = 1.0f;
    const ContextObject& kelp = find(pool, "context.lattice[0]");
    const ContextObject& full = find(pool, "context.lattice[1]");
    const ContextObject& slice = find(pool, "context.slice[0]");
    const ContextObject& box = find(pool, "context.box");
    const ContextObject& quad = find(planeObjects, "context.plane[0]");
    char isoName[64];
    std::snprintf(isoName, sizeof isoName, "isosurface, opacity %.2g", iso.opacity);

    std::vector<Variant> vs(9);
    vs[0].name = "glyphs only";
    vs[1].name = "isosurface, opaque";
    vs[1].objects = {isoOpaque};
    vs[2].name = isoName;
    vs[2].objects = {iso};
    vs[3].name = "kelp lattice";
    vs[3].objects = {kelp};
    vs[4].name = "full lattice";
    vs[4].objects = {full};
    vs[5].name = "slice";
    vs[5].objects = {slice};
    vs[6].name = "bounding box";
    vs[6].objects = {box};
    vs[7].name = "colour plane";
    vs[7].objects = {quad};
    vs[8].name = "all (basin.toml + plane)";
    vs[8].objects = {iso, kelp, box, slice, quad};
    if (o.probes) {
      // One primitive of each Embree type, a glyph size across, far above the grid where no ray
      // meets it: what merely having that geometry type costs every ray. And the box with each
      // edge cut into kProbePieces segments: long thin segments against short ones.
      const glm::vec3 far =
          glm::vec3(0.5 * (lo + hi)) + glm::vec3(0.0f, 0.0f, 10.0 * (hi.z - lo.z));
      const auto gs = static_cast<float>(glyphSize);
      ContextObject tri;
      tri.kind = ContextObject::Kind::Mesh;
      tri.label = "probe.triangle";
      tri.mesh.positions = {far, far + glm::vec3(gs, 0.0f, 0.0f), far + glm::vec3(0.0f, gs, 0.0f)};
      tri.mesh.triangles = {{0, 1, 2}};
      ContextObject seg;
      seg.kind = ContextObject::Kind::Tubes;
      seg.label = "probe.segment";
      seg.radius = 0.1f * gs;
      seg.tubes.vertices = {far, far + glm::vec3(gs, 0.0f, 0.0f)};
      seg.tubes.segmentStarts = {0};
      seg.tubes.gridIndex = {0, 0};
      ContextObject square = quad;
      square.label = "probe.quad";
      square.quad.origin = far;
      square.quad.edgeU = {gs, 0.0f, 0.0f};
      square.quad.edgeV = {0.0f, gs, 0.0f};
      ContextObject pieces = box;
      pieces.label = "probe.box";
      pieces.tubes = {};
      for (const std::uint32_t start : box.tubes.segmentStarts) {
        const glm::vec3 a = box.tubes.vertices[start], b = box.tubes.vertices[start + 1];
        for (int k = 0; k < kProbePieces; ++k) {
          pieces.tubes.segmentStarts.push_back(
              static_cast<std::uint32_t>(pieces.tubes.vertices.size()));
          pieces.tubes.vertices.push_back(glm::mix(a, b, static_cast<float>(k) / kProbePieces));
          pieces.tubes.vertices.push_back(glm::mix(a, b, static_cast<float>(k + 1) / kProbePieces));
          pieces.tubes.gridIndex.insert(pieces.tubes.gridIndex.end(), {0, 0});
        }
      }
      const auto add = [&](const char* name, std::vector<ContextObject> objects) {
        vs.emplace_back();
        vs.back().name = name;
        vs.back().objects = std::move(objects);
      };
      add("probe: 1 far triangle", {tri});
      add("probe: 1 far segment", {seg});
      add("probe: 1 far quad", {square});
      add("probe: box, edges cut in 100", {pieces});
    }

    gt::frame::ShadingSettings shading = gt::frame::shadingSettingsFor(frame.resolved);
    if (o.aoSamples > 0) shading.aoSamples = o.aoSamples;
    const int S = shading.aoSamples;
    if (S <= 0 || S > 65535) throw std::runtime_error("the scene's AO is off (samples 0)");
    const gt::frame::GlyphGeometryParams params = gt::frame::geometryParamsFor(frame.resolved);
    const gt::tracer::Sampler sampler(frame.resolved.seed);
    const int T = o.threads;

    std::printf(
        "scene: %s at %dx%d: %zu glyphs (%s), frame prepared in %.2f s (data, filters, glyphs,\n"
        "       context); AO %d rays per shading point up to %g; %d thread(s) in the parallel\n"
        "       passes and the builds; %d repeats\n",
        o.scene.c_str(), o.width, o.height, frame.glyphs.count(),
        params.shape == gt::scene::GlyphShape::Ellipsoid ? "ellipsoids" : "glyphs", prepSeconds, S,
        static_cast<double>(shading.aoDistance), T, o.reps);
    std::printf(
        "timed: Integrator::ambientVisibility alone, over shading points found before the clock\n"
        "       starts (no primary rays, textures or shadow rays). \"same rays\": the glyphs-only\n"
        "       scene's shading points (nearest glyph at each pixel centre, camera sample 0)\n"
        "       traced in each variant's BVH. \"own hits\": each variant's own shading points\n"
        "       (every surface the integrator lights for camera sample 0 at each pixel centre,\n"
        "       all composited layers where something is semi-transparent). Runs alternate\n"
        "       glyphs only, variant, glyphs only, next variant, ...; a ratio is the variant's\n"
        "       AO rays/s over the glyphs-only run just before it.\n");
    std::fflush(stdout);

    // BVH builds, every variant in turn, `reps` rounds; the last scene of each is kept.
    for (int r = 0; r < o.reps; ++r) {
      for (Variant& v : vs) {
        v.integrator.reset();
        v.scene.reset();
        v.scene = std::make_unique<EmbreeScene>(frame.glyphs, params, T, v.objects);
        v.buildSeconds.push_back(v.scene->buildSeconds());
        v.embreeBytes = v.scene->currentEmbreeBytes();
      }
    }

    const gt::tracer::Camera camera(frame.resolved.camera, o.width, o.height);
    std::vector<Ray> primary;
    primary.reserve(static_cast<std::size_t>(o.width) * o.height);
    for (int y = 0; y < o.height; ++y) {
      for (int x = 0; x < o.width; ++x) {
        primary.push_back(
            camera.generateRay({static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f}));
      }
    }
    std::vector<std::string> problems;
    for (Variant& v : vs) {
      v.integrator = std::make_unique<Integrator>(*v.scene, shading, sampler);
      findShadingPoints(v, shading, primary);
      // What is timed is what the integrator does: on every kCheckStride-th pixel, the AO
      // visibility Integrator::shade reports (its nearest surface's) must be that of the
      // shading point found for it.
      std::size_t differ = 0;
      for (std::size_t px = 0; px < primary.size(); px += kCheckStride) {
        const float shaded = v.integrator->shade(primary[px], px, 0).aoVisibility;
        const std::int32_t k = v.firstOfPixel[px];
        const float mine =
            k < 0 ? 1.0f
                  : v.integrator->ambientVisibility(v.own[k].from, v.own[k].normal, px, 0, S);
        differ += shaded != mine;
      }
      if (differ > 0)
        problems.push_back(v.name + ": " + std::to_string(differ) +
                           " pixels where Integrator::shade's AO differs from the timed "
                           "shading point's");
    }
    const std::vector<ShadingPoint>& fixed = vs[0].own;
    if (fixed.empty()) throw std::runtime_error("no glyph in view: nothing to time");

    tbb::task_arena arena(T);
    const std::vector<int> threadCounts = T > 1 ? std::vector<int>{1, T} : std::vector<int>{1};
    const auto runPass = [&](Variant& v, const std::vector<ShadingPoint>& points, int threads,
                             Pass& pass) {
      pass.perPoint.resize(points.size());
      const Integrator& integ = *v.integrator;
      std::uint16_t* out = pass.perPoint.data();
      const Body body = [&](std::size_t b, std::size_t e) {
        std::uint64_t open = 0;
        for (std::size_t i = b; i < e; ++i) {
          const ShadingPoint& sp = points[i];
          const float visible = integ.ambientVisibility(sp.from, sp.normal, sp.pixel, 0, S);
          const auto k = static_cast<std::uint16_t>(std::lround(visible * static_cast<float>(S)));
          out[i] = k;
          open += k;
        }
        return open;
      };
      Timing t;
      const std::uint64_t open = runLoop(points.size(), threads, arena, body, &t);
      pass.changed |= pass.counted && open != pass.open;
      pass.open = open;
      pass.counted = true;
      return t;
    };

    // The timed rounds: glyphs only, variant, glyphs only, next variant, ...
    Pass referencePass;  // the glyphs-only results (same in every pair)
    for (int r = 0; r < o.reps; ++r) {
      for (int kind : {kSameRays, kOwnHits}) {
        for (std::size_t ti = 0; ti < threadCounts.size(); ++ti) {
          for (std::size_t i = 1; i < vs.size(); ++i) {
            Pass& p = vs[i].pass[kind][ti];
            p.reference.push_back(runPass(vs[0], fixed, threadCounts[ti], referencePass));
            p.runs.push_back(
                runPass(vs[i], kind == kSameRays ? fixed : vs[i].own, threadCounts[ti], p));
          }
        }
      }
      std::printf("  ... round %d of %d done (%.0f s)\n", r + 1, o.reps, since(programStart));
      std::fflush(stdout);
    }

    // Checks: results the same in every run and for every thread count; with the same rays, a
    // context object can only hide sky.
    if (referencePass.changed) problems.push_back("glyphs only: AO result changed between runs");
    for (std::size_t i = 1; i < vs.size(); ++i) {
      for (int kind : {kSameRays, kOwnHits}) {
        const char* kn = kind == kSameRays ? "same rays" : "own hits";
        for (std::size_t ti = 0; ti < threadCounts.size(); ++ti) {
          const Pass& p = vs[i].pass[kind][ti];
          if (p.changed)
            problems.push_back(vs[i].name + ", " + kn + ": AO result changed between runs");
          if (p.open != vs[i].pass[kind][0].open)
            problems.push_back(vs[i].name + ", " + kn + ": AO result differs between 1 and " +
                               std::to_string(threadCounts[ti]) + " threads");
        }
      }
      std::size_t rose = 0;
      const std::vector<std::uint16_t>& mine = vs[i].pass[kSameRays][0].perPoint;
      for (std::size_t k = 0; k < fixed.size(); ++k) rose += mine[k] > referencePass.perPoint[k];
      if (rose > 0)
        problems.push_back(vs[i].name + ": " + std::to_string(rose) +
                           " shading points see more sky with the context than without");
      if (vs[i].objects.empty() || vs[i].scene->context().empty())
        problems.push_back(vs[i].name + ": no context object");
    }
    const bool ok = problems.empty();

    // Reports.
    const std::string tn = std::to_string(T);
    std::printf(
        "\nScene and BVH per variant (build: EmbreeScene, glyphs + context, %d build threads, "
        "ms,\nbest / median of %d; Embree MiB: after the build; shading points: the variant's "
        "own,\nfor camera sample 0 at every pixel centre; occluded: share of its AO rays)\n\n",
        T, o.reps);
    std::printf(
        "| variant | context primitives | BVH build ms | build vs glyphs | Embree MiB | shading "
        "points (on context) | occluded, same rays | occluded, own hits |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    const Stat baseBuild = smallest(vs[0].buildSeconds);
    const std::uint64_t fixedRays = static_cast<std::uint64_t>(fixed.size()) * S;
    for (const Variant& v : vs) {
      const Stat b = smallest(v.buildSeconds);
      const std::uint64_t ownRays = static_cast<std::uint64_t>(v.own.size()) * S;
      const bool base = &v == &vs[0];
      const std::uint64_t openSame = base ? referencePass.open : v.pass[kSameRays][0].open;
      const std::uint64_t openOwn = base ? referencePass.open : v.pass[kOwnHits][0].open;
      char delta[32];
      std::snprintf(delta, sizeof delta, "%+.1f ms", 1e3 * (b.best - baseBuild.best));
      std::printf("| %s | %s | %.1f / %.1f | %s | %.1f | %zu (%zu) | %s | %s |\n", v.name.c_str(),
                  primitiveText(v.objects).c_str(), 1e3 * b.best, 1e3 * b.median, base ? "" : delta,
                  static_cast<double>(v.embreeBytes) / (1 << 20), v.own.size(), v.ownOnContext,
                  percent(fixedRays - openSame, fixedRays).c_str(),
                  percent(ownRays - openOwn, ownRays).c_str());
    }

    std::printf(
        "\nAO throughput, Mrays/s (per thread on %s threads), wall clock, best / median of %d "
        "runs;\nratio: vs glyphs only in the run just before, best vs best / median of the "
        "per-pair\nratios (same rays: the same AO rays in every BVH; own hits: each variant's own "
        "shading points)\n\n",
        tn.c_str(), o.reps);
    std::printf("| variant | same rays, 1 thr | ratio | ");
    if (T > 1) std::printf("same rays, %s thr | ratio | ", tn.c_str());
    std::printf("own hits, 1 thr | ratio |");
    if (T > 1) std::printf(" own hits, %s thr | ratio |", tn.c_str());
    std::printf("\n| --- | --- | --- | ");
    if (T > 1) std::printf("--- | --- | ");
    std::printf("--- | --- |");
    if (T > 1) std::printf(" --- | --- |");
    std::printf("\n");
    std::vector<RateStats> refs;
    for (std::size_t ti = 0; ti < threadCounts.size(); ++ti)
      refs.push_back(referenceStats(vs, kSameRays, static_cast<int>(ti), S, threadCounts[ti]));
    for (std::size_t ti = 0; ti < threadCounts.size(); ++ti)
      refs.push_back(referenceStats(vs, kOwnHits, static_cast<int>(ti), S, threadCounts[ti]));
    std::printf("| %s |", vs[0].name.c_str());
    for (const RateStats& r : refs) std::printf(" %s | 1 |", cell(r.rate).c_str());
    std::printf("\n");
    std::vector<std::vector<RateStats>> rows(vs.size());
    for (std::size_t i = 1; i < vs.size(); ++i) {
      std::printf("| %s |", vs[i].name.c_str());
      for (int kind : {kSameRays, kOwnHits}) {
        for (std::size_t ti = 0; ti < threadCounts.size(); ++ti) {
          const std::size_t points = kind == kSameRays ? fixed.size() : vs[i].own.size();
          const RateStats s =
              statsOf(vs[i].pass[kind][ti], points, fixed.size(), S, threadCounts[ti]);
          rows[i].push_back(s);
          std::printf(" %s | %s |", cell(s.rate).c_str(), cell(s.ratio).c_str());
        }
      }
      std::printf("\n");
    }

    std::printf(
        "\nSingle thread from thread CPU time (not slowed by being descheduled): ratio vs glyphs "
        "only,\nbest vs best");
    if (T > 1)
      std::printf("; and CPU time / (wall time x %d) in the %d-thread passes, median", T, T);
    std::printf("\n");
    std::printf("  %-30s %10s %10s", "variant", "same rays", "own hits");
    if (T > 1) std::printf(" %14s %14s", "util same", "util own");
    std::printf("\n");
    const std::size_t nt = threadCounts.size();
    std::printf("  %-30s %10s %10s", vs[0].name.c_str(), "1", "1");
    if (T > 1)
      std::printf(" %13.0f%% %13.0f%%", 100.0 * refs[1].utilisation, 100.0 * refs[3].utilisation);
    std::printf("\n");
    for (std::size_t i = 1; i < vs.size(); ++i) {
      const std::vector<RateStats>& s = rows[i];
      std::printf("  %-30s %10.3f %10.3f", vs[i].name.c_str(), s[0].cpuRatio, s[nt].cpuRatio);
      if (T > 1)
        std::printf(" %13.0f%% %13.0f%%", 100.0 * s[1].utilisation, 100.0 * s[nt + 1].utilisation);
      std::printf("\n");
    }

    std::printf("\nchecks: ");
    if (ok) {
      std::printf(
          "AO results the same in every run and for 1 and %d threads; no shading point sees more "
          "sky with context objects than without (same rays); Integrator::shade's AO equals the "
          "timed shading points' on one pixel in %zu\n",
          T, kCheckStride);
    } else {
      std::printf("FAILED\n");
      for (const std::string& p : problems) std::printf("  %s\n", p.c_str());
    }
    std::printf("\ntotal wall time %.1f s; load average at the end %s\n", since(programStart),
                loadAverage().c_str());
    if (!ok) std::fprintf(stderr, "bench_context: sanity check failed (see above)\n");
    return ok ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_context: %s\n", e.what());
    return 1;
  }
}
