#include "tracer/image_output.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <mutex>
#include <system_error>
#include <thread>

#include <OpenImageIO/half.h>
#include <OpenImageIO/imageio.h>
#include <glm/common.hpp>

#include "materials/colormap.h"

namespace gt::tracer {
namespace fs = std::filesystem;
using OIIO::TypeDesc;

namespace {

std::string lowerExtension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

const char* pixelTypeName(scene::PixelType type) {
  switch (type) {
    case scene::PixelType::Auto:
      return "auto";
    case scene::PixelType::UInt8:
      return "uint8";
    case scene::PixelType::UInt16:
      return "uint16";
    case scene::PixelType::Half:
      return "half";
    case scene::PixelType::Float:
      return "float";
  }
  return "?";
}

bool isInteger(scene::PixelType type) {
  return type == scene::PixelType::UInt8 || type == scene::PixelType::UInt16;
}

// Display-referred integer files hold sRGB-encoded, unassociated colour; linear float files
// hold premultiplied linear colour, as EXR specifies.
glm::vec4 encodePixel(const glm::vec4& premultiplied, bool integerEncoding) {
  if (!integerEncoding) return premultiplied;
  const float a = premultiplied.a;
  glm::vec3 c(premultiplied);
  if (a > 0.0f) c /= a;
  c = glm::clamp(c, glm::vec3(0.0f), glm::vec3(1.0f));
  return {materials::linearToSrgb(c.r), materials::linearToSrgb(c.g), materials::linearToSrgb(c.b),
          std::clamp(a, 0.0f, 1.0f)};
}

std::string metadataBlock(const ImageMetadata& m) {
  std::string text = "glyphtrace ";
  text += m.version;
  text += "\nscene_sha256 = ";
  text += m.sceneSha256;
  text += "\nseed = ";
  text += std::to_string(m.seed);
  text += "\n";
  for (const auto& [k, v] : m.extra) text.append(k).append(" = ").append(v).append("\n");
  text += "--- resolved scene ---\n";
  text += m.resolvedScene;
  return text;
}

unsigned char* putChannel(unsigned char* out, float value, const TypeDesc& type) {
  if (type == TypeDesc::HALF) {
    const half h(value);
    std::memcpy(out, &h, sizeof h);
    return out + sizeof h;
  }
  std::memcpy(out, &value, sizeof value);
  return out + sizeof value;
}

}  // namespace

OIIO::TypeDesc oiioType(scene::PixelType type) {
  switch (type) {
    case scene::PixelType::UInt8:
      return TypeDesc::UINT8;
    case scene::PixelType::UInt16:
      return TypeDesc::UINT16;
    case scene::PixelType::Half:
      return TypeDesc::HALF;
    default:
      return TypeDesc::FLOAT;
  }
}

ImageFormat formatForPath(const fs::path& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".tif" || ext == ".tiff") return ImageFormat::Tiff;
  if (ext == ".exr") return ImageFormat::Exr;
  throw OutputError(path.string() + ": unsupported image extension '" + ext +
                    "'; allowed: .png, .tif, .tiff, .exr");
}

scene::PixelType resolvePixelType(ImageFormat format, scene::PixelType requested) {
  using P = scene::PixelType;
  std::vector<P> allowed;
  const char* name = "";
  switch (format) {
    case ImageFormat::Png:
      allowed = {P::UInt8, P::UInt16};
      name = "PNG";
      break;
    case ImageFormat::Tiff:
      allowed = {P::UInt16, P::UInt8, P::Float};
      name = "TIFF";
      break;
    case ImageFormat::Exr:
      allowed = {P::Half, P::Float};
      name = "OpenEXR";
      break;
  }
  if (requested == P::Auto) return allowed.front();
  if (std::find(allowed.begin(), allowed.end(), requested) != allowed.end()) return requested;
  std::string list;
  for (P p : allowed) list += std::string(list.empty() ? "" : ", ") + pixelTypeName(p);
  throw OutputError(std::string("output.pixel_type: '") + pixelTypeName(requested) +
                    "' is not available for " + name + " files; allowed: auto, " + list);
}

void checkOutputWritable(const fs::path& path) {
  std::error_code ec;
  // A folder first: "it is a folder" says more than "no extension".
  if (fs::is_directory(path, ec)) {
    throw OutputError(path.string() + ": cannot write: it is a folder");
  }
  formatForPath(path);
  checkFileWritable(path);
}

