// Isosurfaces (geometry/marching_tetrahedra.h, geometry/isosurface.h) on analytic fields whose
// exact surfaces are known: a sphere's and a torus's distance fields, planes, a surface cut by the
// grid boundary, missing samples, samples exactly at the isovalue. Each check states its tolerance
// and where the tolerance comes from.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "geometry/isosurface.h"
#include "geometry/marching_tetrahedra.h"

namespace gt::geometry {
namespace {

using Field = std::function<double(const glm::dvec3&)>;

struct Volume {
  std::vector<float> values;
  ScalarGrid grid;
};

Volume sample(glm::ivec3 dims, glm::dvec3 origin, glm::dvec3 spacing, const Field& f) {
  Volume v;
  v.values.resize(static_cast<std::size_t>(dims.x) * dims.y * dims.z);
  v.grid = {dims, origin, spacing, {}};
  for (int k = 0; k < dims.z; ++k) {
    for (int j = 0; j < dims.y; ++j) {
      for (int i = 0; i < dims.x; ++i) {
        v.values[v.grid.index(i, j, k)] =
            static_cast<float>(f(origin + spacing * glm::dvec3(i, j, k)));
      }
    }
  }
  v.grid.values = v.values;
  return v;
}

Field sphereDistance(glm::dvec3 centre, double radius) {
  return [=](const glm::dvec3& p) { return glm::length(p - centre) - radius; };
}

Field torusDistance(glm::dvec3 centre, double major, double minor) {
  return [=](const glm::dvec3& p) {
    const glm::dvec3 q = p - centre;
    const double ring = std::hypot(q.x, q.y) - major;
    return std::hypot(ring, q.z) - minor;
  };
}

glm::dvec3 d(const glm::vec3& v) {
  return glm::dvec3(v);
}

// Combinatorial facts about an indexed triangle list.
struct Topology {
  std::size_t vertices = 0;  // referenced by some triangle
  std::size_t edges = 0;
  std::size_t faces = 0;
  std::vector<std::pair<unsigned, unsigned>> border;  // directed, as the one triangle runs it
  std::size_t overShared = 0;                         // edges in three or more triangles
  std::size_t sameDirection = 0;                      // edges two triangles run the same way
  std::size_t nonManifoldVertices = 0;
  std::size_t collapsed = 0;  // triangles repeating a vertex index
  long euler() const { return long(vertices) - long(edges) + long(faces); }
  bool closedAndOriented() const {
    return border.empty() && overShared == 0 && sameDirection == 0 && nonManifoldVertices == 0 &&
           collapsed == 0;
  }
};

Topology topology(const std::vector<glm::uvec3>& triangles) {
  Topology t;
  t.faces = triangles.size();
  std::map<std::pair<unsigned, unsigned>, int> directed;
  std::set<unsigned> used;
  for (const glm::uvec3& tri : triangles) {
    if (tri.x == tri.y || tri.y == tri.z || tri.z == tri.x) ++t.collapsed;
    for (int c = 0; c < 3; ++c) {
      ++directed[{tri[c], tri[(c + 1) % 3]}];
      used.insert(tri[c]);
    }
  }
  t.vertices = used.size();
  std::set<std::pair<unsigned, unsigned>> seen;
  for (const auto& [edge, count] : directed) {
    const auto key = std::minmax(edge.first, edge.second);
    if (!seen.insert(key).second) continue;
    ++t.edges;
    const auto back = directed.find({edge.second, edge.first});
    const int reverse = back == directed.end() ? 0 : back->second;
    if (count + reverse > 2) ++t.overShared;
    if (count == 2 || reverse == 2) ++t.sameDirection;
    if (count + reverse == 1) {
      t.border.push_back(count == 1 ? edge : std::make_pair(edge.second, edge.first));
    }
  }
  // A vertex is manifold when the edges opposite it (its link) form one path or one cycle.
  std::map<unsigned, std::vector<std::pair<unsigned, unsigned>>> link;
  for (const glm::uvec3& tri : triangles) {
    for (int c = 0; c < 3; ++c) link[tri[c]].push_back({tri[(c + 1) % 3], tri[(c + 2) % 3]});
  }
  for (auto& [v, arcs] : link) {
    std::map<unsigned, unsigned> next;
    std::map<unsigned, int> indegree;
    for (const auto& [a, b] : arcs) {
      next[a] = b;
      ++indegree[b];
    }
    unsigned start = arcs.front().first;
    for (const auto& [a, b] : arcs) {
      if (!indegree.count(a)) start = a;  // a path starts where nothing comes in
    }
    std::size_t walked = 0;
    for (unsigned at = start; next.count(at) && walked <= arcs.size(); at = next[at]) {
      ++walked;
      if (next[at] == start) break;
    }
    if (walked != arcs.size()) ++t.nonManifoldVertices;
  }
  return t;
}

double signedVolume(const std::vector<glm::vec3>& p, const std::vector<glm::uvec3>& tris,
                    glm::dvec3 about) {
  double six = 0.0;
  for (const glm::uvec3& t : tris) {
    six += glm::dot(d(p[t.x]) - about, glm::cross(d(p[t.y]) - about, d(p[t.z]) - about));
  }
  return six / 6.0;
}

double area(const std::vector<glm::vec3>& p, const std::vector<glm::uvec3>& tris) {
  double twice = 0.0;
  for (const glm::uvec3& t : tris) {
    twice += glm::length(glm::cross(d(p[t.y]) - d(p[t.x]), d(p[t.z]) - d(p[t.x])));
  }
  return 0.5 * twice;
}

double smallestAngle(const std::vector<glm::vec3>& p, const glm::uvec3& t) {
  double smallest = std::numbers::pi;
  for (int c = 0; c < 3; ++c) {
    const glm::dvec3 a = d(p[t[(c + 1) % 3]]) - d(p[t[c]]);
    const glm::dvec3 b = d(p[t[(c + 2) % 3]]) - d(p[t[c]]);
    const double denom = glm::length(a) * glm::length(b);
    if (denom == 0.0) return 0.0;
    smallest = std::min(smallest, std::acos(std::clamp(glm::dot(a, b) / denom, -1.0, 1.0)));
  }
  return smallest;
}

double meanSmallestAngle(const TriangleMesh& m) {
  double sum = 0.0;
  for (const glm::uvec3& t : m.triangles) sum += smallestAngle(m.positions, t);
  return sum / double(m.triangles.size());
}

bool sameBits(const PolygonSoup& a, const PolygonSoup& b) {
  return a.vertices.size() == b.vertices.size() && a.triangles.size() == b.triangles.size() &&
         std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(glm::vec3)) ==
             0 &&
         std::memcmp(a.triangles.data(), b.triangles.data(),
                     a.triangles.size() * sizeof(glm::uvec3)) == 0;
}

// The reference sphere: radius 10 cells, centre off every grid plane, on a grid with a non-zero
// origin and a spacing that is not 1, so index-to-world mistakes show.
constexpr double kH = 0.5;
constexpr double kRadius = 10.0 * kH;
const glm::dvec3 kOrigin(-3.0, 2.0, 1.0);
const glm::dvec3 kCentre = kOrigin + kH * glm::dvec3(12.37, 12.71, 12.13);
const glm::ivec3 kSphereDims(26, 26, 26);

Volume referenceSphere() {
  return sample(kSphereDims, kOrigin, glm::dvec3(kH), sphereDistance(kCentre, kRadius));
}

// Linear interpolation of the distance field along an edge of length L puts the vertex on the
// chord, inside the sphere by at most L² / (8 r) (the chord's sagitta when the root is mid-edge;
// a 1-D search over all chords gives 0.03755 h for L = √3 h, r = 10 h, vs 3/80 = 0.0375). The
// longest Kuhn edge is the cube's body diagonal, √3 h, so with a 1 % allowance for the
// second-order term and float rounding of positions near 10:
const double kSagitta = 3.0 * kH * kH / (8.0 * kRadius) * 1.01;
constexpr double kFloatSlack = 1e-5;  // |p| ≈ 10: float rounding is 1e-6, with margin
const double kNormalCosine = std::cos(10.0 * std::numbers::pi / 180.0);

TEST(MarchingTetrahedra, SphereVerticesLieBetweenTheChordBoundAndTheSphere) {
  const Volume v = referenceSphere();
  const PolygonSoup soup = marchingTetrahedra(v.grid, {});
  ASSERT_GT(soup.triangles.size(), 1000u);
  double deepest = 0.0;
  for (const glm::vec3& p : soup.vertices) {
    const double r = glm::length(d(p) - kCentre);
    EXPECT_LE(r, kRadius + kFloatSlack);  // chords of a convex field lie inside
    deepest = std::max(deepest, kRadius - r);
  }
  EXPECT_LE(deepest, kSagitta + kFloatSlack);
  // And the bound is tight: some vertex sits at least half as deep, so a looser interpolation
  // (e.g. edge midpoints, off by up to h/2) or a shifted grid could not pass the check above.
  EXPECT_GT(deepest, 0.5 * kSagitta);
}

TEST(MarchingTetrahedra, SphereIsClosedOrientedManifoldGenusZero) {
  const Volume v = referenceSphere();
  const PolygonSoup soup = marchingTetrahedra(v.grid, {});
  const Topology t = topology(soup.triangles);
  EXPECT_TRUE(t.border.empty());
  EXPECT_EQ(t.overShared, 0u);
  EXPECT_EQ(t.sameDirection, 0u);
  EXPECT_EQ(t.nonManifoldVertices, 0u);
  EXPECT_EQ(t.collapsed, 0u);
  EXPECT_EQ(t.vertices, soup.vertices.size());  // every vertex is used: no strays
  EXPECT_EQ(t.euler(), 2);
}

// The polyhedron's vertices sit inside the sphere by up to the sagitta δ (0.375 % of r), so area
// and volume come out low, by at most about 2δ/r = 0.75 % and 3δ/r = 1.1 % if every vertex were
// that deep (the facets between them add a little): 1 % and 1.5 % bound them. The reference
// sphere measures −0.26 % and −0.50 %.
TEST(MarchingTetrahedra, SphereAreaAndVolumeMatchWithOutwardOrientation) {
  const Volume v = referenceSphere();
  const PolygonSoup soup = marchingTetrahedra(v.grid, {});
  const double exactArea = 4.0 * std::numbers::pi * kRadius * kRadius;
  const double exactVolume = 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius;
  EXPECT_NEAR(area(soup.vertices, soup.triangles), exactArea, 0.01 * exactArea);
  const double volume = signedVolume(soup.vertices, soup.triangles, kCentre);
  EXPECT_GT(volume, 0.0);  // counter-clockwise from outside
  EXPECT_NEAR(volume, exactVolume, 0.015 * exactVolume);
  // Every triangle faces away from the centre, not just the sum.
  for (const glm::uvec3& tri : soup.triangles) {
    const glm::dvec3 a = d(soup.vertices[tri.x]), b = d(soup.vertices[tri.y]);
    const glm::dvec3 c = d(soup.vertices[tri.z]);
    ASSERT_GT(glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0 - kCentre), 0.0);
  }
}

