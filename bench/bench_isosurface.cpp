// bench_isosurface: seconds per stage of isosurface extraction (geometry/isosurface.h) on an
// N³ volume: marching tetrahedra (oneTBB, z-slabs), then the CGAL stages: the soup into a
// Surface_mesh, decimation to a target face count, smoothing, vertex normals. For each
// stage: best-of-R seconds, the triangles it produced and triangles per second.
// docs/performance.md records the figures.
//
//   bench_isosurface [--size N] [--reps R] [--threads T] [--target-faces F] [--smoothing S]
//                    [--quick]
//
// | option         | default | meaning                                                   |
// |----------------|---------|-----------------------------------------------------------|
// | --size         | 256     | samples per axis                                          |
// | --reps         | 3       | repetitions; each stage reports its fastest               |
// | --threads      | all     | oneTBB threads for the extraction (CGAL stages are serial) |
// | --target-faces | 200000  | decimation target                                         |
// | --smoothing    | 5       | tangential-relaxation passes (after decimation)           |
// | --quick        |         | N = 64, R = 1: a CI-sized run (a few seconds)             |
//
// Volume: wavefront shells of a point source, |v| = A(r) · P(θ, φ) · |sin(π r / s)| with
// A = 1 / (1 + r / r₀) (geometric spreading), P = 0.6 + 0.4 · sin 2θ cos φ (a four-lobed
// radiation pattern, so the shells are not spheres), crest spacing s = N / 5, r₀ = N / 8, the
// source off centre at (0.47, 0.52, 0.44) · N; isovalue 0.15. Each crest above the isovalue
// gives two nested shells; the outer ones are cut by the grid boundary, and where the pattern's
// weak lobes drop a crest below the isovalue the shells open into holes.
//
// The run fails (exit 1) when the extraction differs between one thread and T threads, or when
// decimation of a surface without border stops above the target, so --quick is a test as well
// as a timing.
#include <sys/resource.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "geometry/isosurface.h"
#include "geometry/marching_tetrahedra.h"

namespace {

using gt::geometry::IsosurfaceOptions;
using gt::geometry::IsosurfaceReport;
using gt::geometry::PolygonSoup;
using gt::geometry::ScalarGrid;

struct Options {
  int size = 256;
  int reps = 3;
  int threads = 0;  // 0: oneTBB's default
  std::size_t targetFaces = 200000;
  int smoothing = 5;
};

constexpr int kQuickSize = 64;
constexpr double kIsovalue = 0.15;
constexpr double kCrestsPerSide = 5.0;
constexpr double kSpreadingRadiusPerSide = 1.0 / 8.0;
constexpr double kSourceAt[3] = {0.47, 0.52, 0.44};
constexpr double kPatternMean = 0.6;
constexpr double kPatternLobes = 0.4;

[[noreturn]] void usage(const char* message) {
  std::fprintf(stderr,
               "%s\nusage: bench_isosurface [--size N] [--reps R] [--threads T] "
               "[--target-faces F] [--smoothing S] [--quick]\n",
               message);
  std::exit(2);
}

long positive(const char* flag, const char* value) {
  char* end = nullptr;
  const long v = value ? std::strtol(value, &end, 10) : 0;
  if (!value || *end != '\0' || v <= 0)
    usage((std::string(flag) + " needs a positive integer").c_str());
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* next = i + 1 < argc ? argv[i + 1] : nullptr;
    if (a == "--quick") {
      o.size = kQuickSize;
      o.reps = 1;
      o.targetFaces = 20000;
    } else if (a == "--size") {
      o.size = static_cast<int>(positive("--size", next)), ++i;
    } else if (a == "--reps") {
      o.reps = static_cast<int>(positive("--reps", next)), ++i;
    } else if (a == "--threads") {
      o.threads = static_cast<int>(positive("--threads", next)), ++i;
    } else if (a == "--target-faces") {
      o.targetFaces = static_cast<std::size_t>(positive("--target-faces", next)), ++i;
    } else if (a == "--smoothing") {
      o.smoothing = static_cast<int>(positive("--smoothing", next)), ++i;
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  return o;
}

std::vector<float> wavefronts(int n) {
  std::vector<float> values(static_cast<std::size_t>(n) * n * n);
  const double crestSpacing = n / kCrestsPerSide;
  const double r0 = n * kSpreadingRadiusPerSide;
  const double sx = kSourceAt[0] * n, sy = kSourceAt[1] * n, sz = kSourceAt[2] * n;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const double x = i - sx, y = j - sy, z = k - sz;
        const double r = std::sqrt(x * x + y * y + z * z);
        const double theta = std::atan2(std::hypot(x, y), z);
        const double phi = std::atan2(y, x);
        const double pattern = kPatternMean + kPatternLobes * std::sin(2 * theta) * std::cos(phi);
        const double wave = std::abs(std::sin(std::numbers::pi * r / crestSpacing));
        values[(static_cast<std::size_t>(k) * n + j) * n + i] =
            static_cast<float>(pattern * wave / (1.0 + r / r0));
      }
    }
  }
  return values;
}

double seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

