// The GL preview against the tracer, headless through EGL on whatever GL the machine has
// (llvmpipe here): the same camera (a world point on the same pixel), and the same picture with
// AO off (SSIM against the tracer's render of the same scene).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include <glm/geometric.hpp>

#include "preview/gl_context.h"
#include "preview/glyph_buffer.h"
#include "preview/image_metrics.h"
#include "preview/preview_renderer.h"
#include "tracer/camera.h"
#include "tracer/pipeline.h"

namespace gt::preview {
namespace {

// One GL context for the whole suite: creating one per test costs ~50 ms on llvmpipe.
HeadlessContext& gl() {
  static HeadlessContext context;
  return context;
}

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
  gl();
  const tracer::PreparedFrame frame = tracer::prepareFrame(s);
  PreviewRenderer renderer;
  renderer.setFrame(frame);
  // Both box-filtered with 16 samples per pixel: the preview on a 4 × 4 grid, the tracer at
  // random positions, so what is left is their difference, not aliasing.
  renderer.render(frame.resolved, s.output.width, s.output.height, 4);
  const PreviewImage image = renderer.read();
  tracer::RenderControl control;
  const tracer::RenderResult traced = tracer::renderFrame(frame, control);
  std::vector<glm::vec4> rgba;
  for (int y = 0; y < s.output.height; ++y)
    for (int x = 0; x < s.output.width; ++x) rgba.push_back(traced.film->at(x, y).rgba);
  return {luminanceOf(image.rgba, image.width, image.height),
          luminanceOf(rgba, s.output.width, s.output.height)};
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

TEST(Preview, WorldPointsLandOnTheTracersPixels) {
  for (const auto projection : {scene::Projection::Perspective, scene::Projection::Orthographic}) {
    scene::Scene s = smallQuake(scene::GlyphShape::Sphere, scene::Texture::Diffuse, 300);
    s.output.height = 200;
    s.camera.projection = projection;
    const tracer::PreparedFrame frame = tracer::prepareFrame(s);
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

TEST(Preview, MatchesTheTracerWithAoOff) {
  for (const auto shape : {scene::GlyphShape::Sphere, scene::GlyphShape::Ellipsoid}) {
    for (const auto texture :
         {scene::Texture::Flat, scene::Texture::Diffuse, scene::Texture::Dipole,
          scene::Texture::Cross, scene::Texture::Rings}) {
      const Pair p = renderBoth(smallQuake(shape, texture));
      const double s = ssim(p.preview, p.traced);
      EXPECT_GE(s, 0.95) << "shape " << static_cast<int>(shape) << " texture "
                         << static_cast<int>(texture);
    }
  }
}

}  // namespace
}  // namespace gt::preview
