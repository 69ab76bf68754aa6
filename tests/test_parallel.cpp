// tracer/parallel.h: every index once, no more threads at once than asked for and, on any
// machine, as many as asked for (above the core count too), and the first exception rethrown
// with the calls not yet started left out.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tracer/parallel.h"

namespace gt::tracer {
namespace {

TEST(ParallelFor, CallsEveryIndexOnce) {
  for (const int threads : {1, 3, 0}) {
    constexpr std::size_t kCount = 1000;
    std::vector<std::atomic<int>> calls(kCount);
    parallelFor(kCount, threads, [&](std::size_t i) { ++calls[i]; });
    for (std::size_t i = 0; i < kCount; ++i) ASSERT_EQ(calls[i].load(), 1) << i << " " << threads;
  }
  parallelFor(0, 2, [](std::size_t) { FAIL() << "called for an empty range"; });
}

// Every call waits (up to a time limit) until `threads` calls are running at once, so the loop
// only finishes quickly if it really runs that many; and it never runs more.
void expectConcurrency(int threads) {
  std::mutex mutex;
  std::condition_variable all;
  int running = 0, most = 0;
  std::set<std::thread::id> ids;
  bool reached = false;
  parallelFor(static_cast<std::size_t>(threads), threads, [&](std::size_t) {
    std::unique_lock lock(mutex);
    ids.insert(std::this_thread::get_id());
    most = std::max(most, ++running);
    if (running == threads) reached = true;
    all.notify_all();
    all.wait_for(lock, std::chrono::seconds(5), [&] { return reached; });
    --running;
  });
  EXPECT_TRUE(reached) << threads << " threads asked for, at most " << most << " ran at once";
  EXPECT_EQ(most, threads);
  EXPECT_LE(ids.size(), static_cast<std::size_t>(threads));
}

TEST(ParallelFor, RunsAsManyThreadsAsAskedAndNoMore) {
  expectConcurrency(1);
  expectConcurrency(2);
  // More than this machine's cores (CI has two or four): the pool is raised for the loop.
  const int beyond = static_cast<int>(std::max(4u, std::thread::hardware_concurrency())) + 3;
  expectConcurrency(beyond);
  EXPECT_EQ(resolveThreads(5), 5);
  EXPECT_GE(resolveThreads(0), 1);
}

TEST(ParallelFor, RethrowsTheFirstExceptionAndStartsNoFurtherCalls) {
  // One thread: the calls run in some order, and none starts after the throw.
  std::atomic<int> calls{0};
  try {
    parallelFor(100, 1, [&](std::size_t i) {
      ++calls;
      if (calls == 10) throw std::out_of_range("tile " + std::to_string(i));
    });
    FAIL() << "nothing thrown";
  } catch (const std::out_of_range& e) {
    EXPECT_EQ(std::string(e.what()).rfind("tile ", 0), 0u) << e.what();
  }
  EXPECT_EQ(calls.load(), 10);

  // Several threads, one failing call: its exception, exactly, once all running calls return.
  std::atomic<int> running{0};
  EXPECT_THROW(parallelFor(64, 4,
                           [&](std::size_t i) {
                             ++running;
                             std::this_thread::sleep_for(std::chrono::milliseconds(2));
                             if (i == 7) {
                               --running;
                               throw std::invalid_argument("seven");
                             }
                             --running;
                           }),
               std::invalid_argument);
  EXPECT_EQ(running.load(), 0) << "returned while calls were still running";
}

}  // namespace
}  // namespace gt::tracer
