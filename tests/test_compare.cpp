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
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.h"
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

  // The figure: five panels and a colorbar strip beside them, a label row above.
  const ComparisonFigure figure = comparisonFigure(r, m);
  ASSERT_TRUE(figure.film);
  EXPECT_GT(figure.film->width(), 5 * 80);
  EXPECT_GT(figure.film->height(), 64);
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

}  // namespace
}  // namespace gt::tools
