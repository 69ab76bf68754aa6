// Panel figures (tracer/figure.h): the layout's arithmetic, each panel exactly a standalone render
// of its scene, the shared colour range, the PDF's text and size, reproducibility, and errors.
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

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "frame/prepared_frame.h"
#include "scene/figure_file.h"
#include "scene/scene_parser.h"
#include "tracer/figure.h"
#include "tracer/image_output.h"
#include "tracer/pipeline.h"

namespace gt::tracer {
namespace {

namespace fs = std::filesystem;

std::string run(const std::string& command) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(command.c_str(), "r"), &pclose);
  if (!p) return out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p.get())) out.append(buf, n);
  return out;
}
std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void writeAll(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<unsigned char> pixels;
  OIIO::ImageSpec spec;
};
Image readImage(const fs::path& p) {
  Image im;
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p;
  if (!in) return im;
  im.spec = in->spec();
  im.width = im.spec.width;
  im.height = im.spec.height;
  im.channels = im.spec.nchannels;
  im.pixels.resize(static_cast<std::size_t>(im.width) * im.height * im.channels);
  in->read_image(0, 0, 0, im.channels, OIIO::TypeDesc::UINT8, im.pixels.data());
  return im;
}

// A small quake scene whose glyph colours follow the data (no color_range), so each time has
// its own range; a legend, a time label.
const std::string kPanelScene =
    "[output]\nwidth = 200\nheight = 120\nsamples = 1\n"
    "[data]\nsource = \"quake\"\ndims = [6, 6, 5]\nspacing = [200.0, 200.0, 200.0]\n"
    "[lighting.ao]\nsamples = 0\n"
    "[camera]\nprojection = \"orthographic\"\nposition = [500, -3000, 400]\n"
    "look_at = [500, 500, 400]\nup = [0, 0, 1]\nview_height = 1400\n"
    "[colorbar]\ntitle = \"|v|\"\nunits = \"m/s\"\n"
    "[[annotate.text]]\ntext = \"t = {time:.2f} s\"\nsize = 7\nunits = \"pt\"\n";
const double kTimes[] = {0.4, 0.8, 1.2};

class FigureCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gt_figure_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    writeAll(dir_ / "panel.toml", kPanelScene);
    writeAll(dir_ / "fig.toml",
             "[figure]\nwidth = 89\ndpi = 150\nmargin = 2\ngap = 2\ncolumns = 3\n"
             "share_color_range = true\ncolorbar = true\nscene = \"panel.toml\"\n"
             "vary = { \"data.time\" = [0.4, 0.8, 1.2] }\n"
             "titles = [\"early\", \"middle\", \"late\"]\n");
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  // Panel i's scene as `glyphtrace render panel.toml --set ...` would take it, spelled by hand.
  scene::Scene standalone(int i, const FigureLayout& l, const std::optional<glm::dvec2>& range) {
    char time[32];
    std::snprintf(time, sizeof time, "%.1f", kTimes[i]);
    std::vector<scene::Override> o = {{"data.time", time},
                                      {"output.width", std::to_string(l.panelWidth)},
                                      {"output.height", std::to_string(l.panelHeight)},
                                      {"output.dpi", "150"},
                                      {"colorbar.enabled", "false"}};
    if (range) {
      char r[128];
      std::snprintf(r, sizeof r, "[%.17g, %.17g]", range->x, range->y);
      o.push_back({"glyphs.color_range", r});
    }
    return scene::loadScene(dir_ / "panel.toml", o);
  }
  fs::path dir_;
};

// ---- Layout

TEST(FigureLayout, WidthInMillimetresAtTheDpi) {
  EXPECT_EQ(mmToPixels(89, 300), 1051);  // 89 / 25.4 × 300 = 1051.18
  EXPECT_EQ(mmToPixels(183, 300), 2161);
  EXPECT_EQ(mmToPixels(183, 100), 720);
  scene::FigureSpec spec;
  spec.width = 89;
  spec.dpi = 300;
  spec.panels.resize(3);
  EXPECT_EQ(layoutFigure(spec, 3, 0.75).width, 1051);
}

