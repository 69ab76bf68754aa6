#include "preview/ssao_pass.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "preview/gl_context.h"
#include "preview/gl_program.h"
#include "preview/glsl_sources.h"

namespace gt::preview {
namespace {

// The thesis blur's radius never exceeds this fraction of the framebuffer's height: a kernel
// wider than that blurs the whole picture into one value (and costs as much as it blurs).
constexpr float kMaxBlurRadiusPerHeight = 0.25f;

std::unique_ptr<GlProgram> fullscreenProgram(const char* name, std::string_view text) {
  return std::make_unique<GlProgram>(
      std::vector<ShaderPiece>{
          {"preview/shaders/fullscreen.vert", glsl::preview_shaders_fullscreen_vert}},
      std::vector<ShaderPiece>{
          {"geometry/frame.glsl", glsl::geometry_frame_glsl},  // the hemisphere's sample frame
          {"preview/shaders/ssao_common.glsl", glsl::preview_shaders_ssao_common_glsl},
          {name, text}});
}

unsigned newTexture(GLint internalFormat, GLint filter, int width, int height) {
  unsigned t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexImage2D(GL_TEXTURE_2D, 0, internalFormat, width, height, 0, GL_RED, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

void bindInputs(const GlProgram& p, std::initializer_list<std::pair<const char*, unsigned>> in) {
  int unit = 0;
  for (const auto& [name, texture] : in) {
    glActiveTexture(GL_TEXTURE0 + unit);
    glBindTexture(GL_TEXTURE_2D, texture);
    glUniform1i(p.uniform(name), unit);
    ++unit;
  }
}

void setCamera(const GlProgram& p, const PreviewView& view, int width, int height) {
  glUniform2f(p.uniform("uViewport"), static_cast<float>(width), static_cast<float>(height));
  glUniform1f(p.uniform("uHalfHeight"), view.halfHeight);
  glUniform1i(p.uniform("uOrthographic"), view.orthographic ? 1 : 0);
}

std::string formatWorld(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

}  // namespace

SsaoParameters ssaoParametersFor(const scene::Scene& resolved, const PreviewView& view) {
  const scene::SsaoSettings& s = resolved.preview.ssao;
  SsaoParameters p;
  p.enabled = s.enabled && resolved.lighting.ao.samples > 0;
  p.method = s.method;
  p.samples = s.samples;
  const double size = resolved.glyphs.size.value_or(1.0);
  const double radius = s.radius.value_or(resolved.lighting.ao.distance.value_or(1.0));
  p.radius = static_cast<float>(radius);
  p.blurRadius = static_cast<float>(s.blurRadius.value_or(size));
  p.bias = static_cast<float>(s.bias.value_or(scene::kSsaoBiasPerRadius * radius));
  p.thickness = static_cast<float>(s.thickness.value_or(scene::kSsaoThicknessPerSize * size));
  p.exaggeration = static_cast<float>(s.exaggeration);
  p.noise = static_cast<float>(s.noise);
  p.nearPlane = static_cast<float>(s.nearPlane.value_or(view.nearPlane));
  p.farPlane = static_cast<float>(s.farPlane.value_or(view.farPlane));
  if (p.enabled && p.method == scene::SsaoMethod::Thesis && !(p.nearPlane < p.farPlane))
    throw GlError("preview.ssao: the occlusion pass's far plane " + formatWorld(p.farPlane) +
                  " is not beyond its near plane " + formatWorld(p.nearPlane) +
                  (s.nearPlane ? " (preview.ssao.near)" : " (the view's, fitted to the glyphs)") +
                  "; allowed: near < far");
  return p;
}

SsaoPass::SsaoPass() {
  depthProgram_ =
      fullscreenProgram("preview/shaders/ssao_depth.frag", glsl::preview_shaders_ssao_depth_frag);
  thesisProgram_ =
      fullscreenProgram("preview/shaders/ssao_thesis.frag", glsl::preview_shaders_ssao_thesis_frag);
  hemisphereProgram_ = fullscreenProgram("preview/shaders/ssao_hemisphere.frag",
                                         glsl::preview_shaders_ssao_hemisphere_frag);
  blurProgram_ =
      fullscreenProgram("preview/shaders/ssao_blur.frag", glsl::preview_shaders_ssao_blur_frag);
  glGenFramebuffers(1, &framebuffer_);
  glGenVertexArrays(1, &vertexArray_);
  checkGl("creating the SSAO pass");
}

SsaoPass::~SsaoPass() {
  const unsigned textures[] = {depth_, raw_};
  glDeleteTextures(2, textures);
  glDeleteFramebuffers(1, &framebuffer_);
  glDeleteVertexArrays(1, &vertexArray_);
}

void SsaoPass::resize(int width, int height) {
  if (depth_ != 0 && width == width_ && height == height_) return;
  const unsigned old[] = {depth_, raw_};
  glDeleteTextures(2, old);
  depth_ = newTexture(GL_R32F, GL_LINEAR, width, height);
  raw_ = newTexture(GL_R16F, GL_NEAREST, width, height);
  width_ = width;
  height_ = height;
  checkGl("allocating the SSAO targets");
}

void SsaoPass::run(const SsaoParameters& p, const PreviewView& view, const SsaoInputs& in,
                   unsigned visibility) {
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  const auto target = [&](unsigned texture) {
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
    const GLenum buffer = GL_COLOR_ATTACHMENT0;
    glDrawBuffers(1, &buffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw GlError("the SSAO framebuffer is incomplete");
  };
  if (!p.enabled) {
    target(visibility);
    const float one[] = {1.0f, 1.0f, 1.0f, 1.0f};
    glClearBufferfv(GL_COLOR, 0, one);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    checkGl("clearing the occlusion term");
    return;
  }
  resize(in.width, in.height);
  glViewport(0, 0, in.width, in.height);
  glBindVertexArray(vertexArray_);
  const auto draw = [] { glDrawArrays(GL_TRIANGLES, 0, 3); };

  if (p.method == scene::SsaoMethod::Thesis) {
    target(depth_);
    const GlProgram& d = *depthProgram_;
    glUseProgram(d.id());
    bindInputs(d, {{"uNormalDepth", in.normalDepth}});
    glUniform2f(d.uniform("uNearFar"), p.nearPlane, p.farPlane);
    draw();

    target(visibility);
    const GlProgram& t = *thesisProgram_;
    glUseProgram(t.id());
    bindInputs(t, {{"uDepth", depth_}, {"uNormalDepth", in.normalDepth}, {"uAmbient", in.ambient}});
    setCamera(t, view, in.width, in.height);
    glUniform1f(t.uniform("uBlurRadius"), p.blurRadius);
    glUniform1f(t.uniform("uPixelFootprint"),
                2.0f * view.halfHeight / static_cast<float>(in.height));
    glUniform1f(t.uniform("uMaxRadiusPixels"),
                std::max(1.0f, kMaxBlurRadiusPerHeight * static_cast<float>(in.height)));
    glUniform1i(t.uniform("uSamples"), p.samples);
    glUniform1f(t.uniform("uExaggeration"), p.exaggeration);
    glUniform1f(t.uniform("uNoise"), p.noise);
    draw();
  } else {
    target(raw_);
    const GlProgram& h = *hemisphereProgram_;
    glUseProgram(h.id());
    bindInputs(h, {{"uNormalDepth", in.normalDepth}, {"uAmbient", in.ambient}});
    setCamera(h, view, in.width, in.height);
    glUniform1f(h.uniform("uRadius"), p.radius);
    glUniform1f(h.uniform("uBias"), p.bias);
    glUniform1f(h.uniform("uThickness"), p.thickness);
    glUniform1i(h.uniform("uSamples"), p.samples);
    draw();

    target(visibility);
    const GlProgram& b = *blurProgram_;
    glUseProgram(b.id());
    bindInputs(b, {{"uRaw", raw_}, {"uNormalDepth", in.normalDepth}, {"uAmbient", in.ambient}});
    setCamera(b, view, in.width, in.height);
    glUniform1f(b.uniform("uDepthTolerance"), p.radius);
    draw();
  }
  glBindVertexArray(0);
  glActiveTexture(GL_TEXTURE0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGl("computing SSAO");
}

}  // namespace gt::preview
