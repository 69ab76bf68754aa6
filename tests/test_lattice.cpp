// Tests for the lattice lines of thesis §3.1 (geometry/lattice.h). Expected sample counts and
// indices are worked out by hand from the §3.1 formula and written as literals; line and
// segment counts are derived from those literals, never from the code under test.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/vec3.hpp>

#include "geometry/lattice.h"

namespace gt::geometry {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// The thesis's synthetic case (§6.1), and the quake source's default grid: deliberately
// non-cubic so that the proportional sampling shows.
constexpr glm::ivec3 kQuakeDims{56, 34, 24};

// Any density at or above the longest axis puts a line on every grid row and column.
constexpr double kEveryPoint = 1e9;

std::size_t pointCount(glm::ivec3 dims) {
  return static_cast<std::size_t>(dims.x) * static_cast<std::size_t>(dims.y) *
         static_cast<std::size_t>(dims.z);
}

std::size_t linear(glm::ivec3 dims, int i, int j, int k) {
  return static_cast<std::size_t>(i) +
         static_cast<std::size_t>(dims.x) *
             (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims.y) * k);
}

glm::ivec3 unlinear(glm::ivec3 dims, std::uint32_t index) {
  return {static_cast<int>(index % dims.x), static_cast<int>((index / dims.x) % dims.y),
          static_cast<int>(index / (dims.x * dims.y))};
}

// Grid point (i, j, k) at origin + (i, j, k) * spacing, like scene::GridGeometry.
std::vector<glm::vec3> gridPositions(glm::ivec3 dims) {
  constexpr glm::vec3 kOrigin{-300.0f, 125.0f, 40.0f};
  constexpr glm::vec3 kSpacing{100.0f, 80.0f, 50.0f};
  std::vector<glm::vec3> positions(pointCount(dims));
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i)
        positions[linear(dims, i, j, k)] = kOrigin + glm::vec3(i, j, k) * kSpacing;
  return positions;
}

// The grid moved by an exaggerated plane wave along x polarised in all three axes, so every
// point moves off its grid position by a different amount (as displaced glyphs do).
std::vector<glm::vec3> displacedPositions(glm::ivec3 dims) {
  constexpr float kAmplitude = 37.0f;
  constexpr float kWavelength = 900.0f;
  std::vector<glm::vec3> positions = gridPositions(dims);
  for (glm::vec3& p : positions) {
    const float phase = 2.0f * std::numbers::pi_v<float> * p.x / kWavelength;
    p += kAmplitude * glm::vec3(std::sin(phase), std::cos(phase + p.z), std::sin(phase + p.y));
  }
  return positions;
}

bool bitEqual(const glm::vec3& a, const glm::vec3& b) {
  return std::memcmp(&a, &b, sizeof(glm::vec3)) == 0;
}

LatticeOptions options(LatticeKind kind, double density, int verticalAxis = 2) {
  LatticeOptions o;
  o.kind = kind;
  o.density = density;
  o.verticalAxis = verticalAxis;
  return o;
}

// Lines per axis, from polylines that have no holes.
std::array<int, 3> linesPerAxis(const LatticeLines& lattice) {
  std::array<int, 3> count{};
  for (const LatticePolyline& line : lattice.polylines)
    ++count[static_cast<std::size_t>(line.axis)];
  return count;
}

// Structural invariants every lattice must satisfy, whatever its input: the buffers are a valid
// Embree round-linear-curve geometry, every polyline runs along its axis one grid step per
// vertex, and every vertex is its grid point's position bit for bit.
void expectWellFormed(const LatticeLines& lattice, glm::ivec3 dims,
                      const std::vector<glm::vec3>& positions) {
  ASSERT_EQ(lattice.vertices.size(), lattice.gridIndex.size());
  std::uint32_t next = 0;
  std::size_t segment = 0;
  for (const LatticePolyline& line : lattice.polylines) {
    ASSERT_EQ(line.firstVertex, next) << "polylines must tile the vertex buffer in order";
    ASSERT_GE(line.vertexCount, 2u);
    ASSERT_GE(line.axis, 0);
    ASSERT_LT(line.axis, 3);
    for (std::uint32_t v = 0; v + 1 < line.vertexCount; ++v, ++segment) {
      ASSERT_LT(segment, lattice.segmentStarts.size());
      EXPECT_EQ(lattice.segmentStarts[segment], line.firstVertex + v);
      const glm::ivec3 a = unlinear(dims, lattice.gridIndex[line.firstVertex + v]);
      const glm::ivec3 b = unlinear(dims, lattice.gridIndex[line.firstVertex + v + 1]);
      glm::ivec3 step{0};
      step[line.axis] = 1;
      EXPECT_EQ(b - a, step) << "segment " << segment << " is not one grid step along "
                             << line.axis;
    }
    next += line.vertexCount;
  }
  EXPECT_EQ(next, lattice.vertices.size());
  EXPECT_EQ(segment, lattice.segmentStarts.size());
  for (std::size_t v = 0; v < lattice.vertices.size(); ++v) {
    ASSERT_LT(lattice.gridIndex[v], positions.size());
    EXPECT_TRUE(bitEqual(lattice.vertices[v], positions[lattice.gridIndex[v]]))
        << "vertex " << v << " is not grid point " << lattice.gridIndex[v];
    EXPECT_TRUE(std::isfinite(lattice.vertices[v].x) && std::isfinite(lattice.vertices[v].y) &&
                std::isfinite(lattice.vertices[v].z));
  }
}

