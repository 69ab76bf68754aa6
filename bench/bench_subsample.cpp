// What [glyphs.subsample] costs on TeraShake's grid (750 × 375 × 100 = 28 125 000 points, the
// size bench_print's terashake part renders): scene::glyphSubset for "random" and "uniform" at a
// few counts and thread counts, the best of --reps runs each. It reads only the positions, so
// the field here is the grid's positions without vectors. It fails (exit status 3) when a count
// is not met or when two thread counts choose different subsets.
//
//   bench_subsample [--dims NX,NY,NZ] [--reps N] [--threads T,T...] [--counts N,N...] [--quick]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "scene/glyph_subset.h"
#include "scene/scene.h"
#include "scene/vector_field.h"

namespace {

using Clock = std::chrono::steady_clock;

std::vector<long> parseList(const char* text) {
  std::vector<long> out;
  for (const char* p = text; *p;) {
    char* end = nullptr;
    out.push_back(std::strtol(p, &end, 10));
    p = *end == ',' ? end + 1 : end;
    if (end == p && *p) break;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long> dims = {750, 375, 100};
  std::vector<long> threads = {1, 2};
  std::vector<long> counts = {100000, 1000000};
  int reps = 2;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--quick") {
      dims = {75, 38, 10};
      counts = {2000};
      reps = 1;
    } else if (arg == "--dims" && a + 1 < argc) {
      dims = parseList(argv[++a]);
    } else if (arg == "--reps" && a + 1 < argc) {
      reps = std::atoi(argv[++a]);
    } else if (arg == "--threads" && a + 1 < argc) {
      threads = parseList(argv[++a]);
    } else if (arg == "--counts" && a + 1 < argc) {
      counts = parseList(argv[++a]);
    } else {
      std::fprintf(stderr,
                   "usage: bench_subsample [--dims NX,NY,NZ] [--reps N] [--threads T,...]"
                   " [--counts N,...] [--quick]\n");
      return 2;
    }
  }
  if (dims.size() != 3) return 2;

  gt::scene::VectorField field;
  field.grid = gt::scene::GridGeometry{.dims = {int(dims[0]), int(dims[1]), int(dims[2])},
                                       .spacing = glm::dvec3(800.0)};
  const std::size_t n = field.grid->pointCount();
  field.positions.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::ivec3 ijk = field.grid->index(i);
    field.positions[i] = glm::vec3(field.grid->position(ijk.x, ijk.y, ijk.z));
  }
  std::printf("grid %ld x %ld x %ld = %zu points, best of %d runs\n", dims[0], dims[1], dims[2], n,
              reps);
  std::printf("%-8s %10s %8s %10s %10s\n", "method", "count", "threads", "seconds", "kept");

  bool failed = false;
  for (const auto method :
       {gt::scene::SubsampleMethod::Random, gt::scene::SubsampleMethod::Uniform})
    for (const long count : counts) {
      gt::scene::GlyphSettings g;
      g.subsample.method = method;
      g.subsample.count = count;
      std::vector<std::uint8_t> reference;
      for (const long t : threads) {
        double best = 1e300;
        std::vector<std::uint8_t> flags;
        for (int r = 0; r < reps; ++r) {
          tbb::task_arena arena(static_cast<int>(t));
          const auto start = Clock::now();
          arena.execute([&] { flags = gt::scene::glyphSubset(g, 1, field); });
          best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
        }
        const auto kept = std::count(flags.begin(), flags.end(), 1);
        std::printf("%-8s %10ld %8ld %10.3f %10ld\n",
                    method == gt::scene::SubsampleMethod::Random ? "random" : "uniform", count, t,
                    best, long(kept));
        std::fflush(stdout);
        if (kept != std::min<long>(count, long(n))) failed = true;
        if (reference.empty())
          reference = flags;
        else if (flags != reference)
          failed = true;
      }
    }
  if (failed) std::printf("FAILED: a count not met, or thread counts disagree\n");
  return failed ? 3 : 0;
}
