#include "io/light_cache_folder.hpp"

#include "engine/util/content_hash.hpp"
#include "engine/util/error.hpp"
#include "io/atomic_file.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string_view>
#include <utility>

namespace wt {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'W', 'T', 'L', 'I', 'G', 'H', 'T', '1'};

// Reads or writes the file's fields in order, hashing every byte (the trailer checks
// them all).
class Reader {
 public:
  explicit Reader(std::ifstream& in) : in_(in) {}
  bool bytes(void* p, std::size_t n) {
    if (!in_.read(static_cast<char*>(p), static_cast<std::streamsize>(n))) return false;
    hash_ = content_hash(std::string_view(static_cast<const char*>(p), n), hash_);
    return true;
  }
  template <class T>
  bool value(T& v) {
    return bytes(&v, sizeof(T));
  }
  std::uint64_t hash() const { return hash_; }

 private:
  std::ifstream& in_;
  std::uint64_t hash_ = content_hash("");
};

class Writer {
 public:
  explicit Writer(std::ofstream& out) : out_(out) {}
  void bytes(const void* p, std::size_t n) {
    out_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    hash_ = content_hash(std::string_view(static_cast<const char*>(p), n), hash_);
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof(T));
  }
  std::uint64_t hash() const { return hash_; }

 private:
  std::ofstream& out_;
  std::uint64_t hash_ = content_hash("");
};

}  // namespace

LightCacheFolder::LightCacheFolder(std::string folder) : folder_(std::move(folder)) {}

std::string LightCacheFolder::where(std::uint64_t key) const {
  return (fs::path(folder_) / ("light-" + hex64(key) + ".bin")).string();
}

std::optional<IndirectLight::Values> LightCacheFolder::load(std::uint64_t key,
                                                            std::string& problem) {
  const std::string path = where(key);
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;  // not kept yet: no problem
  std::ifstream in(path, std::ios::binary);
  const auto fail = [&](const std::string& why) {
    problem = "'" + path + "' " + why;
    return std::nullopt;
  };
  if (!in) return fail("cannot be read");
  const auto size = fs::file_size(path, ec);
  Reader r(in);
  char magic[sizeof(kMagic)];
  std::uint64_t stored_key = 0, objects = 0;
  IndirectLight::Values v;
  if (!r.bytes(magic, sizeof(magic)) || std::memcmp(magic, kMagic, sizeof(magic)) != 0)
    return fail("is not a light cache file");
  if (!r.value(stored_key) || !r.value(v.rays_per_point) || !r.value(v.bounces) ||
      !r.value(v.last_change) || !r.value(objects))
    return fail("is cut short");
  if (stored_key != key) return fail("holds another key");
  // Counts are checked against the file's size before anything is allocated for them.
  std::uint64_t left = ec ? 0 : static_cast<std::uint64_t>(size);
  if (objects > left / sizeof(std::uint64_t)) return fail("is cut short");
  v.values.resize(static_cast<std::size_t>(objects));
  for (std::vector<V3f>& o : v.values) {
    std::uint64_t count = 0;
    if (!r.value(count) || count > left / sizeof(V3f)) return fail("is cut short");
    o.resize(static_cast<std::size_t>(count));
    if (count > 0 && !r.bytes(o.data(), o.size() * sizeof(V3f)))
      return fail("is cut short");
  }
  const std::uint64_t expected = r.hash();
  std::uint64_t trailer = 0;
  if (!in.read(reinterpret_cast<char*>(&trailer), sizeof(trailer)))
    return fail("is cut short");
  if (trailer != expected || in.peek() != std::char_traits<char>::eof())
    return fail("is damaged (its hash differs)");
  return v;
}

bool LightCacheFolder::store(std::uint64_t key, const IndirectLight::Values& values,
                             std::string& problem) {
  const std::string path = where(key);
  try {
    std::error_code ec;
    fs::create_directories(folder_, ec);
    if (!fs::is_directory(folder_, ec))
      throw Error("the folder '" + folder_ + "' cannot be created");
    write_atomically(path, [&](const std::string& temporary) {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      if (!out) throw Error("'" + temporary + "' cannot be created");
      Writer w(out);
      w.bytes(kMagic, sizeof(kMagic));
      w.value(key);
      w.value(values.rays_per_point);
      w.value(values.bounces);
      w.value(values.last_change);
      w.value(static_cast<std::uint64_t>(values.values.size()));
      for (const std::vector<V3f>& o : values.values) {
        w.value(static_cast<std::uint64_t>(o.size()));
        if (!o.empty()) w.bytes(o.data(), o.size() * sizeof(V3f));
      }
      const std::uint64_t hash = w.hash();
      out.write(reinterpret_cast<const char*>(&hash), sizeof(hash));
      out.close();
      if (!out) throw Error("'" + temporary + "' could not be written");
    });
    return true;
  } catch (const Error& e) {
    problem = e.what();
    return false;
  }
}

}  // namespace wt
