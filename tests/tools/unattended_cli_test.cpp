// A render left alone with its stderr in a log: progress lines there (and JSON lines for
// render managers), the set-up announced as it runs, a first signal that stops after the
// frame in progress and says so, a second that aborts at once without leaving a
// half-written file, no empty folder after a failure, the encoder's container checked
// before any work, and --version.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/run_process.hpp"
#include "tests/temp_dir.hpp"

namespace wt {
namespace {

namespace fs = std::filesystem;
using testing::ProcessResult;
using testing::run_process;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class UnattendedCli : public testing::TempDirTest {
 protected:
  ProcessResult render(const std::vector<std::string>& args) const {
    std::vector<std::string> argv{WT_BINARY, "render", "--scene",
                                  "cornell", "--size", "48x36"};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_process(argv);
  }
};

// stderr is a pipe here, as in a log file: `auto` gives plain lines.
TEST_F(UnattendedCli, ALogGetsTheSetUpAsItRunsAndPlainProgressLines) {
  const ProcessResult r = render({"--frames", "0-9", "--out", file("o/%04d.png")});
  ASSERT_TRUE(r.exited(0)) << r.describe();
  const auto bvh =
      r.err.find("walkthrough: set-up: building the BVH and the lighting ...");
  const auto bvh_done = r.err.find("building the BVH and the lighting done in");
  EXPECT_NE(bvh, std::string::npos) << r.err;
  EXPECT_LT(bvh, bvh_done);
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no terminal rewrites in a log";
  // The first frame's line and the last one, with an h:mm:ss ETA and the memory.
  EXPECT_NE(r.err.find("walkthrough: frame 1/10 (10 %)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("walkthrough: frame 10/10 (100 %)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ETA 0:00:00, memory "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/1024 MiB"), std::string::npos) << r.err;
}

TEST_F(UnattendedCli, JsonProgressIsOneObjectPerLineAndCountsOnlyThisRunsFrames) {
  ASSERT_TRUE(
      render({"--frames", "0-7", "--out", file("o/%04d.png"), "--quiet"}).exited(0));
  fs::remove(file("o/0006.png"));
  fs::remove(file("o/0007.png"));
  const ProcessResult r = render(
      {"--frames", "0-7", "--out", file("o/%04d.png"), "--resume", "--progress", "json"});
  ASSERT_TRUE(r.exited(0)) << r.describe();
  int stages = 0, progress = 0, ends = 0;
  for (const std::string& line : lines_of(r.err)) {
    if (line.empty() || line[0] != '{') continue;
    const nlohmann::json j = nlohmann::json::parse(line);
    const std::string event = j.at("event");
    if (event == "stage") ++stages;
    if (event == "progress" || event == "end") {
      EXPECT_EQ(j.at("total"), 8);
      EXPECT_EQ(j.at("kept"), 6);
      EXPECT_GE(j.at("frame").get<int>(), 7);
      EXPECT_GT(j.at("budget_bytes").get<double>(), 0);
    }
    progress += event == "progress";
    ends += event == "end";
  }
  EXPECT_EQ(stages, 4) << r.err;  // two stages, each begins and ends
  EXPECT_EQ(progress, 2) << r.err;
  EXPECT_EQ(ends, 1) << r.err;
}

TEST_F(UnattendedCli, NoneAndQuietPrintNoProgress) {
  for (const char* flag : {"--quiet", "--progress=none"}) {
    const ProcessResult r =
        render({"--frames", "0-3", "--out", file("o/%04d.png"), flag});
    ASSERT_TRUE(r.exited(0)) << r.describe();
    EXPECT_EQ(r.err.find("walkthrough: frame "), std::string::npos) << flag << r.err;
  }
  const ProcessResult bad = render({"--frames", "0-3", "--progress", "loud"});
  EXPECT_TRUE(bad.exited(2)) << bad.describe();
}

// A first SIGINT: the run says it is stopping, finishes the frame in progress, keeps
// every frame written, exits 130. A second one during the next long frame: at once,
// and no temporary file is left.
TEST_F(UnattendedCli, OneSignalStopsAfterTheFrameTwoAbortAtOnce) {
  const std::string log = file("log.txt");
  const auto start = [&](const std::string& scene, const std::string& size) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      const std::string cmd = std::string("exec ") + WT_BINARY + " render --scene " +
                              scene + " --mode reference --size " + size +
                              " --frames 0-40 --out " + file("o/%04d.exr") + " 2> " + log;
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    return pid;
  };
  const auto wait_for = [&](const std::string& path) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!fs::exists(path) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  };
  const auto read_log = [&] {
    std::ifstream in(log);
    return std::string((std::istreambuf_iterator<char>(in)),
                       std::istreambuf_iterator<char>());
  };

