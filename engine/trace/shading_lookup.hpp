#pragma once
// What a re-traced ray may take from frames already traced instead of shading a hit.
// The diffuse shading of a point does not depend on the ray that finds it (the direct
// light's samples and the indirect light are fixed per point: direct_light.hpp), so
// where a keyframe saw the point that a mirror or glass ray of a derived frame hits, its
// pixel holds the answer. Shading such a hit costs its shadow rays; looking it up, a
// projection (issue 19: two thirds of a derived frame's re-tracing on the atrium).
#include "engine/scene/scene.hpp"

#include <cstdint>

namespace wt {

class ShadingLookup {
 public:
  virtual ~ShadingLookup() = default;
  // The shading the frames hold for object `id` (Scene::objects index + 1) at world
  // point p, whose unit shading normal n faces the ray: the radiance it leaves with,
  // or, with times_albedo set, that radiance over its diffuse albedo (the caller
  // multiplies by the albedo over its own footprint: patterns and texture maps). False
  // where no frame saw that point on that side.
  virtual bool lookup(std::uint32_t id, const V3f& p, const V3f& n, V3f& shading,
                      bool& times_albedo) const = 0;
};

}  // namespace wt
