#pragma once
// Image texture maps (MTL map_Kd) through OpenImageIO's TextureSystem: filtered lookups
// over a sample's footprint (MIP-mapped, anisotropic) from a tile cache whose size is
// capped (a line of the memory plan: textures larger than the cache stream from disk).
//
// The TextureSystem filters what it reads, so the images it reads are linear: each file
// is converted once, as maketx does, into a tiled, MIP-mapped half-float OpenEXR file
// (8- and 16-bit images decoded from sRGB, float images clamped to [0, 1]), kept in a
// cache folder under the hash of the source's bytes. Lookups are deterministic and do
// not depend on the cache's size (a small cache re-reads tiles, the values are the same).
#include "engine/scene/scene.hpp"
#include "engine/texture/footprint.hpp"
#include "engine/util/vector.hpp"

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace wt {

// A lookup's coordinates: OBJ texture coordinates (v up, repeating) and their change
// from one sample to the next in x and y (the footprint's edges in texture space).
struct TextureCoordinates {
  V2f uv{0, 0};
  V2f duv_dx{0, 0};
  V2f duv_dy{0, 0};
};

// The texture coordinates of the point at barycentrics (u, v) of triangle `primitive` of
// `mesh` (which has texcoords), and the footprint's edges mapped into texture space by
// the triangle's affine map from its plane to its texture coordinates. A triangle whose
// texture coordinates are degenerate maps every footprint to zero (a point lookup).
TextureCoordinates texture_coordinates(const Mesh& mesh, std::uint32_t primitive, float u,
                                       float v, const Footprint& footprint);

struct TextureMapOptions {
  std::size_t cache_bytes = std::size_t{64} << 20;
  // Where converted files are kept; empty: $WALKTHROUGH_TEXTURE_CACHE, else the first of
  // $XDG_CACHE_HOME/walkthrough/textures (or ~/.cache/walkthrough/textures) and the
  // system's temporary folder's walkthrough-textures that can be written.
  std::string cache_folder;
  int threads = 0;  // for the conversion; 0 = all cores
};

class TextureMaps {
 public:
  // Converts (or finds converted) every file; a file that cannot be read is reported on
  // stderr naming it, and its lookups give white (the material's Kd alone: the best
  // reading of a scene whose texture is missing). Throws wt::Error when the cache folder
  // cannot be written.
  TextureMaps(const std::vector<std::string>& files, const TextureMapOptions& options);
  ~TextureMaps();
  TextureMaps(const TextureMaps&) = delete;
  TextureMaps& operator=(const TextureMaps&) = delete;

  std::size_t size() const;
  // Whether map k was read (false: it looks up as white).
  bool loaded(std::size_t k) const;
  // Linear RGB of map k filtered over the footprint (zero derivatives: bilinear at the
  // finest level). A grey map gives its value in every channel.
  V3f lookup(std::size_t k, const TextureCoordinates& at) const;
  // The map's mean colour (its coarsest level): what the indirect light sees.
  V3f mean(std::size_t k) const;
  // Bytes of the converted maps' texels over all their MIP levels (what caching all of
  // them would hold; the files on disk are compressed).
  std::size_t converted_bytes() const { return converted_bytes_; }
  std::size_t cache_bytes() const { return cache_bytes_; }
  // The tile cache's bytes in use now (the shared cache's, as OpenImageIO reports it).
  std::size_t cache_bytes_in_use() const;
  // The folder the converted files are kept in.
  const std::string& cache_folder() const { return folder_; }

  // The bytes a TextureSystem holds besides its tile cache (per-file headers and the
  // per-thread micro-caches), for the memory plan.
  static std::size_t overhead_bytes(std::size_t files, int threads);

 private:
  struct Map;
  struct System;
  std::unique_ptr<System> system_;
  std::vector<Map> maps_;
  std::size_t converted_bytes_ = 0;
  std::size_t cache_bytes_ = 0;
  std::string folder_;
};

// The sRGB transfer function's inverse (IEC 61966-2-1): a stored 8-bit value's light.
float srgb_to_linear(float encoded);

}  // namespace wt
