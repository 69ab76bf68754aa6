// SSAO against true AO (tools/occlusion_compare.h, preview/ssao_pass.h): the tracer's AO term
// against the closed form of a sphere beside a sphere, the metrics of the comparison, what each
// SSAO method does to a crowd and to a lone glyph, SSAO off, and `glyphtrace compare` itself.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "annotate/report_page.h"
#include "cli_support.h"
#include "materials/colormap.h"
#include "preview/gl_context.h"
#include "preview/preview_renderer.h"
#include "tools/occlusion_compare.h"
#include "tracer/camera.h"
#include "tracer/pipeline.h"

namespace gt::tools {
using namespace gt::preview;
namespace {

namespace fs = std::filesystem;

// One GL context for the whole suite.
HeadlessContext& gl() {
  static HeadlessContext context;
  return context;
}

// A frame built by hand: diffuse spheres, the camera given, every default resolved.
frame::PreparedFrame spheres(const std::vector<glm::vec4>& centreAndRadius, const glm::dvec3& eye,
                             const glm::dvec3& lookAt, int width, int height) {
  frame::PreparedFrame f;
  scene::Scene& s = f.resolved;
  s.glyphs.shape = scene::GlyphShape::Sphere;
  s.glyphs.texture = scene::Texture::Diffuse;
  s.glyphs.size = 1.0;
  s.glyphs.magnitudeMax = 1.0;
  s.camera.position = eye;
  s.camera.lookAt = lookAt;
  s.camera.fov = 30.0;
  s.output.width = width;
  s.output.height = height;
  s.output.samples = 16;
  s.output.filter = scene::PixelFilter::Box;
  s.output.filterRadius = 0.5;
  s.lighting.ao.samples = 16;
  s.lighting.ao.distance = 4.0;
  for (const glm::vec4& c : centreAndRadius)
    f.glyphs.push(glm::vec3(c), glm::vec3(0, 0, 1), 1.0f, c.w);
  return f;
}

// ------------------------------------------------------------------------------ true AO

// A receiver sphere (radius 2) with an occluder (radius 0.9) above it: a point p on the
// receiver, normal n, sees the occluder's centre c at d = |c − p|, θ = ∠(n, c − p), and while
// the occluder is wholly above p's horizon its cosine-weighted occlusion is (R/d)² cos θ
// (tests/test_ao.cpp). The tracer's AO AOV must be 1 minus that, pixel by pixel.
TEST(TrueAo, SphereBesideSphereMatchesTheClosedForm) {
  gl();
  const glm::vec3 receiver(0.0f), occluder(0.0f, 0.0f, 3.4f);
  const float receiverRadius = 2.0f, occluderRadius = 0.9f;
  frame::PreparedFrame frame =
      spheres({glm::vec4(receiver, receiverRadius), glm::vec4(occluder, occluderRadius)},
              {7.0, -7.0, 5.5}, {0.0, 0.0, 1.0}, 128, 128);
  frame.resolved.lighting.ao.samples = 32;
  frame.resolved.lighting.ao.distance = 100.0;  // beyond the occluder: the whole form factor
  const tracer::RenderResult traced = tracer::renderFrame(frame, {});
  const tracer::Camera camera(frame.resolved.camera, 128, 128);

  int used = 0;
  double sumError = 0.0, sumAbs = 0.0, largestOcclusion = 0.0;
  for (int y = 1; y < 127; ++y) {
    for (int x = 1; x < 127; ++x) {
      // Interior pixels of the receiver: all 9 of the block on it, so the box filter never
      // mixes in the occluder or the background.
      bool interior = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) interior &= traced.film->at(x + dx, y + dy).id == 0u;
      if (!interior) continue;
      const geometry::Ray ray = camera.generateRay({x + 0.5f, y + 0.5f});
      const glm::vec3 oc = ray.origin - receiver;
      const float b = glm::dot(oc, ray.direction);
      const float disc = b * b - (glm::dot(oc, oc) - receiverRadius * receiverRadius);
      ASSERT_GT(disc, 0.0f);
      const glm::vec3 p = ray.origin + (-b - std::sqrt(disc)) * ray.direction;
      const glm::vec3 n = glm::normalize(p - receiver);
      const glm::vec3 toOccluder = occluder - p;
      const float d = glm::length(toOccluder);
      const float cosTheta = glm::dot(n, toOccluder) / d;
      const float theta = std::acos(std::clamp(cosTheta, -1.0f, 1.0f));
      if (theta + std::asin(occluderRadius / d) > std::numbers::pi_v<float> / 2 - 0.05f)
        continue;  // the occluder dips below the horizon: no closed form
      const double occlusion = (occluderRadius / d) * (occluderRadius / d) * cosTheta;
      const double error = traced.film->at(x, y).ao - (1.0 - occlusion);
      sumError += error;
      sumAbs += std::abs(error);
      largestOcclusion = std::max(largestOcclusion, occlusion);
      ++used;
    }
  }
  ASSERT_GT(used, 300) << "too few receiver pixels see the whole occluder";
  EXPECT_GT(largestOcclusion, 0.08) << "the occluder must matter for the test to mean anything";
  // 16 camera samples × 32 Sobol' AO rays per pixel: a few 1e-3 of noise per pixel (here: mean
  // error 2e-4, mean |error| 3.5e-3 over ~500 pixels).
  EXPECT_LT(std::abs(sumError / used), 0.002) << "biased against the form factor";
  EXPECT_LT(sumAbs / used, 0.01);
}

TEST(CompareOcclusion, MetricsHaveEveryFieldAndBinTheErrorByDepth) {
  gl();
  frame::PreparedFrame frame =
      spheres({glm::vec4(0, 0, 0, 2.0f), glm::vec4(0, 0, 3.4f, 0.9f), glm::vec4(3, 2, 0, 1.2f)},
              {9.0, -9.0, 7.0}, {0.0, 0.0, 1.0}, 80, 64);
  const OcclusionRenders r = renderOcclusionPair(frame, 2, {});
  EXPECT_EQ(r.method, "hemisphere");
  const OcclusionMetrics m = compareOcclusion(r, 8);
  EXPECT_EQ(m.method, "hemisphere");
  EXPECT_EQ(m.width, 80);
  EXPECT_EQ(m.height, 64);
  EXPECT_GT(m.pixels, 500u);
  EXPECT_LT(m.pixels, 80u * 64u);
  for (const double v : {m.rmse, m.meanSignedError, m.ssim, m.correlation, m.meanSsao, m.meanTrue,
                         m.nearDepth, m.farDepth, m.previewSeconds, m.traceSeconds})
    EXPECT_TRUE(std::isfinite(v));
  EXPECT_GT(m.rmse, 0.0);
  EXPECT_LT(m.rmse, 0.5);
  EXPECT_LE(std::abs(m.meanSignedError), m.rmse);
  EXPECT_NEAR(m.meanSsao - m.meanTrue, m.meanSignedError, 1e-6);
  EXPECT_LT(m.meanTrue, 1.0) << "the spheres occlude each other";
  EXPECT_GT(m.correlation, 0.0) << "SSAO darkens where the tracer does";
  EXPECT_LT(m.nearDepth, m.farDepth);
  ASSERT_EQ(m.bins.size(), 8u);
  std::size_t total = 0;
  for (std::size_t b = 0; b < m.bins.size(); ++b) {
    const DepthBin& bin = m.bins[b];
    total += bin.count;
    EXPECT_LT(bin.nearDepth, bin.farDepth);
    if (b > 0) {
      EXPECT_DOUBLE_EQ(bin.nearDepth, m.bins[b - 1].farDepth);
    }
    if (bin.count == 0) continue;
    EXPECT_TRUE(std::isfinite(bin.meanSignedError)) << "bin " << b;
    EXPECT_TRUE(std::isfinite(bin.rmse)) << "bin " << b;
    EXPECT_LE(std::abs(bin.meanSignedError), bin.rmse + 1e-12);
  }
  EXPECT_EQ(total, m.pixels);
  EXPECT_DOUBLE_EQ(m.bins.front().nearDepth, m.nearDepth);
  EXPECT_NEAR(m.bins.back().farDepth, m.farDepth, 1e-9 * m.farDepth);

  // The figure: the report page of 80 x 64 panels, the panels at their cells unchanged.
  const ComparisonFigure figure = comparisonFigure(r, m);
  ASSERT_TRUE(figure.film);
  const annotate::ReportLayout layout = annotate::reportLayout(80, 64);
  EXPECT_EQ(figure.film->width(), layout.width);
  EXPECT_EQ(figure.film->height(), layout.height);
  const annotate::PixelRect& ssaoCell = layout.panels[3];
  for (int y = 0; y < 64; y += 7)
    for (int x = 0; x < 80; x += 5)
      EXPECT_EQ(figure.film->at(ssaoCell.x0 + x, ssaoCell.y0 + y).rgba,
                figure.page.panels[3].rgba[static_cast<std::size_t>(y) * 80 + x]);
  ASSERT_EQ(figure.page.plot.series.size(), 2u);
  for (std::size_t b = 0; b < m.bins.size(); ++b) {
    EXPECT_EQ(figure.page.plot.series[0].x[b], binCentre(m.bins[b]));
    EXPECT_EQ(figure.page.plot.series[1].x[b], binCentre(m.bins[b]));
  }
  // The JSON holds the metrics exactly (doubles round-trip), in the order of the struct.
  const nlohmann::ordered_json json = nlohmann::ordered_json::parse(toJson(m));
  EXPECT_EQ(json.begin().key(), "scene");
  EXPECT_EQ(json.at("rmse").get<double>(), m.rmse);
  EXPECT_EQ(json.at("mean_signed_error").get<double>(), m.meanSignedError);
  EXPECT_EQ(json.at("ssim").get<double>(), m.ssim);
  EXPECT_EQ(json.at("correlation").get<double>(), m.correlation);
  EXPECT_EQ(json.at("pixels").get<std::size_t>(), m.pixels);
  ASSERT_EQ(json.at("depth_bins").size(), m.bins.size());
  for (std::size_t b = 0; b < m.bins.size(); ++b) {
    EXPECT_EQ(json.at("depth_bins")[b].at("count").get<std::size_t>(), m.bins[b].count);
    EXPECT_EQ(json.at("depth_bins")[b].at("near").get<double>(), m.bins[b].nearDepth);
  }
}

TEST(OcclusionMetricsJson, EmptyBinsAreNullAndTextIsEscaped) {
  OcclusionMetrics m;
  m.scene = "dir/\"odd\"\\name\t\x01.toml";
  m.method = "off";
  m.bins.resize(2);
  m.bins[0].count = 3;
  m.bins[0].rmse = 0.25;
  m.bins[1].meanSignedError = m.bins[1].rmse = std::numeric_limits<double>::quiet_NaN();
  m.ssim = std::numeric_limits<double>::infinity();
  const nlohmann::json json = nlohmann::json::parse(toJson(m));
  EXPECT_EQ(json.at("scene"), m.scene);
  EXPECT_TRUE(json.at("ssim").is_null());
  EXPECT_EQ(json.at("depth_bins")[0].at("rmse"), 0.25);
  EXPECT_TRUE(json.at("depth_bins")[1].at("rmse").is_null());
  EXPECT_TRUE(json.at("depth_bins")[1].at("mean_signed_error").is_null());
  // A scene path that is not UTF-8 is written with a replacement character, not refused.
  m.scene = "caf\xE9.toml";
  EXPECT_EQ(nlohmann::json::parse(toJson(m)).at("scene"), "caf\xEF\xBF\xBD.toml");
}

// ------------------------------------------------------------------------------ SSAO

// A packed 4 × 4 × 4 block of spheres on the left, one sphere alone on the right.
frame::PreparedFrame crowdAndLoner() {
  std::vector<glm::vec4> glyphs;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        glyphs.emplace_back(-7.0f + 2.2f * i, -3.3f + 2.2f * j, -3.3f + 2.2f * k, 1.0f);
  glyphs.emplace_back(8.0f, 0.0f, 0.0f, 1.0f);
  glyphs.back().w = 1.5f;
  return spheres(glyphs, {0.0, -34.0, 10.0}, {0.0, 0.0, 0.0}, 160, 96);
}

struct Regions {
  double crowd = 0.0, loner = 0.0, lonerMin = 1.0;
  int crowdPixels = 0, lonerPixels = 0;
};

// Mean visibility over the crowd's pixels (left of the gap) and the loner's (right of it).
Regions regionsOf(const PreviewImage& image) {
  Regions r;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * image.width + x;
      if (!std::isfinite(image.depth[i])) continue;
      if (x < image.width * 5 / 8) {
        r.crowd += image.visibility[i];
        ++r.crowdPixels;
      } else {
        r.loner += image.visibility[i];
        r.lonerMin = std::min(r.lonerMin, static_cast<double>(image.visibility[i]));
        ++r.lonerPixels;
      }
    }
  }
  r.crowd /= std::max(r.crowdPixels, 1);
  r.loner /= std::max(r.lonerPixels, 1);
  return r;
}

