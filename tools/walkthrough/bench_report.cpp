#include "tools/walkthrough/bench_report.hpp"

#include "engine/util/error.hpp"
#include "io/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace wt {

namespace {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string general(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A gnuplot single-quoted string: a quote inside is doubled.
std::string quoted(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

double mb(double bytes) { return bytes / 1e6; }

void write_text(const std::string& path, const std::string& text) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    f.close();
    if (!f) throw Error("'" + tmp + "': cannot write");
  });
}

const BenchRow* find_row(const BenchReport& r, const std::string& mode) {
  for (const BenchRow& row : r.rows)
    if (row.mode == mode) return &row;
  return nullptr;
}

// The goals of the method (issue 8), stated against the figures rather than tuned to.
std::string goals(const BenchReport& r) {
  std::ostringstream o;
  const BenchRow* fixed_row = find_row(r, "fixed");
  o << "## Goals\n\n";
  for (const BenchRow& row : r.rows) {
    if (row.mode.rfind("hybrid", 0) != 0) continue;
    const bool fast = row.speedup_vs_reference >= 10,
               good = row.error.share_above_1jnd <= 0.05;
    o << "- " << row.mode
      << ": >= 10x faster than reference with <= 5 % of pixels above 1 JND: "
      << (fast && good ? "met" : "not met") << " (" << fixed(row.speedup_vs_reference, 2)
      << "x wall clock, " << fixed(row.render_speedup_vs_reference, 2)
      << "x without the scene setup; " << fixed(100 * row.error.share_above_1jnd, 2)
      << " % above 1 JND)\n";
  }
  // The method must antialias, not only accelerate (issue 16): strictly below one sample
  // per pixel (the `trace` row, no filter) against the reference.
  if (const BenchRow* trace_row = find_row(r, "trace")) {
    for (const BenchRow& row : r.rows) {
      if (row.mode != "hybrid") continue;
      o << "- hybrid strictly below trace (one sample per pixel) in the share above 1 "
           "JND: "
        << (row.error.share_above_1jnd < trace_row->error.share_above_1jnd ? "met"
                                                                           : "not met")
        << " (" << fixed(100 * row.error.share_above_1jnd, 2) << " % against "
        << fixed(100 * trace_row->error.share_above_1jnd, 2) << " %); "
        << fixed(trace_row->seconds_per_frame / std::max(row.seconds_per_frame, 1e-9), 2)
        << "x faster than trace\n";
    }
  }
  if (fixed_row) {
    int compared = 0, worse = 0;
    for (const BenchRow& row : r.rows) {
      if (row.mode.rfind("hybrid", 0) != 0 ||
          row.seconds_per_frame > fixed_row->seconds_per_frame)
        continue;
      ++compared;
      if (row.error.share_above_1jnd > fixed_row->error.share_above_1jnd) {
        ++worse;
        o << "- " << row.mode << " is worse than fixed at equal or lower time ("
          << fixed(100 * row.error.share_above_1jnd, 2) << " % against "
          << fixed(100 * fixed_row->error.share_above_1jnd, 2) << " % above 1 JND)\n";
      }
    }
    o << "- hybrid never worse than fixed at equal or lower time: ";
    if (compared == 0)
      o << "not tested: no hybrid setting ran in fixed's time ("
        << fixed(fixed_row->seconds_per_frame, 4) << " s/frame) or less\n";
    else
      o << (worse == 0 ? "met" : "not met") << " (" << compared
        << " hybrid setting(s) at or below fixed's "
        << fixed(fixed_row->seconds_per_frame, 4) << " s/frame)\n";
  }
  return o.str();
}

}  // namespace

const char* const bench_csv_columns[] = {"mode",
                                         "frames",
                                         "width",
                                         "height",
                                         "seconds_per_frame",
                                         "speedup_vs_reference",
                                         "render_seconds_per_frame",
                                         "render_speedup_vs_reference",
                                         "cpu_seconds_per_frame",
                                         "traced_share",
                                         "psnr_db",
                                         "min_psnr_db",
                                         "share_above_1jnd",
                                         "max_share_above_1jnd",
                                         "peak_rss_mb",
                                         "keyframes",
                                         "wall_seconds",
                                         nullptr};

