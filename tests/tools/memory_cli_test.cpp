// The memory budget as users meet it: a budget below a run's minimum is refused before
// any work with the minimum in the message, a run at exactly that minimum succeeds, and a
// long walkthrough stays inside its budget without growing.
#include "tests/run_process.hpp"
#include "tests/temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

namespace wt {
namespace {

using wt::testing::ProcessOptions;
using wt::testing::ProcessResult;
using wt::testing::run_process;

class MemoryCli : public wt::testing::TempDirTest {
 protected:
  ProcessResult render(std::vector<std::string> args, ProcessOptions o = {}) {
    args.insert(args.begin(), {WT_BINARY, "render"});
    return run_process(args, o);
  }
  int frames_written() const {
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir_))
      n += e.path().extension() == ".png" ? 1 : 0;
    return n;
  }
  // Renders frames 0-499 and 0-9999 of `args` (whose --memory is `budget`): both succeed,
  // the long run peaks below the budget and at most `growth` above the short one.
  void expect_flat_peak_rss(const std::vector<std::string>& args, long long budget,
                            long long growth) {
    ProcessOptions o;
    o.discard_stdout = true;
    o.timeout_seconds = 1200;
    std::vector<std::string> short_run = args, long_run = args;
    short_run.insert(short_run.end(), {"--frames", "0-499"});
    long_run.insert(long_run.end(), {"--frames", "0-9999"});
    const ProcessResult a = render(short_run, o);
    ASSERT_TRUE(a.exited(0)) << a.describe();
    const ProcessResult b = render(long_run, o);
    ASSERT_TRUE(b.exited(0)) << b.describe();
    std::printf(
        "peak RSS: 500 frames %.1f MiB (%.1f s), 10000 frames %.1f MiB (%.1f s); budget "
        "%.0f MiB, growth bound %.2f MiB\n",
        static_cast<double>(a.peak_rss_bytes) / (1 << 20), a.seconds,
        static_cast<double>(b.peak_rss_bytes) / (1 << 20), b.seconds,
        static_cast<double>(budget) / (1 << 20), static_cast<double>(growth) / (1 << 20));
    EXPECT_LT(b.peak_rss_bytes, budget);
    EXPECT_LT(b.peak_rss_bytes - a.peak_rss_bytes, growth);
  }
};

// Under AddressSanitizer the child's RSS holds the shadow memory and the quarantine of
// freed blocks: what the budget counts is still checked (the run at the minimum succeeds,
// the account is capped), the RSS bound only in plain builds.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kRssIsTheProgramsOwn = false;
#else
constexpr bool kRssIsTheProgramsOwn = true;
#endif

long long minimum_in(const std::string& message) {
  std::smatch m;
  if (!std::regex_search(message, m,
                         std::regex("below the minimum of this run, ([0-9]+) bytes")))
    return -1;
  return std::stoll(m[1]);
}

// "Before any work" as a state, not a time: refused on the atrium, whose BVH (6.8 MiB)
// and lighting set-up (about 40 MiB) would take the process past the program's own
// allowance of 48 MiB, the refused run peaks below it: nothing was built.
TEST_F(MemoryCli, ARefusedBudgetBuildsNothing) {
  const ProcessResult refused =
      render({"--scene", "atrium", "--size", "64x48", "--frames", "0-1", "--memory",
              "20M", "--out", file("%04d.png")});
  ASSERT_TRUE(refused.exited(1)) << refused.describe();
  EXPECT_GT(minimum_in(refused.err), 20 << 20) << refused.err;
  EXPECT_EQ(frames_written(), 0);
  if (kRssIsTheProgramsOwn) {
    EXPECT_GT(refused.peak_rss_bytes, 0);
    EXPECT_LT(refused.peak_rss_bytes, 48ll << 20)
        << "the refused run built the BVH or the lighting";
  }
}