PreviewImage previewOf(const frame::PreparedFrame& frame) {
  gl();
  PreviewRenderer renderer;
  renderer.setFrame(frame);
  renderer.render(frame.resolved, frame.resolved.output.width, frame.resolved.output.height, 2);
  return renderer.read();
}

TEST(Ssao, EachMethodDarkensTheCrowdAndLeavesTheLonerOpen) {
  for (const auto method : {scene::SsaoMethod::Thesis, scene::SsaoMethod::Hemisphere}) {
    frame::PreparedFrame frame = crowdAndLoner();
    frame.resolved.preview.ssao.method = method;
    const PreviewImage image = previewOf(frame);
    const Regions r = regionsOf(image);
    const char* name = method == scene::SsaoMethod::Thesis ? "thesis" : "hemisphere";
    ASSERT_GT(r.crowdPixels, 1000) << name;
    ASSERT_GT(r.lonerPixels, 100) << name;
    // (thesis: 0.886 and 1; hemisphere: 0.800 and 1.)
    EXPECT_LT(r.crowd, 0.92) << name << ": the crowd's glyphs occlude each other";
    EXPECT_GT(r.loner, 0.98) << name << ": a lone glyph on the background is open";
    EXPECT_GT(r.lonerMin, 0.9) << name;
    for (const float v : image.visibility) {
      EXPECT_GE(v, 0.0f);
      EXPECT_LE(v, 1.0f);
    }
    // Deterministic: no time-based noise, so the same frame twice is the same frame.
    EXPECT_EQ(previewOf(frame).visibility, image.visibility) << name;
  }
}

