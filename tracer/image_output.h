// Image files through OpenImageIO, written atomically: pixels go to a temporary file beside
// the output, which is renamed into place only when complete, so a failed or interrupted render
// never leaves a partial file at the output path.
//
// | extension     | pixel types (default first) | encoding                              |
// |---------------|-----------------------------|---------------------------------------|
// | .png          | uint8, uint16               | sRGB, unassociated alpha              |
// | .tif, .tiff   | uint16, uint8, float        | sRGB for integers, linear for float   |
// | .exr          | half, float                 | linear, premultiplied alpha, plus AOVs|
//
// EXR files also carry Z (depth along the view axis), N.x N.y N.z (normal), AO (visibility,
// 1 = unoccluded) and id (32-bit unsigned glyph index, 4294967295 = -1 for background).
// Every file carries glyphtrace:version, glyphtrace:scene_sha256, glyphtrace:scene (the fully
// resolved scene as TOML) and glyphtrace:seed, and each ImageMetadata::extra pair as
// glyphtrace:<key>; TIFF, which keeps no free-form attributes, carries the same block in its
// ImageDescription tag ("key = value" lines, then "--- resolved scene ---" and the TOML).
// tracer::metadataFor adds glyphtrace:data_files when the frame reads data files
// (scene/data_files.h): one "<sha256 hex>  <absolute path>" line per file, as sha256sum prints
// them (in ImageDescription the lines after the first follow "data_files = " unprefixed).
// `glyphtrace verify` (tracer/verify.h) checks them and re-renders the image; it reads the
// layout (pixelLayoutFor) and the metadata (readMetadata) from here, where they are written.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <OpenImageIO/typedesc.h>

OIIO_NAMESPACE_BEGIN
class ImageSpec;  // OpenImageIO/imageio.h, which only readMetadata's callers need
OIIO_NAMESPACE_END

#include "scene/output_file.h"
#include "scene/scene.h"
#include "tracer/film.h"

namespace gt::tracer {

using scene::OutputError;  // scene/output_file.h: the error of every output file

enum class ImageFormat { Png, Tiff, Exr };

// Throws OutputError naming the path and the supported extensions.
ImageFormat formatForPath(const std::filesystem::path& path);
// The OIIO type of a resolved pixel type (Auto resolves first: resolvePixelType).
OIIO::TypeDesc oiioType(scene::PixelType type);
// Throws OutputError when the pixel type does not suit the format, naming the allowed types.
scene::PixelType resolvePixelType(ImageFormat format, scene::PixelType requested);
// Fails early (before rendering) when the output cannot be written: missing folder, a folder
// in the way, no write permission, or an unsupported extension.
void checkOutputWritable(const std::filesystem::path& path);

struct ImageMetadata {
  std::string version;
  std::string sceneSha256;
  std::string resolvedScene;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> extra;
  // The file's DateTime (seconds since 1970, UTC). Not the clock: the same inputs must give the
  // same bytes (a resumed or distributed render equals a plain one), so it is the time of the
  // inputs (tracer::inputTimestamp). Unset: TIFF's writer puts the current time.
  std::optional<std::int64_t> timestamp;

