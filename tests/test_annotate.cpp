// [annotate] (scene/label_text.h, annotate/overlay.h, tracer/annotations.h): label templates
// filled per frame; labels, scale bars and the orientation mark where the camera puts them,
// measured from their ink; and the PDF and SVG figures as poppler reads them back.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec2.hpp>

#include "annotate/colorbar.h"
#include "annotate/overlay.h"
#include "frame/prepared_frame.h"
#include "materials/colormap.h"
#include "scene/label_text.h"
#include "scene/scene_parser.h"
#include "scene/scene_schema.h"
#include "tracer/annotations.h"
#include "tracer/axis_labels.h"
#include "tracer/camera.h"
#include "tracer/image_output.h"
#include "tracer/pipeline.h"

namespace gt::tracer {
namespace {

namespace fs = std::filesystem;

// A small quake scene: 4³ points, an explicit camera, `extra` appended (its own tables).
std::string sceneText(const std::string& camera, const std::string& extra,
                      const std::string& output = "width = 200\nheight = 160\nsamples = 1\n") {
  return "[output]\n" + output +
         "[data]\nsource = \"quake\"\ndims = [4, 4, 4]\nspacing = [100.0, 100.0, 100.0]\n"
         "[lighting.ao]\nsamples = 0\n[camera]\n" +
         camera + "\n" + extra;
}
const std::string kOrthoDown =
    "projection = \"orthographic\"\nposition = [0, 0, 10]\nlook_at = [0, 0, 0]\nup = [0, 1, "
    "0]\nview_height = 10";

frame::PreparedFrame frameOf(const std::string& text) {
  return frame::prepareFrame(scene::parseScene(text, "annotate.toml"));
}

std::string expanded(const std::string& label, const std::string& extra = "") {
  const frame::PreparedFrame f = frameOf(sceneText(kOrthoDown, extra));
  const scene::LabelValues values(f.resolved, 0.25, 3.5, 7);
  return values.expand(scene::parseLabelTemplate(label));
}

// ---- Placeholders

TEST(LabelTemplate, FillsEachKindOfPlaceholder) {
  const frame::PreparedFrame f = frameOf(sceneText(kOrthoDown, ""));
  const double t = f.resolved.data.time;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f|%.3e|%.4g", t, t, t);
  EXPECT_EQ(expanded("{time:.2f}|{time:.3e}|{time:.4g}"), buf);
  EXPECT_EQ(expanded("{frame}"), "7");
  EXPECT_EQ(expanded("{magnitude_min:.2f} {magnitude_max:.1f}"), "0.25 3.5");
  EXPECT_EQ(expanded("{magnitude_max}"), "3.5");
  EXPECT_EQ(expanded("{{literal}} {camera.view_height}"), "{literal} 10");
  EXPECT_EQ(expanded("vs = {data.vs:.0f}"),
            "vs = " + std::to_string(static_cast<int>(std::lround(f.resolved.data.quake.vs))));
  EXPECT_EQ(expanded("{glyphs.shape}"), "ellipsoid");  // a string: no quotes
  EXPECT_EQ(expanded("{camera.look_at}"), "[0, 0, 0]");
  // The analytic quake has no timesteps; a file source's frame names its own.
  EXPECT_EQ(expanded("{timestep}"), "unset");
}

TEST(LabelTemplate, FollowsTheFrame) {
  scene::Scene s = scene::parseScene(sceneText(kOrthoDown, ""), "a.toml");
  s.data.time = 1.25;
  s.data.timestep = 12;
  const scene::LabelValues v(s, 0.0, 1.0, 3);
  EXPECT_EQ(v.expand(scene::parseLabelTemplate("t={time:.1f} k={timestep} f={frame}")),
            "t=1.2 k=12 f=3");  // 1.25 rounds to even in printf
}

// An unknown name fails when the file is read, at the string's position, naming the
// placeholder and the closest name.
TEST(LabelTemplate, UnknownPlaceholderIsASceneErrorWithPosition) {
  const std::string text = sceneText(kOrthoDown, "[[annotate.text]]\ntext = \"t = {tme:.2f}\"\n");
  try {
    scene::parseScene(text, "labels.toml");
    FAIL() << "accepted";
  } catch (const scene::SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("labels.toml:"), std::string::npos) << m;
    EXPECT_GT(e.where().line, 10) << m;
    EXPECT_GT(e.where().column, 1) << m;
    EXPECT_NE(m.find("annotate.text[0].text"), std::string::npos) << m;
    EXPECT_NE(m.find("{tme}"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'time'"), std::string::npos) << m;
    EXPECT_NE(m.find("character 5"), std::string::npos) << m;
  }
  EXPECT_THROW(
      scene::parseScene(sceneText(kOrthoDown, "[[annotate.text]]\ntext = \"{camera.fvo}\"\n"), "a"),
      scene::SceneError);
}

TEST(LabelTemplate, RefusesBadPrecisionBracesAndNumbersOfStrings) {
  for (const char* bad : {"{time:.2x}", "{time:2f}", "{time:.99f}", "{time", "a } b",
                          "{glyphs.shape:.2f}", "{length}"}) {
    EXPECT_THROW(scene::parseLabelTemplate(bad), scene::LabelTemplateError) << bad;
  }
  EXPECT_NO_THROW(scene::parseLabelTemplate("{length} km", {"length"}));
  try {
    scene::parseLabelTemplate("ab {time:.2x}");
  } catch (const scene::LabelTemplateError& e) {
    EXPECT_EQ(e.offset(), 3u);
  }
}

TEST(Annotate, ParserChecksTheCrossKeyRules) {
  const auto refused = [](const std::string& camera, const std::string& extra,
                          const std::string& word) {
    try {
      scene::parseScene(sceneText(camera, extra), "a.toml");
    } catch (const scene::SceneError& e) {
      return std::string(e.what()).find(word) != std::string::npos;
    }
    return false;
  };
  const std::string persp = "position = [0, 0, 10]\nlook_at = [0, 0, 0]\nup = [0, 1, 0]";
  EXPECT_TRUE(refused(persp, "[[annotate.scalebar]]\nlength = 1\n", "perspective"));
  EXPECT_TRUE(refused(kOrthoDown, "[[annotate.text]]\ntext = \"a\"\nleader = true\n", "leader"));
  EXPECT_TRUE(refused(kOrthoDown, "[[annotate.text]]\ntext = \"a\"\nunits = \"pt\"\n", "dpi"));
  EXPECT_TRUE(refused(kOrthoDown, "[annotate.orientation]\nnorth = [0, 0, 0]\n", "zero"));
}

// ---- Geometry, from the ink

struct Ink {
  double weight = 0.0;
  glm::dvec2 centroid{0.0};
};
// The alpha-weighted centroid of the raster's pixels that pass `keep`, in image pixels.
template <class Keep>
Ink inkOf(const annotate::OverlayRaster& r, Keep keep) {
  Ink ink;
  for (int y = r.rect.y0; y < r.rect.y1; ++y)
    for (int x = r.rect.x0; x < r.rect.x1; ++x) {
      const glm::vec4& p =
          r.rgba[static_cast<std::size_t>(y - r.rect.y0) * r.rect.width() + (x - r.rect.x0)];
      if (p.a <= 0.0f || !keep(p)) continue;
      ink.weight += p.a;
      ink.centroid += glm::dvec2(x + 0.5, y + 0.5) * static_cast<double>(p.a);
    }
  if (ink.weight > 0.0) ink.centroid /= ink.weight;
  return ink;
}
Ink inkOf(const annotate::OverlayRaster& r) {
  return inkOf(r, [](const glm::vec4&) { return true; });
}

std::vector<annotate::OverlayRaster> rastersOf(const frame::PreparedFrame& f) {
  const scene::Scene& s = f.resolved;
  const Camera camera(s.camera, s.output.width, s.output.height);
  std::vector<annotate::OverlayRaster> out;
  for (const auto& o : annotationOverlays(f, camera))
    out.push_back(annotate::rasterizeOverlay(*o, s.output.width, s.output.height));
  return out;
}

// "+" is symmetric about its centre, so its ink centroid is its box's centre.
TEST(Annotate, LabelAtAPointLandsOnItsProjection) {
  const std::string persp =
      "position = [300, -900, 700]\nlook_at = [150, 150, 150]\nup = [0, 0, 1]\nfov = 40";
  const glm::dvec3 point(220.0, 90.0, 260.0);
  const frame::PreparedFrame f = frameOf(sceneText(
      persp,
      "[[annotate.text]]\ntext = \"+\"\nsize = 30\nat = [220, 90, 260]\n"
      "[[annotate.text]]\ntext = \"+\"\nsize = 30\nat = [220, 90, 260]\noffset = [40, 25]\n"
      "[[annotate.text]]\ntext = \"behind\"\nat = [300, -2000, 700]\n"));
  const Camera camera(f.resolved.camera, 200, 160);
  const glm::dvec2 p(*camera.project(glm::vec3(point)));
  const std::vector<annotate::OverlayRaster> r = rastersOf(f);
  ASSERT_EQ(r.size(), 2u);  // the point behind the camera hides its label
  const Ink a = inkOf(r[0]);
  ASSERT_GT(a.weight, 10.0);
  EXPECT_NEAR(a.centroid.x, p.x, 1.0);
  EXPECT_NEAR(a.centroid.y, p.y, 1.0);
  const Ink b = inkOf(r[1]);
  EXPECT_NEAR(b.centroid.x, p.x + 40.0, 1.0);  // x right
  EXPECT_NEAR(b.centroid.y, p.y - 25.0, 1.0);  // y up
}

TEST(Annotate, LeaderRunsToThePoint) {
  const frame::PreparedFrame f =
      frameOf(sceneText(kOrthoDown,
                        "[[annotate.text]]\ntext = \"label\"\nat = [2, -2, 0]\n"
                        "offset = [-60, 40]\nleader = true\n"));
  // (2, -2) at 16 px per unit from the image centre (100, 80): (132, 112).
  const std::vector<annotate::OverlayRaster> r = rastersOf(f);
  ASSERT_EQ(r.size(), 1u);
  const annotate::PixelRect& rect = r[0].rect;
  EXPECT_GE(rect.x1, 132);
  EXPECT_GE(rect.y1, 112);
  const auto alpha = [&](int x, int y) {  // no ink outside the raster
    if (x < rect.x0 || x >= rect.x1 || y < rect.y0 || y >= rect.y1) return 0.0f;
    return r[0].rgba[static_cast<std::size_t>(y - rect.y0) * rect.width() + (x - rect.x0)].a;
  };
  EXPECT_GT(alpha(131, 111), 0.2f);  // the line ends at the point
  EXPECT_EQ(alpha(135, 115), 0.0f);  // and not past it
}

// Orthographic: pixels per world unit are height / view_height (160 / 10 = 16), so a bar of
// length L is 16·L pixels: its ink along the middle row sums to that.
TEST(Annotate, ScalebarLengthIsLengthTimesPixelsPerUnit) {
  for (const double length : {3.0, 5.5}) {
    const frame::PreparedFrame f = frameOf(
        sceneText(kOrthoDown, "[[annotate.scalebar]]\nlabel = \"\"\nthickness = 6\nlength = " +
                                  scene::formatNumber(length) + "\n"));
    const std::vector<annotate::OverlayRaster> r = rastersOf(f);
    ASSERT_EQ(r.size(), 1u);
    const annotate::PixelRect& rect = r[0].rect;
    double best = 0.0;
    for (int y = rect.y0; y < rect.y1; ++y) {
      double row = 0.0;
      for (int x = rect.x0; x < rect.x1; ++x)
        row += r[0].rgba[static_cast<std::size_t>(y - rect.y0) * rect.width() + (x - rect.x0)].a;
      best = std::max(best, row);
    }
    EXPECT_NEAR(best, 16.0 * length, 0.05) << length;
  }
}

// Perspective: the bar is to scale at its point's depth, so twice the distance halves it.
TEST(Annotate, PerspectiveScalebarScalesWithDepth) {
  const std::string cam = "position = [0, 0, 10]\nlook_at = [0, 0, 0]\nup = [0, 1, 0]\nfov = 40";
  const auto barAt = [&](double z) {
    const frame::PreparedFrame f =
        frameOf(sceneText(cam, "[[annotate.scalebar]]\nlabel = \"\"\nlength = 1\nat = [0, 0, " +
                                   scene::formatNumber(z) + "]\n"));
    return rastersOf(f).at(0).rect.width();
  };
  const double near = barAt(5.0);  // 5 units from the eye
  const double far = barAt(-5.0);  // 15 units
  const double analytic = 160.0 / (2.0 * 5.0 * std::tan(glm::radians(20.0)));  // px per unit
  EXPECT_NEAR(near, analytic, 1.5);
  EXPECT_NEAR(near / far, 3.0, 0.15);
}

// The triad's red (x) ink lies along the x axis as the camera sees it, and turns with it.
TEST(Annotate, TriadTurnsWithTheCamera) {
  const auto xDirection = [](const std::string& up) {
    const frame::PreparedFrame f = frameOf(sceneText(
        "projection = \"orthographic\"\nposition = [0, 0, 10]\nlook_at = [0, 0, 0]\nup = " + up +
            "\nview_height = 10",
        "[annotate.orientation]\nsize = 50\n"));
    const std::vector<annotate::OverlayRaster> r = rastersOf(f);
    EXPECT_EQ(r.size(), 1u);
    const annotate::PixelRect& rect = r.at(0).rect;
    const glm::dvec2 origin((rect.x0 + rect.x1) / 2.0, (rect.y0 + rect.y1) / 2.0);
    const Ink red = inkOf(r[0], [](const glm::vec4& p) { return p.r > 2.0f * (p.g + p.b); });
    EXPECT_GT(red.weight, 20.0);
    return glm::normalize(red.centroid - origin);
  };
  const glm::dvec2 a = xDirection("[0, 1, 0]");  // x is the image's right
  EXPECT_NEAR(a.x, 1.0, 0.02);
  EXPECT_NEAR(a.y, 0.0, 0.1);
  const glm::dvec2 b = xDirection("[1, 0, 0]");  // x is the image's up (-y in pixels)
  EXPECT_NEAR(b.x, 0.0, 0.1);
  EXPECT_NEAR(b.y, -1.0, 0.02);
  const glm::dvec2 c = xDirection("[1, 1, 0]");  // 45° between
  EXPECT_NEAR(c.x, std::sqrt(0.5), 0.06);
  EXPECT_NEAR(c.y, -std::sqrt(0.5), 0.06);
}

TEST(Annotate, NorthArrowPointsToProjectedNorth) {
  const frame::PreparedFrame f = frameOf(sceneText(
      "projection = \"orthographic\"\nposition = [0, 0, 10]\nlook_at = [0, 0, 0]\nup = [1, 0, 0]"
      "\nview_height = 10",
      "[annotate.orientation]\nstyle = \"north\"\ncorner = \"top-left\"\n"));
  // North (+y) with up = +x: the image's right is forward × up = (0,0,-1) × (1,0,0) = (0,-1,0),
  // so +y points left.
  const std::vector<annotate::OverlayRaster> r = rastersOf(f);
  ASSERT_EQ(r.size(), 1u);
  const annotate::PixelRect& rect = r[0].rect;
  const glm::dvec2 origin((rect.x0 + rect.x1) / 2.0, (rect.y0 + rect.y1) / 2.0);
  const glm::dvec2 d = glm::normalize(inkOf(r[0]).centroid - origin);
  EXPECT_LT(d.x, -0.95);
}

// Without [annotate], frames render exactly as before: no overlay sink at all.
TEST(Annotate, NoAnnotationsLeavesTheRenderAlone) {
  const frame::PreparedFrame f = frameOf(sceneText(kOrthoDown, ""));
  const Camera camera(f.resolved.camera, 200, 160);
  EXPECT_TRUE(annotationOverlays(f, camera).empty());
}

// {frame} is not in the resolved scene, so a labelled frame records it for `glyphtrace verify`;
// an image without labels keeps exactly the metadata it had.
TEST(Annotate, LabelledFramesRecordTheirFrameNumber) {
  frame::PreparedFrame labelled =
      frameOf(sceneText(kOrthoDown, "[[annotate.text]]\ntext = \"frame {frame}\"\n"));
  labelled.frameNumber = 5;
  EXPECT_EQ(metadataFor(labelled).extraValue(kFrameKey), "5");
  frame::PreparedFrame bare = frameOf(sceneText(kOrthoDown, ""));
  bare.frameNumber = 5;
  EXPECT_EQ(metadataFor(bare).extraValue(kFrameKey), "");
}

// ---- Figure files, read back with poppler-utils and OIIO

std::string run(const std::string& command) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(command.c_str(), "r"), &pclose);
  if (!p) return out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p.get())) out.append(buf, n);
  return out;
}
bool haveProgram(const std::string& name) {
  return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}