TEST(FigureLayout, PanelsTileThePageInsideTheMarginsWithoutOverlap) {
  for (const int columns : {1, 2, 3, 4})
    for (const bool legend : {false, true}) {
      scene::FigureSpec spec;
      spec.width = 183;
      spec.dpi = 200;
      spec.margin = 3;
      spec.gap = 2.5;
      spec.columns = columns;
      spec.colorbar = legend;
      spec.panels.resize(5);
      spec.panels[1].title = "b";
      const FigureLayout l = layoutFigure(spec, 5, 0.6);
      const int m = mmToPixels(3, 200), g = mmToPixels(2.5, 200);
      const int gutter = legend ? mmToPixels(spec.colorbarWidth, 200) : 0;
      ASSERT_EQ(l.panels.size(), 5u);
      // The width is used up to less than a pixel a column.
      const int used = columns * l.panelWidth + (columns - 1) * g + 2 * m + gutter;
      EXPECT_LE(used, l.width);
      EXPECT_LT(l.width - used, columns);
      EXPECT_EQ(l.panelHeight, std::lround(l.panelWidth * 0.6));
      const int rows = (5 + columns - 1) / columns;
      EXPECT_EQ(l.height, 2 * m + rows * (l.header + l.panelHeight) + (rows - 1) * g);
      EXPECT_GT(l.header, 0);  // letters by default
      for (std::size_t i = 0; i < 5; ++i) {
        const annotate::PixelRect& a = l.panels[i];
        EXPECT_EQ(a.width(), l.panelWidth);
        EXPECT_EQ(a.height(), l.panelHeight);
        EXPECT_GE(a.x0, m);
        EXPECT_GE(a.y0, m);
        EXPECT_LE(a.x1, l.width - m - gutter);
        EXPECT_LE(a.y1, l.height - m);
        EXPECT_EQ(l.headers[i].y1, a.y0);  // the letter's band sits right above its panel
        for (std::size_t j = i + 1; j < 5; ++j) {
          const annotate::PixelRect& b = l.panels[j];
          const bool apart =
              a.x1 + g <= b.x0 || b.x1 + g <= a.x0 || a.y1 + g <= b.y0 || b.y1 + g <= a.y0;
          EXPECT_TRUE(apart) << "panels " << i << " and " << j << " closer than the gap";
        }
        if (l.legend) {
          EXPECT_LE(a.x1, l.legend->x0);
        }
      }
      EXPECT_EQ(l.legend.has_value(), legend);
    }
}

TEST(FigureLayout, PanelsTooSmallAreAnError) {
  scene::FigureSpec spec;
  spec.width = 20;
  spec.dpi = 72;
  spec.columns = 4;
  spec.panels.resize(4);
  EXPECT_THROW(layoutFigure(spec, 4, 1.0), scene::SceneError);
}

// ---- Rendering

TEST_F(FigureCommand, EachPanelIsTheStandaloneRenderOfItsScene) {
  const scene::FigureSpec spec = scene::loadFigure(dir_ / "fig.toml");
  ASSERT_EQ(spec.panels.size(), 3u);
  const fs::path png = dir_ / "fig.png";
  const FigureResult r = renderFigure(spec, png);
  ASSERT_TRUE(r.colorRange);
  const Image fig = readImage(png);
  ASSERT_EQ(fig.width, r.layout.width);
  ASSERT_EQ(fig.height, r.layout.height);
  EXPECT_EQ(fig.width, mmToPixels(89, 150));

  std::vector<std::vector<unsigned char>> panels;
  for (int i = 0; i < 3; ++i) {
    const scene::Scene s = standalone(i, r.layout, r.colorRange);
    const frame::PreparedFrame f = frame::prepareFrame(s);
    // The shared range is what the panel's glyphs were coloured with.
    ASSERT_TRUE(f.resolved.glyphs.colorRange);
    EXPECT_EQ(*f.resolved.glyphs.colorRange, *r.colorRange);
    const fs::path alone = dir_ / ("alone" + std::to_string(i) + ".png");
    const RenderResult rr = renderFrame(f, RenderControl{});
    writeImage(alone, *rr.film, outputOptionsFor(f.resolved, 64), metadataFor(f));
    const Image a = readImage(alone);
    ASSERT_EQ(a.width, r.layout.panelWidth);
    ASSERT_EQ(a.height, r.layout.panelHeight);
    ASSERT_EQ(a.channels, fig.channels);
    const annotate::PixelRect at = r.layout.panels[static_cast<std::size_t>(i)];
    int differing = 0;
    std::vector<unsigned char> region;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x)
        for (int c = 0; c < a.channels; ++c) {
          const unsigned char want =
              a.pixels[(static_cast<std::size_t>(y) * a.width + x) * a.channels + c];
          const unsigned char got =
              fig.pixels[(static_cast<std::size_t>(at.y0 + y) * fig.width + at.x0 + x) *
                             fig.channels +
                         c];
          differing += want != got;
          region.push_back(got);
        }
    EXPECT_EQ(differing, 0) << "panel " << i;
    panels.push_back(region);
  }
  // Three different moments: the comparison is not of three blank panels.
  EXPECT_NE(panels[0], panels[1]);
  EXPECT_NE(panels[1], panels[2]);
  // Provenance: the figure file and each panel's resolved scene.
  EXPECT_EQ(fig.spec.get_string_attribute("glyphtrace:scene"), readAll(dir_ / "fig.toml"));
  const std::string b = fig.spec.get_string_attribute("glyphtrace:panel_b");
  EXPECT_NE(b.find("time = 0.8"), std::string::npos) << b;
  EXPECT_EQ(b, scene::toToml(frame::prepareFrame(standalone(1, r.layout, r.colorRange)).resolved));
}

