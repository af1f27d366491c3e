#include "tools/walkthrough/bench_child.hpp"

#include "engine/util/error.hpp"

#include <fcntl.h>
#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace wt {

ChildRun run_child(const std::string& program, const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // fork, not vfork or posix_spawn: a child sharing our address space would inherit our
  // high-water mark into its ru_maxrss at exec; a forked one starts from our current
  // resident set, which the trim keeps small.
  ::malloc_trim(0);
  int ready[2];  // closed by exec; a byte on it is the errno of a failed exec
  if (::pipe2(ready, O_CLOEXEC) != 0)
    throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(ready[0]), ::close(ready[1]);
    throw Error(std::string("cannot start '") + program + "': " + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(ready[0]);
    ::execvp(program.c_str(), argv.data());
    const int e = errno;
    [[maybe_unused]] const ssize_t n = ::write(ready[1], &e, sizeof e);
    ::_exit(127);
  }
  ::close(ready[1]);
  int exec_errno = 0;
  const ssize_t got = ::read(ready[0], &exec_errno, sizeof exec_errno);
  ::close(ready[0]);
  int status = 0;
  rusage ru{};
  while (::wait4(pid, &status, 0, &ru) < 0) {
    if (errno != EINTR)
      throw Error(std::string("waiting for '") + program + "': " + std::strerror(errno));
  }
  ChildRun r;
  r.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (got == static_cast<ssize_t>(sizeof exec_errno))
    throw Error(std::string("cannot run '") + program +
                "': " + std::strerror(exec_errno));
  r.exit_status = WIFEXITED(status)     ? WEXITSTATUS(status)
                  : WIFSIGNALED(status) ? 128 + WTERMSIG(status)
                                        : -1;
  r.cpu_seconds = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                  1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  r.peak_rss_bytes = static_cast<double>(ru.ru_maxrss) * 1024.0;  // Linux counts KiB
  return r;
}

std::string self_executable() {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw Error("cannot find this program's own file (/proc/self/exe): " + ec.message());
  return p.string();
}

bool on_path(const std::string& program) {
  if (program.find('/') != std::string::npos) return ::access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t from = 0;
  while (from <= dirs.size()) {
    const std::size_t to = std::min(dirs.find(':', from), dirs.size());
    const std::string dir = to > from ? dirs.substr(from, to - from) : ".";
    if (::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
    from = to + 1;
  }
  return false;
}

}  // namespace wt