TEST(MarchingTetrahedra, InsideAboveReversesOrientationAndMatchesTheNegatedField) {
  const Volume v = referenceSphere();
  const PolygonSoup below = marchingTetrahedra(v.grid, {});
  const PolygonSoup above = marchingTetrahedra(v.grid, {0.0, true, 0});
  EXPECT_LT(signedVolume(above.vertices, above.triangles, kCentre), 0.0);

  // -f with inside above 0 is f with inside below 0, sample for sample: the same bits.
  std::vector<float> negated(v.values.size());
  std::transform(v.values.begin(), v.values.end(), negated.begin(), [](float x) { return -x; });
  ScalarGrid g = v.grid;
  g.values = negated;
  EXPECT_TRUE(sameBits(marchingTetrahedra(g, {0.0, true, 0}), below));
}

// Ties go outside: a lone sample at the isovalue among inside samples is enclosed by a closed
// surface of zero size (every vertex on that sample), a combinatorial sphere that meshing then
// removes, having no area; among outside samples it makes no surface at all.
TEST(MarchingTetrahedra, SamplesAtTheIsovalueCountAsOutside) {
  const glm::ivec3 dims(5, 5, 5);
  const int centre = 2;
  for (const bool insideAbove : {false, true}) {
    const float inside = insideAbove ? 1.0f : -1.0f;
    for (const float background : {inside, -inside}) {
      std::vector<float> values(5 * 5 * 5, background);
      ScalarGrid g{dims, glm::dvec3(0.0), glm::dvec3(1.0), values};
      values[g.index(centre, centre, centre)] = 0.0f;
      const PolygonSoup soup = marchingTetrahedra(g, {0.0, insideAbove, 0});
      if (background == inside) {
        ASSERT_FALSE(soup.triangles.empty());
        const Topology t = topology(soup.triangles);
        EXPECT_TRUE(t.closedAndOriented());
        EXPECT_EQ(t.euler(), 2);
        for (const glm::vec3& p : soup.vertices) EXPECT_EQ(p, glm::vec3(float(centre)));
        IsosurfaceReport report;
        EXPECT_TRUE(extractIsosurface(g, {.insideAbove = insideAbove}, &report).empty());
        EXPECT_EQ(report.removedComponents, 1u);
      } else {
        EXPECT_TRUE(soup.triangles.empty());
      }
    }
  }
}

