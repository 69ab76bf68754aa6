// Is an image still what its recorded scene and data make? The machinery of `glyphtrace verify`
// (tools/verify_command.h prints what it finds).
//
// An ImageCheck reads the image's provenance (readMetadata, tracer/image_output.h), checks the
// file's format, size and channels against the layout the resolved scene writes
// (pixelLayoutFor), and re-renders tiles through the ordinary Renderer, the tiles it was not asked
// for skipped (RenderJob::skip). Each re-rendered tile is encoded as the file stores it and
// compared with the file one row of tiles at a time, in increasing order, so that a scanline file
// (a PNG has no random access) is read front to back, once, and memory holds the rows of tiles in
// flight, never the image: a wall-size print never has to fit in memory. The bytes decide
// (identical means byte for byte); OIIO's ImageBufAlgo::compare locates a differing tile's
// largest difference.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tracer/film.h"
#include "tracer/image_output.h"
#include "tracer/renderer.h"

namespace gt::tracer {

// The image is not what its scene makes (format, size, channels): a verdict, not an error.
class ImageDiffers : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DataFileRecord {
  std::string sha256;  // 64 hex digits
  std::filesystem::path path;
};

// The glyphtrace:data_files value (tracer::metadataFor: "<sha256>  <path>" lines, as sha256sum
// prints them). Throws std::runtime_error naming `image` and the line that is not one.
std::vector<DataFileRecord> parseDataFiles(const std::string& text,
                                           const std::filesystem::path& image);

// `k` distinct tiles of `n`, in increasing order, from `seed` alone: the same tiles on every
// machine.
std::vector<std::size_t> drawTiles(std::size_t n, std::size_t k, std::uint64_t seed);

// The first differing tile (row-major) and its largest difference.
struct TileDifference {
  TileRect tile{};
  std::size_t pixels = 0;  // pixels of the tile with any byte different
  std::string channel;
  int x = 0, y = 0;  // image coordinates
  std::string fileValue, renderValue;
};

struct VerifyResult {
  RenderStats stats;
  std::size_t comparedTiles = 0;
  std::optional<TileDifference> difference;
};

class ImageCheck {
 public:
  // Opens the image and reads its provenance. Throws std::runtime_error for a file that cannot
  // be read or that no glyphtrace render made.
  explicit ImageCheck(const std::filesystem::path& image);
  ~ImageCheck();
  ImageCheck(const ImageCheck&) = delete;
  ImageCheck& operator=(const ImageCheck&) = delete;

  const ImageMetadata& metadata() const;

  // Parses the resolved scene, checks the file against what it writes (throws ImageDiffers) and
  // builds the frame on `threads` worker threads (0 = all).
  void prepare(int threads);
  // After prepare(): the tile grid compared (a tiled file's own tiles, so each row of tiles reads
  // whole file tiles).
  int tileSize() const;
  const std::vector<TileRect>& tiles() const;

  // Re-renders the tiles `chosen` (increasing indices into tiles()) and compares them with the
  // file, stopping at the first differing one. `progress` counts the chosen tiles only.
  VerifyResult compare(const std::vector<std::size_t>& chosen,
                       const std::function<void(const RenderProgress&)>& progress = {});

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace gt::tracer