TEST_F(FigureCommand, SharedColourRangeIsTheUnionOfThePanels) {
  const scene::FigureSpec spec = scene::loadFigure(dir_ / "fig.toml");
  const FigureResult r = renderFigure(spec, dir_ / "fig.png");
  ASSERT_TRUE(r.colorRange);
  glm::dvec2 want(1e300, -1e300);
  std::vector<glm::dvec2> ranges;
  for (int i = 0; i < 3; ++i) {
    const frame::PreparedFrame f = frame::prepareFrame(standalone(i, r.layout, std::nullopt));
    ASSERT_TRUE(f.resolved.glyphs.colorRange);
    ranges.push_back(*f.resolved.glyphs.colorRange);
    want.x = std::min(want.x, ranges.back().x);
    want.y = std::max(want.y, ranges.back().y);
  }
  EXPECT_EQ(r.colorRange->x, want.x);
  EXPECT_EQ(r.colorRange->y, want.y);
  // The panels' own ranges differ, so sharing changes something.
  EXPECT_TRUE(ranges[0] != ranges[2]);
  EXPECT_EQ(sharedColorRange(spec, r.layout), want);
}

TEST_F(FigureCommand, PdfHasLettersAndTitlesAsTextAtTheFigureWidth) {
  ASSERT_EQ(std::system("command -v pdftotext >/dev/null && command -v pdfinfo >/dev/null"), 0)
      << "poppler-utils is not installed (scripts/install-deps.sh installs it)";
  const scene::FigureSpec spec = scene::loadFigure(dir_ / "fig.toml");
  const fs::path pdf = dir_ / "fig.pdf";
  const FigureResult r = renderFigure(spec, pdf);
  const std::string text = run("pdftotext '" + pdf.string() + "' -");
  for (const char* s :
       {"(a)", "(b)", "(c)", "early", "middle", "late", "|v| (m/s)", "t = 0.40 s", "t = 1.20 s"})
    EXPECT_NE(text.find(s), std::string::npos) << "no \"" << s << "\" in:\n" << text;
  const std::string info = run("pdfinfo '" + pdf.string() + "'");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(info, m, std::regex(R"(Page size:\s+([0-9.]+) x ([0-9.]+) pts)")))
      << info;
  // 89 mm = 252.28 pt, to within a pixel (72 / 150 pt).
  EXPECT_NEAR(std::stod(m[1]), 89 / 25.4 * 72, 72.0 / 150);
  EXPECT_NEAR(std::stod(m[1]), r.layout.width * 72.0 / 150, 0.01);
  EXPECT_NEAR(std::stod(m[2]), r.layout.height * 72.0 / 150, 0.01);
}

TEST_F(FigureCommand, TwoRunsGiveTheSameBytes) {
  const scene::FigureSpec spec = scene::loadFigure(dir_ / "fig.toml");
  for (const char* ext : {".png", ".pdf"}) {
    renderFigure(spec, dir_ / (std::string("one") + ext), 2);
    renderFigure(spec, dir_ / (std::string("two") + ext), 1);
    const std::string a = readAll(dir_ / (std::string("one") + ext));
    EXPECT_GT(a.size(), 1000u);
    EXPECT_EQ(a, readAll(dir_ / (std::string("two") + ext))) << ext;
  }
  // Cairo numbers an SVG's images per process, so the SVG is compared across two runs of the
  // command (what "reproducible" means for a user).
  for (const char* name : {"one.svg", "two.svg"})
    ASSERT_EQ(std::system((std::string(GT_BINARY) + " figure -q '" + (dir_ / "fig.toml").string() +
                           "' -o '" + (dir_ / name).string() + "'")
                              .c_str()),
              0);
  const std::string a = readAll(dir_ / "one.svg");
  EXPECT_NE(a.find("<svg"), std::string::npos);
  EXPECT_EQ(a, readAll(dir_ / "two.svg"));
}

