// Context objects (thesis chapter 3): built once per frame from the resolved scene and the
// frame's data, before any Embree or GL type is involved. The tracer attaches each as Embree
// geometry beside the glyphs (tracer/embree_scene.h); the preview draws the same objects
// (preview/context_renderer.h).
//
// | scene block            | becomes                         | colour                       |
// |------------------------|---------------------------------|------------------------------|
// | [[context.isosurface]] | TriangleMesh (isosurface.h)     | constant, or per vertex      |
// | [[context.lattice]]    | tubes through the displaced     | constant                     |
// |                        | grid points (lattice.h)         |                              |
// | [context.box]          | tubes along the grid's 12 edges | constant                     |
// | [[context.slice]]      | a rectangle across the grid     | colormap of the field        |
// | [[context.plane]]      | origin + s·edge_u + t·edge_v    | one colour, a map image, or  |
// |                        |                                 | a 2-D field (fault)          |
//
// Every object takes texture = "diffuse" (lit) or "flat" (its colour as is), and opacity.
//
//   [[context.slice]]
//   axis = "z"
//   position = 600.0
//   field = "magnitude"
//   texture = "flat"
//
// A slice cuts the grid at `position` along its axis; its field is interpolated linearly
// between the two grid planes around it once, and bilinearly within the plane at each hit, and
// the colormap is applied to the interpolated value (not to interpolated colours), so a pixel
// shows exactly colormap(field(x)).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "geometry/lattice.h"
#include "geometry/mesh.h"
#include "materials/colormap.h"
#include "scene/scene.h"
#include "scene/vector_field.h"

namespace gt::frame {

// A rectangle origin + s·edgeU + t·edgeV, (s, t) in [0, 1]², with what it shows.
struct ContextQuad {
  glm::vec3 origin{0.0f};
  glm::vec3 edgeU{1.0f, 0.0f, 0.0f};
  glm::vec3 edgeV{0.0f, 1.0f, 0.0f};
  // A scalar image of width × height samples at the corners of its cells (s = i / (width − 1)):
  // coloured through `mapping` after bilinear interpolation. Empty: see `rgb`.
  int width = 0;
  int height = 0;
  std::vector<float> values;
  materials::ColorMapping mapping;
  // An RGB image (linear), texel-centred, bilinear: a map. Empty with `values` empty too: the
  // object's constant colour.
  std::vector<glm::vec3> rgb;

  // The colour at (s, t) in [0, 1]² (linear RGB); `fallback` when the quad shows no image. A
  // NaN sample makes the point transparent-free grey: `fallback` as well.
  glm::vec3 colorAt(glm::vec2 st, const glm::vec3& fallback) const;
};

struct ContextObject {
  enum class Kind { Mesh, Tubes, Quad };
  Kind kind = Kind::Mesh;
  std::string label;      // "context.isosurface[0]", for messages and tests
  glm::vec3 color{0.5f};  // linear RGB
  float opacity = 1.0f;
  bool lit = true;  // texture = "diffuse"; "flat" shows colorAt() as it is

  geometry::TriangleMesh mesh;          // Kind::Mesh
  std::vector<glm::vec3> vertexColors;  // Kind::Mesh with color_by (linear), else empty

  geometry::LatticeLines tubes;  // Kind::Tubes
  float radius = 0.0f;

  ContextQuad quad;  // Kind::Quad

  // What a hit on primitive `primitive` at Embree's hit coordinates `uv` and world point `p`
  // shows: the colour (vertex colours interpolated across a triangle, the quad's image at p, or
  // the constant colour), and the shading normal (vertex normals interpolated on a mesh, else
  // `geometricNormal`).
  glm::vec3 colorAt(std::uint32_t primitive, glm::vec2 uv, const glm::vec3& p) const;
  glm::vec3 shadingNormal(std::uint32_t primitive, glm::vec2 uv,
                          const glm::vec3& geometricNormal) const;
};

// (s, t) of the point of the quad's plane nearest to p: p ≈ origin + s·edgeU + t·edgeV.
glm::vec2 quadCoordinates(const ContextQuad& quad, const glm::vec3& p);

// Every context object of the resolved scene at this frame. `data` is the frame's data as read
// (quantities, the grid), `glyphPositions` the glyphs' (displaced) positions, one per data
// point, which lattices follow. Throws scene::DataError for a field the data lacks, or a
// context object that needs a grid on scattered data.
std::vector<ContextObject> buildContext(const scene::Scene& resolved,
                                        const scene::VectorField& data,
                                        const scene::VectorField& glyphs);

}  // namespace gt::frame
