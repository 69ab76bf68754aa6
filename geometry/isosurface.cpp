// The CGAL half of isosurface extraction (geometry/isosurface.h): meshing, decimation, smoothing
// and normals on a Surface_mesh. This is the only translation unit that includes CGAL.
#include "geometry/isosurface.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/tangential_relaxation.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Constrained_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/boost/graph/Euler_operations.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace gt::geometry {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Mesh = CGAL::Surface_mesh<Point>;
using VertexIndex = Mesh::Vertex_index;
using FaceIndex = Mesh::Face_index;
using EdgeIndex = Mesh::Edge_index;
using Polygon = std::array<std::size_t, 3>;

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - start_).count();
    start_ = now;
    return seconds;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// orient_polygon_soup copies its visitor, so the state it fills lives outside.
struct OrientationLog {
  std::vector<char> reversed;
  std::size_t duplicated = 0;
};

struct OrientationVisitor : PMP::Default_orientation_visitor {
  OrientationLog* log;
  explicit OrientationVisitor(OrientationLog* l) : log(l) {}
  void polygon_orientation_reversed(std::size_t polygon) {
    log->reversed[polygon] = static_cast<char>(!log->reversed[polygon]);
  }
  void duplicated_vertex(std::size_t, std::size_t) { ++log->duplicated; }
};

// Stops the collapse once the face count, not CGAL 5.5's edge count, reaches the target:
// Surface_mesh::number_of_faces() already discounts the faces a collapse removed.
class FaceCountStop {
 public:
  FaceCountStop(const Mesh& mesh, std::size_t target) : mesh_(mesh), target_(target) {}
  template <typename FT, typename Profile>
  bool operator()(const FT&, const Profile&, std::size_t, std::size_t) const {
    return mesh_.number_of_faces() <= target_;
  }

 private:
  const Mesh& mesh_;
  std::size_t target_;
};

// Ties put several vertices on one sample (marching_tetrahedra.h). Each zero-length edge between
// two of them is collapsed where that keeps the topology (CGAL::Euler's link condition): the
// topology-aware counterpart of merging duplicate points, which never glues sheets that only
// touch. Nothing moves; a collapse removes the (zero-area) triangles on the edge. Collapsing
// one edge can make another collapsible, hence the passes; the order is the edges' index order.
std::size_t collapseZeroLengthEdges(Mesh& mesh) {
  std::vector<EdgeIndex> zero;
  for (EdgeIndex e : mesh.edges()) {
    if (mesh.point(mesh.vertex(e, 0)) == mesh.point(mesh.vertex(e, 1))) zero.push_back(e);
  }
  std::size_t collapsed = 0;
  for (bool progress = !zero.empty(); progress;) {
    progress = false;
    for (EdgeIndex& e : zero) {
      if (e == EdgeIndex() || mesh.is_removed(e)) continue;
      if (!CGAL::Euler::does_satisfy_link_condition(e, mesh)) continue;
      CGAL::Euler::collapse_edge(e, mesh);
      e = EdgeIndex();
      ++collapsed;
      progress = true;
    }
  }
  return collapsed;
}

std::size_t countDegenerateFaces(const Mesh& mesh) {
  std::size_t count = 0;
  for (FaceIndex f : mesh.faces()) {
    if (PMP::is_degenerate_triangle_face(f, mesh)) ++count;
  }
  return count;
}

// What collapsing leaves of a sample enclosed alone (a closed surface of zero size, down to a
// tetrahedron the link condition will not collapse) has no area anywhere: it goes, whole.
std::size_t removeComponentsWithoutArea(Mesh& mesh) {
  if (countDegenerateFaces(mesh) == 0) return 0;
  auto component = mesh.add_property_map<FaceIndex, std::size_t>("f:area_component", 0).first;
  const std::size_t count = PMP::connected_components(mesh, component);
  std::vector<char> hasArea(count, 0);
  for (FaceIndex f : mesh.faces()) {
    if (!PMP::is_degenerate_triangle_face(f, mesh)) hasArea[component[f]] = 1;
  }
  std::vector<std::size_t> empty;
  for (std::size_t c = 0; c < count; ++c) {
    if (!hasArea[c]) empty.push_back(c);
  }
  if (!empty.empty()) PMP::remove_connected_components(mesh, empty, component);
  mesh.remove_property_map(component);
  return empty.size();
}

