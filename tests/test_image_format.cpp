// tracer/image_output.h's one description of a file: for every format, pixel type, alpha and
// tiling, the file ImageWriter writes has the channels pixelLayoutFor names, each channel's bytes
// where the layout puts them in encodeForFile's pixel, and readMetadata gives back the metadata
// written (TIFF through its ImageDescription block, the others through glyphtrace:* attributes).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "tracer/image_output.h"

namespace gt::tracer {
namespace {
namespace fs = std::filesystem;
using scene::PixelType;

struct Case {
  const char* name;
  const char* extension;
  PixelType type;
  bool transparent;
  bool tiled;
};

class ImageFormatRoundTrip : public ::testing::TestWithParam<Case> {};

// Varied pixels: colours with coverage, depths with the background's +inf, ids with -1.
TileBuffer tileOf(const TileRect& r, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  TileBuffer tile{r, {}};
  for (int i = 0; i < r.area(); ++i) {
    PixelResult p{};
    const float a = u(rng);
    p.rgba = {a * u(rng), a * u(rng), a * u(rng), a};
    const bool background = u(rng) < 0.2f;
    p.depth = background ? std::numeric_limits<float>::infinity() : 100.0f * u(rng);
    p.normal = background ? glm::vec3(0.0f) : glm::vec3(u(rng), -u(rng), u(rng));
    p.ao = u(rng);
    p.id = background ? kBackgroundId : static_cast<std::uint32_t>(rng() % 100000);
    tile.pixels.push_back(p);
  }
  return tile;
}

TEST_P(ImageFormatRoundTrip, TheFileIsWhatTheLayoutAndMetadataSay) {
  const Case& c = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("gt-image-format-" + std::string(c.name));
  fs::create_directories(dir);
  const fs::path path = dir / (std::string("image") + c.extension);
  constexpr int kWidth = 40, kHeight = 35, kTile = 16;

  OutputOptions options;
  options.pixelType = c.type;
  options.transparent = c.transparent;
  options.tiled = c.tiled;
  options.tileSize = kTile;
  ImageMetadata written;
  written.version = "9.8.7-test";
  written.sceneSha256 = std::string(64, 'a');
  written.resolvedScene = "format = 1\n[output]\nwidth = 40\n# a = b, and a blank line:\n\nx = 1";
  written.seed = 18446744073709551615ull;  // the largest seed, as text and back
  written.extra = {{"frame", "12"},
                   {kDataFilesKey, std::string(64, 'b') + "  /data/a = b.raw\n" +
                                       std::string(64, 'c') + "  /data/two words.raw"},
                   {kRendererKey, "test renderer"}};
  written.timestamp = 1700000000;

  std::mt19937 rng(7);
  std::vector<TileBuffer> tiles;
  {
    ImageWriter writer(path, kWidth, kHeight, kTile, options, written);
    for (const TileRect& r : makeTiles(kWidth, kHeight, kTile)) {
      tiles.push_back(tileOf(r, rng));
      writer.consume(tiles.back());
    }
    writer.finish();
  }

  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path.string(), &config);
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();

