#pragma once
// A child process whose cost is its own: the wall clock around it and the kernel's
// account of its CPU time and peak resident set (wait4), for `walkthrough bench`.
#include <string>
#include <vector>

namespace wt {

struct ChildRun {
  int exit_status = -1;  // the exit code, or 128 + the signal that ended it
  double wall_seconds = 0;
  double cpu_seconds = 0;     // user + system
  double peak_rss_bytes = 0;  // ru_maxrss
};

// Runs program (found on PATH when it has no '/') with args (args[0] is its name) and
// waits for it; its stdout and stderr are ours. Throws wt::Error when it cannot be
// started.
ChildRun run_child(const std::string& program, const std::vector<std::string>& args);

// The path of the running executable (/proc/self/exe), so that children are this build.
std::string self_executable();

// Whether program is an executable file on PATH.
bool on_path(const std::string& program);

}  // namespace wt
