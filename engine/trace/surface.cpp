#include "engine/trace/surface.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

SurfacePoint surface_at(const Scene& scene, std::uint32_t object, std::uint32_t primitive, float u, float v,
                        const V3f& ray_direction) {
  const Mesh& mesh = scene.objects[object];
  const std::uint32_t* tri = &mesh.indices[3 * static_cast<std::size_t>(primitive)];
  const V3f &p0 = mesh.positions[tri[0]], &p1 = mesh.positions[tri[1]], &p2 = mesh.positions[tri[2]];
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

namespace {
// Widths below this share of a tile are point samples: the closed form's difference
// quotient loses its digits there, and a footprint that small covers no edge anyway.
constexpr double kPointWidth = 1e-6;
// |n . wi| is kept above this, so that tangent rays give huge but finite footprints.
constexpr float kMinCos = 1e-8f;

float safe_cos(const V3f& wi, const V3f& n) {
  const float c = n.dot(wi);
  return std::abs(c) >= kMinCos ? c : (c < 0 ? -kMinCos : kMinCos);
}

// An offset u across the ray moved along wi onto the plane: u - wi (n.u) / (n.wi), in
// the form (c u - wi (n.u)) / c, where a component along an axis-aligned normal cancels
// exactly (the floor at y = 0 is a cell boundary in y: any width there would grey it).
V3f onto_plane(const V3f& u, const V3f& wi, const V3f& n, float c) { return (u * c - wi * n.dot(u)) / c; }

// 1 up to two periods, then smoothly to 0 at four: what a box wider than two periods
// leaves is at most h / w of the contrast, the box's own aliasing rather than detail.
double wide_box_fade(double h, double w) {
  const double period = 2.0 * h;
  if (!(w < 4.0 * period)) return 0.0;  // also NaN
  if (w <= 2.0 * period) return 1.0;
  const double s = (4.0 * period - w) / (2.0 * period);
  return s * s * (3.0 - 2.0 * s);
}

// The parallelogram is cut into kTaps x kTaps, each part filtered by the box of its own
// widths: a sheared or rotated footprint then keeps close to its shape instead of its
// bounding box's (what the reference's sub-pixel samples add up to).
// 2 x 2 raised the floor's PSNR against the reference on atrium frame 100 (320x240,
// unfiltered) from 31.7 to 35.4 dB; 4 x 4 gave 37.2 for four times the pattern's cost.
constexpr int kTaps = 2;
}  // namespace

double box_filtered_square_wave(double x, double h, double w) {
  if (!(w > kPointWidth * h)) {
    const double cell = std::floor(x / h);
    return 0.5 * cell == std::floor(0.5 * cell) ? 1.0 : -1.0;  // even cells are +1
  }
  // S, the integral of the wave from 0: a triangle wave between 0 and h of period 2h.
  const auto integral = [h](double y) { return h - std::abs(y - 2.0 * h * std::floor(y / (2.0 * h)) - h); };
  return (integral(x + 0.5 * w) - integral(x - 0.5 * w)) / w;
}

double filtered_square_wave(double x, double h, double w) {
  const double fade = wide_box_fade(h, w);
  return fade > 0.0 ? fade * box_filtered_square_wave(x, h, w) : 0.0;
}

Footprint pixel_footprint(const V3f& wi, const V3f& n, float t, const V3f& ex, const V3f& ey) {
  // The ray through the next sample position, wi + e, meets the plane at t (n.wi) / (n.(wi + e))
  // along it; to first order the hit moves by t (e - wi (n.e) / (n.wi)).
  const float c = safe_cos(wi, n);
  return {onto_plane(ex, wi, n, c) * t, onto_plane(ey, wi, n, c) * t};
}

Footprint cone_footprint(const V3f& wi, const V3f& n, float width) {
  // A square across the ray: a along the plane, perpendicular to the plane of incidence
  // (kept as it is), and b = wi x a in it (stretched by 1 / cos on the plane).
  V3f a = n.cross(wi);
  float len = a.length();
  if (!(len > 1e-6f)) {  // normal incidence: any direction in the plane
    a = n.cross(std::abs(n.x) < 0.9f ? V3f(1, 0, 0) : V3f(0, 1, 0));
    len = a.length();
  }
  a /= len;
  const V3f b = wi.cross(a);
  return {a * width, onto_plane(b, wi, n, safe_cos(wi, n)) * width};
}

V3f box_widths(const Footprint& f) {
  const V3f &x = f.dpdx, &y = f.dpdy;
  return V3f(std::sqrt(x.x * x.x + y.x * y.x), std::sqrt(x.y * x.y + y.y * y.y), std::sqrt(x.z * x.z + y.z * y.z));
}

V3f albedo_at(const Material& m, const V3f& p, const Footprint& f) {
  if (m.pattern != Pattern::Tiles) return m.diffuse;
  // A checkerboard of cubes half a period wide, in all three world axes (on the floor the
  // y factor is constant): the product of three square waves, +1 on the diffuse cells. A
  // box filter is separable, so the filtered pattern is the product of the three
  // filtered waves, and the albedo the mix of the two colours by it.
  const double h = 0.5 * static_cast<double>(m.pattern_period);
  const V3f w = box_widths(f);
  const double fade = wide_box_fade(h, w.x) * wide_box_fade(h, w.y) * wide_box_fade(h, w.z);
  double v = 0.0;
  if (fade > 0.0) {
    const double point = kPointWidth * h;
    const int n = (w.x > point || w.y > point || w.z > point) ? kTaps : 1;
    const double sx = static_cast<double>(w.x) / n, sy = static_cast<double>(w.y) / n, sz = static_cast<double>(w.z) / n;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double oi = (i + 0.5) / n - 0.5, oj = (j + 0.5) / n - 0.5;
        const double qx = p.x + oi * f.dpdx.x + oj * f.dpdy.x, qy = p.y + oi * f.dpdx.y + oj * f.dpdy.y,
                     qz = p.z + oi * f.dpdx.z + oj * f.dpdy.z;
        v += box_filtered_square_wave(qx, h, sx) * box_filtered_square_wave(qy, h, sy) * box_filtered_square_wave(qz, h, sz);
      }
    v *= fade / (n * n);
  }
  const auto a = static_cast<float>(0.5 * (1.0 + v));
  return m.diffuse * a + m.pattern_color * (1.0f - a);
}

