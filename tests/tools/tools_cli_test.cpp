// Every benchmark program under tools/ through the one command-line layer: --help prints
// the options and runs nothing, a malformed or unknown option is refused with the
// program's "NAME: error:" prefix and status 2 before any work (they used to start a
// full run on --help and render 640x480 for --size abc).
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "tests/run_process.hpp"

namespace wt {
namespace {

using testing::ProcessResult;
using testing::run_process;

struct Tool {
  const char* name;
  const char* path;
  std::vector<std::string> bad;  // a malformed value of one of its options
};

const std::vector<Tool>& tools() {
  static const std::vector<Tool> all = {
      {"trace_bench", WT_TRACE_BENCH, {"--size", "abc"}},
      {"filter_bench", WT_FILTER_BENCH, {"--frames", "9-2"}},
      {"coverage_bench", WT_COVERAGE_BENCH, {"--frames", "0"}},
      {"warp_bench", WT_WARP_BENCH, {"--keys", "10", "11"}},
      {"fixed_quality", WT_FIXED_QUALITY, {"--key-every", "0"}},
      {"aqm_bench", WT_AQM_BENCH, {"--runs", "many"}},
      {"hybrid_quality", WT_HYBRID_QUALITY, {"--split-share", "nan"}},
      {"segment_figure", WT_SEGMENT_FIGURE, {"--size", "0x10"}},
      {"error_breakdown",
       WT_ERROR_BREAKDOWN,
       {"--frames", "x", "a/%04d.exr", "b/%04d.exr"}},
  };
  return all;
}

TEST(ToolsCli, HelpPrintsTheOptionsAndRunsNothing) {
  for (const Tool& t : tools()) {
    const ProcessResult r = run_process({t.path, "--help"}, testing::with_timeout(20));
    EXPECT_TRUE(r.exited(0)) << t.name << r.describe();
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << t.name << r.out;
    EXPECT_NE(r.out.find("--help"), std::string::npos) << t.name;
  }
}

TEST(ToolsCli, AMalformedOrUnknownOptionIsStatusTwoWithTheProgramsPrefix) {
  for (const Tool& t : tools()) {
    std::vector<std::string> argv{t.path};
    argv.insert(argv.end(), t.bad.begin(), t.bad.end());
    const ProcessResult bad = run_process(argv, testing::with_timeout(20));
    EXPECT_TRUE(bad.exited(2)) << t.name << bad.describe();
    EXPECT_NE(bad.err.find(std::string(t.name) + ": error: "), std::string::npos)
        << t.name << bad.err;
    EXPECT_TRUE(bad.out.empty()) << t.name << " started work: " << bad.out;
    const ProcessResult unknown =
        run_process({t.path, "--no-such-option", "1"}, testing::with_timeout(20));
    EXPECT_TRUE(unknown.exited(2)) << t.name << unknown.describe();
    EXPECT_NE(unknown.err.find(std::string(t.name) + ": error: "), std::string::npos)
        << t.name << unknown.err;
  }
}

// The detections' bench on a small run: a row per detection, every pixel's rooks the
// baseline the others are compared with (nothing differs from itself).
TEST(ToolsCli, CoverageBenchPrintsARowPerDetection) {
  const ProcessResult r = run_process({WT_COVERAGE_BENCH, "--scene", "cornell", "--size",
                                       "48x36", "--frames", "2", "--runs", "1"},
                                      testing::with_timeout(120));
  ASSERT_TRUE(r.exited(0)) << r.describe();
  for (const char* row :
       {"rooks (every pixel)", "grow (from the centres)", "probes (the default)"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
  const std::size_t rooks = r.out.find("rooks (every pixel)");
  ASSERT_NE(rooks, std::string::npos);
  std::istringstream line(r.out.substr(rooks, r.out.find('\n', rooks) - rooks));
  std::string word, last;
  while (line >> word) last = word;
  EXPECT_EQ(last, "0") << r.out;  // the "differ" column
}

}  // namespace
}  // namespace wt
