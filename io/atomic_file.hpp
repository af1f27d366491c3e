#pragma once
// Files appear under their final name only when complete: each is written under a
// temporary name in the same folder and renamed (rename is atomic within a file system).
#include <functional>
#include <string>

namespace wt {

// Calls write(temporary_path), then renames it to final_path. On any failure the
// temporary file is removed and wt::Error is thrown naming final_path.
void write_atomically(const std::string& final_path,
                      const std::function<void(const std::string&)>& write);

// Removes the temporary files of the writes in progress. Async-signal-safe (it only
// reads fixed slots and calls unlink): for a handler that aborts the program, so that
// nothing half-written is left behind.
void remove_files_in_progress() noexcept;

// Throws wt::Error when a file cannot be created in the folder of `path`.
void check_writable_folder(const std::string& path);

}  // namespace wt
