// Bad inputs given to the walkthrough program as users run it. Each case asserts the exit
// status (1: a refused input or a failed run, 2: a command line wrong by itself, as
// INTERFACE.md), a message on stderr that names the file, line or option, no file under
// the output's final name (nor a temporary one), and an end before a deadline (no hang).
// The reader-level cases are in tests/io; the ~30 refusals already run through the
// program are in tests/tools (render_cli_test, aqm_cli_test) and not repeated here.
#include "io/exr_io.hpp"
#include "io/png_io.hpp"
#include "tests/reliability/scene_files.hpp"
#include "tests/run_process.hpp"
#include "tests/shared_data.hpp"
#include "tests/temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace wt {
namespace {

namespace fs = std::filesystem;
using testing::ProcessOptions;
using testing::ProcessResult;
using testing::run_process;

constexpr double kDeadline = 60;  // seconds; every case here takes well under 5

// Deterministic bytes with NULs and high bytes: "binary" input.
std::string binary_bytes(std::size_t n, std::uint32_t seed) {
  std::string s(n, '\0');
  for (char& c : s) {
    seed = seed * 1664525u + 1013904223u;
    c = static_cast<char>(seed >> 24);
  }
  s[n / 3] = '\0';
  return s;
}

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

class BadInput : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    write("cube.obj", testing::box_obj(-1, -1, -1, 1, 1, 1));
  }
  // {d} in args is the test's folder.
  ProcessResult run(const std::string& args, ProcessOptions options = {}) const {
    std::string a = args;
    for (std::size_t at; (at = a.find("{d}")) != std::string::npos;)
      a.replace(at, 3, dir_.string());
    std::vector<std::string> argv = {WT_BINARY};
    for (const std::string& w : words(a)) argv.push_back(w);
    options.timeout_seconds = kDeadline;
    return testing::run_process(argv, options);
  }
  // The status, each message on stderr, and an empty (or absent) output folder.
  void expect_refused(const ProcessResult& r, int status,
                      const std::vector<std::string>& messages,
                      const std::string& out_folder = "out") const {
    EXPECT_TRUE(r.exited(status))
        << "expected status " << status << ", got " << r.describe();
    for (const std::string& m : messages)
      EXPECT_NE(r.err.find(m), std::string::npos) << "stderr lacks '" << m << "':\n"
                                                  << r.err;
    if (status == 1) {
      EXPECT_NE(r.err.find("walkthrough: error: "), std::string::npos) << r.err;
    }
    EXPECT_EQ(r.err.find("std::"), std::string::npos)
        << "a bare library exception: " << r.err;
    const fs::path out = dir_ / out_folder;
    if (fs::exists(out))
      for (const auto& e : fs::directory_iterator(out))
        ADD_FAILURE() << "left a file: " << e.path();
  }
  void expect_frames(const ProcessResult& r, int count) const {
    ASSERT_TRUE(r.exited(0)) << r.describe();
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_ / "out")) {
      const ExrImage img = read_exr(e.path().string());
      EXPECT_EQ(testing::nonfinite_report(img), "") << e.path();
      ++n;
    }
    EXPECT_EQ(n, count);
  }
  static constexpr const char* kRender =
      "render --quiet --size 16x12 --frames 0-1 --out {d}/out/%04d.exr ";
};

// ---- OBJ and MTL
// --------------------------------------------------------------------------

// A scene file, the status and what stderr must say.
struct SceneCase {
  const char* name;
  const char* obj;  // "" with binary: a binary file
  const char* mtl;  // written as m.mtl when not null
  const char* extra_args;
  int status;
  std::vector<std::string> messages;
};

void PrintTo(const SceneCase& c, std::ostream* os) { *os << c.name; }

class BadScene : public BadInput, public ::testing::WithParamInterface<SceneCase> {};

