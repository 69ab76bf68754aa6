// The GL preview against the tracer, headless through EGL on whatever GL the machine has
// (llvmpipe here):
//   - the same camera (a world point on the same pixel);
//   - GLSL twins against their C++, evaluated in a fragment shader into RGBA32F targets: the
//     frame (gtFrameAround against geometry::frameAround), the textures (gtTextureColor against
//     materials::textureColor), the shapes (gtIntersectGlyph, as glyph.frag calls it with
//     halos, against the tracer's own EmbreeScene holding the same glyph), the soft halo's depth
//     (gtHaloDepth against EmbreeScene::haloDepth) and the depth cue (gtDepthCue against
//     scene::depthCueFactor);
//   - the same picture with AO off: SSIM against the tracer's render of the same scene, for
//     every shape with every texture, with hard and soft halos, perspective and orthographic.
#include <gtest/gtest.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "geometry/frame.h"
#include "materials/textures.h"
#include "preview/gl_context.h"
#include "preview/gl_program.h"
#include "preview/glsl_sources.h"
#include "preview/glyph_buffer.h"
#include "preview/image_metrics.h"
#include "preview/preview_renderer.h"
#include "scene/depth_cue.h"
#include "scene/scene_parser.h"
#include "tracer/axis_labels.h"
#include "tracer/camera.h"
#include "tracer/embree_scene.h"
#include "tracer/pipeline.h"

namespace gt::preview {
namespace {

// One GL context for the whole suite: creating one per test costs ~50 ms on llvmpipe.
HeadlessContext& gl() {
  static HeadlessContext context;
  return context;
}

// One renderer too: llvmpipe compiles a program's shaders again for each new renderer.
PreviewRenderer& renderer() {
  gl();
  static PreviewRenderer r;
  return r;
}

const char* shapeName(scene::GlyphShape shape) {
  static const char* const names[] = {"sphere",   "ellipsoid", "comet", "arrow",
                                      "triglyph", "square",    "twig"};
  return names[static_cast<int>(shape)];
}

const char* textureName(scene::Texture texture) {
  static const char* const names[] = {"flat", "diffuse", "dipole", "cross", "rings"};
  return names[static_cast<int>(texture)];
}

constexpr scene::GlyphShape kShapes[] = {scene::GlyphShape::Sphere,   scene::GlyphShape::Ellipsoid,
                                         scene::GlyphShape::Comet,    scene::GlyphShape::Arrow,
                                         scene::GlyphShape::Triglyph, scene::GlyphShape::Square,
                                         scene::GlyphShape::Twig};
constexpr scene::Texture kTextures[] = {scene::Texture::Flat, scene::Texture::Diffuse,
                                        scene::Texture::Dipole, scene::Texture::Cross,
                                        scene::Texture::Rings};

scene::Scene smallQuake(scene::GlyphShape shape, scene::Texture texture, int size = 512) {
  scene::Scene s;
  s.data.quake.dims = {10, 8, 6};
  s.data.time = 0.6;
  s.glyphs.shape = shape;
  s.glyphs.texture = texture;
  s.glyphs.scale = scene::ScaleMapping::Uniform;
  s.output.width = size;
  s.output.height = size;
  s.output.samples = 16;
  s.output.filter = scene::PixelFilter::Box;
  s.output.filterRadius = 0.5;
  s.lighting.ao.samples = 0;
  return s;
}

struct Pair {
  GreyImage preview, traced;
};

Pair renderBoth(const scene::Scene& s) {
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  PreviewRenderer& r = renderer();
  r.setFrame(frame);
  // Both box-filtered with 16 samples per pixel: the preview on a 4 × 4 grid, the tracer at
  // random positions, so what is left is their difference, not aliasing.
  r.render(frame.resolved, s.output.width, s.output.height, 4);
  const PreviewImage image = r.read();
  tracer::RenderControl control;
  const tracer::RenderResult traced = tracer::renderFrame(frame, control);
  std::vector<glm::vec4> rgba;
  for (int y = 0; y < s.output.height; ++y)
    for (int x = 0; x < s.output.width; ++x) rgba.push_back(traced.film->at(x, y).rgba);
  return {luminanceOf(image.rgba, image.width, image.height),
          luminanceOf(rgba, s.output.width, s.output.height)};
}

// --- GLSL evaluated in a fragment shader, one output texel per input texel

// A program of preview/shaders/fullscreen.vert and `pieces` + `main` as the fragment shader.
std::unique_ptr<GlProgram> fragmentProgram(std::vector<ShaderPiece> pieces, const char* main) {
  pieces.push_back({"tests/test_preview.cpp", main});
  return std::make_unique<GlProgram>(
      std::vector<ShaderPiece>{
          {"preview/shaders/fullscreen.vert", glsl::preview_shaders_fullscreen_vert}},
      pieces);
}

unsigned floatTexture(int width, int height, const std::vector<glm::vec4>& texels) {
  unsigned t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT,
               texels.empty() ? nullptr : texels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

// Runs `program` over a width × height grid: `inputs` bound to samplers uInput0.., the
// fragment's outputs 0..outputs−1 read back as RGBA32F, row-major from the bottom row.
std::vector<std::vector<glm::vec4>> evaluate(const GlProgram& program, int width, int height,
                                             const std::vector<std::vector<glm::vec4>>& inputs,
                                             int outputs) {
  std::vector<unsigned> in, out;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(i));
    in.push_back(floatTexture(width, height, inputs[i]));
    const std::string name = "uInput" + std::to_string(i);
    glUniform1i(program.uniform(name.c_str()), static_cast<int>(i));
  }
  // The outputs are made on a unit of their own, so no input is unbound by them.
  glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(inputs.size()));
  unsigned fb = 0, vao = 0;
  glGenFramebuffers(1, &fb);
  glBindFramebuffer(GL_FRAMEBUFFER, fb);
  std::vector<GLenum> buffers;
  for (int i = 0; i < outputs; ++i) {
    out.push_back(floatTexture(width, height, {}));
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + i, GL_TEXTURE_2D, out.back(), 0);
    buffers.push_back(GL_COLOR_ATTACHMENT0 + i);
  }
  glDrawBuffers(outputs, buffers.data());
  EXPECT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  std::vector<std::vector<glm::vec4>> result(outputs);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  for (int i = 0; i < outputs; ++i) {
    result[i].resize(static_cast<std::size_t>(width) * height);
    glReadBuffer(GL_COLOR_ATTACHMENT0 + i);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, result[i].data());
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glActiveTexture(GL_TEXTURE0);
  glDeleteVertexArrays(1, &vao);
  glDeleteFramebuffers(1, &fb);
  glDeleteTextures(static_cast<GLsizei>(in.size()), in.data());
  glDeleteTextures(static_cast<GLsizei>(out.size()), out.data());
  checkGl("evaluating GLSL in the test");
  return result;
}

