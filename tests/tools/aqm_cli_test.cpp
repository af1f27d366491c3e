// walkthrough aqm as users run it: figures as JSON, maps on disk, refused inputs.
#include "engine/frame/frame.hpp"
#include "io/exr_io.hpp"
#include "io/png_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace wt {
namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int status = -1;
  std::string out, err;
};

CommandResult run(const std::string& args, const fs::path& dir) {
  CommandResult r;
  const std::string err_file = (dir / "stderr.txt").string();
  const std::string cmd = std::string(WT_BINARY) + " " + args + " 2>" + err_file;
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (p && std::fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int st = p ? ::pclose(p) : -1;
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (FILE* e = std::fopen(err_file.c_str(), "r")) {
    while (std::fgets(buf.data(), buf.size(), e)) r.err += buf.data();
    std::fclose(e);
  }
  fs::remove(err_file);
  return r;
}

class AqmCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wt_aqm_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A grating and the same grating with a bright square added.
    Frame a(0, Camera::look_at({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 60, 64, 48));
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x)
        a.color(x, y) = V3f(0.3f + 0.1f * std::sin(0.5f * static_cast<float>(x)));
    Frame b = a;
    for (int y = 20; y < 28; ++y)
      for (int x = 28; x < 36; ++x) b.color(x, y) = V3f(0.9f);
    write_exr(path("a.exr"), a);
    write_exr(path("b.exr"), b);
    write_png(path("a.png"), a.color);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(AqmCli, JsonHasTheFiguresAndIdenticalFramesGiveZero) {
  CommandResult r = run("aqm " + path("a.exr") + " " + path("b.exr") + " --json", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"max_probability", "mean_probability", "share_above_75", "share_above_9375"})
    ASSERT_TRUE(j.contains(key)) << key;
  EXPECT_GT(j["max_probability"].get<double>(), 0.9) << "a bright square is visible";
  EXPECT_GT(j["share_above_75"].get<double>(), 0.0);
  EXPECT_EQ(j["viewing"]["ppd"].get<double>(), 30.0);
  r = run("aqm " + path("a.exr") + " " + path("a.exr") + " --json", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["max_probability"].get<double>(), 0.0);
}

TEST_F(AqmCli, WritesAFloatMapAndAHeatMap) {
  ASSERT_EQ(run("aqm " + path("a.exr") + " " + path("b.exr") + " --velocity 2,0 --out " +
                    path("map.exr"),
                dir_)
                .status,
            0);
  const ExrImage map = read_exr(path("map.exr"));
  ASSERT_TRUE(map.channels.count("P"));
  EXPECT_GT(map.channels.at("P")(32, 24), 0.9f);
  ASSERT_EQ(
      run("aqm " + path("a.exr") + " " + path("b.exr") + " --out " + path("heat.png"),
          dir_)
          .status,
      0);
  // The map, then a legend: an 18-row strip at this width with a colour bar (P = 0 black
  // at the left, P = 1 red at the right) and white ticks at 0, 0.5, 0.75, 0.95 and 1.
  const Plane<V3f> heat = read_png(path("heat.png"));
  EXPECT_EQ(heat.width(), 64);
  ASSERT_EQ(heat.height(), 48 + 18);
  const int bar = 48 + 2 + 3, tick = 48 + 2 + 6;
  EXPECT_LT(heat(1, bar).x + heat(1, bar).y + heat(1, bar).z, 0.05f);  // P = 1/63
  EXPECT_GT(heat(62, bar).x, 0.9f);                                     // P = 62/63
  EXPECT_LT(heat(62, bar).y, 0.2f);
  EXPECT_LT(heat(62, bar).z, 0.05f);
  for (double p : {0.0, 0.5, 0.75, 0.95, 1.0}) {
    const int x = static_cast<int>(p * 63 + 0.5);
    EXPECT_EQ(heat(x, tick), V3f(1, 1, 1)) << p;
  }
  EXPECT_EQ(heat(40, tick), V3f(0, 0, 0));  // no tick between 0.5 and 0.75
}

TEST_F(AqmCli, RefusesMismatchedMissingCorruptAndNonFiniteInputs) {
  Frame small(0, Camera::look_at({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 60, 32, 48));
  write_exr(path("small.exr"), small);
  Frame nan(0, Camera::look_at({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 60, 64, 48));
  nan.color(3, 4) = V3f(std::numeric_limits<float>::quiet_NaN());
  ExrWriteOptions fo;
  fo.float_color = true;
  write_exr(path("nan.exr"), nan, fo);
  {
    std::FILE* f = std::fopen(path("junk.exr").c_str(), "w");
    std::fputs("junk", f);
    std::fclose(f);
  }
  // 1: a refused file; 2: an option wrong by itself (the README's table of statuses).
  const struct {
    std::string args, message;
    int status;
  } cases[] = {
      {"aqm " + path("a.exr") + " " + path("small.exr"), "32x48", 1},
      {"aqm " + path("a.exr") + " " + path("none.exr"), "none.exr", 1},
      {"aqm " + path("a.exr") + " " + path("junk.exr"), "junk.exr", 1},
      {"aqm " + path("a.exr") + " " + path("nan.exr"), "finite", 1},
      {"aqm " + path("a.exr") + " " + path("b.exr") + " --velocity fast", "--velocity", 2},
      {"aqm " + path("a.exr") + " " + path("b.exr") + " --velocity 1,2,3", "--velocity", 2},
      {"aqm " + path("a.exr") + " " + path("b.exr") + " --tracking sometimes", "pursuit", 2},
      {"aqm " + path("a.exr") + " " + path("b.exr") + " --ppd 0", "ppd", 2},
      {"aqm " + path("a.exr") + " " + path("b.exr") + " --black-level 200", "black", 2},
      {"aqm " + path("a.exr") + " " + path("b.exr") + " --flow " + path("a.exr"),
       "no channel", 1},
      {"aqm " + path("a.exr") + " " + path("b.exr") + " --out " + path("map.tif"), "--out",
       2},
      {"aqm " + path("a.exr"), "TEST", 2},
  };
  for (const auto& c : cases) {
    const CommandResult r = run(c.args, dir_);
    EXPECT_EQ(r.status, c.status) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("walkthrough: error: ", 0), 0u) << c.args << "\n" << r.err;
  }
}

TEST_F(AqmCli, PngInputsAreDecodedFromSrgb) {
  // The PNG holds the sRGB encoding of a.exr; decoded to linear it is a's image to within
  // 8-bit quantisation, which the metric does not see.
  const CommandResult r =
      run("aqm " + path("a.exr") + " " + path("a.png") + " --json", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_LT(nlohmann::json::parse(r.out)["share_above_75"].get<double>(), 0.01);
}

}  // namespace
}  // namespace wt
