// --resume as a render manager uses it: every frame carries the fingerprint of the run
// that made it (EXR header, PNG text chunk, stats line), a resume keeps only the frames of
// the same run and says why it renders the others, appends to the stats, refuses a
// video output it could not complete, and leaves a finished range before any set-up.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/exr_io.hpp"
#include "io/png_io.hpp"
#include "tests/run_process.hpp"
#include "tests/temp_dir.hpp"

namespace wt {
namespace {

namespace fs = std::filesystem;
using testing::ProcessResult;
using testing::run_process;

class ResumeCli : public testing::TempDirTest {
 protected:
  ProcessResult render(const std::vector<std::string>& args) const {
    std::vector<std::string> argv{WT_BINARY, "render", "--scene", "cornell"};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_process(argv);
  }
  std::string frame(int i, const char* ext = "png") const {
    char name[32];
    std::snprintf(name, sizeof(name), "o/%04d.%s", i, ext);
    return file(name);
  }
  std::string pattern(const char* ext = "png") const {
    return file(std::string("o/%04d.") + ext);
  }
  std::vector<nlohmann::json> stats_lines(const std::string& path) const {
    std::vector<nlohmann::json> lines;
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
    return lines;
  }
};

TEST_F(ResumeCli, KeepsOnlyTheFramesOfTheSameRunAndSaysWhyItRendersTheOthers) {
  ASSERT_TRUE(render({"--size", "64x48", "--frames", "0-4", "--out", pattern(), "--quiet"})
                  .exited(0));
  const ProcessResult r = render(
      {"--size", "80x60", "--frames", "0-9", "--out", pattern(), "--resume", "--mode", "trace"});
  ASSERT_TRUE(r.exited(0)) << r.describe();
  // Every frame is of the second run: none of the first run's 64x48 frames is kept.
  for (int i = 0; i <= 9; ++i) {
    const Plane<V3f> p = read_png(frame(i));
    EXPECT_EQ(p.width(), 80) << i;
    EXPECT_EQ(p.height(), 60) << i;
  }
  EXPECT_NE(r.err.find("0 frames kept, 5 frames missing, 5 made by another run"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("size: 64x48 -> 80x60"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mode: hybrid -> trace"), std::string::npos) << r.err;
}

TEST_F(ResumeCli, KeepsItsOwnFramesAppendsToTheStatsAndMarksEveryFrame) {
  const std::vector<std::string> run = {"--size", "48x36", "--frames", "0-5", "--mode",
                                        "fixed", "--key-every", "3", "--out",
                                        pattern("exr"), "--stats", file("s.jsonl"), "--quiet"};
  ASSERT_TRUE(render(run).exited(0));
  ASSERT_EQ(stats_lines(file("s.jsonl")).size(), 6u);
  fs::remove(frame(4, "exr"));
  fs::remove(frame(5, "exr"));
  const auto kept = fs::last_write_time(frame(2, "exr"));
  std::vector<std::string> resume = run;
  resume.push_back("--resume");
  ASSERT_TRUE(render(resume).exited(0));
  EXPECT_EQ(fs::last_write_time(frame(2, "exr")), kept);
  const std::vector<nlohmann::json> lines = stats_lines(file("s.jsonl"));
  ASSERT_EQ(lines.size(), 8u) << "the resumed run's two frames are added to the six";
  EXPECT_EQ(lines[6]["frame"], 4);
  EXPECT_EQ(lines[7]["frame"], 5);
  // The same fingerprint in every stats line and in every frame's header.
  const std::string fp = lines[0]["fingerprint"];
  EXPECT_EQ(fp.size(), 16u);
  for (const nlohmann::json& line : lines) EXPECT_EQ(line["fingerprint"], fp);
  for (int i = 0; i <= 5; ++i) {
    const ExrImage img = read_exr(frame(i, "exr"));
    EXPECT_EQ(img.text.at("walkthrough:fingerprint"), fp) << i;
    EXPECT_NE(img.text.at("walkthrough:run").find("size=48x36"), std::string::npos);
  }
}

TEST_F(ResumeCli, AFinishedRangeEndsBeforeAnySetUp) {
  const std::vector<std::string> run = {"--size", "48x36", "--frames", "0-3", "--out",
                                        pattern()};
  ASSERT_TRUE(render(run).exited(0));
  std::vector<std::string> resume = run;
  resume.push_back("--resume");
  const ProcessResult r = render(resume);
  ASSERT_TRUE(r.exited(0)) << r.describe();
  EXPECT_NE(r.err.find("all 4 frames of 0-3 are complete"), std::string::npos) << r.err;
  // No set-up report: the BVH and the lighting were not built.
  EXPECT_EQ(r.err.find("BVH"), std::string::npos) << r.err;
}

TEST_F(ResumeCli, AFrameWithoutAFingerprintIsRenderedAgain) {
  ASSERT_TRUE(render({"--size", "48x36", "--frames", "0-2", "--out", pattern(), "--quiet"})
                  .exited(0));
  write_png(frame(1), Plane<V3f>(48, 36, V3f(1, 0, 0)));  // another program's file
  const ProcessResult r =
      render({"--size", "48x36", "--frames", "0-2", "--out", pattern(), "--resume"});
  ASSERT_TRUE(r.exited(0)) << r.describe();
  EXPECT_NE(r.err.find("1 without a fingerprint"), std::string::npos) << r.err;
  EXPECT_EQ(read_png_text(frame(1)).count("walkthrough:fingerprint"), 1u);
}

TEST_F(ResumeCli, RefusesAVideoOutputItCouldOnlyPartlyFill) {
  for (const std::vector<std::string>& video :
       {std::vector<std::string>{"--pipe", "y4m"},
        std::vector<std::string>{"--encode", file("x.mp4")}}) {
    std::vector<std::string> args = {"--size", "48x36", "--frames", "0-2", "--resume"};
    args.insert(args.end(), video.begin(), video.end());
    const ProcessResult r = render(args);
    EXPECT_TRUE(r.exited(2)) << r.describe();
    EXPECT_NE(r.err.find("--resume with --pipe or --encode"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
}

TEST_F(ResumeCli, OverwritesBySayingSoOrRefusesWithNoOverwrite) {
  const std::vector<std::string> run = {"--size", "48x36", "--frames", "0-2", "--out",
                                        pattern()};
  ASSERT_TRUE(render(run).exited(0));
  const auto before = fs::last_write_time(frame(0));
  std::vector<std::string> refuse = run;
  refuse.push_back("--no-overwrite");
  const ProcessResult no = render(refuse);
  EXPECT_TRUE(no.exited(2)) << no.describe();
  EXPECT_NE(no.err.find("--no-overwrite: 3 frames of the range exist already"),
            std::string::npos)
      << no.err;
  EXPECT_EQ(fs::last_write_time(frame(0)), before);
  const ProcessResult yes = render(run);
  EXPECT_TRUE(yes.exited(0)) << yes.describe();
  EXPECT_NE(yes.err.find("overwriting 3 frames of 0-2"), std::string::npos) << yes.err;
}

}  // namespace
}  // namespace wt
