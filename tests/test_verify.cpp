// `glyphtrace verify` end to end, and the data-file list behind it (scene/data_files.h): a fresh
// image verifies, in every format; a changed or missing data file, an edited pixel and a resized
// image are reported, naming the file, the tile and the pixel.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <OpenImageIO/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "cli_support.h"
#include "scene/data_files.h"
#include "scene/scene_parser.h"
#include "tracer/sha256.h"
#include "tracer/verify.h"

namespace fs = std::filesystem;

namespace {

using gt::test::glyphtrace;
using gt::test::quote;
using gt::test::readFile;
using gt::test::RunResult;
using gt::test::TempDir;

void writeBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

// The grid of the test data: small, so a render takes milliseconds.
constexpr int kNx = 6, kNy = 5, kNz = 4;

// One timestep of a raw float32 little-endian vector grid (components interleaved), varied
// with `phase` so that timesteps differ.
std::string rawGrid(float phase = 0.0f, int components = 3, int nz = kNz) {
  std::vector<float> v;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        v.push_back(std::sin(static_cast<float>(i) + 0.3f * static_cast<float>(j) + phase));
        if (components == 1) continue;
        v.push_back(std::cos(0.7f * static_cast<float>(j) + static_cast<float>(k)));
        v.push_back(0.2f * static_cast<float>(k) - 0.3f + 0.1f * static_cast<float>(i) + phase);
      }
  return {reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float)};
}

// 64 × 48 pixels in 32-pixel tiles: four tiles, (0,0)-(32,32), (32,0)-(64,32), (0,32)-(32,48),
// (32,32)-(64,48).
std::string sceneText(const std::string& extra = "") {
  return "format = 1\nseed = 3\n"
         "[output]\nwidth = 64\nheight = 48\nsamples = 2\n"
         "[data]\nsource = \"raw\"\nfile = \"v.bin\"\ndims = [6, 5, 4]\n"
         "[lighting.ao]\nsamples = 2\n" +
         extra;
}

// A scene and its data file in `dir`, rendered to `image` with `sets` (--set KEY=VALUE ...).
void renderInto(const TempDir& dir, const fs::path& image, const std::string& sets = "",
                const std::string& extra = "") {
  writeBytes(dir / "v.bin", rawGrid());
  writeBytes(dir / "s.toml", sceneText(extra));
  // output.file rather than -o, so that the pixel type and tiling are checked against it.
  // Appended, not "\"" + ...: GCC 12 warns (-Wrestrict, a known false positive) on that chain.
  std::string file = "\"";
  file.append(image.string()).append("\"");
  const RunResult r = glyphtrace("render " + quote((dir / "s.toml").string()) +
                                 " --quiet --set output.file=" + quote(file) + " " + sets);
  ASSERT_EQ(r.code, 0) << r.err;
}

RunResult verify(const fs::path& image, const std::string& args = "") {
  return glyphtrace("verify " + quote(image.string()) + " " + args);
}

bool has(const std::string& text, const std::string& needle) {
  return text.find(needle) != std::string::npos;
}

// Reads `image` as stored (native types, unassociated alpha), lets `edit` change its spec and
// pixels, and writes the result to `to` with that spec: every attribute, so the provenance
// stays, and the same layout (tiles too) unless `edit` changes it.
void rewriteImage(const fs::path& image, const fs::path& to,
                  const std::function<void(OIIO::ImageSpec&, std::vector<unsigned char>&)>& edit) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(image.string(), &config);
  ASSERT_TRUE(in) << OIIO::geterror();
  OIIO::ImageSpec spec = in->spec();
  std::vector<unsigned char> pixels(spec.image_bytes(true));
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UNKNOWN, pixels.data()));
  in->close();
  edit(spec, pixels);
  const fs::path tmp = to.parent_path() / ("rewritten" + to.extension().string());
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(tmp.string());
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(tmp.string(), spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UNKNOWN, pixels.data())) << out->geterror();
  ASSERT_TRUE(out->close());
  fs::rename(tmp, to);
}

// Changes one channel of one pixel of `image` in place.
void editPixel(const fs::path& image, int x, int y, const std::string& channel) {
  rewriteImage(image, image, [&](OIIO::ImageSpec& spec, std::vector<unsigned char>& pixels) {
    int c = 0;
    std::size_t offset = 0;
    while (c < spec.nchannels && spec.channelnames[c] != channel)
      offset += spec.channelformat(c++).size();
    ASSERT_LT(c, spec.nchannels) << channel;
    unsigned char* p = pixels.data() +
                       (static_cast<std::size_t>(y) * spec.width + x) * spec.pixel_bytes(true) +
                       offset;
    if (spec.channelformat(c) == OIIO::TypeDesc::HALF) {
      half h;
      std::memcpy(&h, p, sizeof h);
      h = static_cast<float>(h) > 0.5f ? half(0.0f) : half(1.0f);
      std::memcpy(p, &h, sizeof h);
    } else {
      // The top bit of an 8-bit code; the low byte of a 16-bit code or of a float's mantissa
      // (the smallest change a float can show).
      p[0] ^= 0x80;
    }
  });
}