TEST_P(BadScene, IsRefusedNamingTheFileAndLine) {
  const SceneCase& c = GetParam();
  const std::string cube = testing::box_obj(-1, -1, -1, 1, 1, 1);
  std::string obj = c.obj;
  if (obj == "binary") obj = binary_bytes(3000, 7);
  if (obj == "mtl+cube") obj = "mtllib m.mtl\nusemtl a\n" + cube;
  write("s.obj", obj);
  if (c.mtl)
    write("m.mtl",
          std::string(c.mtl) == "binary" ? binary_bytes(2000, 11) : std::string(c.mtl));
  expect_refused(run(std::string(kRender) + "--scene {d}/s.obj " + c.extra_args),
                 c.status, c.messages);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScene,
    ::testing::Values(
        SceneCase{"BinaryObj",
                  "binary",
                  nullptr,
                  "",
                  1,
                  {"s.obj:", "binary data", "not a text OBJ file"}},
        SceneCase{"ObjCutInAVertex",
                  "v 0 0 0\nv 1 0 0\nv 0 1",
                  nullptr,
                  "",
                  1,
                  {"s.obj:3:", "needs 3 coordinates"}},
        SceneCase{"ObjCutInAFace",
                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2",
                  nullptr,
                  "",
                  1,
                  {"s.obj:4:", "at least 3 corners"}},
        SceneCase{"ObjFaceOfWords",
                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nf a b c\n",
                  nullptr,
                  "",
                  1,
                  {"s.obj"}},
        SceneCase{"ObjNanVertex",
                  "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n",
                  nullptr,
                  "",
                  1,
                  {"s.obj:2:", "'nan'"}},
        SceneCase{"ObjInfVertex",
                  "v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n",
                  nullptr,
                  "",
                  1,
                  {"s.obj:3:", "'-inf'"}},
        SceneCase{"ObjCoordinateBeyondAFloat",
                  "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n",
                  nullptr,
                  "",
                  1,
                  {"s.obj:2:", "out of the range of a float"}},
        SceneCase{"ObjScaledBeyondAFloat",
                  "v 0 0 0\nv 1e37 0 0\nv 0 1e37 0\nf 1 2 3\n",
                  nullptr,
                  "--scale 1000",
                  1,
                  {"s.obj", "--scale", "out of the range of a float"}},
        SceneCase{"ObjOnlyZeroAreaTriangles",
                  "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 4\nf 4 4 4\n",
                  nullptr,
                  "",
                  1,
                  {"s.obj", "dropped 3 degenerate", "empty scene"}},
        SceneCase{"ObjEmptyFile", "", nullptr, "", 1, {"s.obj", "empty scene"}},
        SceneCase{"ObjOnlyComments",
                  "# exported by nothing\n\n# at all\n",
                  nullptr,
                  "",
                  1,
                  {"s.obj", "empty scene"}},
        SceneCase{"MtlBinary",
                  "mtl+cube",
                  "binary",
                  "",
                  1,
                  {"m.mtl:", "binary data", "not a text MTL file"}},
        SceneCase{"MtlWordForANumber",
                  "mtl+cube",
                  "newmtl a\nKd abc 0.5 0.5\n",
                  "",
                  1,
                  {"m.mtl:2:", "'Kd'", "'abc'"}},
        SceneCase{"MtlCutInAColour",
                  "mtl+cube",
                  "newmtl a\nKs 0.1 0.1 0.1\nKd 0.5 0.5",
                  "",
                  1,
                  {"m.mtl:3:", "'Kd' needs 3 numbers"}},
        SceneCase{"MtlNanShininess",
                  "mtl+cube",
                  "newmtl a\nKd 0.5 0.5 0.5\nNs nan\n",
                  "",
                  1,
                  {"m.mtl:3:", "'Ns'", "'nan'"}},
        SceneCase{"MtlInfiniteEmission",
                  "mtl+cube",
                  "newmtl a\nKe 1e39 1 1\n",
                  "",
                  1,
                  {"m.mtl:2:", "'Ke'", "'1e39'"}}),
    [](const ::testing::TestParamInfo<SceneCase>& p) {
      return std::string(p.param.name);
    });