void finish_rows(BenchReport& report) {
  const double n = report.frames;
  for (BenchRow& row : report.rows) {
    row.seconds_per_frame = row.run.wall_seconds / n;
    row.render_seconds_per_frame =
        std::max(0.0, row.run.wall_seconds - report.setup_seconds) / n;
  }
  const BenchRow& ref = report.rows.front();
  for (BenchRow& row : report.rows) {
    row.speedup_vs_reference = ref.seconds_per_frame / row.seconds_per_frame;
    row.render_speedup_vs_reference =
        row.render_seconds_per_frame > 0
            ? ref.render_seconds_per_frame / row.render_seconds_per_frame
            : 0;
  }
}

void write_bench_csv(const std::string& path, const BenchReport& r) {
  std::ostringstream o;
  for (int c = 0; bench_csv_columns[c]; ++c) o << (c ? "," : "") << bench_csv_columns[c];
  o << '\n';
  for (const BenchRow& row : r.rows) {
    const double n = r.frames;
    o << row.mode << ',' << r.frames << ',' << r.width << ',' << r.height << ','
      << general(row.seconds_per_frame) << ',' << general(row.speedup_vs_reference) << ','
      << general(row.render_seconds_per_frame) << ','
      << general(row.render_speedup_vs_reference) << ','
      << general(row.run.cpu_seconds / n) << ',' << general(row.stages.traced_share)
      << ',' << general(row.error.psnr_db) << ',' << general(row.error.min_psnr_db) << ','
      << general(row.error.share_above_1jnd) << ','
      << general(row.error.max_share_above_1jnd) << ','
      << general(mb(row.run.peak_rss_bytes)) << ',' << row.stages.keyframes << ','
      << general(row.run.wall_seconds) << '\n';
  }
  write_text(path, o.str());
}