TEST(Ssao, OffMeansVisibilityExactlyOne) {
  frame::PreparedFrame frame = crowdAndLoner();
  frame.resolved.preview.ssao.enabled = false;
  const PreviewImage off = previewOf(frame);
  frame.resolved.preview.ssao.enabled = true;
  frame.resolved.lighting.ao.samples = 0;  // AO off in the tracer turns SSAO off too
  const PreviewImage noAo = previewOf(frame);
  int covered = 0;
  for (std::size_t i = 0; i < off.visibility.size(); ++i) {
    ASSERT_EQ(off.visibility[i], 1.0f) << i;
    ASSERT_EQ(noAo.visibility[i], 1.0f) << i;
    covered += std::isfinite(off.depth[i]) ? 1 : 0;
  }
  EXPECT_GT(covered, 1000);
}

TEST(Ssao, ThesisFarPlaneBeforeTheNearOneIsAnError) {
  frame::PreparedFrame frame = crowdAndLoner();
  frame.resolved.preview.ssao.method = scene::SsaoMethod::Thesis;
  frame.resolved.preview.ssao.nearPlane = 1e6;  // beyond the view's own far plane
  try {
    previewOf(frame);
    FAIL() << "accepted near beyond far";
  } catch (const GlError& e) {
    EXPECT_NE(std::string(e.what()).find("preview.ssao"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("allowed: near < far"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------------------ the CLI

using gt::test::glyphtrace;
using gt::test::quote;
using gt::test::RunResult;
using TempDir = gt::test::TempDir;

TEST(CompareCli, WritesTheFigureAndJsonWithEveryField) {
  TempDir dir;
  const fs::path figure = dir / "report.png", json = dir / "metrics.json";
  const RunResult r =
      glyphtrace("compare " + quote(std::string(GT_EXAMPLES_DIR) + "/quake.toml") + " -o " +
                 quote(figure.string()) + " --json " + quote(json.string()) +
                 " --width 96 --height 64 --set output.samples=4 --set preview.ssao.method=thesis");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("rmse"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(figure));
  ASSERT_TRUE(fs::exists(json));
  std::ifstream in(json);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json doc = nlohmann::json::parse(text.str());  // throws if it does not parse
  ASSERT_TRUE(doc.is_object());
  for (const char* key :
       {"scene", "method", "width", "height", "pixels", "rmse", "mean_signed_error", "ssim",
        "correlation", "mean_ssao_visibility", "mean_true_visibility", "near_depth", "far_depth",
        "preview_seconds", "trace_seconds", "depth_bins"})
    EXPECT_TRUE(doc.contains(key)) << key;
  EXPECT_EQ(doc.at("method"), "thesis");
  EXPECT_EQ(doc.at("width"), 96);
  EXPECT_EQ(doc.at("height"), 64);
  for (const char* key : {"rmse", "mean_signed_error", "ssim", "correlation"})
    EXPECT_TRUE(doc.at(key).is_number()) << key;
  EXPECT_GT(doc.at("pixels").get<double>(), 100.0);
  const nlohmann::json& bins = doc.at("depth_bins");
  ASSERT_TRUE(bins.is_array());
  ASSERT_EQ(bins.size(), 8u);
  std::uint64_t counted = 0;
  for (const nlohmann::json& bin : bins) {
    for (const char* key : {"near", "far", "count", "mean_signed_error", "rmse"})
      EXPECT_TRUE(bin.contains(key)) << key;
    counted += bin.at("count").get<std::uint64_t>();
    if (bin.at("count").get<std::uint64_t>() > 0) {
      EXPECT_TRUE(bin.at("rmse").is_number());
    }
  }
  EXPECT_EQ(counted, doc.at("pixels").get<std::uint64_t>());
}

TEST(CompareCli, ErrorsAreNamedAndExitOne) {
  TempDir dir;
  const std::string scene = quote(std::string(GT_EXAMPLES_DIR) + "/quake.toml");
  const std::string out = " -o " + quote((dir / "r.png").string());
  RunResult r = glyphtrace("compare " + scene + out + " --set lighting.ao.samples=0");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("glyphtrace: error: compare: lighting.ao.samples = 0"), std::string::npos)
      << r.err;
  r = glyphtrace("compare " + scene + out + " --set preview.ssao.method=luft");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("preview.ssao.method"), std::string::npos) << r.err;
  r = glyphtrace("compare " + scene + " -o " + quote((dir / "r.jpg").string()));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("unsupported image extension"), std::string::npos) << r.err;
  r = glyphtrace("compare " + scene + out + " --json " + quote((dir / "no/such/m.json").string()));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "r.png")) << "nothing written before the checks pass";
}

