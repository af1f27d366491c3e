#include "io/atomic_file.hpp"

#include "engine/util/error.hpp"

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace wt {

namespace fs = std::filesystem;

static std::string temporary_name(const std::string& final_path) {
  const fs::path p(final_path);
  return (p.parent_path() /
          ("." + p.filename().string() + ".tmp" + std::to_string(::getpid())))
      .string();
}

void write_atomically(const std::string& final_path,
                      const std::function<void(const std::string&)>& write) {
  const std::string tmp = temporary_name(final_path);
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
