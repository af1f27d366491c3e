#pragma once
// The outputs of `walkthrough bench`: bench.csv (one row per mode), bench.md (the table,
// the stages, the goals) and bench.png (time against error, drawn by gnuplot).
#include "tools/walkthrough/bench_child.hpp"
#include "tools/walkthrough/bench_quality.hpp"
#include "tools/walkthrough/bench_stats.hpp"

#include <string>
#include <vector>

namespace wt {

struct BenchRow {
  std::string mode;     // e.g. "hybrid-s0.05"
  std::string options;  // what `render` was given beyond the common options
  ChildRun run;
  StageFigures stages;
  ModeError error;
  PlannerAgreement planner;      // hybrid rows: the segment analyses against the outcome
  double seconds_per_frame = 0;  // wall clock of the child / frames written
  double speedup_vs_reference = 0;      // reference's seconds_per_frame / this one's
  double render_seconds_per_frame = 0;  // the same less the scene setup time
  double render_speedup_vs_reference = 0;
};

struct BenchReport {
  std::string scene, frames_text;
  // The mode whose frames the planner's outcome is measured from (trace+filter, else
  // trace; empty: neither was rendered).
  std::string planner_baseline;
  int frames = 0, width = 0, height = 0, threads = 0;
  double setup_seconds = 0, setup_peak_rss_mb = 0;  // a run that only loads the scene
  // --light-cache: the folder every child keeps the light in, and the setup run's time
  // when it computed the light (setup_seconds is then one that loads it).
  std::string light_cache;
  double setup_computing_seconds = 0;
  double bench_rss_mb =
      0;  // this process's resident set before its children (bounds what they inherit)
  std::string viewing;         // describe() of the evaluation's viewing conditions
  std::vector<BenchRow> rows;  // rows[0] is the reference
};

// Fills the derived figures of every row (per-frame times and speed-ups).
void finish_rows(BenchReport& report);

extern const char* const bench_csv_columns[];  // null-terminated, in file order

void write_bench_csv(const std::string& path, const BenchReport& report);
void write_bench_markdown(const std::string& path, const BenchReport& report,
                          const std::string& plot_note);

// <mode>/segments.csv: the planner's estimate and the outcome of each derived segment.
void write_segments_csv(const std::string& path, const PlannerAgreement& planner);

// Writes the gnuplot script gp_path and runs gnuplot on it to draw png_path. Returns ""
// on success, else what went wrong (gnuplot not on PATH, or its exit status).
std::string draw_bench_plot(const std::string& gp_path, const std::string& png_path,
                            const BenchReport& report);

}  // namespace wt
