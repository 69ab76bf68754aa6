#include "preview/preview_renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/trigonometric.hpp>

#include "frame/axes.h"
#include "geometry/arrow.h"
#include "geometry/triglyph.h"
#include "materials/colormap.h"
#include "preview/context_renderer.h"
#include "preview/gl_context.h"
#include "preview/gl_program.h"
#include "preview/glsl_sources.h"
#include "preview/glyph_buffer.h"
#include "preview/ssao_pass.h"

namespace gt::preview {
namespace {

// shapes.glsl numbers the shapes as scene::GlyphShape does.
static_assert(static_cast<int>(scene::GlyphShape::Sphere) == 0);
static_assert(static_cast<int>(scene::GlyphShape::Ellipsoid) == 1);
static_assert(static_cast<int>(scene::GlyphShape::Comet) == 2);
static_assert(static_cast<int>(scene::GlyphShape::Arrow) == 3);
static_assert(static_cast<int>(scene::GlyphShape::Triglyph) == 4);
static_assert(static_cast<int>(scene::GlyphShape::Square) == 5);
static_assert(static_cast<int>(scene::GlyphShape::Twig) == 6);
// textures.glsl numbers the textures as materials::TextureKind does.
static_assert(static_cast<int>(materials::TextureKind::Flat) == 0);
static_assert(static_cast<int>(materials::TextureKind::Rings) == 4);

// Supersampling beyond 8 × 8 = 64 samples per pixel is the tracer's job.
constexpr int kMaxSupersample = 8;
// The largest finite float GLSL is sure to hold, standing for a ring interval's +inf.
constexpr float kGlslInfinity = 1e30f;
// Near and far planes sit this fraction of the depth range outside what is drawn.
constexpr float kDepthMargin = 0.01f;
// The near plane of a perspective view never comes closer than this fraction of the far one
// (24-bit depth keeps ~2^-24 · far / near of relative precision).
constexpr float kMinNearOverFar = 1e-5f;

}  // namespace

struct PreviewRenderer::Targets {
  unsigned framebuffer = 0, ambient = 0, direct = 0, normalDepth = 0, depth = 0;
  unsigned visibility = 0;  // R16F, the occlusion term (1 = open)
  unsigned finalFramebuffer = 0, finalColor = 0;
  ~Targets() {
    const unsigned textures[] = {ambient, direct, normalDepth, depth, visibility, finalColor};
    glDeleteTextures(6, textures);
    glDeleteFramebuffers(1, &framebuffer);
    glDeleteFramebuffers(1, &finalFramebuffer);
  }
};

namespace {

unsigned newTexture(GLint internalFormat, GLenum format, GLenum type, int width, int height) {
  unsigned t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexImage2D(GL_TEXTURE_2D, 0, internalFormat, width, height, 0, format, type, nullptr);
  // Nearest: the post passes read exact texels, and SSAO does its own filtering.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

void requireComplete(const char* what) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw GlError(std::string("the ") + what + " framebuffer is incomplete (status 0x" +
                  std::to_string(status) + ")");
}

void setVec3(const GlProgram& p, const char* name, const glm::vec3& v) {
  glUniform3f(p.uniform(name), v.x, v.y, v.z);
}

}  // namespace

void setShapeUniforms(const GlProgram& program, const frame::GlyphGeometryParams& p) {
  glUniform1i(program.uniform("uShape"), static_cast<int>(p.shape));
  glUniform1f(program.uniform("uEllipsoidRatio"), p.ellipsoidRatio);
  glUniform1f(program.uniform("uCometHeadRatio"), p.cometHeadRatio);
  glUniform1f(program.uniform("uArrowShaftRatio"), p.arrowShaftRatio);
  glUniform1f(program.uniform("uArrowHeadLengthRatio"), p.arrowHeadLengthRatio);
  glUniform1f(program.uniform("uArrowHeadRadiusRatio"), p.arrowHeadRadiusRatio);
  glUniform1i(program.uniform("uArrowBaseAtCentre"), p.arrowBaseAtCentre ? 1 : 0);
  glUniform1f(program.uniform("uTriglyphRadiusRatio"), p.triglyphRadiusRatio);
  glUniform1f(program.uniform("uTriglyphTaper"), p.triglyphTaper);
  glUniform1f(program.uniform("uTwigLengthScale"), p.twigLengthScale);
  glUniform1f(program.uniform("uTwigRadiusRatio"), p.twigRadiusRatio);
  // Squares face the camera as the tracer's SquareTraits::make has them face it.
  glUniform1i(program.uniform("uSquareFacesDirection"), p.squaresFaceDirection ? 1 : 0);
  setVec3(program, "uSquareEye", p.eye);
  setVec3(program, "uSquareTowardsViewer", p.towardsViewer);
  setVec3(program, "uSquareCameraUp", p.cameraUp);
}

void setTextureUniforms(const GlProgram& program, const materials::TextureParams& tp) {
  glUniform1f(program.uniform("uDipole.exponent"), tp.dipole.exponent);
  glUniform1f(program.uniform("uDipole.ka"), tp.dipole.ka);
  glUniform1f(program.uniform("uDipole.kd"), tp.dipole.kd);
  glUniform1f(program.uniform("uDipole.ks"), tp.dipole.ks);
  glUniform1f(program.uniform("uCross.armAngle"), tp.cross.armAngle);
  glUniform1f(program.uniform("uCross.armScale"), tp.cross.armScale);
  setVec3(program, "uCross.armLift", tp.cross.armLift);
  glUniform1f(program.uniform("uCross.spotAngle"), tp.cross.spotAngle);
  setVec3(program, "uCross.spotColor", tp.cross.spotColor);
  glUniform1i(program.uniform("uRings.count"), static_cast<int>(tp.rings.count));
  setVec3(program, "uRings.color", tp.rings.color);
  for (std::size_t i = 0; i < materials::kMaxRings; ++i) {
    const std::string name = "uRings.intervals[" + std::to_string(i) + "]";
    const auto finite = [](float x) {
      return std::isfinite(x) ? x : (x > 0.0f ? kGlslInfinity : -kGlslInfinity);
    };
    glUniform2f(program.uniform(name.c_str()), finite(tp.rings.intervals[i].lo),
                finite(tp.rings.intervals[i].hi));
  }
}

void setDepthCueUniforms(const GlProgram& program, const scene::DepthCueSettings& cue) {
  glUniform1i(program.uniform("uAttenuation"), cue.enabled ? 1 : 0);
  // Unset ends as scene::depthCueFactor reads them (an enabled cue is resolved: both set).
  const double start = cue.start.value_or(0.0);
  glUniform3f(program.uniform("uAttenuationRange"), static_cast<float>(start),
              static_cast<float>(cue.end.value_or(start + 1.0)), static_cast<float>(cue.minimum));
}

namespace {

// The context program with the frame's camera and lighting.
void useContextProgram(const ContextRenderer& context, const PreviewView& view,
                       const frame::ShadingSettings& shading) {
  const GlProgram& p = context.program();
  glUseProgram(p.id());
  glUniformMatrix4fv(p.uniform("uWorldToClip"), 1, GL_FALSE, glm::value_ptr(view.worldToClip));
  setVec3(p, "uEye", view.eye);
  setVec3(p, "uForward", view.forward);
  setVec3(p, "uRight", view.right);
  setVec3(p, "uUp", view.up);
  glUniform1i(p.uniform("uOrthographic"), view.orthographic ? 1 : 0);
  glUniform1f(p.uniform("uAmbient"), shading.ambient);
  setVec3(p, "uLightDirection", shading.lightDirection);
  glUniform1f(p.uniform("uLightIntensity"), shading.lightIntensity);
  setDepthCueUniforms(p, shading.attenuation);
}

}  // namespace

float boundingRadius(const frame::GlyphGeometryParams& p, float size, float magnitude) {
  switch (p.shape) {
    case scene::GlyphShape::Twig:
      // The tube runs from the centre to centre + length·v: its far end's ball.
      return std::abs(p.twigLengthScale * magnitude) + size * std::max(p.twigRadiusRatio, 0.0f);
    case scene::GlyphShape::Arrow:
      return geometry::Arrow::BoundingRadius(
          size, p.arrowShaftRatio, p.arrowHeadRadiusRatio,
          p.arrowBaseAtCentre ? geometry::ArrowBase::AtCentre : geometry::ArrowBase::Centred);
    case scene::GlyphShape::Triglyph:
      return geometry::Triglyph::BoundingRadius(size, p.triglyphRadiusRatio, p.triglyphTaper);
    case scene::GlyphShape::Square:
      return size * std::numbers::sqrt2_v<float>;
    case scene::GlyphShape::Ellipsoid:
      return size * std::max(1.0f, p.ellipsoidRatio);  // a zero vector: a sphere of the minor
    case scene::GlyphShape::Sphere:
    case scene::GlyphShape::Comet:  // tip and tail end at ±size, the body within
      break;
  }
  return size;
}

std::vector<annotate::AxisLabel> previewAxisLabels(const frame::PreparedFrame& frame,
                                                   const scene::Scene& displayed, int width,
                                                   int height, double* fontPixels) {
  if (!frame.data || width < 1 || height < 1) return {};
  const std::optional<frame::AxesLayout> layout = frame::axesLayoutFor(displayed, *frame.data);
  if (!layout) return {};
  const PreviewView v =
      viewFor(displayed, width, height, glm::vec3(layout->lo), glm::vec3(layout->hi));
  const double aspect = static_cast<double>(width) / static_cast<double>(height);
  // tracer::Camera::project's arithmetic in the preview's camera frame.
  const frame::Projector project = [&](const glm::dvec3& p) -> std::optional<glm::dvec2> {
    const glm::dvec3 d = p - glm::dvec3(v.eye);
    const double z = glm::dot(d, glm::dvec3(v.forward));
    if (!v.orthographic && !(z > 0.0)) return std::nullopt;
    const double scale = v.halfHeight * (v.orthographic ? 1.0 : z);
    const double x = glm::dot(d, glm::dvec3(v.right)) / (scale * aspect);
    const double y = glm::dot(d, glm::dvec3(v.up)) / scale;
    return glm::dvec2((x + 1.0) * 0.5 * width, (1.0 - y) * 0.5 * height);
  };
  const double font = frame::axisFontPixels(displayed) * static_cast<double>(height) /
                      static_cast<double>(displayed.output.height);
  if (fontPixels != nullptr) *fontPixels = font;
  return frame::axisLabels(*layout, project, font);
}

PreviewView viewFor(const scene::Scene& resolved, int width, int height, const glm::vec3& lower,
                    const glm::vec3& upper) {
  const scene::CameraSettings& cam = resolved.camera;
  if (!cam.position || !cam.lookAt) throw GlError("the preview needs a resolved camera");
  PreviewView v;
  // Exactly tracer::Camera's frame.
  v.eye = glm::vec3(*cam.position);
  v.forward = glm::normalize(glm::vec3(*cam.lookAt - *cam.position));
  v.right = glm::normalize(glm::cross(v.forward, glm::vec3(cam.up)));
  v.up = glm::cross(v.right, v.forward);
  v.orthographic = cam.projection == scene::Projection::Orthographic;
  v.halfHeight = v.orthographic ? static_cast<float>(cam.viewHeight.value_or(1.0)) * 0.5f
                                : std::tan(glm::radians(static_cast<float>(cam.fov)) * 0.5f);
  const float aspect = static_cast<float>(width) / static_cast<float>(height);

  // Depth range of what is drawn, along the view axis.
  float nearest = std::numeric_limits<float>::infinity();
  float farthest = -std::numeric_limits<float>::infinity();
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 corner(c & 1 ? upper.x : lower.x, c & 2 ? upper.y : lower.y,
                           c & 4 ? upper.z : lower.z);
    const float d = glm::dot(corner - v.eye, v.forward);
    nearest = std::min(nearest, d);
    farthest = std::max(farthest, d);
  }
  if (!std::isfinite(nearest) || !std::isfinite(farthest)) {
    nearest = 0.0f;
    farthest = 1.0f;
  }
  const float margin = kDepthMargin * std::max(farthest - nearest, 1e-6f * std::abs(farthest));
  v.farPlane = farthest + margin;
  if (v.orthographic) {
    v.nearPlane = nearest - margin;
  } else {
    v.farPlane = std::max(v.farPlane, 1e-6f);
    v.nearPlane = std::max(nearest - margin, kMinNearOverFar * v.farPlane);
  }

