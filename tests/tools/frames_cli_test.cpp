// --frames as render managers write it (steps and lists), short options, '#' in folder
// names, and each frame's own metadata (kind and traced share) for the contact sheet.
// The truth for a selection is the whole run: a frame rendered as part of a list or a
// step is the same file, byte for byte, as the same frame of a run over the whole range.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "io/png_io.hpp"
#include "tests/run_process.hpp"
#include "tests/temp_dir.hpp"

namespace wt {
namespace {

namespace fs = std::filesystem;
using testing::ProcessResult;
using testing::run_process;

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)),
                     std::istreambuf_iterator<char>());
}

class FramesCli : public testing::TempDirTest {
 protected:
  ProcessResult render(const std::vector<std::string>& args) const {
    std::vector<std::string> argv{WT_BINARY, "render", "--scene",
                                  "atrium",  "--size", "64x48"};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_process(argv, testing::with_timeout(300));
  }
  std::string frame(const std::string& folder, int i, const char* ext = "png") const {
    char name[32];
    std::snprintf(name, sizeof(name), "/%04d.%s", i, ext);
    return file(folder + name);
  }
};

// A hybrid selection: the keyframes it needs are traced, the segments planned as in the
// whole run, and only the frames listed are written. EXR, so that the flow channels (to
// the neighbouring frames) are compared too: a frame rendered without its neighbours
// would differ there.
TEST_F(FramesCli, AStepAndAListGiveTheWholeRunsFramesByteForByte) {
  ASSERT_TRUE(
      render({"--frames", "0-40", "-o", file("whole#1/%04d.exr"), "-q"}).exited(0));
  const ProcessResult r =
      render({"-f", "0-40x10,13,14", "-o", file("sel/%04d.exr"), "-j", "2"});
  ASSERT_TRUE(r.exited(0)) << r.describe();
  const std::vector<int> listed{0, 10, 13, 14, 20, 30, 40};
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "sel")) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, static_cast<int>(listed.size()))
      << "only the listed frames are written";
  for (const int i : listed) {
    ASSERT_TRUE(fs::exists(frame("sel", i, "exr"))) << i;
    EXPECT_TRUE(bytes_of(frame("sel", i, "exr")) == bytes_of(frame("whole#1", i, "exr")))
        << "frame " << i << " differs from the whole run's";
  }
  // The gaps are not rendered: each listed frame and its one neighbour on each side (the
  // flow and the antialiasing need them): 0-1, 9-11, 12-15, 19-21, 29-31, 39-41.
  EXPECT_NE(r.err.find("range 0-40: 18 frames rendered for 7 of the range"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("frames 0-40x10,13,14 of 200"), std::string::npos) << r.err;
}

// --resume over a step keeps the frames of the step and renders only the missing one
// (PNG: without its neighbours), not the frames between the step's.
TEST_F(FramesCli, ResumingAStepRendersOnlyItsMissingFrames) {
  ASSERT_TRUE(render({"-f", "0-20x5", "-o", file("o/%04d.png"), "-q"}).exited(0));
  const std::string before = bytes_of(frame("o", 10));
  fs::remove(frame("o", 10));
  const ProcessResult r = render({"-f", "0-20x5", "-o", file("o/%04d.png"), "--resume"});
  ASSERT_TRUE(r.exited(0)) << r.describe();
  EXPECT_NE(
      r.err.find("--resume: 4 frames kept, 1 frame missing; rendering 1, from frame 10"),
      std::string::npos)
      << r.err;
  // PNG frames need no neighbour (the coverage antialiasing resolves each on its own):
  // only frame 10 is rendered.
  EXPECT_NE(r.err.find("range 0-20: 1 frames rendered for 1 of the range"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(bytes_of(frame("o", 10)) == before)
      << "the resumed frame is the first run's";
}

TEST_F(FramesCli, EveryFrameSaysWhatMadeIt) {
  ASSERT_TRUE(render({"-f", "0-2", "-o", file("o/%04d.png"), "-q"}).exited(0));
  const auto key = read_png_text(frame("o", 0));
  const auto derived = read_png_text(frame("o", 1));
  EXPECT_EQ(key.at("walkthrough:kind"), "key");
  EXPECT_EQ(key.at("walkthrough:traced"), "1.0000");  // a keyframe is traced whole
  EXPECT_EQ(derived.at("walkthrough:kind"), "derived");
  const double share = std::stod(derived.at("walkthrough:traced"));
  EXPECT_GE(share, 0.0);
  EXPECT_LT(share, 1.0) << "a derived frame is mostly warped";
}

TEST_F(FramesCli, MalformedSelectionsAreStatusTwoAndFramesPastTheEndOne) {
  for (const char* bad : {"0-10x0", "1,,2", "5-2", "a", "0-9x"}) {
    const ProcessResult r = render({"-f", bad, "-o", file("o/%04d.png")});
    EXPECT_TRUE(r.exited(2)) << bad << r.describe();
    EXPECT_NE(r.err.find("walkthrough: error: --frames"), std::string::npos) << r.err;
  }
  const ProcessResult past = render({"-f", "0-10,250", "-o", file("o/%04d.png")});
  EXPECT_TRUE(past.exited(1)) << past.describe();
  EXPECT_NE(past.err.find("the walkthrough has frames 0-199"), std::string::npos)
      << past.err;
  EXPECT_FALSE(fs::exists(dir_ / "o")) << "refused before any frame, no folder left";
}

TEST_F(FramesCli, AFrameNumberOnlyInTheFolderIsRefused) {
  const ProcessResult r = render({"-f", "0", "-o", file("take#2/frame.png")});
  EXPECT_TRUE(r.exited(2)) << r.describe();
  EXPECT_NE(r.err.find("needs a frame number"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace wt
