#include "io/file_fingerprint.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "engine/util/error.hpp"

namespace wt {

namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("'" + path + "': cannot be read");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error("'" + path + "': cannot be read");
  return bytes;
}

// A large file (a texture image) hashed a block at a time, not held whole.
std::uint64_t streamed_hash(const std::string& path, std::uint64_t h) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("'" + path + "': cannot be read");
  std::string block(std::size_t{1} << 20, '\0');
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    h = content_hash(std::string_view(block.data(), static_cast<std::size_t>(in.gcount())), h);
  }
  if (in.bad()) throw Error("'" + path + "': cannot be read");
  return h;
}

}  // namespace

std::uint64_t file_hash(const std::string& path) { return content_hash(read_all(path)); }

std::uint64_t obj_scene_hash(const std::string& obj_path) {
  const std::string obj = read_all(obj_path);
  std::uint64_t h = content_hash(obj);
  const std::filesystem::path folder = std::filesystem::path(obj_path).parent_path();
  std::istringstream lines(obj);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword) || keyword != "mtllib") continue;
    std::string name;
    while (words >> name) {
      h = content_hash(name, h);
      const std::filesystem::path mtl = folder / name;
      std::error_code ec;
      if (!std::filesystem::is_regular_file(mtl, ec)) continue;
      const std::string text = read_all(mtl);
      h = content_hash(text, h);
      // The images of its texture maps change the pixels too (the name is the last word;
      // the reader's other readings of a name find the same files in practice).
      std::istringstream mtl_lines(text);
      std::string l;
      while (std::getline(mtl_lines, l)) {
        std::istringstream w(l);
        std::string key, word, last;
        if (!(w >> key) || key != "map_Kd") continue;
        while (w >> word) last = word;
        const std::filesystem::path image = folder / last;
        if (!last.empty() && std::filesystem::is_regular_file(image, ec))
          h = streamed_hash(image.string(), h);
      }
    }
  }
  return h;
}

}  // namespace wt
