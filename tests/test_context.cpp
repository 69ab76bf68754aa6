// Context geometry as the tracer will draw it (frame/context.h), from the scene and a frame.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "frame/context.h"
#include "scene/field_reader.h"
#include "tracer/pipeline.h"

namespace gt::tracer {
namespace {

scene::Scene basinScene() {
  scene::Scene s;
  s.data.quake.dims = {21, 17, 11};
  s.data.quake.spacing = glm::dvec3(100.0);
  s.data.quake.basin.enabled = true;
  s.data.time = 0.3;
  s.filters.displace = 5e5;  // visible bending of the lattice
  s.output.width = 64;
  s.output.height = 48;
  return s;
}

TEST(Context, BasinIsosurfaceSitsAtTheIsovalue) {
  scene::Scene s = basinScene();
  scene::IsosurfaceSettings iso;
  iso.field = "vs";
  iso.value = 2500.0;
  s.context.isosurfaces.push_back(iso);
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  const std::vector<frame::ContextObject> objects =
      frame::buildContext(frame.resolved, *frame.data, frame.field);
  ASSERT_EQ(objects.size(), 1u);
  const geometry::TriangleMesh& mesh = objects[0].mesh;
  ASSERT_FALSE(mesh.empty());
  // Every vertex lies in the bowl's depth range (the basin is at most 0.4 × 1000 m deep) and
  // within the rim's horizontal extent plus one cell.
  for (const glm::vec3& p : mesh.positions) {
    EXPECT_GE(p.z, 1000.0f - 400.0f - 100.0f);
    EXPECT_LE(std::abs(p.x - 1000.0f), 600.0f + 100.0f);
  }
}

TEST(Context, LatticeFollowsTheDisplacedGlyphPositions) {
  scene::Scene s = basinScene();
  scene::LatticeSettings kelp;
  kelp.kind = scene::LatticeKind::Kelp;
  kelp.density = 5.0;
  s.context.lattices.push_back(kelp);
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  const std::vector<frame::ContextObject> objects =
      frame::buildContext(frame.resolved, *frame.data, frame.field);
  ASSERT_EQ(objects.size(), 1u);
  const geometry::LatticeLines& lines = objects[0].tubes;
  ASSERT_FALSE(lines.vertices.empty());
  bool displaced = false;
  for (std::size_t v = 0; v < lines.vertices.size(); ++v) {
    const std::uint32_t g = lines.gridIndex[v];
    EXPECT_EQ(lines.vertices[v], frame.field.positions[g]);
    displaced = displaced || lines.vertices[v] != frame.data->positions[g];
  }
  EXPECT_TRUE(displaced) << "displace > 0 moved no lattice vertex";
  EXPECT_FLOAT_EQ(objects[0].radius,
                  static_cast<float>(s.context.lattices[0].radius * *frame.resolved.glyphs.size));
}

TEST(Context, BoxHasTwelveEdgesOnTheGridBounds) {
  scene::Scene s = basinScene();
  s.context.box.enabled = true;
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  const std::vector<frame::ContextObject> objects =
      frame::buildContext(frame.resolved, *frame.data, frame.field);
  ASSERT_EQ(objects.size(), 1u);
  const geometry::LatticeLines& box = objects[0].tubes;
  ASSERT_EQ(box.segmentStarts.size(), 12u);
  double total = 0.0;
  for (const std::uint32_t start : box.segmentStarts)
    total += glm::length(box.vertices[start + 1] - box.vertices[start]);
  EXPECT_NEAR(total, 4.0 * (2000.0 + 1600.0 + 1000.0), 1e-3);
}

TEST(Context, SliceColourIsTheColormapOfTheInterpolatedField) {
  scene::Scene s = basinScene();
  scene::SliceSettings slice;
  slice.axis = 2;
  slice.position = 950.0;
  slice.field = "vs";
  slice.colorRange = glm::dvec2(500, 3500);
  s.context.slices.push_back(slice);
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  const std::vector<frame::ContextObject> objects =
      frame::buildContext(frame.resolved, *frame.data, frame.field);
  ASSERT_EQ(objects.size(), 1u);
  const frame::ContextQuad& q = objects[0].quad;
  ASSERT_EQ(q.width, 21);
  ASSERT_EQ(q.height, 17);
  EXPECT_EQ(q.origin.z, 950.0f);
  // At a point between grid nodes: the field interpolated trilinearly from the data (z between
  // planes 9 and 10, halfway), then the colormap of that value.
  const scene::VectorField& d = *frame.data;
  const auto vs = [&](int i, int j, int k) {
    return static_cast<double>(
        d.scalars[0].values[(static_cast<std::size_t>(k) * 17 + j) * 21 + i]);
  };
  const double fx = 0.3, fy = 0.7;  // inside cell (4, 11)
  const int i = 4, j = 11;
  double expected = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    const double w = (di ? fx : 1 - fx) * (dj ? fy : 1 - fy) * 0.5;
    expected += w * vs(i + di, j + dj, 9 + dk);
  }
  const glm::vec2 st((i + fx) / 20.0, (j + fy) / 16.0);
  const glm::vec3 got = q.colorAt(st, glm::vec3(-1.0f));
  const glm::vec3 want = q.mapping(static_cast<float>(expected));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 2e-4f) << "channel " << c;
}

