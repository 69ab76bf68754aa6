// The preview renderer: the frame the tracer would render, drawn with OpenGL at interactive
// rates. Each glyph is one instance (preview/glyph_buffer.h) whose billboard the fragment shader
// ray-casts against the same analytic shape the tracer intersects (preview/shaders/shapes.glsl)
// and shades with the GLSL twins of the tracer's textures (materials/textures.glsl), with the
// same parameters: frame::shadingSettingsFor and frame::geometryParamsFor of the resolved
// scene. The camera is the tracer's (tracer/camera.h): every fragment's ray is
// Camera::generateRay at the pixel centre, so a world point lands on the same pixel in both.
//
// Passes: glyphs → G-buffer (ambient part, direct part, normal + linear depth, depth);
// occlusion (1 = open; filled by the SSAO pass, preview/ssao_pass.h, or 1 when it is off);
// composite.
//
//   preview::HeadlessContext gl;
//   preview::PreviewRenderer renderer;
//   renderer.setFrame(frame);            // frame::PreparedFrame
//   renderer.render(frame.resolved, 1920, 1080);
//   preview::PreviewImage image = renderer.read();
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "annotate/axis_labels.h"
#include "frame/glyph_geometry.h"
#include "frame/prepared_frame.h"
#include "frame/shading.h"
#include "materials/textures.h"
#include "scene/scene.h"

namespace gt::preview {

class ContextRenderer;
class GlProgram;
class GlyphBuffer;
class SsaoPass;

// The tracer's camera as GL matrices and vectors, for a viewport of width × height.
struct PreviewView {
  glm::vec3 eye{0.0f}, forward{0.0f, 0.0f, -1.0f}, right{1.0f, 0.0f, 0.0f}, up{0.0f, 1.0f, 0.0f};
  float halfHeight = 1.0f;  // tan(fov / 2), or half the view height (orthographic)
  bool orthographic = false;
  float nearPlane = 0.1f, farPlane = 1000.0f;
  glm::mat4 worldToClip{1.0f};
};

// The radius of a ball about a glyph's centre that holds it: the C++ twin of
// gtBoundingRadius (preview/shaders/shapes.glsl), which sizes each billboard.
float boundingRadius(const frame::GlyphGeometryParams& params, float size, float magnitude);

// Sets the shape uniforms of preview/shaders/shapes.glsl (uShape, the ratios, the squares'
// facing) on the bound program `program` from the tracer's parameters: one place for the
// renderer and the shape-twin tests.
void setShapeUniforms(const GlProgram& program, const frame::GlyphGeometryParams& params);
// The same for the texture uniforms of materials/textures.glsl (uDipole, uCross, uRings; not
// uTexture) and for §3.6's attenuation (preview/shaders/depth_cue.glsl).
void setTextureUniforms(const GlProgram& program, const materials::TextureParams& params);
void setDepthCueUniforms(const GlProgram& program, const scene::DepthCueSettings& cue);

// `lower`/`upper` bound what is drawn; the near and far planes are fitted to them (depth
// precision), never cutting into them.
PreviewView viewFor(const scene::Scene& resolved, int width, int height, const glm::vec3& lower,
                    const glm::vec3& upper);

// The labels of [context.axes] on a width × height view of `frame` seen with `displayed`'s
// camera (the tracer's projection, through viewFor's camera frame), their font scaled from the
// output's height to the view's. The window draws them with ImGui; empty when the axes are off.
std::vector<annotate::AxisLabel> previewAxisLabels(const frame::PreparedFrame& frame,
                                                   const scene::Scene& displayed, int width,
                                                   int height, double* fontPixels = nullptr);

struct PreviewImage {
  int width = 0, height = 0;
  std::vector<glm::vec4> rgba;    // linear, premultiplied, row-major from the TOP row
  std::vector<float> visibility;  // the occlusion term: 1 = open, as tracer's AO AOV
  std::vector<float> depth;       // along the view axis; +inf for background
  std::vector<glm::vec3> normal;  // world space, facing the viewer; 0 for background
  const glm::vec4& at(int x, int y) const {
    return rgba[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(x)];
  }
};

class PreviewRenderer {
 public:
  PreviewRenderer();  // needs a current GL context of kGlMajor.kGlMinor core or later
  ~PreviewRenderer();
  PreviewRenderer(const PreviewRenderer&) = delete;
  PreviewRenderer& operator=(const PreviewRenderer&) = delete;

  // The glyphs and context objects of a prepared frame; uploads them.
  void setFrame(const frame::PreparedFrame& frame);
  // Draws the frame with `resolved`'s camera, shading and lighting into the renderer's own
  // framebuffer of (width · supersample) × (height · supersample); read() averages each
  // supersample² block into one pixel (a box filter, as the tracer's box filter would).
  void render(const scene::Scene& resolved, int width, int height, int supersample = 1);
  PreviewImage read() const;

  // The final colour texture (RGBA16F, linear) and its framebuffer, for a window to blit.
  unsigned colorTexture() const;
  unsigned colorFramebuffer() const;
  std::size_t gpuBytesPerGlyph() const;
  const PreviewView& view() const { return view_; }

 private:
  struct Targets;
  void resize(int width, int height);

  std::unique_ptr<GlProgram> glyphProgram_;
  std::unique_ptr<GlProgram> compositeProgram_;
  std::unique_ptr<GlyphBuffer> glyphs_;
  std::unique_ptr<ContextRenderer> context_;
  std::unique_ptr<SsaoPass> ssao_;
  std::unique_ptr<Targets> targets_;
  unsigned emptyVertexArray_ = 0;
  glm::vec3 lower_{0.0f}, upper_{0.0f};
  PreviewView view_;
  int width_ = 0, height_ = 0;  // of the framebuffers: the image size × supersample
  int supersample_ = 1;
};

}  // namespace gt::preview