void setVec3(const GlProgram& p, const std::string& name, const glm::vec3& v) {
  glUniform3f(p.uniform(name.c_str()), v.x, v.y, v.z);
}

constexpr const char* kTextureMain = R"glsl(
uniform sampler2D uInput0;  // n
uniform sampler2D uInput1;  // v
uniform sampler2D uInput2;  // tangent
uniform sampler2D uInput3;  // bitangent
uniform sampler2D uInput4;  // base colour
uniform int uKind;
uniform GtDipoleParams uDipole;
uniform GtCrossParams uCross;
uniform GtRingParams uRings;
out vec4 outColor;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  outColor = vec4(gtTextureColor(uKind, uDipole, uCross, uRings, texelFetch(uInput0, p, 0).xyz,
                                 texelFetch(uInput1, p, 0).xyz, texelFetch(uInput2, p, 0).xyz,
                                 texelFetch(uInput3, p, 0).xyz, texelFetch(uInput4, p, 0).xyz),
                  1.0);
}
)glsl";

glm::vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (;;) {
    const glm::vec3 v(g(rng), g(rng), g(rng));
    const float l = glm::length(v);
    if (l > 1e-3f) return v / l;
  }
}

// Where a texture's output jumps, a difference of an ulp in the inputs (GLSL's atan, cos and
// dot against the C++'s) may land on the other side: samples this close to a jump are left
// out of the comparison (and counted).
constexpr float kNearJump = 1e-5f;
// GLSL's pow (the dipole's |v·n|^100) is not the C++'s to the last ulp.
constexpr float kTextureTolerance = 2e-5f;

bool nearJump(materials::TextureKind kind, const materials::TextureParams& tp, const glm::vec3& n,
              const glm::vec3& v, const glm::vec3& t, const glm::vec3& b) {
  if (glm::dot(v, v) == 0.0f) return false;
  const float x = glm::dot(v, n);
  const auto near = [](float a, float b) { return std::abs(a - b) < kNearJump; };
  if (kind == materials::TextureKind::Cross) {
    if (near(x, 0.0f) || near(x, -std::cos(tp.cross.spotAngle))) return true;
    const float py = std::abs(glm::dot(n, t)), pz = std::abs(glm::dot(n, b));
    const float m = std::max(py, pz);
    // At the pole itself (projections of a few ulps) both take the arms' tip; just off it, the
    // rounding of the projections is a large part of them and their angle means little.
    if (m <= 0.5f * materials::detail::kPoleProjection) return false;
    if (m < 1e-3f) return true;
    return near(std::atan2(std::min(py, pz), m), tp.cross.armAngle);
  }
  if (kind == materials::TextureKind::Rings) {
    for (std::size_t i = 0; i < tp.rings.count; ++i)
      if (near(x, tp.rings.intervals[i].lo) || near(x, tp.rings.intervals[i].hi)) return true;
  }
  return false;
}

// The preview's axis labels are the tracer's at the same size, and scale with the view.
TEST(Preview, AxisLabelsMatchTheTracers) {
  scene::Scene s = scene::loadScene(std::filesystem::path(GT_EXAMPLES_DIR) / "basin.toml");
  s.output.width = 480;
  s.output.height = 270;
  s.context.axes.enabled = true;
  s.context.axes.xUnits = "m";
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  const std::vector<annotate::AxisLabel> traced = tracer::axisLabelsFor(frame);
  ASSERT_GE(traced.size(), 9u);  // three axes, at least two ticks and a title each
  const std::vector<annotate::AxisLabel> same = previewAxisLabels(frame, frame.resolved, 480, 270);
  const std::vector<annotate::AxisLabel> half = previewAxisLabels(frame, frame.resolved, 240, 135);
  ASSERT_EQ(same.size(), traced.size());
  ASSERT_EQ(half.size(), traced.size());
  for (std::size_t i = 0; i < traced.size(); ++i) {
    EXPECT_EQ(same[i].text, traced[i].text);
    EXPECT_EQ(same[i].title, traced[i].title);
    EXPECT_NEAR(same[i].pixel.x, traced[i].pixel.x, 0.05) << traced[i].text;
    EXPECT_NEAR(same[i].pixel.y, traced[i].pixel.y, 0.05) << traced[i].text;
    EXPECT_NEAR(glm::dot(same[i].anchorDirection, traced[i].anchorDirection), 1.0, 1e-6);
    // Half the view, half the offsets (the font scales with it).
    EXPECT_NEAR(half[i].pixel.x, 0.5 * traced[i].pixel.x, 0.05) << traced[i].text;
    EXPECT_NEAR(half[i].pixel.y, 0.5 * traced[i].pixel.y, 0.05) << traced[i].text;
  }
}

