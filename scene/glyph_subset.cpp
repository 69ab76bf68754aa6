#include "scene/glyph_subset.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <tbb/parallel_sort.h>
#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

#include "scene/field_reader.h"
#include "scene/field_stats.h"
#include "scene/glyph_set.h"
#include "scene/point_hash.h"
#include "scene/scene_schema.h"

namespace gt::scene {
namespace {

constexpr std::uint64_t kNoKey = std::numeric_limits<std::uint64_t>::max();
constexpr std::uint64_t kIndexBits = 0xffffffffULL;

// A point's place in the random order: 32 hash bits above its 32-bit index, so keys are unique
// (ties cannot make the order depend on anything) and the index comes back out of the key. The
// salt keeps this order apart from the jitter's hash of the same (seed, index).
std::uint64_t keyOf(std::size_t index, std::uint64_t seed) {
  const std::uint64_t h = splitmix(seed ^ splitmix(index ^ 0x5ab5a3b1e5ULL));
  return (h & ~kIndexBits) | static_cast<std::uint64_t>(index);
}

std::string vecText(const glm::ivec3& v) {
  return "[" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + "]";
}

struct Spread {
  glm::dvec3 lo{std::numeric_limits<double>::infinity()};
  glm::dvec3 hi{-std::numeric_limits<double>::infinity()};
  std::size_t count = 0;
};

// The cells of one radius: side r/√d over the points' box, along the axes they spread on.
struct CellGrid {
  glm::dvec3 lo{0.0};
  double side = 1.0;
  glm::ivec3 cells{1};
  glm::ivec3 reach{0};  // cells to search either side: ⌈r / side⌉ = ⌈√d⌉ along spread axes

