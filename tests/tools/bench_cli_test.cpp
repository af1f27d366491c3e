// `walkthrough bench` as users run it: the table's shape, finite figures for every mode,
// the files it promises, and its refusals. No timing is asserted (the machine is shared).
#include "engine/frame/display.hpp"
#include "io/exr_io.hpp"
#include "tests/temp_dir.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace wt {
namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int status = -1;
  std::string output;  // stdout and stderr
};

CommandResult run(const std::string& args, const std::string& env = "") {
  CommandResult r;
  const std::string cmd = env + " " + std::string(WT_BINARY) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (p && std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int st = p ? ::pclose(p) : -1;
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, sep)) cells.push_back(cell);
  return cells;
}

struct Csv {
  std::vector<std::string> columns;
  std::vector<std::map<std::string, std::string>> rows;
};

Csv read_csv(const std::string& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return csv;
  csv.columns = split(line, ',');
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line, ',');
    EXPECT_EQ(cells.size(), csv.columns.size()) << line;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < cells.size() && i < csv.columns.size(); ++i)
      row[csv.columns[i]] = cells[i];
    csv.rows.push_back(row);
  }
  return csv;
}

double number(const std::map<std::string, std::string>& row, const std::string& column) {
  const auto it = row.find(column);
  if (it == row.end()) return NAN;
  try {
    std::size_t used = 0;
    const double v = std::stod(it->second, &used);
    return used == it->second.size() ? v : NAN;
  } catch (const std::exception&) {
    return NAN;
  }
}

bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 8> head{};
  in.read(head.data(), head.size());
  return in && std::string(head.data(), 8) == "\x89PNG\r\n\x1a\n";
}

int lines_in(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.empty() ? 0 : 1;
  return n;
}

using BenchCli = wt::testing::TempDirTest;

const std::vector<std::string> modes = {"reference",
                                        "trace",
                                        "trace+filter",
                                        "trace+paper",
                                        "fixed",
                                        "hybrid",
                                        "hybrid-nofilter",
                                        "hybrid-paper",
                                        "hybrid-shaded",
                                        "hybrid-pixels",
                                        "hybrid-holes-traced",
                                        "hybrid-edges-warped",
                                        "hybrid-traced-shaded",
                                        "hybrid-rooks",
                                        "hybrid-grow",
                                        "hybrid-s0.05",
                                        "hybrid-s0.2",
                                        "hybrid-s0.4"};