TEST(Preview, TexturesMatchTheirCppTwins) {
  gl();
  const auto program =
      fragmentProgram({{"materials/textures.glsl", glsl::materials_textures_glsl}}, kTextureMain);
  glUseProgram(program->id());
  // Rows: glyph directions (the zero vector, the axes both ways, random ones); columns:
  // texture directions (the pole, the tail pole, the arms, the equator, their neighbours, and
  // random ones).
  constexpr int kWidth = 96, kHeight = 48;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-0.25f, 1.25f);  // base colours, some out of [0, 1]
  std::vector<glm::vec4> ns, vs, ts, bs, bases;
  for (int y = 0; y < kHeight; ++y) {
    glm::vec3 v(0.0f);
    if (y >= 1 && y <= 6) v[(y - 1) / 2] = (y % 2 == 1) ? 1.0f : -1.0f;
    if (y > 6) v = randomUnit(rng);
    geometry::Frame frame{glm::vec3(0.0f), glm::vec3(0.0f), v};
    if (glm::dot(v, v) > 0.0f) frame = geometry::frameAround(v);
    const glm::vec3 other = glm::dot(v, v) > 0.0f ? v : glm::vec3(0.0f, 0.0f, 1.0f);
    for (int x = 0; x < kWidth; ++x) {
      glm::vec3 n;
      const float a = 0.02f * static_cast<float>(x);
      switch (x % 8) {
        case 0:
          n = other;
          break;
        case 1:
          n = -other;
          break;
        case 2:
          n = glm::normalize(0.3f * other + frame.tangent);
          break;
        case 3:
          n = glm::normalize(other * std::cos(a) + frame.bitangent * std::sin(a));
          break;
        case 4:
          n = glm::normalize(-other * std::cos(a) + frame.tangent * std::sin(a));
          break;
        default:
          n = randomUnit(rng);
          break;
      }
      if (glm::dot(n, n) == 0.0f) n = randomUnit(rng);
      ns.emplace_back(n, 0.0f);
      vs.emplace_back(v, 0.0f);
      ts.emplace_back(frame.tangent, 0.0f);
      bs.emplace_back(frame.bitangent, 0.0f);
      bases.emplace_back(u(rng), u(rng), u(rng), 0.0f);
    }
  }
  materials::TextureParams wide;  // every parameter off its default
  wide.dipole = materials::kEllipsoidDipole;
  wide.cross.armAngle = 0.3f;
  wide.cross.armScale = 0.3f;
  wide.cross.armLift = {0.9f, 0.5f, 0.7f};
  wide.cross.spotAngle = 1.1f;
  wide.cross.spotColor = {0.2f, 0.1f, 0.4f};
  wide.rings.count = 4;
  wide.rings.intervals = {{{-std::numeric_limits<float>::infinity(), -0.8f},
                           {-0.3f, -0.1f},
                           {0.2f, 0.21f},
                           {0.5f, 0.9f}}};
  wide.rings.color = {0.8f, 0.3f, 0.1f};
  const materials::TextureParams defaults;  // the sphere's dipole, the thesis's cross and rings
  for (const materials::TextureParams* tp :
       {&defaults, static_cast<const materials::TextureParams*>(&wide)}) {
    setTextureUniforms(*program, *tp);
    for (int k = 0; k <= static_cast<int>(materials::TextureKind::Rings); ++k) {
      const auto kind = static_cast<materials::TextureKind>(k);
      glUniform1i(program->uniform("uKind"), k);
      const std::vector<glm::vec4> got =
          evaluate(*program, kWidth, kHeight, {ns, vs, ts, bs, bases}, 1)[0];
      float worst = 0.0f;
      int skipped = 0, differing = 0;
      for (std::size_t i = 0; i < got.size(); ++i) {
        const glm::vec3 n(ns[i]), v(vs[i]), t(ts[i]), b(bs[i]), base(bases[i]);
        if (nearJump(kind, *tp, n, v, t, b)) {
          ++skipped;
          continue;
        }
        const glm::vec3 want = materials::textureColor(kind, *tp, n, v, t, b, base);
        const float error = glm::length(glm::vec3(got[i]) - want);
        worst = std::max(worst, error);
        if (error > kTextureTolerance && differing++ < 5)
          ADD_FAILURE() << "texture " << k << " sample " << i << ": GLSL (" << got[i].r << ", "
                        << got[i].g << ", " << got[i].b << "), C++ (" << want.r << ", " << want.g
                        << ", " << want.b << ")";
      }
      std::printf(
          "texture %d (%s parameters): largest difference %.3g over %zu samples, %d near "
          "a jump left out\n",
          k, tp == &wide ? "changed" : "default", worst, got.size() - skipped, skipped);
      EXPECT_EQ(differing, 0) << "texture " << k;
      EXPECT_LT(skipped, static_cast<int>(got.size()) / 50) << "texture " << k;
    }
  }
}

// --- the frame: gtFrameAround against geometry::frameAround

constexpr const char* kFrameMain = R"glsl(
uniform sampler2D uInput0;  // axis (unit)
layout(location = 0) out vec4 outTangent;
layout(location = 1) out vec4 outBitangent;
void main() {
  vec3 t, b;
  gtFrameAround(texelFetch(uInput0, ivec2(gl_FragCoord.xy), 0).xyz, t, b);
  outTangent = vec4(t, 0.0);
  outBitangent = vec4(b, 0.0);
}
)glsl";