TEST(MarchingTetrahedra, TorusHasEulerCharacteristicZero) {
  const glm::dvec3 centre(15.3, 15.6, 7.4);
  const Volume v =
      sample({32, 32, 16}, glm::dvec3(0.0), glm::dvec3(1.0), torusDistance(centre, 8.0, 3.0));
  const PolygonSoup soup = marchingTetrahedra(v.grid, {});
  const Topology t = topology(soup.triangles);
  EXPECT_TRUE(t.closedAndOriented());
  EXPECT_EQ(t.euler(), 0);
  const double exactVolume = 2.0 * std::numbers::pi * std::numbers::pi * 8.0 * 3.0 * 3.0;
  // r = 3 h is coarse: the sagitta is 1/8 h, 4 % of r, about 8 % of the volume.
  EXPECT_NEAR(signedVolume(soup.vertices, soup.triangles, centre), exactVolume, 0.1 * exactVolume);
}

// Linear interpolation is exact for a linear field, whatever the spacing per axis: every vertex
// lies on the plane up to float rounding, and every triangle faces +n (towards higher values).
TEST(MarchingTetrahedra, PlaneIsExactWithAnisotropicSpacing) {
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
  const glm::dvec3 origin(100.0, -20.0, 5.0);
  const glm::dvec3 spacing(0.7, 1.3, 0.45);
  // Off every sample: a sample within float rounding of the plane would put coincident
  // vertices (zero-area triangles) on it, which only the CGAL stage removes.
  const glm::dvec3 onPlane = origin + glm::dvec3(5.13, 4.37, 6.21);
  const Volume v = sample({12, 9, 20}, origin, spacing,
                          [&](const glm::dvec3& p) { return glm::dot(p - onPlane, n); });
  const PolygonSoup soup = marchingTetrahedra(v.grid, {});
  ASSERT_FALSE(soup.triangles.empty());
  // Coordinates near 100: float rounding 8e-6 per coordinate, the field's float samples 1e-6.
  constexpr double kTolerance = 3e-5;
  for (const glm::vec3& p : soup.vertices)
    EXPECT_NEAR(glm::dot(d(p) - onPlane, n), 0.0, kTolerance);
  for (const glm::uvec3& tri : soup.triangles) {
    const glm::dvec3 a = d(soup.vertices[tri.x]);
    const glm::dvec3 normal = glm::cross(d(soup.vertices[tri.y]) - a, d(soup.vertices[tri.z]) - a);
    ASSERT_GT(glm::dot(normal, n), 0.99 * glm::length(normal));
  }
  EXPECT_EQ(topology(soup.triangles).euler(), 1);  // a disk
}