// ------------------------------------------------------------------------------ the report page

// The page's size as annotate/report_page.h and docs/preview.md give it, spelled out again here.
TEST(ReportPage, LayoutIsTheDocumentedGrid) {
  EXPECT_EQ(annotate::reportLayout(640, 360).width, 2118);
  EXPECT_EQ(annotate::reportLayout(640, 360).height, 936);
  EXPECT_EQ(annotate::reportLayout(96, 64).width, 600);
  EXPECT_EQ(annotate::reportLayout(96, 64).height, 400);
  for (const auto& [w, h] :
       {std::pair{1, 1}, {96, 64}, {480, 270}, {640, 360}, {1920, 1080}, {300, 900}, {2000, 50}}) {
    const annotate::ReportLayout L = annotate::reportLayout(w, h);
    const int u = std::max(12, static_cast<int>(std::lround(h / 20.0)));
    EXPECT_EQ(L.unit, u) << w << " x " << h;
    EXPECT_EQ(L.width, 2 * u + 2 * w + std::max(w + 7 * u, 30 * u) + 2 * u) << w << " x " << h;
    EXPECT_EQ(L.height, 2 * u + 5 * u + (2 * u + h) + u + (2 * u + std::max(h, 16 * u)))
        << w << " x " << h;
    // A 2 x 3 grid: rows share their tops, columns their lefts; nothing overlaps.
    for (int p = 0; p < 5; ++p) {
      EXPECT_EQ(L.panels[p].width(), w);
      EXPECT_EQ(L.panels[p].height(), h);
      EXPECT_EQ(L.panels[p].y0, L.panels[p < 3 ? 0 : 3].y0);
    }
    EXPECT_EQ(L.panels[3].x0, L.panels[0].x0);
    EXPECT_EQ(L.panels[4].x0, L.panels[1].x0);
    EXPECT_EQ(L.plot.x0, L.panels[2].x0);
    EXPECT_EQ(L.plot.y0, L.panels[3].y0);
    EXPECT_GT(L.panels[1].x0, L.panels[0].x1);
    EXPECT_GT(L.panels[2].x0, L.panels[1].x1);
    EXPECT_GT(L.panels[3].y0, L.panels[0].y1 + 2 * u - 1) << "a caption band between rows";
    EXPECT_EQ(L.gutter.x0, L.panels[2].x1);
    EXPECT_LE(L.plot.x1, L.width - u);
    EXPECT_LE(L.plot.y1, L.height - u);
  }
  EXPECT_THROW(annotate::reportLayout(0, 10), std::invalid_argument);
}

