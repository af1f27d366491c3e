#pragma once
// What shading needs to know about a ray's hit point.
#include "engine/scene/scene.hpp"
#include "engine/texture/footprint.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

struct SurfacePoint {
  V3f position;
  V3f geometric_normal;      // unit, on the side the ray came from
  V3f shading_normal;        // unit, interpolated, on the same side as geometric_normal
  bool entering = true;      // the ray hit the side the mesh's winding calls outside
  bool back_side = false;    // shading_normal is the reverse of the mesh's vertex normals
  std::uint32_t object = 0;  // index into Scene::objects
  std::uint32_t primitive = 0;
  float u = 0, v = 0;  // barycentrics of vertices 1 and 2
  const Material* material = nullptr;
  // The sample's footprint, for the pattern's prefilter. cone_width / cone_spread: the
  // ray cone across the ray at this point (metres) and its growth per metre of path, for
  // the secondary rays spawned here.
  Footprint footprint;
  float cone_width = 0, cone_spread = 0;
  // The albedo, when the caller has it already (a pixel's pattern as the reference's
  // samples see it, engine/texture/retexture.hpp); else from the footprint.
  bool has_albedo = false;
  V3f albedo{0, 0, 0};
};

// The normal curvature of s's surface (1 / radius), from the change of the vertex
// normals along the triangle's edges: positive where the surface bulges toward the side
// its shading normal faces (a sphere seen from outside), negative where it is hollow,
// 0 on flat-shaded triangles. What a ray cone needs at a curved mirror or lens.
float surface_curvature(const Scene& scene, const SurfacePoint& s);

SurfacePoint surface_at(const Scene& scene, std::uint32_t object, std::uint32_t primitive,
                        float u, float v, const V3f& ray_direction);

// A ray origin moved off the surface along the normal by an amount relative to the
// coordinates' magnitude: a fixed epsilon re-hits the surface far from the origin.
inline V3f offset_origin(const V3f& p, const V3f& n) {
  const float scale = std::max({1.0f, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return p + n * (2e-5f * scale);
}

}  // namespace wt
