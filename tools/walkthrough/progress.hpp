#pragma once
// The progress line on stderr (frame i/N, frames per second, ETA), only on a terminal.
#include <unistd.h>
#include <chrono>
#include <cstdio>

namespace wt {

class Progress {
 public:
  Progress(int total, bool quiet)
      : total_(total),
        enabled_(!quiet && ::isatty(STDERR_FILENO)),
        start_(clock::now()) {}
  // done: frames finished; memory: bytes in use against budget.
  void update(int done, long long memory = 0, long long budget = 0) {
    if (!enabled_) return;
    const double s = std::chrono::duration<double>(clock::now() - start_).count();
    const double fps = s > 0 ? done / s : 0;
    const double eta = fps > 0 ? (total_ - done) / fps : 0;
    std::fprintf(stderr,
                 "\rframe %d/%d  %.2f frames/s  ETA %.0f s  memory %.0f/%.0f MiB   ",
                 done, total_, fps, eta, static_cast<double>(memory) / (1 << 20),
                 static_cast<double>(budget) / (1 << 20));
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  using clock = std::chrono::steady_clock;
  int total_;
  bool enabled_;
  clock::time_point start_;
};

}  // namespace wt
