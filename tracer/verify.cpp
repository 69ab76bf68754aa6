#include "tracer/verify.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <string_view>
#include <utility>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <glm/vec2.hpp>

#include "scene/scene_parser.h"
#include "scene/text_input.h"
#include "tracer/pipeline.h"
#include "tracer/tile_queue.h"

namespace gt::tracer {
namespace fs = std::filesystem;
using OIIO::TypeDesc;

namespace {

// glyphtrace:data_files lines as sha256sum prints them: 64 hex digits, two spaces, the path.
constexpr std::size_t kSha256HexDigits = 64;
constexpr std::string_view kHashSeparator = "  ";
// The renderer may run this many rows of tiles ahead of the comparison (the row being compared
// and the next), so workers seldom wait, and memory holds two rows of tiles, never the image.
constexpr std::size_t kTileRowsInFlight = 2;
// Significant digits that tell neighbouring 8- and 16-bit codes apart (1/65535 ≈ 1.5e-5).
constexpr int kIntegerCodeDigits = 7;
constexpr std::size_t kValueText = 64;  // room for any value printed below

const char* formatNameOf(ImageFormat format) {
  switch (format) {
    case ImageFormat::Png:
      return "png";
    case ImageFormat::Tiff:
      return "tiff";
    case ImageFormat::Exr:
      return "openexr";
  }
  return "?";
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}

// Where each of the file's channels (in the file's order: OpenEXR's reader may reorder them)
// lies in encodeForFile's pixel.
struct FileOrder {
  std::vector<FileChannel> channels;  // the file's order; offset = into the file's pixel
  std::vector<std::size_t> renderOffset;
  std::size_t filePixelBytes = 0;
};

// The file's format, size and channels against the layout the resolved scene writes.
FileOrder checkLayout(const OIIO::ImageInput& in, const scene::Scene& s,
                      const OutputOptions& options) {
  const OIIO::ImageSpec& spec = in.spec();
  const ImageFormat format = formatForPath(s.output.file);
  if (std::string(in.format_name()) != formatNameOf(format))
    throw ImageDiffers(std::string("the image is a ") + in.format_name() +
                       " file; the resolved scene writes " + formatNameOf(format) +
                       " (output.file = " + s.output.file.string() + ")");
  if (spec.width != s.output.width || spec.height != s.output.height)
    throw ImageDiffers("the image is " + std::to_string(spec.width) + "x" +
                       std::to_string(spec.height) + " pixels; the resolved scene makes " +
                       std::to_string(s.output.width) + "x" + std::to_string(s.output.height));
  const PixelLayout layout = pixelLayoutFor(s.output.file, options);
  std::vector<std::string> fileNames(spec.channelnames.begin(), spec.channelnames.end());
  std::vector<std::string> renderNames;
  for (const FileChannel& c : layout.channels) renderNames.push_back(c.name);
  std::vector<std::string> a = fileNames, b = renderNames;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  if (a != b || static_cast<int>(fileNames.size()) != spec.nchannels)
    throw ImageDiffers("the image has channels " + joined(fileNames) +
                       "; the resolved scene writes " + joined(renderNames));
  FileOrder order;
  for (int c = 0; c < spec.nchannels; ++c) {
    const FileChannel& r =
        *std::find_if(layout.channels.begin(), layout.channels.end(),
                      [&](const FileChannel& l) { return l.name == fileNames[c]; });
    if (spec.channelformat(c) != r.type)
      throw ImageDiffers("channel " + fileNames[c] + " is " + spec.channelformat(c).c_str() +
                         " in the image; the resolved scene writes " + r.type.c_str());
    order.channels.push_back({r.name, r.type, order.filePixelBytes});
    order.renderOffset.push_back(r.offset);
    order.filePixelBytes += r.type.size();
  }
  return order;
}

// A channel's value as a number, for the message: integer codes normalised as OIIO reads them,
// the id as the index it is.
double valueOf(const unsigned char* p, TypeDesc type) {
  if (type.basetype == TypeDesc::UINT32) {
    std::uint32_t v = 0;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  float v = 0.0f;
  OIIO::convert_pixel_values(type, p, TypeDesc::FLOAT, &v, 1);
  return v;
}

std::string valueText(double v, TypeDesc type) {
  std::array<char, kValueText> buf{};
  if (type.basetype == TypeDesc::UINT32) {
    std::snprintf(buf.data(), buf.size(), "%.0f", v);
  } else if (type.basetype == TypeDesc::UINT8 || type.basetype == TypeDesc::UINT16) {
    std::snprintf(buf.data(), buf.size(), "%.*g", kIntegerCodeDigits, v);
  } else {
    // Half and float values print as the shortest text that reads back as the same float.
    const auto [end, ec] =
        std::to_chars(buf.data(), buf.data() + buf.size() - 1, static_cast<float>(v));
    if (ec == std::errc()) *end = 0;
  }
  return buf.data();
}

// One tile's pixels as floats in the file's channel order, with image coordinates, for
// ImageBufAlgo::compare (an ImageBuf keeps one type for all channels; EXR's are mixed).
OIIO::ImageBuf floatTile(const TileRect& r, const FileOrder& order, const unsigned char* pixels,
                         std::size_t rowBytes, std::size_t pixelBytes,
                         const std::vector<std::size_t>& offsets) {
  OIIO::ImageSpec spec(r.width(), r.height(), static_cast<int>(order.channels.size()),
                       TypeDesc::FLOAT);
  spec.x = r.x0;
  spec.y = r.y0;
  spec.channelnames.clear();
  for (const FileChannel& c : order.channels) spec.channelnames.push_back(c.name);
  OIIO::ImageBuf buf(spec, OIIO::InitializePixels::No);
  auto* out = static_cast<float*>(buf.localpixels());
  for (int y = 0; y < r.height(); ++y)
    for (int x = 0; x < r.width(); ++x) {
      const unsigned char* p = pixels + rowBytes * static_cast<std::size_t>(y) + pixelBytes * x;
      for (std::size_t c = 0; c < order.channels.size(); ++c)
        OIIO::convert_pixel_values(order.channels[c].type, p + offsets[c], TypeDesc::FLOAT, out++,
                                   1);
    }
  return buf;
}

struct Band {
  int row = 0;                     // tile row
  std::vector<std::size_t> tiles;  // the tiles to compare in it, left to right
};

// Compares each re-rendered tile with the file, one row of tiles at a time in increasing order.
// Tiles arrive from any thread, in any order; a row is compared once all its tiles are in. The
// first differing tile in row-major order stops it.
class TileComparer final : public TileSink {
 public:
  TileComparer(OIIO::ImageInput& in, const fs::path& image, const FileOrder& order,
               const fs::path& formatPath, const OutputOptions& options,
               const std::vector<TileRect>& tiles, const std::vector<std::size_t>& chosen,
               int tileSize)
      : in_(in),
        image_(image),
        order_(order),
        formatPath_(formatPath),
        options_(options),
        renderPixelBytes_(pixelLayoutFor(formatPath, options).pixelBytes),
        tiles_(tiles),
        tileSize_(tileSize),
        width_(in.spec().width),
        height_(in.spec().height),
        tilesX_((width_ + tileSize - 1) / tileSize) {
    for (const std::size_t t : chosen) {
      const int row = tiles[t].y0 / tileSize;
      if (bands_.empty() || bands_.back().row != row) bands_.push_back({row, {}});
      bands_.back().tiles.push_back(t);
    }
  }

  // Called after each row of tiles with the first tile still needed (the tile queue follows it),
  // and once when a difference is found (the render stops).
  void onRetire(std::function<void(std::size_t)> f) { onRetire_ = std::move(f); }
  void onDifference(std::function<void()> f) { onDifference_ = std::move(f); }

  void consume(const TileBuffer& tile) override {
    ++received_;
    if (stopped_.load()) return;
    std::vector<unsigned char> bytes = encodeForFile(formatPath_, options_, tile);
    const std::size_t index = static_cast<std::size_t>(tile.rect.y0 / tileSize_) * tilesX_ +
                              static_cast<std::size_t>(tile.rect.x0 / tileSize_);
    std::lock_guard lock(mutex_);
    if (stopped_.load()) return;
    pending_[index] = std::move(bytes);
    while (next_ < bands_.size() && complete(bands_[next_])) {
      compareBand(bands_[next_]);
      ++next_;
      if (difference_) {
        stopped_ = true;
        pending_.clear();
        if (onDifference_) onDifference_();
        return;
      }
      if (onRetire_)
        onRetire_(next_ < bands_.size() ? static_cast<std::size_t>(bands_[next_].row) * tilesX_
                                        : tiles_.size());
    }
  }

  // The first tile the comparison needs before any row is compared: the queue's window starts
  // there, or a --sample whose first tile lies past the window would wait for it forever.
  std::size_t firstNeeded() const {
    return bands_.empty() ? tiles_.size() : static_cast<std::size_t>(bands_.front().row) * tilesX_;
  }
  std::size_t received() const { return received_.load(); }
  std::size_t comparedTiles() const {
    std::lock_guard lock(mutex_);
    return compared_;
  }
  std::optional<TileDifference> difference() const {
    std::lock_guard lock(mutex_);
    return difference_;
  }

 private:
  bool complete(const Band& band) const {
    return std::all_of(band.tiles.begin(), band.tiles.end(),
                       [&](std::size_t t) { return pending_.count(t) > 0; });
  }

  void compareBand(const Band& band) {
    const OIIO::ImageSpec& spec = in_.spec();
    const int y0 = band.row * tileSize_;
    const int y1 = std::min(y0 + tileSize_, height_);
    // A tiled file is read in whole file tiles: the rows of its tile rows that cover the band.
    int readY0 = y0, readY1 = y1;
    if (spec.tile_height > 0) {
      readY0 = y0 - y0 % spec.tile_height;
      readY1 = std::min(height_, (y1 + spec.tile_height - 1) / spec.tile_height * spec.tile_height);
    }
    const std::size_t rowBytes = static_cast<std::size_t>(width_) * order_.filePixelBytes;
    rows_.resize(rowBytes * static_cast<std::size_t>(readY1 - readY0));
    const bool ok =
        spec.tile_width > 0
            ? in_.read_tiles(0, 0, spec.x, spec.x + width_, spec.y + readY0, spec.y + readY1, 0, 1,
                             0, spec.nchannels, TypeDesc::UNKNOWN, rows_.data())
            : in_.read_scanlines(0, 0, spec.y + readY0, spec.y + readY1, 0, 0, spec.nchannels,
                                 TypeDesc::UNKNOWN, rows_.data());
    if (!ok)
      throw std::runtime_error(image_.string() + ": cannot read rows " + std::to_string(readY0) +
                               " to " + std::to_string(readY1 - 1) + ": " + in_.geterror());
    for (const std::size_t t : band.tiles) {
      compareTile(tiles_[t], pending_.at(t), rows_.data() + rowBytes * (y0 - readY0), rowBytes);
      pending_.erase(t);
      ++compared_;
      if (difference_) return;
    }
  }

  // The bytes decide; ImageBufAlgo::compare finds the largest difference, unless every
  // difference vanishes as floats (an id above 2^24, −0 against +0): then the first one.
  void compareTile(const TileRect& r, const std::vector<unsigned char>& rendered,
                   const unsigned char* fileRows, std::size_t rowBytes) {
    const std::size_t fpb = order_.filePixelBytes;
    const std::size_t rpb = renderPixelBytes_;
    const std::size_t rendererRowBytes = rpb * static_cast<std::size_t>(r.width());
    const unsigned char* fileTile = fileRows + fpb * r.x0;
    std::size_t pixels = 0;
    std::optional<std::pair<glm::ivec2, std::size_t>> first;  // pixel, channel
    for (int y = 0; y < r.height(); ++y)
      for (int x = 0; x < r.width(); ++x) {
        const unsigned char* fp = fileTile + rowBytes * static_cast<std::size_t>(y) + fpb * x;
        const unsigned char* rp = rendered.data() + rendererRowBytes * y + rpb * x;
        bool differs = false;
        for (std::size_t c = 0; c < order_.channels.size(); ++c) {
          if (std::memcmp(fp + order_.channels[c].offset, rp + order_.renderOffset[c],
                          order_.channels[c].type.size()) == 0)
            continue;
          if (!first) first = {{r.x0 + x, r.y0 + y}, c};
          differs = true;
        }
        pixels += differs;
      }
    if (pixels == 0) return;

    std::vector<std::size_t> fileOffsets;
    for (const FileChannel& c : order_.channels) fileOffsets.push_back(c.offset);
    const OIIO::ImageBuf file = floatTile(r, order_, fileTile, rowBytes, fpb, fileOffsets);
    const OIIO::ImageBuf render =
        floatTile(r, order_, rendered.data(), rendererRowBytes, rpb, order_.renderOffset);
    // One thread: the caller is one of the renderer's workers already.
    const OIIO::ImageBufAlgo::CompareResults cmp =
        OIIO::ImageBufAlgo::compare(file, render, 0.0f, 0.0f, OIIO::ROI::All(), 1);
    glm::ivec2 at = first->first;
    std::size_t channel = first->second;
    if (cmp.nfail > 0 && cmp.maxc >= 0) {
      at = {cmp.maxx, cmp.maxy};
      channel = static_cast<std::size_t>(cmp.maxc);
    }
    const FileChannel& c = order_.channels[channel];
    const unsigned char* fp = fileTile + rowBytes * static_cast<std::size_t>(at.y - r.y0) +
                              fpb * (at.x - r.x0) + c.offset;
    const unsigned char* rp = rendered.data() + rendererRowBytes * (at.y - r.y0) +
                              rpb * (at.x - r.x0) + order_.renderOffset[channel];
    TileDifference d;
    d.tile = r;
    d.pixels = pixels;
    d.channel = c.name;
    d.x = at.x;
    d.y = at.y;
    d.fileValue = valueText(valueOf(fp, c.type), c.type);
    d.renderValue = valueText(valueOf(rp, c.type), c.type);
    difference_ = d;
  }

  OIIO::ImageInput& in_;
  const fs::path image_;
  const FileOrder& order_;
  const fs::path formatPath_;
  const OutputOptions options_;
  const std::size_t renderPixelBytes_;
  const std::vector<TileRect>& tiles_;
  const int tileSize_, width_, height_;
  const std::size_t tilesX_;
  std::vector<Band> bands_;
  std::function<void(std::size_t)> onRetire_;
  std::function<void()> onDifference_;

  mutable std::mutex mutex_;
  std::map<std::size_t, std::vector<unsigned char>> pending_;  // rendered, encoded, by tile
  std::vector<unsigned char> rows_;                            // the file's rows of one band
  std::size_t next_ = 0;                                       // the next band to compare
  std::size_t compared_ = 0;
  std::optional<TileDifference> difference_;
  std::atomic<bool> stopped_{false};
  std::atomic<std::size_t> received_{0};
};

}  // namespace

std::vector<DataFileRecord> parseDataFiles(const std::string& text, const fs::path& image) {
  std::vector<DataFileRecord> files;
  if (text.empty()) return files;
  const std::vector<std::string> lines = scene::text::splitLines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (line.empty()) continue;
    const bool hex =
        line.size() > kSha256HexDigits + kHashSeparator.size() &&
        std::all_of(line.begin(), line.begin() + kSha256HexDigits,
                    [](unsigned char c) { return std::isxdigit(c) != 0; }) &&
        std::string_view(line).substr(kSha256HexDigits, kHashSeparator.size()) == kHashSeparator;
    if (!hex)
      throw std::runtime_error(image.string() + ": glyphtrace:data_files line " +
                               std::to_string(i + 1) + " is not '<sha256>  <path>': " + line);
    files.push_back(
        {line.substr(0, kSha256HexDigits), line.substr(kSha256HexDigits + kHashSeparator.size())});
  }
  return files;
}

// A partial Fisher–Yates shuffle driven by the seed alone (std::mt19937_64's output is fixed by
// the standard; the draws below avoid the library-specific distributions).
std::vector<std::size_t> drawTiles(std::size_t n, std::size_t k, std::uint64_t seed) {
  k = std::min(k, n);
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < k; ++i) {
    const std::uint64_t range = n - i;
    // Rejection sampling: the largest multiple of `range` keeps every draw equally likely.
    const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                                std::numeric_limits<std::uint64_t>::max() % range;
    std::uint64_t r = rng();
    while (r >= limit) r = rng();
    std::swap(all[i], all[i + r % range]);
  }
  all.resize(k);
  std::sort(all.begin(), all.end());
  return all;
}

