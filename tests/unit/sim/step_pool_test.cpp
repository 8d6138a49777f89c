#include "sim/step_pool.hpp"

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace hfc::sim {
namespace {

TEST(StepPool, ChunksCoverTheRangeInOrderWithoutGaps) {
  for (int parts : {1, 2, 3, 8})
    for (int n : {0, 1, 5, 7, 100}) {
      int next = 0;
      for (int c = 0; c < parts; ++c) {
        const auto [b, e] = StepPool::chunk_range(n, c, parts);
        EXPECT_EQ(b, next) << "n " << n << " parts " << parts << " chunk " << c;
        EXPECT_LE(b, e);
        next = e;
      }
      EXPECT_EQ(next, n);
    }
}

TEST(StepPool, RunsEveryChunkExactlyOnceOnAnyNumberOfThreads) {
  for (int threads : {1, 2, 3}) {
    StepPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int n : {1, 3, 25, 100}) {
      EXPECT_EQ(pool.chunks(n), std::min(n, 4 * threads));
      for (int round = 0; round < 200; ++round) {  // many steps: a worker that wakes late must not rerun one
        std::vector<std::atomic<int>> runs(static_cast<size_t>(n));
        std::vector<std::atomic<int>> chunk_runs(static_cast<size_t>(pool.chunks(n)));
        pool.run(n, [&](int chunk, int begin, int end) {
          const auto [b, e] = StepPool::chunk_range(n, chunk, pool.chunks(n));
          EXPECT_EQ(begin, b);
          EXPECT_EQ(end, e);
          ++chunk_runs[static_cast<size_t>(chunk)];
          for (int i = begin; i < end; ++i) ++runs[static_cast<size_t>(i)];
        });
        for (int i = 0; i < n; ++i) ASSERT_EQ(runs[static_cast<size_t>(i)].load(), 1) << "element " << i;
        for (auto& c : chunk_runs) ASSERT_EQ(c.load(), 1);
      }
    }
  }
}

TEST(StepPool, UsesTheWorkersAndReturnsOnlyWhenEveryChunkIsDone) {
  StepPool pool(2);
  std::vector<std::thread::id> who(8);
  std::vector<int> value(8, 0);
  // Slow chunks, so that the worker claims some of them; run() must not return before they end.
  pool.run(8, [&](int chunk, int, int) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    who[static_cast<size_t>(chunk)] = std::this_thread::get_id();
    value[static_cast<size_t>(chunk)] = chunk + 1;
  });
  for (int c = 0; c < 8; ++c) EXPECT_EQ(value[static_cast<size_t>(c)], c + 1);
  int by_caller = 0;
  for (const auto& id : who) by_caller += id == std::this_thread::get_id();
  EXPECT_LT(by_caller, 8) << "the worker ran no chunk";
}

TEST(StepPool, RethrowsAChunksExceptionAfterEveryChunkHasEnded) {
  StepPool pool(2);
  std::atomic<int> ended{0};
  EXPECT_THROW(pool.run(8,
                        [&](int chunk, int, int) {
                          std::this_thread::sleep_for(std::chrono::milliseconds(2));
                          ++ended;
                          if (chunk == 5) throw std::runtime_error("chunk 5");
                        }),
               std::runtime_error);
  EXPECT_EQ(ended.load(), 8);
  // The pool still works afterwards.
  std::atomic<int> sum{0};
  pool.run(10, [&](int, int b, int e) { sum += e - b; });
  EXPECT_EQ(sum.load(), 10);
}

TEST(StepPool, AutomaticThreadsAreTwoFrom24UavsOnTwoCores) {
  EXPECT_EQ(simulation_threads(0, 6, 2), 1);
  EXPECT_EQ(simulation_threads(0, 23, 8), 1);
  EXPECT_EQ(simulation_threads(0, 24, 2), 2);
  EXPECT_EQ(simulation_threads(0, 100, 1), 1);
  EXPECT_EQ(simulation_threads(3, 6, 1), 3);  // asked for: as asked
  EXPECT_THROW(StepPool(0), std::invalid_argument);
}

}  // namespace
}  // namespace hfc::sim
