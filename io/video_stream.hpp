#pragma once
// Video streams for encoders (ARCHITECTURE.md, "Output"): yuv4mpeg2 (y4m) or raw RGB on a
// file descriptor (stdout, a pipe), or into an `ffmpeg` child process that writes a video
// file. Every sink applies the display model of INTERFACE.md: display value =
// clamp(exposure x linear RGB, 0, 1) per channel, and the bytes hold its sRGB encoding.
//
// Writes never kill the process with SIGPIPE: SIGPIPE is blocked around each write (for
// the calling thread only; a SIGPIPE the write raised is consumed), and EPIPE becomes a
// wt::Error saying how many whole frames had been sent. Each frame is written fully
// (partial writes and EINTR are retried), so the frames a reader got are whole.
#include "engine/frame/plane.hpp"
#include "engine/util/vector.hpp"

#include <sys/types.h>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace wt {

class VideoSink {
 public:
  virtual ~VideoSink() = default;
  // Throws wt::Error when the frame size differs from the stream's or the write fails.
  virtual void write_frame(const Plane<V3f>& linear_rgb) = 0;
  // Ends the stream (for an encoder: waits for it and checks its result).
  virtual void finish() = 0;
};

// A frame rate as the ratio y4m headers hold: integers -> N:1, the NTSC rates
// (N x 1000/1001, e.g. 29.97, 23.976, 59.94) -> N*1000:1001, anything else to 1/1000
// (reduced). Throws wt::Error for rates that are not finite and positive.
struct FrameRate {
  std::int64_t num = 30;
  std::int64_t den = 1;
};
FrameRate frame_rate_ratio(double fps);

// Full-range 8-bit Y'CbCr of one pixel, from the sRGB-encoded display values R'G'B' in
// [0, 1] with the BT.709 matrix:
//   Y' = 0.2126 R' + 0.7152 G' + 0.0722 B'
//   Cb = (B' - Y') / 1.8556,  Cr = (R' - Y') / 1.5748        (each in [-0.5, 0.5])
//   Y8 = round(255 Y'),  Cb8 = round(128 + 255 Cb),  Cr8 = round(128 + 255 Cr)
// clamped to 0..255 (so Cb8/Cr8 of +0.5 give 255). This is what ffmpeg's swscale reads
// as "bt709, pc (full) range". Display white -> (255, 128, 128), black -> (0, 128, 128).
struct YCbCr8 {
  std::uint8_t y, cb, cr;
};
YCbCr8 ycbcr709_full(float r, float g, float b);

enum class Chroma {
  C444,  // no chroma subsampling (the default of INTERFACE.md)
  C420,  // 2x2 subsampling, chroma sited in the centre of each 2x2 block (C420jpeg)
};

// yuv4mpeg2, 8 bits, full range, progressive, square pixels. Header:
//   YUV4MPEG2 W<w> H<h> F<num>:<den> Ip A1:1 C444 XYSCSS=444 XCOLORRANGE=FULL
//   (4:2:0: C420jpeg XYSCSS=420JPEG)
// then per frame "FRAME\n" and the Y, Cb, Cr planes. The 4:2:0 chroma is the average of
// each 2x2 block of full-resolution Cb/Cr, so 4:2:0 needs even sizes: odd ones throw
// wt::Error naming the size. The header is written by the first write_frame (or by finish
// when no frame was written). `fd` is not closed; `reader` names the other end of the
// pipe in error messages.
class Y4mWriter final : public VideoSink {
 public:
  Y4mWriter(int fd, int width, int height, double fps, float exposure = 1.0f,
            Chroma chroma = Chroma::C444, std::string reader = "the reader of stdout");
  void write_frame(const Plane<V3f>& linear_rgb) override;
  void finish() override;

  std::string header() const;       // with its final '\n'
  std::size_t frame_bytes() const;  // including "FRAME\n"
  long frames_written() const { return frames_; }

 private:
  int fd_;
  int width_, height_;
  FrameRate rate_;
  float exposure_;
  Chroma chroma_;
  std::string reader_;
  bool header_written_ = false;
  long frames_ = 0;
  std::vector<std::uint8_t> buffer_;
  std::vector<float> cb_, cr_;  // full-resolution chroma before 2x2 averaging
};

// Raw interleaved RGB with no header: the sRGB-encoded display values, 8 bits
// (ffmpeg -pix_fmt rgb24) or 16 bits little-endian (-pix_fmt rgb48le) per channel.
class RawVideoWriter final : public VideoSink {
 public:
  enum class Format { Rgb24, Rgb48le };
  RawVideoWriter(int fd, int width, int height, float exposure = 1.0f,
                 Format format = Format::Rgb24,
                 std::string reader = "the reader of stdout");
  void write_frame(const Plane<V3f>& linear_rgb) override;
  void finish() override;

  std::size_t frame_bytes() const;
  long frames_written() const { return frames_; }

 private:
  int fd_;
  int width_, height_;
  float exposure_;
  Format format_;
  std::string reader_;
  long frames_ = 0;
  std::vector<std::uint8_t> buffer_;
};

// An ffmpeg child process fed 4:4:4 full-range y4m on its stdin, encoding H.264 (libx264,
// yuv420p, BT.709, CRF 18) into `path` (the container follows the extension, e.g. .mp4,
// .mkv). Odd sizes are padded by one black row/column on the encoder side (yuv420p needs
// even sizes). ffmpeg writes to a temporary name in the same folder
// ("."+name+".<pid>.tmp"
// + extension), renamed to `path` by a successful finish(); on failure, or when the
// object is destroyed without finish(), the temporary file is removed. ffmpeg's stderr is
// kept and its last lines go into the wt::Error message when it fails. `program` is the
// encoder executable, looked up in PATH.
class EncoderProcess final : public VideoSink {
 public:
  EncoderProcess(std::string path, int width, int height, double fps,
                 float exposure = 1.0f, std::string program = "ffmpeg");
  ~EncoderProcess() override;
  EncoderProcess(const EncoderProcess&) = delete;
  EncoderProcess& operator=(const EncoderProcess&) = delete;

  void write_frame(const Plane<V3f>& linear_rgb) override;
  void finish() override;

  // The argument vector given to the child (argv[0] = program).
  const std::vector<std::string>& command() const { return argv_; }
  const std::string& temporary_path() const { return tmp_path_; }

 private:
  // Removes the temporary file and throws, adding ffmpeg's exit status and its stderr.
  [[noreturn]] void fail(const std::string& what, int status);
  int wait_child();      // -> exit status, 128 + signal, or -1
  int wait_for_child();  // closes the pipe first (end of stream), then waits
  std::string log_tail() const;

  std::string path_, tmp_path_, program_;
  int width_, height_;
  std::vector<std::string> argv_;
  pid_t pid_ = -1;
  int pipe_fd_ = -1;
  int log_fd_ = -1;
  bool done_ = false;
  std::unique_ptr<Y4mWriter> y4m_;
};

}  // namespace wt
