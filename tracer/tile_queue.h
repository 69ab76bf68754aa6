// The tile queue: hands out tile indices in increasing order to whoever asks (local worker
// threads, remote MPI ranks), with a bounded window so that finished tiles waiting for their
// turn to be written never exceed the tile cache.
//
// Tiles finish roughly in the order they are handed out, so a streaming writer that must write in
// order (tiled TIFF/EXR row-major; scanline formats a strip at a time) only ever holds the tiles
// of the window. The writer reports, through retireBelow(), the first tile it still needs; takers
// block while the next tile lies `window` or more tiles past it. The tile it still needs has
// always been handed out already (indices go out in order), so waiting can never deadlock.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <limits>
#include <mutex>
#include <optional>

namespace gt::tracer {

class TileQueue {
 public:
  static constexpr std::size_t kUnbounded = std::numeric_limits<std::size_t>::max();

  explicit TileQueue(std::size_t count, std::size_t window = kUnbounded);

  // The next tile; blocks while the window is full. nullopt once every tile has been handed
  // out, or after close().
  std::optional<std::size_t> next();
  // The next tile if one may go out now; nullopt when the window is full or none is left (tell
  // the two apart with exhausted()). For a thread that must not block (MPI rank 0's receiver).
  std::optional<std::size_t> tryNext();
  bool exhausted() const;

  // Every tile below `firstNeeded` has left the window (written, or no longer buffered).
  void retireBelow(std::size_t firstNeeded);
  // Wakes every blocked taker and hands out nothing more (cancellation, a failed write).
  void close();

  std::size_t count() const { return count_; }
  std::size_t window() const { return window_; }

 private:
  bool mayHandOut() const;  // with mutex_ held

  const std::size_t count_;
  const std::size_t window_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::size_t nextTile_ = 0;
  std::size_t firstNeeded_ = 0;
  bool closed_ = false;
};

}  // namespace gt::tracer
