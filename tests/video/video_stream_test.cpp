// Video streams: y4m headers, frame sizes and colours, raw RGB bytes, and ffmpeg as the
// real client (decoding our y4m, encoding an mp4 through EncoderProcess), plus readers
// that close the pipe early and encoders that fail.
#include "io/video_stream.hpp"
#include "engine/frame/display.hpp"
#include "engine/util/error.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace wt {
namespace {

namespace fs = std::filesystem;

bool have_ffmpeg() {
  static const bool found =
      std::system(
          "command -v ffmpeg >/dev/null 2>&1 && command -v ffprobe >/dev/null 2>&1") == 0;
  return found;
}

#define REQUIRE_FFMPEG()                                                                \
  do {                                                                                  \
    if (!have_ffmpeg()) {                                                               \
      const char* ci = std::getenv("CI");                                               \
      if (ci && std::string(ci) == "true") FAIL() << "ffmpeg/ffprobe not on PATH (CI)"; \
      GTEST_SKIP() << "ffmpeg/ffprobe not on PATH (tools/setup.sh installs them)";      \
    }                                                                                   \
  } while (0)

// Collects everything written to a pipe's write end (the read end is drained on demand).
class PipeCapture {
 public:
  PipeCapture() {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    read_ = fds[0];
    write_ = fds[1];
  }
  ~PipeCapture() {
    if (read_ >= 0) ::close(read_);
    if (write_ >= 0) ::close(write_);
  }
  int fd() const { return write_; }
  // Closes the write end and returns all bytes. Small outputs only (they fit the pipe
  // buffer of 64 KiB, since nothing drains it while writing).
  std::string take() {
    ::close(write_);
    write_ = -1;
    std::string out;
    char buf[4096];
    ssize_t n;
    while ((n = ::read(read_, buf, sizeof buf)) > 0)
      out.append(buf, static_cast<std::size_t>(n));
    return out;
  }