struct ImageCheck::State {
  fs::path image;
  std::unique_ptr<OIIO::ImageInput> in;
  ImageMetadata metadata;
  std::optional<scene::Scene> scene;
  int tileSize = 0;
  OutputOptions options;
  FileOrder order;
  std::unique_ptr<frame::PreparedFrame> frame;
  std::unique_ptr<FrameRenderer> parts;
  std::vector<TileRect> tiles;
};

ImageCheck::ImageCheck(const fs::path& image) : state_(std::make_unique<State>()) {
  State& st = *state_;
  st.image = image;
  OIIO::ImageSpec config;
  // The bytes as stored: OIIO would otherwise premultiply a PNG's or TIFF's unassociated alpha.
  config.attribute("oiio:UnassociatedAlpha", 1);
  st.in = OIIO::ImageInput::open(image.string(), &config);
  if (!st.in)
    throw std::runtime_error(image.string() + ": cannot read the image: " + OIIO::geterror());
  std::optional<ImageMetadata> m = readMetadata(st.in->spec());
  if (!m)
    throw std::runtime_error(image.string() +
                             ": not a glyphtrace image (no glyphtrace:scene metadata, and no "
                             "glyphtrace block in ImageDescription); verify checks images that "
                             "glyphtrace render wrote");
  st.metadata = std::move(*m);
}

