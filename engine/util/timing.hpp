#pragma once
// Wall-clock seconds for the stage timings of --stats and the summaries (never for
// decisions: results must not depend on time).
#include <chrono>

namespace wt {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace wt
