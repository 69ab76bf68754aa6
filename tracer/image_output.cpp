#include "tracer/image_output.h"

#include "tracer/annotations.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <mutex>
#include <string_view>
#include <system_error>
#include <thread>

#include <charconv>

#include <OpenImageIO/half.h>
#include <OpenImageIO/imageio.h>
#include <glm/common.hpp>

#include "materials/colormap.h"
#include "scene/text_input.h"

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

// ImageDescription's block: "glyphtrace VERSION", then "key = value" lines (a multi-line value
// goes on in lines that are not "key = value" ones), the marker line and the resolved scene.
constexpr std::string_view kBlockHead = "glyphtrace ";
constexpr std::string_view kSceneMarker = "--- resolved scene ---";
constexpr std::string_view kKeySeparator = " = ";
constexpr const char* kAttributePrefix = "glyphtrace:";
constexpr const char* kSha256Key = "scene_sha256";
constexpr const char* kSeedKey = "seed";
// The DateTime form of TIFF and EXIF, which OIIO keeps for every format.
constexpr const char* kDateTimeFormat = "%Y:%m:%d %H:%M:%S";

std::string metadataBlock(const ImageMetadata& m) {
  std::string text(kBlockHead);
  text += m.version;
  text.append("\n").append(kSha256Key).append(kKeySeparator).append(m.sceneSha256);
  text.append("\n").append(kSeedKey).append(kKeySeparator).append(std::to_string(m.seed));
  text += "\n";
  for (const auto& [k, v] : m.extra) text.append(k).append(kKeySeparator).append(v).append("\n");
  text.append(kSceneMarker).append("\n");
  text += m.resolvedScene;
  return text;
}

bool isKey(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) != 0 || c == '_' || c == ':' || c == '.' || c == '-';
  });
}

std::uint64_t parseSeed(const std::string& text) {
  std::uint64_t seed = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), seed);
  if (ec != std::errc() || end != text.data() + text.size())
    throw OutputError("glyphtrace:seed '" + text + "' is not an unsigned integer");
  return seed;
}

// The inverse of metadataBlock: the version, the named keys and the extras in their order.
std::optional<ImageMetadata> fromDescription(const std::string& text) {
  if (!text.starts_with(kBlockHead)) return std::nullopt;
  const std::string marker = "\n" + std::string(kSceneMarker) + "\n";
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) return std::nullopt;
  ImageMetadata m;
  m.resolvedScene = text.substr(at + marker.size());
  const std::vector<std::string> lines = scene::text::splitLines(text.substr(0, at));
  m.version = lines.front().substr(kBlockHead.size());
  std::vector<std::pair<std::string, std::string>> values;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const std::size_t eq = line.find(kKeySeparator);
    if (eq != std::string::npos && isKey(std::string_view(line).substr(0, eq)))
      values.emplace_back(line.substr(0, eq), line.substr(eq + kKeySeparator.size()));
    else if (!values.empty())
      values.back().second.append("\n").append(line);
  }
  for (auto& [k, v] : values) {
    if (k == kSha256Key)
      m.sceneSha256 = std::move(v);
    else if (k == kSeedKey)
      m.seed = parseSeed(v);
    else
      m.extra.emplace_back(std::move(k), std::move(v));
  }
  return m;
}

