// The worker pool's loop: every index once, never more threads than asked (nor than the
// pool allows), failures rethrown in the caller, loops from several threads at once.
#include "engine/util/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace wt {
namespace {

// The most f(i) running at once in parallel_for(count, threads, ...), each holding its
// index for a moment so that overlaps happen when they can.
int peak_concurrency(int count, int threads) {
  std::atomic<int> running{0}, peak{0};
  parallel_for(count, threads, [&](int) {
    const int now = ++running;
    for (int seen = peak.load(); now > seen && !peak.compare_exchange_weak(seen, now);) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    --running;
  });
  return peak.load();
}

TEST(ParallelFor, RunsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 3, 8})
    for (int count : {0, 1, 2, 7, 1000}) {
      std::vector<std::atomic<int>> runs(static_cast<std::size_t>(count));
      parallel_for(count, threads, [&](int i) { ++runs[static_cast<std::size_t>(i)]; });
      for (int i = 0; i < count; ++i)
        ASSERT_EQ(runs[static_cast<std::size_t>(i)].load(), 1)
            << "index " << i << " of " << count << ", " << threads << " threads";
    }
}

TEST(ParallelFor, NeverRunsMoreThreadsThanAsked) {
  EXPECT_EQ(peak_concurrency(32, 1), 1);
  EXPECT_LE(peak_concurrency(64, 2), 2);
  EXPECT_LE(peak_concurrency(64, 3), 3);
}

TEST(ParallelFor, OneThreadRunsInOrderOnTheCaller) {
  std::vector<int> order;
  const auto caller = std::this_thread::get_id();
  bool elsewhere = false;
  parallel_for(20, 1, [&](int i) {
    order.push_back(i);
    elsewhere |= std::this_thread::get_id() != caller;
  });
  ASSERT_EQ(order.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(order[static_cast<std::size_t>(i)], i);
  EXPECT_FALSE(elsewhere);
}

TEST(ParallelFor, APoolOfOneRunsEverythingOnTheCaller) {
  const WorkerPool pool(1);
  EXPECT_EQ(peak_concurrency(32, 4), 1);
  const auto caller = std::this_thread::get_id();
  std::atomic<int> elsewhere{0};
  parallel_for(64, 2, [&](int) { elsewhere += std::this_thread::get_id() != caller; });
  EXPECT_EQ(elsewhere.load(), 0);
}

TEST(ParallelFor, AFailureIsRethrownInTheCaller) {
  for (int threads : {1, 2}) {
    std::atomic<int> ran{0};
    EXPECT_THROW(parallel_for(1000, threads,
                              [&](int i) {
                                ++ran;
                                if (i == 10) throw std::runtime_error("item 10");
                              }),
                 std::runtime_error);
    EXPECT_GE(ran.load(), 11 / threads);
    // The pool is usable after a failure.
    std::atomic<int> after{0};
    parallel_for(100, threads, [&](int) { ++after; });
    EXPECT_EQ(after.load(), 100);
  }
}

TEST(ParallelFor, LoopsFromSeveralThreadsAndNestedLoopsAllFinish) {
  std::atomic<long> sum{0};
  std::vector<std::thread> stages;
  for (int s = 0; s < 4; ++s)
    stages.emplace_back([&] {
      for (int round = 0; round < 20; ++round)
        parallel_for(
            16, 2, [&](int i) { parallel_for(8, 2, [&](int j) { sum += i * 8 + j; }); });
    });
  for (auto& t : stages) t.join();
  // Each round sums 0 .. 127 once.
  EXPECT_EQ(sum.load(), 4L * 20 * (127 * 128 / 2));
}

}  // namespace
}  // namespace wt