bool onGridBoundary(const ScalarGrid& g, const glm::vec3& a, const glm::vec3& b) {
  constexpr double kOnPlane = 1e-5;
  for (int axis = 0; axis < 3; ++axis) {
    const double lo = g.origin[axis];
    const double hi = g.origin[axis] + g.spacing[axis] * (g.dims[axis] - 1);
    for (double plane : {lo, hi}) {
      if (std::abs(a[axis] - plane) < kOnPlane && std::abs(b[axis] - plane) < kOnPlane) {
        return true;
      }
    }
  }
  return false;
}

TEST(MarchingTetrahedra, SurfaceCutByTheGridIsOpenOnlyAtTheGridBoundary) {
  // A sphere centred near a corner: an eighth-and-more of it inside the grid.
  const Volume v =
      sample({20, 20, 20}, glm::dvec3(0.0), glm::dvec3(1.0), sphereDistance({2.3, 3.1, 1.7}, 9.0));
  const PolygonSoup soup = marchingTetrahedra(v.grid, {});
  const Topology t = topology(soup.triangles);
  ASSERT_FALSE(t.border.empty());
  EXPECT_EQ(t.overShared, 0u);
  EXPECT_EQ(t.sameDirection, 0u);
  EXPECT_EQ(t.nonManifoldVertices, 0u);
  for (const auto& [a, b] : t.border) {
    ASSERT_TRUE(onGridBoundary(v.grid, soup.vertices[a], soup.vertices[b]))
        << "border edge inside the grid";
  }
  EXPECT_EQ(t.euler(), 1);  // one patch, a disk

  // Through the CGAL stages too: still open at the boundary only, still facing outward.
  const TriangleMesh m = extractIsosurface(v.grid, {.isovalue = 0.0, .smoothingIterations = 2});
  const Topology mt = topology(m.triangles);
  ASSERT_FALSE(mt.border.empty());
  for (const auto& [a, b] : mt.border) {
    ASSERT_TRUE(onGridBoundary(v.grid, m.positions[a], m.positions[b]));
  }
}

// Cells touching a missing sample produce nothing; the rest of the surface is intact. The NaN
// samples sit on every other sample of every other row, alternating, in one plane near the
// sphere's top: each kills the 2 × 2 × 2 cells around it, and these blocks form a checkerboard
// whose squares meet at vertical grid edges only. Where the surface crosses such an edge its
// vertex has two separate fans (a pinch) that the CGAL stage must split.
TEST(MarchingTetrahedra, MissingSamplesLeaveHolesAndPinchesThatMeshingSplits) {
  Volume v = referenceSphere();
  const int k = 21;  // 8.9 cells above the centre, where the surface is nearly level
  std::size_t nanSamples = 0;
  // Interior samples only, so every one has its 8 cells.
  for (int j = 2; j + 1 < kSphereDims.y; j += 2) {
    for (int i = 2; i + 1 < kSphereDims.x; i += 2) {
      if ((i / 2 + j / 2) % 2 == 0) {
        v.values[v.grid.index(i, j, k)] = std::numeric_limits<float>::quiet_NaN();
        ++nanSamples;
      }
    }
  }
  const PolygonSoup soup = marchingTetrahedra(v.grid, {});
  const Topology t = topology(soup.triangles);
  ASSERT_FALSE(t.border.empty());
  EXPECT_EQ(t.overShared, 0u);
  EXPECT_EQ(t.sameDirection, 0u);
  // Every border edge lies on a cell next to the NaN plane: within one cell (z ± h) of it.
  const double planeZ = kOrigin.z + k * kH;
  for (const auto& [a, b] : t.border) {
    ASSERT_LE(std::abs(soup.vertices[a].z - planeZ), kH + kFloatSlack);
    ASSERT_LE(std::abs(soup.vertices[b].z - planeZ), kH + kFloatSlack);
  }
  const PolygonSoup full = marchingTetrahedra(referenceSphere().grid, {});
  EXPECT_LT(soup.triangles.size(), full.triangles.size());

  // Each NaN sample spoils the 8 cells around it; the blocks do not overlap.
  EXPECT_EQ(soup.skippedCells, 8u * nanSamples);

  IsosurfaceReport report;
  const TriangleMesh m = extractIsosurface(v.grid, {}, &report);
  EXPECT_EQ(report.skippedCells, soup.skippedCells);
  EXPECT_GT(report.borderEdges, 0u);
  const Topology mt = topology(m.triangles);
  EXPECT_EQ(mt.overShared, 0u);
  EXPECT_EQ(mt.sameDirection, 0u);
  EXPECT_EQ(mt.nonManifoldVertices, 0u);
  EXPECT_EQ(report.reversedComponents, 0u);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    ASSERT_GT(glm::dot(d(m.normals[i]), d(m.positions[i]) - kCentre), 0.0);
  }
  // Whether the checkerboard makes pinches depends on the surface's path through it; it does
  // here, which is what this test is for.
  EXPECT_GT(report.splitVertices, 0u);
  EXPECT_GT(t.nonManifoldVertices, 0u);
}

