#pragma once
// The first SIGINT / SIGTERM asks the run to stop after the frame in progress (it says
// so on stderr); the second aborts at once, removing the temporary files of the writes
// in progress. Files are only ever renamed into place whole, so what is on disk under a
// frame's name stays valid either way.
#include <atomic>

namespace wt {

void install_stop_signals();
bool stop_requested();
int stop_signal();  // the signal that asked, or 0

}  // namespace wt
