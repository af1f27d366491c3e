#include "io/atomic_file.hpp"

#include "engine/util/error.hpp"

#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace wt {

namespace fs = std::filesystem;

namespace {

// The temporary paths being written, in fixed slots that a signal handler can read: a
// slot's state is 0 free, 1 claimed (its path being copied), 2 holding a path.
constexpr int kSlots = 16;
constexpr std::size_t kPathBytes = 4096;
struct InProgress {
  std::atomic<int> state{0};
  char path[kPathBytes];
};
InProgress g_in_progress[kSlots];
static_assert(std::atomic<int>::is_always_lock_free);

// Registers `path` for the time of its write (an unregistered write, when all slots are
// taken or the path is too long, is only not cleaned up by an abort).
class Registration {
 public:
  explicit Registration(const std::string& path) {
    if (path.size() >= kPathBytes) return;
    for (InProgress& slot : g_in_progress) {
      int expected = 0;
      if (!slot.state.compare_exchange_strong(expected, 1)) continue;
      std::memcpy(slot.path, path.c_str(), path.size() + 1);
      slot.state.store(2);
      slot_ = &slot;
      return;
    }
  }
  ~Registration() {
    if (slot_) slot_->state.store(0);
  }
  Registration(const Registration&) = delete;
  Registration& operator=(const Registration&) = delete;

 private:
  InProgress* slot_ = nullptr;
};

}  // namespace

namespace {
// The run's created folders, for the same handler (state 2: holding a path).
constexpr int kFolderSlots = 8;
InProgress g_created_folders[kFolderSlots];
}  // namespace

void remove_folders_on_abort(const std::vector<std::string>& folders) noexcept {
  forget_folders_on_abort();
  int k = 0;
  for (const std::string& f : folders) {
    if (k == kFolderSlots) break;
    if (f.size() + 1 > kPathBytes) continue;
    InProgress& slot = g_created_folders[k++];
    slot.state.store(1);
    std::memcpy(slot.path, f.c_str(), f.size() + 1);
    slot.state.store(2);
  }
}

void forget_folders_on_abort() noexcept {
  for (InProgress& slot : g_created_folders) slot.state.store(0);
}

void remove_files_in_progress() noexcept {
  for (InProgress& slot : g_in_progress)
    if (slot.state.load() == 2) ::unlink(slot.path);
  for (InProgress& slot : g_created_folders)
    if (slot.state.load() == 2) ::rmdir(slot.path);
}

static std::string temporary_name(const std::string& final_path) {
  const fs::path p(final_path);
  return (p.parent_path() /
          ("." + p.filename().string() + ".tmp" + std::to_string(::getpid())))
      .string();
}

void write_atomically(const std::string& final_path,
                      const std::function<void(const std::string&)>& write) {
  const std::string tmp = temporary_name(final_path);
  const Registration registered(tmp);
  try {
    write(tmp);
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    throw Error("cannot write '" + final_path + "': " + e.what());
  }
  if (std::rename(tmp.c_str(), final_path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw Error("cannot write '" + final_path + "': " + std::strerror(err));
  }
}

void check_writable_folder(const std::string& path) {
  fs::path folder = fs::path(path).parent_path();
  if (folder.empty()) folder = ".";
  std::error_code ec;
  if (fs::exists(folder, ec) && !fs::is_directory(folder, ec))
    throw Error("output folder '" + folder.string() + "' is not a folder");
  if (!fs::is_directory(folder, ec))
    throw Error("output folder '" + folder.string() + "' does not exist");
  const std::string probe = temporary_name((folder / "probe").string());
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f)
    throw Error("output folder '" + folder.string() +
                "' is not writable: " + std::strerror(errno));
  std::fclose(f);
  std::remove(probe.c_str());
}

}  // namespace wt
