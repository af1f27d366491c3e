#pragma once
// What a render says while it runs, on stderr:
//   bar:   one line rewritten in place (a terminal)
//   lines: a plain line every `every_seconds` and at the end (a log file, a scheduler)
//   json:  one JSON object per line and per frame (render managers)
//   none:  nothing
// `auto` is bar on a terminal, lines otherwise. Rates and ETAs count this run's frames
// only (not those a resume kept); times read h:mm:ss.
#include <chrono>
#include <string>

namespace wt {

enum class ProgressStyle { Bar, Lines, Json, None };

// "auto", "bar", "lines", "json" or "none"; throws wt::UsageError naming them.
ProgressStyle parse_progress_style(const std::string& word);
std::string clock_text(double seconds);  // "1:02:03", "0:00:07"

class Progress {
 public:
  // total: frames of the range; kept: those already on disk before this run.
  Progress(ProgressStyle style, int total, int kept, double every_seconds,
           long long budget_bytes);
  ProgressStyle style() const { return style_; }
  // A set-up stage begins, and ends after `seconds` (lines and json only: the bar's
  // set-up report is printed whole once it is done).
  void stage_begins(const std::string& what);
  void stage_ends(const std::string& what, double seconds);
  // The frames begin: rates and ETAs count from here.
  void start() { start_ = clock::now(); }
  // done: frames of the range finished (kept ones included).
  void update(int done, long long memory_bytes);
  void finish(int done, bool stopped);

 private:
  using clock = std::chrono::steady_clock;
  void line(int done, long long memory_bytes, bool final_line);
  ProgressStyle style_;
  int total_, kept_;
  double every_;
  long long budget_;
  clock::time_point start_, last_line_;
  bool started_ = false;
  int last_done_ = -1, last_printed_ = -1;
  long long last_memory_ = 0;
};

}  // namespace wt