struct DensityCase {
  double density;
  glm::ivec3 samples;  // worked by hand from §3.1 for kQuakeDims
};

// samples = max(floor(density * dim / 56), 2), then at most dim:
//   1:   floor(1, 0.61, 0.43)      -> 2, 2, 2 (the minimum)
//   3:   floor(3, 1.82, 1.29)      -> 3, 2, 2
//   5:   floor(5, 3.04, 2.14)      -> 5, 3, 2
//   7.5: floor(7.5, 4.55, 3.21)    -> 7, 4, 3 (a fractional density)
//   12:  floor(12, 7.29, 5.14)     -> 12, 7, 5
//   14:  floor(14, 8.5, 6)         -> 14, 8, 6 (z exactly an integer)
//   100: floor(100, 60.7, 42.9)    -> clamped to 56, 34, 24
const std::vector<DensityCase> kDensityCases{
    {1.0, {2, 2, 2}},   {3.0, {3, 2, 2}},   {5.0, {5, 3, 2}},      {7.5, {7, 4, 3}},
    {12.0, {12, 7, 5}}, {14.0, {14, 8, 6}}, {100.0, {56, 34, 24}},
};

TEST(LatticeSampling, CountsFollowThesisFormulaOnNonCubicGrid) {
  for (const DensityCase& c : kDensityCases) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(latticeSamples(kQuakeDims[a], kQuakeDims.x, c.density), c.samples[a])
          << "density " << c.density << " axis " << a;
    }
  }
}

TEST(LatticeSampling, AtLeastTwoSamplesUnlessTheAxisHasOnePoint) {
  EXPECT_EQ(latticeSamples(2, 1000, 1.0), 2);
  EXPECT_EQ(latticeSamples(24, 56, 1e-9), 2);
  EXPECT_EQ(latticeSamples(1, 56, 12.0), 1);
  EXPECT_EQ(latticeSamples(1, 1, 12.0), 1);
  EXPECT_EQ(latticeSamples(5, 5, 4.0), 4);
}

TEST(LatticeSampling, HugeDensityClampsToEveryGridPoint) {
  for (const double density : {57.0, 1e9, 1e300, std::numeric_limits<double>::max()}) {
    EXPECT_EQ(latticeSamples(56, 56, density), 56) << density;
    EXPECT_EQ(latticeSamples(24, 56, density), 24) << density;
  }
}