TEST_F(BadInput, AMissingMtlIsNamed) {
  write("s.obj", "mtllib gone.mtl\nusemtl a\n" + testing::box_obj(-1, -1, -1, 1, 1, 1));
  expect_refused(run(std::string(kRender) + "--scene {d}/s.obj"), 1,
                 {"gone.mtl", "not found"});
}

TEST_F(BadInput, AFolderGivenAsTheSceneIsNamed) {
  fs::create_directories(dir_ / "scene.obj");
  expect_refused(run(std::string(kRender) + "--scene {d}/scene.obj"), 1,
                 {"scene.obj", "is a folder"});
}

TEST_F(BadInput, AMissingTextureIsNamedAndTheColoursAreRendered) {
  write("s.obj", "mtllib m.mtl\nusemtl a\n" + testing::box_obj(-1, -1, -1, 1, 1, 1));
  write("m.mtl",
        "newmtl a\nKd 0.6 0.5 0.4\nmap_Kd textures/missing.png\nmap_Bump "
        "textures/missing_bump.png\n");
  const ProcessResult r = run(std::string(kRender) + "--scene {d}/s.obj");
  EXPECT_NE(r.err.find("m.mtl:3: texture 'textures/missing.png' not found: the material "
                       "uses its Kd colour alone"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("m.mtl:4: map_Bump 'textures/missing_bump.png': only map_Kd is "
                       "rendered"),
            std::string::npos)
      << r.err;
  expect_frames(r, 2);
}

TEST_F(BadInput, ZeroAreaTrianglesAreDroppedAndTheRestRendered) {
  write("s.obj",
        testing::box_obj(-1, -1, -1, 1, 1, 1) + "v 5 5 5\nf 1 1 2\nf 1 2 1\nf 9 9 9\n");
  const ProcessResult r = run(std::string(kRender) + "--scene {d}/s.obj");
  EXPECT_NE(r.err.find("dropped 3 degenerate triangles"), std::string::npos) << r.err;
  expect_frames(r, 2);
}

TEST_F(BadInput, HugeButFiniteCoordinatesRenderFiniteFrames) {
  // A triangle 1e30 across: the default path looks at it from inside its bounds.
  write("s.obj",
        "v 0 0 0\nv 1e30 0 0\nv 0 1e30 0\nv 0 0 1e30\nf 1 2 3\nf 1 3 4\nf 1 4 2\n");
  expect_frames(
      run(std::string(kRender) + "--scene {d}/s.obj --mode fixed --key-every 1"), 2);
}

// ---- Camera paths
// -------------------------------------------------------------------------

struct PathCase {
  const char* name;
  std::string json;
  std::vector<std::string> messages;
};

void PrintTo(const PathCase& c, std::ostream* os) { *os << c.name; }

class BadPath : public BadInput, public ::testing::WithParamInterface<PathCase> {};

TEST_P(BadPath, IsRefusedNamingTheFileAndKey) {
  const PathCase& c = GetParam();
  write("p.json", c.json == "binary" ? binary_bytes(200, 3) : c.json);
  std::vector<std::string> messages = c.messages;
  messages.insert(messages.begin(), "p.json");
  expect_refused(run(std::string(kRender) + "--scene {d}/cube.obj --path {d}/p.json"), 1,
                 messages);
}

const std::string kKey0 = R"({"frame": 0, "eye": [0, 0, 0.5], "target": [0, 0, 0]})";

INSTANTIATE_TEST_SUITE_P(
    Cases, BadPath,
    ::testing::Values(
        PathCase{"OneKey", R"({"keys": [)" + kKey0 + "]}", {"at least 2 keys, got 1"}},
        PathCase{"DuplicateKeys",
                 R"({"keys": [)" + kKey0 + ", " +
                     R"({"frame": 5, "eye": [0, 0, 0.5], "target": [1, 0, 0]})" + ", " +
                     R"({"frame": 5, "eye": [0, 0, 0.5], "target": [0, 1, 0]})" + "]}",
                 {"key 2: duplicate key frame 5"}},
        PathCase{"NanLiteral",
                 R"({"keys": [{"frame": 0, "eye": [0, 0, NaN], "target": [0, 0, 0]}]})",
                 {"invalid JSON", "line 1"}},
        PathCase{"InfiniteNumber",
                 "{\"keys\": [\n" + kKey0 + ",\n" +
                     R"({"frame": 5, "eye": [0, 0, 1e999], "target": [0, 0, 0]}]})",
                 {"line 3", "1e999", "out of range"}},
        PathCase{
            "ZeroLength",
            R"({"keys": [{"frame": 4, "eye": [0, 0, 0.5], "target": [0, 0, 0]}, {"frame": 4, "eye": [0, 0, 0.2], "target": [0, 0, 0]}]})",
            {"zero-length path"}},
        PathCase{
            "Fov0",
            testing::two_key_path("0, 0, 0.5", "0, 0, 0", "0, 0, 0.4", "0, 0, 0", 9, 0),
            {"key 0: fov 0 is outside (0, 180)"}},
        PathCase{
            "Fov180",
            testing::two_key_path("0, 0, 0.5", "0, 0, 0", "0, 0, 0.4", "0, 0, 0", 9, 180),
            {"key 0: fov 180 is outside (0, 180)"}},
        PathCase{
            "UpAlongTheView",
            R"({"keys": [{"frame": 0, "eye": [0, 0.5, 0], "target": [0, 0, 0]}, {"frame": 3, "eye": [0, 0, 0.5], "target": [0, 0, 0]}]})",
            {"key 0: up is zero or parallel to the view direction"}},
        PathCase{"Truncated",
                 R"({"keys": [{"frame": 0, "eye": [0, 0, 0.5], "targ)",
                 {"invalid JSON", "line 1", "missing closing quote"}},
        PathCase{"Binary", "binary", {"invalid JSON"}},
        PathCase{"EmptyFile", "", {"invalid JSON"}}),
    [](const ::testing::TestParamInfo<PathCase>& p) {
      return std::string(p.param.name);
    });

