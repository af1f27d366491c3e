#pragma once
// Radiance along rays: view-independent diffuse shading (direct + precomputed indirect),
// glossy highlights, mirror reflection and glass refraction with Fresnel, recursive to a
// depth limit. Deterministic: no random numbers anywhere.
#include "engine/trace/direct_light.hpp"
#include "engine/trace/indirect_light.hpp"
#include "engine/trace/surface.hpp"

#include <embree3/rtcore.h>

namespace wt {

class Integrator {
 public:
  Integrator(const Scene& scene, RTCScene rtc, const DirectLight& direct, const IndirectLight& indirect, int max_depth);
  // Radiance leaving the hit point s toward the camera; wi is the unit ray direction.
  V3f shade(const SurfacePoint& s, const V3f& wi, int depth, float weight) const;
  // Radiance arriving at origin from direction wi (unit).
  V3f radiance(const V3f& origin, const V3f& wi, int depth, float weight) const;

 private:
  const Scene& scene_;
  RTCScene rtc_;
  const DirectLight& direct_;
  const IndirectLight& indirect_;
  int max_depth_;
};

// Fresnel reflectance of a dielectric interface for unpolarised light; cos_i >= 0,
// eta = n_incident / n_transmitted. Returns 1 on total internal reflection.
float fresnel_dielectric(float cos_i, float eta);

}  // namespace wt
