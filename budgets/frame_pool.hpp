#pragma once
// A fixed pool of slots, each reserved in the run's MemoryAccount once, when the pool is
// made. acquire() waits while every slot is out: that wait is the stream's backpressure,
// so memory is bounded by the pool, never by a queue. A slot comes back to the pool when
// its last handle goes (the filter's window and the writer may share a frame).
#include "budgets/memory_account.hpp"

#include <blockingconcurrentqueue.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace wt {

template <class Slot>
class SlotPool {
 public:
  class Handle;

  // Reserves count x slot_bytes in `account` (throws wt::Error via the caller's check
  // when refused: reserve() returning false is reported by `refused`).
  SlotPool(int count, std::int64_t slot_bytes, MemoryAccount& account)
      : slots_(static_cast<std::size_t>(count)),
        refs_(static_cast<std::size_t>(count)),
        bytes_(count * slot_bytes),
        account_(account) {
    reserved_ = account_.reserve(bytes_);
    for (int i = 0; i < count; ++i) free_.enqueue(i);
  }
  ~SlotPool() {
    if (reserved_) account_.release(bytes_);
  }
  SlotPool(const SlotPool&) = delete;
  SlotPool& operator=(const SlotPool&) = delete;

  bool reserved() const { return reserved_; }
  int size() const { return static_cast<int>(slots_.size()); }

  // Waits for a free slot; returns an empty handle when `give_up()` turns true first.
  Handle acquire(const std::function<bool()>& give_up) {
    int index = -1;
    const auto start = std::chrono::steady_clock::now();
    while (!free_.wait_dequeue_timed(index, std::chrono::milliseconds(20)))
      if (give_up()) return Handle();
    waited_ns_.fetch_add(std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::steady_clock::now() - start)
                             .count(),
                         std::memory_order_relaxed);
    refs_[static_cast<std::size_t>(index)].store(1, std::memory_order_relaxed);
    return Handle(this, index);
  }
  // Seconds spent waiting for a slot (the backpressure felt by the producer).
  double waited_seconds() const { return static_cast<double>(waited_ns_.load()) * 1e-9; }
  int free_slots() const { return static_cast<int>(free_.size_approx()); }

  class Handle {
   public:
    Handle() = default;
    Handle(const Handle& o) : pool_(o.pool_), index_(o.index_) {
      if (pool_) pool_->refs_[idx()].fetch_add(1, std::memory_order_relaxed);
    }
    Handle(Handle&& o) noexcept : pool_(o.pool_), index_(o.index_) { o.pool_ = nullptr; }
    Handle& operator=(Handle o) noexcept {
      std::swap(pool_, o.pool_);
      std::swap(index_, o.index_);
      return *this;
    }
    ~Handle() { reset(); }
    void reset() {
      if (pool_ && pool_->refs_[idx()].fetch_sub(1, std::memory_order_acq_rel) == 1)
        pool_->free_.enqueue(index_);
      pool_ = nullptr;
    }
    explicit operator bool() const { return pool_ != nullptr; }
    Slot& operator*() const { return pool_->slots_[idx()]; }
    Slot* operator->() const { return &pool_->slots_[idx()]; }
    int index() const { return index_; }

   private:
    friend class SlotPool;
    Handle(SlotPool* pool, int index) : pool_(pool), index_(index) {}
    std::size_t idx() const { return static_cast<std::size_t>(index_); }
    SlotPool* pool_ = nullptr;
    int index_ = -1;
  };

 private:
  std::vector<Slot> slots_;
  std::vector<std::atomic<int>> refs_;
  moodycamel::BlockingConcurrentQueue<int> free_;
  std::int64_t bytes_;
  MemoryAccount& account_;
  bool reserved_ = false;
  std::atomic<std::int64_t> waited_ns_{0};
};

// Bytes reserved in an account for as long as the object lives (a keyframe, a workspace).
class AccountedBytes {
 public:
  AccountedBytes() = default;
  AccountedBytes(MemoryAccount* account, std::int64_t bytes, const char* what);
  AccountedBytes(AccountedBytes&& o) noexcept : account_(o.account_), bytes_(o.bytes_) {
    o.account_ = nullptr;
  }
  AccountedBytes& operator=(AccountedBytes&& o) noexcept;
  ~AccountedBytes();

 private:
  MemoryAccount* account_ = nullptr;
  std::int64_t bytes_ = 0;
};

}  // namespace wt
