#pragma once
// Runs a program as a user would and records what it did: exit status or signal, its
// stdout and stderr apart, and whether it had to be killed at the deadline (a hang). The
// child may get a file-size limit (RLIMIT_FSIZE with SIGXFSZ ignored: a full disk as the
// writes see it, EFBIG), extra environment, and a stdout that is closed after some bytes
// (a reader that went away).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

namespace wt::testing {

struct ProcessOptions {
  double timeout_seconds = 60;
  long long file_size_limit = -1;                        // bytes; < 0: none
  std::vector<std::pair<std::string, std::string>> env;  // set in the child
  long long close_stdout_after = -1;  // bytes read before closing; < 0: read all
  bool discard_stdout = false;        // stdout to /dev/null (a long video stream)
};

inline ProcessOptions with_timeout(double seconds) {
  ProcessOptions o;
  o.timeout_seconds = seconds;
  return o;
}

struct ProcessResult {
  int status = -1;         // exit status, -1 when killed by a signal
  int signal = 0;          // the signal that ended it, 0 when it exited
  bool timed_out = false;  // killed at the deadline
  double seconds = 0;
  long long peak_rss_bytes = 0;  // the child's, from wait4 (ru_maxrss)
  std::string out, err;
  bool exited(int code) const { return !timed_out && signal == 0 && status == code; }
  std::string describe() const {
    return "status " + std::to_string(status) +
           (signal ? ", signal " + std::to_string(signal) : std::string()) +
           (timed_out ? ", timed out" : "") + "\nstderr:\n" + err;
  }
};

inline ProcessResult run_process(const std::vector<std::string>& argv,
                                 const ProcessOptions& options = {}) {
  ProcessResult r;
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0 || ::pipe(err_pipe) != 0) return r;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) return r;
  if (pid == 0) {
    if (options.discard_stdout) {
      const int null_fd = ::open("/dev/null", O_WRONLY);
      ::dup2(null_fd, out_pipe[1]);
      ::close(null_fd);
    }
    ::dup2(out_pipe[1], 1);
    ::dup2(err_pipe[1], 2);
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) ::close(fd);
    for (const auto& [name, value] : options.env)
      ::setenv(name.c_str(), value.c_str(), 1);
    if (options.file_size_limit >= 0) {
      // An ignored SIGXFSZ survives exec: writes past the limit fail with EFBIG.
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit lim{static_cast<rlim_t>(options.file_size_limit),
                       static_cast<rlim_t>(options.file_size_limit)};
      ::setrlimit(RLIMIT_FSIZE, &lim);
    }
    ::signal(SIGPIPE, SIG_DFL);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (options.close_stdout_after == 0) {  // a reader gone before the first byte
    ::close(out_pipe[0]);
    out_pipe[0] = -1;
  }
  // The test process must survive a write to a pipe the child closed; it never writes.
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  const auto deadline = start + std::chrono::duration<double>(options.timeout_seconds);
  int open = out_pipe[0] < 0 ? 1 : 2;
  char buf[65536];
  while (open > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {
      r.timed_out = true;
      ::kill(pid, SIGKILL);
      break;
    }
    if (::poll(fds, 2, static_cast<int>(left)) < 0) continue;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) (i == 0 ? r.out : r.err).append(buf, static_cast<std::size_t>(n));
      const bool stop_reading =
          i == 0 && options.close_stdout_after >= 0 &&
          static_cast<long long>(r.out.size()) >= options.close_stdout_after;
      if (n <= 0 || stop_reading) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open;
      }
    }
  }
  for (const pollfd& p : fds)
    if (p.fd >= 0) ::close(p.fd);
  int st = 0;
  rusage usage{};
  ::wait4(pid, &st, 0, &usage);
  r.peak_rss_bytes = static_cast<long long>(usage.ru_maxrss) * 1024;
  r.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFEXITED(st)) r.status = WEXITSTATUS(st);
  if (WIFSIGNALED(st)) r.signal = WTERMSIG(st);
  return r;
}

}  // namespace wt::testing
