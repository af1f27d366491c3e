#pragma once
// View-independent indirect diffuse light, computed once per scene: irradiance at every
// vertex from one bounce of the direct light (a final gather over a fixed set of
// cosine-distributed directions), interpolated over triangles at shading time. It is a
// function of the surface point alone, so warped pixels stay right.
#include "engine/trace/direct_light.hpp"
#include "engine/trace/surface.hpp"

#include <embree3/rtcore.h>

#include <vector>

namespace wt {

class IndirectLight {
 public:
  // rays_per_vertex = 0 turns indirect light off.
  IndirectLight(const Scene& scene, RTCScene rtc, const DirectLight& direct, int rays_per_vertex, int threads);
  V3f irradiance(const SurfacePoint& s) const;
  std::size_t vertex_count() const { return vertices_; }
  int rays_per_vertex() const { return rays_per_vertex_; }

 private:
  const Scene& scene_;
  std::vector<std::vector<V3f>> per_vertex_;  // [object][vertex]
  std::size_t vertices_ = 0;
  int rays_per_vertex_ = 0;
};

}  // namespace wt
