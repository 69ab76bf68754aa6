#include "tracer/checkpoint.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace gt::tracer {
namespace fs = std::filesystem;
namespace {

constexpr std::array<char, 14> kMagic = {'G', 'T', 'C', 'H', 'E', 'C', 'K',
                                         'P', 'O', 'I', 'N', 'T', '1', '\n'};
constexpr std::uint32_t kRecordMagic = 0x454c4954u;  // "TILE" little-endian
constexpr std::size_t kDigestBytes = 64;             // SHA-256 as hex
// More than any file's pixel takes (pixelLayoutFor: OpenEXR's R G B A Z N.x N.y N.z AO id is
// 40 bytes at float). A record that claims more raw bytes for its tile is corrupt: its size
// field is outside the CRC, and load() would allocate what it claims (up to 4 GiB).
constexpr std::size_t kMaxPixelBytes = 64;
// Speed over ratio: the checkpoint is written during the render and read at most once.
constexpr int kCompressionLevel = 1;

struct Header {
  std::array<char, kMagic.size()> magic;
  std::array<char, kDigestBytes> digest;
  std::int32_t width, height, tileSize;
  std::uint64_t tileCount;
};

struct RecordHead {
  std::uint32_t magic;
  std::uint32_t bytes;
  std::uint64_t tile;
  std::uint32_t crc;
  std::uint32_t rawBytes;
};

std::string systemError(const fs::path& path, const std::string& what) {
  return path.string() + ": " + what + ": " + std::strerror(errno);
}

bool readAll(int fd, void* data, std::size_t n, std::int64_t offset) {
  auto* p = static_cast<unsigned char*>(data);
  while (n > 0) {
    const ssize_t got = ::pread(fd, p, n, offset);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    p += got;
    n -= static_cast<std::size_t>(got);
    offset += got;
  }
  return true;
}

bool writeAll(int fd, const void* data, std::size_t n, std::int64_t offset) {
  const auto* p = static_cast<const unsigned char*>(data);
  while (n > 0) {
    const ssize_t put = ::pwrite(fd, p, n, offset);
    if (put < 0 && errno == EINTR) continue;
    if (put <= 0) return false;
    p += put;
    n -= static_cast<std::size_t>(put);
    offset += put;
  }
  return true;
}

Header headerFor(const CheckpointIdentity& id, std::size_t tileCount) {
  Header h{};
  std::memcpy(h.magic.data(), kMagic.data(), kMagic.size());
  h.digest.fill(' ');
  std::memcpy(h.digest.data(), id.digest.data(), std::min(id.digest.size(), kDigestBytes));
  h.width = id.width;
  h.height = id.height;
  h.tileSize = id.tileSize;
  h.tileCount = tileCount;
  return h;
}

std::size_t tilesFor(const CheckpointIdentity& id, int* tilesX) {
  const int tx = (id.width + id.tileSize - 1) / id.tileSize;
  const int ty = (id.height + id.tileSize - 1) / id.tileSize;
  if (tilesX != nullptr) *tilesX = tx;
  return static_cast<std::size_t>(tx) * static_cast<std::size_t>(ty);
}

std::string describe(const Header& h) {
  return std::to_string(h.width) + "x" + std::to_string(h.height) + " in tiles of " +
         std::to_string(h.tileSize);
}

}  // namespace

fs::path Checkpoint::pathFor(const fs::path& output) {
  fs::path p = output;
  p += ".gtcheckpoint";
  return p;
}

Checkpoint::Checkpoint(fs::path path, const CheckpointIdentity& identity, int fd)
    : path_(std::move(path)), identity_(identity), fd_(fd) {
  const std::size_t count = tilesFor(identity, &tilesX_);
  offsets_.assign(count, -1);
  sizes_.assign(count, 0);
  rawSizes_.assign(count, 0);
}

Checkpoint::~Checkpoint() {
  if (fd_ >= 0) ::close(fd_);
}

std::unique_ptr<Checkpoint> Checkpoint::create(const fs::path& path,
                                               const CheckpointIdentity& identity) {
  if (identity.tileSize <= 0 || identity.width <= 0 || identity.height <= 0)
    throw std::invalid_argument("Checkpoint: empty image or tile");
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw CheckpointError(systemError(path, "cannot create the checkpoint"));
  std::unique_ptr<Checkpoint> cp(new Checkpoint(path, identity, fd));
  const Header h = headerFor(identity, cp->offsets_.size());
  if (!writeAll(fd, &h, sizeof h, 0))
    throw CheckpointError(systemError(path, "cannot write the checkpoint"));
  cp->end_ = sizeof h;
  return cp;
}