std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Figure : public ::testing::Test {
 protected:
  void SetUp() override {
    // Fails, never skips: scripts/install-deps.sh installs poppler-utils.
    ASSERT_TRUE(haveProgram("pdftotext") && haveProgram("pdfinfo") && haveProgram("pdfimages") &&
                haveProgram("pdftoppm"))
        << "poppler-utils is not installed (scripts/install-deps.sh installs it)";
    dir_ = fs::temp_directory_path() /
           ("gt_annotate_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

const std::string kFigureExtra =
    "[colorbar]\ntitle = \"speed\"\nunits = \"m/s\"\n"
    "[[annotate.text]]\ntext = \"t = {time:.2f} s\"\n"
    "[[annotate.text]]\ntext = \"Hypocentre\"\nat = [150, 150, 150]\nleader = true\n"
    "offset = [10, 8]\nsize = 3\nunits = \"mm\"\n"
    "[[annotate.scalebar]]\nlength = 100\nlabel = \"{length} m\"\n"
    "[annotate.orientation]\n";
const std::string kFigureCamera =
    "projection = \"orthographic\"\nposition = [150, -800, 150]\nlook_at = [150, 150, 150]\n"
    "up = [0, 0, 1]\nview_height = 500";

TEST_F(Figure, PdfHoldsEveryLabelAsTextAtTheFigureSize) {
  const frame::PreparedFrame f = frameOf(sceneText(
      kFigureCamera, kFigureExtra, "width = 300\nheight = 240\nsamples = 1\ndpi = 150\n"));
  const fs::path pdf = dir_ / "figure.pdf";
  renderVectorFigure(f, RenderControl{}, pdf);
  const std::string text = run("pdftotext -layout '" + pdf.string() + "' -");
  char time[32];
  std::snprintf(time, sizeof time, "t = %.2f s", f.resolved.data.time);
  for (const std::string& s : {std::string(time), std::string("Hypocentre"), std::string("100 m"),
                               std::string("speed (m/s)"), std::string("x"), std::string("z")})
    EXPECT_NE(text.find(s), std::string::npos) << "no \"" << s << "\" in:\n" << text;
  // Every tick label of the legend, as the legend lays them out.
  const std::optional<annotate::ColorbarSpec> spec = colorbarSpecFor(f.resolved);
  ASSERT_TRUE(spec);
  const glm::dvec2 range = *f.resolved.glyphs.colorRange;
  const annotate::ColorbarRaster legend = annotate::rasterizeColorbar(
      *spec, materials::Colormap::byName(f.resolved.glyphs.colormap), range.x, range.y, 300, 240);
  ASSERT_GE(legend.layout.labels.size(), 2u);
  for (const std::string& label : legend.layout.labels)
    EXPECT_NE(text.find(label), std::string::npos) << "no tick " << label << " in:\n" << text;
  // 300 × 240 px at 150 dpi: 144 × 115.2 pt.
  const std::string info = run("pdfinfo '" + pdf.string() + "'");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(info, m, std::regex(R"(Page size:\s+([0-9.]+) x ([0-9.]+) pts)")))
      << info;
  EXPECT_NEAR(std::stod(m[1]), 300 * 72.0 / 150.0, 0.01);
  EXPECT_NEAR(std::stod(m[2]), 240 * 72.0 / 150.0, 0.01);
}

// The axes' tick values and titles are overlays too: text in the figure, where the tracer placed
// them for its camera.
TEST_F(Figure, AxisLabelsAreTextInThePdf) {
  const frame::PreparedFrame f =
      frameOf(sceneText(kFigureCamera,
                        "[context.axes]\nenabled = true\nx_title = \"easting\"\n"
                        "x_units = \"km\"\nscale = 0.001\n",
                        "width = 400\nheight = 400\nsamples = 1\n"));  // room below the box
  const std::vector<annotate::AxisLabel> labels = axisLabelsFor(f);
  ASSERT_GE(labels.size(), 4u);
  const fs::path pdf = dir_ / "axes.pdf";
  renderVectorFigure(f, RenderControl{}, pdf);
  const std::string text = run("pdftotext '" + pdf.string() + "' -");
  EXPECT_NE(text.find("easting (km)"), std::string::npos) << text;
  for (const annotate::AxisLabel& l : labels)
    EXPECT_NE(text.find(l.text), std::string::npos)
        << "no \"" << l.text << "\" at " << l.pixel.x << ", " << l.pixel.y << " in:\n"
        << text;
}

// The embedded raster is the render itself, without the overlays: extracted losslessly, it
// equals the PNG of the same scene with the annotations and legend taken out.
TEST_F(Figure, PdfRasterIsTheRender) {
  const std::string output = "width = 200\nheight = 160\nsamples = 1\ndpi = 300\n";
  const frame::PreparedFrame bare = frameOf(sceneText(kFigureCamera, "", output));
  const fs::path png = dir_ / "bare.png";
  RenderResult r = renderFrame(bare, RenderControl{});
  writeImage(png, *r.film, outputOptionsFor(bare.resolved, 32), metadataFor(bare));
  const fs::path pdf = dir_ / "figure.pdf";
  renderVectorFigure(frameOf(sceneText(kFigureCamera, kFigureExtra, output)), RenderControl{}, pdf);
  run("pdfimages -png '" + pdf.string() + "' '" + (dir_ / "img").string() + "'");
  OIIO::ImageBuf a(png.string()), b((dir_ / "img-000.png").string());
  ASSERT_TRUE(a.read(0, 0, true, OIIO::TypeDesc::UINT8)) << a.geterror();
  ASSERT_TRUE(b.read(0, 0, true, OIIO::TypeDesc::UINT8)) << b.geterror();
  ASSERT_EQ(a.spec().width, b.spec().width);
  ASSERT_EQ(a.spec().height, b.spec().height);
  std::vector<unsigned char> pa(a.spec().image_bytes()), pb(b.spec().image_bytes());
  a.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, pa.data());
  b.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, pb.data());
  EXPECT_TRUE(pa == pb);
}

