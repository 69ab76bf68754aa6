#include "tracer/memory_estimate.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "tracer/image_output.h"

namespace gt::tracer {
namespace {

constexpr std::size_t kCheckpointIndexBytesPerTile = sizeof(std::int64_t) + sizeof(std::uint32_t);
constexpr double kKiB = 1024.0;

std::size_t fieldBytes(const scene::VectorField& f) {
  std::size_t b = (f.positions.capacity() + f.vectors.capacity()) * sizeof(glm::vec3);
  for (const scene::NamedScalar& s : f.scalars) b += s.values.capacity() * sizeof(float);
  return b;
}

std::size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  if (!(statm >> pages >> resident)) return 0;
  return resident * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

}  // namespace

std::string formatBytes(std::size_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= kKiB && u < 4) {
    v /= kKiB;
    ++u;
  }
  char text[32];
  std::snprintf(text, sizeof text, u == 0 ? "%.0f %s" : "%.1f %s", v, units[u]);
  return text;
}

std::string MemoryEstimate::describe() const {
  return formatBytes(total()) + " (data " + formatBytes(data) + ", BVH " + formatBytes(bvh) +
         ", image buffers " + formatBytes(image) + ", worker tiles " + formatBytes(workers) +
         ", checkpoint index " + formatBytes(checkpoint) + ", process " + formatBytes(base) + ")";
}

std::size_t imageBufferBytes(const ImageLayout& l) {
  const std::size_t tilePixels = static_cast<std::size_t>(l.tileSize) * l.tileSize;
  if (l.tiled) return l.windowTiles * tilePixels * l.filePixelBytes;
  // Every strip the window reaches into may have started: a strip each tilesX tiles of the
  // window, and the one being written.
  const std::size_t tilesX = static_cast<std::size_t>((l.width + l.tileSize - 1) / l.tileSize);
  const std::size_t tilesY = static_cast<std::size_t>((l.height + l.tileSize - 1) / l.tileSize);
  const std::size_t strip = static_cast<std::size_t>(l.width) * l.tileSize * l.filePixelBytes;
  const std::size_t reached = (l.windowTiles + tilesX - 1) / std::max<std::size_t>(tilesX, 1) + 1;
  return strip * std::min(reached, tilesY);
}

MemoryEstimate estimateMemory(const frame::PreparedFrame& frame, const ImageLayout& l) {
  MemoryEstimate e;
  e.data = fieldBytes(frame.field) + frame.glyphs.bytes();
  if (frame.data && frame.data.get() != nullptr) e.data += fieldBytes(*frame.data);
  const bool halos = frame.resolved.glyphs.halo.style != scene::HaloStyle::None;
  e.bvh = frame.glyphs.count() * kBvhPeakBytesPerGlyph * (halos ? 2 : 1);
  for (const frame::ContextObject& c : frame.context) {
    e.bvh += c.mesh.triangleCount() * kBvhPeakBytesPerTriangle;
    e.bvh += c.tubes.segmentStarts.size() * kBvhPeakBytesPerSegment;
  }
  e.image = imageBufferBytes(l);
  const std::size_t tilePixels = static_cast<std::size_t>(l.tileSize) * l.tileSize;
  // Each worker holds its PixelResults and the checkpoint's compressed copy of them.
  e.workers =
      static_cast<std::size_t>(std::max(l.threads, 1)) * tilePixels * sizeof(PixelResult) * 2;
  if (l.checkpoint) {
    const std::size_t tiles = static_cast<std::size_t>((l.width + l.tileSize - 1) / l.tileSize) *
                              static_cast<std::size_t>((l.height + l.tileSize - 1) / l.tileSize);
    e.checkpoint = tiles * kCheckpointIndexBytesPerTile;
  }
  e.base = kBaseProcessBytes;
  return e;
}

std::optional<std::size_t> availableMemory() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::size_t value = 0;
  std::string unit;
  while (meminfo >> key >> value >> unit) {
    if (key == "MemAvailable:") return value * static_cast<std::size_t>(kKiB) + residentBytes();
  }
  return std::nullopt;
}