void putChannel(unsigned char* out, float value, const TypeDesc& type) {
  if (type == TypeDesc::HALF) {
    const half h(value);
    std::memcpy(out, &h, sizeof h);
    return;
  }
  std::memcpy(out, &value, sizeof value);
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

std::string ImageMetadata::extraValue(const std::string& key) const {
  for (const auto& [k, v] : extra)
    if (k == key) return v;
  return {};
}

std::optional<ImageMetadata> readMetadata(const OIIO::ImageSpec& spec) {
  std::optional<ImageMetadata> m;
  const std::string prefix = kAttributePrefix;
  if (spec.find_attribute(prefix + "scene") != nullptr) {
    m.emplace();
    m->version = spec.get_string_attribute(prefix + "version");
    m->resolvedScene = spec.get_string_attribute(prefix + "scene");
    m->sceneSha256 = spec.get_string_attribute(prefix + kSha256Key);
    m->seed = parseSeed(spec.get_string_attribute(prefix + kSeedKey));
    for (const OIIO::ParamValue& p : spec.extra_attribs) {
      const std::string name = p.name().string();
      if (!name.starts_with(prefix)) continue;
      const std::string key = name.substr(prefix.size());
      if (key == "version" || key == "scene" || key == kSha256Key || key == kSeedKey) continue;
      m->extra.emplace_back(key, spec.get_string_attribute(name));
    }
  } else {
    m = fromDescription(spec.get_string_attribute("ImageDescription"));
  }
  if (m) {
    if (const std::string when = spec.get_string_attribute("DateTime"); !when.empty()) {
      std::tm utc{};
      const char* end = strptime(when.c_str(), kDateTimeFormat, &utc);
      if (end != nullptr && *end == 0) m->timestamp = timegm(&utc);
    }
  }
  return m;
}

PixelLayout pixelLayoutFor(const fs::path& path, const OutputOptions& options) {
  const ImageFormat format = formatForPath(path);
  const TypeDesc color = oiioType(resolvePixelType(format, options.pixelType));
  PixelLayout layout;
  layout.colorChannels = options.transparent ? 4 : 3;
  const auto add = [&](const char* name, TypeDesc type) {
    layout.channels.push_back({name, type, layout.pixelBytes});
    layout.pixelBytes += type.size();
  };
  for (const char* name : {"R", "G", "B", "A"})
    if (layout.channels.size() < static_cast<std::size_t>(layout.colorChannels)) add(name, color);
  if (format == ImageFormat::Exr) {
    add("Z", TypeDesc::FLOAT);  // depth needs float's range; the other AOVs follow the colour
    for (const char* name : {"N.x", "N.y", "N.z", "AO"}) add(name, color);
    add("id", TypeDesc::UINT32);
  }
  return layout;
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
  // A figure file (.pdf, .svg: tracer/annotations.h) is written by Cairo, not OIIO.
  if (!isVectorFigurePath(path)) formatForPath(path);
  scene::checkFileWritable(path);
}

namespace {

// The native bytes of one pixel, channel by channel as pixelLayoutFor lays them out.
class PixelEncoder {
 public:
  PixelEncoder(const PixelLayout& layout, bool integer, bool exr)
      : layout_(layout), integer_(integer), exr_(exr) {
    for (const FileChannel& c : layout_.channels) sources_.push_back(sourceOf(c.name));
  }
  std::size_t pixelBytes() const { return layout_.pixelBytes; }

  void encode(const PixelResult& p, unsigned char* out) const {
    if (exr_) {
      // Linear float channels as they are, the id as its bits.
      for (std::size_t c = 0; c < sources_.size(); ++c) {
        const TypeDesc type = layout_.channels[c].type;
        if (sources_[c] == Source::Id)
          std::memcpy(out, &p.id, sizeof p.id);
        else
          putChannel(out, valueOf(p, sources_[c]), type);
        out += type.size();
      }
      return;
    }
    const glm::vec4 v = encodePixel(p.rgba, integer_);
    float channels[4] = {v.r, v.g, v.b, v.a};
    // OIIO's own float → integer conversion, so the values match what it always wrote.
    OIIO::convert_pixel_values(TypeDesc::FLOAT, channels, layout_.channels.front().type, out,
                               layout_.colorChannels);
  }

 private:
  enum class Source { R, G, B, A, Z, Nx, Ny, Nz, Ao, Id };
  static Source sourceOf(const std::string& name) {
    static const std::map<std::string, Source> kSources{
        {"R", Source::R},   {"G", Source::G},    {"B", Source::B},    {"A", Source::A},
        {"Z", Source::Z},   {"N.x", Source::Nx}, {"N.y", Source::Ny}, {"N.z", Source::Nz},
        {"AO", Source::Ao}, {"id", Source::Id}};
    return kSources.at(name);
  }
  static float valueOf(const PixelResult& p, Source s) {
    switch (s) {
      case Source::R:
        return p.rgba.r;
      case Source::G:
        return p.rgba.g;
      case Source::B:
        return p.rgba.b;
      case Source::A:
        return p.rgba.a;
      case Source::Z:
        return p.depth;
      case Source::Nx:
        return p.normal.x;
      case Source::Ny:
        return p.normal.y;
      case Source::Nz:
        return p.normal.z;
      case Source::Ao:
        return p.ao;
      case Source::Id:
        break;
    }
    return 0.0f;
  }

  PixelLayout layout_;
  bool integer_, exr_;
  std::vector<Source> sources_;
};

OIIO::ImageSpec specFor(const fs::path& path, int width, int height, const OutputOptions& options,
                        const ImageMetadata& metadata, ImageFormat format,
                        scene::PixelType pixelType) {
  const bool integer = isInteger(pixelType);
  const PixelLayout layout = pixelLayoutFor(path, options);
  OIIO::ImageSpec spec(width, height, static_cast<int>(layout.channels.size()),
                       oiioType(pixelType));
  spec.channelnames.clear();
  for (const FileChannel& c : layout.channels) {
    spec.channelnames.push_back(c.name);
    spec.channelformats.push_back(c.type);
  }
  spec.alpha_channel = options.transparent ? 3 : -1;
  if (format == ImageFormat::Exr) {
    spec.z_channel = layout.colorChannels;
    spec.attribute("compression", "zip");
  } else {
    spec.channelformats.clear();  // one type for every channel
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
  const std::string prefix = kAttributePrefix;
  spec.attribute(prefix + "version", metadata.version);
  spec.attribute(prefix + kSha256Key, metadata.sceneSha256);
  spec.attribute(prefix + "scene", metadata.resolvedScene);
  spec.attribute(prefix + kSeedKey, std::to_string(metadata.seed));
  for (const auto& [k, v] : metadata.extra) spec.attribute(prefix + k, v);
  spec.attribute("ImageDescription", metadataBlock(metadata));
  if (metadata.timestamp) {
    const std::time_t t = static_cast<std::time_t>(*metadata.timestamp);
    std::tm utc{};
    gmtime_r(&t, &utc);
    char text[32];
    std::strftime(text, sizeof text, kDateTimeFormat, &utc);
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
  st.encoder = std::make_unique<PixelEncoder>(pixelLayoutFor(path, options), isInteger(pixelType),
                                              format == ImageFormat::Exr);
  st.path = path;
  st.tmp = scene::temporaryPathFor(path);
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
  const PixelEncoder encoder(pixelLayoutFor(path, options), isInteger(pixelType),
                             format == ImageFormat::Exr);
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

}  // namespace gt::tracer