  // View: right, up, −forward as the camera's axes (GL looks down −z).
  glm::mat4 view(1.0f);
  for (int i = 0; i < 3; ++i) {
    view[i][0] = v.right[i];
    view[i][1] = v.up[i];
    view[i][2] = -v.forward[i];
  }
  view[3][0] = -glm::dot(v.right, v.eye);
  view[3][1] = -glm::dot(v.up, v.eye);
  view[3][2] = glm::dot(v.forward, v.eye);
  glm::mat4 projection(0.0f);
  const float n = v.nearPlane, f = v.farPlane;
  const float top = v.halfHeight, rightEdge = v.halfHeight * aspect;
  if (v.orthographic) {
    projection[0][0] = 1.0f / rightEdge;
    projection[1][1] = 1.0f / top;
    projection[2][2] = -2.0f / (f - n);
    projection[3][2] = -(f + n) / (f - n);
    projection[3][3] = 1.0f;
  } else {
    projection[0][0] = 1.0f / rightEdge;
    projection[1][1] = 1.0f / top;
    projection[2][2] = -(f + n) / (f - n);
    projection[2][3] = -1.0f;
    projection[3][2] = -2.0f * f * n / (f - n);
  }
  v.worldToClip = projection * view;
  return v;
}

PreviewRenderer::PreviewRenderer() {
  glyphProgram_ = std::make_unique<GlProgram>(
      std::vector<ShaderPiece>{{"geometry/frame.glsl", glsl::geometry_frame_glsl},
                               {"preview/shaders/shapes.glsl", glsl::preview_shaders_shapes_glsl},
                               {"preview/shaders/glyph.vert", glsl::preview_shaders_glyph_vert}},
      std::vector<ShaderPiece>{
          {"geometry/frame.glsl", glsl::geometry_frame_glsl},
          {"materials/textures.glsl", glsl::materials_textures_glsl},
          {"preview/shaders/shapes.glsl", glsl::preview_shaders_shapes_glsl},
          {"preview/shaders/depth_cue.glsl", glsl::preview_shaders_depth_cue_glsl},
          {"preview/shaders/glyph.frag", glsl::preview_shaders_glyph_frag}});
  compositeProgram_ =
      std::make_unique<GlProgram>(std::vector<ShaderPiece>{{"preview/shaders/fullscreen.vert",
                                                            glsl::preview_shaders_fullscreen_vert}},
                                  std::vector<ShaderPiece>{{"preview/shaders/composite.frag",
                                                            glsl::preview_shaders_composite_frag}});
  glGenVertexArrays(1, &emptyVertexArray_);
  context_ = std::make_unique<ContextRenderer>();
  ssao_ = std::make_unique<SsaoPass>();
  checkGl("creating the preview renderer");
}

