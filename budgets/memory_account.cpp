#include "budgets/memory_account.hpp"

#include <fstream>
#include <string>

namespace wt {

bool MemoryAccount::reserve(std::int64_t bytes) {
  std::int64_t now = current_.fetch_add(bytes, std::memory_order_relaxed) + bytes;
  if (cap_ > 0 && bytes > 0 && now > cap_) {
    current_.fetch_sub(bytes, std::memory_order_relaxed);
    return false;
  }
  std::int64_t seen = peak_.load(std::memory_order_relaxed);
  while (now > seen &&
         !peak_.compare_exchange_weak(seen, now, std::memory_order_relaxed)) {
  }
  return true;
}

std::int64_t peak_rss_bytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      std::int64_t kib = 0;
      status >> kib;
      return kib * 1024;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0;
}

}  // namespace wt
