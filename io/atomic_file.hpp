#pragma once
// Files appear under their final name only when complete: each is written under a
// temporary name in the same folder and renamed (rename is atomic within a file system).
#include <functional>
#include <string>
#include <vector>

namespace wt {

// Calls write(temporary_path), then renames it to final_path. On any failure the
// temporary file is removed and wt::Error is thrown naming final_path.
void write_atomically(const std::string& final_path,
                      const std::function<void(const std::string&)>& write);

// Removes the temporary files of the writes in progress. Async-signal-safe (it only
// reads fixed slots and calls unlink): for a handler that aborts the program, so that
// nothing half-written is left behind.
void remove_files_in_progress() noexcept;

// Folders a run created for its output: remove_files_in_progress() removes them too when
// they are empty (rmdir is async-signal-safe and refuses a folder with files), so an
// abort before the first frame leaves no empty folder. Deepest first; at most 8 kept.
void remove_folders_on_abort(const std::vector<std::string>& folders) noexcept;
void forget_folders_on_abort() noexcept;

// Throws wt::Error when a file cannot be created in the folder of `path`.
void check_writable_folder(const std::string& path);

}  // namespace wt