  std::size_t total() const {
    return static_cast<std::size_t>(cells.x) * static_cast<std::size_t>(cells.y) *
           static_cast<std::size_t>(cells.z);
  }
  glm::ivec3 cellOf(const glm::vec3& p) const {
    glm::ivec3 c(0);
    for (int a = 0; a < 3; ++a) {
      if (cells[a] == 1) continue;
      const double u = std::floor((static_cast<double>(p[a]) - lo[a]) / side);
      c[a] = static_cast<int>(std::clamp(u, 0.0, static_cast<double>(cells[a] - 1)));
    }
    return c;
  }
  std::size_t linear(const glm::ivec3& c) const {
    return (static_cast<std::size_t>(c.z) * static_cast<std::size_t>(cells.y) +
            static_cast<std::size_t>(c.y)) *
               static_cast<std::size_t>(cells.x) +
           static_cast<std::size_t>(c.x);
  }
};

}  // namespace

PoissonDiskSubset poissonDiskSubset(const std::vector<glm::vec3>& positions,
                                    const std::vector<std::uint8_t>& eligible, std::size_t count,
                                    std::uint64_t seed) {
  const std::size_t n = positions.size();
  const auto ok = [&](std::size_t i) {
    return (eligible.empty() || eligible[i] != 0) && finite3(positions[i]);
  };

  // The box of the eligible points: min and max combine in any order to the same result.
  const std::size_t chunks = (n + kPointChunk - 1) / kPointChunk;
  std::vector<Spread> parts(chunks);
  forEachPointChunk(n, [&](std::size_t c, std::size_t begin, std::size_t end) {
    Spread& s = parts[c];
    for (std::size_t i = begin; i < end; ++i) {
      if (!ok(i)) continue;
      s.lo = glm::min(s.lo, glm::dvec3(positions[i]));
      s.hi = glm::max(s.hi, glm::dvec3(positions[i]));
      ++s.count;
    }
  });
  Spread box;
  for (const Spread& s : parts) {
    box.lo = glm::min(box.lo, s.lo);
    box.hi = glm::max(box.hi, s.hi);
    box.count += s.count;
  }

  PoissonDiskSubset out;
  const auto takeAll = [&] {
    for (std::size_t i = 0; i < n; ++i)
      if (ok(i)) out.indices.push_back(static_cast<std::uint32_t>(i));
    out.cover = 0.0;
  };
  if (count >= box.count) {
    takeAll();
    return out;
  }

  // The axes the points spread along (a 2-D slice of a grid has one flat axis).
  const glm::dvec3 extent = box.hi - box.lo;
  const double widest = std::max({extent.x, extent.y, extent.z});
  int d = 0;
  double volume = 1.0;
  glm::bvec3 spread(false);
  for (int a = 0; a < 3; ++a) {
    if (extent[a] > 1e-9 * widest) {
      spread[a] = true;
      ++d;
      volume *= extent[a];
    }
  }
  if (d == 0) {
    // Every point at one place: no distance to keep, so the random choice.
    std::vector<std::uint64_t> keys;
    for (std::size_t i = 0; i < n; ++i)
      if (ok(i)) keys.push_back(keyOf(i, seed));
    std::nth_element(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(count), keys.end());
    for (std::size_t k = 0; k < count; ++k)
      out.indices.push_back(static_cast<std::uint32_t>(keys[k] & kIndexBits));
    std::sort(out.indices.begin(), out.indices.end());
    out.cover = 0.0;  // one place: every point is at a kept one
    return out;
  }
  const int reach = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(d)) - 1e-12));

  // Dart throwing at radius r: `start` (points already kept, pairwise r apart at least), then
  // the cells' candidates in key order, each kept when no kept point is closer than r, until
  // `stop` are kept. The kept points in the order they were kept; nullopt when too many cells.
  const auto dartThrow = [&](double r, const std::vector<std::uint32_t>& start,
                             std::size_t stop) -> std::optional<std::vector<std::uint32_t>> {
    CellGrid grid;
    grid.lo = box.lo;
    grid.side = r / std::sqrt(static_cast<double>(d));
    double total = 1.0;
    for (int a = 0; a < 3; ++a) {
      if (!spread[a]) continue;
      const double cells = std::floor(extent[a] / grid.side) + 1.0;
      total *= cells;
      if (total > static_cast<double>(kMaxSubsampleCells)) return std::nullopt;
      grid.cells[a] = static_cast<int>(cells);
      grid.reach[a] = reach;
    }
    // 1. Each cell's candidate: its point of smallest key (a min, so any thread order agrees).
    const std::size_t cellCount = grid.total();
    std::unique_ptr<std::atomic<std::uint64_t>[]> best(new std::atomic<std::uint64_t>[cellCount]);
    forEachPointChunk(cellCount, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t c = begin; c < end; ++c) best[c].store(kNoKey, std::memory_order_relaxed);
    });
    forEachPointChunk(n, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        if (!ok(i)) continue;
        const std::uint64_t key = keyOf(i, seed);
        std::atomic<std::uint64_t>& slot = best[grid.linear(grid.cellOf(positions[i]))];
        std::uint64_t seen = slot.load(std::memory_order_relaxed);
        while (key < seen && !slot.compare_exchange_weak(seen, key, std::memory_order_relaxed)) {
        }
      }
    });
    std::vector<std::uint64_t> candidates;
    for (std::size_t c = 0; c < cellCount; ++c)
      if (const std::uint64_t k = best[c].load(std::memory_order_relaxed); k != kNoKey)
        candidates.push_back(k);
    best.reset();
    tbb::parallel_sort(candidates.begin(), candidates.end());  // unique keys: one order

    // 2. Serially in key order. A cell holds at most one kept point (its diagonal is r, and
    // `start`'s points are r apart), so the neighbourhood is a (2·reach + 1)^d block of cells.
    constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> keptIn(cellCount, kEmpty);
    std::vector<std::uint32_t> kept = start;
    for (const std::uint32_t i : start) keptIn[grid.linear(grid.cellOf(positions[i]))] = i;
    const double r2 = r * r;
    // The neighbour cells that can hold a point closer than r (the closest gap between the two
    // cells, side·|(|o| − 1)+|, under r), nearest first: most candidates are refused, and a near
    // neighbour refuses them soonest.
    std::vector<std::pair<int, glm::ivec3>> near;
    for (int z = -grid.reach.z; z <= grid.reach.z; ++z)
      for (int y = -grid.reach.y; y <= grid.reach.y; ++y)
        for (int x = -grid.reach.x; x <= grid.reach.x; ++x) {
          const glm::ivec3 gap = glm::max(glm::abs(glm::ivec3(x, y, z)) - 1, glm::ivec3(0));
          const int gap2 = gap.x * gap.x + gap.y * gap.y + gap.z * gap.z;
          if (double(gap2) * grid.side * grid.side < r2) near.push_back({gap2, {x, y, z}});
        }
    std::stable_sort(near.begin(), near.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<glm::ivec3> offsets;
    for (const auto& entry : near) offsets.push_back(entry.second);
    for (const std::uint64_t key : candidates) {
      if (kept.size() >= stop) break;
      const auto i = static_cast<std::uint32_t>(key & kIndexBits);
      const glm::dvec3 p(positions[i]);
      const glm::ivec3 c = grid.cellOf(positions[i]);
      if (keptIn[grid.linear(c)] != kEmpty) continue;  // taken, maybe by i itself (`start`)
      bool free = true;
      for (const glm::ivec3& o : offsets) {
        const glm::ivec3 q = c + o;
        if (glm::any(glm::lessThan(q, glm::ivec3(0))) ||
            glm::any(glm::greaterThanEqual(q, grid.cells)))
          continue;
        const std::uint32_t j = keptIn[grid.linear(q)];
        if (j == kEmpty) continue;
        const glm::dvec3 e = glm::dvec3(positions[j]) - p;
        if (e.x * e.x + e.y * e.y + e.z * e.z < r2) {
          free = false;
          break;
        }
      }
      if (!free) continue;
      keptIn[grid.linear(c)] = i;
      kept.push_back(i);
    }
    return kept;
  };
  const auto tooManyCells = [&] {
    return DataError("glyphs.subsample: method = \"uniform\" with count " + std::to_string(count) +
                     " needs more than " + std::to_string(kMaxSubsampleCells) +
                     " cells over these points' spread; allowed: a smaller count or fraction, "
                     "or method = \"random\"");
  };
  constexpr std::size_t kAll = std::numeric_limits<std::size_t>::max();

  // The radius: the number kept goes as r^−d, so each pass rescales r by (kept/count)^(1/d),
  // inside the bracket [rLo, rHi) found so far (bisected when the step leaves it): rLo keeps at
  // least count, rHi fewer. It stops when the bracket is within 2% (a lattice's distances are
  // discrete, so the count jumps there and no r may keep exactly count).
  const double want = static_cast<double>(count);
  double r = 0.8 * std::pow(volume / want, 1.0 / d);
  double rLo = 0.0;
  double rHi = std::numeric_limits<double>::infinity();
  std::vector<std::uint32_t> setLo, setHi;
  for (int pass = 0; pass < 32; ++pass) {
    auto kept = dartThrow(r, {}, kAll);
    if (!kept) throw tooManyCells();
    const double m = static_cast<double>(kept->size());
    if (kept->size() == count) {
      rLo = rHi = r;
      setLo = std::move(*kept);
      break;
    }
    if (kept->size() > count) {
      if (r > rLo) rLo = r, setLo = std::move(*kept);
    } else if (r < rHi) {
      rHi = r, setHi = std::move(*kept);
    }
    if (rLo > 0.0 && rHi / rLo < 1.02) break;
    double next = std::clamp(r * std::pow(std::max(m, 1.0) / want, 1.0 / d), 0.5 * r, 2.0 * r);
    if (!(next > rLo && next < rHi))
      next = rLo > 0.0 && std::isfinite(rHi) ? std::sqrt(rLo * rHi)
             : rLo > 0.0                     ? 2.0 * rLo
                                             : 0.5 * rHi;
    r = next;
  }
  if (rLo == 0.0) throw tooManyCells();  // never kept enough (a very uneven spread)

  // The kept points: the set at rHi (every point within 2·rHi of it), filled up to count by
  // dart throwing at rLo; or, where that runs dry, the set at rLo trimmed to its first count.
  std::vector<std::uint32_t> chosen;
  if (rHi == rLo) {
    chosen = std::move(setLo);
    out.cover = 2.0 * rLo;
  } else if (std::isfinite(rHi)) {
    if (auto filled = dartThrow(rLo, setHi, count); filled && filled->size() == count) {
      chosen = std::move(*filled);
      out.cover = 2.0 * rHi;
    }
  }
  if (chosen.empty()) {
    chosen.assign(setLo.begin(), setLo.begin() + static_cast<std::ptrdiff_t>(count));
    out.cover = std::numeric_limits<double>::infinity();
  }
  out.radius = rLo;
  out.indices = std::move(chosen);
  std::sort(out.indices.begin(), out.indices.end());
  return out;
}