void checkFileWritable(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw OutputError(path.string() + ": cannot write: it is a folder");
  }
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (!fs::is_directory(dir, ec)) {
    throw OutputError(path.string() + ": cannot write: folder '" + dir.string() +
                      "' is not an existing folder");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw OutputError(path.string() + ": cannot write to folder '" + dir.string() +
                      "': " + std::strerror(errno));
  }
  if (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0) {
    throw OutputError(path.string() + ": cannot overwrite: " + std::strerror(errno));
  }
}

fs::path temporaryPathFor(const fs::path& path) {
  // Same folder (so the rename is atomic on one file system) and the same extension (OIIO
  // picks the writer by extension); the pid keeps concurrent renders apart.
  // Built by appending: GCC 12 warns (-Wrestrict, a known false positive) on the "." + ... chain.
  std::string name = ".";
  name += path.stem().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += path.extension().string();
  return path.parent_path() / name;
}

namespace {

// The native bytes of one pixel, channel by channel as the file stores them.
class PixelEncoder {
 public:
  PixelEncoder(const OIIO::ImageSpec& spec, bool integer, bool exr, int colorChannels)
      : integer_(integer), exr_(exr), colorChannels_(colorChannels), format_(spec.format) {
    colorType_ = exr ? spec.channelformat(0) : spec.format;
    bytes_ = spec.pixel_bytes(true);
  }
  std::size_t pixelBytes() const { return bytes_; }

  void encode(const PixelResult& p, unsigned char* out) const {
    if (exr_) {
      for (int c = 0; c < colorChannels_; ++c) out = putChannel(out, p.rgba[c], colorType_);
      out = putChannel(out, p.depth, TypeDesc::FLOAT);
      for (int c = 0; c < 3; ++c) out = putChannel(out, p.normal[c], colorType_);
      out = putChannel(out, p.ao, colorType_);
      std::memcpy(out, &p.id, sizeof p.id);
      return;
    }
    const glm::vec4 v = encodePixel(p.rgba, integer_);
    float channels[4] = {v.r, v.g, v.b, v.a};
    // OIIO's own float → integer conversion, so the values match what it always wrote.
    OIIO::convert_pixel_values(TypeDesc::FLOAT, channels, format_, out, colorChannels_);
  }

 private:
  bool integer_, exr_;
  int colorChannels_;
  TypeDesc format_, colorType_;
  std::size_t bytes_ = 0;
};

OIIO::ImageSpec specFor(const fs::path& path, int width, int height, const OutputOptions& options,
                        const ImageMetadata& metadata, ImageFormat format,
                        scene::PixelType pixelType) {
  const bool integer = isInteger(pixelType);
  const bool exr = format == ImageFormat::Exr;
  const int colorChannels = options.transparent ? 4 : 3;
  OIIO::ImageSpec spec(width, height, colorChannels, oiioType(pixelType));
  spec.channelnames = {"R", "G", "B"};
  if (options.transparent) {
    spec.channelnames.emplace_back("A");
    spec.alpha_channel = 3;
  }
  if (exr) {
    const TypeDesc colorType = oiioType(pixelType);
    spec.channelformats.assign(colorChannels, colorType);
    for (const char* aov : {"Z", "N.x", "N.y", "N.z", "AO"}) {
      spec.channelnames.emplace_back(aov);
      // Depth needs float's range; the rest follow the colour type.
      spec.channelformats.emplace_back(std::string(aov) == "Z" ? TypeDesc::FLOAT : colorType);
    }
    spec.channelnames.emplace_back("id");
    spec.channelformats.emplace_back(TypeDesc::UINT32);
    spec.nchannels = static_cast<int>(spec.channelnames.size());
    spec.z_channel = colorChannels;
    spec.attribute("compression", "zip");
  }
  if (options.tiled) {
    if (format == ImageFormat::Png)
      throw OutputError(path.string() +
                        ": output.tiled: PNG files have no tiles; allowed: a .tif, .tiff or .exr "
                        "output, or output.tiled = false");
    if (format == ImageFormat::Tiff && options.tileSize % kTiffTileMultiple != 0)
      throw OutputError(path.string() + ": output.tile_size " + std::to_string(options.tileSize) +
                        ": tiled TIFF tiles must be a multiple of " +
                        std::to_string(kTiffTileMultiple) +
                        " pixels; allowed: 16, 32, 48, 64, ...");
    spec.tile_width = options.tileSize;
    spec.tile_height = options.tileSize;
    spec.tile_depth = 1;
  }
  if (options.dpi) {
    spec.attribute("XResolution", static_cast<float>(*options.dpi));
    spec.attribute("YResolution", static_cast<float>(*options.dpi));
    spec.attribute("ResolutionUnit", "in");
  }
  spec.attribute("oiio:ColorSpace", integer ? "sRGB" : "Linear");
  if (integer && options.transparent) spec.attribute("oiio:UnassociatedAlpha", 1);
  spec.attribute("Software", ("glyphtrace " + metadata.version).c_str());
  spec.attribute("glyphtrace:version", metadata.version);
  spec.attribute("glyphtrace:scene_sha256", metadata.sceneSha256);
  spec.attribute("glyphtrace:scene", metadata.resolvedScene);
  spec.attribute("glyphtrace:seed", std::to_string(metadata.seed));
  for (const auto& [k, v] : metadata.extra) spec.attribute("glyphtrace:" + k, v);
  spec.attribute("ImageDescription", metadataBlock(metadata));
  if (metadata.timestamp) {
    const std::time_t t = static_cast<std::time_t>(*metadata.timestamp);
    std::tm utc{};
    gmtime_r(&t, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y:%m:%d %H:%M:%S", &utc);  // TIFF/EXIF DateTime form
    spec.attribute("DateTime", text);
  }
  return spec;
}

}  // namespace

struct ImageWriter::State {
  fs::path path, tmp;
  std::unique_ptr<OIIO::ImageOutput> out;
  OIIO::ImageSpec spec;
  std::unique_ptr<PixelEncoder> encoder;
  int width = 0, height = 0, tileSize = 0, tilesX = 0, tilesY = 0;
  bool tiled = false;
  bool perChannelFormats = false;  // EXR: channels of mixed types
  std::size_t tileCount = 0;