TEST_F(BadInput, ACameraInsideClosedGeometryRendersFiniteFramesWithDepthEverywhere) {
  write("p.json",
        testing::two_key_path("0, 0, 0", "0, 0, -1", "0.2, 0.1, 0", "1, 0, -1", 3));
  const ProcessResult r =
      run("render --quiet --size 24x16 --mode fixed --key-every 2 --out {d}/out/%04d.exr "
          "--scene {d}/cube.obj --path {d}/p.json");
  expect_frames(r, 4);
  const ExrImage img = read_exr((dir_ / "out" / "0001.exr").string());
  ASSERT_TRUE(img.depth && img.id);
  for (std::size_t i = 0; i < img.depth->size(); ++i) {
    ASSERT_TRUE(std::isfinite((*img.depth)[i]))
        << "every ray hits the inside of the box, pixel " << i;
    ASSERT_GT((*img.id)[i], 0u);
  }
}

// ---- The command line
// ---------------------------------------------------------------------

struct ArgsCase {
  const char* name;
  const char* args;  // after "render --quiet --scene cornell"
  int status;
  std::vector<std::string> messages;
};

void PrintTo(const ArgsCase& c, std::ostream* os) { *os << c.name; }

class BadArgs : public BadInput, public ::testing::WithParamInterface<ArgsCase> {};

