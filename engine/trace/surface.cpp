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
  const float c = safe_cosine(wi, n);
  return {onto_plane(r.dpdx + r.dddx * t, wi, n, c),
          onto_plane(r.dpdy + r.dddy * t, wi, n, c), r.dddx, r.dddy};
}

V3f reflected_differential(const V3f& wi, const V3f& n, const V3f& dwi, const V3f& dn) {
  return dwi - (dn * wi.dot(n) + n * (dwi.dot(n) + wi.dot(dn))) * 2.0f;
}

V3f refracted_differential(const V3f& wi, const V3f& n, float eta, float cos_i,
                           float cos_t, const V3f& dwi, const V3f& dn) {
  const float mu = eta * cos_i - cos_t;
  const float cos_t_clamped = std::max({cos_t, eta * cos_i / 16.0f, 1e-6f});
  const float k = eta - eta * eta * cos_i / cos_t_clamped;
  const float dcos_i = -(dwi.dot(n) + wi.dot(dn));
  return dwi * eta + dn * mu + n * (k * dcos_i);
}

void normal_differentials(const Scene& scene, const SurfacePoint& s, const V3f& dpdx,
                          const V3f& dpdy, V3f& dndx, V3f& dndy) {
  dndx = dndy = V3f(0, 0, 0);
  const Mesh& mesh = scene.objects[s.object];
  const std::uint32_t* tri = &mesh.indices[3 * static_cast<std::size_t>(s.primitive)];
  const V3f &p0 = mesh.positions[tri[0]], &n0 = mesh.normals[tri[0]];
  const TriangleMoves moves(mesh.positions[tri[1]] - p0, mesh.positions[tri[2]] - p0);
  if (!moves.valid()) return;
  const V3f n =
      n0 * (1.0f - s.u - s.v) + mesh.normals[tri[1]] * s.u + mesh.normals[tri[2]] * s.v;
  const float len = n.length();
  if (!(len > 0)) return;
  const V3f unit = n / len;
  const V3f dn1 = mesh.normals[tri[1]] - n0, dn2 = mesh.normals[tri[2]] - n0;
  auto turn = [&](const V3f& dp) {
    const Imath::V2d ab = moves(dp);
    const V3f dn = dn1 * static_cast<float>(ab.x) + dn2 * static_cast<float>(ab.y);
    // d(n / |n|) = (dn - n' (n' . dn)) / |n| with n' the unit normal; the shading normal
    // was flipped toward the ray on a back side, and its change with it.
    const V3f d = (dn - unit * unit.dot(dn)) / len;
    if (!(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z)))
      return V3f(0, 0, 0);
    return s.back_side ? -d : d;
  };
  dndx = turn(dpdx);
  dndy = turn(dpdy);
}

}  // namespace wt