PreviewRenderer::~PreviewRenderer() {
  targets_.reset();
  glyphs_.reset();
  context_.reset();
  ssao_.reset();
  glDeleteVertexArrays(1, &emptyVertexArray_);
}

std::size_t PreviewRenderer::gpuBytesPerGlyph() const {
  return kGpuBytesPerGlyph;
}

void PreviewRenderer::setFrame(const frame::PreparedFrame& frame) {
  if (glyphs_)
    glyphs_->upload(frame.glyphs);
  else
    glyphs_ = std::make_unique<GlyphBuffer>(frame.glyphs);
  // What is drawn, for the depth range: the glyphs grown by their bounding radius.
  const scene::GlyphSet& g = frame.glyphs;
  lower_ = glm::vec3(std::numeric_limits<float>::infinity());
  upper_ = -lower_;
  const frame::GlyphGeometryParams params = frame::geometryParamsFor(frame.resolved);
  const float halo = params.halo && !params.haloInPixels ? 1.0f + params.haloWidth : 1.0f;
  for (std::size_t i = 0; i < g.count(); ++i) {
    // Pixel-wide halos grow with distance: twice the radius covers any sensible width.
    const float r = halo * (params.haloInPixels ? 2.0f : 1.0f) *
                    boundingRadius(params, std::max(g.size[i], 0.0f), g.magnitude[i]);
    if (!std::isfinite(r) || !std::isfinite(g.center[i].x)) continue;
    lower_ = glm::min(lower_, g.center[i] - r);
    upper_ = glm::max(upper_, g.center[i] + r);
  }
  context_->upload(frame.context);
  for (const frame::ContextObject& o : frame.context) {
    for (const ContextVertex& v : contextTriangles(o)) {
      if (!std::isfinite(v.position.x) || !std::isfinite(v.position.y) ||
          !std::isfinite(v.position.z))
        continue;
      lower_ = glm::min(lower_, v.position);
      upper_ = glm::max(upper_, v.position);
    }
  }
}

