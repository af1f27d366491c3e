#include "engine/trace/light_cache.hpp"

#include "engine/texture/texture_maps.hpp"
#include "engine/util/build_id.hpp"
#include "engine/util/content_hash.hpp"

#include <string_view>
#include <type_traits>
#include <vector>

namespace wt {

namespace {

// Bumped when the kept file's meaning changes (the build id in the key already changes
// with any code; a program without one uses no cache, Tracer).
constexpr const char* kLightFormat = "walkthrough-light-1";

struct Hasher {
  std::uint64_t h = content_hash(kLightFormat);
  void bytes(const void* p, std::size_t n) {
    h = content_hash(std::string_view(static_cast<const char*>(p), n), h);
  }
  template <class T>
  void value(const T& v) {
    static_assert(std::is_standard_layout_v<T>);  // hashed as its bytes
    bytes(&v, sizeof(T));
  }
  template <class T>
  void values(const std::vector<T>& v) {
    value(v.size());
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
  }
  void text(const std::string& s) {
    value(s.size());
    bytes(s.data(), s.size());
  }
};

}  // namespace

std::uint64_t light_cache_key(const Scene& scene, int rays_per_point,
                              const TextureMaps* maps) {
  Hasher k;
  k.text(program_build_id());
  k.value(rays_per_point);
  k.value(scene.materials.size());
  for (const Material& m : scene.materials) {
    k.value(m.kind);
    k.value(m.diffuse), k.value(m.specular), k.value(m.exponent), k.value(m.ior);
    k.value(m.transmission), k.value(m.emission), k.value(m.two_sided);
    k.value(m.pattern), k.value(m.diffuse_map), k.value(m.pattern_period);
    k.value(m.pattern_color);
  }
  k.value(scene.objects.size());
  for (const Mesh& o : scene.objects) {
    k.value(o.material);
    k.values(o.positions);
    k.values(o.normals);
    k.values(o.indices);
    k.values(o.texcoords);
  }
  k.values(scene.point_lights);
  const std::size_t maps_count = maps ? maps->size() : 0;
  k.value(maps_count);
  for (std::size_t i = 0; i < maps_count; ++i) k.value(maps->mean(i));
  return k.h;
}

}  // namespace wt
