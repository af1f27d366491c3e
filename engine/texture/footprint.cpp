#include "engine/texture/footprint.hpp"

#include <cmath>

namespace wt {

float safe_cosine(const V3f& wi, const V3f& n) {
  // |n . wi| is kept above 1e-8, so that tangent rays give huge but finite footprints.
  constexpr float kMinCos = 1e-8f;
  const float c = n.dot(wi);
  return std::abs(c) >= kMinCos ? c : (c < 0 ? -kMinCos : kMinCos);
}

V3f onto_plane(const V3f& u, const V3f& wi, const V3f& n, float c) {
  return (u * c - wi * n.dot(u)) / c;
}

Footprint pixel_footprint(const V3f& wi, const V3f& n, float t, const V3f& ex,
                          const V3f& ey) {
  // The ray through the next sample position, wi + e, meets the plane at t (n.wi) /
  // (n.(wi + e)) along it; to first order the hit moves by t (e - wi (n.e) / (n.wi)).
  const float c = safe_cosine(wi, n);
  return {onto_plane(ex, wi, n, c) * t, onto_plane(ey, wi, n, c) * t};
}

V3f box_widths(const Footprint& f) {
  const V3f &x = f.dpdx, &y = f.dpdy;
  return V3f(std::sqrt(x.x * x.x + y.x * y.x), std::sqrt(x.y * x.y + y.y * y.y),
             std::sqrt(x.z * x.z + y.z * y.z));
}

void sample_steps(const Camera& camera, float spacing, V3f& ex, V3f& ey) {
  const auto step = static_cast<float>(static_cast<double>(spacing) / camera.focal);
  const Imath::V3d r = camera.right(), dn = camera.down();
  ex = V3f(static_cast<float>(r.x), static_cast<float>(r.y), static_cast<float>(r.z)) *
       step;
  ey = V3f(static_cast<float>(dn.x), static_cast<float>(dn.y), static_cast<float>(dn.z)) *
       step;
}

Footprint primary_footprint(const Camera& camera, const V3f& wi, const V3f& n,
                            float depth, float spacing) {
  V3f ex, ey;
  sample_steps(camera, spacing, ex, ey);
  return pixel_footprint(wi, n, depth, ex, ey);
}

}  // namespace wt
