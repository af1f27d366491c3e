#include "tools/fuzz/fuzz_targets.hpp"

#include "engine/util/error.hpp"
#include "io/exr_io.hpp"
#include "io/obj_reader.hpp"
#include "io/path_reader.hpp"
#include "io/png_io.hpp"

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string_view>

namespace wt::fuzz {

namespace {

namespace fs = std::filesystem;

// One folder per process for the files the readers open by name, removed at exit.
struct Folder {
  Folder() : path(fs::temp_directory_path() / ("wt_fuzz_" + std::to_string(::getpid()))) {
    fs::create_directories(path);
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

const fs::path& folder() {
  static const Folder dir;
  return dir.path;
}

std::string write_file(const std::string& name, std::string_view bytes) {
  const fs::path p = folder() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return p.string();
}

std::string_view view(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The readers' warnings would flood the fuzzer's output.
struct QuietCerr {
  QuietCerr() : saved(std::cerr.rdbuf(nullptr)) {}
  ~QuietCerr() { std::cerr.rdbuf(saved); }
  std::streambuf* saved;
};

template <class F>
bool accepted(F f) {
  try {
    f();
    return true;
  } catch (const Error&) {
    return false;
  }
}

}  // namespace

bool obj(const std::uint8_t* data, std::size_t size) {
  const std::string_view all = view(data, size);
  const std::size_t cut = all.find(kMtlSeparator);
  fs::remove(folder() / "m.mtl");
  if (cut != std::string_view::npos)
    write_file("m.mtl", all.substr(cut + std::string_view(kMtlSeparator).size()));
  const std::string file = write_file("s.obj", all.substr(0, cut));
  QuietCerr quiet;
  return accepted([&] { read_obj(file, {}); });
}

bool path(const std::uint8_t* data, std::size_t size) {
  return accepted([&] { parse_path(std::string(view(data, size)), "fuzz.json"); });
}

bool exr(const std::uint8_t* data, std::size_t size) {
  const std::string file = write_file("f.exr", view(data, size));
  return accepted([&] { read_exr(file); });
}

bool png(const std::uint8_t* data, std::size_t size) {
  const std::string file = write_file("f.png", view(data, size));
  return accepted([&] { read_png(file); });
}

Target target(const std::string& name) {
  if (name == "obj") return &obj;
  if (name == "path") return &path;
  if (name == "exr") return &exr;
  if (name == "png") return &png;
  return nullptr;
}

}  // namespace wt::fuzz
