#pragma once
// Counts the bytes a run holds in its large allocations (frame planes, the BVH through
// Embree's memory monitor, metric buffers) and remembers the peak. One account per run.
#include <atomic>
#include <cstdint>

namespace wt {

class MemoryAccount {
 public:
  // cap_bytes = 0: count only. Otherwise reserve() refuses what would exceed the cap.
  explicit MemoryAccount(std::int64_t cap_bytes = 0) : cap_(cap_bytes) {}
  // Returns false (and counts nothing) when the cap would be exceeded.
  bool reserve(std::int64_t bytes);
  void release(std::int64_t bytes) {
    current_.fetch_sub(bytes, std::memory_order_relaxed);
  }
  std::int64_t current() const { return current_.load(std::memory_order_relaxed); }
  std::int64_t peak() const { return peak_.load(std::memory_order_relaxed); }
  std::int64_t cap() const { return cap_; }

 private:
  std::int64_t cap_;
  std::atomic<std::int64_t> current_{0};
  std::atomic<std::int64_t> peak_{0};
};

// Peak resident set size of this process in bytes (from the kernel's VmHWM).
std::int64_t peak_rss_bytes();

}  // namespace wt