TEST(LatticeSampling, RejectsAbsurdDensityAndDims) {
  for (const double density :
       {0.0, -0.0, -1.0, -1e300, std::numeric_limits<double>::quiet_NaN(),
        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(latticeSamples(24, 56, density), std::invalid_argument) << density;
  }
  EXPECT_THROW(latticeSamples(0, 56, 12.0), std::invalid_argument);
  EXPECT_THROW(latticeSamples(-3, 56, 12.0), std::invalid_argument);
  EXPECT_THROW(latticeSamples(57, 56, 12.0), std::invalid_argument);
  EXPECT_THROW(latticeSampleIndices(5, 0), std::invalid_argument);
  EXPECT_THROW(latticeSampleIndices(5, 6), std::invalid_argument);
  EXPECT_THROW(latticeSampleIndices(0, 1), std::invalid_argument);
}

TEST(LatticeSampling, IndicesSpanBothFacesEquallySpaced) {
  // round(k * (dim - 1) / (samples - 1)), halves up.
  EXPECT_EQ(latticeSampleIndices(56, 12),
            (std::vector<int>{0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55}));
  EXPECT_EQ(latticeSampleIndices(34, 7), (std::vector<int>{0, 6, 11, 17, 22, 28, 33}));
  EXPECT_EQ(latticeSampleIndices(24, 5), (std::vector<int>{0, 6, 12, 17, 23}));
  EXPECT_EQ(latticeSampleIndices(24, 2), (std::vector<int>{0, 23}));
  EXPECT_EQ(latticeSampleIndices(2, 2), (std::vector<int>{0, 1}));
  EXPECT_EQ(latticeSampleIndices(1, 1), (std::vector<int>{0}));
  EXPECT_EQ(latticeSampleIndices(9, 1), (std::vector<int>{0}));
  EXPECT_EQ(latticeSampleIndices(5, 5), (std::vector<int>{0, 1, 2, 3, 4}));

  for (int dim = 2; dim <= 120; ++dim) {
    for (int samples = 2; samples <= dim; ++samples) {
      const std::vector<int> indices = latticeSampleIndices(dim, samples);
      ASSERT_EQ(indices.size(), static_cast<std::size_t>(samples));
      EXPECT_EQ(indices.front(), 0);
      EXPECT_EQ(indices.back(), dim - 1);
      for (int k = 0; k < samples; ++k) {
        const double ideal = static_cast<double>(k) * (dim - 1) / (samples - 1);
        EXPECT_LE(std::abs(indices[static_cast<std::size_t>(k)] - ideal), 0.5)
            << dim << " " << samples << " " << k;
        if (k > 0) {
          EXPECT_GT(indices[static_cast<std::size_t>(k)], indices[k - 1u]);
        }
      }
    }
  }
}

TEST(LatticeSampling, IndicesDoNotOverflowOnTheLargestAxes) {
  constexpr int kHuge = std::numeric_limits<int>::max();
  const std::vector<int> indices = latticeSampleIndices(kHuge, 3);
  EXPECT_EQ(indices, (std::vector<int>{0, kHuge / 2, kHuge - 1}));
}

TEST(Lattice, LineAndSegmentCountsMatchDerivation) {
  const glm::ivec3 d = kQuakeDims;
  const std::vector<glm::vec3> positions = gridPositions(d);
  for (const DensityCase& c : kDensityCases) {
    const glm::ivec3 s = c.samples;
    SCOPED_TRACE(testing::Message() << "density " << c.density);

    // Full: a line along each axis through every sampled pair of the other two, one vertex per
    // grid point along it.
    const LatticeLines full = buildLattice(d, positions, options(LatticeKind::Full, c.density));
    const std::size_t fullLines = std::size_t{1} * s.y * s.z + s.x * s.z + s.x * s.y;
    const std::size_t fullVertices =
        std::size_t{1} * s.y * s.z * d.x + s.x * s.z * d.y + s.x * s.y * d.z;
    EXPECT_EQ(full.polylines.size(), fullLines);
    EXPECT_EQ(full.vertices.size(), fullVertices);
    EXPECT_EQ(full.segmentStarts.size(), fullVertices - fullLines);
    EXPECT_EQ(linesPerAxis(full), (std::array<int, 3>{s.y * s.z, s.x * s.z, s.x * s.y}));
    expectWellFormed(full, d, positions);

    // Kelp: only the vertical columns at every sampled (x, y).
    const LatticeLines kelp = buildLattice(d, positions, options(LatticeKind::Kelp, c.density));
    EXPECT_EQ(kelp.polylines.size(), static_cast<std::size_t>(s.x * s.y));
    EXPECT_EQ(kelp.vertices.size(), static_cast<std::size_t>(s.x * s.y * d.z));
    EXPECT_EQ(kelp.segmentStarts.size(), static_cast<std::size_t>(s.x * s.y * (d.z - 1)));
    expectWellFormed(kelp, d, positions);
  }
  // One literal, in case the derivation above and the code share a mistake: density 12 gives
  // 7 * 5 * 55 + 12 * 5 * 33 + 12 * 7 * 23 segments.
  const LatticeLines full = buildLattice(d, positions, options(LatticeKind::Full, 12.0));
  EXPECT_EQ(full.segmentStarts.size(), 5837u);
  EXPECT_EQ(full.polylines.size(), 179u);
}

TEST(Lattice, LinesSitExactlyOnTheSampledRowsAndColumns) {
  const glm::ivec3 d = kQuakeDims;
  const std::vector<glm::vec3> positions = gridPositions(d);
  const LatticeLines full = buildLattice(d, positions, options(LatticeKind::Full, 12.0));
  const std::array<std::vector<int>, 3> sampled{
      std::vector<int>{0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55},
      std::vector<int>{0, 6, 11, 17, 22, 28, 33}, std::vector<int>{0, 6, 12, 17, 23}};
  constexpr std::array<std::array<int, 2>, 3> kCross{{{1, 2}, {0, 2}, {0, 1}}};

  std::array<std::set<std::pair<int, int>>, 3> found;
  for (const LatticePolyline& line : full.polylines) {
    const glm::ivec3 first = unlinear(d, full.gridIndex[line.firstVertex]);
    const glm::ivec3 last = unlinear(d, full.gridIndex[line.firstVertex + line.vertexCount - 1]);
    const auto [b, c] = kCross[static_cast<std::size_t>(line.axis)];
    // A line spans its whole axis: the sampling picks lines, not vertices along them.
    EXPECT_EQ(first[line.axis], 0);
    EXPECT_EQ(last[line.axis], d[line.axis] - 1);
    EXPECT_EQ(line.vertexCount, static_cast<std::uint32_t>(d[line.axis]));
    EXPECT_TRUE(found[static_cast<std::size_t>(line.axis)].insert({first[b], first[c]}).second)
        << "duplicate line";
  }
  for (int a = 0; a < 3; ++a) {
    const auto [b, c] = kCross[static_cast<std::size_t>(a)];
    std::set<std::pair<int, int>> expected;
    for (const int ib : sampled[static_cast<std::size_t>(b)])
      for (const int ic : sampled[static_cast<std::size_t>(c)]) expected.insert({ib, ic});
    EXPECT_EQ(found[static_cast<std::size_t>(a)], expected) << "axis " << a;
  }
}

TEST(Lattice, WithDisplacementVerticesCoincideWithGlyphCentres) {
  const glm::ivec3 d = kQuakeDims;
  const std::vector<glm::vec3> grid = gridPositions(d);
  const std::vector<glm::vec3> displaced = displacedPositions(d);
  for (const LatticeKind kind : {LatticeKind::Full, LatticeKind::Kelp}) {
    const LatticeLines lattice = buildLattice(d, displaced, options(kind, 12.0));
    ASSERT_FALSE(lattice.vertices.empty());
    expectWellFormed(lattice, d, displaced);
    // The wires bend with the wave: hardly any vertex is where the undisplaced grid point was.
    std::size_t moved = 0;
    for (std::size_t v = 0; v < lattice.vertices.size(); ++v) {
      if (!bitEqual(lattice.vertices[v], grid[lattice.gridIndex[v]])) ++moved;
    }
    EXPECT_GT(moved, lattice.vertices.size() * 9 / 10);
  }
}

TEST(Lattice, KelpLinesRunOnlyAlongTheVerticalAxis) {
  EXPECT_EQ(LatticeOptions{}.verticalAxis, 2) << "scenes are z up";
  EXPECT_EQ(LatticeOptions{}.kind, LatticeKind::Kelp);
  const glm::ivec3 d = kQuakeDims;
  const std::vector<glm::vec3> positions = gridPositions(d);
  for (int vertical = 0; vertical < 3; ++vertical) {
    SCOPED_TRACE(testing::Message() << "vertical axis " << vertical);
    const LatticeLines kelp =
        buildLattice(d, positions, options(LatticeKind::Kelp, 12.0, vertical));
    expectWellFormed(kelp, d, positions);
    ASSERT_FALSE(kelp.polylines.empty());
    for (const LatticePolyline& line : kelp.polylines) EXPECT_EQ(line.axis, vertical);
    // Geometrically too: on the straight grid a segment changes only the vertical coordinate.
    for (const std::uint32_t s : kelp.segmentStarts) {
      const glm::vec3 step = kelp.vertices[s + 1] - kelp.vertices[s];
      for (int a = 0; a < 3; ++a) {
        if (a == vertical) {
          EXPECT_GT(step[a], 0.0f);
        } else {
          EXPECT_EQ(step[a], 0.0f);
        }
      }
    }
    const glm::ivec3 s = kDensityCases[4].samples;  // density 12
    int expectedLines = 1;
    for (int a = 0; a < 3; ++a)
      if (a != vertical) expectedLines *= s[a];
    EXPECT_EQ(kelp.polylines.size(), static_cast<std::size_t>(expectedLines));
  }
}

TEST(Lattice, FullLatticeHasLinesAlongAllThreeAxes) {
  const glm::ivec3 d{7, 5, 4};
  const std::vector<glm::vec3> positions = gridPositions(d);
  const LatticeLines full = buildLattice(d, positions, options(LatticeKind::Full, kEveryPoint));
  expectWellFormed(full, d, positions);
  // Every grid row and column: 5*4 along x, 7*4 along y, 7*5 along z.
  EXPECT_EQ(linesPerAxis(full), (std::array<int, 3>{20, 28, 35}));
  // Each interior grid edge appears exactly once: 6*5*4 + 7*4*4 + 7*5*3.
  EXPECT_EQ(full.segmentStarts.size(), 120u + 112u + 105u);
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const std::uint32_t s : full.segmentStarts)
    EXPECT_TRUE(edges.insert({full.gridIndex[s], full.gridIndex[s + 1]}).second);
}