ImageCheck::~ImageCheck() = default;

const ImageMetadata& ImageCheck::metadata() const {
  return state_->metadata;
}

void ImageCheck::prepare(int threads) {
  State& st = *state_;
  st.scene =
      scene::parseScene(st.metadata.resolvedScene, st.image.string() + " (glyphtrace:scene)");
  const OIIO::ImageSpec& spec = st.in->spec();
  st.tileSize = spec.tile_width > 0 && spec.tile_width == spec.tile_height
                    ? spec.tile_width
                    : st.scene->output.tileSize;
  st.options = outputOptionsFor(*st.scene, st.tileSize);
  st.order = checkLayout(*st.in, *st.scene, st.options);
  st.frame = std::make_unique<frame::PreparedFrame>(frame::prepareFrame(*st.scene));
  if (const std::string number = st.metadata.extraValue(kFrameKey); !number.empty())
    st.frame->frameNumber = std::stoll(number);  // what {frame} showed
  RenderControl control;
  control.threads = threads;
  control.tileSize = st.tileSize;
  control.aovs = formatForPath(st.scene->output.file) == ImageFormat::Exr;  // as render does
  st.parts = std::make_unique<FrameRenderer>(*st.frame, control);
  st.tiles = st.parts->renderer().tiles();
}

int ImageCheck::tileSize() const {
  return state_->tileSize;
}

