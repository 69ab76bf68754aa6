// Glyph placement for big data: which data points get a glyph at all, before the visibility
// functions look at their values ([glyphs] stride and [glyphs.subsample]).
//
// The choice reads only the points' indices and (for "uniform") their positions as read, never
// their vectors or scalars, so a time series on a grid keeps the same subset in every frame.
// It is deterministic for a seed and the same for any thread count: every random decision is a
// hash of (seed, point index), and the parallel steps combine by min, which has no order.
//
// | step            | keeps                                                                |
// |-----------------|----------------------------------------------------------------------|
// | stride          | grid points whose i, j, k are multiples of sx, sy, sz                |
// | random          | the N points with the smallest hash(seed, index): a uniform N-subset |
// | uniform         | a Poisson-disk set of N points (below)                               |
//
// "uniform" is dart throwing over a grid of cells (cell side c = r/√d, d the number of axes
// along which the points spread, so a cell's diagonal is r):
//   1. each cell's candidate is its point with the smallest hash;
//   2. the candidates are tried in hash order; one is kept when no kept point is closer than r.
// So no two kept points are closer than r. Every point is within r of its cell's candidate,
// which is kept or within r of a kept one: every point is within 2r of a kept point. The count
// falls as r grows, but in steps (on a lattice, large ones), so r is searched (a few passes,
// each O(points)) for a bracket rLo < rHi within 2%: the set at rLo holds at least N points, the
// set at rHi fewer. The result is the set at rHi, filled up to exactly N by dart throwing at rLo:
// no two kept points closer than rLo, every point within 2·rHi (≤ 2.04·rLo) of a kept one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "scene/scene.h"
#include "scene/vector_field.h"

namespace gt::scene {

// The result of a uniform subsample: the kept point indices (ascending) and the radius r.
struct PoissonDiskSubset {
  std::vector<std::uint32_t> indices;
  double radius = 0.0;  // no two kept points closer than this
  // Every eligible point is within this distance of a kept one (infinity in the rare fallback
  // that trims a larger set; 0 when every point is kept).
  double cover = 0.0;
};

// The Poisson-disk subset of `count` of the points whose `eligible` flag is set (all when
// `eligible` is empty). Non-finite positions are never kept. Throws DataError when the points'
// spread needs more cells than kMaxSubsampleCells.
PoissonDiskSubset poissonDiskSubset(const std::vector<glm::vec3>& positions,
                                    const std::vector<std::uint8_t>& eligible, std::size_t count,
                                    std::uint64_t seed);
inline constexpr std::size_t kMaxSubsampleCells = std::size_t{1} << 25;

// One flag per point of `data` (1: gets a glyph) from [glyphs] stride and subsample; empty when
// every point is kept (no thinning asked). Throws DataError for a stride on scattered points.
std::vector<std::uint8_t> glyphSubset(const GlyphSettings& glyphs, std::uint64_t sceneSeed,
                                      const VectorField& data);

}  // namespace gt::scene
