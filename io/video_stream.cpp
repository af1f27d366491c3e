#include "io/video_stream.hpp"

#include "engine/frame/display.hpp"
#include "engine/util/error.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <numeric>

namespace wt {

namespace {

std::string size_text(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

void check_size(const char* what, int w, int h) {
  if (w <= 0 || h <= 0)
    throw Error(std::string(what) + ": invalid frame size " + size_text(w, h));
}

void check_frame(const char* what, const Plane<V3f>& frame, int w, int h) {
  if (frame.width() != w || frame.height() != h)
    throw Error(std::string(what) + ": frame of " +
                size_text(frame.width(), frame.height()) + " in a stream of " +
                size_text(w, h));
}

std::string frames_text(long n) {
  return std::to_string(n) + (n == 1 ? " frame" : " frames");
}

// Writes all of [data, data + size) to fd. SIGPIPE is blocked for this thread while
// writing; one raised by these writes is consumed so it is never delivered later.
void write_all(int fd, const std::uint8_t* data, std::size_t size,
               const std::string& reader, long frames) {
  sigset_t pipe_set, old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  sigset_t pending;
  sigpending(&pending);
  const bool was_pending = sigismember(&pending, SIGPIPE) == 1;

  int error = 0;
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  if (error == EPIPE && !was_pending) {
    const timespec zero{0, 0};
    while (sigtimedwait(&pipe_set, nullptr, &zero) < 0 && errno == EINTR) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);

  if (error == EPIPE)
    throw Error(reader + " closed the pipe after " + frames_text(frames));
  if (error != 0)
    throw Error("writing video to " + reader + " failed after " + frames_text(frames) +
                ": " + std::strerror(error));
}

std::uint8_t quantize8(float v) {  // v in [0, 1] (or slightly out, clamped)
  const long q = std::lround(v * 255.0f);
  return static_cast<std::uint8_t>(std::clamp(q, 0L, 255L));
}

float encoded(float linear, float exposure) {
  return srgb_encode(display_value(linear, exposure));
}

constexpr float kr = 0.2126f, kg = 0.7152f, kb = 0.0722f;

}  // namespace

FrameRate frame_rate_ratio(double fps) {
  if (!std::isfinite(fps) || fps <= 0.0 || fps > 1e6)
    throw Error("invalid frame rate " + std::to_string(fps) + " (must be positive)");
  const double rounded = std::round(fps);
  if (std::abs(fps - rounded) < 1e-6) return {static_cast<std::int64_t>(rounded), 1};
  const double ntsc = std::round(fps * 1.001);
  if (std::abs(fps - ntsc * 1000.0 / 1001.0) < 0.5e-3 * ntsc / 30.0 + 1e-9)
    return {static_cast<std::int64_t>(ntsc) * 1000, 1001};
  std::int64_t num = std::llround(fps * 1000.0);
  std::int64_t den = 1000;
  if (num == 0) num = 1;
  const std::int64_t g = std::gcd(num, den);
  return {num / g, den / g};
}

YCbCr8 ycbcr709_full(float r, float g, float b) {
  const float y = kr * r + kg * g + kb * b;
  const float cb = (b - y) / (2.0f * (1.0f - kb));
  const float cr = (r - y) / (2.0f * (1.0f - kr));
  return {quantize8(y), quantize8(cb + 128.0f / 255.0f), quantize8(cr + 128.0f / 255.0f)};
}

// --- Y4mWriter
// ---------------------------------------------------------------------------

Y4mWriter::Y4mWriter(int fd, int width, int height, double fps, float exposure,
                     Chroma chroma, std::string reader)
    : fd_(fd),
      width_(width),
      height_(height),
      rate_(frame_rate_ratio(fps)),
      exposure_(exposure),
      chroma_(chroma),
      reader_(std::move(reader)) {
  check_size("y4m", width, height);
  if (chroma == Chroma::C420 && (width % 2 != 0 || height % 2 != 0))
    throw Error("y4m 4:2:0 needs an even width and height; " + size_text(width, height) +
                " is odd (use 4:4:4 or an even size)");
}

std::string Y4mWriter::header() const {
  std::string h = "YUV4MPEG2 W" + std::to_string(width_) + " H" +
                  std::to_string(height_) + " F" + std::to_string(rate_.num) + ":" +
                  std::to_string(rate_.den) + " Ip A1:1";
  h += chroma_ == Chroma::C444 ? " C444 XYSCSS=444" : " C420jpeg XYSCSS=420JPEG";
  h += " XCOLORRANGE=FULL\n";
  return h;
}

std::size_t Y4mWriter::frame_bytes() const {
  const std::size_t luma =
      static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  const std::size_t chroma = chroma_ == Chroma::C444 ? luma : luma / 4;
  return 6 + luma + 2 * chroma;
}

void Y4mWriter::write_frame(const Plane<V3f>& linear_rgb) {
  check_frame("y4m", linear_rgb, width_, height_);
  const std::size_t n =
      static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  std::size_t at = 0;
  if (!header_written_) {
    const std::string h = header();
    buffer_.assign(h.begin(), h.end());
    at = h.size();
  } else {
    buffer_.clear();
  }
  buffer_.resize(at + frame_bytes());
  static const char frame_tag[] = "FRAME\n";
  std::memcpy(buffer_.data() + at, frame_tag, 6);
  std::uint8_t* yp = buffer_.data() + at + 6;
  std::uint8_t* cbp = yp + n;

  if (chroma_ == Chroma::C444) {
    std::uint8_t* crp = cbp + n;
    for (std::size_t i = 0; i < n; ++i) {
      const V3f& c = linear_rgb[i];
      const YCbCr8 q = ycbcr709_full(encoded(c.x, exposure_), encoded(c.y, exposure_),
                                     encoded(c.z, exposure_));
      yp[i] = q.y;
      cbp[i] = q.cb;
      crp[i] = q.cr;
    }
  } else {
    cb_.resize(n);
    cr_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const V3f& c = linear_rgb[i];
      const float r = encoded(c.x, exposure_), g = encoded(c.y, exposure_),
                  b = encoded(c.z, exposure_);
      const float y = kr * r + kg * g + kb * b;
      yp[i] = quantize8(y);
      cb_[i] = (b - y) / (2.0f * (1.0f - kb));
      cr_[i] = (r - y) / (2.0f * (1.0f - kr));
    }
    const int cw = width_ / 2, ch = height_ / 2;
    std::uint8_t* crp = cbp + static_cast<std::size_t>(cw) * static_cast<std::size_t>(ch);
    const std::size_t w = static_cast<std::size_t>(width_);
    for (int y = 0; y < ch; ++y)
      for (int x = 0; x < cw; ++x) {
        const std::size_t i =
            (2 * static_cast<std::size_t>(y)) * w + 2 * static_cast<std::size_t>(x);
        const float cb = 0.25f * (cb_[i] + cb_[i + 1] + cb_[i + w] + cb_[i + w + 1]);
        const float cr = 0.25f * (cr_[i] + cr_[i + 1] + cr_[i + w] + cr_[i + w + 1]);
        const std::size_t o = static_cast<std::size_t>(y) * static_cast<std::size_t>(cw) +
                              static_cast<std::size_t>(x);
        cbp[o] = quantize8(cb + 128.0f / 255.0f);
        crp[o] = quantize8(cr + 128.0f / 255.0f);
      }
  }
  write_all(fd_, buffer_.data(), buffer_.size(), reader_, frames_);
  header_written_ = true;
  ++frames_;
}

void Y4mWriter::finish() {
  if (!header_written_) {
    const std::string h = header();
    write_all(fd_, reinterpret_cast<const std::uint8_t*>(h.data()), h.size(), reader_,
              frames_);
    header_written_ = true;
  }
}

// --- RawVideoWriter
// ----------------------------------------------------------------------

RawVideoWriter::RawVideoWriter(int fd, int width, int height, float exposure,
                               Format format, std::string reader)
    : fd_(fd),
      width_(width),
      height_(height),
      exposure_(exposure),
      format_(format),
      reader_(std::move(reader)) {
  check_size("raw video", width, height);
}

std::size_t RawVideoWriter::frame_bytes() const {
  return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) *
         (format_ == Format::Rgb24 ? 3 : 6);
}

void RawVideoWriter::write_frame(const Plane<V3f>& linear_rgb) {
  check_frame("raw video", linear_rgb, width_, height_);
  buffer_.resize(frame_bytes());
  const std::size_t n = linear_rgb.size();
  std::uint8_t* out = buffer_.data();
  const Srgb8& srgb8 = Srgb8::table();
  for (std::size_t i = 0; i < n; ++i) {
    const V3f& c = linear_rgb[i];
    const float d[3] = {display_value(c.x, exposure_), display_value(c.y, exposure_),
                        display_value(c.z, exposure_)};
    for (float v : d) {
      if (format_ == Format::Rgb24) {
        *out++ = static_cast<std::uint8_t>(srgb8.code(v));
      } else {
        const long q = std::clamp(std::lround(srgb_encode(v) * 65535.0f), 0L, 65535L);
        *out++ = static_cast<std::uint8_t>(q & 0xff);
        *out++ = static_cast<std::uint8_t>(q >> 8);
      }
    }
  }
  write_all(fd_, buffer_.data(), buffer_.size(), reader_, frames_);
  ++frames_;
}

void RawVideoWriter::finish() {}

}  // namespace wt
