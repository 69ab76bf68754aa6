// The preview's occlusion term: screen-space ambient occlusion from the G-buffer, written as
// VISIBILITY in [0, 1] (1 = open), the same scale and meaning as the tracer's AO AOV
// (tracer/film.h PixelResult::ao) before lighting; the composite then applies
// lighting.ao.strength and mode exactly as the tracer's integrator does.
//
// | method (preview.ssao.method) | passes                                                    |
// |------------------------------|-----------------------------------------------------------|
// | "thesis" (§3.7, §5.5.1)      | ssao_depth.frag: linear depth in [near, far] → [0, 1];    |
// |                              | ssao_thesis.frag: depth-scaled Gaussian blur, Δ, (s·Δ)²   |
// | "hemisphere"                 | ssao_hemisphere.frag: cosine-weighted rays marched in the |
// |                              | depth buffer; ssao_blur.frag: 4 × 4 depth-aware average   |
//
// Background and unlit surfaces (flat textures, halos) get 1, as in the tracer. Everything is
// deterministic: the noise is a hash of the pixel, never of the time or a frame counter.
//
//   SsaoPass ssao;                                       // needs a current GL context
//   ssao.run(ssaoParametersFor(resolved, view), view, {normalDepth, ambient, w, h}, visibility);
#pragma once

#include <memory>

#include "preview/preview_renderer.h"
#include "scene/scene.h"

namespace gt::preview {

class GlProgram;

// One frame's SSAO settings with every default resolved (world units, framebuffer pixels).
struct SsaoParameters {
  bool enabled = false;  // preview.ssao.enabled and lighting.ao.samples > 0
  scene::SsaoMethod method = scene::SsaoMethod::Hemisphere;
  int samples = 16;
  float radius = 1.0f;         // hemisphere: how far the rays reach
  float bias = 0.02f;          // hemisphere
  float thickness = 1.0f;      // hemisphere: how thick a surface in the depth buffer is taken to be
  float blurRadius = 1.0f;     // thesis: the blur's radius at the pixel's depth
  float exaggeration = 12.0f;  // thesis
  float noise = 1.0f;          // thesis, texels
  float nearPlane = 0.0f, farPlane = 1.0f;  // thesis
};

// Resolves `resolved.preview.ssao` against the scene (radius: lighting.ao.distance; bias:
// scene::kSsaoBiasPerRadius × radius; thickness: scene::kSsaoThicknessPerSize × the glyph size;
// blur_radius: the glyph size) and the view (near and far: the view's own planes). Throws GlError
// when a custom plane leaves far <= near.
SsaoParameters ssaoParametersFor(const scene::Scene& resolved, const PreviewView& view);

// The G-buffer textures SSAO reads (preview_renderer.cpp's targets), all width × height.
struct SsaoInputs {
  unsigned normalDepth = 0;  // RGBA32F: view-space normal (right, up, −forward), linear depth
  unsigned ambient = 0;      // RGBA16F: a = 1 where AO applies
  int width = 0, height = 0;
};

class SsaoPass {
 public:
  SsaoPass();  // needs a current GL context
  ~SsaoPass();
  SsaoPass(const SsaoPass&) = delete;
  SsaoPass& operator=(const SsaoPass&) = delete;

  // Writes the visibility into `visibility` (an R16F texture of the inputs' size); exactly 1
  // everywhere when SSAO is off. Leaves GL_FRAMEBUFFER unbound and depth testing off.
  void run(const SsaoParameters& parameters, const PreviewView& view, const SsaoInputs& inputs,
           unsigned visibility);

 private:
  void resize(int width, int height);

  std::unique_ptr<GlProgram> depthProgram_, thesisProgram_, hemisphereProgram_, blurProgram_;
  unsigned framebuffer_ = 0;
  unsigned depth_ = 0;  // R32F, linear filtering: the thesis's normalised depth
  unsigned raw_ = 0;    // R16F: the hemisphere's visibility before its 4 × 4 average
  unsigned vertexArray_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace gt::preview
