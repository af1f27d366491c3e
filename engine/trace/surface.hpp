#pragma once
// What shading needs to know about a ray's hit point.
#include "engine/scene/scene.hpp"
#include "engine/texture/footprint.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

// A ray differential (Igehy, "Tracing ray differentials", 1999): how a ray's point and
// unit direction change from one sample position to the next, in x and y. At a hit the
// point's differentials lie in the tangent plane: the sample's footprint there. Carried
// through mirrors and glass, they give the footprint that a curved lens or mirror
// stretches in one direction and not the other (a cone, isotropic, cannot).
struct RayDifferential {
  V3f dpdx{0, 0, 0}, dpdy{0, 0, 0};
  V3f dddx{0, 0, 0}, dddy{0, 0, 0};
};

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
  // The sample's footprint, for the pattern's prefilter; the ray differential at this
  // point, which the secondary rays spawned here carry on.
  Footprint footprint;
  RayDifferential differential;
  // The albedo, when the caller has it already (a pixel's pattern as the reference's
  // samples see it, engine/texture/retexture.hpp); else from the footprint.
  bool has_albedo = false;
  V3f albedo{0, 0, 0};
};

// The change of s's unit shading normal for the moves dpdx and dpdy in its triangle's
// plane (a footprint's edges), from the vertex normals' interpolation (0 on flat-shaded
// triangles; on a sphere of radius r seen from outside, dp / r). What a ray differential
// needs at a curved mirror or lens.
void normal_differentials(const Scene& scene, const SurfacePoint& s, const V3f& dpdx,
                          const V3f& dpdy, V3f& dndx, V3f& dndy);

// r (at a ray's origin) carried along the unit direction wi to the hit at distance t,
// onto the hit's tangent plane (unit normal n): the points' differentials there.
RayDifferential transfer(const RayDifferential& r, const V3f& wi, float t, const V3f& n);

// The change of the mirror direction r = wi - 2 (wi . n) n for a change dwi of the unit
// incoming direction wi and dn of the unit normal n.
V3f reflected_differential(const V3f& wi, const V3f& n, const V3f& dwi, const V3f& dn);
// The change of the refracted direction t = eta wi + mu n (mu = eta cos_i - cos_t, n
// facing the incoming ray, cos_i = -wi . n >= 0, eta = n_incident / n_transmitted):
// eta dwi + mu dn + dmu n, with dmu = (eta - eta^2 cos_i / cos_t) dcos_i and dcos_i =
// -(dwi . n + wi . dn); the angular magnification eta cos_i / cos_t is clamped at 16 near
// the critical angle.
V3f refracted_differential(const V3f& wi, const V3f& n, float eta, float cos_i,
                           float cos_t, const V3f& dwi, const V3f& dn);

SurfacePoint surface_at(const Scene& scene, std::uint32_t object, std::uint32_t primitive,
                        float u, float v, const V3f& ray_direction);

// A ray origin moved off the surface along the normal by an amount relative to the
// coordinates' magnitude: a fixed epsilon re-hits the surface far from the origin.
inline V3f offset_origin(const V3f& p, const V3f& n) {
  const float scale = std::max({1.0f, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return p + n * (2e-5f * scale);
}

}  // namespace wt