TEST_P(BadArgs, AreRefusedNamingTheOption) {
  const ArgsCase& c = GetParam();
  write("a_file", "not a folder");
  const std::string args =
      std::string("render --quiet --scene ") +
      (std::string(c.args).find("--scene") == std::string::npos ? "cornell " : "") +
      c.args;
  expect_refused(
      run(std::string(args) + (std::string(c.args).find("--out") == std::string::npos
                                   ? " --out {d}/out/%04d.png"
                                   : "")),
      c.status, c.messages);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadArgs,
    ::testing::Values(
        ArgsCase{"SizeZeroByZero", "--size 0x0", 2, {"--size '0x0'", "at least 1"}},
        ArgsCase{"SizeNotAnInteger", "--size 1.5x2", 2, {"--size '1.5x2'", "WxH"}},
        ArgsCase{"SizeTooManyDigits", "--size 99999999999x2", 2, {"--size", "too large"}},
        ArgsCase{"SizeMissingHeight", "--size 16x", 2, {"--size '16x'"}},
        ArgsCase{"FramesOpenEnded", "--frames 3-", 2, {"--frames '3-'"}},
        ArgsCase{"FramesNegative", "--frames -1-4", 2, {"--frames '-1-4'"}},
        ArgsCase{"FramesBeyondTheIntRange",
                 "--frames 2147483647-2147483648",
                 2,
                 {"--frames", "too large"}},
        ArgsCase{"FramesOutOfOrderIsAUsageError",
                 "--frames 9-3",
                 2,
                 {"--frames '9-3'", "out of order"}},
        ArgsCase{"PatternWithTwoFrameNumbers",
                 "--out {d}/out/%04d_%04d.exr",
                 2,
                 {"--out", "more than one frame number"}},
        ArgsCase{"PatternWithAStringField",
                 "--out {d}/out/%s.png",
                 2,
                 {"--out", "needs a frame number"}},
        ArgsCase{"PatternWithTooManyDigits",
                 "--out {d}/out/%013d.png",
                 2,
                 {"--out", "at most 12 digits"}},
        ArgsCase{"PatternLeftAligned", "--out {d}/out/%-4d.png", 2, {"--out"}},
        ArgsCase{"OutputFolderIsAFile",
                 "--out {d}/a_file/%04d.png",
                 1,
                 {"a_file", "is not a folder"}},
        ArgsCase{"ScaleZero", "--scene {d}/cube.obj --scale 0", 2, {"--scale"}},
        ArgsCase{"UpAxisUnknown", "--up x", 2, {"--up"}},
        ArgsCase{"PipeUnknown", "--pipe mkv", 2, {"--pipe"}},
        ArgsCase{
            "TracedShadingUnknown", "--traced-shading warp", 2, {"--traced-shading"}},
        ArgsCase{"StatsInAMissingFolder",
                 "--stats {d}/none/s.jsonl",
                 1,
                 {"--stats", "none/s.jsonl"}},
        ArgsCase{"EncodeInAMissingFolder", "--encode {d}/none/walk.mp4", 1, {"none"}},
        ArgsCase{
            "OddSizeFor420", "--size 33x17 --pipe y4m --y4m-420", 1, {"4:2:0", "33x17"}},
        ArgsCase{"PipeAndEncodeTogether",
                 "--pipe y4m --encode {d}/walk.mp4",
                 1,
                 {"--pipe", "--encode"}}),
    [](const ::testing::TestParamInfo<ArgsCase>& p) {
      return std::string(p.param.name);
    });

// NaN passes CLI11's PositiveNumber and Range checks (every comparison with NaN is
// false): render's floating options carry a finite-number validator as well.
INSTANTIATE_TEST_SUITE_P(
    NonFiniteValues, BadArgs,
    ::testing::Values(
        ArgsCase{"ScaleNan", "--scene {d}/cube.obj --scale nan", 2, {"--scale"}},
        ArgsCase{"SplitShareNan", "--split-share nan", 2, {"--split-share"}},
        ArgsCase{"ObjectShareNan", "--object-share nan", 2, {"--object-share"}},
        ArgsCase{"PpdNan", "--ppd nan", 2, {"--ppd"}},
        ArgsCase{"ExposureNan", "--exposure nan", 2, {"--exposure"}},
        ArgsCase{
            "FilterSigmaTimeNan", "--filter-sigma-time nan", 2, {"--filter-sigma-time"}}),
    [](const ::testing::TestParamInfo<ArgsCase>& p) {
      return std::string(p.param.name);
    });

// ---- Outputs that fail while the run writes
// -----------------------------------------------

ProcessOptions disk_of(long long bytes) {
  ProcessOptions o;
  o.file_size_limit = bytes;
  return o;
}

