#include "engine/texture/texture_maps.hpp"

#include "engine/util/content_hash.hpp"
#include "engine/util/error.hpp"

#include "engine/texture/texture_backend.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string_view>
#include <thread>
#include <vector>

namespace wt {

namespace fs = std::filesystem;

float srgb_to_linear(float e) {
  if (!(e > 0.0f)) return 0.0f;
  if (e <= 0.04045f) return e / 12.92f;
  return std::pow((e + 0.055f) / 1.055f, 2.4f);
}

namespace {

// Bumped when the conversion changes, so that older cached files are not reused.
constexpr const char* kConversion = "walkthrough-texture-2";

// The cache folders to try, in order (texture_maps.hpp): the user's choice alone when
// set, else the user's cache, then the system's temporary folder (a home that cannot be
// written still renders).
std::vector<std::string> default_folders() {
  if (const char* e = std::getenv("WALKTHROUGH_TEXTURE_CACHE"); e && *e) return {e};
  std::vector<std::string> folders;
  if (const char* e = std::getenv("XDG_CACHE_HOME"); e && *e)
    folders.push_back((fs::path(e) / "walkthrough" / "textures").string());
  else if (const char* h = std::getenv("HOME"); h && *h)
    folders.push_back((fs::path(h) / ".cache" / "walkthrough" / "textures").string());
  folders.push_back((fs::temp_directory_path() / "walkthrough-textures").string());
  return folders;
}

bool writable_folder(const std::string& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  return fs::is_directory(folder, ec) && ::access(folder.c_str(), W_OK) == 0;
}

// The hash of a file's bytes, read in blocks (a texture may be large; the set-up holds
// one block). False when it cannot be read or is empty.
bool hash_file(const std::string& path, std::uint64_t& h) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::string block(std::size_t{1} << 20, '\0');
  std::size_t total = 0;
  while (f) {
    f.read(block.data(), static_cast<std::streamsize>(block.size()));
    const auto got = static_cast<std::size_t>(f.gcount());
    if (got == 0) break;
    h = content_hash(std::string_view(block.data(), got), h);
    total += got;
  }
  return (f.eof() || f.good()) && total > 0;
}

}  // namespace

TextureCoordinates texture_coordinates(const Mesh& mesh, std::uint32_t primitive, float u,
                                       float v, const Footprint& footprint) {
  TextureCoordinates out;
  const std::uint32_t* tri = &mesh.indices[3 * static_cast<std::size_t>(primitive)];
  const V2f &t0 = mesh.texcoords[tri[0]], &t1 = mesh.texcoords[tri[1]],
            &t2 = mesh.texcoords[tri[2]];
  out.uv = t0 * (1.0f - u - v) + t1 * u + t2 * v;
  // A move d in the triangle's plane is a e1 + b e2; solving the 2 x 2 Gram system for
  // (a, b) gives the texture-space move a (t1 - t0) + b (t2 - t0).
  const V3f& p0 = mesh.positions[tri[0]];
  const TriangleMoves moves(mesh.positions[tri[1]] - p0, mesh.positions[tri[2]] - p0);
  if (!moves.valid()) return out;
  const V2f d1 = t1 - t0, d2 = t2 - t0;
  auto map = [&](const V3f& d) {
    const Imath::V2d ab = moves(d);
    const auto a = static_cast<float>(ab.x), b = static_cast<float>(ab.y);
    const V2f m = d1 * a + d2 * b;
    return std::isfinite(m.x) && std::isfinite(m.y) ? m : V2f(0, 0);
  };
  out.duv_dx = map(footprint.dpdx);
  out.duv_dy = map(footprint.dpdy);
  return out;
}

struct TextureMaps::System {
  TextureBackend* backend = nullptr;
};

namespace {
// The module is found where the build put it (WT_TEXTURE_MODULE), else beside the
// program, else by the loader's search path; loaded once, never unloaded.
TextureBackend* load_backend() {
  static TextureBackend* backend = nullptr;
  static std::string failure;
  static std::once_flag once;
  std::call_once(once, [] {
    std::vector<std::string> candidates{WT_TEXTURE_MODULE};
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (!ec)
      candidates.push_back((self.parent_path() / "libwt_texture_oiio.so").string());
    candidates.push_back("libwt_texture_oiio.so");
    for (const std::string& path : candidates) {
      void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!module) {
        if (failure.empty()) failure = ::dlerror();
        continue;
      }
      using Entry = TextureBackend* (*)();
      auto entry = reinterpret_cast<Entry>(::dlsym(module, "wt_texture_backend"));
      if (entry) {
        backend = entry();
        return;
      }
    }
  });
  if (!backend)
    throw Error("the scene has texture maps, but the texture module cannot be loaded (" +
                failure + ")");
  return backend;
}
}  // namespace