TEST(MarchingTetrahedra, OutputIsBitIdenticalForAnyThreadCountAndSlabSize) {
  // Several blobs (a sum of Gaussians), so slabs hold different amounts of surface, on a grid
  // whose side lengths share no factor with the slab sizes below.
  const Field blobs = [](const glm::dvec3& p) {
    const glm::dvec3 centres[] = {{8.2, 9.1, 10.3}, {20.5, 14.2, 22.8}, {12.9, 25.4, 30.1}};
    double s = 0.0;
    for (const glm::dvec3& c : centres) s += std::exp(-glm::dot(p - c, p - c) / 30.0);
    return s;
  };
  const Volume v = sample({31, 37, 41}, glm::dvec3(0.0), glm::dvec3(1.0), blobs);
  const MarchingTetrahedraOptions options{0.3, true, 0};
  PolygonSoup one, two;
  tbb::task_arena(1).execute([&] { one = marchingTetrahedra(v.grid, options); });
  tbb::task_arena(2).execute([&] { two = marchingTetrahedra(v.grid, options); });
  ASSERT_GT(one.triangles.size(), 1000u);
  EXPECT_TRUE(sameBits(one, two));
  for (int layers : {1, 2, 3, 7, 40, 1000}) {
    EXPECT_TRUE(sameBits(one, marchingTetrahedra(v.grid, {0.3, true, layers})))
        << layers << " layers per slab";
  }
  EXPECT_TRUE(topology(one.triangles).closedAndOriented());
  EXPECT_EQ(topology(one.triangles).euler(), 2 * 3);  // three separate spheres

  TriangleMesh m1, m2;
  const IsosurfaceOptions meshOptions{.isovalue = 0.3, .insideAbove = true};
  tbb::task_arena(1).execute([&] { m1 = extractIsosurface(v.grid, meshOptions); });
  tbb::task_arena(2).execute([&] { m2 = extractIsosurface(v.grid, meshOptions); });
  EXPECT_EQ(m1.positions, m2.positions);
  EXPECT_EQ(m1.normals, m2.normals);
  EXPECT_EQ(m1.triangles, m2.triangles);
}

TEST(MarchingTetrahedra, DegenerateInputsAreEmptyOrRejected) {
  const Volume v = referenceSphere();
  EXPECT_TRUE(marchingTetrahedra(v.grid, {100.0, false, 0}).triangles.empty());  // never crossed
  EXPECT_TRUE(extractIsosurface(v.grid, {.isovalue = -100.0}).empty());

  ScalarGrid flat = v.grid;
  flat.dims = {26, 26, 1};
  flat.values = std::span<const float>(v.values).first(26 * 26);
  EXPECT_TRUE(marchingTetrahedra(flat, {}).triangles.empty());  // no cells

  ScalarGrid wrong = v.grid;
  wrong.values = std::span<const float>(v.values).first(v.values.size() - 1);
  EXPECT_THROW(marchingTetrahedra(wrong, {}), std::invalid_argument);
  ScalarGrid badSpacing = v.grid;
  badSpacing.spacing.y = 0.0;
  EXPECT_THROW(marchingTetrahedra(badSpacing, {}), std::invalid_argument);
  EXPECT_THROW(marchingTetrahedra(v.grid, {std::nan(""), false, 0}), std::invalid_argument);
  EXPECT_THROW(extractIsosurface(v.grid, {.smoothingIterations = -1}), std::invalid_argument);
  EXPECT_THROW(extractIsosurface(v.grid, {.targetFaces = 0}), std::invalid_argument);
}

// ---- the CGAL stages ----

