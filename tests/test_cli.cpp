// The glyphtrace executable end to end: exit codes, error messages, atomic output, metadata,
// formats, reproducibility across --threads/--tile-size, and image statistics of the example.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "cli_support.h"
#include "glyphtrace/version.h"
#include "tracer/sha256.h"

namespace fs = std::filesystem;

namespace {

using gt::test::glyphtrace;
using gt::test::quote;
using gt::test::readFile;
using gt::test::RunResult;
using gt::test::writeFile;
// A scratch folder for one test.
class TempDir : public gt::test::TempDir {
 public:
  TempDir() : gt::test::TempDir("glyphtrace-cli") {}
};

const std::string kExample = std::string(GT_EXAMPLES_DIR) + "/quake.toml";
// A quick version of the example: small, few samples, same scene otherwise.
const std::string kSmall =
    "--width 160 --height 90 --samples 2 --set lighting.ao.samples=4 --quiet";

// A scene file with one bad line, everything else default.
std::string sceneWith(const std::string& body) {
  return "format = 1\n" + body;
}

// Every failure: non-zero exit 1, the message, and nothing at the output path (or beside it).
void expectFailure(const TempDir& dir, const std::string& args, const std::string& needle1,
                   const std::string& needle2 = "") {
  const std::size_t before = dir.fileCount();
  const RunResult r = glyphtrace(args);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(needle1), std::string::npos) << "missing '" << needle1 << "' in: " << r.err;
  if (!needle2.empty()) {
    EXPECT_NE(r.err.find(needle2), std::string::npos)
        << "missing '" << needle2 << "' in: " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out.png"));
  EXPECT_EQ(dir.fileCount(), before) << "a failed render left files behind";
}

TEST(Cli, VersionHelpAndUsage) {
  const RunResult v = glyphtrace("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.err.find(std::string("glyphtrace ") + gt::kVersion), std::string::npos);
  EXPECT_EQ(glyphtrace("--help").code, 0);
  const RunResult rh = glyphtrace("render --help");
  EXPECT_EQ(rh.code, 0);
  for (const char* flag :
       {"--output", "--width", "--height", "--samples", "--threads", "--set", "--quiet"}) {
    EXPECT_NE(rh.err.find(flag), std::string::npos) << flag;
  }
  EXPECT_EQ(glyphtrace("").code, 2);
  EXPECT_EQ(glyphtrace("render").code, 2);
  EXPECT_EQ(glyphtrace("render x.toml --no-such-flag").code, 2);
  EXPECT_EQ(glyphtrace("render x.toml --width banana").code, 2);
  EXPECT_EQ(glyphtrace("frobnicate").code, 2);
}

// --version, --help and usage errors are answered by the command line alone: the commands
// module, and the ~270 libraries of the image stack behind it, are never loaded
// (tools/command_line.h). The dynamic loader's own log names every object it opens.
TEST(Cli, VersionHelpAndUsageErrorsDoNotLoadTheRenderer) {
  for (const char* args : {"--version", "--help", "render --help", "render", "frobnicate"}) {
    const RunResult r = gt::test::run("LD_DEBUG=files " + std::string(GT_BINARY) + " " + args);
    EXPECT_EQ(r.err.find("glyphtrace-commands"), std::string::npos) << args;
    EXPECT_EQ(r.err.find("libOpenImageIO"), std::string::npos) << args;
  }
  // ... while a command to run does load it.
  const RunResult render =
      gt::test::run("LD_DEBUG=files " + std::string(GT_BINARY) + " render /nonexistent.toml");
  EXPECT_EQ(render.code, 1);
  EXPECT_NE(render.err.find("glyphtrace-commands"), std::string::npos);
  EXPECT_NE(render.err.find("libOpenImageIO"), std::string::npos);
}

TEST(Cli, ErrorsNameTheProblemAndLeaveNoFile) {
  TempDir dir;
  const std::string out = " -o " + quote((dir / "out.png").string()) + " --quiet";
  expectFailure(dir, "render " + quote((dir / "missing.toml").string()) + out, "missing.toml");

  writeFile(dir / "syntax.toml", sceneWith("[output\nwidth = 3\n"));
  expectFailure(dir, "render " + quote((dir / "syntax.toml").string()) + out, "syntax.toml:2:");

  writeFile(dir / "typo.toml", sceneWith("[output]\nsampels = 4\n"));
  expectFailure(dir, "render " + quote((dir / "typo.toml").string()) + out, "typo.toml:3:1",
                "output.sampels");
  expectFailure(dir, "render " + quote((dir / "typo.toml").string()) + out, "samples");

  writeFile(dir / "range.toml", sceneWith("[output]\nwidth = -5\n"));
  expectFailure(dir, "render " + quote((dir / "range.toml").string()) + out,
                "range.toml:3:", "output.width");

  writeFile(dir / "enum.toml", sceneWith("[glyphs]\nshape = \"cube\"\n"));
  expectFailure(dir, "render " + quote((dir / "enum.toml").string()) + out, "glyphs.shape",
                "ellipsoid");

  writeFile(dir / "ok.toml", sceneWith(""));
  expectFailure(dir, "render " + quote((dir / "ok.toml").string()) + out + " --set camera.fov=500",
                "camera.fov");
  expectFailure(dir,
                "render " + quote((dir / "ok.toml").string()) + out + " --set output.sampels=2",
                "output.sampels");

  // Unwritable outputs fail before any rendering.
  writeFile(dir / "afile", "x");
  expectFailure(dir,
                "render " + quote((dir / "ok.toml").string()) + " --quiet -o " +
                    quote((dir / "afile" / "x.png").string()),
                "not an existing folder");
  expectFailure(dir,
                "render " + quote((dir / "ok.toml").string()) + " --quiet -o " +
                    quote((dir / "out.jpg").string()),
                ".exr");
  expectFailure(
      dir,
      "render " + quote((dir / "ok.toml").string()) + " --quiet -o " + quote(dir.path().string()),
      "folder");
  expectFailure(
      dir, "render " + quote((dir / "ok.toml").string()) + out + " --set output.pixel_type=half",
      "pixel_type");
}

std::unique_ptr<OIIO::ImageInput> openImage(const fs::path& p) {
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p << ": " << OIIO::geterror();
  return in;
}

std::vector<float> pixelsOf(OIIO::ImageInput& in) {
  const OIIO::ImageSpec& spec = in.spec();
  std::vector<float> px(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  EXPECT_TRUE(in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
  return px;
}

TEST(Cli, RendersTheExampleWithProvenance) {
  TempDir dir;
  const fs::path png = dir / "q.png";
  const RunResult r =
      glyphtrace("render " + quote(kExample) + " -o " + quote(png.string()) + " " + kSmall);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "--quiet printed: " << r.err;
  auto in = openImage(png);
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.width, 160);
  EXPECT_EQ(spec.height, 90);
  EXPECT_EQ(spec.nchannels, 3);
  EXPECT_EQ(spec.format, OIIO::TypeDesc::UINT8);
  EXPECT_EQ(spec.get_string_attribute("glyphtrace:version"), gt::kVersion);
  EXPECT_EQ(spec.get_string_attribute("glyphtrace:scene_sha256"),
            gt::tracer::sha256Hex(readFile(kExample)));
  EXPECT_EQ(spec.get_string_attribute("glyphtrace:seed"), "1");
  const std::string resolved = spec.get_string_attribute("glyphtrace:scene");
  // Fully resolved: overrides applied and defaults (not in the file) filled in.
  EXPECT_NE(resolved.find("width = 160"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("filter_radius"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("magnitude_max"), std::string::npos) << resolved;

  // Image statistics: glyphs cover part of a white background, and the dipole texture shows
  // both its bright and its dark pole.
  const std::vector<float> px = pixelsOf(*in);
  std::size_t background = 0, dark = 0, bright = 0, coloured = 0;
  const std::size_t n = px.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    const float r0 = px[3 * i], g0 = px[3 * i + 1], b0 = px[3 * i + 2];
    const float lum = 0.2126f * r0 + 0.7152f * g0 + 0.0722f * b0;
    if (r0 == 1.0f && g0 == 1.0f && b0 == 1.0f)
      ++background;
    else if (lum < 0.12f)
      ++dark;
    else if (lum > 0.6f)
      ++bright;
    if (std::max({r0, g0, b0}) - std::min({r0, g0, b0}) > 0.2f) ++coloured;
  }
  const double glyphFraction = 1.0 - static_cast<double>(background) / n;
  EXPECT_GT(glyphFraction, 0.10);
  EXPECT_LT(glyphFraction, 0.90);
  EXPECT_GT(dark, n / 200) << "no dark dipole poles";
  EXPECT_GT(bright, n / 200) << "no bright dipole poles";
  EXPECT_GT(coloured, n / 50) << "colormap not visible";
}

TEST(Cli, ExrCarriesDepthNormalAoAndId) {
  TempDir dir;
  const fs::path exr = dir / "q.exr";
  const RunResult r =
      glyphtrace("render " + quote(kExample) + " -o " + quote(exr.string()) + " " + kSmall);
  ASSERT_EQ(r.code, 0) << r.err;
  auto in = openImage(exr);
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<std::string> names(spec.channelnames.begin(), spec.channelnames.end());
  for (const char* c : {"R", "G", "B", "Z", "N.x", "N.y", "N.z", "AO", "id"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), c), names.end()) << c;
  }
  auto channel = [&](const char* name) {
    return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const int idc = channel("id");
  EXPECT_EQ(spec.channelformat(idc), OIIO::TypeDesc::UINT32);
  EXPECT_EQ(spec.channelformat(channel("R")), OIIO::TypeDesc::HALF);
  EXPECT_FALSE(spec.get_string_attribute("glyphtrace:scene").empty());

  const int nc = spec.nchannels;
  std::vector<float> f(static_cast<std::size_t>(spec.width) * spec.height * nc);
  ASSERT_TRUE(in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, f.data()));
  std::vector<std::uint32_t> ids(static_cast<std::size_t>(spec.width) * spec.height);
  ASSERT_TRUE(in->read_image(0, 0, idc, idc + 1, OIIO::TypeDesc::UINT32, ids.data()));
  std::size_t hits = 0, occluded = 0, background = 0;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const float* p = &f[i * nc];
    const float ao = p[channel("AO")];
    EXPECT_GE(ao, 0.0f);
    EXPECT_LE(ao, 1.0f);
    if (ids[i] == 0xffffffffu) {
      ++background;
      EXPECT_TRUE(std::isinf(p[channel("Z")]));
      continue;
    }
    ++hits;
    EXPECT_TRUE(std::isfinite(p[channel("Z")]) && p[channel("Z")] > 0.0f);
    const float nl =
        std::sqrt(p[channel("N.x")] * p[channel("N.x")] + p[channel("N.y")] * p[channel("N.y")] +
                  p[channel("N.z")] * p[channel("N.z")]);
    EXPECT_NEAR(nl, 1.0f, 2e-3f);  // half precision
    occluded += ao < 0.95f;
  }
  EXPECT_GT(hits, ids.size() / 10);
  EXPECT_GT(background, ids.size() / 10);
  EXPECT_GT(occluded, hits / 20) << "AO shows no occlusion at all";
}

TEST(Cli, TransparentAnd16BitFormats) {
  TempDir dir;
  const fs::path png = dir / "t.png";
  ASSERT_EQ(glyphtrace("render " + quote(kExample) + " -o " + quote(png.string()) + " " + kSmall +
                       " --set output.transparent=true --set output.pixel_type=uint16")
                .code,
            0);
  auto in = openImage(png);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().nchannels, 4);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::UINT16);
  const std::vector<float> px = pixelsOf(*in);
  EXPECT_EQ(px[3], 0.0f) << "top-left corner should be transparent background";
  float maxAlpha = 0;
  for (std::size_t i = 3; i < px.size(); i += 4) maxAlpha = std::max(maxAlpha, px[i]);
  EXPECT_EQ(maxAlpha, 1.0f);

  const fs::path tif = dir / "t.tif";
  ASSERT_EQ(
      glyphtrace("render " + quote(kExample) + " -o " + quote(tif.string()) + " " + kSmall).code,
      0);
  auto tin = openImage(tif);
  ASSERT_TRUE(tin);
  EXPECT_EQ(tin->spec().format, OIIO::TypeDesc::UINT16);
  const std::string desc = tin->spec().get_string_attribute("ImageDescription");
  EXPECT_NE(desc.find(gt::tracer::sha256Hex(readFile(kExample))), std::string::npos);
  EXPECT_NE(desc.find("[glyphs]"), std::string::npos);
}