struct TextureMaps::Map {
  std::string source, converted;
  void* handle = nullptr;
  int channels = 0;
  V3f mean{1, 1, 1};
};

TextureMaps::TextureMaps(const std::vector<std::string>& files,
                         const TextureMapOptions& options)
    : system_(std::make_unique<System>()), cache_bytes_(options.cache_bytes) {
  maps_.resize(files.size());
  if (files.empty()) return;
  const std::vector<std::string> folders =
      options.cache_folder.empty() ? default_folders()
                                   : std::vector<std::string>{options.cache_folder};
  for (const std::string& f : folders)
    if (writable_folder(f)) {
      folder_ = f;
      break;
    }
  if (folder_.empty())
    throw Error("texture cache folder '" + folders.front() +
                "' cannot be written (set WALKTHROUGH_TEXTURE_CACHE to another folder)");
  std::error_code ec;
  const int threads =
      options.threads > 0
          ? options.threads
          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  system_->backend = load_backend();
  TextureBackend& ts = *system_->backend;
  ts.set_cache_bytes(cache_bytes_);
  for (std::size_t k = 0; k < files.size(); ++k) {
    Map& m = maps_[k];
    m.source = files[k];
    std::uint64_t hash = content_hash(kConversion);
    if (!hash_file(files[k], hash)) {
      std::cerr << "warning: texture '" << files[k]
                << "' cannot be read: its material uses its Kd colour alone\n";
      continue;
    }
    m.converted = (fs::path(folder_) / (hex64(hash) + ".exr")).string();
    if (!fs::is_regular_file(m.converted, ec)) {
      std::string why;
      if (!ts.convert(files[k], m.converted, threads, why)) {
        std::cerr << "warning: texture '" << files[k] << "' cannot be read ("
                  << why.substr(0, why.find('\n'))
                  << "): its material uses its Kd colour alone\n";
        m.converted.clear();
        continue;
      }
    }
    std::string why;
    std::size_t texels = 0;
    m.handle = ts.open(m.converted, m.channels, texels, why);
    converted_bytes_ += texels;
    if (!m.handle) {
      std::cerr << "warning: texture '" << files[k] << "' cannot be read (" << why
                << "): its material uses its Kd colour alone\n";
      continue;
    }
    // A footprint as large as the texture reads its coarsest level: the mean.
    m.mean = lookup(k, {{0.5f, 0.5f}, {1.0f, 0.0f}, {0.0f, 1.0f}});
  }
}

TextureMaps::~TextureMaps() = default;

std::size_t TextureMaps::size() const { return maps_.size(); }

bool TextureMaps::loaded(std::size_t k) const {
  return k < maps_.size() && maps_[k].handle != nullptr;
}

V3f TextureMaps::lookup(std::size_t k, const TextureCoordinates& at) const {
  if (!loaded(k)) return V3f(1, 1, 1);
  const Map& m = maps_[k];
  float r[3] = {1, 1, 1};
  // OBJ's v points up the image, the TextureSystem's t down.
  const bool ok =
      system_->backend->lookup(m.handle, m.channels, at.uv.x, 1.0f - at.uv.y, at.duv_dx.x,
                               -at.duv_dx.y, at.duv_dy.x, -at.duv_dy.y, r);
  if (!ok) return V3f(1, 1, 1);
  if (m.channels == 1) return V3f(r[0], r[0], r[0]);
  return V3f(r[0], r[1], r[2]);
}

std::size_t TextureMaps::cache_bytes_in_use() const {
  return system_->backend ? system_->backend->cache_bytes_in_use() : 0;
}

V3f TextureMaps::mean(std::size_t k) const {
  return loaded(k) ? maps_[k].mean : V3f(1, 1, 1);
}

std::size_t TextureMaps::overhead_bytes(std::size_t files, int threads) {
  // Per file: its spec and MIP tables; per thread: the micro-cache and tile pointers.
  return (files * 16 + static_cast<std::size_t>(std::max(threads, 1)) * 64) << 10;
}

}  // namespace wt