annotate::ReportPage smallPage() {
  annotate::ReportPage page;
  page.panelWidth = 40;
  page.panelHeight = 30;
  page.title = "a page";
  page.headline = {"RMSE 0.1", "time"};
  for (int p = 0; p < 5; ++p) {
    page.panels[p].caption = "panel " + std::to_string(p);
    for (int i = 0; i < 40 * 30; ++i)  // values no 8-bit sRGB code gives exactly
      page.panels[p].rgba.push_back({0.0123f * p + i * 1e-5f, 0.5f, 0.25f, 1.0f});
  }
  page.colormap = &materials::Colormap::byName("coolwarm");
  page.colorLo = -0.2;
  page.colorHi = 0.2;
  page.plot.series = {{"a", kSignedErrorColor, {1, 2, 3}, {0.1, -0.05, 0.02}},
                      {"b", kRmseColor, {1, 2, 3}, {0.2, std::nan(""), 0.1}}};
  return page;
}

TEST(ReportPage, PanelsKeepTheirPrecisionAndVectorPagesRepeatInOneProcess) {
  const annotate::ReportPage page = smallPage();
  const annotate::ReportRaster raster = annotate::rasterizeReport(page);
  ASSERT_EQ(raster.rgba.size(),
            static_cast<std::size_t>(raster.layout.width) * raster.layout.height);
  for (int p = 0; p < 5; ++p) {
    const annotate::PixelRect& r = raster.layout.panels[p];
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x)
        ASSERT_EQ(raster.rgba[static_cast<std::size_t>(r.y0 + y) * raster.layout.width + r.x0 + x],
                  page.panels[p].rgba[static_cast<std::size_t>(y) * 40 + x])
            << "panel " << p << " at " << x << ", " << y;
  }
  // Ink outside the panels: the captions and the plot are drawn.
  int dark = 0;
  for (const glm::vec4& c : raster.rgba) dark += c.g < 0.2f ? 1 : 0;
  EXPECT_GT(dark, 200);
  // Cairo's process-wide ids are renumbered; the PDF's date is fixed.
  EXPECT_EQ(annotate::reportSvg(page), annotate::reportSvg(page));
  EXPECT_EQ(annotate::reportPdf(page), annotate::reportPdf(page));
  EXPECT_EQ(annotate::reportPdf(page).rfind("%PDF-", 0), 0u);

  annotate::ReportPage bad = page;
  bad.panels[1].rgba.pop_back();
  EXPECT_THROW(annotate::rasterizeReport(bad), std::invalid_argument);
  bad = page;
  bad.plot.series[0].y.pop_back();
  EXPECT_THROW(annotate::reportSvg(bad), std::invalid_argument);
  bad = page;
  bad.headline.push_back("three");
  EXPECT_THROW(annotate::reportPdf(bad), std::invalid_argument);
}