// Drawn by poppler at the native resolution, a flat colour comes back within 1/255.
TEST_F(Figure, PdfPageShowsTheRasterAtItsSize) {
  // The camera looks away from the data: the background alone.
  const std::string text = sceneText(
      "projection = \"orthographic\"\nposition = [0, 0, -1000]\nlook_at = [0, 0, "
      "-2000]\nup = [0, 1, 0]\nview_height = 10",
      "", "width = 64\nheight = 48\nsamples = 1\nbackground = [0.2, 0.5, 0.7]\n");
  const fs::path pdf = dir_ / "flat.pdf";
  renderVectorFigure(frameOf(text), RenderControl{}, pdf);
  run("pdftoppm -r 72 -png '" + pdf.string() + "' '" + (dir_ / "page").string() + "'");
  OIIO::ImageBuf page((dir_ / "page-1.png").string());
  ASSERT_TRUE(page.read(0, 0, true, OIIO::TypeDesc::UINT8)) << page.geterror();
  ASSERT_EQ(page.spec().width, 64);
  ASSERT_EQ(page.spec().height, 48);
  const float want[3] = {0.2f, 0.5f, 0.7f};
  for (int y = 0; y < 48; y += 7)
    for (int x = 0; x < 64; x += 9)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(page.getchannel(x, y, 0, c), want[c], 1.0 / 255.0 + 1e-6) << x << "," << y;
}