TEST(Cli, SameImageForAnyThreadCountAndTileSize) {
  TempDir dir;
  const fs::path out = dir / "r.png";
  const std::string base =
      "render " + quote(kExample) + " -o " + quote(out.string()) + " " + kSmall;
  ASSERT_EQ(glyphtrace(base + " --threads 1 --tile-size 16").code, 0);
  const std::string first = readFile(out);
  ASSERT_EQ(glyphtrace(base + " --threads 2 --tile-size 7").code, 0);
  EXPECT_EQ(readFile(out), first) << "file bytes differ between thread counts / tile sizes";
  ASSERT_EQ(glyphtrace(base + " --threads 2 --tile-size 64").code, 0);
  EXPECT_EQ(readFile(out), first);
}

TEST(Cli, EachFrameOfASequenceIsTheStillOfItsTimestep) {
  TempDir dir;
  // Displacement and acceleration exercise the filter chain's caches, which a sequence reuses
  // from frame to frame and a still builds from nothing.
  const std::string filters =
      " --set filters.orientation=acceleration --set filters.displace=2e6 --set "
      "data.time_step=0.02 ";
  const std::string pattern = (dir / "f_%04d.png").string();
  const RunResult seq = glyphtrace("render " + quote(kExample) + " -o " + quote(pattern) +
                                   " --frames 30:34:2 --width 96 --height 54 --samples 2 "
                                   "--set lighting.ao.samples=2" +
                                   filters);
  ASSERT_EQ(seq.code, 0) << seq.err;
  EXPECT_NE(seq.err.find("frame 2 of 3: timestep 32"), std::string::npos) << seq.err;
  for (const char* name : {"f_0030.png", "f_0032.png", "f_0034.png"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  EXPECT_FALSE(fs::exists(dir / "f_0031.png"));
  // The still goes to the frame's own path: the output file is part of the provenance.
  const std::string frame32 = readFile(dir / "f_0032.png");
  const fs::path still = dir / "f_0032.png";
  const RunResult one = glyphtrace("render " + quote(kExample) + " -o " + quote(still.string()) +
                                   " --width 96 --height 54 --samples 2 --quiet --set "
                                   "lighting.ao.samples=2 --set data.timestep=32" +
                                   filters);
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_EQ(readFile(still), frame32)
      << "frame 32 of the sequence differs from the still at timestep 32";
  EXPECT_NE(readFile(dir / "f_0030.png"), readFile(dir / "f_0032.png"));
}

TEST(Cli, FrameRangesAndPatternsAreChecked) {
  TempDir dir;
  const std::string out = quote((dir / "out.png").string());
  expectFailure(dir, "render " + quote(kExample) + " -o " + out + " --frames 0:3 --quiet",
                "has no frame number", "out_%04d.png");
  expectFailure(dir, "render " + quote(kExample) + " -o " + out + " --frames 5:2 --quiet",
                "--frames", "A <= B");
  expectFailure(dir, "render " + quote(kExample) + " -o " + out + " --frames 1:x --quiet",
                "--frames", "whole numbers");
}

TEST(Cli, RawFileSeriesRendersAndReportsBadData) {
  TempDir dir;
  // A 6 x 4 x 3 grid, 5 timesteps back to back, float32 little-endian, components interleaved:
  // v = (1 + t) * (i - 2.5, j - 1.5, 1), with one NaN point.
  constexpr int nx = 6, ny = 4, nz = 3, nt = 5;
  std::vector<float> values;
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const float f = 1.0f + static_cast<float>(t);
          values.push_back(f * (static_cast<float>(i) - 2.5f));
          values.push_back(f * (static_cast<float>(j) - 1.5f));
          values.push_back(i == 0 && j == 0 && k == 0 ? NAN : f);
        }
  {
    std::ofstream bin(dir / "v.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(values.data()),
              static_cast<std::streamsize>(values.size() * sizeof(float)));
  }
  writeFile(dir / "raw.toml",
            "[output]\nwidth = 64\nheight = 48\nsamples = 1\n[data]\nsource = \"raw\"\n"
            "file = \"v.bin\"\ndims = [6, 4, 3]\n[glyphs]\nshape = \"arrow\"\nauto_range = "
            "\"series\"\n[lighting.ao]\nsamples = 2\n");
  const std::string scene = quote((dir / "raw.toml").string());
  const RunResult seq = glyphtrace("render " + scene + " -o " +
                                   quote((dir / "r_%02d.png").string()) + " --frames 0:4");
  ASSERT_EQ(seq.code, 0) << seq.err;
  EXPECT_NE(seq.err.find("skipped 1 data points with NaN or Inf values"), std::string::npos)
      << seq.err;
  const std::string frame3 = readFile(dir / "r_03.png");
  const RunResult still =
      glyphtrace("render " + scene + " -o " + quote((dir / "r_03.png").string()) +
                 " --quiet --set data.timestep=3");
  ASSERT_EQ(still.code, 0) << still.err;
  EXPECT_EQ(readFile(dir / "r_03.png"), frame3);
  // Past the end of the series: named, and nothing written.
  expectFailure(dir,
                "render " + scene + " -o " + quote((dir / "out.png").string()) +
                    " --quiet --set data.timestep=5",
                "data.timestep: 5 is past the last timestep; allowed: 0 to 4");
  // A file one value short is named with its size.
  values.pop_back();
  {
    std::ofstream bin(dir / "v.bin", std::ios::binary | std::ios::trunc);
    bin.write(reinterpret_cast<const char*>(values.data()),
              static_cast<std::streamsize>(values.size() * sizeof(float)));
  }
  expectFailure(dir, "render " + scene + " -o " + quote((dir / "out.png").string()) + " --quiet",
                "v.bin");
}

TEST(Cli, ColorbarIsCompositedAndWrittenAsSvg) {
  TempDir dir;
  const fs::path plain = dir / "plain.png";
  const fs::path legend = dir / "legend.png";
  const fs::path svg = dir / "legend.svg";
  // Big enough that the legend's minimum pixel sizes leave the far corner free.
  const std::string base = "render " + quote(kExample) +
                           " --width 480 --height 320 --samples 1 --set lighting.ao.samples=1 "
                           "--quiet";
  ASSERT_EQ(glyphtrace(base + " -o " + quote(plain.string())).code, 0);
  const RunResult r =
      glyphtrace(base + " -o " + quote(legend.string()) + " --set colorbar.enabled=true" +
                 " --set colorbar.corner=bottom-left --set 'colorbar.units=\"m/s\"' --set " +
                 quote("colorbar.svg=\"" + svg.string() + "\""));
  ASSERT_EQ(r.code, 0) << r.err;
  // The legend changes the bottom-left corner and leaves the top-right one alone.
  auto a = openImage(plain);
  auto b = openImage(legend);
  ASSERT_TRUE(a && b);
  const std::vector<float> pa = pixelsOf(*a);
  const std::vector<float> pb = pixelsOf(*b);
  const int w = a->spec().width, h = a->spec().height, c = a->spec().nchannels;
  const auto differs = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x)
        for (int k = 0; k < c; ++k) {
          const std::size_t i = (static_cast<std::size_t>(y) * w + x) * c + k;
          if (pa[i] != pb[i]) return true;
        }
    return false;
  };
  EXPECT_TRUE(differs(0, h / 2, w / 4, h));
  EXPECT_FALSE(differs(w / 2, 0, w, h / 3));
  const std::string text = readFile(svg);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("m/s"), std::string::npos);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
}

