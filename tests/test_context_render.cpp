// Context objects as the tracer draws them: Embree's triangles, curves and quads beside the
// glyphs, sharing their AO, shadows and transparency; the depth cues (§3.5, §3.6) and the
// print-friendly AO (§5.5.1); and the basin example, element by element.
//
// The analytic tests build a glyph set and context objects by hand, so that every expected
// value has a closed form: compositing weights, the form factor of a sphere, exact colormap
// colours.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <glm/geometric.hpp>

#include "frame/context.h"
#include "geometry/isosurface.h"
#include "materials/colormap.h"
#include "scene/depth_cue.h"
#include "scene/glyph_builder.h"
#include "scene/scene_parser.h"
#include "tracer/camera.h"
#include "tracer/embree_scene.h"
#include "tracer/integrator.h"
#include "tracer/pipeline.h"
#include "tracer/sampler.h"

namespace gt::tracer {
namespace {

namespace fs = std::filesystem;
constexpr float kInf = std::numeric_limits<float>::infinity();

// A hand-made scene: glyphs, context objects, the shading settings and what renders them.
struct Rig {
  scene::GlyphSet glyphs;
  std::vector<frame::ContextObject> context;
  frame::ShadingSettings shading;
  frame::GlyphGeometryParams params;
  Sampler sampler{11};
  std::unique_ptr<EmbreeScene> embree;
  std::unique_ptr<Integrator> integrator;

