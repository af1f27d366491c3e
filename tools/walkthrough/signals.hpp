#pragma once
// SIGINT / SIGTERM ask the run to stop after the frame in progress; files are only ever
// renamed into place whole, so what is on disk stays valid.
#include <atomic>

namespace wt {

void install_stop_signals();
bool stop_requested();
int stop_signal();  // the signal that asked, or 0

}  // namespace wt