 private:
  int read_ = -1, write_ = -1;
};

// A linear colour whose display value encodes to the given sRGB level (0..1).
float linear_of(float encoded) { return srgb_decode(encoded); }

Plane<V3f> solid(int w, int h, V3f c) { return Plane<V3f>(w, h, c); }

// A frame with a distinct colour per pixel, smooth enough for a lossless round trip.
Plane<V3f> pattern(int w, int h, int frame) {
  Plane<V3f> p(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      p(x, y) = V3f(linear_of(static_cast<float>(x) / static_cast<float>(w - 1)),
                    linear_of(static_cast<float>(y) / static_cast<float>(h - 1)),
                    linear_of(0.25f + 0.1f * static_cast<float>(frame)));
  return p;
}

std::uint8_t q8(float v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

class VideoStream : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wt_video_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    for (auto& e : fs::recursive_directory_iterator(dir_, ec))
      fs::permissions(e.path(), fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  static std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // Runs `cmd` with stdin from the bytes given; returns its stdout.
  std::string run_filter(const std::string& cmd, const std::string& input) {
    const std::string in = file("in.bin"), out = file("out.bin");
    std::ofstream(in, std::ios::binary)
        .write(input.data(), static_cast<std::streamsize>(input.size()));
    const int rc = std::system((cmd + " < '" + in + "' > '" + out + "'").c_str());
    EXPECT_EQ(rc, 0) << cmd;
    return slurp(out);
  }
  fs::path dir_;
};

TEST(FrameRateRatio, IntegersNtscAndOthers) {
  auto r = frame_rate_ratio(30);
  EXPECT_EQ(r.num, 30);
  EXPECT_EQ(r.den, 1);
  r = frame_rate_ratio(29.97);
  EXPECT_EQ(r.num, 30000);
  EXPECT_EQ(r.den, 1001);
  r = frame_rate_ratio(23.976);
  EXPECT_EQ(r.num, 24000);
  EXPECT_EQ(r.den, 1001);
  r = frame_rate_ratio(59.94);
  EXPECT_EQ(r.num, 60000);
  EXPECT_EQ(r.den, 1001);
  r = frame_rate_ratio(12.5);
  EXPECT_EQ(r.num, 25);
  EXPECT_EQ(r.den, 2);
  EXPECT_THROW(frame_rate_ratio(0), Error);
  EXPECT_THROW(frame_rate_ratio(-30), Error);
  EXPECT_THROW(frame_rate_ratio(std::nan("")), Error);
}

TEST(YCbCr, KnownColours) {
  auto white = ycbcr709_full(1, 1, 1);
  EXPECT_EQ(white.y, 255);
  EXPECT_EQ(white.cb, 128);
  EXPECT_EQ(white.cr, 128);
  auto black = ycbcr709_full(0, 0, 0);
  EXPECT_EQ(black.y, 0);
  EXPECT_EQ(black.cb, 128);
  EXPECT_EQ(black.cr, 128);
  auto grey = ycbcr709_full(0.5f, 0.5f, 0.5f);
  EXPECT_EQ(grey.y, 128);
  EXPECT_EQ(grey.cb, 128);
  EXPECT_EQ(grey.cr, 128);
  // Red: Y' = 0.2126, Cb = -0.2126/1.8556, Cr = +0.5 (-> 255.5, clamped).
  auto red = ycbcr709_full(1, 0, 0);
  EXPECT_EQ(red.y, 54);
  EXPECT_EQ(red.cb, 99);
  EXPECT_EQ(red.cr, 255);
  auto blue = ycbcr709_full(0, 0, 1);
  EXPECT_EQ(blue.y, 18);
  EXPECT_EQ(blue.cb, 255);
  EXPECT_EQ(blue.cr, 116);
}

TEST_F(VideoStream, Y4mHeaderAndFrameSizes444) {
  PipeCapture pipe;
  Y4mWriter w(pipe.fd(), 6, 4, 29.97, 1.0f, Chroma::C444);
  w.write_frame(solid(6, 4, V3f(1, 1, 1)));
  w.write_frame(solid(6, 4, V3f(0, 0, 0)));
  w.finish();
  const std::string s = pipe.take();
  const std::string header =
      "YUV4MPEG2 W6 H4 F30000:1001 Ip A1:1 C444 XYSCSS=444 XCOLORRANGE=FULL\n";
  EXPECT_EQ(w.header(), header);
  ASSERT_EQ(s.size(), header.size() + 2 * (6 + 3 * 24));
  EXPECT_EQ(s.substr(0, header.size()), header);
  EXPECT_EQ(s.substr(header.size(), 6), "FRAME\n");
  const std::size_t f0 = header.size() + 6;
  for (std::size_t i = 0; i < 24; ++i) {
    EXPECT_EQ(static_cast<std::uint8_t>(s[f0 + i]), 255);
    EXPECT_EQ(static_cast<std::uint8_t>(s[f0 + 24 + i]), 128);
    EXPECT_EQ(static_cast<std::uint8_t>(s[f0 + 48 + i]), 128);
  }
  const std::size_t f1 = f0 + 72;
  EXPECT_EQ(s.substr(f1, 6), "FRAME\n");
  EXPECT_EQ(static_cast<std::uint8_t>(s[f1 + 6]), 0);
  EXPECT_EQ(w.frames_written(), 2);
}

TEST_F(VideoStream, Y4mColoursUseDisplayModel) {
  PipeCapture pipe;
  // exposure 2: linear 0.5 displays as white, 0.25 as linear 0.5 (sRGB level ~0.7354).
  Y4mWriter w(pipe.fd(), 4, 1, 30, 2.0f);
  Plane<V3f> p(4, 1);
  p(0, 0) = V3f(0.5f, 0.5f, 0.5f);
  p(1, 0) = V3f(0.25f, 0.25f, 0.25f);
  p(2, 0) = V3f(5.0f, 0, 0);               // clamped to display red
  p(3, 0) = V3f(-1.0f, std::nanf(""), 0);  // black
  w.write_frame(p);
  const std::string s = pipe.take();
  const std::size_t f = w.header().size() + 6;
  auto at = [&](std::size_t i) {
    return static_cast<int>(static_cast<std::uint8_t>(s[f + i]));
  };
  EXPECT_EQ(at(0), 255);
  EXPECT_EQ(at(1), q8(srgb_encode(0.5f)));
  EXPECT_EQ(at(2), 54);
  EXPECT_EQ(at(3), 0);
  EXPECT_EQ(at(4 + 2), 99);   // Cb of red
  EXPECT_EQ(at(8 + 2), 255);  // Cr of red
  EXPECT_EQ(at(4 + 1), 128);
  EXPECT_EQ(at(8 + 3), 128);
}

TEST_F(VideoStream, Y4m420HeaderSizesAndAveragedChroma) {
  PipeCapture pipe;
  Y4mWriter w(pipe.fd(), 4, 2, 25, 1.0f, Chroma::C420);
  Plane<V3f> p(4, 2, V3f(0, 0, 0));
  // Left 2x2 block: half red, half black -> Cr averaged from 255.5 and 128 levels.
  p(0, 0) = p(1, 1) = V3f(1, 0, 0);
  w.write_frame(p);
  w.finish();
  const std::string s = pipe.take();
  const std::string header =
      "YUV4MPEG2 W4 H2 F25:1 Ip A1:1 C420jpeg XYSCSS=420JPEG XCOLORRANGE=FULL\n";
  EXPECT_EQ(w.header(), header);
  ASSERT_EQ(s.size(), header.size() + 6 + 8 + 2 + 2);
  EXPECT_EQ(w.frame_bytes(), 6u + 8 + 2 + 2);
  const std::size_t f = header.size() + 6;
  auto at = [&](std::size_t i) {
    return static_cast<int>(static_cast<std::uint8_t>(s[f + i]));
  };
  EXPECT_EQ(at(0), 54);
  EXPECT_EQ(at(1), 0);
  EXPECT_EQ(at(5), 54);
  const float cb_red = -0.2126f / 1.8556f;
  EXPECT_EQ(at(8), q8(128.0f / 255.0f + 0.5f * cb_red));  // Cb, left block
  EXPECT_EQ(at(9), 128);                                  // Cb, right block
  EXPECT_EQ(at(10), q8(128.0f / 255.0f + 0.25f));         // Cr, left block
  EXPECT_EQ(at(11), 128);
}

TEST_F(VideoStream, OddSize420IsRefusedNamingTheSize) {
  PipeCapture pipe;
  try {
    Y4mWriter w(pipe.fd(), 5, 4, 30, 1.0f, Chroma::C420);
    FAIL() << "odd width accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("5x4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Y4mWriter(pipe.fd(), 4, 3, 30, 1.0f, Chroma::C420), Error);
  EXPECT_NO_THROW(Y4mWriter(pipe.fd(), 5, 3, 30, 1.0f, Chroma::C444));
  Y4mWriter w(pipe.fd(), 4, 4, 30);
  EXPECT_THROW(w.write_frame(solid(4, 3, V3f(0, 0, 0))), Error);  // wrong frame size
}

TEST_F(VideoStream, RawRgb24AndRgb48le) {
  Plane<V3f> p(2, 1);
  p(0, 0) = V3f(1, 0, 0.5f);
  p(1, 0) = V3f(0.2f, 2.0f, -1.0f);
  {
    PipeCapture pipe;
    RawVideoWriter w(pipe.fd(), 2, 1, 1.0f, RawVideoWriter::Format::Rgb24);
    w.write_frame(p);
    w.finish();
    const std::string s = pipe.take();
    ASSERT_EQ(s.size(), 6u);
    const std::uint8_t want[6] = {255, 0, q8(srgb_encode(0.5f)), q8(srgb_encode(0.2f)),
                                  255, 0};
    for (int i = 0; i < 6; ++i) EXPECT_EQ(static_cast<std::uint8_t>(s[i]), want[i]) << i;
  }
  {
    PipeCapture pipe;
    RawVideoWriter w(pipe.fd(), 2, 1, 1.0f, RawVideoWriter::Format::Rgb48le);
    w.write_frame(p);
    const std::string s = pipe.take();
    ASSERT_EQ(s.size(), 12u);
    auto at = [&](int i) {
      return static_cast<int>(static_cast<std::uint8_t>(s[2 * i])) |
             (static_cast<int>(static_cast<std::uint8_t>(s[2 * i + 1])) << 8);
    };
    EXPECT_EQ(at(0), 65535);
    EXPECT_EQ(at(1), 0);
    EXPECT_EQ(at(2), std::lround(srgb_encode(0.5f) * 65535.0f));
    EXPECT_EQ(at(3), std::lround(srgb_encode(0.2f) * 65535.0f));
    EXPECT_EQ(at(4), 65535);
    EXPECT_EQ(at(5), 0);
    EXPECT_EQ(static_cast<std::uint8_t>(s[4]),
              std::lround(srgb_encode(0.5f) * 65535.0f) & 0xff);  // low byte first
  }
}

TEST_F(VideoStream, FfmpegDecodesOurY4m444WithinTwoLevels) {
  REQUIRE_FFMPEG();
  const int w = 16, h = 8, frames = 3;
  const std::string y4m = file("a.y4m");
  {
    std::FILE* f = std::fopen(y4m.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    Y4mWriter writer(::fileno(f), w, h, 30, 1.0f);
    for (int i = 0; i < frames; ++i) writer.write_frame(pattern(w, h, i));
    writer.finish();
    std::fclose(f);
  }
  const std::string rgb = run_filter(
      "ffmpeg -v error -f yuv4mpegpipe -i - -vf scale=in_color_matrix=bt709:in_range=pc "
      "-f rawvideo -pix_fmt rgb24 -",
      slurp(y4m));
  ASSERT_EQ(rgb.size(), static_cast<std::size_t>(w * h * 3 * frames));
  int worst = 0;
  for (int i = 0; i < frames; ++i) {
    const Plane<V3f> p = pattern(w, h, i);
    for (std::size_t k = 0; k < p.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        const float lin = c == 0 ? p[k].x : c == 1 ? p[k].y : p[k].z;
        const int want = q8(srgb_encode(display_value(lin, 1.0f)));
        const int got = static_cast<std::uint8_t>(
            rgb[(static_cast<std::size_t>(i) * p.size() + k) * 3 +
                static_cast<std::size_t>(c)]);
        worst = std::max(worst, std::abs(want - got));
      }
  }
  EXPECT_LE(worst, 2);
  // ffprobe reads the header the way we mean it.
  const std::string probe = run_filter(
      "ffprobe -v error -show_entries "
      "stream=width,height,pix_fmt,color_range,r_frame_rate -of default=nw=1 -",
      slurp(y4m));
  EXPECT_NE(probe.find("width=16"), std::string::npos) << probe;
  EXPECT_NE(probe.find("pix_fmt=yuv444p"), std::string::npos) << probe;
  EXPECT_NE(probe.find("color_range=pc"), std::string::npos) << probe;
  EXPECT_NE(probe.find("r_frame_rate=30/1"), std::string::npos) << probe;
}

TEST_F(VideoStream, FfmpegReads420AndRaw) {
  REQUIRE_FFMPEG();
  const std::string y4m = file("b.y4m");
  {
    std::FILE* f = std::fopen(y4m.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    Y4mWriter writer(::fileno(f), 8, 4, 29.97, 1.0f, Chroma::C420);
    writer.write_frame(
        solid(8, 4, V3f(linear_of(0.5f), linear_of(0.5f), linear_of(0.5f))));
    writer.write_frame(solid(8, 4, V3f(1, 1, 1)));
    std::fclose(f);
  }
  const std::string probe = run_filter(
      "ffprobe -v error -count_frames -show_entries "
      "stream=pix_fmt,color_range,r_frame_rate,nb_read_frames -of default=nw=1 -",
      slurp(y4m));
  EXPECT_NE(probe.find("pix_fmt=yuv420p"), std::string::npos) << probe;
  EXPECT_NE(probe.find("color_range=pc"), std::string::npos) << probe;
  EXPECT_NE(probe.find("r_frame_rate=30000/1001"), std::string::npos) << probe;
  EXPECT_NE(probe.find("nb_read_frames=2"), std::string::npos) << probe;
  const std::string rgb = run_filter(
      "ffmpeg -v error -f yuv4mpegpipe -i - -vf scale=in_color_matrix=bt709:in_range=pc "
      "-f rawvideo -pix_fmt rgb24 -",
      slurp(y4m));
  ASSERT_EQ(rgb.size(), 2u * 8 * 4 * 3);
  EXPECT_NEAR(static_cast<std::uint8_t>(rgb[0]), 128, 1);
  EXPECT_NEAR(static_cast<std::uint8_t>(rgb[8 * 4 * 3]), 255, 1);
}

TEST_F(VideoStream, EncoderWritesMp4AndNoTemporaryFile) {
  REQUIRE_FFMPEG();
  const std::string out = file("walk.mp4");
  const int w = 33, h = 17, frames = 5;  // odd: padded on the encoder side
  {
    EncoderProcess enc(out, w, h, 30, 1.0f);
    EXPECT_EQ(enc.command().front(), "ffmpeg");
    for (int i = 0; i < frames; ++i) {
      enc.write_frame(pattern(w, h, i));
      EXPECT_FALSE(fs::exists(out)) << "the final name appears only when complete";
    }
    enc.finish();
  }
  ASSERT_TRUE(fs::exists(out));
  std::vector<std::string> names;
  for (auto& e : fs::directory_iterator(dir_))
    names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"walk.mp4"});
  const std::string probe = file("probe.txt");
  ASSERT_EQ(
      std::system(
          ("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
           "stream=codec_name,width,height,nb_read_frames,pix_fmt -of default=nw=1 '" +
           out + "' > '" + probe + "'")
              .c_str()),
      0);
  const std::string p = slurp(probe);
  EXPECT_NE(p.find("codec_name=h264"), std::string::npos) << p;
  EXPECT_NE(p.find("width=34"), std::string::npos) << p;
  EXPECT_NE(p.find("height=18"), std::string::npos) << p;
  EXPECT_NE(p.find("nb_read_frames=5"), std::string::npos) << p;
  EXPECT_NE(p.find("pix_fmt=yuv420p"), std::string::npos) << p;
}

TEST_F(VideoStream, EncoderDestroyedUnfinishedLeavesNothing) {
  REQUIRE_FFMPEG();
  const std::string out = file("cut.mp4");
  {
    EncoderProcess enc(out, 16, 16, 30);
    enc.write_frame(pattern(16, 16, 0));
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(VideoStream, ReaderClosingThePipeEarlyIsAnError) {
  // A reader that takes 100 bytes and exits: our writes meet EPIPE, not a fatal SIGPIPE.
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(fds[0], 0);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execlp("head", "head", "-c", "100", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[0]);
  try {
    Y4mWriter w(fds[1], 64, 64, 30);
    for (int i = 0; i < 1000; ++i) w.write_frame(pattern(64, 64, i % 5));
    FAIL() << "no error after 1000 frames";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the reader of stdout closed the pipe after"),
              std::string::npos)
        << e.what();
  }
  ::close(fds[1]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  // Raw video too.
  ASSERT_EQ(::pipe(fds), 0);
  ::close(fds[0]);
  RawVideoWriter raw(fds[1], 8, 8);
  try {
    raw.write_frame(pattern(8, 8, 0));
    FAIL() << "write to a pipe with no reader succeeded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("closed the pipe after 0 frames"),
              std::string::npos)
        << e.what();
  }
  ::close(fds[1]);
}

TEST_F(VideoStream, MissingEncoderIsAnError) {
  const std::string out = file("x.mp4");
  try {
    EncoderProcess enc(out, 16, 16, 30, 1.0f, "wt-no-such-ffmpeg");
    FAIL() << "spawned a missing program";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("wt-no-such-ffmpeg"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(VideoStream, FailingEncoderIsAnError) {
  REQUIRE_FFMPEG();
  {
    const std::string out = (dir_ / "no-such-folder" / "v.mp4").string();
    try {
      EncoderProcess enc(out, 16, 16, 30);
      for (int i = 0; i < 50; ++i) enc.write_frame(pattern(16, 16, i % 5));
      enc.finish();
      FAIL() << "encoding into a missing folder succeeded";
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(out), std::string::npos) << m;
      EXPECT_NE(m.find("ffmpeg"), std::string::npos) << m;
    }
    EXPECT_TRUE(fs::is_empty(dir_));
  }
  const fs::path locked = dir_ / "locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(locked.c_str(), W_OK) == 0) return;  // root: permissions are not enforced
  const std::string out = (locked / "v.mp4").string();
  try {
    EncoderProcess enc(out, 16, 16, 30);
    for (int i = 0; i < 50; ++i) enc.write_frame(pattern(16, 16, i % 5));
    enc.finish();
    FAIL() << "encoding into an unwritable folder succeeded";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(out), std::string::npos) << m;
    EXPECT_NE(m.find("ffmpeg"), std::string::npos) << m;
  }
  EXPECT_TRUE(fs::is_empty(locked));
}

}  // namespace
}  // namespace wt