bool sameSoup(const PolygonSoup& a, const PolygonSoup& b) {
  return a.vertices.size() == b.vertices.size() && a.triangles.size() == b.triangles.size() &&
         std::memcmp(a.vertices.data(), b.vertices.data(),
                     a.vertices.size() * sizeof(a.vertices[0])) == 0 &&
         std::memcmp(a.triangles.data(), b.triangles.data(),
                     a.triangles.size() * sizeof(a.triangles[0])) == 0;
}

struct Stage {
  const char* name;
  double best = std::numeric_limits<double>::infinity();
  std::size_t triangles = 0;  // what the stage leaves (for decimation: faces after)
  std::size_t input = 0;      // what it was given, for triangles per second
};

void print(const Stage& s) {
  const double rate = s.best > 0.0 ? double(s.input) / s.best : 0.0;
  std::printf("  %-22s %9.3f s  %10zu triangles  %8.2f M input triangles/s\n", s.name, s.best,
              s.triangles, rate / 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const int threads = o.threads > 0 ? o.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);

  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<float> values = wavefronts(o.size);
  ScalarGrid grid;
  grid.dims = glm::ivec3(o.size);
  grid.values = values;
  std::printf(
      "bench_isosurface: %d^3 samples (%.1f s to fill), isovalue %.2f, %d thread(s), "
      "best of %d\n",
      o.size, seconds(std::chrono::steady_clock::now() - t0), kIsovalue, threads, o.reps);

  Stage extract{"extract (MT, TBB)"}, toMesh{"soup -> Surface_mesh"}, normalsOnly{"normals"};
  Stage decimate{"decimate"}, smooth{"smooth (after decimate)"},
      normalsAfter{"normals (decimated)"};
  Stage full{"whole pipeline"};
  PolygonSoup reference;
  bool ok = true;

  for (int rep = 0; rep < o.reps; ++rep) {
    // Stage 1, timed alone, and the determinism check against one thread.
    PolygonSoup soup;
    const auto a = std::chrono::steady_clock::now();
    arena.execute([&] { soup = gt::geometry::marchingTetrahedra(grid, {kIsovalue, false, 0}); });
    extract.best = std::min(extract.best, seconds(std::chrono::steady_clock::now() - a));
    extract.triangles = extract.input = soup.triangles.size();
    if (rep == 0) {
      tbb::task_arena(1).execute([&] {
        reference = gt::geometry::marchingTetrahedra(grid, {kIsovalue, false, 0});
      });
      if (!sameSoup(reference, soup)) {
        std::fprintf(stderr, "FAIL: extraction differs between 1 and %d threads\n", threads);
        ok = false;
      }
    }

    const std::size_t soupVertices = soup.vertices.size();
    // Meshing and normals on the full-resolution surface: what a scene without smoothing and
    // decimation pays.
    IsosurfaceReport plain;
    const gt::geometry::TriangleMesh mesh = gt::geometry::processIsosurface(
        std::move(soup), IsosurfaceOptions{.isovalue = kIsovalue}, &plain);
    toMesh.best = std::min(toMesh.best, plain.meshSeconds);
    toMesh.triangles = mesh.triangles.size();
    toMesh.input = plain.extractedTriangles;
    normalsOnly.best = std::min(normalsOnly.best, plain.normalSeconds);
    normalsOnly.triangles = normalsOnly.input = mesh.triangles.size();

    // The proposed scene defaults: decimate to the target, then smooth.
    IsosurfaceReport r;
    const IsosurfaceOptions withAll{
        .isovalue = kIsovalue, .smoothingIterations = o.smoothing, .targetFaces = o.targetFaces};
    const auto b = std::chrono::steady_clock::now();
    gt::geometry::TriangleMesh small;
    arena.execute([&] { small = gt::geometry::extractIsosurface(grid, withAll, &r); });
    full.best = std::min(full.best, seconds(std::chrono::steady_clock::now() - b));
    full.triangles = small.triangles.size();
    full.input = r.extractedTriangles;
    decimate.best = std::min(decimate.best, r.decimateSeconds);
    decimate.input = r.extractedTriangles;
    decimate.triangles = r.finalTriangles;
    smooth.best = std::min(smooth.best, r.smoothSeconds);
    smooth.triangles = smooth.input = r.finalTriangles;
    normalsAfter.best = std::min(normalsAfter.best, r.normalSeconds);
    normalsAfter.triangles = normalsAfter.input = r.finalTriangles;
    // Pinned border edges may stop decimation above the target (isosurface.h); a surface
    // without border has no such excuse.
    if (r.extractedTriangles > o.targetFaces && small.triangles.size() > o.targetFaces) {
      std::printf("  decimation stopped at %zu faces, target %zu (%zu border edges pinned)\n",
                  small.triangles.size(), o.targetFaces, r.borderEdges);
      if (r.borderEdges == 0) ok = false;
    }
    if (rep == 0) {
      std::printf(
          "  soup: %zu vertices, %zu triangles, %zu border edges, %zu skipped cells, %zu "
          "pinched vertices split\n",
          soupVertices, extract.triangles, plain.borderEdges, plain.skippedCells,
          plain.splitVertices);
    }
  }

  print(extract);
  print(toMesh);
  print(normalsOnly);
  print(decimate);
  print(smooth);
  print(normalsAfter);
  print(full);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("  peak resident memory: %.0f MiB\n", ru.ru_maxrss / 1024.0);
  return ok ? 0 : 1;
}