std::vector<std::uint8_t> glyphSubset(const GlyphSettings& glyphs, std::uint64_t sceneSeed,
                                      const VectorField& data) {
  const bool strided = glyphs.stride != glm::ivec3(1);
  const SubsampleSettings& sub = glyphs.subsample;
  if (!strided && sub.method == SubsampleMethod::None) return {};
  const std::size_t n = data.positions.size();
  if (n > kIndexBits)
    throw DataError("glyphs: stride and subsample take at most 2^32 - 1 points; this data has " +
                    std::to_string(n));

  std::vector<std::uint8_t> keep(n, 1);
  if (strided) {
    if (!data.grid || data.grid->pointCount() != n)
      throw DataError("glyphs.stride = " + vecText(glyphs.stride) +
                      " needs a regular grid (its i, j, k); these are scattered points; allowed: "
                      "[1, 1, 1], or [glyphs.subsample] to thin scattered points");
    const GridGeometry& grid = *data.grid;
    const glm::ivec3 s = glyphs.stride;
    forEachPointChunk(n, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        const glm::ivec3 ijk = grid.index(i);
        keep[i] = ijk.x % s.x == 0 && ijk.y % s.y == 0 && ijk.z % s.z == 0 ? 1 : 0;
      }
    });
  }
  if (sub.method == SubsampleMethod::None) return keep;

  if (!sub.count && !sub.fraction)
    throw DataError("glyphs.subsample: method = \"" +
                    std::string(sub.method == SubsampleMethod::Random ? "random" : "uniform") +
                    "\" needs count or fraction");
  const std::size_t m = static_cast<std::size_t>(std::count(keep.begin(), keep.end(), 1));
  const std::size_t count =
      sub.count ? std::min(static_cast<std::size_t>(*sub.count), m)
                : std::max<std::size_t>(
                      1, static_cast<std::size_t>(std::llround(*sub.fraction * double(m))));
  const std::uint64_t seed = sub.seed ? static_cast<std::uint64_t>(*sub.seed) : sceneSeed;
  if (count >= m) return keep;

  if (sub.method == SubsampleMethod::Random) {
    // The count smallest keys: which points they belong to depends on nothing but the seed.
    std::vector<std::uint64_t> keys;
    keys.reserve(m);
    for (std::size_t i = 0; i < n; ++i)
      if (keep[i] != 0) keys.push_back(keyOf(i, seed));
    std::nth_element(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(count), keys.end());
    std::fill(keep.begin(), keep.end(), 0);
    for (std::size_t k = 0; k < count; ++k) keep[keys[k] & kIndexBits] = 1;
    return keep;
  }
  const PoissonDiskSubset uniform = poissonDiskSubset(data.positions, keep, count, seed);
  std::fill(keep.begin(), keep.end(), 0);
  for (const std::uint32_t i : uniform.indices) keep[i] = 1;
  return keep;
}

}  // namespace gt::scene