Mesh buildMesh(PolygonSoup&& soup, IsosurfaceReport& report) {
  const std::size_t skippedCells = soup.skippedCells;
  std::vector<Point> points;
  points.reserve(soup.vertices.size());
  for (const glm::vec3& v : soup.vertices) points.emplace_back(v.x, v.y, v.z);
  soup.vertices = {};
  std::vector<Polygon> polygons;
  polygons.reserve(soup.triangles.size());
  for (const glm::uvec3& t : soup.triangles) polygons.push_back({t.x, t.y, t.z});
  soup.triangles = {};

  // The soup is already indexed by grid edge and is an oriented combinatorial manifold unless
  // missing cells pinched some vertices (marching_tetrahedra.h). Coincident vertices (ties) are
  // deliberately not merged by position (merge_duplicate_points_in_polygon_soup): that would
  // glue sheets that merely touch, and the pinches it made would need orient_polygon_soup on the
  // whole soup, about 2 s per million triangles; collapseZeroLengthEdges merges them safely
  // instead. Pinches from missing cells do need orient_polygon_soup: it splits them, and on a
  // consistently oriented soup it reverses nothing (checked below all the same).
  // polygon_soup_to_polygon_mesh checks the result in debug builds
  // (is_polygon_soup_a_polygon_mesh).
  OrientationLog log;
  log.reversed.assign(polygons.size(), 0);
  if (skippedCells > 0) {
    PMP::orient_polygon_soup(points, polygons, PMP::parameters::visitor(OrientationVisitor(&log)));
    report.splitVertices = log.duplicated;
  }

  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  if (mesh.number_of_faces() != polygons.size()) {
    throw std::logic_error("isosurface: mesh lost faces of the soup");
  }

  // Faces were added in polygon order, so face i is polygon i. A component that orient_polygon_
  // soup mostly reversed (it keeps each component's first polygon as it is, so a soup whose
  // first polygon alone is wrong gets everything else flipped) is turned back to the majority's
  // orientation, the extraction's.
  if (std::find(log.reversed.begin(), log.reversed.end(), 1) != log.reversed.end()) {
    auto component = mesh.add_property_map<FaceIndex, std::size_t>("f:component", 0).first;
    const std::size_t count = PMP::connected_components(mesh, component);
    std::vector<std::size_t> reversed(count, 0), total(count, 0);
    for (FaceIndex f : mesh.faces()) {
      ++total[component[f]];
      if (log.reversed[static_cast<std::size_t>(f)]) ++reversed[component[f]];
    }
    std::vector<FaceIndex> flip;
    for (FaceIndex f : mesh.faces()) {
      if (2 * reversed[component[f]] > total[component[f]]) flip.push_back(f);
    }
    for (std::size_t c = 0; c < count; ++c) {
      if (2 * reversed[c] > total[c]) ++report.reversedComponents;
    }
    if (!flip.empty()) PMP::reverse_face_orientations(flip, mesh);
    mesh.remove_property_map(component);
  }
  report.collapsedEdges = collapseZeroLengthEdges(mesh);
  report.removedComponents = removeComponentsWithoutArea(mesh);
  if (mesh.has_garbage()) mesh.collect_garbage();
  for (EdgeIndex e : mesh.edges()) {
    if (mesh.is_border(e)) ++report.borderEdges;
  }
  return mesh;
}

