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

float surface_curvature(const Scene& scene, const SurfacePoint& s) {
  const Mesh& mesh = scene.objects[s.object];
  const std::uint32_t* tri = &mesh.indices[3 * static_cast<std::size_t>(s.primitive)];
  float len2[3], longest = 0;
  for (int k = 0; k < 3; ++k) {
    len2[k] = (mesh.positions[tri[(k + 1) % 3]] - mesh.positions[tri[k]]).length2();
    longest = std::max(longest, len2[k]);
  }
  float sum = 0;
  int edges = 0;
  for (int k = 0; k < 3; ++k) {
    // An edge collapsed to rounding (a sphere's pole) carries no curvature, only noise.
    if (!(len2[k] > 1e-6f * longest)) continue;
    const std::uint32_t i = tri[k], j = tri[(k + 1) % 3];
    const V3f dp = mesh.positions[j] - mesh.positions[i];
    // On a sphere of radius r, n = (p - c) / r: dn . dp = |dp|^2 / r on every edge.
    sum += (mesh.normals[j] - mesh.normals[i]).dot(dp) / len2[k];
    ++edges;
  }
  const float k = edges ? sum / static_cast<float>(edges) : 0.0f;
  // The vertex normals' side; s.shading_normal was flipped toward the ray on a back side.
  return std::isfinite(k) ? (s.back_side ? -k : k) : 0.0f;
}

}  // namespace wt