TEST_F(MemoryCli, ABudgetBelowTheMinimumIsRefusedBeforeWorkAndTheMinimumItselfRuns) {
  for (const char* mode : {"hybrid", "trace"}) {
    const std::vector<std::string> args = {"--scene",  "cornell",       "--size", "64x48",
                                           "--frames", "0-11",          "--mode", mode,
                                           "--out",    file("%04d.png")};
    std::vector<std::string> small = args;
    small.insert(small.end(), {"--memory", "20M"});
    const ProcessResult refused = render(small);
    ASSERT_TRUE(refused.exited(1)) << refused.describe();
    const long long minimum = minimum_in(refused.err);
    ASSERT_GT(minimum, 20 << 20) << refused.err;
    EXPECT_NE(refused.err.find("--memory"), std::string::npos);
    EXPECT_EQ(frames_written(), 0);  // refused before any work

    std::vector<std::string> one_short = args;
    one_short.insert(one_short.end(), {"--memory", std::to_string(minimum - 1)});
    const ProcessResult short_run = render(one_short);
    EXPECT_TRUE(short_run.exited(1)) << short_run.describe();
    EXPECT_EQ(minimum_in(short_run.err), minimum);

    std::vector<std::string> exact = args;
    exact.insert(exact.end(), {"--memory", std::to_string(minimum)});
    const ProcessResult ran = render(exact);
    ASSERT_TRUE(ran.exited(0)) << mode << ": " << ran.describe();
    EXPECT_EQ(frames_written(), 12);
    if (kRssIsTheProgramsOwn) {
      EXPECT_LT(ran.peak_rss_bytes, minimum) << mode;
    }
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
}

// A hybrid run whose budget is its minimum holds the fewest keyframes (a segment's
// ends and one traced ahead; deeper splits trace the pending ones again); the default
// budget holds all the recursion may need. (At 320x240 the frames, not the lighting's
// set-up, make the peak: the keyframes count.)
TEST_F(MemoryCli, TheMinimumBudgetHoldsFewerKeyframes) {
  const std::vector<std::string> args = {"--scene", "cornell",       "--size",
                                         "320x240", "--frames",      "0-2",
                                         "--out",   file("%04d.png")};
  std::vector<std::string> small = args;
  small.insert(small.end(), {"--memory", "20M"});
  const ProcessResult refused = render(small);
  ASSERT_TRUE(refused.exited(1)) << refused.describe();
  EXPECT_NE(refused.err.find("keyframes held: 2 of the 7"), std::string::npos)
      << refused.err;
  const long long minimum = minimum_in(refused.err);
  ASSERT_GT(minimum, 20 << 20) << refused.err;
  std::vector<std::string> exact = args;
  exact.insert(exact.end(), {"--memory", std::to_string(minimum)});
  const ProcessResult ran = render(exact);
  ASSERT_TRUE(ran.exited(0)) << ran.describe();
  EXPECT_NE(ran.err.find("keyframes 2 of the 7 the recursion may need"),
            std::string::npos)
      << ran.err;
  const ProcessResult plain = render(args);
  ASSERT_TRUE(plain.exited(0)) << plain.describe();
  EXPECT_NE(plain.err.find("keyframes 7)"), std::string::npos) << plain.err;
}

TEST_F(MemoryCli, NonsenseBudgetsAreRefusedNamingTheOption) {
  for (const char* bad : {"0", "-5M", "lots", "12Q"}) {
    const ProcessResult r = render({"--scene", "cornell", "--size", "32x24", "--memory",
                                    bad, "--out", file("%04d.png")});
    EXPECT_TRUE(r.exited(2)) << bad << ": " << r.describe();  // a usage error
    EXPECT_NE(r.err.find("--memory"), std::string::npos) << r.err;
  }
}

// 10,000 frames at 160x120 (the camera keeps its speed: --repeat) inside a 256 MiB
// budget; peak RSS grows from a 500-frame run by less than one frame's planes. (At
// 320x240 the run took 5-7 minutes of the suite; what grows with the frame count grows
// at any size.)
TEST_F(MemoryCli, TenThousandFramesStayInsideTheBudget) {
  expect_flat_peak_rss(
      {"--scene", "cornell", "--size", "160x120", "--mode", "fixed", "--repeat", "200",
       "--memory", "256M", "--pipe", "rgb24", "--quiet", "--threads", "2"},
      256ll << 20, 160ll * 120 * (2 * 12 + 4 + 4 + 2));
}

// The hybrid over 10,000 frames (of the atrium played forth and back 51 times; 64x48
// keeps the test short: 96x72 took 5-7 minutes) inside a 128 MiB budget: the recursion's
// pending keyframes, the metric and the analysis are planned, and nothing grows with the
// frame count (a 500-frame run peaks within 2 MiB of it, about 18 frames' planes at this
// size: RSS moves by allocator noise).
TEST_F(MemoryCli, TenThousandFramesOfTheHybridStayInsideTheBudget) {
  expect_flat_peak_rss(
      {"--scene", "atrium", "--size", "64x48", "--mode", "hybrid", "--repeat", "51",
       "--memory", "128M", "--pipe", "rgb24", "--quiet", "--threads", "2"},
      128ll << 20, 2ll << 20);
}

}  // namespace
}  // namespace wt