V3f pattern_point(const Material& m, const V3f& p, const V3f& facing_normal) {
  return m.pattern == Pattern::None ? p : p - facing_normal * (1e-3f * m.pattern_period);
}

V3f primary_albedo(const Material& m, const Camera& camera, double u, double v, float depth, const V3f& n, bool prefilter) {
  if (m.pattern == Pattern::None) return m.diffuse;
  // As the tracer's primary hit: the direction has camera z = 1, so the depth is its t.
  const Imath::V3d d = camera.ray_direction(u, v);
  const V3f dir(static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z));
  const V3f wi = dir / dir.length();
  const V3f facing = n.dot(wi) < 0.0f ? n : -n;
  const V3f p = pattern_point(m,
                              V3f(static_cast<float>(camera.eye.x + d.x * depth), static_cast<float>(camera.eye.y + d.y * depth),
                                  static_cast<float>(camera.eye.z + d.z * depth)),
                              facing);
  return prefilter ? albedo_at(m, p, primary_footprint(camera, wi, facing, depth, 1.0f)) : albedo_at(m, p);
}

Footprint primary_footprint(const Camera& camera, const V3f& wi, const V3f& n, float depth, float spacing) {
  const auto step = static_cast<float>(static_cast<double>(spacing) / camera.focal);
  const Imath::V3d r = camera.right(), dn = camera.down();
  const V3f ex(static_cast<float>(r.x), static_cast<float>(r.y), static_cast<float>(r.z));
  const V3f ey(static_cast<float>(dn.x), static_cast<float>(dn.y), static_cast<float>(dn.z));
  return pixel_footprint(wi, n, depth, ex * step, ey * step);
}

V3f mean_albedo(const Material& m) {
  if (m.pattern == Pattern::Tiles) return (m.diffuse + m.pattern_color) * 0.5f;
  return m.diffuse;
}

}  // namespace wt
