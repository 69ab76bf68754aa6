#include "tracer/tile_queue.h"

#include <algorithm>

namespace gt::tracer {

TileQueue::TileQueue(std::size_t count, std::size_t window)
    : count_(count), window_(std::max<std::size_t>(window, 1)) {}

bool TileQueue::mayHandOut() const {
  return nextTile_ - std::min(firstNeeded_, nextTile_) < window_;
}

std::optional<std::size_t> TileQueue::next() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return closed_ || nextTile_ >= count_ || mayHandOut(); });
  if (closed_ || nextTile_ >= count_) return std::nullopt;
  return nextTile_++;
}

std::optional<std::size_t> TileQueue::tryNext() {
  std::lock_guard lock(mutex_);
  if (closed_ || nextTile_ >= count_ || !mayHandOut()) return std::nullopt;
  return nextTile_++;
}

bool TileQueue::exhausted() const {
  std::lock_guard lock(mutex_);
  return closed_ || nextTile_ >= count_;
}

void TileQueue::retireBelow(std::size_t firstNeeded) {
  {
    std::lock_guard lock(mutex_);
    firstNeeded_ = std::max(firstNeeded_, firstNeeded);
  }
  changed_.notify_all();
}

void TileQueue::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

}  // namespace gt::tracer