TEST(Isosurface, SphereMeshIsClosedOutwardAndKeepsTheExtractedVertices) {
  const Volume v = referenceSphere();
  const PolygonSoup soup = marchingTetrahedra(v.grid, {});
  IsosurfaceReport report;
  const TriangleMesh m = extractIsosurface(v.grid, {}, &report);
  // Nothing to split in a field without missing samples: the mesh is the soup, vertex for vertex.
  EXPECT_EQ(report.splitVertices, 0u);
  EXPECT_EQ(report.skippedCells, 0u);
  EXPECT_EQ(report.borderEdges, 0u);
  EXPECT_EQ(m.positions, soup.vertices);
  EXPECT_EQ(m.triangles, soup.triangles);
  EXPECT_EQ(report.finalTriangles, m.triangles.size());

  const Topology t = topology(m.triangles);
  EXPECT_TRUE(t.closedAndOriented());
  EXPECT_EQ(t.euler(), 2);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  // CGAL's vertex normals on the sphere: outward everywhere, and within 10° of the radial
  // direction (marching tetrahedra's slivers tilt them by 5.1° at worst here).
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const glm::dvec3 radial = glm::normalize(d(m.positions[i]) - kCentre);
    EXPECT_NEAR(glm::length(d(m.normals[i])), 1.0, 1e-6);
    ASSERT_GT(glm::dot(d(m.normals[i]), radial), kNormalCosine) << "vertex " << i;
  }
}

TEST(Isosurface, HollowShellInnerWallFacesItsCavity) {
  // Inside = between radii 4 and 8: the inner sphere's normals must point to the centre, which
  // a per-component "make it outward" fix would get wrong.
  const glm::dvec3 c(10.2, 10.4, 10.3);
  const Volume v = sample({22, 22, 22}, glm::dvec3(0.0), glm::dvec3(1.0), [&](const glm::dvec3& p) {
    return std::abs(glm::length(p - c) - 6.0) - 2.0;
  });
  const TriangleMesh m = extractIsosurface(v.grid, {});
  EXPECT_EQ(topology(m.triangles).euler(), 4);  // two spheres
  int inward = 0, outward = 0;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const glm::dvec3 radial = d(m.positions[i]) - c;
    const bool inner = glm::length(radial) < 6.0;
    const double facing = glm::dot(d(m.normals[i]), radial);
    ASSERT_TRUE(inner ? facing < 0.0 : facing > 0.0) << "vertex " << i;
    (inner ? inward : outward)++;
  }
  EXPECT_GT(inward, 0);
  EXPECT_GT(outward, 0);
}

// Samples exactly at the isovalue put the vertices of all their edges to inside neighbours on
// one point. Here the field is |p - c|² with c on a sample and r² = 25 an integer: every sample
// on the sphere (e.g. (3, 4, 0) from c) is exactly at the isovalue. The soup has coincident
// vertices and zero-area triangles, yet is a closed combinatorial sphere; meshing collapses the
// zero-length edges, and what is left is still a closed sphere, now without zero-area
// triangles, with outward unit normals everywhere.
TEST(Isosurface, SamplesAtTheIsovalueKeepAClosedManifold) {
  const glm::dvec3 c(8.0, 8.0, 8.0);
  const Field squared = [&](const glm::dvec3& p) { return glm::dot(p - c, p - c); };
  const Volume v = sample({17, 17, 17}, glm::dvec3(0.0), glm::dvec3(1.0), squared);
  const PolygonSoup soup = marchingTetrahedra(v.grid, {25.0, false, 0});
  std::set<std::tuple<float, float, float>> distinct;
  for (const glm::vec3& p : soup.vertices) distinct.insert({p.x, p.y, p.z});
  ASSERT_LT(distinct.size(), soup.vertices.size()) << "the test needs coincident vertices";
  EXPECT_TRUE(topology(soup.triangles).closedAndOriented());

  IsosurfaceReport report;
  const TriangleMesh m = extractIsosurface(v.grid, {.isovalue = 25.0}, &report);
  EXPECT_EQ(report.splitVertices, 0u);
  EXPECT_GT(report.collapsedEdges, 0u);
  EXPECT_EQ(report.degenerateTriangles, 0u);
  EXPECT_LT(m.triangles.size(), soup.triangles.size());
  const Topology t = topology(m.triangles);
  EXPECT_TRUE(t.closedAndOriented());
  EXPECT_EQ(t.euler(), 2);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_NEAR(glm::length(d(m.normals[i])), 1.0, 1e-6);
    ASSERT_GT(glm::dot(d(m.normals[i]), d(m.positions[i]) - c), 0.0) << "vertex " << i;
  }
  const double exactVolume = 4.0 / 3.0 * std::numbers::pi * 125.0;
  // Interpolating r² instead of r is first order: vertices up to ~h²/(4r) off; 5 % on volume.
  EXPECT_NEAR(signedVolume(m.positions, m.triangles, c), exactVolume, 0.05 * exactVolume);

  // Smoothing and decimation cope with the zero-area triangles too.
  const TriangleMesh processed = extractIsosurface(
      v.grid,
      {.isovalue = 25.0, .smoothingIterations = 3, .targetFaces = soup.triangles.size() / 3});
  const Topology pt = topology(processed.triangles);
  EXPECT_TRUE(pt.closedAndOriented());
  EXPECT_EQ(pt.euler(), 2);
  EXPECT_GT(signedVolume(processed.positions, processed.triangles, c), 0.9 * exactVolume);
}