// colorbar.pdf: the legend alone, a page the size of its box, its title and ticks as text.
TEST_F(Figure, ColorbarPdfTwinHoldsTheLegendAsText) {
  const fs::path pdf = dir_ / "legend.pdf";
  const frame::PreparedFrame f =
      frameOf(sceneText(kFigureCamera, "[colorbar]\ntitle = \"speed\"\nunits = \"m/s\"\npdf = \"" +
                                           pdf.string() + "\"\n"));
  ASSERT_EQ(writeColorbarFiles(f), std::vector<fs::path>{pdf});
  const std::string text = run("pdftotext '" + pdf.string() + "' -");
  const std::optional<annotate::ColorbarSpec> spec = colorbarSpecFor(f.resolved);
  ASSERT_TRUE(spec);
  const glm::dvec2 range = *f.resolved.glyphs.colorRange;
  const annotate::ColorbarRaster legend = annotate::rasterizeColorbar(
      *spec, materials::Colormap::byName(f.resolved.glyphs.colormap), range.x, range.y, 200, 160);
  EXPECT_NE(text.find("speed (m/s)"), std::string::npos) << text;
  for (const std::string& label : legend.layout.labels)
    EXPECT_NE(text.find(label), std::string::npos) << "no tick " << label << " in:\n" << text;
  const std::string info = run("pdfinfo '" + pdf.string() + "'");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(info, m, std::regex(R"(Page size:\s+([0-9.]+) x ([0-9.]+) pts)")))
      << info;
  EXPECT_NEAR(std::stod(m[1]), legend.layout.box.width(), 0.01);
  EXPECT_NEAR(std::stod(m[2]), legend.layout.box.height(), 0.01);
}

