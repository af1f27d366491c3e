// The walkthrough program as users run it: exit status, messages, files on disk.
#include "engine/run/render_run.hpp"
#include "engine/run/run_fingerprint.hpp"
#include "io/exr_io.hpp"
#include "io/png_io.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

namespace wt {
namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int status = -1;
  std::string output;  // stdout and stderr
};

CommandResult run(const std::string& args) {
  CommandResult r;
  const std::string cmd = std::string(WT_BINARY) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (p && std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int st = p ? ::pclose(p) : -1;
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wt_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string out(const std::string& pattern) const { return (dir_ / pattern).string(); }
  fs::path dir_;
};

// The command line's defaults are the engine's (RunOptions{}), so the engine's tests of
// the defaults (HybridAgainstTheReference) test what `walkthrough render` runs. The truth
// is the frame's own record of every option that changes pixels.
TEST_F(RenderCli, TheCommandLinesDefaultsAreTheEngines) {
  const CommandResult r =
      run("render --size 64x48 --frames 0 --quiet --out " + out("d/%04d.png"));
  ASSERT_EQ(r.status, 0) << r.output;
  RunOptions defaults;
  defaults.width = 64;
  defaults.height = 48;
  const double fps = 30;  // the built-in path's rate, the default --fps
  EXPECT_EQ(read_png_text(out("d/0000.png")).at("walkthrough:run"),
            run_fingerprint(defaults, fps).text);
}

// A textured scene rendered with a texture cache far smaller than its texture (the cap is
// a sixteenth of --memory: 16 MiB at 256M, 256 MiB at 4G; the converted texture about
// 32 MiB with its MIP levels) gives the same frames bit for bit, and the set-up report
// names the maps.
TEST_F(RenderCli, ATextureCacheBelowTheTexturesSizeRendersTheSameFrames) {
  ::setenv("WALKTHROUGH_TEXTURE_CACHE", out("cache").c_str(), 1);
  Plane<V3f> noise(2048, 2048);
  std::uint32_t state = 12345;
  for (std::size_t i = 0; i < noise.size(); ++i) {
    state = state * 1664525u + 1013904223u;
    const float g = 0.1f + 0.8f * static_cast<float>(state >> 8) / 16777216.0f;
    noise[i] = V3f(g, 0.5f * g + 0.2f, 0.6f);
  }
  write_png(out("noise.png"), noise);
  {
    std::ofstream mtl(out("room.mtl"));
    mtl << "newmtl wall\nKd 0.8 0.8 0.8\nmap_Kd noise.png\n";
    std::ofstream obj(out("room.obj"));
    obj << "mtllib room.mtl\n"
           "v 0 0 0\nv 4 0 0\nv 4 0 4\nv 0 0 4\nv 0 3 0\nv 4 3 0\nv 4 3 4\nv 0 3 4\n"
           "vt 0 0\nvt 3 0\nvt 3 3\nvt 0 3\n"
           "g room\nusemtl wall\n"
           "f 1/1 2/2 3/3 4/4\nf 5/1 8/2 7/3 6/4\nf 1/1 5/2 6/3 2/4\nf 2/1 6/2 7/3 3/4\n"
           "f 3/1 7/2 8/3 4/4\nf 4/1 8/2 5/3 1/4\n";
  }
  const std::string common =
      "render --scene " + out("room.obj") + " --size 96x72 --frames 0-5 --out ";
  const CommandResult small = run(common + out("small/%04d.exr") + " --memory 256M");
  ASSERT_EQ(small.status, 0) << small.output;
  EXPECT_NE(small.output.find("textures: 1 of 1 map_Kd images read"), std::string::npos)
      << small.output;
  EXPECT_NE(small.output.find("tile cache 16.0 MiB"), std::string::npos) << small.output;
  const auto converted = small.output.find(" MiB of texels");
  ASSERT_NE(converted, std::string::npos) << small.output;
  EXPECT_GT(std::stod(small.output.substr(small.output.rfind(", ", converted) + 2)), 24.0)
      << small.output;
  const CommandResult large = run(common + out("large/%04d.exr") + " --memory 4G");
  ASSERT_EQ(large.status, 0) << large.output;
  EXPECT_NE(large.output.find("tile cache 256.0 MiB"), std::string::npos) << large.output;
  for (int f = 0; f <= 5; ++f) {
    char name[16];
    std::snprintf(name, sizeof name, "%04d.exr", f);
    const ExrImage a = read_exr(out("small/") + name), b = read_exr(out("large/") + name);
    ASSERT_EQ(a.color.size(), b.color.size());
    EXPECT_EQ(std::memcmp(a.color.data(), b.color.data(), a.color.bytes()), 0)
        << "frame " << f;
  }
  ::unsetenv("WALKTHROUGH_TEXTURE_CACHE");
}

// A room whose only light is a dim lamp (Ke 0.3 on 0.25 m^2, as the lava of the
// downloaded voxel scene): auto adds the default ceiling lights and says so; --light
// scene keeps it as the file says, near black. The truth: the frames' mean brightness.
// The scene's indirect light kept between runs: the second run (and one that names the
// folder by $WALKTHROUGH_LIGHT_CACHE) loads it, says so, and writes the same files byte
// for byte (the folder is not one of the options that make the pixels); without the
// option the report says nothing of a cache.
TEST_F(RenderCli, AKeptLightCacheGivesTheSameFrames) {
  ::unsetenv("WALKTHROUGH_LIGHT_CACHE");  // the caller's own cache is not this test's
  const std::string common = "render --scene cornell --size 32x24 --frames 0-3 --out ";
  const CommandResult plain = run(common + out("plain/%04d.png"));
  ASSERT_EQ(plain.status, 0) << plain.output;
  EXPECT_EQ(plain.output.find("light cache"), std::string::npos) << plain.output;
  const std::string cache = " --light-cache " + out("cache");
  const CommandResult first = run(common + out("first/%04d.png") + cache);
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_NE(
      first.output.find("light cache: computed, kept in " + out("cache") + "/light-"),
      std::string::npos)
      << first.output;
  const CommandResult second = run(common + out("second/%04d.png") + cache);
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_NE(second.output.find("light cache: loaded from " + out("cache") + "/light-"),
            std::string::npos)
      << second.output;
  ::setenv("WALKTHROUGH_LIGHT_CACHE", out("cache").c_str(), 1);
  const CommandResult by_env = run(common + out("env/%04d.png"));
  ::unsetenv("WALKTHROUGH_LIGHT_CACHE");
  ASSERT_EQ(by_env.status, 0) << by_env.output;
  EXPECT_NE(by_env.output.find("light cache: loaded from"), std::string::npos)
      << by_env.output;
  auto bytes = [&](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (int f = 0; f <= 3; ++f) {
    char name[16];
    std::snprintf(name, sizeof name, "/%04d.png", f);
    const std::string want = bytes(out("plain") + name);
    ASSERT_FALSE(want.empty());
    EXPECT_EQ(bytes(out("first") + name), want) << f;
    EXPECT_EQ(bytes(out("second") + name), want) << f;
    EXPECT_EQ(bytes(out("env") + name), want) << f;
  }
}

TEST_F(RenderCli, ADimSceneGetsTheDefaultLightAndSaysSo) {
  {
    std::ofstream mtl(out("room.mtl"));
    mtl << "newmtl wall\nKd 0.6 0.6 0.6\nnewmtl lamp\nKe 0.3 0.3 0.3\nKd 0.5 0.5 0.5\n";
    std::ofstream obj(out("room.obj"));
    obj << "mtllib room.mtl\n"
           "v 0 0 0\nv 4 0 0\nv 4 0 4\nv 0 0 4\nv 0 3 0\nv 4 3 0\nv 4 3 4\nv 0 3 4\n"
           "v 1.75 2.9 1.75\nv 2.25 2.9 1.75\nv 2.25 2.9 2.25\nv 1.75 2.9 2.25\n"
           "g room\nusemtl wall\n"
           "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n"
           "g lamp\nusemtl lamp\nf 9 10 11 12\n";
  }
  const auto mean_of = [](const Plane<V3f>& p) {
    double sum = 0;
    for (std::size_t i = 0; i < p.size(); ++i) sum += luminance(p[i]);
    return sum / static_cast<double>(p.size());
  };
  const CommandResult lit =
      run("render --scene " + out("room.obj") + " --mode trace --size 48x36 --frames 0 " +
          "--out " + out("lit/%04d.png"));
  ASSERT_EQ(lit.status, 0) << lit.output;
  EXPECT_NE(lit.output.find("light: the scene's own light is dim"), std::string::npos)
      << lit.output;
  const CommandResult own =
      run("render --scene " + out("room.obj") + " --mode trace --size 48x36 --frames 0 " +
          "--light scene --quiet --out " + out("own/%04d.png"));
  ASSERT_EQ(own.status, 0) << own.output;
  const double lit_mean = mean_of(read_png(out("lit/0000.png")));
  const double own_mean = mean_of(read_png(out("own/0000.png")));
  EXPECT_GT(lit_mean, 0.1) << "the default lights show the room";
  EXPECT_LT(own_mean, 0.02) << "the file's own light leaves it near black";
  EXPECT_GT(lit_mean, 10 * own_mean);
}

// `walkthrough path` writes the path a render would use, as a file render reads back to
// the same frames.
TEST_F(RenderCli, ThePathCommandWritesTheFileARenderUses) {
  const CommandResult p = run("path --scene cornell -o " + out("p.json"));
  ASSERT_EQ(p.status, 0) << p.output;
  EXPECT_NE(p.output.find("the scene's own path"), std::string::npos) << p.output;
  const std::string common =
      "render --scene cornell --mode trace --size 32x24 --frames 7 "
      "--quiet ";
  ASSERT_EQ(run(common + "--out " + out("own/%04d.exr")).status, 0);
  ASSERT_EQ(
      run(common + "--path " + out("p.json") + " --out " + out("file/%04d.exr")).status,
      0);
  const ExrImage a = read_exr(out("own/0007.exr")), b = read_exr(out("file/0007.exr"));
  ASSERT_TRUE(a.camera && b.camera);
  EXPECT_EQ(a.camera->eye, b.camera->eye);
  EXPECT_EQ(run("path --scene cornell").status, 2) << "-o is required";
}

TEST_F(RenderCli, RendersExrFramesWithDepthAndIds) {
  const CommandResult r =
      run("render --scene cornell --frames 3-4 --size 33x17 --quiet --out " +
          out("f_%04d.exr"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(out("f_0002.exr")));
  for (const char* name : {"f_0003.exr", "f_0004.exr"}) {
    const ExrImage img = read_exr(out(name));
    EXPECT_EQ(img.color.width(), 33);
    EXPECT_EQ(img.color.height(), 17);
    ASSERT_TRUE(img.depth && img.id && img.camera);
    EXPECT_GT((*img.id)(16, 8), 0u);
  }
}

TEST_F(RenderCli, Renders16BitPngAndPerFrameStats) {
  const CommandResult r =
      run("render --scene cornell --mode trace --frames 0-1 --size 16x12 --png16 --quiet "
          "--stats " +
          out("s.jsonl") + " --out " + out("####.png"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_png(out("0001.png")).width(), 16);
  std::FILE* f = std::fopen(out("s.jsonl").c_str(), "r");
  ASSERT_TRUE(f);
  int lines = 0;
  char line[4096];
  while (std::fgets(line, sizeof line, f)) {
    ++lines;
    EXPECT_NE(std::string(line).find("\"kind\":\"key\""), std::string::npos) << line;
    EXPECT_NE(std::string(line).find("\"traced_share\":1.0"), std::string::npos) << line;
  }
  std::fclose(f);
  EXPECT_EQ(lines, 2);
}

TEST_F(RenderCli, ARangeGivesTheSameFramesAndFlowAsTheWholeRun) {
  for (const char* mode : {"trace", "fixed"}) {
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "whole");
    fs::create_directories(dir_ / "part");
    const std::string common =
        std::string(" --scene cornell --size 40x30 --quiet --key-every 4 --mode ") + mode;
    ASSERT_EQ(
        run("render --frames 0-9" + common + " --out " + out("whole/%04d.exr")).status,
        0);
    ASSERT_EQ(
        run("render --frames 5-6" + common + " --out " + out("part/%04d.exr")).status, 0);
    for (const char* name : {"0005.exr", "0006.exr"}) {
      const ExrImage a = read_exr(out(std::string("whole/") + name)),
                     b = read_exr(out(std::string("part/") + name));
      ASSERT_EQ(a.channels.size(), 6u) << "forward/backward u, v, valid";
      for (const auto& [channel, plane] : a.channels)
        for (std::size_t i = 0; i < plane.size(); ++i)
          ASSERT_EQ(plane[i], b.channels.at(channel)[i])
              << mode << " " << name << " " << channel;
      for (std::size_t i = 0; i < a.color.size(); ++i)
        ASSERT_EQ(a.color[i], b.color[i]) << mode << " " << name;
    }
    // The flow is valid somewhere (the camera moves within the box) and only where it may
    // be.
    const ExrImage first = read_exr(out("whole/0000.exr"));
    float backward_valid = 0, forward_valid = 0;
    for (std::size_t i = 0; i < first.color.size(); ++i) {
      backward_valid += first.channels.at("backward.valid")[i];
      forward_valid += first.channels.at("forward.valid")[i];
    }
    EXPECT_EQ(backward_valid, 0.0f) << "frame 0 has no previous frame";
    EXPECT_GT(forward_valid, 0.5f * static_cast<float>(first.color.size()));
  }
}

// --exr-channels color writes R, G, B only, the same colour as a run with every channel
// (the flow it skips only feeds the flow channels), and --resume tells the two apart.
TEST_F(RenderCli, ColourOnlyExrHasTheFullRunsColourAndNothingElse) {
  fs::create_directories(dir_ / "all");
  fs::create_directories(dir_ / "color");
  const std::string common = " --scene cornell --size 40x30 --quiet --frames 3-5";
  ASSERT_EQ(run("render" + common + " --out " + out("all/%04d.exr")).status, 0);
  ASSERT_EQ(
      run("render" + common + " --exr-channels color --out " + out("color/%04d.exr"))
          .status,
      0);
  for (const char* name : {"0003.exr", "0004.exr", "0005.exr"}) {
    const ExrImage a = read_exr(out(std::string("all/") + name)),
                   c = read_exr(out(std::string("color/") + name));
    EXPECT_TRUE(a.depth && a.id);
    EXPECT_EQ(a.channels.size(), 6u);
    EXPECT_FALSE(c.depth) << name;
    EXPECT_FALSE(c.id) << name;
    EXPECT_TRUE(c.channels.empty()) << name;
    EXPECT_TRUE(c.camera) << name << ": the camera stays in the header";
    ASSERT_EQ(a.color.size(), c.color.size());
    for (std::size_t i = 0; i < a.color.size(); ++i)
      ASSERT_EQ(a.color[i], c.color[i]) << name << " pixel " << i;
  }
  // The frames on disk are colour-only: a --resume with every channel renders them again.
  const CommandResult r =
      run("render" + common + " --resume --out " + out("color/%04d.exr"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(read_exr(out("color/0004.exr")).depth) << r.output;
  EXPECT_EQ(run("render" + common + " --exr-channels rgb --out " + out("color/%04d.exr"))
                .status,
            2)
      << "an unknown value is a usage error";
}

// A run cut short leaves the frames before a gap (the real signal is the next test's):
// --resume renders the rest, keeps what is complete, and gives the frames of a run that
// was never cut, in fixed mode and in the hybrid (whose keyframes and segment recursion
// restart at the gap).
TEST_F(RenderCli, ResumeAfterAGapGivesTheFramesOfAnUninterruptedRun) {
  for (const char* mode : {"fixed --key-every 6", "hybrid --key-every 8"}) {
    const std::string tag = std::string(mode).substr(0, std::string(mode).find(' '));
    const std::string common = std::string(" --scene cornell --mode ") + mode +
                               " --size 48x36 --quiet --frames 0-19";
    fs::create_directories(dir_ / (tag + "-whole"));
    ASSERT_EQ(run("render" + common + " --out " + out(tag + "-whole/%04d.exr")).status,
              0);
    fs::create_directories(dir_ / (tag + "-cut"));
    ASSERT_EQ(run("render" + common + " --out " + out(tag + "-cut/%04d.exr")).status, 0);
    for (int f = 9; f < 20; ++f)
      fs::remove(dir_ / (tag + "-cut") /
                 (std::string(f < 10 ? "000" : "00") + std::to_string(f) + ".exr"));
    const auto kept = fs::last_write_time(dir_ / (tag + "-cut") / "0004.exr");
    ASSERT_EQ(
        run("render --resume" + common + " --out " + out(tag + "-cut/%04d.exr")).status,
        0);
    EXPECT_EQ(fs::last_write_time(dir_ / (tag + "-cut") / "0004.exr"), kept)
        << tag << ": complete frames are kept";
    for (int f = 0; f < 20; ++f) {
      const std::string name =
          std::string(f < 10 ? "000" : "00") + std::to_string(f) + ".exr";
      const ExrImage a = read_exr(out(tag + "-whole/" + name)),
                     b = read_exr(out(tag + "-cut/" + name));
      for (std::size_t i = 0; i < a.color.size(); ++i)
        ASSERT_EQ(a.color[i], b.color[i]) << tag << " " << name;
      for (const auto& [channel, plane] : a.channels)
        for (std::size_t i = 0; i < plane.size(); ++i)
          ASSERT_EQ(plane[i], b.channels.at(channel)[i])
              << tag << " " << name << " " << channel;
    }
  }
}

TEST_F(RenderCli, ResumeAfterARealSigtermWithTheFilterOnEqualsAnUninterruptedRun) {
  const std::string common =
      " --scene cornell --mode fixed --key-every 10 --size 120x90 --threads 1 --quiet "
      "--frames 0-39";
  fs::create_directories(dir_ / "whole");
  fs::create_directories(dir_ / "cut");
  ASSERT_EQ(run("render" + common + " --out " + out("whole/%04d.exr")).status, 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd = "exec " + std::string(WT_BINARY) + " render" + common +
                            " --out " + out("cut/%04d.exr");
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(dir_ / "cut" / "0003.exr") &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGTERM);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  ASSERT_EQ(WEXITSTATUS(st), 128 + SIGTERM)
      << "the run ended before the signal: make it longer";
  ASSERT_FALSE(fs::exists(dir_ / "cut" / "0039.exr"));
  ASSERT_EQ(run("render --resume" + common + " --out " + out("cut/%04d.exr")).status, 0);
  for (int f = 0; f < 40; ++f) {
    const std::string name =
        std::string(f < 10 ? "000" : "00") + std::to_string(f) + ".exr";
    const ExrImage a = read_exr(out("whole/" + name)), b = read_exr(out("cut/" + name));
    for (std::size_t i = 0; i < a.color.size(); ++i)
      ASSERT_EQ(a.color[i], b.color[i]) << name;
  }
}

TEST_F(RenderCli, HybridWritesItsDecisionsAndDerivesFrames) {
  const CommandResult r =
      run("render --scene cornell --mode hybrid --frames 0-12 --size 48x36 --quiet "
          "--split-share 1 --stats " +
          out("s.jsonl") + " --out " + out("%04d.png"));
  ASSERT_EQ(r.status, 0) << r.output;
  std::FILE* f = std::fopen(out("s.jsonl").c_str(), "r");
  ASSERT_TRUE(f);
  char line[1 << 16];
  int derived = 0, frames = 0;
  bool decisions = false;
  while (std::fgets(line, sizeof line, f)) {
    const std::string l = line;
    ++frames;
    decisions |= l.find("\"decisions\"") != std::string::npos &&
                 l.find("\"share_above_1jnd\"") != std::string::npos;
    if (l.find("\"kind\":\"derived\"") != std::string::npos) {
      ++derived;
      EXPECT_NE(l.find("\"segment\""), std::string::npos) << l;
      EXPECT_EQ(l.find("\"traced_share\":1.0"), std::string::npos)
          << "a derived frame traces only holes: " << l;
    }
  }
  std::fclose(f);
  EXPECT_EQ(frames, 13);
  EXPECT_TRUE(decisions);
  EXPECT_EQ(derived, 12)
      << "--split-share 1 never splits: only frame 0 and 25 are keyframes";
}

// ffmpeg is the real client of the stream (installed by tools/setup.sh).
bool have_ffmpeg() { return std::system("command -v ffprobe > /dev/null 2>&1") == 0; }

TEST_F(RenderCli, PipesY4mThatFfprobeReadsAndEncodesAnMp4) {
  if (!have_ffmpeg()) {
    if (const char* ci = std::getenv("CI"); ci && std::string(ci) == "true")
      FAIL() << "ffprobe is missing";
    GTEST_SKIP() << "ffprobe is not installed";
  }
  const std::string common =
      " --scene cornell --mode fixed --frames 0-11 --size 64x48 --quiet";
  CommandResult r;
  {
    const std::string cmd =
        std::string(WT_BINARY) + " render" + common +
        " --pipe y4m | ffprobe -v error -count_frames -show_entries "
        "stream=width,height,pix_fmt,nb_read_frames -of compact - 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    std::array<char, 4096> buf{};
    while (p && std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
    ASSERT_EQ(::pclose(p), 0) << r.output;
  }
  EXPECT_NE(r.output.find("width=64|height=48|pix_fmt=yuv444p|nb_read_frames=12"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::is_empty(dir_)) << "--pipe alone writes no image files";
  ASSERT_EQ(run("render" + common + " --encode " + out("walk.mp4")).status, 0);
  const CommandResult probe = [&] {
    CommandResult c;
    FILE* p = ::popen(("ffprobe -v error -count_frames -show_entries "
                       "stream=nb_read_frames -of compact " +
                       out("walk.mp4") + " 2>&1")
                          .c_str(),
                      "r");
    std::array<char, 4096> buf{};
    while (p && std::fgets(buf.data(), buf.size(), p)) c.output += buf.data();
    c.status = ::pclose(p);
    return c;
  }();
  EXPECT_NE(probe.output.find("nb_read_frames=12"), std::string::npos) << probe.output;
}

TEST_F(RenderCli, AClosedPipeIsAClearErrorAndNonZeroExit) {
  const std::string cmd =
      std::string(WT_BINARY) +
      " render --scene cornell --mode trace --size 64x48 --quiet --pipe rgb24 2>" +
      out("err.txt") + " | head -c 100 > /dev/null; echo ${PIPESTATUS[0]}";
  FILE* p = ::popen(("bash -c '" + cmd + "'").c_str(), "r");
  std::array<char, 256> buf{};
  std::string status;
  while (p && std::fgets(buf.data(), buf.size(), p)) status += buf.data();
  ::pclose(p);
  EXPECT_EQ(std::stoi(status), 1);
  std::FILE* e = std::fopen(out("err.txt").c_str(), "r");
  ASSERT_TRUE(e);
  std::string err;
  while (std::fgets(buf.data(), buf.size(), e)) err += buf.data();
  std::fclose(e);
  EXPECT_NE(err.find("closed the pipe"), std::string::npos) << err;
}

TEST_F(RenderCli, InfoSaysWhatARunWillSkip) {
  CommandResult r = run("info --scene cornell");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("962 triangles"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("skipped: no view-dependent material"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("warps carry colour as it is"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("MiB  in all"), std::string::npos) << r.output;
  // The plan info prints is the one render enforces.
  const std::size_t at = r.output.find("hybrid ");
  ASSERT_NE(at, std::string::npos) << r.output;
  const std::string mib =
      r.output.substr(at + 7, r.output.find(" MiB minimum", at) - at - 7);
  const CommandResult refused =
      run("render --scene cornell --memory 1M --out " + out("%04d.png"));
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.output.find("(" + mib.substr(mib.find_first_not_of(' ')) + " MiB)"),
            std::string::npos)
      << "info says " << mib << "; render says " << refused.output;
  r = run("info --scene atrium --size 320x240");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("specular analysis and re-tracing: yes"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("warps re-texture 1 object with a pattern"), std::string::npos)
      << r.output;  // the floor
  EXPECT_NE(r.output.find("200 frames"), std::string::npos) << r.output;
  EXPECT_NE(run("info --scene /no/such.obj").status, 0);
}

struct BadInput {
  const char* name;
  const char* args;
  const char* message;  // part of what stderr must say
};

class RenderCliRefuses : public RenderCli,
                         public ::testing::WithParamInterface<BadInput> {};

TEST_P(RenderCliRefuses, WithAMessageAndNonZeroExit) {
  const std::string given = GetParam().args;
  const std::string args =
      "render --quiet " +
      std::string(given.find("--scene") == std::string::npos ? "--scene cornell " : "") +
      given;
  const CommandResult r =
      run(args + (std::string(GetParam().args).find("--out") == std::string::npos
                      ? " --out " + out("%04d.png")
                      : ""));
  EXPECT_NE(r.status, 0) << args;
  EXPECT_NE(r.output.find(GetParam().message), std::string::npos) << args << "\n"
                                                                  << r.output;
  for (const auto& e : fs::directory_iterator(dir_))
    ADD_FAILURE() << "left a file: " << e.path();
}

INSTANTIATE_TEST_SUITE_P(
    BadInputs, RenderCliRefuses,
    ::testing::Values(
        BadInput{"SizeZero", "--size 0x10", "--size"},
        BadInput{"SizeHuge", "--size 100000x100000", "too large"},
        BadInput{"SizeOneNumber", "--size 64", "--size"},
        BadInput{"SizeNegative", "--size -4x3", "--size"},
        BadInput{"FramesOutOfOrder", "--frames 5-2", "out of order"},
        BadInput{"FramesPastTheEnd", "--frames 0-500", "0-59"},
        BadInput{"FramesNotANumber", "--frames x", "--frames"},
        BadInput{"OutputUnwritable", "--out /proc/self/none/%04d.png", "output folder"},
        BadInput{"OutputWithoutFrameNumber", "--out frame.png", "frame number"},
        BadInput{"OutputUnknownExtension", "--out %04d.jpg", "extension"},
        BadInput{"SceneMissing", "--scene /no/such/scene.obj", "/no/such/scene.obj"},
        BadInput{"PathMissing", "--path /no/such/path.json", "/no/such/path.json"},
        BadInput{"ModeUnknown", "--mode fast", "--mode"},
        BadInput{"ThreadsNegative", "--threads -1", "--threads"},
        BadInput{"LengthZero", "--length 0", "--length"},
        BadInput{"RepeatZero", "--repeat 0", "--repeat"},
        BadInput{"UnknownOption", "--no-such-option", "no-such-option"},
        BadInput{"SplitShareAboveOne", "--split-share 1.5", "--split-share"},
        BadInput{"TrackingUnknown", "--tracking sometimes", "--tracking"},
        BadInput{"PpdZero", "--ppd 0", "--ppd"},
        BadInput{"KeyEveryZero", "--key-every 0", "--key-every"}),
    [](const ::testing::TestParamInfo<BadInput>& p) {
      return std::string(p.param.name);
    });

TEST_F(RenderCli, SigtermFinishesTheFrameInProgressAndLeavesOnlyWholeFiles) {
  const std::string cmd = std::string(WT_BINARY) +
                          " render --scene cornell --size 160x120 --quiet --out " +
                          out("%04d.exr");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait for the first whole frame, then ask the run to stop.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(out("0000.exr")) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGTERM);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 128 + SIGTERM);
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    EXPECT_NE(name[0], '.') << "a temporary file was left: " << name;
    EXPECT_NO_THROW(read_exr(e.path().string())) << name;
    ++frames;
  }
  EXPECT_GE(frames, 1);
  EXPECT_LT(frames, 60) << "the run stopped early";
}

}  // namespace
}  // namespace wt