void PreviewRenderer::resize(int width, int height) {
  if (targets_ && width == width_ && height == height_) return;
  targets_ = std::make_unique<Targets>();
  Targets& t = *targets_;
  t.ambient = newTexture(GL_RGBA16F, GL_RGBA, GL_FLOAT, width, height);
  t.direct = newTexture(GL_RGBA16F, GL_RGBA, GL_FLOAT, width, height);
  t.normalDepth = newTexture(GL_RGBA32F, GL_RGBA, GL_FLOAT, width, height);
  t.depth = newTexture(GL_DEPTH_COMPONENT32F, GL_DEPTH_COMPONENT, GL_FLOAT, width, height);
  t.visibility = newTexture(GL_R16F, GL_RED, GL_FLOAT, width, height);
  t.finalColor = newTexture(GL_RGBA32F, GL_RGBA, GL_FLOAT, width, height);
  glGenFramebuffers(1, &t.framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.ambient, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, t.direct, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_TEXTURE_2D, t.normalDepth, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, t.depth, 0);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  glDrawBuffers(3, buffers);
  requireComplete("glyph");
  glGenFramebuffers(1, &t.finalFramebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, t.finalFramebuffer);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.finalColor, 0);
  // The glyphs' depth, to test semi-transparent context objects against (never written).
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, t.depth, 0);
  requireComplete("final");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  width_ = width;
  height_ = height;
  checkGl("allocating the preview's framebuffers");
}