// The quick run on the Cornell box (its setup is cheap; the atrium's would triple the
// time).
TEST_F(BenchCli, QuickRunGivesOneFiniteRowPerMode) {
  const std::string out = file("bench");
  const CommandResult r = run("bench --quick --scene cornell --threads 2 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;

  const Csv csv = read_csv(out + "/bench.csv");
  for (const char* column :
       {"mode", "seconds_per_frame", "speedup_vs_reference", "traced_share", "psnr_db",
        "share_above_1jnd", "max_share_above_1jnd", "peak_rss_mb"})
    EXPECT_NE(std::find(csv.columns.begin(), csv.columns.end(), column),
              csv.columns.end())
        << column;
  ASSERT_EQ(csv.rows.size(), modes.size());
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const auto& row = csv.rows[i];
    EXPECT_EQ(row.at("mode"), modes[i]);
    for (const std::string& column : csv.columns) {
      if (column == "mode") continue;
      EXPECT_TRUE(std::isfinite(number(row, column)))
          << modes[i] << " " << column << " = '" << row.at(column) << "'";
    }
    EXPECT_EQ(number(row, "frames"), 12);
    EXPECT_EQ(number(row, "width"), 96);
    EXPECT_EQ(number(row, "height"), 72);
    EXPECT_GT(number(row, "seconds_per_frame"), 0) << modes[i];
    EXPECT_GT(number(row, "speedup_vs_reference"), 0) << modes[i];
    EXPECT_GT(number(row, "peak_rss_mb"), 1) << modes[i];
    EXPECT_GT(number(row, "traced_share"), 0) << modes[i];
    EXPECT_LE(number(row, "traced_share"), 1) << modes[i];
    EXPECT_GE(number(row, "share_above_1jnd"), 0) << modes[i];
    EXPECT_LE(number(row, "share_above_1jnd"), number(row, "max_share_above_1jnd"))
        << modes[i];
    EXPECT_LE(number(row, "max_share_above_1jnd"), 1) << modes[i];
    EXPECT_EQ(lines_in(out + "/" + modes[i] + "/stats.jsonl"), 12) << modes[i];
    EXPECT_FALSE(fs::exists(out + "/" + modes[i] + "/0000.exr"))
        << "frames are removed without --keep-frames";
  }
  // The reference is the yardstick; every other mode differs from it (1 sample per pixel,
  // warped frames), so a bench that compared the reference with itself would fail here.
  EXPECT_EQ(number(csv.rows[0], "speedup_vs_reference"), 1);
  EXPECT_EQ(number(csv.rows[0], "traced_share"), 1);
  EXPECT_EQ(number(csv.rows[0], "share_above_1jnd"), 0);
  // (Its PSNR against brute force: ThePsnrIsTheKeptFramesMeanSquaredError.) Every other
  // mode differs from the reference somewhere: a positive worst share, a finite PSNR.
  for (std::size_t i = 1; i < modes.size(); ++i) {
    EXPECT_LT(number(csv.rows[i], "psnr_db"), 99) << modes[i];
    EXPECT_GT(number(csv.rows[i], "max_share_above_1jnd"), 0) << modes[i];
  }
  // Fixed traces its keyframes and holes only; trace every pixel.
  EXPECT_EQ(number(csv.rows[1], "traced_share"), 1);
  EXPECT_EQ(csv.rows[4].at("mode"), "fixed");
  EXPECT_LT(number(csv.rows[4], "traced_share"), 0.5);

  std::ifstream md_file(out + "/bench.md");
  const std::string md((std::istreambuf_iterator<char>(md_file)),
                       std::istreambuf_iterator<char>());
  for (const std::string& mode : modes)
    EXPECT_NE(md.find("| " + mode + " |"), std::string::npos) << mode;
  EXPECT_NE(md.find("## Stages"), std::string::npos);
  EXPECT_NE(md.find("## Goals"), std::string::npos);
  EXPECT_NE(r.output.find("| reference |"), std::string::npos)
      << "the table goes to stdout too";
  EXPECT_TRUE(is_png(out + "/bench.png"));
  EXPECT_FALSE(fs::exists(out + "/bench.png.tmp"));

  // The planner's outcome beside the one-sample trace's (with the same antialiasing)
  // over the same frames: what the derived frames add to it.
  EXPECT_NE(md.find("`trace+filter` row's"), std::string::npos) << md;
  const Csv segments = read_csv(out + "/hybrid/segments.csv");
  ASSERT_FALSE(segments.rows.empty());
  for (const auto& row : segments.rows) {
    const double actual = number(row, "actual_share_above_1jnd"),
                 trace = number(row, "trace_share_above_1jnd"),
                 added = number(row, "added_share_above_1jnd");
    ASSERT_TRUE(std::isfinite(trace) && std::isfinite(added)) << row.at("a");
    EXPECT_GE(trace, 0);
    EXPECT_LE(trace, 1);
    EXPECT_NEAR(added, actual - trace, 1e-6);  // each printed to 6 digits
  }
}

// The table's PSNR against brute force: the kept frames read back and the mean squared
// error of their sRGB-encoded display values summed here, over every pixel of every
// frame (the bench's definition: the MSE of all frames, then the decibels).
TEST_F(BenchCli, ThePsnrIsTheKeptFramesMeanSquaredError) {
  const std::string out = file("bench");
  const CommandResult r =
      run("bench --scene cornell --frames 0-2 --size 48x36 --threads 2 "
          "--modes reference,trace --keep-frames --no-plot --out " +
          out);
  ASSERT_EQ(r.status, 0) << r.output;
  const Csv csv = read_csv(out + "/bench.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  ASSERT_EQ(csv.rows[1].at("mode"), "trace");
  double sum = 0;
  std::size_t n = 0;
  for (int f = 0; f <= 2; ++f) {
    char name[16];
    std::snprintf(name, sizeof name, "/%04d.exr", f);
    const ExrImage ref = read_exr(out + "/reference" + name);
    const ExrImage test = read_exr(out + "/trace" + name);
    ASSERT_EQ(ref.color.size(), test.color.size());
    for (std::size_t i = 0; i < ref.color.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        const double d = srgb_encode(display_value(ref.color[i][c], 1.0f)) -
                         srgb_encode(display_value(test.color[i][c], 1.0f));
        sum += d * d;
        ++n;
      }
  }
  ASSERT_GT(sum, 0);  // one sample a pixel is not the reference
  const double psnr = -10.0 * std::log10(sum / static_cast<double>(n));
  EXPECT_NEAR(number(csv.rows[1], "psnr_db"), psnr, 0.01);
}

// Without gnuplot the table is still written, and the status says the plot is missing.
TEST_F(BenchCli, MissingGnuplotIsReportedAfterTheTable) {
  const std::string out = file("bench");
  const CommandResult r =
      run("bench --scene cornell --frames 0-2 --size 48x36 --split-shares 0.3 --threads "
          "2 --out " +
              out,
          "PATH=/nonexistent");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("gnuplot was not found"), std::string::npos) << r.output;
  EXPECT_EQ(read_csv(out + "/bench.csv").rows.size(),
            16u);  // 15 modes and one --split-shares
  EXPECT_TRUE(fs::exists(out + "/bench.md"));
  EXPECT_FALSE(fs::exists(out + "/bench.png"));

  const CommandResult skipped =
      run("bench --scene cornell --frames 0-2 --size 48x36 --split-shares 0.3 --threads "
          "2 --no-plot --out " +
              out,
          "PATH=/nonexistent");
  EXPECT_EQ(skipped.status, 0) << skipped.output;
}