void decimate(Mesh& mesh, std::size_t targetFaces) {
  if (mesh.number_of_faces() <= targetFaces) return;
  // Border edges (grid boundary, holes of missing data) are pinned so an open surface keeps
  // ending exactly where the data does.
  auto constrained = mesh.add_property_map<EdgeIndex, bool>("e:constrained", false).first;
  for (EdgeIndex e : mesh.edges()) constrained[e] = mesh.is_border(e);
  using Placement =
      SMS::Constrained_placement<SMS::LindstromTurk_placement<Mesh>, decltype(constrained)>;
  // The filter refuses collapses that would turn a neighbouring triangle over, which the
  // Lindstrom–Turk placement alone allows next to marching tetrahedra's slivers.
  SMS::edge_collapse(mesh, FaceCountStop(mesh, targetFaces),
                     CGAL::parameters::edge_is_constrained_map(constrained)
                         .get_placement(Placement(constrained))
                         .filter(SMS::Bounded_normal_change_filter<>()));
  mesh.remove_property_map(constrained);
  mesh.collect_garbage();
}

// Tangential relaxation (PMP::tangential_relaxation: each vertex towards the centroid of its
// neighbours, within its tangent plane, a move halved until no triangle turns over), one pass
// at a time, each followed by projecting the moved vertices back onto the surface as extracted
// (an AABB tree of its triangles), so the shape stays the extraction's while the triangles even
// out. Pinned: border vertices (grid boundary, holes), so open surfaces keep ending where the
// data does, and the vertices of zero-area triangles left by ties, which have no tangent plane.
// Not PMP::angle_and_area_smoothing: CGAL 5.5 requires a mesh without any degenerate triangle
// for it (quantised data keeps some, see collapseZeroLengthEdges), and with its safety checks
// on it stops without reprojecting once a whole-mesh self-intersection test fails.
void smooth(Mesh& mesh, int iterations) {
  using Triangle = Kernel::Triangle_3;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

  auto pinned = mesh.add_property_map<VertexIndex, bool>("v:pinned", false).first;
  std::vector<Triangle> surface;
  surface.reserve(mesh.number_of_faces());
  for (FaceIndex f : mesh.faces()) {
    const auto h = mesh.halfedge(f);
    const VertexIndex a = mesh.source(h), b = mesh.target(h), c = mesh.target(mesh.next(h));
    if (PMP::is_degenerate_triangle_face(f, mesh)) {
      pinned[a] = pinned[b] = pinned[c] = true;
    } else {
      surface.emplace_back(mesh.point(a), mesh.point(b), mesh.point(c));
    }
  }
  for (auto h : mesh.halfedges()) {
    if (mesh.is_border(h)) pinned[mesh.target(h)] = true;
  }
  std::vector<VertexIndex> movable;
  for (VertexIndex v : mesh.vertices()) {
    if (!pinned[v]) movable.push_back(v);
  }
  mesh.remove_property_map(pinned);
  if (surface.empty() || movable.empty()) return;

  Tree tree(surface.cbegin(), surface.cend());
  tree.accelerate_distance_queries();
  for (int pass = 0; pass < iterations; ++pass) {
    PMP::tangential_relaxation(movable, mesh, CGAL::parameters::number_of_iterations(1));
    for (VertexIndex v : movable) mesh.point(v) = tree.closest_point(mesh.point(v));
  }
}

// A vertex whose triangles all have no area (next to a sample at the isovalue, see
// marching_tetrahedra.h) gets no normal from CGAL, yet its position is shared by vertices of
// triangles that do have area, and the renderer interpolates its normal across those. It takes
// the sum of its neighbours' normals, ring by ring, each pass reading only the previous one's,
// so the result does not depend on the order vertices are visited in.
template <typename NormalMap>
void borrowNormals(const Mesh& mesh, NormalMap& normals) {
  std::vector<VertexIndex> missing;
  for (VertexIndex v : mesh.vertices()) {
    if (normals[v] == CGAL::NULL_VECTOR) missing.push_back(v);
  }
  std::vector<std::pair<VertexIndex, Vector>> found;
  while (!missing.empty()) {
    found.clear();
    std::vector<VertexIndex> still;
    for (VertexIndex v : missing) {
      Vector sum = CGAL::NULL_VECTOR;
      for (VertexIndex w : mesh.vertices_around_target(mesh.halfedge(v))) sum = sum + normals[w];
      if (sum.squared_length() > 0.0) {
        found.emplace_back(v, sum / std::sqrt(sum.squared_length()));
      } else {
        still.push_back(v);
      }
    }
    if (found.empty()) break;  // components without any area: nothing to borrow from
    for (const auto& [v, n] : found) normals[v] = n;
    missing = std::move(still);
  }
}