void PreviewRenderer::render(const scene::Scene& resolved, int imageWidth, int imageHeight,
                             int supersample) {
  if (imageWidth < 1 || imageHeight < 1)
    throw GlError("the preview needs a viewport of at least 1 × 1");
  if (supersample < 1 || supersample > kMaxSupersample)
    throw GlError("preview supersampling must be 1 to " + std::to_string(kMaxSupersample));
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
  const int width = imageWidth * supersample, height = imageHeight * supersample;
  if (width > maxSize || height > maxSize)
    throw GlError("the preview's framebuffer of " + std::to_string(width) + " × " +
                  std::to_string(height) + " exceeds this GL's limit of " +
                  std::to_string(maxSize) + " per side; allowed: a smaller size or supersample");
  supersample_ = supersample;
  resize(width, height);
  view_ = viewFor(resolved, width, height, lower_, upper_);
  const Targets& t = *targets_;
  const frame::ShadingSettings shading = frame::shadingSettingsFor(resolved);
  const frame::GlyphGeometryParams params = frame::geometryParamsFor(resolved);

  // --- glyphs into the G-buffer
  glBindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
  glViewport(0, 0, width, height);
  const float clearZero[] = {0.0f, 0.0f, 0.0f, 0.0f};
  const float clearDepth[] = {0.0f, 0.0f, 0.0f, std::numeric_limits<float>::infinity()};
  glClearBufferfv(GL_COLOR, 0, clearZero);
  glClearBufferfv(GL_COLOR, 1, clearZero);
  glClearBufferfv(GL_COLOR, 2, clearDepth);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);

  const GlProgram& g = *glyphProgram_;
  glUseProgram(g.id());
  glUniformMatrix4fv(g.uniform("uWorldToClip"), 1, GL_FALSE, glm::value_ptr(view_.worldToClip));
  setVec3(g, "uEye", view_.eye);
  setVec3(g, "uForward", view_.forward);
  setVec3(g, "uRight", view_.right);
  setVec3(g, "uUp", view_.up);
  glUniform1f(g.uniform("uHalfHeight"), view_.halfHeight);
  glUniform1i(g.uniform("uOrthographic"), view_.orthographic ? 1 : 0);
  glUniform2f(g.uniform("uViewport"), static_cast<float>(width), static_cast<float>(height));
  setShapeUniforms(g, params);
  // Halos: the same shell as the tracer's (tracer/embree_scene.cpp haloScale).
  glUniform1i(g.uniform("uHalo"), params.halo ? 1 : 0);
  glUniform1f(g.uniform("uHaloScale"),
              params.halo && !params.haloInPixels ? 1.0f + params.haloWidth : 1.0f);
  glUniform1f(g.uniform("uHaloPixels"),
              params.halo && params.haloInPixels ? params.haloWidth : 0.0f);
  // World units per pixel: per unit distance (perspective) or flat (orthographic), of the
  // tracer's image (output.height), so that a halo `width` pixels wide in the tracer's image
  // is as wide a fraction of the preview's, at any preview size or supersampling.
  glUniform1f(g.uniform("uPixelFootprint"), params.pixelFootprint);
  glUniform1i(g.uniform("uSoftHalo"), shading.softHalo ? 1 : 0);
  setVec3(g, "uHaloColor", shading.haloColor);

  glUniform1i(g.uniform("uTexture"), static_cast<int>(shading.texture));
  setTextureUniforms(g, shading.textures);
  glUniform1f(g.uniform("uAmbient"), shading.ambient);
  setVec3(g, "uLightDirection", shading.lightDirection);
  glUniform1f(g.uniform("uLightIntensity"), shading.lightIntensity);
  glUniform1i(g.uniform("uFlatGlyphs"), shading.flatGlyphs ? 1 : 0);
  glUniform1i(g.uniform("uCelBands"), shading.celBands);
  glUniform1f(g.uniform("uEdgeWidth"), shading.edgeWidth);
  setDepthCueUniforms(g, shading.attenuation);
  if (glyphs_) glyphs_->draw();
  useContextProgram(*context_, view_, shading);
  context_->draw(false);
  checkGl("drawing the glyphs");

  // --- occlusion term: SSAO's visibility (1 = open, as the tracer's AO AOV), or 1 when off
  glDisable(GL_DEPTH_TEST);
  ssao_->run(ssaoParametersFor(resolved, view_), view_, {t.normalDepth, t.ambient, width, height},
             t.visibility);

  // --- composite
  glBindFramebuffer(GL_FRAMEBUFFER, t.finalFramebuffer);
  glViewport(0, 0, width, height);
  const GlProgram& c = *compositeProgram_;
  glUseProgram(c.id());
  const unsigned inputs[] = {t.ambient, t.direct, t.depth, t.visibility};
  const char* names[] = {"uAmbient", "uDirect", "uDepth", "uVisibility"};
  for (int i = 0; i < 4; ++i) {
    glActiveTexture(GL_TEXTURE0 + i);
    glBindTexture(GL_TEXTURE_2D, inputs[i]);
    glUniform1i(c.uniform(names[i]), i);
  }
  const glm::vec4 background =
      shading.transparent ? glm::vec4(0.0f) : glm::vec4(shading.background, 1.0f);
  glUniform4f(c.uniform("uBackground"), background.r, background.g, background.b, background.a);
  glUniform1f(c.uniform("uAoStrength"), shading.aoStrength);
  glUniform1i(c.uniform("uAoLighten"), shading.aoLighten ? 1 : 0);
  glBindVertexArray(emptyVertexArray_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glActiveTexture(GL_TEXTURE0);
  if (context_->hasTransparent()) {
    // Semi-transparent context objects over the composite, premultiplied, behind the glyphs
    // they should be behind; unsorted and without SSAO.
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    useContextProgram(*context_, view_, shading);
    context_->draw(true);
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    glDisable(GL_DEPTH_TEST);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGl("compositing the preview");
}

PreviewImage PreviewRenderer::read() const {
  if (!targets_) throw GlError("the preview has not rendered anything to read");
  PreviewImage full;
  full.width = width_;
  full.height = height_;
  const auto n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  std::vector<glm::vec4> rgba(n), normalDepth(n);
  std::vector<float> visibility(n);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, targets_->finalFramebuffer);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, rgba.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, targets_->framebuffer);
  glReadBuffer(GL_COLOR_ATTACHMENT2);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, normalDepth.data());
  glBindTexture(GL_TEXTURE_2D, targets_->visibility);
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RED, GL_FLOAT, visibility.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  checkGl("reading the preview back");

  PreviewImage& image = full;
  image.rgba.resize(n);
  image.visibility.resize(n);
  image.depth.resize(n);
  image.normal.resize(n);
  // GL's rows run bottom-up; images run top-down.
  for (int y = 0; y < height_; ++y) {
    const auto src = static_cast<std::size_t>(height_ - 1 - y) * static_cast<std::size_t>(width_);
    const auto dst = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_);
    for (int x = 0; x < width_; ++x) {
      const glm::vec4& nd = normalDepth[src + x];
      const bool background = !std::isfinite(nd.w);
      image.rgba[dst + x] = rgba[src + x];
      image.visibility[dst + x] = background ? 1.0f : visibility[src + x];
      image.depth[dst + x] = nd.w;
      // Back from view space (right, up, −forward) to world space.
      image.normal[dst + x] = background
                                  ? glm::vec3(0.0f)
                                  : nd.x * view_.right + nd.y * view_.up - nd.z * view_.forward;
    }
  }
  if (supersample_ == 1) return full;

  // Box-filter each k × k block: colour and visibility averaged; depth and normal from the
  // sample at the block's centre (the AOVs of the pixel's centre ray, as in the tracer).
  const int k = supersample_;
  PreviewImage out;
  out.width = width_ / k;
  out.height = height_ / k;
  const auto m = static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height);
  out.rgba.resize(m);
  out.visibility.resize(m);
  out.depth.resize(m);
  out.normal.resize(m);
  const float weight = 1.0f / static_cast<float>(k * k);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      glm::vec4 c(0.0f);
      float v = 0.0f;
      for (int dy = 0; dy < k; ++dy)
        for (int dx = 0; dx < k; ++dx) {
          const std::size_t i = static_cast<std::size_t>(y * k + dy) * width_ + (x * k + dx);
          c += full.rgba[i];
          v += full.visibility[i];
        }
      const std::size_t o = static_cast<std::size_t>(y) * out.width + x;
      const std::size_t centre = static_cast<std::size_t>(y * k + k / 2) * width_ + (x * k + k / 2);
      out.rgba[o] = c * weight;
      out.visibility[o] = v * weight;
      out.depth[o] = full.depth[centre];
      out.normal[o] = full.normal[centre];
    }
  }
  return out;
}

unsigned PreviewRenderer::colorTexture() const {
  return targets_ ? targets_->finalColor : 0;
}

unsigned PreviewRenderer::colorFramebuffer() const {
  return targets_ ? targets_->finalFramebuffer : 0;
}

}  // namespace gt::preview
