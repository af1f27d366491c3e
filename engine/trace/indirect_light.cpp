#include "engine/trace/indirect_light.hpp"

#include "engine/trace/parallel.hpp"
#include "engine/trace/sampling.hpp"

#include <algorithm>
#include <limits>
#include <numbers>

namespace wt {

namespace {
V3f interpolate(const Mesh& m, const std::vector<V3f>& values, std::uint32_t prim, float u, float v) {
  const std::uint32_t* t = &m.indices[3 * static_cast<std::size_t>(prim)];
  return values[t[0]] * (1.0f - u - v) + values[t[1]] * u + values[t[2]] * v;
}
}  // namespace

IndirectLight::IndirectLight(const Scene& scene, RTCScene rtc, const DirectLight& direct, int rays_per_vertex, int threads)
    : scene_(scene) {
  // Flat list of (object, vertex) for an even split of work over threads.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> all;
  per_vertex_.resize(scene.objects.size());
  for (std::uint32_t o = 0; o < scene.objects.size(); ++o) {
    per_vertex_[o].assign(scene.objects[o].positions.size(), V3f(0, 0, 0));
    for (std::uint32_t v = 0; v < scene.objects[o].positions.size(); ++v) all.emplace_back(o, v);
  }
  vertices_ = all.size();
  if (rays_per_vertex <= 0) return;

  // Pass 1: direct irradiance at every vertex.
  std::vector<std::vector<V3f>> direct_at(scene.objects.size());
  for (std::uint32_t o = 0; o < scene.objects.size(); ++o) direct_at[o].resize(scene.objects[o].positions.size());
  constexpr int kBatch = 256;
  const int batches = static_cast<int>((all.size() + kBatch - 1) / kBatch);
  parallel_for(batches, threads, [&](int b) {
    const std::size_t end = std::min(all.size(), static_cast<std::size_t>(b + 1) * kBatch);
    for (std::size_t i = static_cast<std::size_t>(b) * kBatch; i < end; ++i) {
      const auto [o, v] = all[i];
      const Mesh& m = scene.objects[o];
      direct_at[o][v] = direct.irradiance(m.positions[v], m.normals[v]);
    }
  });

  // Pass 2: gather the light that diffuse surfaces reflect toward each vertex.
  // Large meshes get fewer rays per vertex (their vertices are denser anyway), so that
  // the set-up stays a few seconds: at most kRayBudget gather rays in all.
  constexpr std::size_t kRayBudget = 6'000'000;
  const auto n = static_cast<std::uint32_t>(std::clamp<std::size_t>(kRayBudget / std::max<std::size_t>(1, all.size()), 8,
                                                                     static_cast<std::size_t>(rays_per_vertex)));
  rays_per_vertex_ = static_cast<int>(n);
  parallel_for(batches, threads, [&](int b) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    const std::size_t end = std::min(all.size(), static_cast<std::size_t>(b + 1) * kBatch);
    for (std::size_t i = static_cast<std::size_t>(b) * kBatch; i < end; ++i) {
      const auto [o, v] = all[i];
      const Mesh& m = scene.objects[o];
      const V3f nrm = m.normals[v];
      const V3f origin = offset_origin(m.positions[v], nrm);
      V3f sum(0, 0, 0);
      for (std::uint32_t k = 0; k < n; ++k) {
        const V3f d = cosine_hemisphere(hammersley(k, n), nrm);
        RTCRayHit rh{};
        rh.ray.org_x = origin.x;
        rh.ray.org_y = origin.y;
        rh.ray.org_z = origin.z;
        rh.ray.dir_x = d.x;
        rh.ray.dir_y = d.y;
        rh.ray.dir_z = d.z;
        rh.ray.tnear = 0.0f;
        rh.ray.tfar = std::numeric_limits<float>::infinity();
        rh.ray.mask = 0xFFFFFFFFu;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rtc, &context, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
        const Mesh& hm = scene.objects[rh.hit.geomID];
        const Material& mat = scene.materials[hm.material];
        // Emitters seen directly are the direct light, already counted per pixel.
        if (mat.kind == MaterialClass::Emissive) continue;
        const V3f e = interpolate(hm, direct_at[rh.hit.geomID], rh.hit.primID, rh.hit.u, rh.hit.v);
        sum += mean_albedo(mat) * e * (1.0f / std::numbers::pi_v<float>);
      }
      // Cosine-weighted estimator of irradiance: pi times the mean radiance.
      per_vertex_[o][v] = sum * (std::numbers::pi_v<float> / static_cast<float>(n));
    }
  });
}

V3f IndirectLight::irradiance(const SurfacePoint& s) const {
  return interpolate(scene_.objects[s.object], per_vertex_[s.object], s.primitive, s.u, s.v);
}

}  // namespace wt
