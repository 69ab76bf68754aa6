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
// resolved scene as TOML) and glyphtrace:seed; TIFF, which keeps no free-form attributes,
// carries the same block in its ImageDescription tag.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "scene/scene.h"
#include "tracer/film.h"

namespace gt::tracer {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ImageFormat { Png, Tiff, Exr };

// Throws OutputError naming the path and the supported extensions.
ImageFormat formatForPath(const std::filesystem::path& path);
// Throws OutputError when the pixel type does not suit the format, naming the allowed types.
scene::PixelType resolvePixelType(ImageFormat format, scene::PixelType requested);
// Fails early (before rendering) when the output cannot be written: missing folder, a folder
// in the way, no write permission, or an unsupported extension.
void checkOutputWritable(const std::filesystem::path& path);
// The same checks for any file (no image format): the folder exists and is writable.
void checkFileWritable(const std::filesystem::path& path);

struct ImageMetadata {
  std::string version;
  std::string sceneSha256;
  std::string resolvedScene;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> extra;
};

struct OutputOptions {
  scene::PixelType pixelType = scene::PixelType::Auto;
  bool transparent = false;
};

void writeImage(const std::filesystem::path& path, const ImageFilm& film,
                const OutputOptions& options, const ImageMetadata& metadata);

// The temporary name used while writing `path` (same folder, same extension).
std::filesystem::path temporaryPathFor(const std::filesystem::path& path);

// Writes `text` (e.g. an SVG legend) to a temporary file beside `path` and renames it into
// place, so a failure never leaves a half-written file; throws OutputError naming the path.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace gt::tracer