struct Format {
  const char* name;
  const char* file;
  const char* sets;
};

class VerifyFormat : public ::testing::TestWithParam<Format> {};

TEST_P(VerifyFormat, AFreshImageIsIdenticalInFullAndSampled) {
  TempDir dir("glyphtrace-verify");
  const fs::path image = dir / GetParam().file;
  renderInto(dir, image, GetParam().sets);
  const RunResult full = verify(image);
  EXPECT_EQ(full.code, 0) << full.err;
  EXPECT_TRUE(has(full.err, "identical")) << full.err;
  EXPECT_TRUE(has(full.err, "data: 1 file unchanged")) << full.err;

  const RunResult sampled = verify(image, "--sample 2 --seed 7 --threads 2");
  EXPECT_EQ(sampled.code, 0) << sampled.err;
  EXPECT_TRUE(has(sampled.err, "identical (2 of ")) << sampled.err;
  EXPECT_TRUE(has(sampled.err, "drawn with --seed 7")) << sampled.err;
}

TEST_P(VerifyFormat, AnEditedPixelNamesItsTileAndPosition) {
  TempDir dir("glyphtrace-verify");
  const fs::path image = dir / GetParam().file;
  renderInto(dir, image, GetParam().sets);
  // Pixel (40, 20) lies in the second tile of the first row of 32-pixel tiles (16-pixel tiles
  // for the tiled files: the file's own tiles).
  const bool tiled = has(GetParam().sets, "tiled=true");
  editPixel(image, 40, 20, "G");
  const RunResult r = verify(image, "--quiet");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, tiled ? "differs: tile (32,16)-(48,32)" : "differs: tile (32,0)-(64,32)"))
      << r.err;
  EXPECT_TRUE(has(r.err, "channel G at pixel (40,20): file ")) << r.err;
  EXPECT_FALSE(has(r.err, "identical")) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Formats, VerifyFormat,
    ::testing::Values(Format{"png", "v.png", ""},
                      Format{"png16alpha", "v.png",
                             "--set output.pixel_type=uint16 --set output.transparent=true"},
                      Format{"tiff16", "v.tif", ""},
                      Format{"tiff16alpha", "v.tiff", "--set output.transparent=true"},
                      Format{"exr", "v.exr", ""},
                      Format{"exrTiledFloatAlpha", "v.exr",
                             "--set output.pixel_type=float --set output.transparent=true "
                             "--set output.tiled=true --set output.tile_size=16"}),
    [](const ::testing::TestParamInfo<Format>& info) { return std::string(info.param.name); });

// A --sample whose first tile lies rows past the render's window of two rows of tiles: the
// window starts at the first tile drawn (the tiles before it are skipped, not waited for).
TEST(Verify, ASampleFarBelowTheFirstRowIsReached) {
  TempDir dir("glyphtrace-verify");
  const fs::path image = dir / "v.png";
  renderInto(dir, image, "--set output.tile_size=8");  // 8 x 6 tiles: the window is 16 of 48
  std::uint64_t seed = 1;
  while (gt::tracer::drawTiles(48, 2, seed).front() < 24) ++seed;
  const RunResult r = verify(image, "--sample 2 --threads 2 --seed " + std::to_string(seed));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "identical (2 of 48 tiles re-rendered)")) << r.err;
}

// A tiled file is read a row of file tiles at a time, including the partial tiles at its right
// and bottom edges when the size is not a multiple of the tile.
TEST(Verify, TiledFilesWithPartialEdgeTiles) {
  for (const char* name : {"t.tif", "t.exr"}) {
    for (const char* size : {"", " --set output.width=70 --set output.height=50"}) {
      TempDir dir("glyphtrace-verify");
      const fs::path image = dir / name;
      renderInto(dir, image,
                 std::string("--set output.tiled=true --set output.tile_size=16") + size);
      const RunResult r = verify(image);
      EXPECT_EQ(r.code, 0) << name << size << ": " << r.err;
      EXPECT_TRUE(has(r.err, "identical")) << name << size << ": " << r.err;
    }
  }
}