TriangleMesh toTriangleMesh(Mesh& mesh, IsosurfaceReport& report, Stopwatch& clock) {
  if (mesh.has_garbage()) mesh.collect_garbage();
  auto normals = mesh.add_property_map<VertexIndex, Vector>("v:normal", CGAL::NULL_VECTOR).first;
  PMP::compute_vertex_normals(mesh, normals);
  borrowNormals(mesh, normals);

  TriangleMesh out;
  out.positions.reserve(mesh.number_of_vertices());
  out.normals.reserve(mesh.number_of_vertices());
  for (VertexIndex v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    out.positions.emplace_back(p.x(), p.y(), p.z());
    Vector n = normals[v];
    // Left without a normal: only vertices of a component with no area at all (a tie sample
    // enclosed alone); any unit vector beats a NaN in the renderer, and nothing there is shaded.
    const double length = std::sqrt(n.squared_length());
    out.normals.push_back(length > 0.0 ? glm::vec3(n.x() / length, n.y() / length, n.z() / length)
                                       : glm::vec3(0.0f, 0.0f, 1.0f));
  }
  out.triangles.reserve(mesh.number_of_faces());
  for (FaceIndex f : mesh.faces()) {
    glm::uvec3 tri;
    int corner = 0;
    for (VertexIndex v : mesh.vertices_around_face(mesh.halfedge(f))) {
      tri[corner++] = static_cast<unsigned>(static_cast<std::size_t>(v));
    }
    out.triangles.push_back(tri);
  }
  report.normalSeconds = clock.lap();
  report.finalTriangles = out.triangles.size();
  report.degenerateTriangles = countDegenerateFaces(mesh);
  return out;
}

void validate(const IsosurfaceOptions& options) {
  if (options.smoothingIterations < 0) {
    throw std::invalid_argument("isosurface: smoothing iterations must be 0 or more");
  }
  if (options.targetFaces && *options.targetFaces == 0) {
    throw std::invalid_argument("isosurface: target_faces must be positive");
  }
}

}  // namespace

TriangleMesh processIsosurface(PolygonSoup soup, const IsosurfaceOptions& options,
                               IsosurfaceReport* report) {
  validate(options);
  IsosurfaceReport local;
  IsosurfaceReport& r = report ? *report : local;
  r.extractedTriangles = soup.triangles.size();
  r.skippedCells = soup.skippedCells;
  if (soup.triangles.empty()) return {};

  Stopwatch clock;
  Mesh mesh = buildMesh(std::move(soup), r);
  r.meshSeconds = clock.lap();
  if (options.targetFaces) decimate(mesh, *options.targetFaces);
  r.decimateSeconds = clock.lap();
  if (options.smoothingIterations > 0) smooth(mesh, options.smoothingIterations);
  r.smoothSeconds = clock.lap();
  return toTriangleMesh(mesh, r, clock);
}

TriangleMesh extractIsosurface(const ScalarGrid& grid, const IsosurfaceOptions& options,
                               IsosurfaceReport* report) {
  validate(options);
  IsosurfaceReport local;
  IsosurfaceReport& r = report ? *report : local;
  Stopwatch clock;
  PolygonSoup soup = marchingTetrahedra(grid, {options.isovalue, options.insideAbove, 0});
  r.extractSeconds = clock.lap();
  return processIsosurface(std::move(soup), options, &r);
}

}  // namespace gt::geometry