// Far from the coordinate origin float rounds many vertices together (near 1e6, positions are
// multiples of 1/16 of a cell); the surface must still come out a closed, consistently
// oriented manifold around the same volume.
TEST(Isosurface, FarFromTheOriginFloatRoundingKeepsTheManifold) {
  const glm::dvec3 origin(1e6, 1e6, 1e6);
  const glm::dvec3 c = origin + glm::dvec3(8.1, 7.9, 8.2);
  const Volume v = sample({17, 17, 17}, origin, glm::dvec3(1.0), sphereDistance(c, 5.0));
  const PolygonSoup soup = marchingTetrahedra(v.grid, {});
  std::set<std::tuple<float, float, float>> distinct;
  for (const glm::vec3& p : soup.vertices) distinct.insert({p.x, p.y, p.z});
  ASSERT_LT(distinct.size(), soup.vertices.size()) << "the test needs coincident vertices";
  const TriangleMesh m = extractIsosurface(v.grid, {});
  const Topology t = topology(m.triangles);
  EXPECT_TRUE(t.closedAndOriented());
  EXPECT_EQ(t.euler(), 2);
  const double exactVolume = 4.0 / 3.0 * std::numbers::pi * 125.0;
  EXPECT_NEAR(signedVolume(m.positions, m.triangles, c), exactVolume, 0.05 * exactVolume);
}

// A whole plane of samples at the isovalue: the vertices of every edge reaching it sit on its
// samples and most triangles have no area; after the zero-length collapses the rest must tile
// the plane exactly once.
TEST(Isosurface, APlaneOfSamplesAtTheIsovalueTilesThePlane) {
  const int n = 9;
  const Volume v = sample({n, n, n}, glm::dvec3(0.0), glm::dvec3(1.0),
                          [](const glm::dvec3& p) { return p.z - 4.0; });
  IsosurfaceReport report;
  const TriangleMesh m = extractIsosurface(v.grid, {}, &report);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(report.degenerateTriangles, 0u);
  for (const glm::vec3& p : m.positions) ASSERT_EQ(p.z, 4.0f);
  EXPECT_NEAR(area(m.positions, m.triangles), double(n - 1) * (n - 1), 1e-9);
  double upward = 0.0;  // signed area seen from +z: the tiling faces z > 4, the outside
  for (const glm::uvec3& tri : m.triangles) {
    const glm::dvec3 a = d(m.positions[tri.x]);
    upward += 0.5 * glm::cross(d(m.positions[tri.y]) - a, d(m.positions[tri.z]) - a).z;
  }
  EXPECT_NEAR(upward, double(n - 1) * (n - 1), 1e-9);
  const Topology t = topology(m.triangles);
  EXPECT_EQ(t.overShared, 0u);
  EXPECT_EQ(t.sameDirection, 0u);
  EXPECT_EQ(t.nonManifoldVertices, 0u);
  EXPECT_EQ(t.euler(), 1);
  for (const glm::vec3& normal : m.normals) EXPECT_NEAR(normal.z, 1.0f, 1e-6f);
}

// Quantised random fields: most samples sit exactly at the isovalue, so vertices coincide and
// triangles have no area; NaN cells add holes and pinches; far from the origin float rounding
// makes more coincidences. Whatever
// the repair makes of that, the result must be a consistently oriented manifold (open or not)
// with unit normals, after decimation and smoothing too.
TEST(Isosurface, QuantisedRandomFieldsGiveOrientedManifolds) {
  std::mt19937 rng(20240611);
  constexpr int kTrials = 36;  // 0.2 s in Release, 30 s in the sanitised Debug build
  for (int trial = 0; trial < kTrials; ++trial) {
    const int n = 4 + trial % 5;  // coprime with the % 4 below, so sizes meet every case
    const int levels = 2 + trial % 3;
    std::vector<float> values(static_cast<std::size_t>(n) * n * n);
    for (float& x : values) x = static_cast<float>(rng() % levels);
    if (trial % 4 == 0) values[rng() % values.size()] = std::numeric_limits<float>::quiet_NaN();
    // Every fourth trial far from the origin, where float rounding makes more of them coincide.
    const glm::dvec3 origin(trial % 4 == 3 ? 1e6 : 0.0);
    const ScalarGrid g{glm::ivec3(n), origin, glm::dvec3(1.0), values};
    IsosurfaceOptions options{.isovalue = 1.0, .insideAbove = trial % 2 == 1};
    if (trial % 3 == 1) options.smoothingIterations = 2;
    if (trial % 3 == 2) options.targetFaces = 30;
    IsosurfaceReport report;
    const TriangleMesh m = extractIsosurface(g, options, &report);
    const Topology t = topology(m.triangles);
    ASSERT_EQ(t.overShared, 0u) << "trial " << trial;
    ASSERT_EQ(t.sameDirection, 0u) << "trial " << trial;
    ASSERT_EQ(t.nonManifoldVertices, 0u) << "trial " << trial;
    ASSERT_EQ(t.collapsed, 0u) << "trial " << trial;
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (const glm::vec3& normal : m.normals) ASSERT_NEAR(glm::length(normal), 1.0f, 1e-5f);
  }
}

