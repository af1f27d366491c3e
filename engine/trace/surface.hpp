#pragma once
// What shading needs to know about a ray's hit point.
#include "engine/scene/scene.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

struct SurfacePoint {
  V3f position;
  V3f geometric_normal;  // unit, on the side the ray came from
  V3f shading_normal;    // unit, interpolated, on the same side as geometric_normal
  bool entering = true;  // the ray hit the side the mesh's winding calls outside
  bool back_side = false;  // shading_normal is the reverse of the mesh's vertex normals
  std::uint32_t object = 0;  // index into Scene::objects
  std::uint32_t primitive = 0;
  float u = 0, v = 0;        // barycentrics of vertices 1 and 2
  const Material* material = nullptr;
};

SurfacePoint surface_at(const Scene& scene, std::uint32_t object, std::uint32_t primitive, float u, float v,
                        const V3f& ray_direction);

// Albedo at a world point, with the material's procedural pattern.
V3f albedo_at(const Material& m, const V3f& p);
// The pattern's mean: what the indirect light sees (it needs no detail finer than a vertex).
V3f mean_albedo(const Material& m);

inline float luminance(const V3f& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

// A ray origin moved off the surface along the normal by an amount relative to the
// coordinates' magnitude: a fixed epsilon re-hits the surface far from the origin.
inline V3f offset_origin(const V3f& p, const V3f& n) {
  const float scale = std::max({1.0f, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return p + n * (2e-5f * scale);
}

}  // namespace wt
