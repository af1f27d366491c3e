#include "engine/trace/surface.hpp"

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

}  // namespace wt