// What the report's SVG draws and the PDF's text says, read by Python: every <path> (its stroke
// and fill as 8-bit sRGB, its subpaths' points; whether a transform applies), and every word
// pdftotext -bbox finds (its box in PDF points).
const char* const kReadReport = R"py(
import json, re, sys, xml.etree.ElementTree as ET
svg = '{http://www.w3.org/2000/svg}'
root = ET.parse(sys.argv[1]).getroot()
def rgb(style, key):
    m = re.search(key + r':rgb\(([-\d.]+)%,([-\d.]+)%,([-\d.]+)%\)', style or '')
    return None if m is None else [round(float(v) * 2.55) for v in m.groups()]
paths = []
def walk(e, transformed):
    transformed = transformed or e.get('transform') is not None
    if e.tag == svg + 'path':
        subs = []
        for cmd, args in re.findall(r'([MLCZ])([^MLCZ]*)', e.get('d')):
            nums = [float(v) for v in args.split()]
            if cmd == 'M':
                subs.append([nums])
            elif cmd == 'L':
                subs[-1].append(nums)
            elif cmd == 'C':
                subs[-1].append(nums[4:6])
        paths.append({'stroke': rgb(e.get('style'), 'stroke'), 'fill': rgb(e.get('style'), 'fill'),
                      'transformed': transformed, 'subpaths': subs})
    for c in e:
        walk(c, transformed)
walk(root, False)
words = []
for m in re.finditer(r'<word xMin="([-\d.]+)" yMin="([-\d.]+)" xMax="([-\d.]+)" yMax="([-\d.]+)">([^<]*)</word>',
                     open(sys.argv[2], encoding='utf-8').read()):
    words.append({'box': [float(v) for v in m.groups()[:4]], 'text': m.group(5)})
print(json.dumps({'paths': paths, 'words': words}))
)py";

struct Point {
  double x = 0.0, y = 0.0;
};

// One axis read back: tick positions (SVG px) and their labels' values, and the linear map
// between them, fitted by least squares.
struct ReadAxis {
  std::vector<double> positions, values;
  double slope = 0.0, offset = 0.0, residual = 0.0;  // value = offset + slope * position
  double at(double position) const { return offset + slope * position; }
};

ReadAxis fit(std::vector<double> positions, std::vector<double> values) {
  ReadAxis a;
  a.positions = positions;
  a.values = values;
  const auto n = static_cast<double>(positions.size());
  double sp = 0, sv = 0, spp = 0, spv = 0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    sp += positions[i];
    sv += values[i];
    spp += positions[i] * positions[i];
    spv += positions[i] * values[i];
  }
  a.slope = (n * spv - sp * sv) / (n * spp - sp * sp);
  a.offset = (sv - a.slope * sp) / n;
  for (std::size_t i = 0; i < positions.size(); ++i)
    a.residual = std::max(a.residual, std::abs(a.at(positions[i]) - values[i]));
  return a;
}