// A second bench reuses the first one's reference (frames, stats and time) and renders
// only the modes asked for; a reference of another walkthrough is refused.
TEST_F(BenchCli, AReferenceIsReusedOnlyForTheSameWalkthrough) {
  const std::string first = file("first"), second = file("second");
  const std::string common =
      "bench --scene cornell --frames 0-2 --size 32x24 --threads 2 "
      "--no-plot --split-shares 0.3";
  const CommandResult a = run(common + " --modes trace --keep-frames --out " + first);
  ASSERT_EQ(a.status, 0) << a.output;
  const Csv ca = read_csv(first + "/bench.csv");
  ASSERT_EQ(ca.rows.size(), 2u);  // the reference and the one mode asked for
  EXPECT_EQ(ca.rows[1].at("mode"), "trace");
  const CommandResult b = run(common + " --modes hybrid,trace+filter --reuse-reference " +
                              first + " --out " + second);
  ASSERT_EQ(b.status, 0) << b.output;
  const Csv cb = read_csv(second + "/bench.csv");
  ASSERT_EQ(cb.rows.size(), 3u);
  EXPECT_EQ(cb.rows[1].at("mode"), "trace+filter");
  EXPECT_EQ(cb.rows[2].at("mode"), "hybrid");
  EXPECT_EQ(number(cb.rows[0], "seconds_per_frame"),
            number(ca.rows[0], "seconds_per_frame"));
  EXPECT_FALSE(fs::exists(second + "/reference")) << "nothing rendered for the reference";
  const CommandResult other =
      run("bench --scene cornell --frames 0-2 --size 40x30 "
          "--threads 2 --no-plot --modes trace --reuse-reference " +
          first + " --out " + file("third"));
  EXPECT_EQ(other.status, 1) << other.output;
  EXPECT_NE(other.output.find("another walkthrough"), std::string::npos) << other.output;
  EXPECT_EQ(run(common + " --modes nosuch --out " + file("fourth")).status, 2);
}

TEST_F(BenchCli, RefusesBadInput) {
  // Usage errors: a missing --out, out-of-range values (status 2); a malformed size is
  // refused as render refuses it.
  EXPECT_EQ(run("bench --quick").status, 2);
  const CommandResult size = run("bench --size 0x10 --out " + file("b"));
  EXPECT_NE(size.status, 0);
  EXPECT_EQ(size.status, run("render --size 0x10 --out " + file("r/%04d.exr")).status);
  EXPECT_NE(size.output.find("0x10"), std::string::npos) << size.output;
  const CommandResult share = run("bench --quick --split-shares 1.5 --out " + file("b"));
  EXPECT_EQ(share.status, 2);
  EXPECT_NE(share.output.find("1.5"), std::string::npos) << share.output;
  EXPECT_FALSE(fs::exists(file("b") + "/bench.csv"));
  // A refused input (status 1): the first child's failure, with the file it could not
  // read.
  const CommandResult scene =
      run("bench --quick --scene " + file("missing.obj") + " --out " + file("b"));
  EXPECT_EQ(scene.status, 1);
  EXPECT_NE(scene.output.find("missing.obj"), std::string::npos) << scene.output;
  EXPECT_FALSE(fs::exists(file("b") + "/bench.csv"));
}

}  // namespace
}  // namespace wt