// The legend's text depends on the font file alone (annotate/text.h): a fontconfig setup that
// maps "DejaVu Sans" to DejaVu Serif and switches antialiasing off and full hinting on, as a
// user's ~/.config/fontconfig might, leaves every pixel as it was.
TEST(Cli, ColorbarIgnoresTheUsersFontconfig) {
  TempDir dir;
  const fs::path conf = dir / "fonts.conf";
  std::ofstream(conf) << R"(<?xml version="1.0"?>
<!DOCTYPE fontconfig SYSTEM "urn:fontconfig:fonts.dtd">
<fontconfig>
  <dir>/usr/share/fonts</dir>
  <match target="pattern">
    <test name="family"><string>DejaVu Sans</string></test>
    <edit name="family" mode="assign" binding="strong"><string>DejaVu Serif</string></edit>
  </match>
  <match target="font">
    <edit name="antialias" mode="assign"><bool>false</bool></edit>
    <edit name="hinting" mode="assign"><bool>true</bool></edit>
    <edit name="hintstyle" mode="assign"><const>hintfull</const></edit>
    <edit name="rgba" mode="assign"><const>rgb</const></edit>
  </match>
</fontconfig>
)";
  const std::string args =
      " render " + quote(kExample) +
      " --width 320 --height 240 --samples 1 --set lighting.ao.samples=1"
      " --set colorbar.enabled=true --set 'colorbar.units=\"m/s\"' --quiet -o ";
  const fs::path mine = dir / "mine.png", theirs = dir / "theirs.png";
  ASSERT_EQ(glyphtrace(args + quote(mine.string())).code, 0);
  const RunResult r = gt::test::run("FONTCONFIG_FILE=" + quote(conf.string()) +
                                    " XDG_CONFIG_HOME=" + quote(dir.path().string()) + " " +
                                    GT_BINARY + args + quote(theirs.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  auto a = openImage(mine);
  auto b = openImage(theirs);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(pixelsOf(*a), pixelsOf(*b));
}

// A context block is drawn; one that cannot be built fails before any pixel, naming its key.
TEST(Cli, ContextObjectsRenderAndTheirMistakesAreNamed) {
  TempDir dir;
  const std::string base =
      "[output]\nwidth = 32\nheight = 24\nsamples = 1\n[data]\ndims = [8, 6, 5]\n"
      "[lighting.ao]\nsamples = 2\n";
  writeFile(dir / "ctx.toml", base +
                                  "[[context.isosurface]]\nvalue = 0.001\nopacity = 0.5\n"
                                  "[context.box]\n[lighting.fog]\n");
  const RunResult ok = glyphtrace("render " + quote((dir / "ctx.toml").string()) + " -o " +
                                  quote((dir / "out.png").string()) + " --quiet");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(dir / "out.png"));
  TempDir badDir;
  writeFile(badDir / "bad.toml", base + "[[context.slice]]\naxis = \"x\"\nposition = 1e9\n");
  expectFailure(badDir,
                "render " + quote((badDir / "bad.toml").string()) + " -o " +
                    quote((badDir / "bad.png").string()) + " --quiet",
                "context.slice[0].position: 1000000000.000000 is outside the grid");
}

