#include "tools/verify_command.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <OpenImageIO/half.h>
#include <OpenImageIO/imageio.h>

#include "glyphtrace/version.h"
#include "scene/field_reader.h"
#include "scene/scene_parser.h"
#include "tools/progress.h"
#include "tracer/image_output.h"
#include "tracer/pipeline.h"
#include "tracer/sha256.h"
#include "tracer/tile_queue.h"

namespace gt::tools {
namespace fs = std::filesystem;
using OIIO::TypeDesc;

namespace {

// ImageDescription's block (tracer/image_output.h): "glyphtrace VERSION", "key = value" lines,
// then the marker line and the resolved scene.
constexpr std::string_view kBlockHead = "glyphtrace ";
constexpr std::string_view kSceneMarker = "--- resolved scene ---";
constexpr std::string_view kKeySeparator = " = ";
// glyphtrace:data_files lines as sha256sum prints them: 64 hex digits, two spaces, the path.
constexpr std::size_t kSha256HexDigits = 64;
constexpr std::string_view kHashSeparator = "  ";
// The renderer may run this many rows of tiles ahead of the comparison (the row being compared
// and the next), so workers seldom wait, and memory holds two rows of tiles, never the image.
constexpr std::size_t kTileRowsInFlight = 2;
// Significant digits that tell neighbouring 8- and 16-bit codes apart (1/65535 ≈ 1.5e-5).
constexpr int kIntegerCodeDigits = 7;
constexpr std::size_t kValueText = 64;  // room for any value printed above

// The image is not what its scene makes: printed as "differs: ..." (not an error).
class Differs : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Provenance {
  std::string version;
  std::string resolvedScene;
  std::string dataFiles;  // glyphtrace:data_files; empty when none are recorded
  std::string renderer;   // glyphtrace:renderer: set by the preview and compare figures
};

bool isKey(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) != 0 || c == '_' || c == ':' || c == '.' || c == '-';
  });
}

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    lines.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return lines;
}

// TIFF keeps no free-form attributes, only the ImageDescription block, where a multi-line value
// (data_files) goes on in the lines that are not "key = value" ones.
std::optional<Provenance> fromDescription(const std::string& text) {
  if (!text.starts_with(kBlockHead)) return std::nullopt;
  const std::string marker = "\n" + std::string(kSceneMarker) + "\n";
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) return std::nullopt;
  Provenance p;
  p.resolvedScene = text.substr(at + marker.size());
  const std::vector<std::string> lines = linesOf(text.substr(0, at));
  p.version = lines.front().substr(kBlockHead.size());
  std::map<std::string, std::string> values;
  std::string* last = nullptr;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const std::size_t eq = line.find(kKeySeparator);
    if (eq != std::string::npos && isKey(std::string_view(line).substr(0, eq))) {
      last = &values[line.substr(0, eq)];
      *last = line.substr(eq + kKeySeparator.size());
    } else if (last != nullptr) {
      last->append("\n").append(line);
    }
  }
  p.dataFiles = values["data_files"];
  p.renderer = values["renderer"];
  return p;
}

Provenance readProvenance(const OIIO::ImageSpec& spec, const fs::path& image) {
  if (spec.find_attribute("glyphtrace:scene") != nullptr) {
    Provenance p;
    p.version = spec.get_string_attribute("glyphtrace:version");
    p.resolvedScene = spec.get_string_attribute("glyphtrace:scene");
    p.dataFiles = spec.get_string_attribute("glyphtrace:data_files");
    p.renderer = spec.get_string_attribute("glyphtrace:renderer");
    return p;
  }
  if (auto p = fromDescription(spec.get_string_attribute("ImageDescription"))) return *p;
  throw std::runtime_error(image.string() +
                           ": not a glyphtrace image (no glyphtrace:scene metadata, and no "
                           "glyphtrace block in ImageDescription); verify checks images that "
                           "glyphtrace render wrote");
}

struct DataFile {
  std::string sha256;
  fs::path path;
};