  std::mutex mutex;
  std::condition_variable ready;
  // Tiled files: finished tiles by index, each its rectangle's pixels (clipped at the edge).
  std::map<std::size_t, std::vector<unsigned char>> pendingTiles;
  // Scanline files: the strips of tile rows not yet written, and how many tiles each has.
  struct Strip {
    std::vector<unsigned char> bytes;
    int filled = 0;
  };
  std::map<int, Strip> strips;
  std::size_t nextTile = 0;  // tiled: first tile not yet written
  int nextStrip = 0;         // scanline: first tile row not yet written
  std::size_t buffered = 0, peakBuffered = 0;
  bool stopping = false;
  std::string failure;
  std::function<void(std::size_t)> onRetire;
  std::function<void(const TileRect&, const std::vector<unsigned char>&)> onEncoded;
  std::thread writer;

  std::size_t firstNeeded() const {
    return tiled ? nextTile : static_cast<std::size_t>(nextStrip) * tilesX;
  }
  bool done() const { return tiled ? nextTile >= tileCount : nextStrip >= tilesY; }
  void fail(const std::string& what) {
    failure = path.string() + ": " + what + ": " + out->geterror();
  }
  // The writer thread: writes the next unit (tile or strip) whenever it has arrived. Compression
  // and disk writes run here, off the workers' and the MPI receiver's critical path.
  void run() {
    std::unique_lock lock(mutex);
    while (true) {
      ready.wait(lock, [&] {
        if (stopping || done() || !failure.empty()) return true;
        if (tiled) return pendingTiles.count(nextTile) > 0;
        const auto s = strips.find(nextStrip);
        return s != strips.end() && s->second.filled == tilesX;
      });
      if (stopping || done() || !failure.empty()) break;
      std::vector<unsigned char> bytes;
      int y0 = 0;
      std::size_t tile = 0;
      if (tiled) {
        tile = nextTile;
        bytes = std::move(pendingTiles[tile]);
        pendingTiles.erase(tile);
      } else {
        y0 = nextStrip * tileSize;
        bytes = std::move(strips[nextStrip].bytes);
        strips.erase(nextStrip);
      }
      lock.unlock();
      bool ok = true;
      if (tiled) {
        const int x = static_cast<int>(tile % tilesX) * tileSize;
        const int y = static_cast<int>(tile / tilesX) * tileSize;
        const int x1 = std::min(x + tileSize, width);
        const int y1 = std::min(y + tileSize, height);
        // Strides are explicit because OIIO derives none from TypeDesc::UNKNOWN.
        const auto px = static_cast<OIIO::stride_t>(encoder->pixelBytes());
        if (perChannelFormats) {
          // EXR: the tile's own rectangle, clipped at the image edge; OIIO pads it, and its
          // per-channel path needs contiguous data.
          ok = out->write_tiles(x, x1, y, y1, 0, 1, TypeDesc::UNKNOWN, bytes.data(), px,
                                px * (x1 - x), px * (x1 - x) * (y1 - y));
        } else {
          // TIFF: a whole tile, padded here (OIIO 2.4's write_tiles garbles clipped edge tiles
          // of TIFF files).
          const auto rowBytes = static_cast<std::size_t>(x1 - x) * static_cast<std::size_t>(px);
          std::vector<unsigned char> padded;
          const unsigned char* data = bytes.data();
          if (x1 - x != tileSize || y1 - y != tileSize) {
            padded.assign(static_cast<std::size_t>(tileSize) * tileSize * px, 0);
            for (int row = 0; row < y1 - y; ++row)
              std::memcpy(padded.data() + static_cast<std::size_t>(row) * tileSize * px,
                          bytes.data() + static_cast<std::size_t>(row) * rowBytes, rowBytes);
            data = padded.data();
          }
          ok = out->write_tile(x, y, 0, TypeDesc::UNKNOWN, data, px, px * tileSize,
                               px * tileSize * tileSize);
        }
      } else {
        const auto px = static_cast<OIIO::stride_t>(encoder->pixelBytes());
        ok = out->write_scanlines(y0, std::min(y0 + tileSize, height), 0, TypeDesc::UNKNOWN,
                                  bytes.data(), px, px * width);
      }
      lock.lock();
      buffered -= bytes.size();
      if (!ok) {
        fail("write failed");
        break;
      }
      if (tiled)
        ++nextTile;
      else
        ++nextStrip;
      if (onRetire) onRetire(firstNeeded());
      ready.notify_all();
    }
    ready.notify_all();
  }
};

ImageWriter::ImageWriter(const fs::path& path, int width, int height, int tileSize,
                         const OutputOptions& options, const ImageMetadata& metadata)
    : state_(std::make_unique<State>()) {
  State& st = *state_;
  const ImageFormat format = formatForPath(path);
  const scene::PixelType pixelType = resolvePixelType(format, options.pixelType);
  OutputOptions opts = options;
  if (opts.tiled) opts.tileSize = tileSize;
  st.spec = specFor(path, width, height, opts, metadata, format, pixelType);
  st.encoder = std::make_unique<PixelEncoder>(
      st.spec, isInteger(pixelType), format == ImageFormat::Exr, options.transparent ? 4 : 3);
  st.path = path;
  st.tmp = temporaryPathFor(path);
  st.width = width;
  st.height = height;
  st.tileSize = tileSize;
  st.tilesX = (width + tileSize - 1) / tileSize;
  st.tilesY = (height + tileSize - 1) / tileSize;
  st.tileCount = static_cast<std::size_t>(st.tilesX) * st.tilesY;
  st.tiled = options.tiled;
  st.perChannelFormats = !st.spec.channelformats.empty();
  st.out = OIIO::ImageOutput::create(st.tmp.string());
  if (!st.out) throw OutputError(path.string() + ": no image writer: " + OIIO::geterror());
  if (!st.out->open(st.tmp.string(), st.spec)) {
    const std::string why = st.out->geterror();
    std::error_code ec;
    fs::remove(st.tmp, ec);
    throw OutputError(path.string() + ": cannot open for writing: " + why);
  }
  st.writer = std::thread([&st] { st.run(); });
}

ImageWriter::~ImageWriter() {
  if (!state_) return;
  abandon();
}

void ImageWriter::abandon() {
  State& st = *state_;
  {
    std::lock_guard lock(st.mutex);
    st.stopping = true;
  }
  st.ready.notify_all();
  if (st.writer.joinable()) st.writer.join();
  if (st.out) {
    st.out->close();
    st.out.reset();
    std::error_code ec;
    fs::remove(st.tmp, ec);
  }
}

void ImageWriter::onRetire(std::function<void(std::size_t firstNeeded)> callback) {
  std::lock_guard lock(state_->mutex);
  state_->onRetire = std::move(callback);
}

std::size_t ImageWriter::pixelBytes() const {
  return state_->encoder->pixelBytes();
}

std::size_t ImageWriter::peakBufferedBytes() const {
  std::lock_guard lock(state_->mutex);
  return state_->peakBuffered;
}

void ImageWriter::consume(const TileBuffer& tile) {
  State& st = *state_;
  const TileRect& r = tile.rect;
  const std::size_t pb = st.encoder->pixelBytes();
  std::vector<unsigned char> bytes(static_cast<std::size_t>(r.area()) * pb);
  for (std::size_t i = 0; i < tile.pixels.size(); ++i)
    st.encoder->encode(tile.pixels[i], bytes.data() + i * pb);
  if (st.onEncoded) st.onEncoded(r, bytes);
  consumeEncoded(r, std::move(bytes));
}

void ImageWriter::consumeEncoded(const TileRect& r, std::vector<unsigned char> bytes) {
  State& st = *state_;
  const std::size_t pb = st.encoder->pixelBytes();
  if (r.x0 % st.tileSize != 0 || r.y0 % st.tileSize != 0 || r.x1 > st.width || r.y1 > st.height ||
      r.width() > st.tileSize || r.height() > st.tileSize ||
      bytes.size() != static_cast<std::size_t>(r.area()) * pb)
    throw std::logic_error("ImageWriter: a tile off the writer's tile grid");
  const int tx = r.x0 / st.tileSize;
  const int ty = r.y0 / st.tileSize;
  const std::size_t rowBytes = static_cast<std::size_t>(r.width()) * pb;
  if (st.tiled) {
    std::lock_guard lock(st.mutex);
    if (!st.failure.empty()) throw OutputError(st.failure);
    st.buffered += bytes.size();
    st.peakBuffered = std::max(st.peakBuffered, st.buffered);
    st.pendingTiles[static_cast<std::size_t>(ty) * st.tilesX + tx] = std::move(bytes);
  } else {
    std::lock_guard lock(st.mutex);
    if (!st.failure.empty()) throw OutputError(st.failure);
    State::Strip& strip = st.strips[ty];
    if (strip.bytes.empty()) {
      const int rows = std::min(st.tileSize, st.height - ty * st.tileSize);
      strip.bytes.assign(static_cast<std::size_t>(st.width) * rows * pb, 0);
      st.buffered += strip.bytes.size();
      st.peakBuffered = std::max(st.peakBuffered, st.buffered);
    }
    for (int y = 0; y < r.height(); ++y)
      std::memcpy(strip.bytes.data() + (static_cast<std::size_t>(y) * st.width + r.x0) * pb,
                  bytes.data() + static_cast<std::size_t>(y) * rowBytes, rowBytes);
    ++strip.filled;
  }
  st.ready.notify_all();
}

void ImageWriter::onEncoded(
    std::function<void(const TileRect&, const std::vector<unsigned char>&)> callback) {
  state_->onEncoded = std::move(callback);
}

void ImageWriter::finish() {
  State& st = *state_;
  {
    std::unique_lock lock(st.mutex);
    st.ready.wait(lock, [&] { return st.done() || !st.failure.empty(); });
    if (st.failure.empty() && !st.done()) st.failure = st.path.string() + ": tiles missing";
  }
  st.ready.notify_all();
  if (st.writer.joinable()) st.writer.join();
  std::string failure = st.failure;
  if (failure.empty() && !st.out->close())
    failure = st.path.string() + ": cannot finish the file: " + st.out->geterror();
  if (!failure.empty()) {
    abandon();
    throw OutputError(failure);
  }
  st.out.reset();
  std::error_code ec;
  fs::rename(st.tmp, st.path, ec);
  if (ec) {
    fs::remove(st.tmp, ec);
    throw OutputError(st.path.string() +
                      ": cannot move the finished image into place: " + ec.message());
  }
}

std::vector<unsigned char> encodeForFile(const fs::path& path, const OutputOptions& options,
                                         const TileBuffer& tile) {
  const ImageFormat format = formatForPath(path);
  const scene::PixelType pixelType = resolvePixelType(format, options.pixelType);
  OutputOptions untiled = options;
  untiled.tiled = false;  // the layout of pixels, not of the file
  const OIIO::ImageSpec spec =
      specFor(path, tile.rect.width(), tile.rect.height(), untiled, {}, format, pixelType);
  const PixelEncoder encoder(spec, isInteger(pixelType), format == ImageFormat::Exr,
                             options.transparent ? 4 : 3);
  std::vector<unsigned char> bytes(tile.pixels.size() * encoder.pixelBytes());
  for (std::size_t i = 0; i < tile.pixels.size(); ++i)
    encoder.encode(tile.pixels[i], bytes.data() + i * encoder.pixelBytes());
  return bytes;
}

void writeImage(const fs::path& path, const ImageFilm& film, const OutputOptions& options,
                const ImageMetadata& metadata) {
  const int tileSize = options.tiled ? options.tileSize : kWholeImageStrip;
  ImageWriter writer(path, film.width(), film.height(), tileSize, options, metadata);
  for (const TileRect& r : makeTiles(film.width(), film.height(), tileSize)) {
    TileBuffer tile{r, {}};
    tile.pixels.reserve(static_cast<std::size_t>(r.area()));
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) tile.pixels.push_back(film.at(x, y));
    writer.consume(tile);
  }
  writer.finish();
}

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
  checkFileWritable(path);
  const fs::path tmp = temporaryPathFor(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw OutputError(path.string() + ": cannot write the file");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw OutputError(path.string() +
                      ": cannot move the finished file into place: " + ec.message());
  }
}

}  // namespace gt::tracer