// A tick label's value: pdftotext gives U+2212 for the minus sign.
std::optional<double> labelValue(const std::string& word) {
  std::string text;
  for (std::size_t i = 0; i < word.size(); ++i) {
    if (word.compare(i, 3, "\xE2\x88\x92") == 0) {
      text += '-';
      i += 2;
    } else {
      text += word[i];
    }
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') return std::nullopt;
  return v;
}

std::array<int, 3> srgb8(const glm::vec3& c) {
  return {static_cast<int>(std::lround(c.r * 255)), static_cast<int>(std::lround(c.g * 255)),
          static_cast<int>(std::lround(c.b * 255))};
}

// The plot's points sit at the JSON's values: each series' polyline, mapped back through the
// axes that the SVG's tick marks and the PDF's tick labels define, is the depth bins' centres
// and errors, to within a pixel's worth of each axis. Also the page's size in each format, the
// headline numbers as text in the PDF, and the same bytes from two runs.
TEST(CompareCli, TheReportPageInEveryFormat) {
  TempDir dir;
  const std::string scene = quote(std::string(GT_EXAMPLES_DIR) + "/quake.toml");
  const std::string args = " --width 160 --height 96 --set output.samples=4 --quiet";
  const auto files = [&](const std::string& stem) {
    std::string o;
    for (const char* ext : {".png", ".pdf", ".svg"})
      o += " -o " + quote((dir / (stem + ext)).string());
    return o;
  };
  RunResult r = glyphtrace("compare " + scene + files("report") + " --json " +
                           quote((dir / "m.json").string()) + " --no-times" + args);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json json = nlohmann::json::parse(gt::test::readFile(dir / "m.json"));
  const annotate::ReportLayout layout = annotate::reportLayout(160, 96);

  // The PNG: the documented grid's size.
  const gt::test::RunResult identify =
      gt::test::run("identify -format '%w %h' " + quote((dir / "report.png").string()));
  ASSERT_EQ(identify.code, 0) << identify.err;
  EXPECT_EQ(identify.err, std::to_string(layout.width) + " " + std::to_string(layout.height));

  // The PDF: valid (pdfinfo parses it), the page 0.75 pt per pixel, the headline as text.
  RunResult info = gt::test::run("pdfinfo " + quote((dir / "report.pdf").string()));
  ASSERT_EQ(info.code, 0) << info.err;
  // pdfinfo aligns its values with spaces: one space is enough to compare.
  for (std::size_t i; (i = info.err.find("  ")) != std::string::npos;) info.err.erase(i, 1);
  char size[128];
  std::snprintf(size, sizeof size, "Page size: %g x %g pts", 0.75 * layout.width,
                0.75 * layout.height);
  EXPECT_NE(info.err.find(size), std::string::npos) << size << "\n" << info.err;
  EXPECT_NE(info.err.find("Pages: 1\n"), std::string::npos) << info.err;
  const RunResult text = gt::test::run("pdftotext " + quote((dir / "report.pdf").string()) + " -");
  ASSERT_EQ(text.code, 0) << text.err;
  char headline[256];
  std::snprintf(headline, sizeof headline, "RMSE %.4f", json.at("rmse").get<double>());
  EXPECT_NE(text.err.find(headline), std::string::npos) << headline << "\n" << text.err;
  std::snprintf(headline, sizeof headline, "SSIM %.4f", json.at("ssim").get<double>());
  EXPECT_NE(text.err.find(headline), std::string::npos) << headline << "\n" << text.err;
  std::snprintf(headline, sizeof headline, "correlation %.4f",
                json.at("correlation").get<double>());
  EXPECT_NE(text.err.find(headline), std::string::npos) << headline << "\n" << text.err;
  for (const char* label : {"preview (SSAO: hemisphere)", "tracer (true AO)", "SSAO visibility",
                            "true AO visibility", "depth along the view axis", "visibility error"})
    EXPECT_NE(text.err.find(label), std::string::npos) << label << "\n" << text.err;
  EXPECT_EQ(text.err.find("time:"), std::string::npos) << "--no-times leaves the seconds out";

  // The SVG's drawing and the PDF's words.
  const RunResult bbox = gt::test::run("pdftotext -bbox " + quote((dir / "report.pdf").string()) +
                                       " " + quote((dir / "words.html").string()));
  ASSERT_EQ(bbox.code, 0) << bbox.err;
  gt::test::writeFile(dir / "read_report.py", kReadReport);
  const RunResult read = gt::test::run(
      "/usr/bin/python3 " + quote((dir / "read_report.py").string()) + " " +
      quote((dir / "report.svg").string()) + " " + quote((dir / "words.html").string()));
  ASSERT_EQ(read.code, 0) << read.err;
  const nlohmann::json drawn = nlohmann::json::parse(read.err);

  // Tick marks: a path of two-point segments, all horizontal (y) or all vertical (x).
  std::vector<double> yTicks, xTicks;
  double yTickLeft = 0.0, xTickBottom = 0.0;
  for (const nlohmann::json& path : drawn.at("paths")) {
    const nlohmann::json& subs = path.at("subpaths");
    if (subs.size() < 2 || path.at("stroke").is_null()) continue;
    bool horizontal = true, vertical = true;
    for (const nlohmann::json& sp : subs) {
      if (sp.size() != 2)
        horizontal = vertical = false;
      else {
        horizontal &= sp[0][1] == sp[1][1];
        vertical &= sp[0][0] == sp[1][0];
      }
    }
    if (horizontal == vertical) continue;
    ASSERT_FALSE(path.at("transformed").get<bool>());
    for (const nlohmann::json& sp : subs) {
      if (horizontal) {
        yTicks.push_back(sp[0][1].get<double>());
        yTickLeft = std::min(sp[0][0].get<double>(), sp[1][0].get<double>());
      } else {
        xTicks.push_back(sp[0][0].get<double>());
        xTickBottom = std::max(sp[0][1].get<double>(), sp[1][1].get<double>());
      }
    }
  }
  ASSERT_GE(yTicks.size(), 3u);
  ASSERT_GE(xTicks.size(), 3u);

  // Each tick's label: the number the PDF shows nearest to the tick's outer end (the label's
  // right edge beside a y tick, its top under an x tick), within half the ticks' spacing.
  const auto labelsOf = [&](const std::vector<double>& ticks, bool yAxis) {
    std::vector<double> values;
    const double spacing = std::abs(ticks[1] - ticks[0]);
    for (const double t : ticks) {
      double best = spacing / 2;
      std::optional<double> value;
      for (const nlohmann::json& word : drawn.at("words")) {
        const std::optional<double> v = labelValue(word.at("text").get<std::string>());
        if (!v) continue;
        const auto b = word.at("box").get<std::vector<double>>();  // points
        const double x0 = b[0] / 0.75, y0 = b[1] / 0.75, x1 = b[2] / 0.75, y1 = b[3] / 0.75;
        const double d = yAxis ? std::hypot(x1 - yTickLeft, 0.5 * (y0 + y1) - t)
                               : std::hypot(0.5 * (x0 + x1) - t, y0 - xTickBottom);
        if (d < best) {
          best = d;
          value = v;
        }
      }
      EXPECT_TRUE(value.has_value()) << (yAxis ? "y" : "x") << " tick at " << t << " has no label";
      values.push_back(value.value_or(std::nan("")));
    }
    return values;
  };
  const ReadAxis yAxis = fit(yTicks, labelsOf(yTicks, true));
  const ReadAxis xAxis = fit(xTicks, labelsOf(xTicks, false));
  // The labels are evenly spaced values at evenly spaced ticks: the map is linear (to Cairo's
  // SVG precision, 1/256 px).
  EXPECT_LT(yAxis.residual, 0.01 * std::abs(yAxis.slope)) << "y labels off their ticks";
  EXPECT_LT(xAxis.residual, 0.01 * std::abs(xAxis.slope)) << "x labels off their ticks";
  EXPECT_LT(yAxis.slope, 0.0) << "y grows upward";
  EXPECT_GT(xAxis.slope, 0.0);

  // Each series: the longest path in its colour with no fill (the legend's sample is 2 points).
  const auto seriesPoints = [&](const glm::vec3& color) {
    std::vector<Point> best;
    for (const nlohmann::json& path : drawn.at("paths")) {
      if (path.at("stroke").is_null() || !path.at("fill").is_null()) continue;
      if (path.at("stroke").get<std::array<int, 3>>() != srgb8(color)) continue;
      std::vector<Point> points;
      for (const nlohmann::json& sp : path.at("subpaths"))
        for (const nlohmann::json& p : sp)
          points.push_back({p[0].get<double>(), p[1].get<double>()});
      if (points.size() > best.size()) {
        EXPECT_FALSE(path.at("transformed").get<bool>());
        best = points;
      }
    }
    return best;
  };
  const nlohmann::json& bins = json.at("depth_bins");
  for (const auto& [key, color] :
       {std::pair{"mean_signed_error", kSignedErrorColor}, std::pair{"rmse", kRmseColor}}) {
    std::vector<Point> expected;
    for (const nlohmann::json& bin : bins)
      if (!bin.at(key).is_null())
        expected.push_back({0.5 * (bin.at("near").get<double>() + bin.at("far").get<double>()),
                            bin.at(key).get<double>()});
    ASSERT_GE(expected.size(), 4u) << "the scene must fill most bins for the test to mean much";
    const std::vector<Point> points = seriesPoints(color);
    ASSERT_EQ(points.size(), expected.size()) << key;
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_NEAR(xAxis.at(points[i].x), expected[i].x, std::abs(xAxis.slope)) << key << " " << i;
      EXPECT_NEAR(yAxis.at(points[i].y), expected[i].y, std::abs(yAxis.slope)) << key << " " << i;
    }
  }

  // Two runs, the same files (to the same paths: the PNG's metadata holds its own path).
  for (const char* ext : {".png", ".pdf", ".svg"})
    fs::rename(dir / (std::string("report") + ext), dir / (std::string("first") + ext));
  r = glyphtrace("compare " + scene + files("report") + " --no-times" + args);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* ext : {".png", ".pdf", ".svg"})
    EXPECT_EQ(gt::test::readFile(dir / (std::string("report") + ext)),
              gt::test::readFile(dir / (std::string("first") + ext)))
        << ext;

  // Without --no-times the seconds are on the page, as the JSON has them.
  r = glyphtrace("compare " + scene + " -o " + quote((dir / "timed.pdf").string()) + " --json " +
                 quote((dir / "timed.json").string()) + args);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json timed = nlohmann::json::parse(gt::test::readFile(dir / "timed.json"));
  const RunResult timedText =
      gt::test::run("pdftotext " + quote((dir / "timed.pdf").string()) + " -");
  std::snprintf(headline, sizeof headline, "preview (SSAO) %.3g s",
                timed.at("preview_seconds").get<double>());
  EXPECT_NE(timedText.err.find(headline), std::string::npos) << headline << "\n" << timedText.err;
  std::snprintf(headline, sizeof headline, "tracer (true AO) %.3g s",
                timed.at("trace_seconds").get<double>());
  EXPECT_NE(timedText.err.find(headline), std::string::npos) << headline << "\n" << timedText.err;
  EXPECT_FALSE(fs::exists(dir / "timed.png"));
}

TEST(CompareCli, ReportPathsAreCheckedBeforeRendering) {
  TempDir dir;
  const std::string scene = quote(std::string(GT_EXAMPLES_DIR) + "/quake.toml");
  RunResult r = glyphtrace("compare " + scene + " -o " + quote((dir / "r.png").string()) + " -o " +
                           quote((dir / "no/such/r.pdf").string()));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("no/such/r.pdf"), std::string::npos) << r.err;
  r = glyphtrace("compare " + scene + " -o " + quote((dir / "r.eps").string()));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(".pdf, .svg"), std::string::npos) << r.err;
  EXPECT_EQ(dir.fileCount(), 0u) << "nothing written before the checks pass";
}

}  // namespace
}  // namespace gt::tools
