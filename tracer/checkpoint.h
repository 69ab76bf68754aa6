// Checkpoints: every finished tile of a long render, kept in a file beside the output so that a
// render killed at any moment (SIGKILL, a power cut of the node, a wall-clock limit) continues
// where it stopped, and its image is byte-identical to one never interrupted.
//
// The file, `<output>.gtcheckpoint`, is a header then one record per tile, appended as tiles
// finish:
//
// | part    | contents                                                                      |
// |---------|-------------------------------------------------------------------------------|
// | header  | magic "GTCHECKPOINT1\n", the identity digest (SHA-256 hex), width, height,    |
// |         | tile size and tile count                                                      |
// | record  | "TILE", compressed size (u32), tile index (u64), CRC-32 of the compressed     |
// |         | bytes (u32), raw size (u32), then the tile's pixels as the image file encodes |
// |         | them (tracer::encodeForFile), zlib-compressed                                 |
//
// The identity digest covers the binary, the resolved scene and the data files' hashes: a
// checkpoint of another scene or another build is refused, never mixed in. A record cut short
// by the kill fails its length or CRC check; it and anything after it are dropped on resume,
// and that tile is rendered again.
//
// Storing the file's encoding rather than the renderer's PixelResults (40 bytes a pixel) keeps
// the checkpoint about as small as the uncompressed image and its cost a few percent of the
// render; the identity covers the output's format, so the encoding cannot change under it.
//
//   auto cp = Checkpoint::create(Checkpoint::pathFor(out), identity);   // or ::resume(...)
//   writer.onEncoded([&](const TileRect& r, const auto& bytes) { cp->store(r, bytes); });
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "tracer/film.h"  // TileRect

namespace gt::tracer {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CheckpointIdentity {
  std::string digest;  // SHA-256 hex of everything that decides the pixels
  int width = 0, height = 0, tileSize = 0;
  bool operator==(const CheckpointIdentity&) const = default;
};

class Checkpoint {
 public:
  static std::filesystem::path pathFor(const std::filesystem::path& output);

  // A new, empty checkpoint (an old one at `path` is replaced).
  static std::unique_ptr<Checkpoint> create(const std::filesystem::path& path,
                                            const CheckpointIdentity& identity);
  // The checkpoint at `path`, to continue. Throws CheckpointError when there is none, when it
  // belongs to a different scene, binary or image size, or when its header is unreadable.
  static std::unique_ptr<Checkpoint> resume(const std::filesystem::path& path,
                                            const CheckpointIdentity& identity);
  ~Checkpoint();
  Checkpoint(const Checkpoint&) = delete;
  Checkpoint& operator=(const Checkpoint&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::size_t tileCount() const { return offsets_.size(); }
  std::size_t storedTiles() const;
  bool has(std::size_t tile) const;
  // The tile's index on this checkpoint's grid.
  std::size_t indexOf(const TileRect& rect) const;

  // The stored bytes of tile `tile`; empty when it is not stored. Thread-safe. Throws
  // CheckpointError when they cannot be read or unpacked.
  std::vector<unsigned char> load(std::size_t tile) const;
  // Appends the tile's bytes (once; a stored tile is left alone). Thread-safe. Throws
  // CheckpointError when the disk refuses.
  void store(const TileRect& rect, const std::vector<unsigned char>& bytes);
  // Makes what is stored durable (fdatasync): on an interrupt, before exiting.
  void flush();
  // Deletes the file: the image is complete.
  void discard();

 private:
  Checkpoint(std::filesystem::path path, const CheckpointIdentity& identity, int fd);

  std::filesystem::path path_;
  CheckpointIdentity identity_;
  int fd_ = -1;
  int tilesX_ = 0;
  mutable std::mutex mutex_;
  std::vector<std::int64_t> offsets_;    // per tile, the record's payload offset; -1 if absent
  std::vector<std::uint32_t> sizes_;     // per tile, the compressed payload size
  std::vector<std::uint32_t> rawSizes_;  // per tile, the bytes it unpacks to
  std::int64_t end_ = 0;                 // where the next record goes
  std::size_t stored_ = 0;
};

}  // namespace gt::tracer