TEST(Lattice, AxisWithOnePointHasOneSampleAndNoLinesAlongIt) {
  {
    const glm::ivec3 d{10, 1, 5};
    const std::vector<glm::vec3> positions = gridPositions(d);
    // samples: x = max(floor(12 * 10 / 10), 2) -> 10, y = 1, z = floor(12 * 5 / 10) = 6 -> 5.
    const LatticeLines full = buildLattice(d, positions, options(LatticeKind::Full, 12.0));
    expectWellFormed(full, d, positions);
    EXPECT_EQ(linesPerAxis(full), (std::array<int, 3>{1 * 5, 0, 10 * 1}));
    EXPECT_EQ(full.segmentStarts.size(), 5u * 9u + 10u * 4u);
    // Kelp along y, the flat axis, has nothing to draw.
    const LatticeLines kelpY = buildLattice(d, positions, options(LatticeKind::Kelp, 12.0, 1));
    EXPECT_TRUE(kelpY.vertices.empty());
    EXPECT_TRUE(kelpY.segmentStarts.empty());
    EXPECT_TRUE(kelpY.polylines.empty());
  }
  {
    const glm::ivec3 d{1, 1, 7};
    const std::vector<glm::vec3> positions = gridPositions(d);
    const LatticeLines kelp = buildLattice(d, positions, options(LatticeKind::Kelp, 12.0));
    expectWellFormed(kelp, d, positions);
    ASSERT_EQ(kelp.polylines.size(), 1u);
    EXPECT_EQ(kelp.polylines[0].vertexCount, 7u);
    EXPECT_EQ(buildLattice(d, positions, options(LatticeKind::Full, 12.0)), kelp);
  }
  {
    const glm::ivec3 d{1, 1, 1};
    const std::vector<glm::vec3> positions = gridPositions(d);
    const LatticeLines full = buildLattice(d, positions, options(LatticeKind::Full, 12.0));
    EXPECT_TRUE(full.vertices.empty());
    EXPECT_TRUE(full.polylines.empty());
  }
  {
    const glm::ivec3 d{4, 3, 1};  // a single horizontal slice: no kelp
    const std::vector<glm::vec3> positions = gridPositions(d);
    EXPECT_TRUE(buildLattice(d, positions, options(LatticeKind::Kelp, 12.0)).vertices.empty());
    const LatticeLines full = buildLattice(d, positions, options(LatticeKind::Full, 12.0));
    expectWellFormed(full, d, positions);
    EXPECT_EQ(linesPerAxis(full), (std::array<int, 3>{3, 4, 0}));
  }
}

