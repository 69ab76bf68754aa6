// Marching tetrahedra: the isosurface of a scalar volume on a regular grid as an indexed,
// consistently oriented triangle soup (thesis §3.2: the ground-stiffness isosurface that outlines
// sediment basins, Figure 6.2). The first stage of geometry/isosurface.h, which cleans, smooths,
// decimates and adds normals; use this directly only when the raw extraction is wanted.
//
// Each cube of the grid is split into the six tetrahedra of its Kuhn (Freudenthal)
// triangulation, all sharing the diagonal from the cube's lowest corner to its highest. The split
// is the same in every cube, so neighbouring cubes cut their shared face along the same diagonal,
// and a tetrahedron has no ambiguous cases: the surface is crack-free and a combinatorial
// 2-manifold, closed away from the grid boundary and missing samples (and a geometric one too where
// no sample equals the isovalue). Lorensen–Cline marching cubes would need an ambiguity resolution
// (asymptotic decider, MC33) to promise the same; the price here is about twice the triangles of
// marching cubes at the same resolution.
//
// | parameter    | default | meaning                                                          |
// |--------------|---------|------------------------------------------------------------------|
// | isovalue     | 0       | the level; must be finite                                        |
// | insideAbove  | false   | inside is value < isovalue (false) or value > isovalue (true)    |
// | slabLayers   | 0       | cell layers per parallel task; 0 picks from the thread count     |
//
// Conventions:
// - Orientation: triangles are counter-clockwise seen from outside, so their normals point from
//   the inside region into the outside region. With the default, inside is below the isovalue:
//   a signed distance field's sphere gets outward normals, and a wave-speed volume's slow basin
//   (thesis: vs < 2.5 km/s) is the inside, its normals pointing into the stiffer rock.
// - Ties: a sample exactly at the isovalue counts as outside, in either mode (a symbolic
//   perturbation: the surface's topology is that of a slightly lower isovalue, in the default
//   mode), so the soup stays a combinatorial manifold. Its geometry need not be: the vertices of
//   all edges from such a sample to inside neighbours sit on the sample itself (t = 0 or 1), so
//   some vertices coincide and some triangles have zero area (also when a sample is within
//   float rounding of the isovalue). They are left as they are: merging them by position would
//   glue sheets of the surface that only touch there and turn a manifold into a pinched one.
//   isosurface.h collapses the zero-length edges where that keeps the topology, which removes
//   most zero-area triangles; the rest are invisible to a ray tracer.
// - Missing data: a cell with any non-finite sample (NaN, ±inf) produces nothing, leaving a hole
//   bounded by the neighbouring cells' triangles. Where two such cells meet only along an edge,
//   the vertex on that edge can be a pinch point (two fans); isosurface.h splits it. Skipping
//   only removes triangles, so edges stay shared by at most two, consistently oriented.
// - Vertices are shared per grid edge: the soup is already indexed, each vertex is computed once
//   from its edge's lower sample, and vertices appear in the order a serial scan (z, then y,
//   then x, cell by cell) first meets them. The scan runs over z-slabs in parallel (oneTBB) and
//   the slabs are merged in order, so the output is bit-identical for any thread count and any
//   slabLayers.
// - Positions are computed in double (origin + spacing · (index + t · edge)) and rounded to float.
//
// A scene asks for it through `[[context.isosurface]]` (docs/scene-format.md).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

namespace gt::geometry {

// A scalar volume: dims.x · dims.y · dims.z samples, x fastest, sample (i, j, k) at
// origin + spacing · (i, j, k). Spacing may differ per axis; it must be positive.
struct ScalarGrid {
  glm::ivec3 dims{0};
  glm::dvec3 origin{0.0};
  glm::dvec3 spacing{1.0};
  std::span<const float> values;

  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(dims.y) +
            static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(dims.x) +
           static_cast<std::size_t>(i);
  }
  float at(int i, int j, int k) const { return values[index(i, j, k)]; }
};

struct MarchingTetrahedraOptions {
  double isovalue = 0.0;
  bool insideAbove = false;
  int slabLayers = 0;
};

struct PolygonSoup {
  std::vector<glm::vec3> vertices;
  std::vector<glm::uvec3> triangles;
  // Cells not marched because a sample was not finite. While it is 0 the soup is an oriented
  // combinatorial 2-manifold by construction (see "Ties" for its geometry), and isosurface.h
  // builds its mesh without a repair pass.
  std::size_t skippedCells = 0;
};

// Throws std::invalid_argument when values.size() != dims.x·dims.y·dims.z, a dimension is
// negative, the spacing is not positive and finite, or the isovalue is not finite; and
// std::length_error when the surface has more vertices than 32-bit indices can address.
// A grid with fewer than two samples along some axis has no cells and gives an empty soup.
PolygonSoup marchingTetrahedra(const ScalarGrid& grid, const MarchingTetrahedraOptions& options);

}  // namespace gt::geometry
