// --chunk i/N as a render farm uses it: N processes at the same time, each rendering its
// range into one shared folder, give the files of one run over the whole walkthrough.
#include "io/exr_io.hpp"
#include "tests/temp_dir.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace wt {
namespace {

namespace fs = std::filesystem;

// A child process of the walkthrough program, its stdout and stderr in a file.
struct Child {
  pid_t pid = -1;
  std::string log;
  int status = -1;
  double cpu_seconds = 0;
  double wall_seconds = 0;
};

Child spawn(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv_text{WT_BINARY};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  Child c;
  c.log = log;
  if (posix_spawn(&c.pid, WT_BINARY, &actions, nullptr, argv.data(), environ) != 0)
    c.pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return c;
}

double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

// Waits for every child in the order they end: each one's status, CPU time and wall time.
void wait_all(std::vector<Child>& children,
              std::chrono::steady_clock::time_point started) {
  for (std::size_t left = children.size(); left > 0; --left) {
    int st = 0;
    rusage use{};
    const pid_t pid = ::wait4(-1, &st, 0, &use);
    if (pid <= 0) return;
    for (Child& c : children)
      if (c.pid == pid) {
        c.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        c.cpu_seconds = seconds(use.ru_utime) + seconds(use.ru_stime);
        c.wall_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
                .count();
      }
  }
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The render command's last summary line: its range, frames rendered (halo included) and
// written, and the primary rays of whole-frame traces.
struct FrameRange {
  int first, last;
};
struct RangeLine {
  int first = -1, last = -1, rendered = 0, written = 0;
  double rays = 0;
};
RangeLine range_line(const std::string& log) {
  static const std::regex re(
      R"(range (\d+)-(\d+): (\d+) frames rendered for (\d+) of the range, (\d+) primary rays)");
  std::smatch m;
  RangeLine r;
  if (std::regex_search(log, m, re))
    r = {std::stoi(m[1].str()), std::stoi(m[2].str()), std::stoi(m[3].str()),
         std::stoi(m[4].str()), std::stod(m[5].str())};
  return r;
}

std::string frame_name(int f) {
  char name[32];
  std::snprintf(name, sizeof name, "%04d.exr", f);
  return name;
}

// Where two EXR files of one frame differ, in words (the bytes differ; the pixels may
// not).
std::string pixel_difference(const fs::path& a_file, const fs::path& b_file) {
  const ExrImage a = read_exr(a_file.string()), b = read_exr(b_file.string());
  int colour = 0;
  for (std::size_t i = 0; i < a.color.size(); ++i)
    colour += a.color[i] == b.color[i] ? 0 : 1;
  std::string words = std::to_string(colour) + " colour pixels differ";
  for (const auto& [name, plane] : a.channels) {
    int n = 0;
    for (std::size_t i = 0; i < plane.size(); ++i)
      n += plane[i] == b.channels.at(name)[i] ? 0 : 1;
    if (n) words += ", " + name + " in " + std::to_string(n);
  }
  return words;
}

constexpr int kFrames = 60;

struct Case {
  const char* mode;
  const char* scene;
  std::vector<FrameRange>
      ranges;  // --frames A-B per process; empty: --chunk 1/3, 2/3, 3/3
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.mode << " on " << c.scene << (c.ranges.empty() ? ", --chunk" : ", --frames");
}

class ChunkCli : public testing::TempDirTest,
                 public ::testing::WithParamInterface<Case> {};

// Hybrid with the filter on is the default, on the atrium (mirror, glass and gloss: the
// specular analysis and re-traced objects); the other modes on the cheaper Cornell box.
TEST_P(ChunkCli, RangesRenderedAtTheSameTimeEqualOneWholeRunByteForByte) {
  const std::string mode = GetParam().mode;
  std::vector<std::string> common{"render",
                                  "--scene",
                                  GetParam().scene,
                                  "--length",
                                  std::to_string(kFrames),
                                  "--key-every",
                                  "10",
                                  "--size",
                                  "64x48",
                                  "--threads",
                                  "1"};
  if (mode == "hybrid-no-filter") {
    common.insert(common.end(), {"--mode", "hybrid", "--no-filter"});
  } else {
    common.insert(common.end(), {"--mode", mode});
  }
  // 6 segments of 10 frames: 3 chunks of 2 segments each.
  std::vector<FrameRange> ranges = GetParam().ranges;
  const bool chunks = ranges.empty();
  if (chunks) ranges = {{0, 19}, {20, 39}, {40, 59}};
  auto args = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = common;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  // The whole run and the parts run at the same time, as on a farm, the parts into one
  // folder.
  const auto started = std::chrono::steady_clock::now();
  std::vector<Child> children;
  children.push_back(spawn(args({"--out", file("whole/%04d.exr")}), file("whole.log")));
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const std::string which =
        chunks ? std::to_string(i + 1) + "/" + std::to_string(ranges.size())
               : std::to_string(ranges[i].first) + "-" + std::to_string(ranges[i].last);
    children.push_back(spawn(
        args({chunks ? "--chunk" : "--frames", which, "--out", file("farm/%04d.exr")}),
        file("part" + std::to_string(i + 1) + ".log")));
  }
  for (Child& c : children) ASSERT_GT(c.pid, 0) << "posix_spawn " << WT_BINARY;
  wait_all(children, started);
  for (const Child& c : children)
    ASSERT_EQ(c.status, 0) << c.log << ":\n" << slurp(c.log);

  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_ / "farm"))
    files += entry.path().extension() == ".exr" ? 1 : 0;
  EXPECT_EQ(files, kFrames) << "every frame once, no leftovers";
  for (int f = 0; f < kFrames; ++f) {
    const fs::path whole = dir_ / "whole" / frame_name(f),
                   farm = dir_ / "farm" / frame_name(f);
    ASSERT_TRUE(fs::exists(farm)) << farm;
    ASSERT_TRUE(slurp(whole) == slurp(farm))
        << mode << " frame " << f << ": " << pixel_difference(whole, farm);
  }

  // Each part's range, and what the parts cost beyond the whole run.
  const RangeLine all = range_line(slurp(children[0].log));
  ASSERT_EQ(all.written, kFrames) << slurp(children[0].log);
  int rendered = 0;
  double rays = 0, cpu = 0;
  const std::string tag = mode + (chunks ? " --chunk" : " --frames");
  std::printf(
      "[ %s ] whole run: %d frames rendered, %.0f primary rays, %.2f s CPU, %.2f s "
      "wall\n",
      tag.c_str(), all.rendered, all.rays, children[0].cpu_seconds,
      children[0].wall_seconds);
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const Child& c = children[i + 1];
    const RangeLine r = range_line(slurp(c.log));
    EXPECT_EQ(r.first, ranges[i].first) << slurp(c.log);
    EXPECT_EQ(r.last, ranges[i].last);
    EXPECT_EQ(r.written, ranges[i].last - ranges[i].first + 1);
    rendered += r.rendered;
    rays += r.rays;
    cpu += c.cpu_seconds;
    std::printf(
        "[ %s ] part %zu: frames %d-%d, %d rendered (%d outside), %.0f primary rays, "
        "%.2f s CPU, %.2f s wall\n",
        tag.c_str(), i + 1, r.first, r.last, r.rendered, r.rendered - r.written, r.rays,
        c.cpu_seconds, c.wall_seconds);
  }
  EXPECT_GE(rendered, all.rendered);
  std::printf(
      "[ %s ] overhead of the parts: %d extra frames rendered (%.1f %%), %.1f %% more "
      "whole-frame primary rays, "
      "%.1f %% more CPU time (process start and BVH build included)\n",
      tag.c_str(), rendered - all.rendered,
      100.0 * (rendered - all.rendered) / all.rendered,
      all.rays > 0 ? 100.0 * (rays - all.rays) / all.rays : 0.0,
      100.0 * (cpu - children[0].cpu_seconds) / children[0].cpu_seconds);
}

