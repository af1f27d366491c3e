// EncoderProcess: an ffmpeg child fed y4m through a pipe on its stdin.
#include "engine/util/error.hpp"
#include "io/video_stream.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

extern char** environ;

namespace wt {

namespace fs = std::filesystem;

namespace {

std::string temporary_name(const std::string& path) {
  const fs::path p(path);
  const std::string name = "." + p.filename().string() + "." +
                           std::to_string(::getpid()) + ".tmp" + p.extension().string();
  return (p.parent_path() / name).string();
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

}  // namespace

EncoderProcess::EncoderProcess(std::string path, int width, int height, double fps,
                               float exposure, std::string program)
    : path_(std::move(path)),
      tmp_path_(temporary_name(path_)),
      program_(std::move(program)),
      width_(width),
      height_(height) {
  if (path_.empty()) throw Error("encoder: empty output file name");
  if (width <= 0 || height <= 0)
    throw Error("encoder: invalid frame size " + std::to_string(width) + "x" +
                std::to_string(height));
  const FrameRate rate = frame_rate_ratio(fps);
  // The stream is 4:4:4 full range BT.709; ffmpeg converts it to limited-range 4:2:0
  // (what players expect), padding odd sizes to even ones with black, and tags the output
  // BT.709 with the sRGB transfer.
  argv_ = {program_,
           "-hide_banner",
           "-nostats",
           "-loglevel",
           "error",
           "-y",
           "-f",
           "yuv4mpegpipe",
           "-i",
           "pipe:0",
           "-vf",
           "scale=in_range=pc:out_range=tv:in_color_matrix=bt709:out_color_matrix=bt709,"
           "pad=ceil(iw/2)*2:ceil(ih/2)*2,format=yuv420p",
           "-c:v",
           "libx264",
           "-preset",
           "medium",
           "-crf",
           "18",
           "-pix_fmt",
           "yuv420p",
           "-colorspace",
           "bt709",
           "-color_primaries",
           "bt709",
           "-color_trc",
           "iec61966-2-1",
           "-color_range",
           "tv",
           "-r",
           std::to_string(rate.num) + "/" + std::to_string(rate.den),
           tmp_path_};

  // ffmpeg's stderr goes to an unlinked temporary file, read back when it fails.
  std::string log_template = (fs::temp_directory_path() / "wt-encoder-XXXXXX").string();
  log_fd_ = ::mkostemp(log_template.data(), O_CLOEXEC);
  if (log_fd_ < 0)
    throw Error("encoder: cannot create a log file: " +
                std::string(std::strerror(errno)));
  ::unlink(log_template.c_str());

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    close_fd(log_fd_);
    throw Error("encoder: cannot create a pipe: " + std::string(std::strerror(errno)));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);  // dup2 clears close-on-exec
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY,
                                   0);  // our stdout may carry a stream
  posix_spawn_file_actions_adddup2(&actions, log_fd_, 2);
  // The child starts with SIGPIPE at its default disposition whatever ours is.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);

  std::vector<char*> args;
  for (auto& a : argv_) args.push_back(a.data());
  args.push_back(nullptr);
  const int rc =
      ::posix_spawnp(&pid_, program_.c_str(), &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(fds[0]);
  if (rc != 0) {
    pid_ = -1;
    ::close(fds[1]);
    close_fd(log_fd_);
    throw Error(
        "encoder: cannot run '" + program_ + "' (" + std::strerror(rc) + ")" +
        (rc == ENOENT ? "; is ffmpeg installed (tools/setup.sh installs it)?" : ""));
  }
  pipe_fd_ = fds[1];
  y4m_ = std::make_unique<Y4mWriter>(pipe_fd_, width, height, fps, exposure, Chroma::C444,
                                     "the encoder (" + program_ + ")");
}

EncoderProcess::~EncoderProcess() {
  if (pid_ > 0) {
    // Not finished: the file would be incomplete, so stop ffmpeg and drop its output.
    close_fd(pipe_fd_);
    ::kill(pid_, SIGTERM);
    wait_child();
  }
  close_fd(pipe_fd_);
  close_fd(log_fd_);
  if (!done_) {
    std::error_code ec;
    fs::remove(tmp_path_, ec);
  }
}

int EncoderProcess::wait_child() {
  if (pid_ <= 0) return -1;
  int status = 0;
  pid_t r;
  while ((r = ::waitpid(pid_, &status, 0)) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (r < 0) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string EncoderProcess::log_tail() const {
  if (log_fd_ < 0) return {};
  const off_t size = ::lseek(log_fd_, 0, SEEK_END);
  if (size <= 0) return {};
  const off_t keep = size < 600 ? size : 600;
  std::string text(static_cast<std::size_t>(keep), '\0');
  const ssize_t n = ::pread(log_fd_, text.data(), text.size(), size - keep);
  if (n <= 0) return {};
  text.resize(static_cast<std::size_t>(n));
  while (!text.empty() &&
         (text.back() == '\n' || text.back() == '\r' || text.back() == ' '))
    text.pop_back();
  for (char& c : text)
    if (c == '\n') c = ' ';
  return text;
}

int EncoderProcess::wait_for_child() {
  close_fd(pipe_fd_);
  return wait_child();
}

void EncoderProcess::fail(const std::string& what, int status) {
  close_fd(pipe_fd_);
  std::string msg = what;
  if (status > 128)
    msg += "; " + program_ + " was killed by signal " + std::to_string(status - 128);
  else if (status > 0)
    msg += "; " + program_ + " exited with status " + std::to_string(status);
  const std::string tail = log_tail();
  if (!tail.empty()) msg += ": " + tail;
  std::error_code ec;
  fs::remove(tmp_path_, ec);
  done_ = true;  // nothing more to do, and nothing left to rename
  throw Error(msg);
}

void EncoderProcess::write_frame(const Plane<V3f>& linear_rgb) {
  if (pid_ <= 0 || !y4m_)
    throw Error("encoder for " + path_ + ": write after the stream ended");
  if (linear_rgb.width() != width_ || linear_rgb.height() != height_)
    throw Error("encoder for " + path_ + ": frame of " +
                std::to_string(linear_rgb.width()) + "x" +
                std::to_string(linear_rgb.height()) + " in a stream of " +
                std::to_string(width_) + "x" + std::to_string(height_));
  try {
    y4m_->write_frame(linear_rgb);
  } catch (const Error& e) {
    fail("encoding " + path_ + " failed: " + e.what(), wait_for_child());
  }
}

void EncoderProcess::finish() {
  if (pid_ <= 0 || !y4m_)
    throw Error("encoder for " + path_ + ": finish after the stream ended");
  try {
    y4m_->finish();
  } catch (const Error& e) {
    fail("encoding " + path_ + " failed: " + e.what(), wait_for_child());
  }
  const int status = wait_for_child();
  // ffmpeg runs at -loglevel error and exits 0 even when it could not write the file's
  // end (a full disk): anything in its log is a failure.
  if (status != 0 || !log_tail().empty())
    fail("encoding " + path_ + " failed after " + std::to_string(y4m_->frames_written()) +
             " frames",
         status);
  std::error_code ec;
  fs::rename(tmp_path_, path_, ec);
  if (ec) {
    fs::remove(tmp_path_, ec);
    done_ = true;
    throw Error("cannot rename the encoded video to " + path_ + ": " + ec.message());
  }
  done_ = true;
}

}  // namespace wt
