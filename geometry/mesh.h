// mesh: a plain indexed triangle mesh with one normal per vertex, the hand-over format between
// context geometry built here (isosurfaces, geometry/isosurface.h) and the tracer, which gives it
// to Embree as one RTC_GEOMETRY_TYPE_TRIANGLE and interpolates `normals` across each triangle.
// It owns no library types, so geometry/ stays free of Embree and CGAL in its headers.
//
// | member    | meaning                                                                  |
// |-----------|--------------------------------------------------------------------------|
// | positions | vertex positions, world units                                            |
// | normals   | unit vertex normals, same size as positions (may be empty: flat shading)  |
// | triangles | vertex indices, counter-clockwise seen from the side the normals face    |
//
// Scenes do not name a TriangleMesh directly; an isosurface block produces one:
//
//   [[context.isosurface]]
//   field = "vs"
//   value = 2500.0
#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

namespace gt::geometry {

struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::uvec3> triangles;

  bool empty() const { return triangles.empty(); }
  std::size_t vertexCount() const { return positions.size(); }
  std::size_t triangleCount() const { return triangles.size(); }
};

}  // namespace gt::geometry