TEST_F(FigureCommand, PanelTablesWithTheirOwnSets) {
  writeAll(dir_ / "panels.toml",
           "[figure]\nwidth = 60\ndpi = 100\ncolumns = 1\nletters = false\n"
           "set = [\"data.time=0.8\"]\n"
           "[[figure.panel]]\nscene = \"panel.toml\"\n"
           "[[figure.panel]]\nscene = \"panel.toml\"\nset = [\"camera.view_height=700\"]\n");
  const scene::FigureSpec spec = scene::loadFigure(dir_ / "panels.toml");
  ASSERT_EQ(spec.panels.size(), 2u);
  EXPECT_EQ(spec.panels[0].sets.size(), 1u);
  ASSERT_EQ(spec.panels[1].sets.size(), 2u);
  EXPECT_EQ(spec.panels[1].sets[1].key, "camera.view_height");
  const FigureResult r = renderFigure(spec, dir_ / "p.png");
  EXPECT_EQ(r.layout.header, 0);  // no letters, no titles
  EXPECT_EQ(r.layout.panels[1].y0, r.layout.panels[0].y1 + mmToPixels(spec.gap, 100));
}

// The docs' example: three time panels of the basin at 183 mm whose scenes load as rendered.
TEST(FigureExample, BasinFigureLoads) {
  const scene::FigureSpec spec = scene::loadFigure(fs::path(GT_EXAMPLES_DIR) / "figure_basin.toml");
  ASSERT_EQ(spec.panels.size(), 3u);
  EXPECT_EQ(spec.width, 183.0);
  EXPECT_TRUE(spec.shareColorRange);
  EXPECT_TRUE(spec.colorbar);
  const FigureLayout l = layoutFigure(spec, 3, 1080.0 / 1920.0);
  std::vector<double> times;
  for (std::size_t i = 0; i < 3; ++i) {
    const scene::Scene s =
        scene::loadScene(spec.panels[i].scene, panelOverrides(spec, i, l, std::nullopt));
    EXPECT_EQ(s.output.width, l.panelWidth);
    EXPECT_EQ(s.context.axes.scale, 0.001);
    ASSERT_EQ(s.annotate.texts.size(), 1u);
    EXPECT_FALSE(s.colorbar.enabled);  // the figure's legend replaces the panels'
    times.push_back(s.data.time);
  }
  EXPECT_LT(times[0], times[1]);
  EXPECT_LT(times[1], times[2]);
}

// ---- Errors

TEST_F(FigureCommand, UnknownKeyNamesThePlaceAndSuggests) {
  writeAll(dir_ / "bad.toml", "[figure]\nwidth = 89\n  colums = 3\nscene = \"panel.toml\"\n");
  try {
    scene::loadFigure(dir_ / "bad.toml");
    FAIL() << "no error";
  } catch (const scene::SceneError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.toml:3:3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("figure.colums"), std::string::npos) << msg;
    EXPECT_NE(msg.find("did you mean 'columns'"), std::string::npos) << msg;
  }
  writeAll(dir_ / "bad2.toml",
           "[figure]\nscene = \"panel.toml\"\n[[figure.panel]]\nscen = \"x\"\n");
  EXPECT_THROW(scene::loadFigure(dir_ / "bad2.toml"), scene::SceneError);
  // Beyond ASCII outside a string: refused with its place before toml++ reads it.
  writeAll(dir_ / "bad4.toml", "[figure]\n# ü\ntitles = [\"ü\"]\nbreite = 89\ndpi = 3é\n");
  try {
    scene::loadFigure(dir_ / "bad4.toml");
    FAIL() << "no error";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("bad4.toml:5:8: TOML syntax error: the character U+00E9"),
              std::string::npos)
        << e.what();
  }
  writeAll(dir_ / "bad3.toml", "[figure]\ndpi = -3\nscene = \"panel.toml\"\n");
  try {
    scene::loadFigure(dir_ / "bad3.toml");
    FAIL() << "no error";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("bad3.toml:2:7: figure.dpi"), std::string::npos)
        << e.what();
  }
}

TEST_F(FigureCommand, BadPanelOverrideWritesNothing) {
  writeAll(dir_ / "f.toml",
           "[figure]\nscene = \"panel.toml\"\nvary = { \"data.tmie\" = [0.4, 0.8] }\n");
  const scene::FigureSpec spec = scene::loadFigure(dir_ / "f.toml");
  EXPECT_THROW(renderFigure(spec, dir_ / "out.png"), scene::SceneError);
  EXPECT_FALSE(fs::exists(dir_ / "out.png"));
  EXPECT_THROW(renderFigure(spec, dir_ / "out.exr"), scene::OutputError);
}

}  // namespace
}  // namespace gt::tracer