const std::vector<TileRect>& ImageCheck::tiles() const {
  return state_->tiles;
}

VerifyResult ImageCheck::compare(const std::vector<std::size_t>& chosen,
                                 const std::function<void(const RenderProgress&)>& progress) {
  State& st = *state_;
  TileComparer comparer(*st.in, st.image, st.order, st.scene->output.file, st.options, st.tiles,
                        chosen, st.tileSize);
  std::vector<bool> wanted(st.tiles.size(), false);
  for (const std::size_t t : chosen) wanted.at(t) = true;
  const std::size_t tilesX =
      (static_cast<std::size_t>(st.in->spec().width) + st.tileSize - 1) / st.tileSize;
  TileQueue queue(st.tiles.size(), kTileRowsInFlight * tilesX);
  queue.retireBelow(comparer.firstNeeded());
  std::atomic<bool> stop{false};
  comparer.onRetire([&](std::size_t firstNeeded) { queue.retireBelow(firstNeeded); });
  comparer.onDifference([&] {
    stop = true;
    queue.close();
  });
  RenderJob job;
  job.sink = &st.parts->sinkFor(comparer);
  job.queue = &queue;
  // The tiles not chosen are passed over: the renderer neither renders nor delivers them.
  if (chosen.size() < st.tiles.size()) job.skip = [&](std::size_t t) { return !wanted[t]; };
  if (progress)
    job.progress = [&](const RenderProgress& p) {
      progress({std::min(comparer.received(), chosen.size()), chosen.size(), p.rays});
    };
  job.cancel = &stop;
  VerifyResult result;
  result.stats = st.parts->renderer().render(job);
  result.stats.cancelled = false;  // stopped at a difference, not interrupted
  result.difference = comparer.difference();
  result.comparedTiles = comparer.comparedTiles();
  if (!result.difference && result.comparedTiles != chosen.size())
    throw std::runtime_error("verify: only " + std::to_string(result.comparedTiles) + " of " +
                             std::to_string(chosen.size()) + " tiles were compared");
  return result;
}

}  // namespace gt::tracer