INSTANTIATE_TEST_SUITE_P(
    Modes, ChunkCli,
    ::testing::Values(Case{"hybrid", "atrium", {}},
                      Case{"hybrid-no-filter", "cornell", {}},
                      Case{"fixed", "cornell", {}}, Case{"trace", "cornell", {}},
                      Case{"reference", "cornell", {}},
                      // Ranges that cut segments: the halo reaches into split segments.
                      Case{"hybrid", "cornell", {{0, 12}, {13, 36}, {37, 59}}}),
    [](const ::testing::TestParamInfo<Case>& p) {
      std::string name =
          p.param.mode + std::string(p.param.ranges.empty() ? "_chunks" : "_frames");
      for (char& ch : name)
        if (ch == '-') ch = '_';
      return name;
    });

struct Refusal {
  std::string args;
  int status;
  std::string words;
};

void PrintTo(const Refusal& r, std::ostream* os) { *os << r.args; }

class ChunkCliRefuses : public testing::TempDirTest,
                        public ::testing::WithParamInterface<Refusal> {};

TEST_P(ChunkCliRefuses, WithAMessage) {
  std::vector<std::string> args{
      "render", "--scene", "cornell", "--length",      "60", "--key-every", "10",
      "--size", "8x6",     "--out",   file("%04d.exr")};
  std::string word;
  for (std::istringstream in(GetParam().args); in >> word;) args.push_back(word);
  std::vector<Child> c{spawn(args, file("log"))};
  ASSERT_GT(c[0].pid, 0);
  wait_all(c, std::chrono::steady_clock::now());
  const std::string log = slurp(c[0].log);
  EXPECT_EQ(c[0].status, GetParam().status) << log;
  EXPECT_NE(log.find(GetParam().words), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(file("0000.exr")));
}

INSTANTIATE_TEST_SUITE_P(Cases, ChunkCliRefuses,
                         ::testing::Values(Refusal{"--chunk 1/3 --frames 0-9", 2,
                                                   "excludes"},
                                           Refusal{"--chunk 0/3", 2, "between 1 and N"},
                                           Refusal{"--chunk 4/3", 2, "between 1 and N"},
                                           Refusal{"--chunk 1/0", 2, "at least 1"},
                                           // the walkthrough's, not the option's fault
                                           Refusal{"--chunk 1/7", 1, "6 segments"},
                                           Refusal{"--chunk two/3", 2, "expected i/N"}),
                         [](const ::testing::TestParamInfo<Refusal>& p) {
                           return "Case" + std::to_string(p.index);
                         });

}  // namespace
}  // namespace wt