TEST(Preview, FrameMatchesItsCppTwin) {
  gl();
  const auto program =
      fragmentProgram({{"geometry/frame.glsl", glsl::geometry_frame_glsl}}, kFrameMain);
  glUseProgram(program->id());
  // The poles; the equator with z = +0 and z = −0 (the branch the two once disagreed on) and
  // zeros of either sign in x and y; just off the poles, where the construction is least
  // precise; random axes.
  std::vector<glm::vec3> axes = {{0, 0, 1},      {0, 0, -1},     {1, 0, 0},
                                 {1, 0, -0.0f},  {-1, 0, -0.0f}, {0, 1, -0.0f},
                                 {-0.0f, -1, 0}, {-0.0f, 0, -1}, {0, -0.0f, 1}};
  std::mt19937 rng(17);
  for (int k = 0; k < 64; ++k) {
    const float phi = 0.1f * static_cast<float>(k);
    axes.emplace_back(std::cos(phi), std::sin(phi), k % 2 == 0 ? 0.0f : -0.0f);
  }
  for (const float eps : {1e-3f, 1e-5f, 1e-7f})
    for (const float pole : {1.0f, -1.0f})
      axes.push_back(glm::normalize(glm::vec3(eps, eps, pole)));
  constexpr int kWidth = 32, kHeight = 32;
  while (axes.size() < static_cast<std::size_t>(kWidth * kHeight)) axes.push_back(randomUnit(rng));
  std::vector<glm::vec4> in;
  for (const glm::vec3& a : axes) in.emplace_back(a, 0.0f);
  const auto got = evaluate(*program, kWidth, kHeight, {in}, 2);
  // The same float operations in the same order: only contraction into fused multiply-adds
  // may differ, by an ulp or two of unit components.
  constexpr float kTolerance = 1e-6f;
  float worst = 0.0f;
  int differing = 0;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const geometry::Frame want = geometry::frameAround(axes[i]);
    const float error = std::max(glm::length(glm::vec3(got[0][i]) - want.tangent),
                                 glm::length(glm::vec3(got[1][i]) - want.bitangent));
    worst = std::max(worst, error);
    if (error > kTolerance && differing++ < 5)
      ADD_FAILURE() << "axis (" << axes[i].x << ", " << axes[i].y << ", " << axes[i].z
                    << "): GLSL tangent (" << got[0][i].x << ", " << got[0][i].y << ", "
                    << got[0][i].z << "), C++ (" << want.tangent.x << ", " << want.tangent.y << ", "
                    << want.tangent.z << ")";
  }
  std::printf("frame: largest difference %.3g over %zu axes\n", worst, axes.size());
  EXPECT_EQ(differing, 0);
  // −0 and +0 give one frame in the GLSL too: (1, 0, −0) is texel 3, (1, 0, +0) texel 2.
  EXPECT_EQ(got[0][3], got[0][2]);
  EXPECT_EQ(got[1][3], got[1][2]);
}

// --- the shapes: gtIntersectGlyph against the tracer's own kernels

// glyph.frag's use of the shapes: the glyph, else its halo (scale uHaloScale).
constexpr const char* kShapeMain = R"glsl(
uniform sampler2D uInput0;  // ray origin
uniform sampler2D uInput1;  // ray direction (unit)
uniform int uShape;
uniform vec3 uCenter;
uniform vec3 uDirection;
uniform float uSize;
uniform float uMagnitude;
uniform bool uHalo;
uniform float uHaloScale;
// t, 1 on the glyph / 2 on its halo / 0, edge, gtBoundingRadius
layout(location = 0) out vec4 outHit;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outTexDir;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec3 ro = texelFetch(uInput0, p, 0).xyz, rd = texelFetch(uInput1, p, 0).xyz;
  GtHit hit;
  float kind = 0.0;
  if (gtIntersectGlyph(uShape, uCenter, uDirection, uSize, uMagnitude, 1.0, ro, rd, 0.0, hit)) {
    kind = 1.0;
  } else if (uHalo && gtIntersectGlyph(uShape, uCenter, uDirection, uSize, uMagnitude,
                                       uHaloScale, ro, rd, 0.0, hit)) {
    kind = 2.0;
  }
  outHit = vec4(kind > 0.0 ? hit.t : 0.0, kind, kind > 0.0 ? min(hit.edge, 1e30) : 0.0,
                gtBoundingRadius(uShape, uSize, uMagnitude));
  outNormal = vec4(kind > 0.0 ? hit.normal : vec3(0.0), 0.0);
  outTexDir = vec4(kind > 0.0 ? hit.texDir : vec3(0.0), 0.0);
}
)glsl";

struct TwinStats {
  int rays = 0, hits = 0, hitDisagreements = 0, radiusDisagreements = 0, normalDisagreements = 0,
      texDirDisagreements = 0, edgeDisagreements = 0;
  float worstT = 0.0f;  // |Δt| / (size + 1e-5 t)
};

// One glyph of `shape` seen by a kGrid × kGrid bundle of rays through the square around its
// bounding ball (grown by the halo), from `distance` × that radius away (perspective) or along
// parallel rays (orthographic), in the GLSL and in a one-glyph EmbreeScene.
constexpr int kGrid = 48;