TEST(Cli, PlainProgressLinesWhenNotATerminal) {
  TempDir dir;
  const RunResult r =
      glyphtrace("render " + quote(kExample) + " -o " + quote((dir / "p.png").string()) +
                 " --width 160 --height 90 --samples 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("render: 100.0%"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rays/s"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "terminal bar drawn into a pipe";
}

// On a terminal the progress is a bar redrawn in place. `script` gives the child a pty.
TEST(Cli, ProgressBarOnATerminal) {
  ASSERT_EQ(std::system("command -v script >/dev/null 2>&1"), 0)
      << "no script(1) (Debian: bsdutils); run scripts/install-deps.sh";
  TempDir dir;
  const std::string inner = std::string(GT_BINARY) + " render " + quote(kExample) + " -o " +
                            quote((dir / "p.png").string()) +
                            " --width 160 --height 90 --samples 1";
  const std::string cmd = "script -qec " + quote(inner) + " /dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  ASSERT_EQ(pclose(pipe), 0) << out;
  EXPECT_NE(out.find('\r'), std::string::npos) << out;
  EXPECT_NE(out.find("] 100.0%"), std::string::npos) << out;
  EXPECT_NE(out.find("ETA"), std::string::npos) << out;
  EXPECT_EQ(out.find("render: 100.0% ("), std::string::npos) << "plain lines on a terminal";
}

// Interrupted, a render leaves no image (partial or temporary), only its checkpoint
// (tests/test_wall_prints.cpp resumes one).
TEST(Cli, InterruptLeavesNoImage) {
  TempDir dir;
  const fs::path out = dir / "big.png";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string outArg = out.string();
    execl(GT_BINARY, GT_BINARY, "render", kExample.c_str(), "-o", outArg.c_str(), "--quiet",
          "--samples", "64", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Interrupt once the render is under way (its checkpoint exists), however slow the start on
  // a loaded machine; a fixed delay raced the scene loading.
  const fs::path checkpoint = dir / "big.png.gtcheckpoint";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  bool exited = false;
  while (!fs::exists(checkpoint) && std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(exited) << "the render ended before it could be interrupted";
  ASSERT_TRUE(fs::exists(checkpoint)) << "the render did not start within two minutes";
  kill(pid, SIGINT);
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(dir.fileCount(), 1u);
  EXPECT_TRUE(fs::exists(dir / "big.png.gtcheckpoint"));
}

}  // namespace

namespace {

// The gallery: 7 shapes (rows) × 5 textures (columns). Every cell shows glyphs, and differs from
// its neighbours, except that squares are one flat colour by design (§2.1.1), so the square row
// repeats along itself.
TEST(Cli, GalleryCellsAreFilledAndDistinct) {
  TempDir dir;
  const fs::path png = dir / "gallery.png";
  constexpr int kCell = 48, kCols = 5, kRows = 7, kSquareRow = 5;
  const RunResult r = glyphtrace("gallery -o " + quote(png.string()) + " --cell " +
                                 std::to_string(kCell) + " --samples 1 --ao-samples 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  auto in = openImage(png);
  ASSERT_TRUE(in);
  ASSERT_EQ(in->spec().width, kCols * kCell);
  ASSERT_EQ(in->spec().height, kRows * kCell);
  const std::vector<float> px = pixelsOf(*in);
  const int w = kCols * kCell;
  auto cellPixel = [&](int row, int col, int x, int y, int c) {
    return px[(static_cast<std::size_t>(row * kCell + y) * w + col * kCell + x) * 3 + c];
  };
  auto difference = [&](int r0, int c0, int r1, int c1) {
    double sum = 0.0;
    for (int y = 0; y < kCell; ++y)
      for (int x = 0; x < kCell; ++x)
        for (int c = 0; c < 3; ++c)
          sum += std::abs(cellPixel(r0, c0, x, y, c) - cellPixel(r1, c1, x, y, c));
    return sum / (kCell * kCell * 3);
  };
  for (int row = 0; row < kRows; ++row) {
    for (int col = 0; col < kCols; ++col) {
      int covered = 0;
      for (int y = 0; y < kCell; ++y)
        for (int x = 0; x < kCell; ++x)
          covered += cellPixel(row, col, x, y, 0) < 0.99f || cellPixel(row, col, x, y, 2) < 0.99f;
      EXPECT_GT(covered, kCell * kCell / 200) << "empty cell " << row << "," << col;
      if (col + 1 < kCols && row != kSquareRow) {
        EXPECT_GT(difference(row, col, row, col + 1), 1e-3) << row << "," << col << " vs right";
      }
      if (row + 1 < kRows) {
        EXPECT_GT(difference(row, col, row + 1, col), 1e-3) << row << "," << col << " vs below";
      }
    }
  }
}

}  // namespace
