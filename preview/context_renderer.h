// Context objects (frame/context.h) in the preview, as ordinary GL geometry drawn into the
// glyphs' G-buffer and shaded by the same formula (two-sided, ambient part kept apart for SSAO):
//
// | object              | GL geometry                                               | colour |
// |---------------------|-----------------------------------------------------------|--------|
// | isosurface (Mesh)   | its triangles, with the CGAL vertex normals               | constant or
// vertex colours | | lattice, box (Tubes)| kTubeSides-sided cylinders per segment, balls at
// vertices | constant | | slice, plane (Quad) | two triangles | the quad's scalar image through its
// colormap (1-D texture), its RGB image, or constant |
//
// Scalar images are sampled with GL's bilinear filter at the tracer's corner-sample positions
// and the colormap is applied to the interpolated value, as ContextQuad::colorAt does.
// Semi-transparent objects are drawn after the composite, blended over it without SSAO.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "frame/context.h"

namespace gt::preview {

class GlProgram;

inline constexpr int kTubeSides = 8;

struct ContextVertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec3 color;  // linear RGB
  glm::vec2 st;     // quads: the (s, t) of ContextQuad; else 0
};

// The triangles (three vertices each) that draw one context object; empty when it has none.
std::vector<ContextVertex> contextTriangles(const frame::ContextObject& object);

class ContextRenderer {
 public:
  ContextRenderer();  // needs a current GL context
  ~ContextRenderer();
  ContextRenderer(const ContextRenderer&) = delete;
  ContextRenderer& operator=(const ContextRenderer&) = delete;

  void upload(std::span<const frame::ContextObject> objects);
  // Draws the opaque (`transparent` false) or the semi-transparent objects with the program's
  // camera and lighting uniforms already set by the caller (setUniforms-style, see
  // PreviewRenderer::render).
  void draw(bool transparent) const;
  const GlProgram& program() const { return *program_; }
  bool hasTransparent() const;

 private:
  struct Batch;
  std::unique_ptr<GlProgram> program_;
  std::vector<std::unique_ptr<Batch>> batches_;
};

}  // namespace gt::preview