TEST(Lattice, NonFinitePositionsMakeHoles) {
  const glm::ivec3 d{3, 3, 6};
  std::vector<glm::vec3> positions = gridPositions(d);
  // Column (1, 1): a hole in the middle splits it into k = 0..1 and k = 3..5.
  positions[linear(d, 1, 1, 2)] = glm::vec3(kNaN, 0.0f, 0.0f);
  // Column (0, 0): the top point is gone.
  positions[linear(d, 0, 0, 5)] = glm::vec3(0.0f, kInf, 0.0f);
  // Column (2, 2): holes at k = 1 and 3 strand k = 0 and k = 2 (no segment: dropped) and
  // leave k = 4..5.
  positions[linear(d, 2, 2, 1)] = glm::vec3(kNaN);
  positions[linear(d, 2, 2, 3)] = glm::vec3(0.0f, 0.0f, -kInf);

  const LatticeLines kelp = buildLattice(d, positions, options(LatticeKind::Kelp, kEveryPoint));
  expectWellFormed(kelp, d, positions);
  // 9 columns of 5 segments, less 2 + 1 + 4.
  EXPECT_EQ(kelp.segmentStarts.size(), 9u * 5u - 7u);
  // 6 intact columns, column (1, 1) in two, (0, 0) shortened, (2, 2) one piece.
  EXPECT_EQ(kelp.polylines.size(), 6u + 2u + 1u + 1u);
  const std::set<std::uint32_t> absent{static_cast<std::uint32_t>(linear(d, 1, 1, 2)),
                                       static_cast<std::uint32_t>(linear(d, 0, 0, 5)),
                                       static_cast<std::uint32_t>(linear(d, 2, 2, 0)),
                                       static_cast<std::uint32_t>(linear(d, 2, 2, 1)),
                                       static_cast<std::uint32_t>(linear(d, 2, 2, 2)),
                                       static_cast<std::uint32_t>(linear(d, 2, 2, 3))};
  for (const std::uint32_t g : kelp.gridIndex) EXPECT_EQ(absent.count(g), 0u) << g;
  EXPECT_EQ(kelp.vertices.size(), 9u * 6u - absent.size());

  // The full lattice survives the same holes.
  const LatticeLines full = buildLattice(d, positions, options(LatticeKind::Full, kEveryPoint));
  expectWellFormed(full, d, positions);

  // Nothing at all is finite: an empty lattice, not an error.
  const std::vector<glm::vec3> holes(pointCount(d), glm::vec3(kNaN));
  const LatticeLines none = buildLattice(d, holes, options(LatticeKind::Full, kEveryPoint));
  EXPECT_TRUE(none.vertices.empty());
  EXPECT_TRUE(none.segmentStarts.empty());
  EXPECT_TRUE(none.polylines.empty());
}