  // The value of extra key `key`; empty when there is none.
  std::string extraValue(const std::string& key) const;
};

// The extra keys other parts of glyphtrace read back.
inline constexpr const char* kDataFilesKey = "data_files";  // tracer::metadataFor
inline constexpr const char* kRendererKey = "renderer";  // set by the preview and compare figures
// The --frames number of a frame whose labels may show it ({frame}: scene/label_text.h), which
// the resolved scene does not hold; tracer::metadataFor, read back by `glyphtrace verify`.
inline constexpr const char* kFrameKey = "frame";

// What ImageWriter wrote into a file's header, read back from its spec: the glyphtrace:*
// attributes, or for TIFF the ImageDescription block. Extra keys come back in the file's order
// (OpenEXR sorts its attributes by name); the timestamp when the file keeps DateTime. nullopt:
// not a glyphtrace image. Throws OutputError when the block is there but malformed.
std::optional<ImageMetadata> readMetadata(const OIIO::ImageSpec& spec);

// libtiff's rule for tile edges.
inline constexpr int kTiffTileMultiple = 16;
// writeImage's unit for a whole film: strips this many rows high (a scanline file's rows, or
// the file tile edge of a tiled one unless options.tileSize says otherwise).
inline constexpr int kWholeImageStrip = 64;

struct OutputOptions {
  scene::PixelType pixelType = scene::PixelType::Auto;
  bool transparent = false;
  // A tiled TIFF or EXR, whose tiles are the renderer's (tileSize square; TIFF needs a multiple
  // of kTiffTileMultiple). PNG cannot be tiled.
  bool tiled = false;
  int tileSize = kWholeImageStrip;
  std::optional<double> dpi;  // written as XResolution / YResolution (TIFF tags, PNG pHYs)
};

// One channel of a file's pixel, as ImageWriter stores it and encodeForFile lays it out.
struct FileChannel {
  std::string name;
  OIIO::TypeDesc type;
  std::size_t offset = 0;  // bytes into the pixel
};

// Every channel of an image at `path` written with `options`, in the order written: colour
// (R G B, then A when transparent) in the pixel type; OpenEXR adds Z (float: depth needs its
// range), N.x N.y N.z and AO (the colour type) and id (uint32). The one description of the
// layout: the writer's spec, the encoder, the memory estimate and verify read it. Throws
// OutputError for an extension or pixel type the format does not take.
struct PixelLayout {
  std::vector<FileChannel> channels;
  std::size_t pixelBytes = 0;
  int colorChannels = 3;  // the leading R G B (A)
};
PixelLayout pixelLayoutFor(const std::filesystem::path& path, const OutputOptions& options);

// Streams an image to a temporary file beside `path` as its tiles arrive, and renames the file
// into place in finish(). Tiles come from the renderer's grid (tileSize square, row-major), in
// any order and from any thread. A tiled file writes each tile once every tile before it is
// written; a scanline file writes a strip of rows once its last tile is in. So the memory held
// is that of the tiles (or strips) that wait for an earlier one, never the image. A writer
// thread does the encoding work of OIIO (compression) and the disk writes.
// Destroyed without finish() (an error, an interrupt), it removes the temporary file.
class ImageWriter final : public TileSink {
 public:
  ImageWriter(const std::filesystem::path& path, int width, int height, int tileSize,
              const OutputOptions& options, const ImageMetadata& metadata);
  ~ImageWriter() override;
  ImageWriter(const ImageWriter&) = delete;
  ImageWriter& operator=(const ImageWriter&) = delete;

  // Throws OutputError once a write has failed, so the render stops.
  void consume(const TileBuffer& tile) override;
  // A tile already in the file's encoding (encodeForFile's bytes, e.g. from a checkpoint).
  void consumeEncoded(const TileRect& rect, std::vector<unsigned char> bytes);
  // Called with each tile's encoded bytes as consume() makes them (on the caller's thread,
  // before the tile is queued for writing): the checkpoint keeps them. Set before any tile.
  void onEncoded(std::function<void(const TileRect&, const std::vector<unsigned char>&)> callback);
  // Waits for every tile to be written, closes and renames; throws OutputError.
  void finish();
  // Called (on the writer thread) after each write with the first tile index still needed:
  // the tile queue's window (tracer/tile_queue.h) follows it.
  void onRetire(std::function<void(std::size_t firstNeeded)> callback);

  std::size_t pixelBytes() const;         // bytes per pixel in the file, uncompressed
  std::size_t peakBufferedBytes() const;  // the most tile / strip bytes held at once

 private:
  void abandon();
  struct State;
  std::unique_ptr<State> state_;
};

// The bytes `tile` takes in an image at `path` written with `options`: each pixel's channels as
// the file stores them (OIIO's native layout), row-major over the tile's own rectangle. What
// `glyphtrace verify` compares with a file's pixels, read natively.
std::vector<unsigned char> encodeForFile(const std::filesystem::path& path,
                                         const OutputOptions& options, const TileBuffer& tile);

// A whole film through ImageWriter.
void writeImage(const std::filesystem::path& path, const ImageFilm& film,
                const OutputOptions& options, const ImageMetadata& metadata);

}  // namespace gt::tracer