std::vector<DataFile> parseDataFiles(const std::string& text, const fs::path& image) {
  std::vector<DataFile> files;
  if (text.empty()) return files;
  const std::vector<std::string> lines = linesOf(text);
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

// Prints each data file that is missing or changed; returns how many are.
std::size_t checkDataFiles(const std::vector<DataFile>& files) {
  std::size_t bad = 0;
  for (const DataFile& f : files) {
    std::error_code ec;
    if (!fs::is_regular_file(f.path, ec)) {
      std::printf("data: %s: missing\n", f.path.c_str());
      ++bad;
      continue;
    }
    const std::string now = tracer::sha256FileHex(f.path);
    if (now != f.sha256) {
      std::printf("data: %s: changed (sha256 was %s, now %s)\n", f.path.c_str(), f.sha256.c_str(),
                  now.c_str());
      ++bad;
    }
  }
  return bad;
}

// ------------------------------------------------------------------------------ pixel layout

struct Channel {
  std::string name;
  TypeDesc type;
  std::size_t fileOffset = 0;    // bytes into one of the file's pixels
  std::size_t renderOffset = 0;  // bytes into one of encodeForFile's pixels
};

struct Layout {
  std::vector<Channel> channels;  // in the file's order
  std::size_t filePixelBytes = 0;
  std::size_t renderPixelBytes = 0;
  bool sameOrder =
      false;  // the file's pixel bytes are laid out as the render's: rows compare whole
};

const char* formatNameOf(tracer::ImageFormat format) {
  switch (format) {
    case tracer::ImageFormat::Png:
      return "png";
    case tracer::ImageFormat::Tiff:
      return "tiff";
    case tracer::ImageFormat::Exr:
      return "openexr";
  }
  return "?";
}

// The channels encodeForFile writes, in its order, as tracer/image_output.cpp lays them out:
// colour, alpha when transparent, and for EXR Z (float), N.x N.y N.z AO (the colour type) and
// id (uint32). layoutFor checks the sum against encodeForFile's own pixel size, so a change there
// fails loudly instead of comparing the wrong bytes.
std::vector<std::pair<std::string, TypeDesc>> renderChannels(tracer::ImageFormat format,
                                                             TypeDesc color, bool transparent) {
  std::vector<std::pair<std::string, TypeDesc>> out{{"R", color}, {"G", color}, {"B", color}};
  if (transparent) out.emplace_back("A", color);
  if (format == tracer::ImageFormat::Exr) {
    out.emplace_back("Z", TypeDesc::FLOAT);
    for (const char* name : {"N.x", "N.y", "N.z", "AO"}) out.emplace_back(name, color);
    out.emplace_back("id", TypeDesc::UINT32);
  }
  return out;
}

std::string joined(std::vector<std::string> names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}

// The file's format, size and channels against what the resolved scene writes; throws Differs.
Layout layoutFor(const OIIO::ImageInput& in, const scene::Scene& s,
                 const tracer::OutputOptions& options) {
  const OIIO::ImageSpec& spec = in.spec();
  const tracer::ImageFormat format = tracer::formatForPath(s.output.file);
  if (std::string(in.format_name()) != formatNameOf(format))
    throw Differs(std::string("the image is a ") + in.format_name() +
                  " file; the resolved scene writes " + formatNameOf(format) +
                  " (output.file = " + s.output.file.string() + ")");
  if (spec.width != s.output.width || spec.height != s.output.height)
    throw Differs("the image is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                  " pixels; the resolved scene makes " + std::to_string(s.output.width) + "x" +
                  std::to_string(s.output.height));
  const TypeDesc color = tracer::oiioType(tracer::resolvePixelType(format, options.pixelType));
  const auto expected = renderChannels(format, color, options.transparent);

  std::vector<std::string> fileNames(spec.channelnames.begin(), spec.channelnames.end());
  std::vector<std::string> renderNames;
  for (const auto& [name, type] : expected) renderNames.push_back(name);
  std::vector<std::string> a = fileNames, b = renderNames;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  if (a != b || static_cast<int>(fileNames.size()) != spec.nchannels)
    throw Differs("the image has channels " + joined(fileNames) + "; the resolved scene writes " +
                  joined(renderNames));

  Layout layout;
  std::map<std::string, std::pair<TypeDesc, std::size_t>> renderAt;
  for (const auto& [name, type] : expected) {
    renderAt[name] = {type, layout.renderPixelBytes};
    layout.renderPixelBytes += type.size();
  }
  tracer::TileBuffer probe{{0, 0, 1, 1}, std::vector<tracer::PixelResult>(1)};
  if (tracer::encodeForFile(s.output.file, options, probe).size() != layout.renderPixelBytes)
    throw std::logic_error(
        "verify: encodeForFile's pixel layout is not the one tools/verify_command.cpp expects "
        "(renderChannels); update it with tracer/image_output.cpp");
  for (int c = 0; c < spec.nchannels; ++c) {
    const auto& [type, offset] = renderAt.at(fileNames[c]);
    if (spec.channelformat(c) != type)
      throw Differs("channel " + fileNames[c] + " is " + spec.channelformat(c).c_str() +
                    " in the image; the resolved scene writes " + type.c_str());
    layout.channels.push_back({fileNames[c], type, layout.filePixelBytes, offset});
    layout.filePixelBytes += type.size();
  }
  layout.sameOrder = fileNames == renderNames;
  return layout;
}

// ------------------------------------------------------------------------------ comparison

double valueOf(const unsigned char* p, TypeDesc type) {
  switch (type.basetype) {
    case TypeDesc::UINT8: {
      std::uint8_t v = 0;
      std::memcpy(&v, p, sizeof v);
      return v / static_cast<double>(std::numeric_limits<std::uint8_t>::max());
    }
    case TypeDesc::UINT16: {
      std::uint16_t v = 0;
      std::memcpy(&v, p, sizeof v);
      return v / static_cast<double>(std::numeric_limits<std::uint16_t>::max());
    }
    case TypeDesc::UINT32: {  // id: an index, not a normalised value
      std::uint32_t v = 0;
      std::memcpy(&v, p, sizeof v);
      return v;
    }
    case TypeDesc::HALF: {
      half v;
      std::memcpy(&v, p, sizeof v);
      return static_cast<float>(v);
    }
    case TypeDesc::FLOAT: {
      float v = 0.0f;
      std::memcpy(&v, p, sizeof v);
      return v;
    }
    default:
      break;
  }
  throw std::logic_error("verify: no value for a channel of type " + std::string(type.c_str()));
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

struct Difference {
  tracer::TileRect tile{};
  std::size_t pixels = 0;  // pixels of the tile with any channel different
  std::string channel;
  int x = 0, y = 0;
  std::string fileValue, renderValue;
  double size = -1.0;  // |file − render|; +inf for a non-finite difference
};

struct Band {
  int row = 0;                     // tile row
  std::vector<std::size_t> tiles;  // the tiles to compare in it, left to right
};

// Compares each re-rendered tile with the file, one row of tiles at a time in increasing order,
// so that a scanline file (a PNG has no random access) is read front to back, once, and only
// one row of tiles of it is in memory. Tiles arrive from any thread, in any order; a row is
// compared once all its tiles are in. The first differing tile in row-major order stops it.
class TileComparer final : public tracer::TileSink {
 public:
  TileComparer(OIIO::ImageInput& in, const fs::path& image, const Layout& layout,
               const fs::path& formatPath, const tracer::OutputOptions& options,
               const std::vector<tracer::TileRect>& tiles, const std::vector<std::size_t>& chosen,
               int tileSize)
      : in_(in),
        image_(image),
        layout_(layout),
        formatPath_(formatPath),
        options_(options),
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

  void consume(const tracer::TileBuffer& tile) override {
    if (stopped_.load()) return;
    std::vector<unsigned char> bytes = tracer::encodeForFile(formatPath_, options_, tile);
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

  bool stopped() const { return stopped_.load(); }
  std::size_t comparedTiles() const {
    std::lock_guard lock(mutex_);
    return compared_;
  }
  std::optional<Difference> difference() const {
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
    const std::size_t rowBytes = static_cast<std::size_t>(width_) * layout_.filePixelBytes;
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
      const std::vector<unsigned char>& rendered = pending_.at(t);
      compareTile(tiles_[t], rendered, rows_.data() + rowBytes * (y0 - readY0), rowBytes);
      pending_.erase(t);
      ++compared_;
      if (difference_) return;
    }
  }

  void compareTile(const tracer::TileRect& r, const std::vector<unsigned char>& rendered,
                   const unsigned char* fileRows, std::size_t rowBytes) {
    const std::size_t fpb = layout_.filePixelBytes;
    const std::size_t rpb = layout_.renderPixelBytes;
    Difference d;
    d.tile = r;
    for (int y = r.y0; y < r.y1; ++y) {
      const unsigned char* file =
          fileRows + rowBytes * static_cast<std::size_t>(y - r.y0) + fpb * r.x0;
      const unsigned char* render =
          rendered.data() + rpb * static_cast<std::size_t>(y - r.y0) * r.width();
      if (layout_.sameOrder && std::memcmp(file, render, fpb * r.width()) == 0) continue;
      for (int x = r.x0; x < r.x1; ++x) {
        const unsigned char* fp = file + fpb * (x - r.x0);
        const unsigned char* rp = render + rpb * (x - r.x0);
        bool differs = false;
        for (const Channel& c : layout_.channels) {
          if (std::memcmp(fp + c.fileOffset, rp + c.renderOffset, c.type.size()) == 0) continue;
          differs = true;
          const double a = valueOf(fp + c.fileOffset, c.type);
          const double b = valueOf(rp + c.renderOffset, c.type);
          const double size =
              std::isfinite(a - b) ? std::abs(a - b) : std::numeric_limits<double>::infinity();
          if (size > d.size) {
            d.size = size;
            d.channel = c.name;
            d.x = x;
            d.y = y;
            d.fileValue = valueText(a, c.type);
            d.renderValue = valueText(b, c.type);
          }
        }
        d.pixels += differs;
      }
    }
    if (d.pixels > 0) difference_ = d;
  }

  OIIO::ImageInput& in_;
  const fs::path image_;
  const Layout& layout_;
  const fs::path formatPath_;
  const tracer::OutputOptions options_;
  const std::vector<tracer::TileRect>& tiles_;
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
  std::optional<Difference> difference_;
  std::atomic<bool> stopped_{false};
};

// `k` distinct tiles of `n`, in increasing order: a partial Fisher–Yates shuffle driven by the
// seed alone (std::mt19937_64's output is fixed by the standard; the draws below avoid the
// library-specific distributions), so a seed names the same tiles on every machine.
std::vector<std::size_t> drawTiles(std::size_t n, std::size_t k, std::uint64_t seed) {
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

std::string rectText(const tracer::TileRect& r) {
  return "(" + std::to_string(r.x0) + "," + std::to_string(r.y0) + ")-(" + std::to_string(r.x1) +
         "," + std::to_string(r.y1) + ")";
}

// Renders the chosen tiles on the renderer's worker count, in increasing order, into `sink`.
tracer::RenderStats renderChosen(const tracer::Renderer& renderer,
                                 const std::vector<tracer::TileRect>& tiles,
                                 const std::vector<std::size_t>& chosen, tracer::TileSink& sink,
                                 const TileComparer& comparer, ProgressReporter& reporter) {
  const auto start = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<std::uint64_t> rays{0};
  std::mutex progressMutex;
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
  auto work = [&] {
    try {
      while (!failed.load() && !comparer.stopped()) {
        const std::size_t i = next++;
        if (i >= chosen.size()) return;
        std::uint64_t tileRays = 0;
        sink.consume(renderer.renderTile(tiles[chosen[i]], &tileRays));
        rays += tileRays;
        const std::lock_guard lock(progressMutex);
        reporter.update({++done, chosen.size(), rays.load()});
      }
    } catch (...) {
      const std::lock_guard lock(progressMutex);
      if (!failure) failure = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> workers;
  const int count = std::min<int>(renderer.workerCount(), static_cast<int>(chosen.size()));
  for (int i = 1; i < count; ++i) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();
  if (failure) std::rethrow_exception(failure);
  tracer::RenderStats stats;
  stats.rays = rays.load();
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace

int runVerify(const VerifyOptions& o) {
  try {
    const fs::path image = fs::absolute(o.image);
    OIIO::ImageSpec config;
    // The bytes as stored: OIIO would otherwise premultiply a PNG's or TIFF's unassociated alpha.
    config.attribute("oiio:UnassociatedAlpha", 1);
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(image.string(), &config);
    if (!in)
      throw std::runtime_error(image.string() + ": cannot read the image: " + OIIO::geterror());
    const Provenance provenance = readProvenance(in->spec(), image);
    if (!provenance.renderer.empty())
      throw std::runtime_error(image.string() + ": made by " + provenance.renderer +
                               ", not by glyphtrace render; verify re-renders traced images only");

    const std::vector<DataFile> dataFiles = parseDataFiles(provenance.dataFiles, image);
    if (const std::size_t bad = checkDataFiles(dataFiles); bad > 0) {
      std::printf(
          "not re-rendered: %zu of %zu data files %s missing or changed, so the render "
          "cannot give the same image\n",
          bad, dataFiles.size(), bad == 1 ? "is" : "are");
      return 1;
    }
    if (!o.quiet) {
      if (dataFiles.empty())
        std::printf("data: no data files recorded\n");
      else
        std::printf("data: %zu file%s unchanged\n", dataFiles.size(),
                    dataFiles.size() == 1 ? "" : "s");
    }
    if (provenance.version != kVersion)
      std::fprintf(stderr,
                   "glyphtrace: warning: %s was made by glyphtrace %s, this is %s: a difference "
                   "may come from the renderer rather than the inputs\n",
                   image.c_str(), provenance.version.c_str(), kVersion);

    const scene::Scene scene =
        scene::parseScene(provenance.resolvedScene, image.string() + " (glyphtrace:scene)");
    const OIIO::ImageSpec& spec = in->spec();
    // A tiled file is compared in its own tiles, so each row of tiles reads whole file tiles.
    const int tileSize = spec.tile_width > 0 && spec.tile_width == spec.tile_height
                             ? spec.tile_width
                             : scene.output.tileSize;
    const tracer::OutputOptions options = tracer::outputOptionsFor(scene, tileSize);
    const Layout layout = layoutFor(*in, scene, options);

    const frame::PreparedFrame frame = frame::prepareFrame(scene);
    tracer::RenderControl control;
    control.threads = o.threads;
    control.tileSize = tileSize;
    tracer::FrameRenderer parts(frame, control);
    const std::vector<tracer::TileRect> tiles = parts.renderer().tiles();

    std::vector<std::size_t> chosen;
    if (o.sample && *o.sample < tiles.size()) {
      const std::uint64_t seed = o.seed.value_or(std::random_device{}());
      chosen = drawTiles(tiles.size(), *o.sample, seed);
      if (!o.quiet) {
        std::string list;
        for (const std::size_t t : chosen) list += (list.empty() ? "" : ", ") + rectText(tiles[t]);
        std::printf("tiles: %zu of %zu, drawn with --seed %llu: %s\n", chosen.size(), tiles.size(),
                    static_cast<unsigned long long>(seed), list.c_str());
      }
    } else {
      chosen.resize(tiles.size());
      for (std::size_t i = 0; i < tiles.size(); ++i) chosen[i] = i;
      if (!o.quiet) std::printf("tiles: all %zu (%d pixels square)\n", tiles.size(), tileSize);
    }
    std::fflush(stdout);

    TileComparer comparer(*in, image, layout, scene.output.file, options, tiles, chosen, tileSize);
    ProgressReporter reporter(o.quiet, stderr);
    tracer::RenderStats stats;
    if (chosen.size() == tiles.size()) {
      const std::size_t tilesX = (static_cast<std::size_t>(spec.width) + tileSize - 1) / tileSize;
      tracer::TileQueue queue(tiles.size(), kTileRowsInFlight * tilesX);
      std::atomic<bool> stop{false};
      comparer.onRetire([&](std::size_t firstNeeded) { queue.retireBelow(firstNeeded); });
      comparer.onDifference([&] {
        stop = true;
        queue.close();
      });
      tracer::RenderJob job;
      job.sink = &parts.sinkFor(comparer);
      job.queue = &queue;
      job.progress = [&](const tracer::RenderProgress& p) { reporter.update(p); };
      job.cancel = &stop;
      stats = parts.renderer().render(job);
    } else {
      stats = renderChosen(parts.renderer(), tiles, chosen, parts.sinkFor(comparer), comparer,
                           reporter);
    }

    reporter.finish(stats);
    if (const std::optional<Difference> d = comparer.difference()) {
      std::printf(
          "differs: tile %s, largest difference: channel %s at pixel (%d,%d): file %s vs "
          "render %s\n",
          rectText(d->tile).c_str(), d->channel.c_str(), d->x, d->y, d->fileValue.c_str(),
          d->renderValue.c_str());
      if (!o.quiet)
        std::printf("%zu of %d pixels of that tile differ; later tiles were not compared\n",
                    d->pixels, d->tile.area());
      return 1;
    }
    if (comparer.comparedTiles() != chosen.size())
      throw std::runtime_error("verify: only " + std::to_string(comparer.comparedTiles()) + " of " +
                               std::to_string(chosen.size()) + " tiles were compared");
    if (chosen.size() == tiles.size())
      std::printf("identical\n");
    else
      std::printf("identical (%zu of %zu tiles re-rendered)\n", chosen.size(), tiles.size());
    return 0;
  } catch (const Differs& e) {
    std::printf("differs: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  }
  return 1;
}

}  // namespace gt::tools