void compareShape(const GlProgram& program, frame::GlyphGeometryParams params,
                  const glm::vec3& center, const glm::vec3& direction, float size, float magnitude,
                  const glm::vec3& towardsEye, float distance, bool orthographic,
                  TwinStats& stats) {
  scene::GlyphSet glyphs;
  glyphs.push(center, direction, magnitude, size);
  const glm::vec3 axis = glyphs.directionOf(0);
  const float reach = boundingRadius(params, size, magnitude) * (1.0f + params.haloWidth);
  const glm::vec3 eye = center + distance * reach * towardsEye;
  const geometry::Frame frame = geometry::frameAround(towardsEye);
  // Squares face the eye in perspective, the view direction in orthographic views: the other
  // one is set off to the side, so that a square facing the wrong one is seen.
  params.eye = orthographic ? eye + 2.0f * reach * frame.tangent : eye;
  params.towardsViewer =
      orthographic ? towardsEye : glm::normalize(towardsEye + 0.5f * frame.bitangent);
  params.squaresFaceDirection = orthographic;
  params.orthographic = orthographic;
  std::vector<glm::vec4> origins, directions;
  for (int y = 0; y < kGrid; ++y)
    for (int x = 0; x < kGrid; ++x) {
      const float a = (2.0f * (static_cast<float>(x) + 0.5f) / kGrid - 1.0f) * 1.05f * reach;
      const float b = (2.0f * (static_cast<float>(y) + 0.5f) / kGrid - 1.0f) * 1.05f * reach;
      const glm::vec3 onPlane = center + a * frame.tangent + b * frame.bitangent;
      const glm::vec3 origin = orthographic ? onPlane + distance * reach * towardsEye : eye;
      const glm::vec3 dir = orthographic ? -towardsEye : glm::normalize(onPlane - eye);
      origins.emplace_back(origin, 0.0f);
      directions.emplace_back(dir, 0.0f);
    }
  setShapeUniforms(program, params);
  setVec3(program, "uCenter", center);
  setVec3(program, "uDirection", axis);
  glUniform1f(program.uniform("uSize"), size);
  glUniform1f(program.uniform("uMagnitude"), magnitude);
  glUniform1i(program.uniform("uHalo"), params.halo ? 1 : 0);
  glUniform1f(program.uniform("uHaloScale"), 1.0f + params.haloWidth);
  const auto got = evaluate(program, kGrid, kGrid, {origins, directions}, 3);

  // The billboard's ball (glyph.vert) is the C++ one (PreviewRenderer's depth range).
  const float radius = boundingRadius(params, size, magnitude);
  for (const glm::vec4& texel : got[0])
    if (!(std::abs(texel.w - radius) <= 1e-6f * radius)) ++stats.radiusDisagreements;

  const tracer::EmbreeScene scene(glyphs, params, 1);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < origins.size(); ++i) {
    ++stats.rays;
    const geometry::Ray ray{glm::vec3(origins[i]), glm::vec3(directions[i])};
    const auto want = scene.intersect(ray, 0.0f, kInf);
    const float kind = got[0][i].y;
    const float wantKind = want ? (want->halo ? 2.0f : 1.0f) : 0.0f;
    if (kind != wantKind) {
      ++stats.hitDisagreements;
      continue;
    }
    if (!want) continue;
    ++stats.hits;
    const float t = got[0][i].x;
    stats.worstT = std::max(stats.worstT, std::abs(t - want->t) / (size + 1e-5f * want->t));
    const glm::vec3 p = ray.origin + want->t * ray.direction;
    if (glm::length(glm::vec3(got[1][i]) - want->normal) > 1e-3f) ++stats.normalDisagreements;
    if (!want->halo) {
      const glm::vec3 texDir = scene.textureDirection(0, p, want->normal);
      if (glm::length(glm::vec3(got[2][i]) - texDir) > 1e-3f) ++stats.texDirDisagreements;
      const float edge = std::min(scene.edgeDistance(0, p), 1e30f);
      if (std::abs(got[0][i].z - edge) > 1e-4f * std::max(1.0f, edge)) ++stats.edgeDisagreements;
    }
  }
}

TEST(Preview, ShapesMatchTheTracersKernels) {
  gl();
  const auto program =
      fragmentProgram({{"geometry/frame.glsl", glsl::geometry_frame_glsl},
                       {"preview/shaders/shapes.glsl", glsl::preview_shaders_shapes_glsl}},
                      kShapeMain);
  glUseProgram(program->id());
  std::mt19937 rng(5);
  for (const scene::GlyphShape shape : kShapes) {
    frame::GlyphGeometryParams params;
    params.shape = shape;
    params.cameraUp = {0.0f, 0.3f, 1.0f};
    params.twigLengthScale = 1.5f;
    params.halo = shape != scene::GlyphShape::Twig;  // as frame::geometryParamsFor has it
    params.haloWidth = 0.2f;
    params.arrowBaseAtCentre = shape == scene::GlyphShape::Arrow && rng() % 2 == 0;
    TwinStats stats;
    // Glyphs: ordinary; tiny and far from the origin; huge; a zero vector; straight up and
    // down (the frames' sign cases); each from near and far, perspective and orthographic.
    struct Glyph {
      glm::vec3 center, direction;
      float size, magnitude;
    };
    const Glyph glyphs[] = {{{0.3f, -0.2f, 0.1f}, randomUnit(rng), 0.5f, 1.0f},
                            {{1000.0f, 2000.0f, -500.0f}, randomUnit(rng), 0.01f, 0.3f},
                            {{50.0f, 5.0f, 5.0f}, randomUnit(rng), 100.0f, 2.0f},
                            {{1.0f, 2.0f, 3.0f}, glm::vec3(0.0f), 0.7f, 0.0f},
                            {{-1.0f, 0.0f, 2.0f}, {0.0f, 0.0f, 1.0f}, 0.4f, 1.0f},
                            {{2.0f, -1.0f, 0.5f}, {0.0f, 0.0f, -1.0f}, 0.4f, 0.5f}};
    for (const Glyph& g : glyphs) {
      // The last glyph is seen along the camera's up, where a square takes the axes of
      // frameAround instead.
      const bool alongUp = &g == &glyphs[std::size(glyphs) - 1];
      for (const float distance : {3.0f, 400.0f}) {
        for (const bool orthographic : {false, true}) {
          const glm::vec3 towardsEye = alongUp ? glm::normalize(params.cameraUp) : randomUnit(rng);
          compareShape(*program, params, g.center, g.direction, g.size, g.magnitude, towardsEye,
                       distance, orthographic, stats);
        }
      }
    }
    std::printf(
        "%-9s %d rays, %d hits: disagreeing hit/halo/miss %d, normals %d, texture "
        "directions %d, edges %d, bounding radii %d; largest |dt| %.2g of the size\n",
        shapeName(shape), stats.rays, stats.hits, stats.hitDisagreements, stats.normalDisagreements,
        stats.texDirDisagreements, stats.edgeDisagreements, stats.radiusDisagreements,
        stats.worstT);
    EXPECT_EQ(stats.radiusDisagreements, 0) << shapeName(shape);
    EXPECT_GT(stats.hits, stats.rays / 100) << shapeName(shape);  // arrows: 2-9 %
    // Rounding may flip a ray grazing a silhouette, or a point on an edge between two faces.
    EXPECT_LE(stats.hitDisagreements, stats.rays / 500) << shapeName(shape);
    EXPECT_LE(stats.normalDisagreements, stats.hits / 200) << shapeName(shape);
    EXPECT_LE(stats.texDirDisagreements, stats.hits / 200) << shapeName(shape);
    EXPECT_LE(stats.edgeDisagreements, stats.hits / 200) << shapeName(shape);
    // Near a silhouette the root's square root magnifies the rounding of the discriminant.
    EXPECT_LT(stats.worstT, 5e-3f) << shapeName(shape);
  }
}