TEST(Verify, AChangedDataFileIsReportedAndNothingIsRendered) {
  TempDir dir("glyphtrace-verify");
  const fs::path image = dir / "v.png";
  renderInto(dir, image);
  const std::string before = gt::tracer::sha256FileHex(dir / "v.bin");
  std::string bytes = readFile(dir / "v.bin");
  bytes[bytes.size() / 2] ^= 1;
  writeBytes(dir / "v.bin", bytes);
  const RunResult r = verify(image);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, (dir / "v.bin").string() + ": changed (sha256 was " + before + ", now " +
                             gt::tracer::sha256FileHex(dir / "v.bin") + ")"))
      << r.err;
  EXPECT_FALSE(has(r.err, "tiles:")) << "rendered despite a changed input: " << r.err;
  EXPECT_FALSE(has(r.err, "identical")) << r.err;
}

TEST(Verify, AMissingDataFileIsReported) {
  TempDir dir("glyphtrace-verify");
  const fs::path image = dir / "v.tif";
  renderInto(dir, image);
  fs::remove(dir / "v.bin");
  const RunResult r = verify(image);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, (dir / "v.bin").string() + ": missing")) << r.err;
}

TEST(Verify, TheImageRecordsItsDataFilesAsSha256sumLines) {
  TempDir dir("glyphtrace-verify");
  const fs::path image = dir / "v.png";
  renderInto(dir, image);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(image.string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().get_string_attribute("glyphtrace:data_files"),
            gt::tracer::sha256FileHex(dir / "v.bin") + "  " + (dir / "v.bin").string());
}

TEST(Verify, ALegendIsPartOfTheComparison) {
  TempDir dir("glyphtrace-verify");
  const fs::path image = dir / "legend.png";
  renderInto(dir, image, "", "[colorbar]\ntitle = \"|v|\"\n");
  const RunResult r = verify(image);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "identical")) << r.err;
}

TEST(Verify, AResizedImageDiffersInSize) {
  TempDir dir("glyphtrace-verify");
  const fs::path image = dir / "v.png";
  renderInto(dir, image);
  const fs::path cropped = dir / "cropped.png";
  rewriteImage(image, cropped, [](OIIO::ImageSpec& spec, std::vector<unsigned char>&) {
    spec.height -= 1;  // the first rows, with every attribute
    spec.full_height = spec.height;
  });
  const RunResult r = verify(cropped);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "differs: the image is 64x47 pixels; the resolved scene makes 64x48"))
      << r.err;
}

// The GL preview and compare figures carry provenance too, but no render can match them.
TEST(Verify, APreviewImageIsNotReRendered) {
  TempDir dir("glyphtrace-verify");
  const fs::path image = dir / "v.exr";
  renderInto(dir, image);
  rewriteImage(image, image, [](OIIO::ImageSpec& spec, std::vector<unsigned char>&) {
    spec.attribute("glyphtrace:renderer", "preview (test)");
  });
  const RunResult r = verify(image);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "glyphtrace: error: " + image.string() + ": made by preview (test)"))
      << r.err;
}

TEST(Verify, AnImageWithoutProvenanceIsAnError) {
  TempDir dir("glyphtrace-verify");
  const fs::path plain = dir / "plain.png";
  OIIO::ImageSpec spec(4, 4, 3, OIIO::TypeDesc::UINT8);
  std::vector<unsigned char> pixels(spec.image_bytes(), 0);
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(plain.string());
  ASSERT_TRUE(out && out->open(plain.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
  ASSERT_TRUE(out->close());
  const RunResult r = verify(plain);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "glyphtrace: error: " + plain.string() + ": not a glyphtrace image"))
      << r.err;

  EXPECT_EQ(verify(dir / "none.png").code, 2);  // no such file: bad usage
  EXPECT_EQ(verify(plain, "--sample 0").code, 2);
}

// ------------------------------------------------------------------------------ data files

class DataFiles : public ::testing::Test {
 protected:
  static constexpr int kSteps = 5;
  void SetUp() override {
    for (int k = 0; k < kSteps; ++k)
      writeBytes(dir_ / ("v_" + std::to_string(k) + ".bin"), rawGrid(static_cast<float>(k)));
  }
  // The files the frame at `timestep` reads, as names relative to the folder.
  std::vector<std::string> filesFor(const std::string& body, int timestep = 2) {
    const gt::scene::Scene s = gt::scene::parseScene(
        "format = 1\n[data]\nsource = \"raw\"\ndims = [6, 5, 4]\ntimestep = " +
            std::to_string(timestep) + "\n" + body,
        "test.toml", {}, dir_.path());
    std::vector<std::string> names;
    for (const fs::path& p : gt::scene::dataFilesOf(s)) {
      EXPECT_TRUE(p.is_absolute()) << p;
      names.push_back(p.lexically_relative(dir_.path()).string());
    }
    return names;
  }
  using Names = std::vector<std::string>;
  TempDir dir_{"glyphtrace-verify"};
};

