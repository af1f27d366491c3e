// `walkthrough sheet`: the picture a user opens after an unattended render. It reads a
// folder (or a pattern), shows every Nth frame with its kind from the frame's own
// metadata, marks the missing ones, and refuses what it cannot read with the README's
// statuses.
#include <gtest/gtest.h>

#include <filesystem>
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

class SheetCli : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    const ProcessResult r = run_process(
        {WT_BINARY, "render", "--scene", "cornell", "--size", "64x48", "--frames", "0-11",
         "--key-every", "5", "-o", file("o/%04d.png"), "-q"});
    ASSERT_TRUE(r.exited(0)) << r.describe();
  }
  ProcessResult sheet(const std::vector<std::string>& args) const {
    std::vector<std::string> argv{WT_BINARY, "sheet"};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_process(argv);
  }
};

TEST_F(SheetCli, ShowsEveryNthFrameAndSaysWhichAreMissing) {
  fs::remove(file("o/0006.png"));
  const ProcessResult r = sheet({file("o"), "-o", file("sheet.png"), "--every", "2",
                                 "--columns", "3", "--width", "32"});
  ASSERT_TRUE(r.exited(0)) << r.describe();
  // 0, 2, ..., 10 (6 shown, 6 a placeholder) of the 11 files on disk.
  EXPECT_NE(r.err.find("6 of 11 frames (every 2)"), std::string::npos) << r.err;
  const Plane<V3f> p = read_png(file("sheet.png"));
  EXPECT_GE(p.width(), 3 * 32) << "three thumbnails of 32 pixels a row";
  EXPECT_GE(p.height(), 2 * 24) << "two rows of 24-pixel thumbnails";
  // A pattern names the same frames; the sheet is not counted as a frame of the folder.
  const ProcessResult again =
      sheet({file("o/%04d.png"), "-o", file("o/sheet.png"), "--every", "2"});
  ASSERT_TRUE(again.exited(0)) << again.describe();
  EXPECT_NE(again.err.find("6 of 11 frames"), std::string::npos) << again.err;
  const ProcessResult folder = sheet({file("o"), "-o", file("o/sheet2.png")});
  ASSERT_TRUE(folder.exited(0)) << folder.describe();
  EXPECT_NE(folder.err.find("of 11 frames"), std::string::npos) << folder.err;
}

TEST_F(SheetCli, RefusesWhatItCannotRead) {
  const ProcessResult jpg = sheet({file("o"), "-o", file("sheet.jpg")});
  EXPECT_TRUE(jpg.exited(2)) << jpg.describe();
  fs::create_directories(dir_ / "empty");
  const ProcessResult empty = sheet({file("empty"), "-o", file("sheet.png")});
  EXPECT_TRUE(empty.exited(1)) << empty.describe();
  EXPECT_NE(empty.err.find("no frames"), std::string::npos) << empty.err;
  const ProcessResult missing = sheet({file("nope"), "-o", file("sheet.png")});
  EXPECT_TRUE(missing.exited(1)) << missing.describe();
  EXPECT_NE(missing.err.find("walkthrough: error: sheet: "), std::string::npos)
      << missing.err;
  EXPECT_FALSE(fs::exists(file("sheet.png")));
  const ProcessResult no_out = sheet({file("o")});
  EXPECT_TRUE(no_out.exited(2)) << no_out.describe();
}

}  // namespace
}  // namespace wt