std::unique_ptr<Checkpoint> Checkpoint::resume(const fs::path& path,
                                               const CheckpointIdentity& identity) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0)
    throw CheckpointError(path.string() + ": --resume: there is no checkpoint to resume (" +
                          std::strerror(errno) + "); render without --resume to start afresh");
  std::unique_ptr<Checkpoint> cp(new Checkpoint(path, identity, fd));
  Header h{};
  if (!readAll(fd, &h, sizeof h, 0) ||
      std::memcmp(h.magic.data(), kMagic.data(), kMagic.size()) != 0)
    throw CheckpointError(path.string() +
                          ": not a glyphtrace checkpoint (bad header); delete it and render "
                          "without --resume");
  const Header expected = headerFor(identity, cp->offsets_.size());
  if (h.width != expected.width || h.height != expected.height || h.tileSize != expected.tileSize ||
      h.tileCount != expected.tileCount)
    throw CheckpointError(path.string() + ": the checkpoint is of a " + describe(h) +
                          " image, this render is " + describe(expected) +
                          "; resume with the same size and --tile-size, or render without "
                          "--resume");
  if (h.digest != expected.digest)
    throw CheckpointError(path.string() +
                          ": the checkpoint was written for a different scene, data or "
                          "glyphtrace binary (identity " +
                          std::string(h.digest.data(), h.digest.size()) + ", now " +
                          std::string(expected.digest.data(), expected.digest.size()) +
                          "); render without --resume to start afresh");

  // Scan the records; the first one that is cut short or corrupt ends the valid part.
  const off_t size = ::lseek(fd, 0, SEEK_END);
  std::int64_t at = sizeof h;
  const std::size_t maxRawBytes = static_cast<std::size_t>(identity.tileSize) *
                                  static_cast<std::size_t>(identity.tileSize) * kMaxPixelBytes;
  std::vector<unsigned char> payload;
  while (at + static_cast<std::int64_t>(sizeof(RecordHead)) <= size) {
    RecordHead r{};
    if (!readAll(fd, &r, sizeof r, at) || r.magic != kRecordMagic ||
        r.tile >= cp->offsets_.size() || r.rawBytes > maxRawBytes)
      break;
    const std::int64_t payloadAt = at + static_cast<std::int64_t>(sizeof r);
    if (payloadAt + r.bytes > size) break;
    payload.resize(r.bytes);
    if (!readAll(fd, payload.data(), r.bytes, payloadAt)) break;
    if (crc32(0L, payload.data(), r.bytes) != r.crc) break;
    if (cp->offsets_[r.tile] < 0) ++cp->stored_;
    cp->offsets_[r.tile] = payloadAt;
    cp->sizes_[r.tile] = r.bytes;
    cp->rawSizes_[r.tile] = r.rawBytes;
    at = payloadAt + r.bytes;
  }
  // Drop the torn tail so new records follow the valid ones.
  if (at < size && ::ftruncate(fd, at) != 0)
    throw CheckpointError(systemError(path, "cannot repair the checkpoint"));
  cp->end_ = at;
  return cp;
}

std::size_t Checkpoint::storedTiles() const {
  std::lock_guard lock(mutex_);
  return stored_;
}

bool Checkpoint::has(std::size_t tile) const {
  std::lock_guard lock(mutex_);
  return tile < offsets_.size() && offsets_[tile] >= 0;
}

std::size_t Checkpoint::indexOf(const TileRect& rect) const {
  return static_cast<std::size_t>(rect.y0 / identity_.tileSize) * tilesX_ +
         static_cast<std::size_t>(rect.x0 / identity_.tileSize);
}

std::vector<unsigned char> Checkpoint::load(std::size_t tile) const {
  std::int64_t offset = -1;
  std::uint32_t bytes = 0;
  std::uint32_t rawBytes = 0;
  {
    std::lock_guard lock(mutex_);
    if (tile >= offsets_.size() || offsets_[tile] < 0) return {};
    offset = offsets_[tile];
    bytes = sizes_[tile];
    rawBytes = rawSizes_[tile];
  }
  std::vector<unsigned char> packed(bytes);
  if (!readAll(fd_, packed.data(), bytes, offset))
    throw CheckpointError(systemError(path_, "cannot read the checkpoint"));
  std::vector<unsigned char> out(rawBytes);
  uLongf unpacked = rawBytes;
  if (uncompress(out.data(), &unpacked, packed.data(), bytes) != Z_OK || unpacked != rawBytes)
    throw CheckpointError(path_.string() + ": tile " + std::to_string(tile) +
                          " of the checkpoint does not unpack; delete the checkpoint and render "
                          "without --resume");
  return out;
}

void Checkpoint::store(const TileRect& rect, const std::vector<unsigned char>& bytes) {
  const std::size_t index = indexOf(rect);
  if (has(index)) return;
  const auto rawBytes = static_cast<uLong>(bytes.size());
  uLongf packedBytes = compressBound(rawBytes);
  std::vector<unsigned char> record(sizeof(RecordHead) + packedBytes);
  if (compress2(record.data() + sizeof(RecordHead), &packedBytes, bytes.data(), rawBytes,
                kCompressionLevel) != Z_OK)
    throw CheckpointError(path_.string() + ": cannot compress a tile for the checkpoint");
  RecordHead head{
      kRecordMagic, static_cast<std::uint32_t>(packedBytes), index,
      static_cast<std::uint32_t>(crc32(0L, record.data() + sizeof(RecordHead), packedBytes)),
      static_cast<std::uint32_t>(rawBytes)};
  std::memcpy(record.data(), &head, sizeof head);
  const std::size_t total = sizeof(RecordHead) + packedBytes;

  std::lock_guard lock(mutex_);
  if (offsets_[index] >= 0) return;
  // A record lands whole or not at all as far as resume() can tell: its CRC is checked.
  if (!writeAll(fd_, record.data(), total, end_))
    throw CheckpointError(systemError(path_, "cannot write the checkpoint"));
  offsets_[index] = end_ + static_cast<std::int64_t>(sizeof(RecordHead));
  sizes_[index] = static_cast<std::uint32_t>(packedBytes);
  rawSizes_[index] = static_cast<std::uint32_t>(rawBytes);
  end_ += static_cast<std::int64_t>(total);
  ++stored_;
}

void Checkpoint::flush() {
  if (::fdatasync(fd_) != 0)
    throw CheckpointError(systemError(path_, "cannot flush the checkpoint"));
}

void Checkpoint::discard() {
  std::error_code ec;
  fs::remove(path_, ec);
}

}  // namespace gt::tracer
