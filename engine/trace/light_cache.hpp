#pragma once
// The scene's precomputed indirect light kept between runs. The gather (IndirectLight) is
// most of a scene's set-up (the conference room: 4.8 s of its 6 s), and every run of the
// same scene computes the same values bit for bit: the chunks of a render farm, a
// resumed run, the modes of a bench. A LightCache holds them under a key of everything
// they depend on; io/light_cache_folder.hpp keeps them as files.
#include "engine/scene/scene.hpp"
#include "engine/trace/indirect_light.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace wt {

class TextureMaps;

class LightCache {
 public:
  virtual ~LightCache() = default;
  // The values kept under key, or nothing: none kept, or a kept file that cannot be read
  // (problem then says why; the caller computes them again).
  virtual std::optional<IndirectLight::Values> load(std::uint64_t key,
                                                    std::string& problem) = 0;
  // Keeps values under key; false (problem says why) when they cannot be kept.
  virtual bool store(std::uint64_t key, const IndirectLight::Values& values,
                     std::string& problem) = 0;
  // Where key's values are kept, for messages.
  virtual std::string where(std::uint64_t key) const = 0;
};

// What the indirect light of `scene` depends on: its geometry, materials and lights, the
// gather's ray count, the texture maps' mean colours (maps may be null: none), and the
// program itself (its build id: another build may gather otherwise; a program without
// one does not use a cache, Tracer).
std::uint64_t light_cache_key(const Scene& scene, int rays_per_point,
                              const TextureMaps* maps);

}  // namespace wt