TEST_F(DataFiles, TheFrameAndTheTimestepsItsFiltersRead) {
  const std::string series = "file = \"v_%d.bin\"\n";
  EXPECT_EQ(filesFor(series), (Names{"v_2.bin"}));
  EXPECT_EQ(filesFor(series + "[filters]\norientation = \"acceleration\"\n"),
            (Names{"v_1.bin", "v_2.bin", "v_3.bin"}));
  // One-sided at the ends, as the filter is.
  EXPECT_EQ(filesFor(series + "[filters]\norientation = \"acceleration\"\n", 0),
            (Names{"v_0.bin", "v_1.bin"}));
  EXPECT_EQ(filesFor(series + "[filters]\norientation = \"displacement\"\n"),
            (Names{"v_0.bin", "v_1.bin", "v_2.bin"}));
  EXPECT_EQ(filesFor(series + "[filters]\ndisplace = 2.0\n", 3),
            (Names{"v_0.bin", "v_1.bin", "v_2.bin", "v_3.bin"}));
  EXPECT_EQ(filesFor(series + "[glyphs]\nscale = \"linear_history\"\n"),
            (Names{"v_0.bin", "v_1.bin", "v_2.bin"}));
  EXPECT_EQ(filesFor(series + "[glyphs]\nscale = \"orientation_difference\"\n"),
            (Names{"v_1.bin", "v_2.bin"}));
  EXPECT_EQ(filesFor(series + "[glyphs]\nauto_range = \"series\"\n"),
            (Names{"v_0.bin", "v_1.bin", "v_2.bin", "v_3.bin", "v_4.bin"}));
}

TEST_F(DataFiles, FilesHoldingSeveralTimestepsAndOnePerComponent) {
  // Two timesteps per file: timestep 3 is the second of m_1.bin, and its neighbours 2 and 4 lie
  // in m_1.bin and m_2.bin.
  for (int f = 0; f < 3; ++f)
    writeBytes(dir_ / ("m_" + std::to_string(f) + ".bin"), rawGrid(0.0f) + rawGrid(1.0f));
  EXPECT_EQ(filesFor("file = \"m_%d.bin\"\n", 3), (Names{"m_1.bin"}));
  EXPECT_EQ(filesFor("file = \"m_%d.bin\"\n[filters]\norientation = \"acceleration\"\n", 3),
            (Names{"m_1.bin", "m_2.bin"}));
  // One scalar file per component, each its own series.
  for (const char* c : {"x", "y", "z"})
    for (int k = 0; k < 2; ++k)
      writeBytes(dir_ / (std::string(c) + "_" + std::to_string(k) + ".bin"), rawGrid(0.0f, 1));
  EXPECT_EQ(filesFor("files = [\"x_%d.bin\", \"y_%d.bin\", \"z_%d.bin\"]\n", 1),
            (Names{"x_1.bin", "y_1.bin", "z_1.bin"}));
}

TEST_F(DataFiles, ContextPlanesAddTheirFiles) {
  // A map image and a fault series (nx × ny × 1 scalars) beside the data.
  writeBytes(dir_ / "map.png", readFile(dir_ / "v_0.bin"));  // only its name matters here
  for (int k = 0; k < 3; ++k)
    writeBytes(dir_ / ("f_" + std::to_string(k) + ".bin"), rawGrid(0.0f, 1, 1));
  const std::string planes =
      "file = \"v_%d.bin\"\n"
      "[[context.plane]]\nkind = \"map\"\nimage = \"map.png\"\n"
      "[[context.plane]]\nkind = \"fault\"\n"
      "[context.plane.data]\nsource = \"raw\"\nfile = \"f_%d.bin\"\ncomponents = 1\n"
      "dims = [6, 5, 1]\n";
  // The fault shows its timestep nearest the frame's time, held at its last outside its series.
  EXPECT_EQ(filesFor(planes, 1), (Names{"v_1.bin", "map.png", "f_1.bin"}));
  EXPECT_EQ(filesFor(planes, 4), (Names{"v_4.bin", "map.png", "f_2.bin"}));
}

TEST_F(DataFiles, TheAnalyticQuakeReadsNone) {
  const gt::scene::Scene s = gt::scene::parseScene("format = 1\n", "quake.toml");
  EXPECT_TRUE(gt::scene::dataFilesOf(s).empty());
}

}  // namespace