void write_bench_markdown(const std::string& path, const BenchReport& r,
                          const std::string& plot_note) {
  std::ostringstream o;
  o << "# walkthrough bench\n\n"
    << "Scene `" << r.scene << "`, frames " << r.frames_text << " (" << r.frames
    << ") at " << r.width << "x" << r.height << ", `--threads " << r.threads
    << "`. Error against the `reference` frames; AQM: " << r.viewing << ".\n\n"
    << "| mode | s/frame | speed-up | s/frame less setup | speed-up less setup | traced "
       "| PSNR dB (min) | above 1 JND, mean (max) | peak RSS MB |\n"
    << "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const BenchRow& row : r.rows)
    o << "| " << row.mode << " | " << fixed(row.seconds_per_frame, 4) << " | "
      << fixed(row.speedup_vs_reference, 2) << "x | "
      << fixed(row.render_seconds_per_frame, 4) << " | "
      << fixed(row.render_speedup_vs_reference, 2) << "x | "
      << fixed(100 * row.stages.traced_share, 1) << " % | " << fixed(row.error.psnr_db, 2)
      << " (" << fixed(row.error.min_psnr_db, 2) << ") | "
      << fixed(100 * row.error.share_above_1jnd, 2) << " % ("
      << fixed(100 * row.error.max_share_above_1jnd, 2) << " %) | "
      << fixed(mb(row.run.peak_rss_bytes), 1) << " |\n";
  o << "\nSeconds per frame: the wall clock around the mode's `render` child divided by "
       "the frames written (it includes "
       "loading the scene, building the BVH and the light, "
    << fixed(r.setup_seconds, 2)
    << " s here as measured by a run that renders one 8x8 frame, and the neighbours past "
       "the "
       "range that the filter needs)"
    << (r.light_cache.empty()
            ? std::string(".")
            : "; every mode loads the scene's indirect light from the light cache `" +
                  r.light_cache +
                  "` (the first setup run, which kept it there unless it was kept " +
                  "already, took " + fixed(r.setup_computing_seconds, 2) + " s).")
    << " Every mode but the reference writes its frames as "
       "colour-only EXR (`--exr-channels color`: what the scoring reads); with all the "
       "channels a frame also pays its pixel flow and about 60 ms more of writing at "
       "640x480 (the conference room: 75 against 15 ms a frame on the output thread), "
       "the same for every mode. Peak RSS: the child's ru_maxrss (the "
       "setup-only run peaked at "
    << fixed(r.setup_peak_rss_mb, 1) << " MB; this process held "
    << fixed(r.bench_rss_mb, 1)
    << " MB when it started them). PSNR: display-referred, of the mean squared error "
       "over all frames; the reference row "
       "is 99 dB and 0 % by definition. Above 1 JND: the AQM's share of pixels with P >= "
       "0.75 at the reference frames' "
       "velocities.\n\n"
    << "## Stages\n\nMean seconds per frame as the `--stats` lines report them (trace "
       "per keyframe: the key frames' "
       "trace time over their number; derived: holes and re-traced objects).\n\n"
    << "| mode | options | keyframes | trace/keyframe | trace/derived | warp | blend | "
       "AQM | filter | output | CPU s/frame |\n"
    << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const BenchRow& row : r.rows) {
    const StageFigures& s = row.stages;
    o << "| " << row.mode << " | `" << row.options << "` | " << s.keyframes << " | "
      << fixed(s.trace_per_keyframe, 4) << " | " << fixed(s.trace_per_derived, 4) << " | "
      << fixed(s.warp, 4) << " | " << fixed(s.blend, 4) << " | " << fixed(s.aqm, 4)
      << " | " << fixed(s.filter, 4) << " | " << fixed(s.output, 4) << " | "
      << fixed(row.run.cpu_seconds / r.frames, 4) << " |\n";
  }
  bool planner_header = false;
  for (const BenchRow& row : r.rows) {
    const PlannerAgreement& p = row.planner;
    if (p.segments.empty()) continue;
    if (!planner_header) {
      o << "\n## The planner against the outcome\n\nPer derived segment of the "
           "recursion: what its analysis compared (the two warps of its middle frame "
           "against each other, stats `segment.share_above_1jnd`: the split decision's "
           "figure), what it expects its derived frames to show (the blend-to-be, half "
           "way between the warps, against the second warp, "
           "`segment.expected_share_above_1jnd`) and the mean share of its derived "
           "frames against the reference, with each figure's correlation with the "
           "outcome. The estimate counts holes and re-traced objects as the trace's, "
           "and no comparison of two one-sample warps sees what every one-sample frame "
           "gets wrong: the last columns are the "
        << (r.planner_baseline.empty() ? std::string("one-sample trace's")
                                       : "`" + r.planner_baseline + "` row's")
        << " share over the same frames and what the derived frames add to it, with "
           "the estimate's correlation with that. Per segment in "
           "`<mode>/segments.csv`.\n\n"
        << "| mode | segments | warps' difference, mean | correlation | expected, mean | "
           "correlation | actual, mean | trace, mean | added, mean | correlation |\n"
        << "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
      planner_header = true;
    }
    double pred = 0, act = 0, expected = 0, trace = 0;
    std::size_t with_expected = 0, with_trace = 0;
    for (const SegmentOutcome& s : p.segments) {
      pred += s.predicted, act += s.actual;
      if (s.expected >= 0) expected += s.expected, ++with_expected;
      if (s.trace >= 0) trace += s.trace, ++with_trace;
    }
    const double n = static_cast<double>(p.segments.size());
    const std::string none = "-";
    o << "| " << row.mode << " | " << p.segments.size() << " | "
      << fixed(100 * pred / n, 2) << " % | "
      << (p.segments.size() >= 3 ? fixed(p.correlation, 2) : none) << " | "
      << (with_expected > 0
              ? fixed(100 * expected / static_cast<double>(with_expected), 2) + " %"
              : none)
      << " | " << (with_expected >= 3 ? fixed(p.expected_correlation, 2) : none) << " | "
      << fixed(100 * act / n, 2) << " % | ";
    if (with_trace == p.segments.size())
      o << fixed(100 * trace / n, 2) << " % | " << fixed(100 * (act - trace) / n, 2)
        << " % | "
        << (with_expected >= 3 && with_trace >= 3 ? fixed(p.added_correlation, 2) : none)
        << " |\n";
    else
      o << "- | - | - |\n";
  }
  o << "\n" << goals(r) << "\n" << plot_note << "\n";
  write_text(path, o.str());
}

void write_segments_csv(const std::string& path, const PlannerAgreement& p) {
  std::ostringstream o;
  o << "a,b,frames,predicted_share_above_1jnd,actual_share_above_1jnd,"
       "expected_share_above_1jnd,trace_share_above_1jnd,added_share_above_1jnd\n";
  for (const SegmentOutcome& s : p.segments)
    o << s.a << ',' << s.b << ',' << s.frames << ',' << general(s.predicted) << ','
      << general(s.actual) << ',' << (s.expected >= 0 ? general(s.expected) : "") << ','
      << (s.trace >= 0 ? general(s.trace) : "") << ','
      << (s.trace >= 0 ? general(s.added()) : "") << '\n';
  write_text(path, o.str());
}