TEST_F(Figure, SvgTextElementsCarryTheStrings) {
  const frame::PreparedFrame f = frameOf(sceneText(kFigureCamera, kFigureExtra,
                                                   "width = 300\nheight = 240\nsamples = 1\n"
                                                   "dpi = 150\n"));
  const fs::path svg = dir_ / "figure.svg";
  renderVectorFigure(f, RenderControl{}, svg);
  const std::string text = readAll(svg);
  std::vector<std::string> strings;
  const std::regex element(R"(<text [^>]*>([^<]*)</text>)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), element);
       it != std::sregex_iterator(); ++it)
    strings.push_back((*it)[1]);
  const auto has = [&](const std::string& s) {
    return std::find(strings.begin(), strings.end(), s) != strings.end();
  };
  char time[32];
  std::snprintf(time, sizeof time, "t = %.2f s", f.resolved.data.time);
  for (const std::string& s :
       {std::string(time), std::string("Hypocentre"), std::string("100 m"),
        std::string("speed (m/s)"), std::string("x"), std::string("y"), std::string("z")})
    EXPECT_TRUE(has(s)) << s;
  // The page is the PDF's: 144 × 115.2 pt.
  EXPECT_NE(text.find("width=\"144pt\""), std::string::npos) << text.substr(0, 300);
  // The render is in it, as a PNG data URI.
  EXPECT_NE(text.find("data:image/png;base64,"), std::string::npos);
}

}  // namespace
}  // namespace gt::tracer