// orient_polygon_soup keeps each component's first polygon as it is and flips the rest to
// match. On a soup whose first triangle alone is reversed, that would reverse the whole closed
// surface; the component must come back facing the way most of its triangles did. The soup
// claims a skipped cell, as a soup with holes would, so that the pinch-splitting pass runs.
TEST(Isosurface, AComponentOrientPolygonSoupFlipsIsTurnedBack) {
  // A tetrahedron, counter-clockwise from outside except the first face.
  PolygonSoup soup;
  soup.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  soup.triangles = {{0, 1, 2}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  soup.skippedCells = 1;
  const glm::dvec3 inside(0.1, 0.1, 0.1);
  IsosurfaceReport report;
  const TriangleMesh m = processIsosurface(soup, {}, &report);
  EXPECT_EQ(report.reversedComponents, 1u);
  EXPECT_TRUE(topology(m.triangles).closedAndOriented());
  EXPECT_GT(signedVolume(m.positions, m.triangles, inside), 0.0);
}

// Lindstrom–Turk decimation to a quarter of the faces: the target is reached (a collapse
// removes two faces, so target or target − 1), the mesh stays a closed oriented sphere, and
// vertices stay as near it as the extraction's did (two sagittas; Lindstrom–Turk placement
// preserves volume and measures 0.014 h here, closer than the extraction's 0.037 h).
TEST(Isosurface, DecimationReachesTheTargetAndStaysClosed) {
  const Volume v = referenceSphere();
  IsosurfaceReport report;
  const std::size_t full = marchingTetrahedra(v.grid, {}).triangles.size();
  const std::size_t target = full / 4;
  const TriangleMesh m = extractIsosurface(v.grid, {.targetFaces = target}, &report);
  EXPECT_LE(m.triangles.size(), target);
  EXPECT_GE(m.triangles.size() + 1, target);
  const Topology t = topology(m.triangles);
  EXPECT_TRUE(t.closedAndOriented());
  EXPECT_EQ(t.euler(), 2);
  EXPECT_EQ(m.positions.size(), t.vertices);  // no stray vertices left by the collapses
  const double exactVolume = 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius;
  EXPECT_NEAR(signedVolume(m.positions, m.triangles, kCentre), exactVolume, 0.02 * exactVolume);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const glm::dvec3 radial = d(m.positions[i]) - kCentre;
    ASSERT_NEAR(glm::length(radial), kRadius, 2.0 * kSagitta);
    // No folded neighbourhoods: normals stay within 10° of radial (measured: 1.2°).
    ASSERT_GT(glm::dot(d(m.normals[i]), glm::normalize(radial)), kNormalCosine);
  }
  // Asking for more faces than there are changes nothing.
  EXPECT_EQ(extractIsosurface(v.grid, {.targetFaces = 10 * full}).triangles.size(), full);
}

// Smoothing (tangential relaxation) moves vertices within the surface (each pass is projected
// back onto the extracted triangles), so the radius stays within the facets' depth (two
// sagittas allowed; measured 0.037 h, as before smoothing) while the triangles get rounder:
// the mean smallest angle goes from 30.6° to 46.5° in five passes; a 30 % gain is required.
TEST(Isosurface, SmoothingImprovesAnglesAndKeepsTheRadius) {
  const Volume v = referenceSphere();
  const TriangleMesh raw = extractIsosurface(v.grid, {});
  const TriangleMesh smooth = extractIsosurface(v.grid, {.smoothingIterations = 5});
  ASSERT_EQ(smooth.triangles, raw.triangles);  // connectivity unchanged
  EXPECT_GT(meanSmallestAngle(smooth), meanSmallestAngle(raw) * 1.3);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < smooth.positions.size(); ++i) {
    const glm::dvec3 radial = d(smooth.positions[i]) - kCentre;
    ASSERT_NEAR(glm::length(radial), kRadius, 2.0 * kSagitta);
    ASSERT_GT(glm::dot(d(smooth.normals[i]), radial), 0.0);
    if (smooth.positions[i] != raw.positions[i]) ++moved;
  }
  EXPECT_GT(moved, smooth.positions.size() / 2);
  EXPECT_TRUE(topology(smooth.triangles).closedAndOriented());
}

TEST(Isosurface, DecimationThenSmoothingOnATorus) {
  const glm::dvec3 centre(15.3, 15.6, 7.4);
  const Volume v =
      sample({32, 32, 16}, glm::dvec3(0.0), glm::dvec3(1.0), torusDistance(centre, 8.0, 3.0));
  const std::size_t target = marchingTetrahedra(v.grid, {}).triangles.size() / 2;
  const TriangleMesh m =
      extractIsosurface(v.grid, {.smoothingIterations = 3, .targetFaces = target});
  EXPECT_LE(m.triangles.size(), target);
  EXPECT_GE(m.triangles.size() + 1, target);
  const Topology t = topology(m.triangles);
  EXPECT_TRUE(t.closedAndOriented());
  EXPECT_EQ(t.euler(), 0);
}

}  // namespace
}  // namespace gt::geometry