std::size_t parseByteSize(const std::string& text, const std::string& what) {
  const std::string allowed =
      "; allowed: a size such as 8GiB, 512MiB, 2.5G, 800M or a number of bytes";
  std::istringstream in(text);
  double value = 0.0;
  if (!(in >> value) || !std::isfinite(value) || value <= 0.0)
    throw std::invalid_argument(what + ": '" + text + "' is not a size" + allowed);
  std::string unit;
  in >> unit;
  std::transform(unit.begin(), unit.end(), unit.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  double scale = 1.0;
  if (unit.empty() || unit == "b")
    scale = 1.0;
  else if (unit == "k" || unit == "kb" || unit == "kib")
    scale = kKiB;
  else if (unit == "m" || unit == "mb" || unit == "mib")
    scale = kKiB * kKiB;
  else if (unit == "g" || unit == "gb" || unit == "gib")
    scale = kKiB * kKiB * kKiB;
  else if (unit == "t" || unit == "tb" || unit == "tib")
    scale = kKiB * kKiB * kKiB * kKiB;
  else
    throw std::invalid_argument(what + ": '" + text + "' has an unknown unit '" + unit + "'" +
                                allowed);
  const double bytes = value * scale;
  if (bytes > static_cast<double>(std::numeric_limits<std::size_t>::max() / 2))
    throw std::invalid_argument(what + ": '" + text + "' is too large" + allowed);
  return static_cast<std::size_t>(bytes);
}

void checkMemory(const MemoryEstimate& e, const frame::PreparedFrame& frame, const ImageLayout& l,
                 std::optional<std::size_t> limit) {
  const std::optional<std::size_t> available = availableMemory();
  std::size_t budget = 0;
  std::string against;
  if (limit) {
    budget = *limit;
    against = "--max-memory " + formatBytes(*limit);
  }
  if (available && (!limit || *available < budget)) {
    budget = *available;
    against = formatBytes(*available) + " available on this machine";
  }
  if (budget == 0 || e.total() <= budget) return;

  std::string msg = "this render needs about " + e.describe() + ", more than " + against + ".";
  const std::size_t other = e.total() - e.image;
  std::vector<std::string> fits;
  if (!l.tiled && other < budget) {
    ImageLayout tiled = l;
    tiled.tiled = true;
    // The smallest window that keeps the workers busy (tracer/render_job.cpp).
    tiled.windowTiles = std::max<std::size_t>(2 * static_cast<std::size_t>(l.threads), 4);
    const std::size_t small = imageBufferBytes(tiled);
    if (other + small <= budget)
      fits.push_back("a tiled file (output.tiled = true with a .tif or .exr output) needs " +
                     formatBytes(small) + " of image buffers instead of " + formatBytes(e.image));
  }
  if (l.tiled && e.image > 0 && other < budget) {
    fits.push_back("a smaller tile cache (--tile-cache) would hold the image buffers under " +
                   formatBytes(budget - other));
  }
  const std::size_t perGlyph =
      e.bvh / std::max<std::size_t>(frame.glyphs.count(), 1) +
      frame.glyphs.bytes() / std::max<std::size_t>(frame.glyphs.count(), 1);
  const std::size_t fixed = e.image + e.workers + e.checkpoint + e.base;
  if (perGlyph > 0 && fixed < budget) {
    const std::size_t glyphs = (budget - fixed) / perGlyph;
    if (glyphs < frame.glyphs.count())
      fits.push_back("at most about " + std::to_string(glyphs) + " glyphs (this frame has " +
                     std::to_string(frame.glyphs.count()) +
                     "): a coarser grid or a visibility threshold that hides more of them");
  }
  if (fits.empty()) fits.emplace_back("a machine with more memory, or a smaller image");
  msg += " What would fit:";
  for (const std::string& f : fits) msg += "\n  - " + f;
  throw OutputError(msg);
}

}  // namespace gt::tracer
