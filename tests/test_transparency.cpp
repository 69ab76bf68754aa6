// output.transparent: alpha is pixel coverage. A transparent render composited over a colour C
// (premultiplied, in linear: rgb + (1 − alpha)·C) must equal the same scene rendered on the
// background C, through anti-aliased edges, semi-transparent glyphs, halos and AO.
//
// The bound: both renders trace the same rays (the sampler and the AO rays are seeded by pixel
// and sample index, never by the background), so they differ only by float rounding:
// per sample, colour + T·C against colour + (1 − (1 − T))·C, a few ulps of 1; the pixel filter
// then averages samples with weights summing to 1. 1e-5 is ten times above that and far below
// the smallest visible step (1/255 = 4e-3), so a coverage error of any size shows.
// The filter is the default Gaussian (positive weights). A negative-lobed filter (Mitchell)
// fails: its per-pixel ratio Σw·v / Σw with weights ±∫|f| can cancel at few samples, and the
// clamps (rgb >= 0, alpha <= 1) then make a pixel non-linear in the background
// (tracer/renderer.cpp renderPixel; left open).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "frame/prepared_frame.h"
#include "materials/colormap.h"
#include "tracer/pipeline.h"

namespace gt::tracer {
namespace {

constexpr float kBound = 1e-5f;

scene::Scene smallQuake() {
  scene::Scene s;
  s.data.quake.dims = {9, 7, 5};
  s.data.quake.spacing = glm::dvec3(300.0);
  s.data.time = 0.8;
  s.output.width = 96;
  s.output.height = 64;
  s.output.samples = 4;  // anti-aliased edges: fractional coverage at every silhouette
  s.output.filter = scene::PixelFilter::Gaussian;
  s.lighting.ao.samples = 4;
  return s;
}

std::vector<glm::vec4> render(const scene::Scene& s) {
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  RenderControl control;
  control.threads = 2;
  const RenderResult r = renderFrame(frame, control);
  std::vector<glm::vec4> out;
  for (int y = 0; y < s.output.height; ++y)
    for (int x = 0; x < s.output.width; ++x) out.push_back(r.film->at(x, y).rgba);
  return out;
}

void expectCompositesOver(scene::Scene s, const std::string& what, float bound = kBound) {
  SCOPED_TRACE(what);
  const glm::dvec3 srgb(0.2, 0.55, 0.9);
  s.output.background = srgb;
  s.output.transparent = false;
  const std::vector<glm::vec4> onC = render(s);
  s.output.transparent = true;
  const std::vector<glm::vec4> clear = render(s);
  const glm::vec3 c = materials::srgbToLinear(glm::vec3(srgb));
  ASSERT_EQ(onC.size(), clear.size());
  float worst = 0.0f;
  std::size_t partial = 0, empty = 0;
  for (std::size_t i = 0; i < onC.size(); ++i) {
    const glm::vec4 t = clear[i];
    const glm::vec3 over = glm::vec3(t) + (1.0f - t.a) * c;
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, std::abs(over[k] - onC[i][k]));
    }
    EXPECT_NEAR(onC[i].a, 1.0f, kBound) << i;
    if (t.a < -kBound || t.a > 1.0f + kBound) ADD_FAILURE() << "alpha " << t.a << " at " << i;
    if (t.a > 0.01f && t.a < 0.99f) ++partial;
    if (t.a < 1e-6f) ++empty;
  }
  EXPECT_LE(worst, bound);
  // The scene is not trivial: background and partial coverage both show.
  EXPECT_GT(partial, 20u);
  EXPECT_GT(empty, 20u);
}

TEST(Transparency, OpaqueGlyphsCompositeOverTheBackground) {
  expectCompositesOver(smallQuake(), "opaque");
}

TEST(Transparency, SemiTransparentGlyphsCompositeOverTheBackground) {
  scene::Scene s = smallQuake();
  s.glyphs.opacity = 0.5;
  expectCompositesOver(s, "opacity 0.5");
}

TEST(Transparency, HaloedGlyphsCompositeOverTheBackground) {
  for (const scene::HaloStyle style : {scene::HaloStyle::Hard, scene::HaloStyle::Soft}) {
    scene::Scene s = smallQuake();
    s.glyphs.halo.style = style;
    s.glyphs.halo.width = 0.3;
    expectCompositesOver(s, style == scene::HaloStyle::Hard ? "hard halo" : "soft halo");
    s.glyphs.opacity = 0.5;
    expectCompositesOver(s, "halo on glyphs of opacity 0.5");
  }
}

}  // namespace
}  // namespace gt::tracer