  Rig() {
    params.shape = scene::GlyphShape::Sphere;
    shading.texture = materials::TextureKind::Flat;
    shading.aoSamples = 0;
    shading.background = glm::vec3(1.0f);
  }
  void build() {
    integrator.reset();
    embree = std::make_unique<EmbreeScene>(glyphs, params, 1, context);
    integrator = std::make_unique<Integrator>(*embree, shading, sampler);
  }
  glm::vec4 shade(const geometry::Ray& ray, std::uint64_t pixel = 0) const {
    return integrator->shade(ray, pixel, 0).rgba;
  }
};

frame::ContextObject quadObject(glm::vec3 origin, glm::vec3 edgeU, glm::vec3 edgeV, glm::vec3 color,
                                float opacity = 1.0f) {
  frame::ContextObject o;
  o.kind = frame::ContextObject::Kind::Quad;
  o.label = "test.quad";
  o.color = color;
  o.opacity = opacity;
  o.quad.origin = origin;
  o.quad.edgeU = edgeU;
  o.quad.edgeV = edgeV;
  return o;
}

// The 12 triangles of the cube [-h, h]³, wound outward.
frame::ContextObject cubeObject(float h, glm::vec3 color, float opacity) {
  frame::ContextObject o;
  o.kind = frame::ContextObject::Kind::Mesh;
  o.label = "test.cube";
  o.color = color;
  o.opacity = opacity;
  for (int c = 0; c < 8; ++c)
    o.mesh.positions.emplace_back(c & 1 ? h : -h, c & 2 ? h : -h, c & 4 ? h : -h);
  const glm::uvec4 faces[] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                              {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const glm::uvec4& f : faces) {
    o.mesh.triangles.emplace_back(f.x, f.y, f.z);
    o.mesh.triangles.emplace_back(f.x, f.z, f.w);
  }
  return o;
}

void expectColor(const glm::vec4& got, const glm::vec3& want, float tolerance,
                 const std::string& what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tolerance) << what << ", channel " << c;
}

const glm::vec3 kRed(0.8f, 0.1f, 0.1f);
const glm::vec3 kBlue(0.1f, 0.2f, 0.9f);

// ------------------------------------------------------------------ transparency and hits

TEST(ContextRender, SemiTransparentQuadOverAGlyphCompositesExactly) {
  Rig rig;
  rig.glyphs.push({0, 0, 0}, {0, 0, 1}, 1.0f, 1.0f, scene::packColor(kRed, 1.0f));
  rig.context.push_back(quadObject({-3, -3, 2}, {6, 0, 0}, {0, 6, 0}, kBlue, 0.4f));
  rig.context.back().lit = false;
  rig.build();
  ASSERT_FALSE(rig.embree->opaque());
  const glm::vec3 red = glm::vec3(scene::unpackColor(rig.glyphs.color[0]));
  const glm::vec4 overGlyph = rig.shade({{0, 0, 10}, {0, 0, -1}});
  expectColor(overGlyph, 0.4f * kBlue + 0.6f * red, 1e-5f, "quad over the glyph");
  EXPECT_FLOAT_EQ(overGlyph.a, 1.0f);
  const glm::vec4 overBackground = rig.shade({{2.5f, 0, 10}, {0, 0, -1}});
  expectColor(overBackground, 0.4f * kBlue + 0.6f * glm::vec3(1.0f), 1e-5f, "quad alone");
}

TEST(ContextRender, ClosedTransparentMeshShowsBothWallsOnceEach) {
  Rig rig;
  rig.glyphs.push({0, 0, 0}, {0, 0, 1}, 1.0f, 1.0f, scene::packColor(kRed, 1.0f));
  rig.context.push_back(cubeObject(2.0f, kBlue, 0.3f));
  rig.context.back().lit = false;
  rig.build();
  const glm::vec3 red = glm::vec3(scene::unpackColor(rig.glyphs.color[0]));
  // Through the front wall to the glyph, which hides the back wall. The ray runs along the
  // diagonal that the face's two triangles share: it meets both, and must see the wall once.
  expectColor(rig.shade({{0, 0, 10}, {0, 0, -1}}), 0.3f * kBlue + 0.7f * red, 1e-5f, "wall, glyph");
  // Beside the glyph: front wall, back wall, background; away from the faces' diagonals.
  const glm::vec3 twoWalls = 0.3f * kBlue + 0.7f * 0.3f * kBlue + 0.49f * glm::vec3(1.0f);
  expectColor(rig.shade({{1.5f, 0.3f, 10}, {0, 0, -1}}), twoWalls, 1e-5f, "two walls");
}

TEST(ContextRender, HitsNameTheObjectAndPrimitiveAndTheAovIdCountsDown) {
  Rig rig;
  rig.context.push_back(quadObject({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, kBlue));
  rig.context.push_back(cubeObject(0.5f, kRed, 1.0f));
  for (glm::vec3& p : rig.context[1].mesh.positions) p.z += 3.0f;
  rig.build();
  const auto quad = rig.embree->intersect({{0.8f, 0.1f, 10}, {0, 0, -1}}, 0, kInf);
  ASSERT_TRUE(quad);
  EXPECT_EQ(quad->object, 0u);
  EXPECT_EQ(quad->glyph, kNoGlyph);
  EXPECT_NEAR(quad->t, 10.0f, 1e-5f);
  EXPECT_NEAR(std::abs(quad->normal.z), 1.0f, 1e-6f);
  // The quad (z = 0) lies beside the cube's column; from inside the column the top face
  // (z = 3.5) is met first.
  const auto top = rig.embree->intersect({{0.2f, 0.1f, 4}, {0, 0, -1}}, 0, kInf);
  ASSERT_TRUE(top);
  EXPECT_EQ(top->object, 1u);
  EXPECT_NEAR(top->t, 0.5f, 1e-5f);
  EXPECT_LT(top->primitive, 12u);
  EXPECT_EQ(contextObjectId(0), 0xfffffffeu);
  EXPECT_EQ(contextObjectId(1), 0xfffffffdu);
}

// ------------------------------------------------------------------ AO and shadows

// A differential area facing a sphere of radius r whose centre is h above it sees the sphere
// with form factor (r / h)²: its cosine-weighted visibility is 1 − (r / h)².
TEST(ContextRender, QuadUnderASphereSeesTheSphereFormFactor) {
  Rig rig;
  const float r = 1.0f, h = 1.6f;
  rig.glyphs.push({0, 0, h}, {0, 0, 1}, 1.0f, r);
  rig.context.push_back(quadObject({-50, -50, 0}, {100, 0, 0}, {0, 100, 0}, kBlue));
  rig.shading.aoDistance = 100.0f;
  rig.build();
  double visibility = 0.0;
  constexpr int kPixels = 64, kSamples = 256;
  for (int p = 0; p < kPixels; ++p) {
    const auto hit = rig.embree->intersect({{0, 0, 0.5f}, {0, 0, -1}}, 0, kInf);
    ASSERT_TRUE(hit);
    const glm::vec3 point(0.0f);
    const SpawnPoint from = rig.embree->spawnAt(*hit, point, {0, 0, 1});
    visibility += rig.integrator->ambientVisibility(from, {0, 0, 1}, p, 0, kSamples);
  }
  visibility /= kPixels;
  EXPECT_NEAR(visibility, 1.0 - (r / h) * (r / h), 0.01);
}

TEST(ContextRender, GlyphAboveAQuadIsOccludedByItAsByItsOpacity) {
  for (const float opacity : {1.0f, 0.3f}) {
    Rig rig;
    rig.glyphs.push({0, 0, 1.2f}, {0, 0, 1}, 1.0f, 1.0f);
    rig.context.push_back(quadObject({-500, -500, 0}, {1000, 0, 0}, {0, 1000, 0}, kBlue, opacity));
    rig.shading.aoDistance = 1000.0f;
    rig.build();
    // The glyph's lowest point faces the quad 0.2 below: its whole hemisphere is the quad.
    double visibility = 0.0;
    constexpr int kPixels = 64;
    for (int p = 0; p < kPixels; ++p)
      visibility += rig.integrator->ambientVisibility({0, 0, 0.2f}, {0, 0, -1}, 0, p, 0, 64);
    visibility /= kPixels;
    EXPECT_NEAR(visibility, 1.0 - opacity, 0.03) << "opacity " << opacity;
  }
}

TEST(ContextRender, ContextSurfacesDoNotOccludeThemselves) {
  Rig rig;
  rig.context.push_back(quadObject({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, kBlue));
  // A straight tube of three collinear segments: from its middle segment no ray can meet it.
  frame::ContextObject tube;
  tube.kind = frame::ContextObject::Kind::Tubes;
  tube.radius = 0.1f;
  tube.tubes.vertices = {{5, 0, -1}, {5, 0, 0}, {5, 0, 1}, {5, 0, 2}};
  tube.tubes.segmentStarts = {0, 1, 2};
  rig.context.push_back(tube);
  // A convex polyhedron seen from outside.
  rig.context.push_back(cubeObject(0.5f, kRed, 1.0f));
  for (glm::vec3& p : rig.context.back().mesh.positions) p += glm::vec3(-5, 0, 0);
  rig.shading.aoDistance = 1.0f;  // nothing else within reach
  rig.build();
  const struct {
    geometry::Ray ray;
    std::uint32_t object;
  } probes[] = {{{{0.3f, 0.2f, 3}, {0, 0, -1}}, 0},
                {{{5, -3, 0.5f}, {0, 1, 0}}, 1},
                {{{-5.1f, 0.2f, 3}, {0, 0, -1}}, 2}};
  for (const auto& probe : probes) {
    const auto hit = rig.embree->intersect(probe.ray, 0, kInf);
    ASSERT_TRUE(hit);
    ASSERT_EQ(hit->object, probe.object);
    const glm::vec3 p = probe.ray.origin + hit->t * probe.ray.direction;
    const glm::vec3 facing =
        glm::dot(hit->normal, probe.ray.direction) > 0.0f ? -hit->normal : hit->normal;
    const SpawnPoint from = rig.embree->spawnAt(*hit, p, facing);
    for (int pixel = 0; pixel < 16; ++pixel)
      EXPECT_EQ(rig.integrator->ambientVisibility(from, facing, pixel, 0, 64), 1.0f)
          << "object " << probe.object << " occludes itself";
  }
}

TEST(ContextRender, QuadReceivesAndCastsShadows) {
  Rig rig;
  rig.glyphs.push({0, 0, 2}, {0, 0, 1}, 1.0f, 1.0f);
  rig.context.push_back(quadObject({-10, -10, 0}, {20, 0, 0}, {0, 20, 0}, kBlue));
  rig.shading.shadows = true;
  rig.shading.lightDirection = {0, 0, 1};
  rig.shading.ambient = 0.3f;
  rig.shading.lightIntensity = 0.6f;
  rig.build();
  const glm::vec4 shadowed = rig.shade({{0, 0, 0.5f}, {0, 0, -1}});
  expectColor(shadowed, 0.3f * kBlue, 1e-5f, "under the glyph");
  const glm::vec4 lit = rig.shade({{5, 0, 0.5f}, {0, 0, -1}});
  expectColor(lit, (0.3f + 0.6f) * kBlue, 1e-5f, "in the open");
  // Lit from below, the quad shades the (diffuse) glyph's underside.
  rig.shading.lightDirection = {0, 0, -1};
  rig.shading.texture = materials::TextureKind::Diffuse;
  rig.build();
  expectColor(rig.shade({{0, 0, 0.5f}, {0, 0, 1}}), glm::vec3(0.3f), 1e-5f, "glyph underside");
}

// ------------------------------------------------------------------ normals and colours

TEST(ContextRender, MeshShadingNormalsAreInterpolatedVertexNormals) {
  // A sphere of radius 3 from its distance field, through the same CGAL processing as any
  // isosurface: the interpolated normals track the true sphere far better than the facets.
  constexpr int n = 17;
  std::vector<float> values;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) values.push_back(glm::length(glm::vec3(i - 8, j - 8, k - 8)));
  geometry::ScalarGrid grid{{n, n, n}, glm::dvec3(-8.0), glm::dvec3(1.0), values};
  geometry::IsosurfaceOptions options;
  options.isovalue = 3.0;
  Rig rig;
  frame::ContextObject sphere;
  sphere.kind = frame::ContextObject::Kind::Mesh;
  sphere.mesh = geometry::extractIsosurface(grid, options);
  ASSERT_FALSE(sphere.mesh.normals.empty());
  rig.context.push_back(sphere);
  rig.build();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uniform(-2.0f, 2.0f);
  double facetError = 0.0, shadingError = 0.0;
  int hits = 0;
  for (int r = 0; r < 400; ++r) {
    const geometry::Ray ray{{uniform(rng), uniform(rng), 20.0f}, {0, 0, -1}};
    const auto hit = rig.embree->intersect(ray, 0, kInf);
    if (!hit) continue;
    ++hits;
    const glm::vec3 p = ray.origin + hit->t * ray.direction;
    const glm::vec3 truth = glm::normalize(p);
    const glm::vec3 shading = rig.context[0].shadingNormal(hit->primitive, hit->uv, hit->normal);
    EXPECT_NEAR(glm::length(shading), 1.0f, 1e-5f);
    facetError += std::acos(std::min(1.0f, std::abs(glm::dot(hit->normal, truth))));
    shadingError += std::acos(std::min(1.0f, std::abs(glm::dot(shading, truth))));
  }
  ASSERT_GT(hits, 300);
  EXPECT_LT(shadingError, 0.5 * facetError)
      << "mean error " << shadingError / hits << " vs facets " << facetError / hits;
}

TEST(ContextRender, MeshVertexColoursAreInterpolatedAcrossTheTriangle) {
  frame::ContextObject o;
  o.kind = frame::ContextObject::Kind::Mesh;
  o.mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  o.mesh.triangles = {{0, 1, 2}};
  o.vertexColors = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Rig rig;
  rig.context.push_back(o);
  rig.context[0].lit = false;
  rig.build();
  const geometry::Ray ray{{0.2f, 0.3f, 1}, {0, 0, -1}};
  expectColor(rig.shade(ray), {0.5f, 0.2f, 0.3f}, 1e-5f, "barycentric blend");
}

TEST(ContextRender, LitContextSurfacesAreTwoSided) {
  Rig rig;
  rig.context.push_back(quadObject({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, kBlue));
  rig.shading.lightDirection = glm::normalize(glm::vec3(0, 0.6f, 0.8f));
  rig.shading.ambient = 0.2f;
  rig.shading.lightIntensity = 0.5f;
  rig.build();
  expectColor(rig.shade({{0, 0, 5}, {0, 0, -1}}), (0.2f + 0.5f * 0.8f) * kBlue, 1e-5f, "above");
  // From below the light is behind the quad: ambient only, not a black back face.
  expectColor(rig.shade({{0, 0, -5}, {0, 0, 1}}), 0.2f * kBlue, 1e-5f, "below");
}

// ------------------------------------------------------------------ depth cues, lighten

TEST(DepthCues, FactorFallsLinearlyFromStartToEndDownToTheMinimum) {
  scene::DepthCueSettings cue;
  EXPECT_EQ(scene::depthCueFactor(cue, 1e9), 1.0f) << "disabled";
  cue.enabled = true;
  cue.start = 10.0;
  cue.end = 30.0;
  cue.minimum = 0.2;
  EXPECT_FLOAT_EQ(scene::depthCueFactor(cue, 0.0), 1.0f);
  EXPECT_FLOAT_EQ(scene::depthCueFactor(cue, 10.0), 1.0f);
  EXPECT_FLOAT_EQ(scene::depthCueFactor(cue, 20.0), 0.6f);
  EXPECT_FLOAT_EQ(scene::depthCueFactor(cue, 30.0), 0.2f);
  EXPECT_FLOAT_EQ(scene::depthCueFactor(cue, 1e9), 0.2f);
}

TEST(DepthCues, DefaultsSpanTheBoxSeenFromTheEye) {
  scene::DepthCueSettings cue;
  cue.enabled = true;
  scene::resolveDepthCue(cue, {-3, 0.5, 0.5}, {0, 0, 0}, {1, 1, 1});
  EXPECT_DOUBLE_EQ(*cue.start, 3.0);
  EXPECT_DOUBLE_EQ(*cue.end, std::sqrt(16.0 + 0.25 + 0.25));
  scene::DepthCueSettings late;
  late.enabled = true;
  late.start = 100.0;  // beyond the data: the falloff still has depth
  scene::resolveDepthCue(late, {-3, 0.5, 0.5}, {0, 0, 0}, {1, 1, 1});
  EXPECT_GT(*late.end, 100.0);
}

TEST(DepthCues, AttenuationScalesTheShadedColourByDistance) {
  Rig rig;
  rig.glyphs.push({0, 0, 0}, {0, 0, 1}, 1.0f, 0.5f);
  rig.shading.attenuation.enabled = true;
  rig.shading.attenuation.start = 5.0;
  rig.shading.attenuation.end = 25.0;
  rig.shading.attenuation.minimum = 0.1;
  rig.shading.eye = {0, 0, 10};
  rig.build();
  // The glyph's top is 9.5 from the eye: 4.5 into the 20-long falloff to 0.1.
  expectColor(rig.shade({{0, 0, 10}, {0, 0, -1}}), glm::vec3(1.0f - (4.5f / 20.0f) * 0.9f), 1e-5f,
              "near");
  rig.glyphs = {};
  rig.glyphs.push({0, 0, -20}, {0, 0, 1}, 1.0f, 0.5f);
  rig.build();
  expectColor(rig.shade({{0, 0, 10}, {0, 0, -1}}), glm::vec3(0.1f), 1e-5f, "beyond end");
}

TEST(DepthCues, FogFadesGlyphOpacityWithDistanceFromTheCamera) {
  scene::Scene s;
  s.data.quake.dims = {12, 10, 8};
  s.output.width = 32;
  s.output.height = 24;
  s.glyphs.zeroVectors = scene::ZeroVectorLook::Dot;
  s.glyphs.minScale = 0.0;
  s.glyphs.scale = scene::ScaleMapping::Uniform;
  s.lighting.fog.enabled = true;
  s.lighting.fog.minimum = 0.25;
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  const scene::DepthCueSettings& fog = frame.resolved.lighting.fog;
  ASSERT_TRUE(fog.start && fog.end);
  const glm::vec3 eye(*frame.resolved.camera.position);
  ASSERT_GT(frame.glyphs.count(), 100u);
  float lo = 1.0f, hi = 0.0f;
  for (std::size_t i = 0; i < frame.glyphs.count(); ++i) {
    const float want = scene::depthCueFactor(fog, glm::length(frame.glyphs.center[i] - eye));
    const float got = scene::opacityOf(frame.glyphs.color[i]);
    EXPECT_NEAR(got, want, 0.5f / 255.0f + 1e-6f) << "glyph " << i;
    lo = std::min(lo, got);
    hi = std::max(hi, got);
  }
  EXPECT_GT(hi, 0.9f) << "the nearest glyphs should be nearly opaque";
  EXPECT_LT(lo, 0.4f) << "the farthest glyphs should be nearly at the minimum";
}

TEST(PrintFriendlyAo, OcclusionLightensTowardsWhite) {
  Rig rig;
  rig.glyphs.push({0, 0, 1.2f}, {0, 0, 1}, 1.0f, 1.0f, scene::packColor(kRed, 1.0f));
  rig.context.push_back(quadObject({-500, -500, 0}, {1000, 0, 0}, {0, 1000, 0}, kBlue));
  rig.context.back().lit = false;
  rig.shading.texture = materials::TextureKind::Diffuse;
  rig.shading.aoSamples = 64;
  rig.shading.aoDistance = 1000.0f;
  rig.shading.ambient = 0.5f;
  rig.shading.lightIntensity = 0.0f;
  rig.shading.aoLighten = true;
  rig.build();
  // The glyph's underside sees only the quad: fully occluded, so white.
  expectColor(rig.shade({{0, 0, 0.1f}, {0, 0, 1}}), glm::vec3(1.0f), 1e-5f, "occluded");
  // Its top sees the open sky: the unoccluded colour, as in darken mode.
  const glm::vec3 red = glm::vec3(scene::unpackColor(rig.glyphs.color[0]));
  expectColor(rig.shade({{0, 0, 5}, {0, 0, -1}}), 0.5f * red, 1e-5f, "open");
  rig.shading.aoLighten = false;
  rig.build();
  expectColor(rig.shade({{0, 0, 0.1f}, {0, 0, 1}}), glm::vec3(0.0f), 1e-5f, "darken: black");
}

// ------------------------------------------------------------------ planes in the pipeline

scene::Scene basin() {
  scene::Scene s;
  s.data.quake.dims = {21, 17, 11};
  s.data.quake.spacing = glm::dvec3(100.0);
  s.data.quake.basin.enabled = true;
  s.data.time = 0.3;
  s.glyphs.size = 1e-3;  // specks: the planes behind them show at almost every pixel
  s.output.width = 64;
  s.output.height = 48;
  s.lighting.ao.samples = 0;
  // Straight down on the grid's top, orthographic.
  s.camera.projection = scene::Projection::Orthographic;
  s.camera.position = glm::dvec3(1000, 800, 5000);
  s.camera.lookAt = glm::dvec3(1000, 800, 0);
  s.camera.up = glm::dvec3(0, 1, 0);
  s.camera.viewHeight = 1700.0;
  return s;
}

// The rig of a prepared frame, with the camera of its resolved scene.
struct FrameRig {
  frame::PreparedFrame frame;
  std::unique_ptr<EmbreeScene> embree;
  std::unique_ptr<Sampler> sampler;
  std::unique_ptr<Integrator> integrator;
  std::unique_ptr<Camera> camera;
  explicit FrameRig(const scene::Scene& s) : frame(frame::prepareFrame(s)) {
    const scene::Scene& r = frame.resolved;
    embree =
        std::make_unique<EmbreeScene>(frame.glyphs, frame::geometryParamsFor(r), 1, frame.context);
    sampler = std::make_unique<Sampler>(r.seed);
    integrator = std::make_unique<Integrator>(*embree, frame::shadingSettingsFor(r), *sampler);
    camera = std::make_unique<Camera>(r.camera, r.output.width, r.output.height);
  }
  geometry::Ray rayAt(int x, int y) const {
    return camera->generateRay({static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f});
  }
};

// Trilinear interpolation of data scalar 0 at p, written out independently of tracer/.
double trilinearVs(const scene::VectorField& d, const glm::vec3& p) {
  const scene::GridGeometry& g = *d.grid;
  const glm::dvec3 f = (glm::dvec3(p) - g.origin) / g.spacing;
  const glm::ivec3 i0 = glm::clamp(glm::ivec3(glm::floor(f)), glm::ivec3(0), g.dims - 2);
  const glm::dvec3 w = f - glm::dvec3(i0);
  double sum = 0.0;
  for (int c = 0; c < 8; ++c) {
    const glm::ivec3 o(c & 1, (c >> 1) & 1, (c >> 2) & 1);
    const glm::ivec3 i = i0 + o;
    const double weight = (o.x ? w.x : 1 - w.x) * (o.y ? w.y : 1 - w.y) * (o.z ? w.z : 1 - w.z);
    sum += weight *
           d.scalars[0].values[(static_cast<std::size_t>(i.z) * g.dims.y + i.y) * g.dims.x + i.x];
  }
  return sum;
}

TEST(ContextRender, SlicePixelsShowTheColormapOfTheInterpolatedField) {
  scene::Scene s = basin();
  scene::SliceSettings slice;
  slice.axis = 2;
  slice.position = 930.0;  // between grid planes: the field is interpolated across them too
  slice.field = "vs";
  slice.colormap = "viridis";
  slice.colorRange = glm::dvec2(500, 3000);
  slice.texture = scene::ContextTexture::Flat;
  s.context.slices.push_back(slice);
  const FrameRig rig(s);
  const materials::Colormap& viridis = materials::Colormap::byName("viridis");
  int checked = 0;
  for (int y = 2; y < 48; y += 5) {
    for (int x = 3; x < 64; x += 6) {
      const geometry::Ray ray = rig.rayAt(x, y);
      const auto hit = rig.embree->intersect(ray, 0, kInf);
      if (!hit || hit->object != 0) continue;
      const glm::vec3 p = ray.origin + hit->t * ray.direction;
      ASSERT_NEAR(p.z, 930.0f, 1e-3f);
      const double value = trilinearVs(*rig.frame.data, p);
      const glm::vec3 want = viridis(static_cast<float>((value - 500.0) / 2500.0));
      expectColor(rig.integrator->shade(ray, 0, 0).rgba, want, 2e-4f,
                  "pixel " + std::to_string(x) + "," + std::to_string(y));
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

void writeImage(const fs::path& path, int width, int height,
                const std::vector<unsigned char>& rgb) {
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  ASSERT_TRUE(out->open(path.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, rgb.data()));
  out->close();
}

struct ScratchDir {
  fs::path path;
  ScratchDir() {
    std::string tmpl = (fs::temp_directory_path() / "glyphtrace-ctx-XXXXXX").string();
    path = mkdtemp(tmpl.data());
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

TEST(ContextRender, MapPlaneShowsItsImageNorthUp) {
  ScratchDir dir;
  // 4 × 2 texels: the top row (north) red-ish, the bottom row blue-ish, each texel distinct.
  std::vector<unsigned char> rgb;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) {
      rgb.push_back(static_cast<unsigned char>(y == 0 ? 200 : 20));
      rgb.push_back(static_cast<unsigned char>(40 * x + 10));
      rgb.push_back(static_cast<unsigned char>(y == 0 ? 30 : 220));
    }
  writeImage(dir.path / "map.png", 4, 2, rgb);
  scene::Scene s = basin();
  scene::PlaneSettings map;
  map.kind = scene::PlaneKind::Map;
  map.image = dir.path / "map.png";
  map.origin = glm::dvec3(0, 0, 1200);  // above the grid: nothing in front of it
  map.edgeU = glm::dvec3(2000, 0, 0);
  map.edgeV = glm::dvec3(0, 1600, 0);
  map.texture = scene::ContextTexture::Flat;
  s.context.planes.push_back(map);
  const FrameRig rig(s);
  // Each texel's centre: texel (i, j) covers x in [500 i, 500 (i + 1)], y (north up) in
  // [800 (1 − j), 800 (2 − j)].
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 4; ++i) {
      const glm::vec3 centre(500.0f * i + 250.0f, 800.0f * (1 - j) + 400.0f, 5000.0f);
      const geometry::Ray ray{centre, {0, 0, -1}};
      const auto hit = rig.embree->intersect(ray, 0, kInf);
      ASSERT_TRUE(hit);
      ASSERT_EQ(hit->object, 0u);
      const unsigned char* t = &rgb[static_cast<std::size_t>(j * 4 + i) * 3];
      const glm::vec3 want = materials::srgbToLinear(glm::vec3(t[0], t[1], t[2]) / 255.0f);
      expectColor(rig.integrator->shade(ray, 0, 0).rgba, want, 1e-4f,
                  "texel " + std::to_string(i) + "," + std::to_string(j));
    }
  }
}

void writeRaw(const fs::path& path, const std::vector<float>& values) {
  std::FILE* f = std::fopen(path.string().c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(std::fwrite(values.data(), sizeof(float), values.size(), f), values.size());
  std::fclose(f);
}

TEST(ContextRender, FaultPlaneShowsTheTimestepNearestTheFrameTime) {
  ScratchDir dir;
  // Three timesteps of a 5 × 4 slip-rate field: timestep k holds 0.1 + 0.3 k + 0.01 i.
  for (int k = 0; k < 3; ++k) {
    std::vector<float> v;
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) v.push_back(0.1f + 0.3f * static_cast<float>(k) + 0.01f * i);
    writeRaw(dir.path / ("slip_" + std::to_string(k) + ".raw"), v);
  }
  scene::Scene s = basin();
  scene::PlaneSettings fault;
  fault.kind = scene::PlaneKind::Fault;
  fault.origin = glm::dvec3(0, 0, 1200);
  fault.edgeU = glm::dvec3(2000, 0, 0);
  fault.edgeV = glm::dvec3(0, 1600, 0);
  fault.texture = scene::ContextTexture::Flat;
  fault.colormap = "inferno";
  fault.colorRange = glm::dvec2(0.0, 1.0);
  fault.data.source = scene::DataSourceKind::Raw;
  fault.data.raw.components = 1;
  fault.data.raw.dims = {5, 4, 1};
  scene::FileSeriesSettings series;
  series.pattern = dir.path / "slip_%d.raw";
  fault.data.raw.files = {series};
  fault.data.timeStep = 0.25;
  s.context.planes.push_back(fault);
  const materials::Colormap& inferno = materials::Colormap::byName("inferno");
  // On the fault's clock (0.25 s a step): 0.3 s is step 1.2, 0.45 s is 1.8, 0.125 s is the tie
  // 0.5 (to the earlier, as for the data), 0.9 s is past the last (held there).
  for (const auto& [time, k] :
       {std::pair{0.3, 1}, std::pair{0.45, 2}, std::pair{0.125, 0}, std::pair{0.9, 2}}) {
    s.data.time = time;
    const FrameRig rig(s);
    // Halfway between samples 2 and 3 along u (s = 2.5 / 4): the bilinear value.
    const geometry::Ray ray{{2000.0f * 2.5f / 4.0f, 800.0f, 5000.0f}, {0, 0, -1}};
    const float value = 0.1f + 0.3f * static_cast<float>(k) + 0.025f;
    expectColor(rig.integrator->shade(ray, 0, 0).rgba, inferno(value), 1e-4f,
                "time " + std::to_string(time));
  }
}

// ------------------------------------------------------------------ the basin example

struct Render {
  std::vector<glm::vec4> rgba;
  int width = 0, height = 0;
  const glm::vec4& at(int x, int y) const { return rgba[static_cast<std::size_t>(y * width + x)]; }
};

Render renderScene(const scene::Scene& s, int threads = 1, int tile = 16) {
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  RenderControl control;
  control.threads = threads;
  control.tileSize = tile;
  const RenderResult r = renderFrame(frame, control);
  Render out;
  out.width = s.output.width;
  out.height = s.output.height;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) out.rgba.push_back(r.film->at(x, y).rgba);
  return out;
}

scene::Scene smallBasinExample() {
  scene::Scene s = scene::loadScene(fs::path(GT_EXAMPLES_DIR) / "basin.toml");
  s.output.width = 160;
  s.output.height = 90;
  s.output.samples = 4;
  s.output.filter = scene::PixelFilter::Box;
  s.output.filterRadius = 0.5;
  s.lighting.ao.samples = 4;
  // Thin lines would cover a fraction of a pixel at this size: thicker, so each covers some.
  s.context.lattices[0].radius = 0.8;
  s.context.box.radius = 0.8;
  return s;
}

bool differs(const glm::vec4& a, const glm::vec4& b) {
  constexpr float kVisible = 1.0f / 255.0f;
  for (int c = 0; c < 4; ++c)
    if (std::abs(a[c] - b[c]) > kVisible) return true;
  return false;
}

TEST(BasinExample, EveryElementIsVisibleWhereItIs) {
  const scene::Scene full = smallBasinExample();
  ASSERT_EQ(full.context.isosurfaces.size(), 1u);
  ASSERT_EQ(full.context.lattices.size(), 1u);
  ASSERT_EQ(full.context.slices.size(), 1u);
  ASSERT_TRUE(full.context.box.enabled);
  ASSERT_TRUE(full.colorbar.enabled);
  const Render all = renderScene(full);

  // Which pixels' centre rays meet each element first, in the full scene.
  const FrameRig rig(full);
  ASSERT_EQ(rig.frame.context.size(), 4u);  // isosurface, lattice, box, slice: buildContext order
  enum Element { Glyphs, Isosurface, Lattice, Box, Slice };
  std::vector<std::vector<int>> footprint(5);
  for (int y = 0; y < all.height; ++y)
    for (int x = 0; x < all.width; ++x) {
      const auto hit = rig.embree->intersect(rig.rayAt(x, y), 0, kInf);
      if (!hit) continue;
      const int e = hit->object == kNoObject ? Glyphs : 1 + static_cast<int>(hit->object);
      footprint[static_cast<std::size_t>(e)].push_back(y * all.width + x);
    }

  const auto without = [&](Element e) {
    scene::Scene s = full;
    switch (e) {
      case Glyphs:
        s.glyphs.magnitudeMax = 1e30;  // every glyph below min_scale: none drawn
        break;
      case Isosurface:
        s.context.isosurfaces.clear();
        break;
      case Lattice:
        s.context.lattices.clear();
        break;
      case Box:
        s.context.box.enabled = false;
        break;
      case Slice:
        s.context.slices.clear();
        break;
    }
    return renderScene(s);
  };
  const char* names[] = {"glyphs", "isosurface", "lattice", "box", "slice"};
  for (const Element e : {Glyphs, Isosurface, Lattice, Box, Slice}) {
    const Render off = without(e);
    const std::vector<int>& mine = footprint[static_cast<std::size_t>(e)];
    ASSERT_GE(mine.size(), 20u) << names[e] << " covers almost no pixel";
    std::size_t changed = 0;
    for (const int p : mine) changed += differs(all.rgba[p], off.rgba[p]) ? 1 : 0;
    EXPECT_GE(static_cast<double>(changed), 0.9 * static_cast<double>(mine.size()))
        << names[e] << ": only " << changed << " of its " << mine.size()
        << " pixels change when it is off";
  }

  // The legend changes its own box and nothing else.
  scene::Scene noLegend = full;
  noLegend.colorbar.enabled = false;
  const Render bare = renderScene(noLegend);
  const std::optional<annotate::ColorbarSpec> spec = colorbarSpecFor(rig.frame.resolved);
  ASSERT_TRUE(spec);
  const annotate::ColorbarRaster legend =
      annotate::rasterizeColorbar(*spec, materials::Colormap::byName(full.glyphs.colormap), 0.0,
                                  0.05, full.output.width, full.output.height);
  int inside = 0;
  for (int y = 0; y < all.height; ++y)
    for (int x = 0; x < all.width; ++x) {
      const bool in =
          x >= legend.rect.x0 && x < legend.rect.x1 && y >= legend.rect.y0 && y < legend.rect.y1;
      const bool d = differs(all.at(x, y), bare.at(x, y));
      if (!in) {
        EXPECT_FALSE(d) << "the legend changed pixel " << x << "," << y;
      }
      inside += in && d ? 1 : 0;
    }
  EXPECT_GT(inside, legend.rect.area() / 4);
}

TEST(BasinExample, SameImageForAnyThreadCountAndTileSize) {
  scene::Scene s = smallBasinExample();
  s.output.width = 96;
  s.output.height = 54;
  const Render one = renderScene(s, 1, 16);
  const Render two = renderScene(s, 2, 7);
  EXPECT_EQ(one.rgba, two.rgba);
}

}  // namespace
}  // namespace gt::tracer
