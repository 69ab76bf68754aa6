// Context objects in the GL preview (preview/context_renderer.h) against the tracer: the same
// colours on a flat slice at the same pixels, and the same picture of the basin example with
// AO off.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <glm/geometric.hpp>

#include "preview/context_renderer.h"
#include "preview/gl_context.h"
#include "preview/image_metrics.h"
#include "preview/preview_renderer.h"
#include "scene/scene_parser.h"
#include "tracer/embree_scene.h"
#include "tracer/integrator.h"
#include "tracer/pipeline.h"

namespace gt::preview {
namespace {

HeadlessContext& gl() {
  static HeadlessContext context;
  return context;
}

TEST(PreviewContext, TrianglesCoverEveryKind) {
  frame::ContextObject quad;
  quad.kind = frame::ContextObject::Kind::Quad;
  EXPECT_EQ(contextTriangles(quad).size(), 6u);
  frame::ContextObject tubes;
  tubes.kind = frame::ContextObject::Kind::Tubes;
  tubes.radius = 0.5f;
  tubes.tubes.vertices = {{0, 0, 0}, {0, 0, 1}};
  tubes.tubes.segmentStarts = {0};
  const std::vector<ContextVertex> t = contextTriangles(tubes);
  ASSERT_FALSE(t.empty());
  // Every tube vertex lies on the tube's surface: radius from the axis (cylinder) or from a
  // segment end (the balls at the joints), and its normal points out of it.
  int onCylinder = 0, onBall = 0;
  for (const ContextVertex& v : t) {
    EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-5f);
    const glm::vec3 axisFoot(0.0f, 0.0f, v.position.z);
    const bool cylinder = v.position.z >= -1e-6f && v.position.z <= 1.0f + 1e-6f &&
                          std::abs(glm::length(v.position - axisFoot) - 0.5f) < 1e-5f &&
                          std::abs(v.normal.z) < 1e-5f;
    bool ball = false;
    for (const float z : {0.0f, 1.0f}) {
      const glm::vec3 end(0.0f, 0.0f, z);
      ball = ball || (std::abs(glm::length(v.position - end) - 0.5f) < 1e-5f &&
                      glm::length(v.normal - (v.position - end) / 0.5f) < 1e-4f);
    }
    EXPECT_TRUE(cylinder || ball) << v.position.x << " " << v.position.y << " " << v.position.z;
    onCylinder += cylinder ? 1 : 0;
    onBall += ball ? 1 : 0;
  }
  EXPECT_EQ(onCylinder % 3, 0);
  EXPECT_GT(onCylinder, 0);
  EXPECT_GT(onBall, 0);
}

scene::Scene flatSliceScene() {
  scene::Scene s;
  s.data.quake.dims = {21, 17, 11};
  s.data.quake.spacing = glm::dvec3(100.0);
  s.data.quake.basin.enabled = true;
  s.data.time = 0.3;
  s.glyphs.size = 1e-3;  // specks: the slice shows at almost every pixel
  s.output.width = 96;
  s.output.height = 72;
  s.lighting.ao.samples = 0;
  s.camera.projection = scene::Projection::Orthographic;
  s.camera.position = glm::dvec3(1000, 800, 5000);
  s.camera.lookAt = glm::dvec3(1000, 800, 0);
  s.camera.up = glm::dvec3(0, 1, 0);
  s.camera.viewHeight = 1700.0;
  scene::SliceSettings slice;
  slice.axis = 2;
  slice.position = 930.0;
  slice.field = "vs";
  slice.colorRange = glm::dvec2(500, 3000);
  slice.texture = scene::ContextTexture::Flat;
  s.context.slices.push_back(slice);
  return s;
}

TEST(PreviewContext, FlatSliceShowsTheTracersColoursAtTheSamePixels) {
  gl();
  const scene::Scene s = flatSliceScene();
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  PreviewRenderer renderer;
  renderer.setFrame(frame);
  renderer.render(frame.resolved, s.output.width, s.output.height);
  const PreviewImage image = renderer.read();
  const tracer::EmbreeScene embree(frame.glyphs, frame::geometryParamsFor(frame.resolved), 1,
                                   frame.context);
  const tracer::Sampler sampler(0);
  const tracer::Integrator integrator(embree, frame::shadingSettingsFor(frame.resolved), sampler);
  const tracer::Camera camera(frame.resolved.camera, s.output.width, s.output.height);
  int checked = 0;
  for (int y = 1; y < s.output.height; y += 3) {
    for (int x = 1; x < s.output.width; x += 3) {
      const geometry::Ray ray = camera.generateRay({x + 0.5f, y + 0.5f});
      const auto hit = embree.intersect(ray, 0.0f, 1e30f);
      if (!hit || hit->object != 0) continue;
      const glm::vec4 want = integrator.shade(ray, 0, 0).rgba;
      const glm::vec4 got = image.at(x, y);
      // GL's bilinear filter and colormap lookup run at reduced (8-bit) weight precision.
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(got[c], want[c], 0.01f) << "pixel " << x << "," << y << " channel " << c;
      ++checked;
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(PreviewContext, BasinExampleMatchesTheTracerWithAoOff) {
  gl();
  scene::Scene s = scene::loadScene(std::filesystem::path(GT_EXAMPLES_DIR) / "basin.toml");
  s.output.width = 256;
  s.output.height = 144;
  s.output.samples = 16;
  s.output.filter = scene::PixelFilter::Box;
  s.output.filterRadius = 0.5;
  s.lighting.ao.samples = 0;
  s.lighting.light.shadows = false;
  s.colorbar.enabled = false;
  // Opaque: the preview blends semi-transparent context without sorting (docs/preview.md).
  s.context.isosurfaces[0].opacity = 1.0;
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  PreviewRenderer renderer;
  renderer.setFrame(frame);
  renderer.render(frame.resolved, s.output.width, s.output.height, 4);
  const PreviewImage image = renderer.read();
  tracer::RenderControl control;
  const tracer::RenderResult traced = tracer::renderFrame(frame, control);
  std::vector<glm::vec4> rgba;
  for (int y = 0; y < s.output.height; ++y)
    for (int x = 0; x < s.output.width; ++x) rgba.push_back(traced.film->at(x, y).rgba);
  const double similarity = ssim(luminanceOf(image.rgba, image.width, image.height),
                                 luminanceOf(rgba, s.output.width, s.output.height));
  EXPECT_GE(similarity, 0.9);
  std::printf("basin preview vs tracer, AO off: SSIM %.4f\n", similarity);
}

}  // namespace
}  // namespace gt::preview