TEST(Lattice, OrderIsDeterministicAndDocumented) {
  const glm::ivec3 d{3, 2, 2};
  const std::vector<glm::vec3> positions = gridPositions(d);
  const LatticeLines full = buildLattice(d, positions, options(LatticeKind::Full, kEveryPoint));
  EXPECT_EQ(buildLattice(d, positions, options(LatticeKind::Full, kEveryPoint)), full);
  // x lines (z outer, y inner), then y lines (z outer, x inner), then z lines (y outer, x
  // inner); along each, increasing index. Linear index = i + 3 j + 6 k.
  const std::vector<std::uint32_t> expected{
      0, 1, 2, 3, 4, 5, 6, 7, 8, 9,  10, 11,  // x
      0, 3, 1, 4, 2, 5, 6, 9, 7, 10, 8,  11,  // y
      0, 6, 1, 7, 2, 8, 3, 9, 4, 10, 5,  11,  // z
  };
  EXPECT_EQ(full.gridIndex, expected);
  EXPECT_EQ(full.segmentStarts.front(), 0u);
  EXPECT_EQ(full.segmentStarts.size(), 4u * 2u + 6u * 1u + 6u * 1u);
}

TEST(Lattice, HugeDensityEqualsEveryGridPoint) {
  const glm::ivec3 d{9, 4, 6};
  const std::vector<glm::vec3> positions = gridPositions(d);
  const LatticeLines every = buildLattice(d, positions, options(LatticeKind::Full, 9.0));
  for (const double density : {1e9, 1e300, std::numeric_limits<double>::max()}) {
    EXPECT_EQ(buildLattice(d, positions, options(LatticeKind::Full, density)), every) << density;
  }
}

TEST(Lattice, RejectsBadInput) {
  const glm::ivec3 d{4, 3, 2};
  const std::vector<glm::vec3> positions = gridPositions(d);
  const std::vector<glm::vec3> shortBy1(positions.begin(), positions.end() - 1);
  EXPECT_THROW(buildLattice(d, shortBy1, options(LatticeKind::Full, 12.0)), std::invalid_argument);
  EXPECT_THROW(buildLattice({4, 0, 2}, {}, options(LatticeKind::Full, 12.0)),
               std::invalid_argument);
  EXPECT_THROW(buildLattice({-4, -3, 2}, positions, options(LatticeKind::Full, 12.0)),
               std::invalid_argument);
  for (const int axis : {-1, 3}) {
    for (const LatticeKind kind : {LatticeKind::Full, LatticeKind::Kelp}) {
      EXPECT_THROW(buildLattice(d, positions, options(kind, 12.0, axis)), std::invalid_argument);
    }
  }
  for (const double density : {0.0, -2.0, std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(buildLattice(d, positions, options(LatticeKind::Kelp, density)),
                 std::invalid_argument)
        << density;
  }
}

}  // namespace
}  // namespace gt::geometry