// --- the soft halo: gtHaloDepth against EmbreeScene::haloDepth

constexpr const char* kHaloMain = R"glsl(
uniform sampler2D uInput0;  // ray origin
uniform sampler2D uInput1;  // ray direction (unit)
uniform int uShape;
uniform vec3 uCenter;
uniform vec3 uDirection;
uniform float uSize;
uniform float uMagnitude;
uniform float uHaloScale;
out vec4 outDepth;  // depth into the band, 1 where the ray meets the glyph itself
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec3 ro = texelFetch(uInput0, p, 0).xyz, rd = texelFetch(uInput1, p, 0).xyz;
  GtHit hit;
  bool onGlyph = gtIntersectGlyph(uShape, uCenter, uDirection, uSize, uMagnitude, 1.0, ro, rd,
                                  0.0, hit);
  outDepth = vec4(gtHaloDepth(uShape, uCenter, uDirection, uSize, uMagnitude, uHaloScale, ro,
                              rd), onGlyph ? 1.0 : 0.0, 0.0, 0.0);
}
)glsl";

TEST(Preview, SoftHaloDepthMatchesTheTracer) {
  gl();
  const auto program =
      fragmentProgram({{"geometry/frame.glsl", glsl::geometry_frame_glsl},
                       {"preview/shaders/shapes.glsl", glsl::preview_shaders_shapes_glsl}},
                      kHaloMain);
  glUseProgram(program->id());
  std::mt19937 rng(23);
  for (const scene::GlyphShape shape : kShapes) {
    if (shape == scene::GlyphShape::Twig) continue;  // no halo (frame::geometryParamsFor)
    frame::GlyphGeometryParams params;
    params.shape = shape;
    params.halo = true;
    params.haloWidth = 0.3f;
    params.cameraUp = {0.0f, 0.3f, 1.0f};
    const glm::vec3 center(0.3f, -0.2f, 0.1f);
    const glm::vec3 direction = randomUnit(rng);
    const float size = 0.5f, magnitude = 1.0f;
    scene::GlyphSet glyphs;
    glyphs.push(center, direction, magnitude, size);
    const glm::vec3 towardsEye = randomUnit(rng);
    const float reach = boundingRadius(params, size, magnitude) * (1.0f + params.haloWidth);
    const glm::vec3 eye = center + 3.0f * reach * towardsEye;
    const geometry::Frame frame = geometry::frameAround(towardsEye);
    params.eye = eye;
    params.towardsViewer = towardsEye;
    std::vector<glm::vec4> origins, directions;
    for (int y = 0; y < kGrid; ++y)
      for (int x = 0; x < kGrid; ++x) {
        const float a = (2.0f * (static_cast<float>(x) + 0.5f) / kGrid - 1.0f) * 1.05f * reach;
        const float b = (2.0f * (static_cast<float>(y) + 0.5f) / kGrid - 1.0f) * 1.05f * reach;
        origins.emplace_back(eye, 0.0f);
        directions.emplace_back(
            glm::normalize(center + a * frame.tangent + b * frame.bitangent - eye), 0.0f);
      }
    setShapeUniforms(*program, params);
    setVec3(*program, "uCenter", center);
    setVec3(*program, "uDirection", glyphs.directionOf(0));
    glUniform1f(program->uniform("uSize"), size);
    glUniform1f(program->uniform("uMagnitude"), magnitude);
    glUniform1f(program->uniform("uHaloScale"), 1.0f + params.haloWidth);
    const auto got = evaluate(*program, kGrid, kGrid, {origins, directions}, 1)[0];
    const tracer::EmbreeScene scene(glyphs, params, 1);
    constexpr float kInf = std::numeric_limits<float>::infinity();
    int halos = 0, differing = 0;
    float worst = 0.0f;
    for (std::size_t i = 0; i < origins.size(); ++i) {
      const geometry::Ray ray{glm::vec3(origins[i]), glm::vec3(directions[i])};
      const auto want = scene.intersect(ray, 0.0f, kInf);
      // Only where both see the halo alone (a grazing ray may flip; the shape test counts those).
      if (!want || !want->halo || got[i].y != 0.0f) continue;
      ++halos;
      const float error = std::abs(got[i].x - scene.haloDepth(0, ray));
      worst = std::max(worst, error);
      // 16 bisections resolve 2^-16 of the band; a probe that rounds the other way at the
      // silhouette moves the result by about as much.
      if (error > 1e-3f) ++differing;
    }
    std::printf("soft halo %-9s %d halo rays: largest depth difference %.3g, %d over 1e-3\n",
                shapeName(shape), halos, worst, differing);
    EXPECT_GT(halos, static_cast<int>(origins.size()) / 50) << shapeName(shape);
    EXPECT_LE(differing, halos / 200) << shapeName(shape);
  }
}

