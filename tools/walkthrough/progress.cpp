#include "tools/walkthrough/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "engine/util/error.hpp"

namespace wt {

ProgressStyle parse_progress_style(const std::string& word) {
  if (word == "auto")
    return ::isatty(STDERR_FILENO) ? ProgressStyle::Bar : ProgressStyle::Lines;
  if (word == "bar") return ProgressStyle::Bar;
  if (word == "lines") return ProgressStyle::Lines;
  if (word == "json") return ProgressStyle::Json;
  if (word == "none") return ProgressStyle::None;
  throw UsageError("--progress '" + word + "': expected auto, bar, lines, json or none");
}

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "-:--:--";
  const auto s = static_cast<long long>(std::llround(seconds));
  char text[32];
  std::snprintf(text, sizeof(text), "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

Progress::Progress(ProgressStyle style, int total, int kept, double every_seconds,
                   long long budget_bytes)
    : style_(style),
      total_(total),
      kept_(kept),
      every_(every_seconds),
      budget_(budget_bytes),
      start_(clock::now()),  // reset by start()
      last_line_(start_) {}

void Progress::stage_begins(const std::string& what) {
  if (style_ == ProgressStyle::Lines)
    std::fprintf(stderr, "walkthrough: set-up: %s ...\n", what.c_str());
  else if (style_ == ProgressStyle::Json)
    std::fprintf(stderr, "%s\n",
                 nlohmann::json{{"event", "stage"}, {"stage", what}, {"state", "begins"}}
                     .dump()
                     .c_str());
}

void Progress::stage_ends(const std::string& what, double seconds) {
  if (style_ == ProgressStyle::Lines)
    std::fprintf(stderr, "walkthrough: set-up: %s done in %.2f s\n", what.c_str(), seconds);
  else if (style_ == ProgressStyle::Json)
    std::fprintf(stderr, "%s\n",
                 nlohmann::json{{"event", "stage"},
                                {"stage", what},
                                {"state", "done"},
                                {"seconds", seconds}}
                     .dump()
                     .c_str());
}

void Progress::update(int done, long long memory_bytes) {
  if (style_ == ProgressStyle::None) return;
  const auto now = clock::now();
  const bool first = !started_;
  if (first) {  // the frames' clock starts at the end of the set-up
    started_ = true;
    last_line_ = now;
  }
  last_done_ = done;
  last_memory_ = memory_bytes;
  const double since = std::chrono::duration<double>(now - last_line_).count();
  // lines: the first frame (how long one takes), then every `every_` seconds, the last.
  if (style_ == ProgressStyle::Lines && !first && since < every_ && done < total_) return;
  line(done, memory_bytes, false);
  last_line_ = now;
  last_printed_ = done;
}

void Progress::line(int done, long long memory_bytes, bool final_line) {
  const double elapsed = std::chrono::duration<double>(clock::now() - start_).count();
  const int this_run = done - kept_;
  const double fps = elapsed > 0 ? this_run / elapsed : 0;
  const double eta = fps > 0 ? (total_ - done) / fps : std::nan("");
  const double mib = static_cast<double>(memory_bytes) / (1 << 20),
               budget = static_cast<double>(budget_) / (1 << 20);
  const double percent = total_ > 0 ? 100.0 * done / total_ : 100.0;
  switch (style_) {
    case ProgressStyle::Bar:
      std::fprintf(stderr, "\rframe %d/%d  %.2f frames/s  ETA %s  memory %.0f/%.0f MiB   ",
                   done, total_, fps, clock_text(eta).c_str(), mib, budget);
      if (final_line) std::fprintf(stderr, "\n");
      break;
    case ProgressStyle::Lines:
      std::fprintf(stderr,
                   "walkthrough: frame %d/%d (%.0f %%), %.2f frames/s, elapsed %s, ETA %s, "
                   "memory %.0f/%.0f MiB\n",
                   done, total_, percent, fps, clock_text(elapsed).c_str(),
                   clock_text(eta).c_str(), mib, budget);
      break;
    case ProgressStyle::Json: {
      nlohmann::json j = {{"event", final_line ? "end" : "progress"},
                          {"frame", done},
                          {"total", total_},
                          {"kept", kept_},
                          {"fps", fps},
                          {"elapsed_seconds", elapsed},
                          {"memory_bytes", memory_bytes},
                          {"budget_bytes", budget_}};
      j["eta_seconds"] = std::isfinite(eta) ? nlohmann::json(eta) : nlohmann::json(nullptr);
      std::fprintf(stderr, "%s\n", j.dump().c_str());
      break;
    }
    case ProgressStyle::None: break;
  }
  std::fflush(stderr);
}

void Progress::finish(int done, bool stopped) {
  if (style_ == ProgressStyle::None || !started_) return;
  if (style_ == ProgressStyle::Bar) {
    std::fprintf(stderr, "\n");
    return;
  }
  // json: always an end event; lines: the last state, unless it was the last line.
  if (style_ == ProgressStyle::Json || done != last_printed_ || stopped)
    line(done, last_memory_, true);
}

}  // namespace wt
