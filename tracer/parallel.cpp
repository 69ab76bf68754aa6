#include "tracer/parallel.h"

#include <algorithm>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

namespace gt::tracer {

int resolveThreads(int requested) {
  return requested > 0 ? requested : std::max(1, tbb::info::default_concurrency());
}

void parallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& body) {
  if (count == 0) return;
  const int n = resolveThreads(threads);
  // TBB's pool holds default_concurrency − 1 workers: an arena asking for more would get no
  // more threads than that without a raised limit (released when the loop returns).
  std::optional<tbb::global_control> raised;
  if (n > tbb::info::default_concurrency())
    raised.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(n));
  tbb::task_arena arena(n);
  arena.execute([&] {
    // Grain 1 and no auto-partitioning: one tile per task, so a slow tile holds up no other.
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, count, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
        },
        tbb::simple_partitioner());
  });
}

}  // namespace gt::tracer