// --- the depth cue: gtDepthCue against scene::depthCueFactor

constexpr const char* kDepthCueMain = R"glsl(
uniform sampler2D uInput0;  // distance in x
out vec4 outFactor;
void main() {
  outFactor = vec4(gtDepthCue(texelFetch(uInput0, ivec2(gl_FragCoord.xy), 0).x));
}
)glsl";

TEST(Preview, DepthCueMatchesItsCppTwin) {
  gl();
  const auto program = fragmentProgram(
      {{"preview/shaders/depth_cue.glsl", glsl::preview_shaders_depth_cue_glsl}}, kDepthCueMain);
  glUseProgram(program->id());
  // Bounds that floats hold exactly, so the uniforms are the C++'s values: a ramp, a step
  // (start = end), an end before the start (a step at the start), a minimum of 1 (no cue), and
  // the cue disabled.
  struct Cue {
    bool enabled;
    double start, end, minimum;
  };
  const Cue cues[] = {{true, 10.0, 30.0, 0.2},
                      {true, 2.5, 2.5, 0.0},
                      {true, 8.0, 4.0, 0.5},
                      {true, 0.0, 1000.0, 1.0},
                      {false, 1.0, 2.0, 0.1}};
  constexpr int kWidth = 64, kHeight = 4;
  std::vector<float> distances;
  for (const Cue& c : cues)
    for (const double bound : {c.start, c.end})
      for (const float d :
           {static_cast<float>(bound), std::nextafter(static_cast<float>(bound), 0.0f),
            std::nextafter(static_cast<float>(bound), 1e30f)})
        distances.push_back(d);
  distances.push_back(0.0f);
  distances.push_back(1e6f);
  while (distances.size() < static_cast<std::size_t>(kWidth * kHeight))
    distances.push_back(0.2f * static_cast<float>(distances.size()));
  std::vector<glm::vec4> in;
  for (const float d : distances) in.emplace_back(d, 0.0f, 0.0f, 0.0f);
  for (const Cue& c : cues) {
    scene::DepthCueSettings cue;
    cue.enabled = c.enabled;
    cue.start = c.start;
    cue.end = c.end;
    cue.minimum = c.minimum;
    setDepthCueUniforms(*program, cue);
    const auto got = evaluate(*program, kWidth, kHeight, {in}, 1)[0];
    float worst = 0.0f;
    int differing = 0;
    for (std::size_t i = 0; i < distances.size(); ++i) {
      const float want = scene::depthCueFactor(cue, distances[i]);
      const float error = std::abs(got[i].x - want);
      worst = std::max(worst, error);
      // The C++ interpolates in double, the GLSL in float: a few float ulps of [0, 1].
      if (error > 1e-6f && differing++ < 5)
        ADD_FAILURE() << "cue (" << c.start << ", " << c.end << ", " << c.minimum << ") distance "
                      << distances[i] << ": GLSL " << got[i].x << ", C++ " << want;
    }
    std::printf("depth cue (%g, %g, %g)%s: largest difference %.3g over %zu distances\n", c.start,
                c.end, c.minimum, c.enabled ? "" : " disabled", worst, distances.size());
    EXPECT_EQ(differing, 0);
  }
}

TEST(Preview, GlyphInstancesAreAtMost32Bytes) {
  EXPECT_LE(kGpuBytesPerGlyph, 32u);
  scene::GlyphSet set;
  set.push({1, 2, 3}, {0, 0, 1}, 0.5f, 0.25f, 0x80402010u);
  const std::vector<GpuGlyph> records = interleave(set);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].center, glm::vec3(1, 2, 3));
  EXPECT_EQ(records[0].direction, set.direction[0]);
  EXPECT_EQ(records[0].color, 0x80402010u);
}

TEST(Preview, BoundingRadiusHoldsEveryShape) {
  // The farthest point of each shape, from its C++ Bounds(): no corner of the box of a glyph
  // along each world axis reaches beyond the ball (boxes are exact per axis; the ball must
  // hold the box's extent along every axis, a necessary condition that catches a short ball).
  std::mt19937 rng(7);
  for (const scene::GlyphShape shape : kShapes) {
    frame::GlyphGeometryParams params;
    params.shape = shape;
    params.twigLengthScale = 1.7f;
    params.arrowBaseAtCentre = true;
    params.triglyphTaper = 1.6f;
    for (int k = 0; k < 50; ++k) {
      scene::GlyphSet glyphs;
      const glm::vec3 centre(1.0f, 2.0f, 3.0f);
      glyphs.push(centre, k == 0 ? glm::vec3(0.0f) : randomUnit(rng), 0.8f, 0.6f);
      const tracer::EmbreeScene scene(glyphs, params, 1);
      const geometry::Bounds3 box = scene.bounds();
      const float r = boundingRadius(params, 0.6f, 0.8f);
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_LE(box.upper[axis] - centre[axis], r * 1.0001f) << shapeName(shape);
        EXPECT_LE(centre[axis] - box.lower[axis], r * 1.0001f) << shapeName(shape);
      }
    }
  }
}