TEST(Context, MissingFieldsAndOutsideSlicesAreNamed) {
  scene::Scene s = basinScene();
  scene::SliceSettings outside;
  outside.axis = 0;
  outside.position = 99999.0;
  s.context.slices.push_back(outside);
  // The frame builds its context objects, so the mistake surfaces before any rendering.
  try {
    frame::prepareFrame(s);
    FAIL() << "expected a DataError";
  } catch (const scene::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("context.slice[0].position"), std::string::npos)
        << e.what();
  }
}

std::vector<glm::vec4> renderPixels(const scene::Scene& s) {
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  RenderControl control;
  control.threads = 1;
  const RenderResult r = renderFrame(frame, control);
  std::vector<glm::vec4> out;
  for (int y = 0; y < s.output.height; ++y)
    for (int x = 0; x < s.output.width; ++x) out.push_back(r.film->at(x, y).rgba);
  return out;
}

// The filters' colour, jitter and opacity reach the image: the tracer reads the glyph set's
// packed colour, not a colour mapping of its own.
TEST(Pipeline, ColourByJitterAndVisibilityOpacityReachThePixels) {
  scene::Scene s = basinScene();
  s.output.samples = 1;
  s.lighting.ao.samples = 0;
  const std::vector<glm::vec4> plain = renderPixels(s);
  scene::Scene byX = s;
  byX.glyphs.colorBy = "x";
  EXPECT_NE(renderPixels(byX), plain) << "color_by changed nothing";
  scene::Scene jitter = s;
  jitter.glyphs.colorJitter.amount = 0.5;
  const std::vector<glm::vec4> jittered = renderPixels(jitter);
  EXPECT_NE(jittered, plain) << "color_jitter changed nothing";
  EXPECT_EQ(renderPixels(jitter), jittered) << "color jitter is not reproducible";
  scene::Scene faded = s;
  faded.glyphs.scale = scene::ScaleMapping::Bezier;
  faded.glyphs.bezier.points = {{0.0, 0.2}, {1.0, 0.6}};
  faded.glyphs.visibilityTo = scene::VisibilityTarget::Opacity;
  faded.output.transparent = true;
  const std::vector<glm::vec4> seeThrough = renderPixels(faded);
  float maxAlpha = 0.0f;
  for (const glm::vec4& p : seeThrough) maxAlpha = std::max(maxAlpha, p.a);
  EXPECT_GT(maxAlpha, 0.0f);
  EXPECT_LT(maxAlpha, 1.0f) << "opacity from the Bézier visibility did not reach the image";
}

}  // namespace
}  // namespace gt::tracer