std::string draw_bench_plot(const std::string& gp_path, const std::string& png_path,
                            const BenchReport& r) {
  // Shares are 0..100 %: room for the markers, never past 100 %.
  double max_share = 0;
  for (const BenchRow& row : r.rows)
    max_share = std::max(max_share, 100 * row.error.share_above_1jnd);
  const double x_max = std::min(102.0, std::max(10.0, 1.1 * max_share));
  std::ostringstream o;
  o << "# time against error, from walkthrough bench (run: gnuplot "
    << std::filesystem::path(gp_path).filename().string() << ")\n"
    << "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size "
       "960,640 font ',11' } "
       "else { set terminal png size 960,640 }\n"
    << "set output " << quoted(png_path + ".tmp") << "\n"
    << "set title "
    << quoted("walkthrough bench: " + r.scene + ", " + std::to_string(r.frames) +
              " frames at " + std::to_string(r.width) + "x" + std::to_string(r.height))
    << " noenhanced\n"
    << "set xlabel 'error: mean share of pixels above 1 JND (AQM, smooth pursuit) [%]'\n"
    << "set ylabel 'time: wall clock per frame [s] (log scale)'\n"
    << "set logscale y\nset grid\nset key outside right top noenhanced box\nset xrange "
       "[-2:"
    << general(x_max) << "]\n"
    << "set offsets 0, graph 0.05, graph 0.15, graph 0.15\n"
    << "set arrow from 5, graph 0 to 5, graph 1 nohead dashtype 2 lc rgb 'gray40'\n"
    << "set label 'goal: 5 %' at 5, graph 0.95 offset 0.5,0 tc rgb 'gray40'\n"
    << "set arrow from graph 0, first " << general(r.rows.front().seconds_per_frame / 10)
    << " to graph 1, first " << general(r.rows.front().seconds_per_frame / 10)
    << " nohead dashtype 2 lc rgb 'gray40'\n"
    << "set label 'goal: 10x faster than reference' at graph 0.6, first "
    << general(r.rows.front().seconds_per_frame / 10) << " offset 0,0.7 tc rgb 'gray40'\n"
    << "$bench << EOD\n";
  for (const BenchRow& row : r.rows)
    o << '"' << row.mode << "\" " << general(100 * row.error.share_above_1jnd) << ' '
      << general(row.seconds_per_frame) << '\n';
  // One point type and colour per mode, named in the key: modes with equal figures stay
  // told apart where text labels would overprint.
  static const char* const colours[] = {
      "#000000", "#1f77b4", "#17becf", "#ff7f0e", "#d62728", "#9467bd", "#8c564b",
      "#e377c2", "#2ca02c", "#bcbd22", "#7f7f7f", "#393b79", "#ad494a", "#637939"};
  static const int point_types[] = {7, 4, 6, 8, 5, 10, 12, 14, 2, 1, 3, 9, 11, 13};
  constexpr std::size_t kStyles = sizeof(point_types) / sizeof(point_types[0]);
  o << "EOD\nplot ";
  for (std::size_t i = 0; i < r.rows.size(); ++i)
    o << (i ? ", \\\n     " : "") << "$bench every ::" << i << "::" << i
      << " using 2:3 with points pt " << point_types[i % kStyles] << " ps 2 lw 2 lc rgb '"
      << colours[i % kStyles] << "' title " << quoted(r.rows[i].mode);
  o << "\n";
  write_text(gp_path, o.str());
  if (!on_path("gnuplot"))
    return "gnuplot was not found on PATH (Debian package gnuplot-nox; tools/setup.sh "
           "installs it)";
  // Drawn under a temporary name and renamed, like every other output.
  const std::string tmp = png_path + ".tmp";
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  const ChildRun run = run_child("gnuplot", {"gnuplot", gp_path});
  if (run.exit_status != 0)
    return "gnuplot exited with status " + std::to_string(run.exit_status) + " on '" +
           gp_path + "'";
  if (!std::filesystem::exists(tmp)) return "gnuplot wrote no '" + tmp + "'";
  std::filesystem::rename(tmp, png_path, ec);
  if (ec) return "cannot rename '" + tmp + "' to '" + png_path + "': " + ec.message();
  return "";
}

}  // namespace wt