TEST(Preview, WorldPointsLandOnTheTracersPixels) {
  for (const auto projection : {scene::Projection::Perspective, scene::Projection::Orthographic}) {
    scene::Scene s = smallQuake(scene::GlyphShape::Sphere, scene::Texture::Diffuse, 300);
    s.output.height = 200;
    s.camera.projection = projection;
    const frame::PreparedFrame frame = frame::prepareFrame(s);
    const tracer::Camera camera(frame.resolved.camera, 300, 200);
    const PreviewView view =
        viewFor(frame.resolved, 300, 200, frame.stats.lower, frame.stats.upper);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < 200; ++k) {
      const glm::vec3 p =
          glm::mix(frame.stats.lower, frame.stats.upper, glm::vec3(u(rng), u(rng), u(rng)));
      const auto want = camera.project(p);
      ASSERT_TRUE(want);
      const glm::vec4 clip = view.worldToClip * glm::vec4(p, 1.0f);
      const glm::vec2 ndc = glm::vec2(clip) / clip.w;
      // GL's window y runs up; image rows run down.
      const glm::vec2 got((ndc.x + 1.0f) * 0.5f * 300.0f, (1.0f - ndc.y) * 0.5f * 200.0f);
      EXPECT_NEAR(got.x, want->x, 2e-3f);
      EXPECT_NEAR(got.y, want->y, 2e-3f);
      EXPECT_GT(clip.z / clip.w, -1.0f) << "in front of the near plane";
      EXPECT_LT(clip.z / clip.w, 1.0f) << "before the far plane";
    }
  }
}

// --- the same picture as the tracer, for every shape

// The image size of the SSIM comparisons: 256² keeps the 60 renders of the suite within a
// minute on llvmpipe; the quake grid's 480 glyphs are still 15-25 pixels across.
constexpr int kCompareSize = 192;

struct Variant {
  scene::Texture texture;
  scene::Projection projection;
  scene::HaloStyle halo;
  scene::HaloUnits units;
};

class PreviewShape : public ::testing::TestWithParam<scene::GlyphShape> {};

TEST_P(PreviewShape, MatchesTheTracerWithAoOff) {
  const scene::GlyphShape shape = GetParam();
  using P = scene::Projection;
  using H = scene::HaloStyle;
  using U = scene::HaloUnits;
  std::vector<Variant> variants;
  // Every texture in perspective...
  for (const scene::Texture texture : kTextures)
    variants.push_back({texture, P::Perspective, H::None, U::Size});
  // ... and halos, hard and soft, in both projections (squares turn to face the orthographic
  // camera), in size and in pixel units. Twigs have none (frame::geometryParamsFor): they
  // get the orthographic camera alone.
  if (shape != scene::GlyphShape::Twig) {
    variants.push_back({scene::Texture::Dipole, P::Perspective, H::Hard, U::Size});
    variants.push_back({scene::Texture::Rings, P::Perspective, H::Soft, U::Pixels});
    variants.push_back({scene::Texture::Cross, P::Orthographic, H::Hard, U::Pixels});
    variants.push_back({scene::Texture::Diffuse, P::Orthographic, H::Soft, U::Size});
  } else {
    variants.push_back({scene::Texture::Rings, P::Orthographic, H::None, U::Size});
  }
  double lowest = 1.0;
  for (const Variant& v : variants) {
    scene::Scene s = smallQuake(shape, v.texture, kCompareSize);
    s.camera.projection = v.projection;
    s.glyphs.halo.style = v.halo;
    s.glyphs.halo.units = v.units;
    s.glyphs.halo.width = v.units == U::Pixels ? 2.0 : 0.2;
    s.glyphs.halo.color = {0.9, 0.1, 0.1};  // unlike the background and the glyphs
    const Pair p = renderBoth(s);
    const double value = ssim(p.preview, p.traced);
    lowest = std::min(lowest, value);
    const char* halo = v.halo == H::None ? "none" : (v.halo == H::Hard ? "hard" : "soft");
    std::printf("SSIM %-9s %-8s %-12s halo %-4s %-6s %.4f\n", shapeName(shape),
                textureName(v.texture),
                v.projection == P::Perspective ? "perspective" : "orthographic", halo,
                v.halo == H::None ? "" : (v.units == U::Size ? "size" : "pixels"), value);
    EXPECT_GE(value, 0.95) << shapeName(shape) << " " << textureName(v.texture) << " halo " << halo;
  }
  std::printf("SSIM %-9s lowest %.4f over %zu variants\n", shapeName(shape), lowest,
              variants.size());
}

// The issue's size, 512 × 512: every shape once, with the texture that shows the most detail
// (dipole: a sign-dependent pattern) and a hard halo where the shape has one. The full matrix of
// textures and halos runs at kCompareSize above; this checks that nothing changes at the
// resolution users preview at. Release only: under ASan the 14 renders take minutes.
TEST(PreviewShapes, MatchTheTracerAt512) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "minutes under ASan; the Release suite runs it";
#endif
  constexpr int kIssueSize = 512;
  for (const scene::GlyphShape shape : kShapes) {
    scene::Scene s = smallQuake(shape, scene::Texture::Dipole, kIssueSize);
    if (shape != scene::GlyphShape::Twig) {
      s.glyphs.halo.style = scene::HaloStyle::Hard;
      s.glyphs.halo.width = 0.2;
      s.glyphs.halo.color = {0.9, 0.1, 0.1};
    }
    const Pair p = renderBoth(s);
    const double value = ssim(p.preview, p.traced);
    std::printf("SSIM at 512: %-9s %.4f\n", shapeName(shape), value);
    EXPECT_GE(value, 0.95) << shapeName(shape);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryShape, PreviewShape, ::testing::ValuesIn(kShapes),
                         [](const ::testing::TestParamInfo<scene::GlyphShape>& info) {
                           return std::string(shapeName(info.param));
                         });

}  // namespace
}  // namespace gt::preview