TEST_F(BadInput, AFullDiskUnderAnExrFrameFailsNamingItAndLeavesNoFile) {
  const ProcessResult r =
      run("render --quiet --scene cornell --mode trace --frames 0-3 --size 64x48 --out "
          "{d}/out/%04d.exr",
          disk_of(8 << 10));
  expect_refused(
      r, 1,
      {"cannot write '" + (dir_ / "out" / "0000.exr").string() + "'", "File too large"});
}

TEST_F(BadInput, AFullDiskUnderAPngFrameFailsNamingItAndLeavesNoFile) {
  const ProcessResult r =
      run("render --quiet --scene cornell --mode trace --frames 0-3 --size 64x48 --out "
          "{d}/out/%04d.png",
          disk_of(1 << 10));
  expect_refused(
      r, 1,
      {"cannot write '" + (dir_ / "out" / "0000.png").string() + "'", "File too large"});
}

// A file system that fills up after two and a half frames: a tmpfs mounted in a user and
// mount namespace of its own (skipped where unshare cannot make one). The frames before
// are whole, nothing after them exists, no temporary file is left.
TEST_F(BadInput, AFullTmpfsKeepsTheFramesWrittenBeforeItWhole) {
  if (std::system("unshare -rm true > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "unshare -rm is not permitted here";
  const std::string render =
      std::string(WT_BINARY) +
      " render --quiet --scene cornell --mode trace --frames 0-9 --size 160x120";
  ASSERT_TRUE(
      run_process({"sh", "-c", render + " --out " + file("probe/%04d.png")}).exited(0));
  const auto frame_bytes =
      static_cast<long long>(fs::file_size(dir_ / "probe" / "0000.png"));
  const long long pages = (frame_bytes * 5 / 2 + 4095) / 4096;
  fs::create_directories(dir_ / "disk");
  fs::create_directories(dir_ / "kept");
  // Inside the namespace: mount, render, then copy what is on the small disk out of it.
  const std::string script = "mount -t tmpfs -o size=" + std::to_string(pages * 4) +
                             "k tmpfs " + file("disk") + " && " + render + " --out " +
                             file("disk/%04d.png") + "; s=$?; cp -a " + file("disk") +
                             "/. " + file("kept") + "; exit $s";
  ProcessOptions deadline;
  deadline.timeout_seconds = kDeadline;
  const ProcessResult r = run_process({"unshare", "-rm", "sh", "-c", script}, deadline);
  EXPECT_TRUE(r.exited(1)) << r.describe();
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot write '" + file("disk/0002.png") + "'"), std::string::npos)
      << r.err;
  std::vector<std::string> kept;
  for (const auto& e : fs::directory_iterator(dir_ / "kept")) {
    kept.push_back(e.path().filename().string());
    EXPECT_EQ(read_png(e.path().string()).width(), 160) << e.path();
  }
  std::sort(kept.begin(), kept.end());
  EXPECT_EQ(kept, (std::vector<std::string>{"0000.png", "0001.png"}));
}

bool have_ffmpeg() { return std::system("command -v ffmpeg > /dev/null 2>&1") == 0; }

TEST_F(BadInput, AFullDiskUnderTheEncoderFailsAndLeavesNoVideo) {
  if (!have_ffmpeg()) {
    if (testing::in_ci()) FAIL() << "ffmpeg is missing";
    GTEST_SKIP() << "ffmpeg is not installed";
  }
  // ffmpeg exits 0 after "Error writing trailer ... File too large": its log tells.
  fs::create_directories(dir_ / "out");
  const ProcessResult r =
      run("render --quiet --scene cornell --mode trace --frames 0-29 --size 64x48 "
          "--encode {d}/out/walk.mp4",
          disk_of(1 << 10));
  expect_refused(r, 1, {"walk.mp4", "File too large"});
}

// A stand-in ffmpeg on PATH: `script` is its body.
ProcessOptions with_fake_ffmpeg(const fs::path& dir, const std::string& script) {
  fs::create_directories(dir / "bin");
  std::ofstream(dir / "bin" / "ffmpeg") << "#!/bin/sh\n" << script << "\n";
  fs::permissions(dir / "bin" / "ffmpeg", fs::perms::owner_all);
  ProcessOptions o;
  o.env = {{"PATH", (dir / "bin").string() + ":/usr/bin:/bin"}};
  return o;
}

TEST_F(BadInput, AnEncoderThatClosesItsPipeIsNamedAndLeavesNoVideo) {
  fs::create_directories(dir_ / "out");
  const ProcessResult r =
      run("render --quiet --scene cornell --mode trace --frames 0-9 --size 64x48 "
          "--encode {d}/out/walk.mp4",
          with_fake_ffmpeg(dir_, "head -c 100 > /dev/null; exit 0"));
  expect_refused(r, 1, {"walk.mp4", "closed the pipe"});
}

TEST_F(BadInput, AnEncoderThatFailsIsNamedWithItsStatusAndLeavesNoVideo) {
  fs::create_directories(dir_ / "out");
  const ProcessResult r = run(
      "render --quiet --scene cornell --mode trace --frames 0-3 --size 64x48 --encode "
      "{d}/out/walk.mp4",
      with_fake_ffmpeg(dir_, "cat > /dev/null; echo 'x264: out of luck' >&2; exit 3"));
  expect_refused(r, 1, {"walk.mp4", "exited with status 3", "out of luck"});
}

TEST_F(BadInput, AMissingEncoderIsNamed) {
  fs::create_directories(dir_ / "out");
  ProcessOptions o;
  o.env = {{"PATH", (dir_ / "nothing").string()}};
  expect_refused(run("render --quiet --scene cornell --frames 0-3 --size 64x48 --encode "
                     "{d}/out/walk.mp4",
                     o),
                 1, {"cannot run 'ffmpeg'", "is ffmpeg installed"});
}

TEST_F(BadInput, AReaderThatClosesStdoutBeforeTheFirstFrameIsNamed) {
  ProcessOptions o;
  o.close_stdout_after = 0;
  expect_refused(
      run("render --quiet --scene cornell --mode trace --size 64x48 --pipe y4m", o), 1,
      {"closed the pipe after 0 frames"});
}

// A stats line that cannot be written ends the run with an error naming the file.
TEST_F(BadInput, AStatsFileOnAFullDiskFailsNamingIt) {
  expect_refused(run("render --quiet --scene cornell --mode trace --frames 0-3 --size "
                     "16x12 --pipe rgb24 --stats /dev/full"),
                 1, {"--stats", "/dev/full"});
}

// ---- Images given to walkthrough aqm
// -------------------------------------------------------

class BadImage : public BadInput {
 protected:
  // One reference frame (EXR and PNG) for the suite: rendering takes a second or two.
  static void SetUpTestSuite() {
    shared_ = fs::temp_directory_path() / ("wt_bad_image_" + std::to_string(::getpid()));
    for (const char* ext : {"exr", "png"}) {
      const ProcessResult r = testing::run_process(
          {WT_BINARY, "render", "--quiet", "--scene", "cornell", "--mode", "trace",
           "--frames", "0-0", "--size", "32x24", "--out",
           (shared_ / "ref" / ("%04d." + std::string(ext))).string()});
      ASSERT_TRUE(r.exited(0)) << r.describe();
    }
  }
  static void TearDownTestSuite() { fs::remove_all(shared_); }
  void SetUp() override {
    BadInput::SetUp();
    fs::copy(shared_ / "ref", dir_ / "ref");
    exr_ = bytes("ref/0000.exr");
    png_ = bytes("ref/0000.png");
  }
  std::string bytes(const std::string& name) const {
    std::ifstream in(dir_ / name, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  // aqm with the reference and `bad`, a map asked for in out/.
  void expect_aqm_refuses(const std::string& bad_name, const std::string& bad,
                          const std::vector<std::string>& messages) const {
    write(bad_name, bad);
    std::vector<std::string> m = messages;
    m.push_back(bad_name);
    expect_refused(run("aqm {d}/ref/0000.exr {d}/" + bad_name + " --out {d}/out/map.exr"),
                   1, m);
    expect_refused(run("aqm {d}/" + bad_name + " {d}/ref/0000.exr --out {d}/out/map.png"),
                   1, m);
  }
  // The 16 bytes after an EXR box2i attribute's name and type: xmin, ymin, xmax, ymax.
  static void set_window(std::string& exr, const std::string& attribute, int xmax,
                         int ymax) {
    const std::string key =
        attribute + std::string(1, '\0') + "box2i" + std::string(1, '\0');
    const std::size_t at = exr.find(key);
    ASSERT_NE(at, std::string::npos) << attribute;
    const std::size_t values = at + key.size() + 4;  // the attribute's size, then the box
    for (int k = 0; k < 4; ++k) {
      const int v = k == 2 ? xmax : k == 3 ? ymax : 0;
      for (int b = 0; b < 4; ++b)
        exr[values + 4 * static_cast<std::size_t>(k) + static_cast<std::size_t>(b)] =
            static_cast<char>((static_cast<unsigned>(v) >> (8 * b)) & 0xFFu);
    }
  }
  std::string exr_, png_;
  static inline fs::path shared_;
};

TEST_F(BadImage, ATruncatedExr) {
  expect_aqm_refuses("cut.exr", exr_.substr(0, exr_.size() / 2),
                     {"not a readable OpenEXR file"});
}

TEST_F(BadImage, AnExrWithCorruptPixelData) {
  std::string bad = exr_;
  for (std::size_t i = bad.size() / 2; i < bad.size() / 2 + 200; ++i)
    bad[i] = static_cast<char>(bad[i] ^ 0x5A);
  expect_aqm_refuses("corrupt.exr", bad, {"not a readable OpenEXR file"});
}

TEST_F(BadImage, AnExrHeaderClaimingAHugeImage) {
  std::string bad = exr_;
  set_window(bad, "dataWindow", 99999, 99999);
  set_window(bad, "displayWindow", 99999, 99999);
  // OpenEXR reads the line offsets the window implies first and finds the file too short.
  expect_aqm_refuses("huge.exr", bad,
                     {"not a readable OpenEXR file", "Early end of file"});
}

TEST_F(BadImage, AnEmptyExr) {
  expect_aqm_refuses("empty.exr", "", {"not a readable OpenEXR file"});
}

TEST_F(BadImage, ATruncatedPng) {
  expect_aqm_refuses("cut.png", png_.substr(0, png_.size() / 2), {"truncated"});
}

TEST_F(BadImage, APngWithACorruptChunk) {
  std::string bad = png_;
  bad[40] = static_cast<char>(bad[40] ^ 0xFF);
  expect_aqm_refuses("crc.png", bad, {"unreadable PNG"});
}

TEST_F(BadImage, APngHeaderClaimingAHugeImage) {
  // IHDR of 1000000 x 1000000 with a valid CRC, then the rest of the small image.
  std::string bad = png_;
  for (std::size_t at : {std::size_t{16}, std::size_t{20}})
    for (int b = 0; b < 4; ++b)
      bad[at + static_cast<std::size_t>(b)] =
          static_cast<char>((1000000u >> (8 * (3 - b))) & 0xFFu);
  // CRC-32 over type and data of IHDR (bytes 12..28), big-endian at 29.
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 12; i < 29; ++i) {
    crc ^= static_cast<unsigned char>(bad[i]);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  crc ^= 0xFFFFFFFFu;
  for (int b = 0; b < 4; ++b)
    bad[29 + static_cast<std::size_t>(b)] =
        static_cast<char>((crc >> (8 * (3 - b))) & 0xFFu);
  expect_aqm_refuses("huge.png", bad, {"unreadable PNG", "too large", "1000000x1000000"});
}

TEST_F(BadImage, ABinaryFileNamedPng) {
  expect_aqm_refuses("noise.png", binary_bytes(500, 5), {"not a PNG file"});
}

}  // namespace
}  // namespace wt
