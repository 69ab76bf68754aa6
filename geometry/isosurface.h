// isosurface: a scalar volume's isosurface as a render-ready TriangleMesh (geometry/mesh.h) with
// vertex normals: the thesis's ground-stiffness context surface (§3.2, Figure 6.2), or wavefront
// shells of |v|. Extraction is geometry/marching_tetrahedra.h (marching tetrahedra, parallel,
// already indexed and oriented); everything after it is CGAL 5.5, kept inside isosurface.cpp so
// that no other translation unit pays for CGAL's templates:
//
//   1. mesh: the soup, already indexed by grid edge, into a Surface_mesh
//      (Polygon_mesh_processing::polygon_soup_to_polygon_mesh). Only where missing samples
//      pinched vertices does PMP::orient_polygon_soup run first, to split them. Vertices that
//      coincide because samples equal the isovalue (marching_tetrahedra.h, "Ties") are not merged
//      by position (merge_duplicate_points_in_polygon_soup would glue sheets that only touch there
//      and force a whole-soup orient_polygon_soup); instead each zero-length edge is collapsed
//      where CGAL::Euler's link condition allows, which removes the zero-area triangles without
//      changing the topology, and components left without any area are removed;
//   2. decimation (optional): Surface_mesh_simplification::edge_collapse with Lindstrom–Turk
//      cost and placement and a bounded-normal-change filter (no collapse turns a triangle
//      over), until targetFaces triangles remain. Collapses keep the mesh manifold and closed
//      components closed. Border edges (grid boundary, holes) are pinned so open surfaces keep
//      ending exactly where the data does; a surface with much border, or whose remaining
//      collapses would all fold it, can therefore stop above the target (report.finalTriangles
//      says where);
//   3. smoothing (optional): smoothingIterations passes of PMP::tangential_relaxation (each
//      vertex towards its neighbours' centroid within its tangent plane, never turning a
//      triangle over), each pass projected back onto the surface as extracted. It evens out the
//      slivers marching tetrahedra leaves next to samples close to the isovalue, which shade
//      badly, without moving the surface; it is not a low-pass filter of the shape
//      (PMP::smooth_shape would be, and needs Eigen, absent here). Border vertices and those of
//      zero-area triangles stay put. PMP::angle_and_area_smoothing (angle part; the area part
//      needs Ceres) gives the same quality but requires a mesh with no degenerate triangle at
//      all, which quantised data does not give. It runs after decimation, on the triangles that
//      are rendered, and costs in proportion to them;
//   4. normals: PMP::compute_vertex_normals, unit length. A vertex whose every triangle has no
//      area (left by ties) borrows its neighbours' normals, since the renderer interpolates it
//      across the triangles it shares with them.
//
// Orientation is the extraction's and survives every stage: triangles are counter-clockwise seen
// from outside, normals point from the inside region into the outside one (inside = below the
// isovalue unless insideAbove). It is not "outward" per closed component (no
// PMP::is_outward_oriented fix-up): the inner wall of a hollow shell faces its cavity, as it
// should. orient_polygon_soup is only trusted to leave an already consistent soup alone, and a
// component it reverses anyway is turned back.
//
// | parameter           | default | meaning                                                     |
// |---------------------|---------|-------------------------------------------------------------|
// | isovalue            | 0       | the level (finite)                                          |
// | insideAbove         | false   | inside is value > isovalue instead of value < isovalue      |
// | smoothingIterations | 0       | tangential-relaxation passes (0: none); see 3.             |
// | targetFaces         | none    | decimate to this many triangles (none: keep all); see 2.    |
//
// Missing samples (NaN, ±inf) leave holes (marching_tetrahedra.h); the mesh is then open there.
//
// A scene asks for one through `[[context.isosurface]]` (docs/scene-format.md).
#pragma once

#include <cstddef>
#include <optional>

#include "geometry/marching_tetrahedra.h"
#include "geometry/mesh.h"

namespace gt::geometry {

struct IsosurfaceOptions {
  double isovalue = 0.0;
  bool insideAbove = false;
  int smoothingIterations = 0;
  std::optional<std::size_t> targetFaces = std::nullopt;
};

// What each stage did and how long it took (seconds, wall clock), for logs and the benchmark.
struct IsosurfaceReport {
  double extractSeconds = 0.0;
  double meshSeconds = 0.0;
  double smoothSeconds = 0.0;
  double decimateSeconds = 0.0;
  double normalSeconds = 0.0;
  std::size_t extractedTriangles = 0;
  std::size_t skippedCells = 0;         // cells with a missing (non-finite) sample
  std::size_t splitVertices = 0;        // pinched vertices duplicated into manifold ones
  std::size_t reversedComponents = 0;   // components orient_polygon_soup flipped, turned back
  std::size_t collapsedEdges = 0;       // zero-length edges collapsed (ties, see step 1)
  std::size_t removedComponents = 0;    // components without any area, removed (ties)
  std::size_t borderEdges = 0;          // where the surface is open (grid boundary, holes)
  std::size_t degenerateTriangles = 0;  // zero-area triangles in the result
  std::size_t finalTriangles = 0;
};

// Throws what marchingTetrahedra throws, and std::invalid_argument for a negative
// smoothingIterations or a targetFaces of 0. An isovalue the field never crosses gives an
// empty mesh. A few zero-area triangles can remain where samples equal the isovalue
// (report.degenerateTriangles).
TriangleMesh extractIsosurface(const ScalarGrid& grid, const IsosurfaceOptions& options,
                               IsosurfaceReport* report = nullptr);

// The CGAL stages alone, on a soup laid out as marchingTetrahedra makes it: indexed, consistently
// oriented, a combinatorial manifold except for pinched vertices, which it may have only when
// skippedCells > 0.
TriangleMesh processIsosurface(PolygonSoup soup, const IsosurfaceOptions& options,
                               IsosurfaceReport* report = nullptr);

}  // namespace gt::geometry
