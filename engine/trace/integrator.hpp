#pragma once
// Radiance along rays: view-independent diffuse shading (direct + precomputed indirect),
// glossy highlights, mirror reflection and glass refraction with Fresnel, recursive to a
// depth limit. Deterministic: no random numbers anywhere.
#include "engine/texture/texture_maps.hpp"
#include "engine/trace/direct_light.hpp"
#include "engine/trace/indirect_light.hpp"
#include "engine/trace/shading_lookup.hpp"
#include "engine/trace/surface.hpp"

#include <embree3/rtcore.h>

namespace wt {

class Integrator {
 public:
  // prefilter: patterns over the ray differential's footprint
  // (TraceOptions::prefilter_textures). secondary: the direct light at the hits of mirror
  // and glass rays (depth >= 1); maps: the scene's texture maps (null: none, materials
  // use Kd alone).
  Integrator(const Scene& scene, RTCScene rtc, const DirectLight& direct,
             const DirectLight& secondary, const IndirectLight& indirect, int max_depth,
             bool prefilter = true, const TextureMaps* maps = nullptr);
  // The diffuse albedo at s: Kd, its pattern or Kd times its texture map, filtered over
  // s.footprint.
  V3f albedo(const SurfacePoint& s) const;
  // Radiance leaving the hit point s toward the camera; wi is the unit ray direction.
  // s.footprint filters its pattern; s.differential seeds its secondary rays'.
  // lookup (may be null): where it holds a diffuse hit of a secondary ray (depth >= 1),
  // its shading replaces the hit's shadow rays. record (may be null) receives the
  // diffuse hits of secondary rays that were shaded here (a keyframe's, for the
  // derived frames' lookups).
  V3f shade(const SurfacePoint& s, const V3f& wi, int depth, float weight,
            const ShadingLookup* lookup = nullptr, SecondaryHits* record = nullptr) const;
  // Radiance arriving at origin from direction wi (unit), the hit's pattern filtered over
  // the footprint that the ray differential at the origin has there (zero: point
  // samples).
  V3f radiance(const V3f& origin, const V3f& wi, int depth, float weight,
               const RayDifferential& ray = {}, const ShadingLookup* lookup = nullptr,
               SecondaryHits* record = nullptr) const;

  // One step of the specular chain through the hit s of the unit direction wi, after
  // `bounces` mirror and glass hits: false where the chain ends (s is not a mirror or
  // glass, or the depth limit is reached), else the next ray (unit direction): mirrors
  // reflect, glass takes its stronger branch (refraction below a Fresnel reflectance of
  // one half). Tracer::visible_surfaces follows it to the surface a pixel shows there.
  bool chain_step(const SurfacePoint& s, const V3f& wi, int bounces, V3f& origin,
                  V3f& direction) const;

 private:
  const Scene& scene_;
  RTCScene rtc_;
  const DirectLight& direct_;
  const DirectLight& secondary_;
  const IndirectLight& indirect_;
  int max_depth_;
  bool prefilter_ = true;
  const TextureMaps* maps_ = nullptr;
};

// Fresnel reflectance of a dielectric interface for unpolarised light; cos_i >= 0,
// eta = n_incident / n_transmitted. Returns 1 on total internal reflection.
float fresnel_dielectric(float cos_i, float eta);

}  // namespace wt