  // The metadata, whatever the format keeps it in.
  const std::optional<ImageMetadata> read = readMetadata(spec);
  ASSERT_TRUE(read);
  EXPECT_EQ(read->version, written.version);
  EXPECT_EQ(read->sceneSha256, written.sceneSha256);
  EXPECT_EQ(read->resolvedScene, written.resolvedScene);
  EXPECT_EQ(read->seed, written.seed);
  EXPECT_EQ(read->timestamp, written.timestamp);
  auto sorted = [](std::vector<std::pair<std::string, std::string>> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(sorted(read->extra), sorted(written.extra));
  EXPECT_EQ(read->extraValue(kRendererKey), "test renderer");
  EXPECT_EQ(read->extraValue("no such key"), "");

  // The channels: the layout's names and types, whatever order the reader gives them in.
  const PixelLayout layout = pixelLayoutFor(path, options);
  ASSERT_EQ(spec.nchannels, static_cast<int>(layout.channels.size()));
  EXPECT_EQ(layout.colorChannels, c.transparent ? 4 : 3);
  std::size_t sum = 0;
  for (const FileChannel& ch : layout.channels) {
    EXPECT_EQ(ch.offset, sum) << ch.name;
    sum += ch.type.size();
  }
  EXPECT_EQ(layout.pixelBytes, sum);
  std::vector<std::size_t> fileOffset, layoutIndex;
  std::size_t offset = 0;
  for (int k = 0; k < spec.nchannels; ++k) {
    const auto it =
        std::find_if(layout.channels.begin(), layout.channels.end(),
                     [&](const FileChannel& l) { return l.name == spec.channelnames[k]; });
    ASSERT_NE(it, layout.channels.end()) << spec.channelnames[k];
    EXPECT_EQ(spec.channelformat(k), it->type) << it->name;
    fileOffset.push_back(offset);
    layoutIndex.push_back(static_cast<std::size_t>(it - layout.channels.begin()));
    offset += spec.channelformat(k).size();
  }
  ASSERT_EQ(offset, layout.pixelBytes);

  // Every pixel's every channel: the file's bytes are encodeForFile's, where the layout says.
  std::vector<unsigned char> file(spec.image_bytes(true));
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UNKNOWN, file.data()))
      << in->geterror();
  std::size_t compared = 0;
  for (const TileBuffer& tile : tiles) {
    const std::vector<unsigned char> encoded = encodeForFile(path, options, tile);
    ASSERT_EQ(encoded.size(), static_cast<std::size_t>(tile.rect.area()) * layout.pixelBytes);
    for (int y = tile.rect.y0; y < tile.rect.y1; ++y)
      for (int x = tile.rect.x0; x < tile.rect.x1; ++x) {
        const unsigned char* f =
            file.data() + (static_cast<std::size_t>(y) * kWidth + x) * layout.pixelBytes;
        const unsigned char* e =
            encoded.data() +
            (static_cast<std::size_t>(y - tile.rect.y0) * tile.rect.width() + (x - tile.rect.x0)) *
                layout.pixelBytes;
        for (std::size_t k = 0; k < fileOffset.size(); ++k) {
          const FileChannel& ch = layout.channels[layoutIndex[k]];
          ASSERT_EQ(std::memcmp(f + fileOffset[k], e + ch.offset, ch.type.size()), 0)
              << ch.name << " at (" << x << "," << y << ")";
          ++compared;
        }
      }
  }
  EXPECT_EQ(compared, static_cast<std::size_t>(kWidth) * kHeight * layout.channels.size());
  in->close();
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    EveryFormat, ImageFormatRoundTrip,
    ::testing::Values(Case{"png8", ".png", PixelType::UInt8, false, false},
                      Case{"png16alpha", ".png", PixelType::UInt16, true, false},
                      Case{"tiff8alpha", ".tif", PixelType::UInt8, true, false},
                      Case{"tiff16", ".tiff", PixelType::UInt16, false, false},
                      Case{"tiffFloatTiled", ".tif", PixelType::Float, true, true},
                      Case{"exrHalf", ".exr", PixelType::Half, false, false},
                      Case{"exrHalfAlphaTiled", ".exr", PixelType::Half, true, true},
                      Case{"exrFloatAlpha", ".exr", PixelType::Float, true, false}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

TEST(ReadMetadata, NoneInAPlainImageAndAMalformedSeedIsAnError) {
  OIIO::ImageSpec plain(4, 4, 3, OIIO::TypeDesc::UINT8);
  EXPECT_FALSE(readMetadata(plain));
  plain.attribute("ImageDescription", "a photograph");
  EXPECT_FALSE(readMetadata(plain));

  OIIO::ImageSpec tiff(4, 4, 3, OIIO::TypeDesc::UINT8);
  tiff.attribute("ImageDescription",
                 "glyphtrace 1.0\nscene_sha256 = x\nseed = 12z\n--- resolved scene ---\n");
  EXPECT_THROW(readMetadata(tiff), OutputError);
}

TEST(PixelLayout, RefusesWhatTheFormatCannotHold) {
  OutputOptions half;
  half.pixelType = PixelType::Half;
  EXPECT_THROW(pixelLayoutFor("a.png", half), OutputError);
  EXPECT_THROW(pixelLayoutFor("a.jpg", OutputOptions{}), OutputError);
  // The defaults: 8-bit PNG, 16-bit TIFF, half EXR with its float depth and uint32 id.
  EXPECT_EQ(pixelLayoutFor("a.png", OutputOptions{}).pixelBytes, 3u);
  EXPECT_EQ(pixelLayoutFor("a.tif", OutputOptions{}).pixelBytes, 6u);
  EXPECT_EQ(pixelLayoutFor("a.exr", OutputOptions{}).pixelBytes, 3u * 2 + 4 + 4u * 2 + 4);
}

}  // namespace
}  // namespace gt::tracer
