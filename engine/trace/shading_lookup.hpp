#pragma once
// What a re-traced ray may take from frames already traced instead of shading a hit.
// The diffuse shading of a point does not depend on the ray that finds it (the direct
// light's samples and the indirect light are fixed per point: direct_light.hpp), so
// where a keyframe saw the point that a mirror or glass ray of a derived frame hits, its
// pixel holds the answer. Shading such a hit costs its shadow rays; looking it up, a
// projection (issue 19: two thirds of a derived frame's re-tracing on the atrium).
#include "engine/scene/scene.hpp"

#include <cstdint>
#include <vector>

namespace wt {

// A diffuse point a keyframe's mirror or glass ray hit and shaded: what a derived frame's
// ray that hits near it may take instead of its own shadow rays (KeyframeReflections).
struct SecondaryHit {
  V3f position;
  V3f normal;            // unit shading normal, facing the ray that hit it
  std::uint32_t id = 0;  // Scene::objects index + 1
  // The ray's footprint there: the side of a square of its area (the geometric mean of
  // its differential's two steps), about the distance to the hits of the neighbouring
  // pixels' rays. (The longer step overstates it where a ray grazes a surface: by 2 m on
  // a plinth's top seen edge-on from the atrium's mirror.)
  float footprint = 0;
  V3f shading;  // the radiance it leaves with over its diffuse albedo
};
using SecondaryHits = std::vector<SecondaryHit>;

class ShadingLookup {
 public:
  virtual ~ShadingLookup() = default;
  // The shading the frames hold for object `id` (Scene::objects index + 1) at world
  // point p, whose unit shading normal n faces the ray and whose ray's footprint there
  // is `footprint` (SecondaryHit::footprint; 0: unknown): the radiance it leaves with,
  // or, with times_albedo set, that radiance over its diffuse albedo (the caller
  // multiplies by the albedo over its own footprint: patterns and texture maps). False
  // where no frame saw that point on that side.
  virtual bool lookup(std::uint32_t id, const V3f& p, const V3f& n, float footprint,
                      V3f& shading, bool& times_albedo) const = 0;
  // The same for the faint diffuse part of a mirror or glass object (`id`) at p: its
  // shading over its albedo (the caller multiplies by the albedo). The frames' pixels of
  // such a surface show its reflection as well: only their records hold this part.
  virtual bool diffuse_part(std::uint32_t /*id*/, const V3f& /*p*/, const V3f& /*n*/,
                            float /*footprint*/, V3f& /*shading*/) const {
    return false;
  }
};

}  // namespace wt
