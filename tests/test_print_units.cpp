// Physical units for prints and posters (issue 7): output.print and output.dpi resolve to pixels
// and a resolution, halo widths in mm, pt or in become pixels at that resolution, and a print
// rendered at twice the dpi, box-downsampled, is the same picture as the print at 1x.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "scene/scene_parser.h"
#include "tracer/embree_scene.h"
#include "tracer/pipeline.h"

namespace gt {
namespace {

using scene::Override;
using scene::parseOverride;
using scene::parseScene;
using scene::Scene;
using scene::SceneError;

constexpr const char* kName = "p.toml";

// The parser's error message, or "" when the text is accepted.
std::string errorOf(const std::string& text, const std::vector<Override>& overrides = {}) {
  try {
    parseScene(text, kName, overrides);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

::testing::AssertionResult contains(const std::string& haystack, const std::string& needle) {
  if (haystack.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "\"" << haystack << "\" does not contain \"" << needle << "\"";
}

// output.print as an inline table, on the line after [output] (line 2 in messages).
std::string printLine(const std::string& width, const std::string& height, double dpi) {
  return "print = { width = \"" + width + "\", height = \"" + height +
         "\", dpi = " + std::to_string(dpi) + " }\n";
}
std::string printScene(const std::string& width, const std::string& height, double dpi) {
  return "[output]\n" + printLine(width, height, dpi);
}

// ------------------------------------------------------------------------------ print sizes

TEST(PrintSize, LengthsResolveToRoundedPixels) {
  struct Case {
    const char* width;
    const char* height;
    double dpi;
    int pixelsWide, pixelsHigh;
  };
  // round(length / (length units per inch) × dpi), worked by hand: 120 cm = 47.2440... in.
  for (const Case& c : {
           Case{"120cm", "80cm", 300, 14173, 9449},    // 14173.23, 9448.82
           Case{"80mm", "10in", 300, 945, 3000},       // 944.88
           Case{"12.5cm", "12.5 mm", 600, 2953, 295},  // 2952.76, 295.28
           Case{" 2in ", "1.5in", 48, 96, 72},
           Case{"1e1in", "0.5in", 2, 20, 1},  // 10 in; 0.5 in × 2 = 1 pixel
       }) {
    const Scene s = parseScene(printScene(c.width, c.height, c.dpi), kName);
    EXPECT_EQ(s.output.width, c.pixelsWide) << c.width;
    EXPECT_EQ(s.output.height, c.pixelsHigh) << c.height;
    ASSERT_TRUE(s.output.dpi);
    EXPECT_EQ(*s.output.dpi, c.dpi);
  }
}

TEST(PrintSize, BadLengthsNameTheKeyAndTheUnits) {
  const std::string units = "allowed: a positive number followed by a unit, \"cm\", \"mm\", \"in\"";
  for (const char* bad : {"12px", "12", "cm", "-3cm", "nan cm", "inf in", "0mm", "12 c m", ""}) {
    const std::string e = errorOf(printScene(bad, "10cm", 300));
    EXPECT_TRUE(contains(e, "p.toml:2:")) << e;
    EXPECT_TRUE(contains(e, ": output.print.width: ")) << e;
    EXPECT_TRUE(contains(e, units)) << e;
  }
  // The reasons, one per kind of mistake.
  EXPECT_TRUE(contains(errorOf(printScene("12px", "1in", 300)),
                       "unit \"px\" of \"12px\" is not one of the units"));
  EXPECT_TRUE(contains(errorOf(printScene("12", "1in", 300)), "\"12\" has no unit"));
  EXPECT_TRUE(contains(errorOf(printScene("cm", "1in", 300)), "does not start with a number"));
  EXPECT_TRUE(contains(errorOf(printScene("-3cm", "1in", 300)), "\"-3cm\" is not positive"));
  EXPECT_TRUE(contains(errorOf(printScene("nan cm", "1in", 300)), "is not a finite length"));
  EXPECT_TRUE(contains(errorOf(printScene("1in", "12xm", 300)),
                       "output.print.height: unit \"xm\" of \"12xm\" is not one of the units; "
                       "allowed"));
  // A number is not a length: the unit is what makes it physical.
  EXPECT_TRUE(contains(errorOf("[output]\nprint = { width = 12, height = \"1in\", dpi = 300 }\n"),
                       "output.print.width: expected a string, found integer 12"));
}

TEST(PrintSize, DpiIsChecked) {
  for (const char* dpi : {"0", "-300", "10001", "nan", "\"300\""}) {
    const std::string e =
        errorOf(std::string("[output]\nprint = { width = \"1in\", height = \"1in\", dpi = ") + dpi +
                " }\n");
    EXPECT_TRUE(contains(e, "output.print.dpi: ")) << e;
    EXPECT_TRUE(contains(e, "allowed: [1, 10000]")) << e;
    EXPECT_TRUE(contains(errorOf(std::string("[output]\ndpi = ") + dpi + "\n"), "output.dpi: "));
  }
  EXPECT_EQ(errorOf("[output]\nprint = { width = \"1in\", height = \"1in\" }\n"),
            "p.toml:2:9: output.print.dpi: output.print has no resolution; allowed: "
            "output.print.dpi or output.dpi, in [1, 10000] dots per inch");
}

TEST(PrintSize, MissingOrUnknownKeysOfThePrint) {
  EXPECT_EQ(errorOf("[output]\nprint = { width = \"1in\", dpi = 300 }\n"),
            "p.toml:2:9: output.print.height: output.print has no height; allowed: a positive "
            "number followed by a unit, \"cm\", \"mm\", \"in\", e.g. \"120cm\" or \"12.5 mm\"");
  EXPECT_TRUE(contains(
      errorOf("[output]\nprint = { width = \"1in\", height = \"1in\", dpi = 3, dpj = 3 }\n"),
      "output.print.dpj: unknown key (did you mean 'dpi'?); [output.print] takes: width, height, "
      "dpi"));
  EXPECT_TRUE(contains(errorOf("[output]\nprint = \"A4\"\n"),
                       "output.print: expected a table, found string \"A4\""));
}

TEST(PrintSize, WidthOrHeightBesideThePrintIsAnError) {
  for (const char* side : {"width", "height"}) {
    const std::string e =
        errorOf(std::string("[output]\n") + side + " = 800\n" + printLine("1in", "1in", 300));
    EXPECT_EQ(e, std::string("p.toml:2:") + (side[0] == 'w' ? "9" : "10") + ": output." + side +
                     ": output." + side +
                     " and output.print are both given; allowed: either output.width and "
                     "output.height in pixels, or output.print (a physical size at a dpi)");
  }
  // --width on the command line is output.width too.
  EXPECT_TRUE(contains(
      errorOf(printScene("1in", "1in", 300), {parseOverride("output.width=800")}),
      "--set output.width=800: output.width: output.width and output.print are both given"));
}

// 65,536 pixels per side: a 40,000 × 30,000 poster fits; a 100 m print at 1200 dpi does not.
TEST(PrintSize, PosterSizesFitAndAbsurdOnesAreNamed) {
  const Scene poster = parseScene(printScene("100in", "75in", 400), kName);
  EXPECT_EQ(poster.output.width, 40000);
  EXPECT_EQ(poster.output.height, 30000);
  const Scene pixels = parseScene("[output]\nwidth = 40000\nheight = 30000\n", kName);
  EXPECT_EQ(pixels.output.width, 40000);
  EXPECT_EQ(pixels.output.height, 30000);

  // 10000 cm = 3937 in; × 1200 = 4724409.4.
  EXPECT_EQ(errorOf(printScene("10000cm", "1in", 1200)),
            "p.toml:2:19: output.print.width: \"10000cm\" at 1200 dpi is 4724409 pixels, "
            "outside the image-size limit; allowed: [1, 65536] pixels per side (length in inches "
            "x dpi)");
  EXPECT_TRUE(contains(errorOf(printScene("1in", "1e300in", 300)),
                       "output.print.height: \"1e300in\" at 300 dpi is 3"));
  // Less than half a pixel rounds to none.
  EXPECT_TRUE(contains(errorOf(printScene("1mm", "1in", 10)),
                       "output.print.width: \"1mm\" at 10 dpi is 0 pixels"));
  // The largest side is allowed, one more is not: 65536 px = 163.84 in at 400 dpi.
  EXPECT_EQ(parseScene(printScene("163.84in", "1in", 400), kName).output.width, 65536);
  EXPECT_TRUE(contains(errorOf(printScene("163.8425in", "1in", 400)), "is 65537 pixels"));
}

TEST(PrintSize, DpiAloneRecordsTheResolutionOfAPixelSize) {
  const Scene s = parseScene("[output]\nwidth = 640\nheight = 480\ndpi = 72\n", kName);
  EXPECT_EQ(s.output.width, 640);
  EXPECT_EQ(s.output.height, 480);
  EXPECT_EQ(s.output.dpi, 72.0);
  EXPECT_FALSE(parseScene("", kName).output.dpi);  // no default: no physical size
}

TEST(PrintSize, OverridesGoThroughTheSameParser) {
  const std::string file = printScene("2in", "1.5in", 300);
  // The print's own dpi, or output.dpi, from the command line: a draft without editing the file.
  for (const char* set : {"output.print.dpi=600", "output.dpi=600"}) {
    const Scene s = parseScene(file, kName, {parseOverride(set)});
    EXPECT_EQ(s.output.width, 1200) << set;
    EXPECT_EQ(s.output.height, 900) << set;
    EXPECT_EQ(s.output.dpi, 600.0) << set;
  }
  // The print can come from the command line altogether.
  const Scene fromSet =
      parseScene("", kName,
                 {parseOverride("output.print.width=10cm"),
                  parseOverride("output.print.height=\"5 cm\""), parseOverride("output.dpi=254")});
  EXPECT_EQ(fromSet.output.width, 1000);
  EXPECT_EQ(fromSet.output.height, 500);
  // output.dpi on a pixel size.
  EXPECT_EQ(parseScene("", kName, {parseOverride("output.dpi=600")}).output.dpi, 600.0);
  EXPECT_TRUE(contains(errorOf("", {parseOverride("output.print.width=12px")}),
                       "--set output.print.width=12px: output.print.width: unit \"px\""));
  // Both resolutions in the file is ambiguous.
  EXPECT_TRUE(contains(errorOf(file + "dpi = 300\n"),
                       "output.print.dpi: output.dpi and output.print.dpi are both given"));
}

// toToml() writes what the print resolved to (pixels and dpi), which reads back the same.
TEST(PrintSize, ResolvedSceneRoundTrips) {
  for (const std::string& text :
       {printScene("120cm", "80cm", 300) + "[glyphs.halo]\nstyle = \"hard\"\nunits = \"mm\"\n",
        std::string("[output]\nwidth = 640\nheight = 480\ndpi = 96.5\n[glyphs.halo]\nunits = "
                    "\"pt\"\nwidth = 0.75\n"),
        printScene("10in", "8in", 72) + "[glyphs.halo]\nunits = \"in\"\nwidth = 0.01\n"}) {
    const Scene s = parseScene(text, kName);
    const std::string written = scene::toToml(s);
    EXPECT_FALSE(contains(written, "print")) << written;
    Scene back = parseScene(written, "rt.toml");
    back.sourceText = s.sourceText;
    EXPECT_EQ(scene::toToml(back), written);
    EXPECT_TRUE(back == s) << written;
    EXPECT_TRUE(back.output == s.output);
  }
}

// ------------------------------------------------------------------------------ halo units

TEST(HaloUnits, PhysicalWidthsArePixelsAtTheDpi) {
  struct Case {
    const char* units;
    double width;
    double pixels;  // width / (units per inch) × dpi
  };
  constexpr double kDpi = 300.0;
  constexpr double kFloatTolerance = 1e-5;  // haloWidth is a float
  // The units per inch are written out (25.4 mm, 72 pt), so that the constants are checked too.
  for (const Case& c : {Case{"mm", 0.5, 0.5 / 25.4 * kDpi}, Case{"pt", 1.0, 1.0 / 72.0 * kDpi},
                        Case{"in", 0.02, 0.02 * kDpi}}) {
    const Scene s =
        parseScene(printScene("4in", "3in", kDpi) + "[glyphs.halo]\nstyle = \"hard\"\nunits = \"" +
                       c.units + "\"\nwidth = " + std::to_string(c.width) + "\n",
                   kName);
    const frame::GlyphGeometryParams p = frame::geometryParamsFor(s);
    EXPECT_TRUE(p.halo);
    EXPECT_TRUE(p.haloInPixels) << c.units;
    EXPECT_NEAR(p.haloWidth, c.pixels, kFloatTolerance * c.pixels) << c.units;
  }
  // The relative units are untouched by a dpi.
  const Scene size =
      parseScene(printScene("4in", "3in", kDpi) + "[glyphs.halo]\nwidth = 0.2\n", kName);
  EXPECT_FALSE(frame::geometryParamsFor(size).haloInPixels);
  EXPECT_FLOAT_EQ(frame::geometryParamsFor(size).haloWidth, 0.2f);
}

TEST(HaloUnits, PhysicalWidthsNeedADpi) {
  for (const char* units : {"mm", "pt", "in"}) {
    const std::string e =
        errorOf(std::string("[glyphs.halo]\nstyle = \"hard\"\nunits = \"") + units + "\"\n");
    EXPECT_EQ(e, std::string("p.toml:3:9: glyphs.halo.units: \"") + units +
                     "\" is a length on the print, and the print has no resolution; allowed: "
                     "units \"size\" or \"pixels\"; or give output.dpi or output.print");
  }
  EXPECT_TRUE(contains(errorOf("[glyphs.halo]\nunits = \"px\"\n"),
                       "allowed: \"size\", \"pixels\", \"mm\", \"pt\", \"in\""));
  // A dpi from the command line is enough.
  EXPECT_EQ(errorOf("[glyphs.halo]\nunits = \"mm\"\n", {parseOverride("output.dpi=300")}), "");
}

// ------------------------------------------------------------------------------ 2x resolution

// A 2 × 1.5 in print of the analytic quake: spheres with hard halos given in millimetres.
// Box-filtered, so the mean of a 2 × 2 block of the 2x image estimates exactly the box over
// the 1x pixel, and what is left between the two is sampling noise (the two images draw
// independent samples). AO is off: its noise would only blur the comparison.
constexpr const char* kPrint = R"(seed = 7
[output]
print = { width = "2in", height = "1.5in", dpi = 100 }
filter = "box"
filter_radius = 0.5
[data]
source = "quake"
dims = [10, 8, 6]
time = 0.6
[glyphs]
shape = "sphere"
scale = "uniform"
size = 25
[glyphs.halo]
style = "hard"
color = [0.9, 0.1, 0.1]
[lighting.ao]
samples = 0
[colorbar]
title = "|v|"
enabled = false
)";

struct Linear {
  int width = 0, height = 0;
  std::vector<glm::vec4> rgba;  // linear, premultiplied
  const glm::vec4& at(int x, int y) const { return rgba[static_cast<std::size_t>(y) * width + x]; }
};

Linear render(const std::vector<Override>& overrides) {
  const Scene s = parseScene(kPrint, kName, overrides);
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  const tracer::RenderResult r = tracer::renderFrame(frame, {});
  Linear out;
  out.width = r.film->width();
  out.height = r.film->height();
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) out.rgba.push_back(r.film->at(x, y).rgba);
  return out;
}

// The mean of each 2 × 2 block: a box filter over the 1x pixel.
Linear downsample(const Linear& big) {
  Linear out;
  out.width = big.width / 2;
  out.height = big.height / 2;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      out.rgba.push_back(0.25f * (big.at(2 * x, 2 * y) + big.at(2 * x + 1, 2 * y) +
                                  big.at(2 * x, 2 * y + 1) + big.at(2 * x + 1, 2 * y + 1)));
  return out;
}

struct Difference {
  double rmse;  // of linear RGB, over every pixel and channel
  double p99;   // 99th percentile over the pixels of the largest RGB difference
};

Difference compare(const Linear& a, const Linear& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  constexpr int kChannels = 3;
  double sum = 0.0;
  std::vector<double> largest;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) {
    double worst = 0.0;
    for (int c = 0; c < kChannels; ++c) {
      const double d = a.rgba[i][c] - b.rgba[i][c];
      sum += d * d;
      worst = std::max(worst, std::abs(d));
    }
    largest.push_back(worst);
  }
  constexpr double kPercentile = 0.99;
  std::ranges::sort(largest);
  const auto rank = static_cast<std::size_t>(kPercentile * static_cast<double>(largest.size() - 1));
  return {std::sqrt(sum / (kChannels * static_cast<double>(a.rgba.size()))), largest[rank]};
}

std::vector<Override> print(double dpi, int samples, std::vector<Override> more = {}) {
  more.push_back(parseOverride("output.print.dpi=" + std::to_string(dpi)));
  more.push_back(parseOverride("output.samples=" + std::to_string(samples)));
  return more;
}

std::vector<Override> halo(const char* units, double width) {
  return {parseOverride(std::string("glyphs.halo.units=") + units),
          parseOverride("glyphs.halo.width=" + std::to_string(width))};
}

constexpr double kDpi = 100.0;  // 200 × 150 pixels; 2x: 400 × 300
// 16 samples at 1x, 4 at 2x: each 1x pixel averages 16 samples either way.
constexpr int kSamples1x = 16;
constexpr int kSamples2x = 4;
constexpr double kHaloMm = 0.5;  // 1.97 pixels at 1x, 3.94 at 2x

TEST(TwiceTheDpi, BoxDownsampledMatchesTheOneTimesPrint) {
  const Linear one = render(print(kDpi, kSamples1x, halo("mm", kHaloMm)));
  const Linear two = render(print(2.0 * kDpi, kSamples2x, halo("mm", kHaloMm)));
  ASSERT_EQ(one.width, 200);
  ASSERT_EQ(one.height, 150);
  ASSERT_EQ(two.width, 400);
  ASSERT_EQ(two.height, 300);
  const Difference physical = compare(downsample(two), one);

  // The same halo in pixels (the 1x image's 1.97) is half as wide on the 2x print.
  const double pixels = kHaloMm / scene::kMillimetresPerInch * kDpi;
  const Linear onePx = render(print(kDpi, kSamples1x, halo("pixels", pixels)));
  const Linear twoPx = render(print(2.0 * kDpi, kSamples2x, halo("pixels", pixels)));
  const Difference inPixels = compare(downsample(twoPx), onePx);
  std::printf("2x vs 1x, halo in mm:     RMSE %.4f, 99th percentile %.4f\n", physical.rmse,
              physical.p99);
  std::printf("2x vs 1x, halo in pixels: RMSE %.4f, 99th percentile %.4f\n", inPixels.rmse,
              inPixels.p99);

  // What is left is the noise of 16 samples per 1x pixel at the edges of glyphs and halos: it
  // falls with the samples (64 + 16 samples give RMSE 0.004), so nothing else differs.
  // Measured with seeds 1 to 8: RMSE 0.0112 to 0.0116, 99th percentile 0.083 to 0.090. The
  // bounds leave a margin of about 1.5 over that; halos in pixel units, half as wide on the 2x
  // print, give RMSE 0.137 and a 99th percentile of 0.87, far past them.
  constexpr double kMaxRmse = 0.018;
  constexpr double kMaxP99 = 0.13;
  EXPECT_LE(physical.rmse, kMaxRmse);
  EXPECT_LE(physical.p99, kMaxP99);
  // The physical units are what makes the two prints the same picture.
  EXPECT_GT(inPixels.rmse, kMaxRmse);
  EXPECT_GT(inPixels.p99, kMaxP99);
}

// Where an image differs from the white background, and by how much in all: the legend's box
// in pixels and its "ink", the summed RGB darkening over it.
struct Ink {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // half-open
  double total = 0.0;
};

Ink inkOf(const Linear& im) {
  constexpr float kBlank = 1e-3f;  // below any drawn coverage, above float rounding
  Ink ink{im.width, im.height, 0, 0, 0.0};
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const glm::vec4& p = im.at(x, y);
      const double dark = 3.0 - p.r - p.g - p.b;
      if (dark < kBlank) continue;
      ink.total += dark;
      ink.x0 = std::min(ink.x0, x);
      ink.y0 = std::min(ink.y0, y);
      ink.x1 = std::max(ink.x1, x + 1);
      ink.y1 = std::max(ink.y1, y + 1);
    }
  return ink;
}

// The colour legend is sized as fractions of the image, so it too is the same on the print at
// any dpi, up to whole-pixel rounding: its bar, outline, ticks and text are laid out in whole
// pixels at each size, so the 2x legend sits up to half a 1x pixel off the 1x one along its
// edges, and its glyphs are placed on whole pixels at each size. Its sizes also have floors in
// pixels (a 10-pixel font, annotate/colorbar.cpp), so this holds from a short side of 455 pixels
// up; hence 1.5 in at 304 dpi (456 pixels). The camera looks away from the data, so the legend is
// alone on the background and exact at one sample per pixel.
TEST(TwiceTheDpi, TheLegendScalesWithThePrint) {
  constexpr double kLegendDpi = 304.0;
  const std::vector<Override> legend{parseOverride("colorbar.enabled=true"),
                                     parseOverride("camera.position=[-10000, 0, 0]"),
                                     parseOverride("camera.look_at=[-20000, 0, 0]")};
  const Linear one = render(print(kLegendDpi, 1, legend));
  const Linear two = downsample(render(print(2.0 * kLegendDpi, 1, legend)));
  ASSERT_EQ(one.height, 456);
  const Ink a = inkOf(one);
  const Ink b = inkOf(two);
  std::printf("legend 1x: [%d, %d) x [%d, %d), ink %.1f; 2x: [%d, %d) x [%d, %d), ink %.1f\n", a.x0,
              a.x1, a.y0, a.y1, a.total, b.x0, b.x1, b.y0, b.y1, b.total);
  ASSERT_GT(a.total, 0.0);
  // Measured: the boxes agree to 2 pixels (the title's left end; glyphs on whole pixels do not
  // scale exactly) and the ink to 2.7% (mostly the bar's thickness, 11.4 pixels rounded to 11 at 1x
  // and 22.8 to 23 at 2x). A legend that does not scale with the print, as below its pixel
  // floors (2 x 1.5 in at 200 and 400 dpi), is 16 pixels and 25% of its ink off.
  constexpr int kMaxOffset = 3;     // 1x pixels, each edge of the box
  constexpr double kMaxInk = 0.06;  // relative
  EXPECT_LE(std::abs(a.x0 - b.x0), kMaxOffset);
  EXPECT_LE(std::abs(a.x1 - b.x1), kMaxOffset);
  EXPECT_LE(std::abs(a.y0 - b.y0), kMaxOffset);
  EXPECT_LE(std::abs(a.y1 - b.y1), kMaxOffset);
  EXPECT_NEAR(b.total / a.total, 1.0, kMaxInk);
}

}  // namespace
}  // namespace gt
