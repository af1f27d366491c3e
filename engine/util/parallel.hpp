#pragma once
// Runs f(i) for i in [0, count) on up to `threads` threads, handing out indices
// dynamically. Results are deterministic as long as each f(i) writes only its own
// outputs.
//
// The threads are the process's one worker pool (oneTBB's, which Embree already uses for
// its BVH builds): a loop borrows them and gives them back, where starting and joining
// threads on every loop cost a thread's start-up per call and let the stream's stages
// (each with its own loops) run more threads than there are cores. WorkerPool caps the
// process's workers; each calling thread has its own task arena of the concurrency it
// asks for, so one stage's loop never waits for a slot in another's.
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cstddef>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

namespace wt {

inline int resolve_threads(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// While it lives, the process runs at most `threads` (0: all cores) threads of work at
// once in its loops (the stages' own threads count among them when they take part).
class WorkerPool {
 public:
  explicit WorkerPool(int threads)
      : control_(tbb::global_control::max_allowed_parallelism,
                 static_cast<std::size_t>(resolve_threads(threads))) {}

 private:
  tbb::global_control control_;
};

namespace detail {
// This thread's arena of `concurrency` threads (made on first use, kept for the thread's
// life: an arena holds no threads of its own, only the right to borrow them).
inline tbb::task_arena& arena_of(int concurrency) {
  thread_local std::vector<std::pair<int, std::unique_ptr<tbb::task_arena>>> arenas;
  for (auto& [c, a] : arenas)
    if (c == concurrency) return *a;
  arenas.emplace_back(concurrency, std::make_unique<tbb::task_arena>(concurrency));
  return *arenas.back().second;
}
}  // namespace detail

template <class F>
void parallel_for(int count, int threads, F&& f) {
  if (count <= 0) return;
  // Never more than the pool allows (an arena asking for more only waits for workers
  // that will not come, and says so on stderr).
  const auto pool = static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  threads = std::min({resolve_threads(threads), count, std::max(pool, 1)});
  if (threads == 1) {
    for (int i = 0; i < count; ++i) f(i);
    return;
  }
  // One index per task: the loops' items (rows, tiles, batches) are coarse already. An
  // exception from f cancels the remaining items and is rethrown here.
  detail::arena_of(threads).execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, count, 1),
        [&](const tbb::blocked_range<int>& r) {
          for (int i = r.begin(); i != r.end(); ++i) f(i);
        },
        tbb::simple_partitioner());
  });
}

}  // namespace wt
