#pragma once
// The texture system behind TextureMaps, in a module of its own (libwt_texture_oiio.so,
// loaded with dlopen by the first scene that has texture maps): OpenImageIO brings some
// 250 shared libraries and about 125 MiB of resident memory with it, which a run without
// textures should not pay (nor every process the tests start). Plain types only across
// the boundary, no exceptions.
#include <cstddef>
#include <string>

namespace wt {

class TextureBackend {
 public:
  virtual ~TextureBackend() = default;
  // Writes `source` converted (texture_maps.hpp) to `target`; false with `why`.
  virtual bool convert(const std::string& source, const std::string& target, int threads,
                       std::string& why) = 0;
  // The tile cache's cap (the process's one cache).
  virtual void set_cache_bytes(std::size_t bytes) = 0;
  // Opens a converted file: its handle, colour channels (1 or 3) and the bytes of its
  // texels over every MIP level (what caching all of it holds), or null with `why`.
  virtual void* open(const std::string& converted, int& channels, std::size_t& texel_bytes,
                     std::string& why) = 0;
  // A filtered lookup (OpenImageIO's s, t: t down the image), `channels` values into rgb.
  virtual bool lookup(void* handle, int channels, float s, float t, float dsdx, float dtdx,
                      float dsdy, float dtdy, float* rgb) = 0;
  virtual std::size_t cache_bytes_in_use() = 0;
};

}  // namespace wt

// The module's entry point: the process-wide backend (never destroyed).
extern "C" wt::TextureBackend* wt_texture_backend();
