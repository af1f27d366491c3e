#include "tools/walkthrough/signals.hpp"

#include <unistd.h>

#include <csignal>
#include <cstring>

#include "io/atomic_file.hpp"

namespace wt {

namespace {
volatile std::sig_atomic_t g_signal = 0;

void say(const char* text) {
  // write(2) is async-signal-safe; a short write of a message is not worth a retry.
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, text, std::strlen(text));
}

void on_signal(int sig) {
  if (g_signal == 0) {
    g_signal = sig;
    say("\nwalkthrough: stopping after the frame in progress (again to abort)\n");
    return;
  }
  say("walkthrough: aborted; frames already written are whole, unfinished ones removed\n");
  remove_files_in_progress();
  ::_exit(128 + sig);
}
}  // namespace

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() { return g_signal != 0; }
int stop_signal() { return static_cast<int>(g_signal); }

}  // namespace wt
