#include "engine/trace/integrator.hpp"

#include "engine/texture/pattern.hpp"

#include "engine/trace/single_ray.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace wt {

namespace {
constexpr float kInvPi = std::numbers::inv_pi_v<float>;
// Branches of the mirror / glass recursion that would add less than this share to the
// pixel are not followed.
constexpr float kMinWeight = 0.01f;
// A mirror or glass primary hit whose diffuse albedo is below this (the atrium mirror's
// 2 %) takes its direct light from the secondary set of samples: next to what it
// reflects, that light is a few per cent of the pixel, and its soft shadows' steps with a
// quarter of the samples are a few per cent of that. (A dark diffuse surface keeps the
// full set: there the diffuse light is the whole pixel.)
constexpr float kMinFullLightAlbedo = 0.1f;

V3f reflect(const V3f& d, const V3f& n) { return d - n * (2.0f * d.dot(n)); }
// The refracted unit direction for the cosines of incidence and transmission.
V3f refract(const V3f& wi, const V3f& n, float eta, float cos_i, float cos_t) {
  return (wi * eta + n * (eta * cos_i - cos_t)).normalized();
}
}  // namespace

float fresnel_dielectric(float cos_i, float eta) {
  const float sin2_t = eta * eta * std::max(0.0f, 1.0f - cos_i * cos_i);
  if (sin2_t >= 1.0f) return 1.0f;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  const float rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  const float rp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

Integrator::Integrator(const Scene& scene, RTCScene rtc, const DirectLight& direct,
                       const DirectLight& secondary, const IndirectLight& indirect,
                       int max_depth, bool prefilter, const TextureMaps* maps)
    : scene_(scene),
      rtc_(rtc),
      direct_(direct),
      secondary_(secondary),
      indirect_(indirect),
      max_depth_(max_depth),
      prefilter_(prefilter),
      maps_(maps) {}

V3f Integrator::albedo(const SurfacePoint& s) const {
  const Material& m = *s.material;
  if (m.diffuse_map >= 0 && maps_) {
    const Mesh& mesh = scene_.objects[s.object];
    if (!mesh.texcoords.empty()) {
      return m.diffuse *
             maps_->lookup(static_cast<std::size_t>(m.diffuse_map),
                           texture_coordinates(mesh, s.primitive, s.u, s.v, s.footprint));
    }
  }
  return albedo_at(m, pattern_point(m, s.position, s.geometric_normal), s.footprint);
}

V3f Integrator::radiance(const V3f& origin, const V3f& wi, int depth, float weight,
                         const RayDifferential& ray, const ShadingLookup* lookup,
                         SecondaryHits* record) const {
  const RTCRayHit rh = intersect_incoherent(rtc_, origin, wi);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return V3f(0, 0, 0);
  SurfacePoint s =
      surface_at(scene_, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v, wi);
  // wi is unit: tfar is metres. Past a focus the differentials change sign; the
  // footprint's box widths do not.
  s.differential = transfer(ray, wi, rh.ray.tfar, s.geometric_normal);
  if (prefilter_ && has_albedo_detail(*s.material))
    s.footprint = {s.differential.dpdx, s.differential.dpdy, kSecondaryTaps};
  return shade(s, wi, depth, weight, lookup, record);
}

V3f Integrator::shade(const SurfacePoint& s, const V3f& wi, int depth, float weight,
                      const ShadingLookup* lookup, SecondaryHits* record) const {
  const Material& m = *s.material;
  const V3f& n = s.shading_normal;
  const V3f wo = -wi;
  // A diffuse surface seen through a mirror or glass: what a keyframe saw of that point,
  // if it did (only the albedo's footprint is this ray's own).
  const bool secondary_diffuse = depth > 0 && m.kind == MaterialClass::Diffuse;
  const bool reflects = m.kind == MaterialClass::Mirror || m.kind == MaterialClass::Glass;
  // Only a lookup or a record asks for the footprint.
  const float footprint =
      (lookup || record) && (secondary_diffuse || reflects)
          ? std::sqrt(s.differential.dpdx.length() * s.differential.dpdy.length())
          : 0.0f;
  if (lookup && secondary_diffuse) {
    V3f shading;
    bool times_albedo = false;
    if (lookup->lookup(s.object + 1, s.position, n, footprint, shading, times_albedo))
      return times_albedo ? shading * (s.has_albedo ? s.albedo : this->albedo(s))
                          : shading;
  }
  // An emitter seen from its front (or a two-sided one) emits, and like its back it
  // reflects light as a diffuse surface of albedo Kd (MTL adds Ke to the shading).
  const bool emits = m.kind == MaterialClass::Emissive && (m.two_sided || s.entering);
  V3f result = emits ? m.emission : V3f(0, 0, 0);

  // The diffuse part, shared by every class (mirrors and glass have little of it).
  const V3f albedo = s.has_albedo ? s.albedo : this->albedo(s);
  const bool has_diffuse = albedo.x > 0 || albedo.y > 0 || albedo.z > 0;
  // The full set where the diffuse light is a visible part of the pixel: at the primary
  // hit, unless a mirror's or glass's diffuse albedo is a small share of it.
  const bool full =
      depth == 0 &&
      (!reflects || std::max({albedo.x, albedo.y, albedo.z}) >= kMinFullLightAlbedo);
  // A mirror's or glass's faint diffuse part is view-independent like a diffuse hit of
  // a secondary ray, and a keyframe's pixels of it hold it under their reflections.
  V3f part;
  if (lookup && reflects && !full && has_diffuse &&
      lookup->diffuse_part(s.object + 1, s.position, n, footprint, part)) {
    result += albedo * part;
  } else if (has_diffuse || m.kind == MaterialClass::Glossy) {
    V3f e, highlight;
    (full ? direct_ : secondary_).evaluate(s.position, n, e, &m, &wo, &highlight);
    if (has_diffuse) {
      const V3f irradiance = e + indirect_.irradiance(s);
      result += albedo * irradiance * kInvPi;
      // Its shading over its albedo, as a lookup gives it back (a diffuse surface shows
      // no highlight; one that does is not recorded).
      if (record && !full && (secondary_diffuse || reflects) &&
          highlight == V3f(0, 0, 0) && std::isfinite(footprint))
        record->emplace_back(s.position, n, s.object + 1, footprint, irradiance * kInvPi);
    }
    result += highlight;
  }
  if (depth >= max_depth_ ||
      (m.kind != MaterialClass::Mirror && m.kind != MaterialClass::Glass))
    return result;
  // The secondary rays' differentials follow the surface's curvature: across the
  // footprint the normal turns (a convex mirror spreads the reflected rays, a lens bends
  // the refracted ones), by different amounts along and across a cylinder or a torus.
  // Without it the footprint seen through the glass sphere is far too small and its
  // floor aliases.
  const RayDifferential& in = s.differential;
  V3f dndx, dndy;
  normal_differentials(scene_, s, in.dpdx, in.dpdy, dndx, dndy);
  const RayDifferential reflected{in.dpdx, in.dpdy,
                                  reflected_differential(wi, n, in.dddx, dndx),
                                  reflected_differential(wi, n, in.dddy, dndy)};

  if (m.kind == MaterialClass::Mirror) {
    const float w = weight * std::max({m.specular.x, m.specular.y, m.specular.z});
    if (w >= kMinWeight) {
      const V3f r = reflect(wi, n);
      result += m.specular * radiance(offset_origin(s.position, s.geometric_normal), r,
                                      depth + 1, w, reflected, lookup, record);
    }
  } else if (m.kind == MaterialClass::Glass) {
    const float eta = s.entering ? 1.0f / m.ior : m.ior;
    const float cos_i = std::min(1.0f, std::max(0.0f, -wi.dot(n)));
    const float f = fresnel_dielectric(cos_i, eta);
    if (weight * f >= kMinWeight) {
      result += radiance(offset_origin(s.position, s.geometric_normal), reflect(wi, n),
                         depth + 1, weight * f, reflected, lookup, record) *
                f;
    }
    const float t = 1.0f - f;
    if (t > 0.0f && weight * t >= kMinWeight) {
      const float sin2_t = eta * eta * (1.0f - cos_i * cos_i);
      const float cos_t = std::sqrt(std::max(0.0f, 1.0f - sin2_t));
      const V3f refracted = refract(wi, n, eta, cos_i, cos_t);
      const RayDifferential transmitted{
          in.dpdx, in.dpdy,
          refracted_differential(wi, n, eta, cos_i, cos_t, in.dddx, dndx),
          refracted_differential(wi, n, eta, cos_i, cos_t, in.dddy, dndy)};
      // The filter colour is applied once, on the way in.
      const V3f filter = s.entering ? m.transmission : V3f(1, 1, 1);
      result += filter *
                radiance(offset_origin(s.position, -s.geometric_normal), refracted,
                         depth + 1, weight * t, transmitted, lookup, record) *
                t;
    }
  }
  return result;
}

bool Integrator::chain_step(const SurfacePoint& s, const V3f& wi, int bounces,
                            V3f& origin, V3f& direction) const {
  const Material& m = *s.material;
  if ((m.kind != MaterialClass::Mirror && m.kind != MaterialClass::Glass) ||
      bounces >= std::min(max_depth_, 255))
    return false;
  const V3f& n = s.shading_normal;
  direction = reflect(wi, n);
  origin = offset_origin(s.position, s.geometric_normal);
  if (m.kind == MaterialClass::Glass) {
    const float eta = s.entering ? 1.0f / m.ior : m.ior;
    const float cos_i = std::min(1.0f, std::max(0.0f, -wi.dot(n)));
    if (fresnel_dielectric(cos_i, eta) < 0.5f) {  // the refracted branch is stronger
      const float sin2_t = eta * eta * (1.0f - cos_i * cos_i);
      direction = refract(wi, n, eta, cos_i, std::sqrt(std::max(0.0f, 1.0f - sin2_t)));
      origin = offset_origin(s.position, -s.geometric_normal);
    }
  }
  return true;
}

}  // namespace wt
