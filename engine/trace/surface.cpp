#include "engine/trace/surface.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

SurfacePoint surface_at(const Scene& scene, std::uint32_t object, std::uint32_t primitive,
                        float u, float v, const V3f& ray_direction) {
  const Mesh& mesh = scene.objects[object];
  const std::uint32_t* tri = &mesh.indices[3 * static_cast<std::size_t>(primitive)];
  const V3f &p0 = mesh.positions[tri[0]], &p1 = mesh.positions[tri[1]],
            &p2 = mesh.positions[tri[2]];
  SurfacePoint s;
  s.object = object;
  s.primitive = primitive;
  s.u = u;
  s.v = v;
  s.material = &scene.materials[mesh.material];
  const float w = 1.0f - u - v;
  s.position = p0 * w + p1 * u + p2 * v;
  V3f ng = (p1 - p0).cross(p2 - p0);
  const float len = ng.length();
  ng = len > 0 ? ng / len : V3f(0, 1, 0);
  V3f ns = mesh.normals[tri[0]] * w + mesh.normals[tri[1]] * u + mesh.normals[tri[2]] * v;
  const float nlen = ns.length();
  ns = nlen > 0 ? ns / nlen : ng;
  s.entering = ng.dot(ray_direction) < 0.0f;
  if (!s.entering) ng = -ng;
  s.back_side = ns.dot(ng) < 0.0f;
  if (s.back_side) ns = -ns;
  s.geometric_normal = ng;
  s.shading_normal = ns;
  return s;
}

RayDifferential transfer(const RayDifferential& r, const V3f& wi, float t, const V3f& n) {
  // The neighbouring ray meets the plane where the point moved by dp + t dd, slid along
  // wi back onto the plane (to first order: Igehy's transfer).
  float c = n.dot(wi);
  if (!(std::abs(c) >= 1e-8f)) c = c < 0 ? -1e-8f : 1e-8f;  // tangent rays, and NaN
  // In the form (c q - wi (n.q)) / c, where a component along an axis-aligned normal
  // cancels exactly (the floor at y = 0 is a cell boundary in y: any width there would
  // grey it).
  auto onto = [&](const V3f& dp, const V3f& dd) {
    const V3f q = dp + dd * t;
    return (q * c - wi * n.dot(q)) / c;
  };
  return {onto(r.dpdx, r.dddx), onto(r.dpdy, r.dddy), r.dddx, r.dddy};
}

V3f normal_differential(const Scene& scene, const SurfacePoint& s, const V3f& dp) {
  const Mesh& mesh = scene.objects[s.object];
  const std::uint32_t* tri = &mesh.indices[3 * static_cast<std::size_t>(s.primitive)];
  const V3f &p0 = mesh.positions[tri[0]], &n0 = mesh.normals[tri[0]];
  const V3f e1 = mesh.positions[tri[1]] - p0, e2 = mesh.positions[tri[2]] - p0;
  // The barycentric change (du, dv) with e1 du + e2 dv = dp, by least squares (dp lies in
  // the plane up to rounding).
  const float g11 = e1.dot(e1), g12 = e1.dot(e2), g22 = e2.dot(e2);
  const float det = g11 * g22 - g12 * g12;
  if (!(det > 1e-12f * g11 * g22)) return V3f(0, 0, 0);  // a degenerate triangle
  const float b1 = e1.dot(dp), b2 = e2.dot(dp);
  const float du = (g22 * b1 - g12 * b2) / det, dv = (g11 * b2 - g12 * b1) / det;
  const V3f n =
      n0 * (1.0f - s.u - s.v) + mesh.normals[tri[1]] * s.u + mesh.normals[tri[2]] * s.v;
  const float len = n.length();
  if (!(len > 0)) return V3f(0, 0, 0);
  const V3f dn = (mesh.normals[tri[1]] - n0) * du + (mesh.normals[tri[2]] - n0) * dv;
  // d(n / |n|) = (dn - n' (n' . dn)) / |n| with n' the unit normal; the shading normal
  // was flipped toward the ray on a back side, and its change with it.
  const V3f unit = n / len;
  const V3f d = (dn - unit * unit.dot(dn)) / len;
  return std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z)
             ? (s.back_side ? -d : d)
             : V3f(0, 0, 0);
}

}  // namespace wt