  pid_t pid = start("cornell", "96x72");
  ASSERT_GT(pid, 0);
  wait_for(file("o/0000.exr"));
  ::kill(pid, SIGINT);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
  std::string text = read_log();
  EXPECT_NE(text.find("stopping after the frame in progress (again to abort)"),
            std::string::npos)
      << text;
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "o")) {
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
    ++frames;
  }
  EXPECT_GE(frames, 1);
  EXPECT_LT(frames, 41);
  EXPECT_NE(text.find("--resume renders the rest"), std::string::npos) << text;

  fs::remove_all(dir_ / "o");
  pid = start("atrium", "320x240");  // ~2.4 s a frame here: the abort must not wait
  wait_for(file("o/0000.exr"));
  ::kill(pid, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(pid, SIGINT);
  ::waitpid(pid, &st, 0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
  EXPECT_LT(seconds, 1.0) << "the second signal waited for the frame";
  text = read_log();
  EXPECT_NE(text.find("aborted"), std::string::npos) << text;
  for (const auto& e : fs::directory_iterator(dir_ / "o"))
    EXPECT_NE(e.path().filename().string()[0], '.') << "left: " << e.path();
}

// An abort (the second signal) during the set-up leaves no folder the run created: the
// handler removes them when they are empty, as a failed run does.
TEST_F(UnattendedCli, AnAbortBeforeTheFirstFrameLeavesNoEmptyFolder) {
  const std::string log = file("log.txt");
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string cmd =
        std::string("exec ") + WT_BINARY +
        " render --scene atrium --mode reference --size 320x240 --out " +
        file("new/deeper/%04d.png") + " --progress lines 2> " + log;
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ASSERT_GT(pid, 0);
  // Signal once the set-up has begun (the BVH of the atrium takes seconds here).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (;;) {
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)),
                           std::istreambuf_iterator<char>());
    if (text.find("building the BVH") != std::string::npos ||
        std::chrono::steady_clock::now() > deadline)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(fs::exists(dir_ / "new" / "deeper"))
      << "the folder is made before the set-up";
  ::kill(pid, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(pid, SIGINT);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
  EXPECT_FALSE(fs::exists(dir_ / "new")) << "the aborted run's empty folders are gone";
}

TEST_F(UnattendedCli, AFailedRunLeavesNoEmptyFolder) {
  const ProcessResult missing =
      run_process({WT_BINARY, "render", "--scene", file("nope.obj"), "--out",
                   file("new/deeper/%04d.png")});
  EXPECT_TRUE(missing.exited(1)) << missing.describe();
  EXPECT_FALSE(fs::exists(dir_ / "new")) << "the folders it made for the frames are gone";
  const ProcessResult range =
      render({"--frames", "5-900", "--out", file("other/%04d.png")});
  EXPECT_FALSE(range.exited(0));
  EXPECT_FALSE(fs::exists(dir_ / "other"));
}

// The encoder's container is checked before any work (ffmpeg used to fail at its first
// frame, after the BVH), and an odd size for 4:2:0 video is padded with a message.
TEST_F(UnattendedCli, TheEncodersContainerAndSizeAreCheckedBeforeAnyWork) {
  for (const char* name : {"x.webm", "x.gif", "x"}) {
    const ProcessResult r = render({"--frames", "0-2", "--encode", file(name)});
    EXPECT_TRUE(r.exited(2)) << name << r.describe();
    EXPECT_NE(r.err.find("H.264 is written into .mp4"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("BVH"), std::string::npos) << "refused before the set-up";
    EXPECT_FALSE(fs::exists(file(name)));
  }
  const ProcessResult odd =
      run_process({WT_BINARY, "render", "--scene", "cornell", "--size", "49x37",
                   "--frames", "0-2", "--mode", "trace", "--encode", file("odd.mp4")});
  ASSERT_TRUE(odd.exited(0)) << odd.describe();
  EXPECT_NE(odd.err.find("49x37 is padded with black to 50x38"), std::string::npos)
      << odd.err;
  EXPECT_TRUE(fs::exists(file("odd.mp4")));
}

TEST_F(UnattendedCli, VersionNamesTheProgramAndItsCommit) {
  const ProcessResult r = run_process({WT_BINARY, "--version"});
  ASSERT_TRUE(r.exited(0)) << r.describe();
  EXPECT_EQ(r.out.rfind("walkthrough 0.1 (git ", 0), 0u) << r.out;
}

}  // namespace
}  // namespace wt
