#include "engine/trace/direct_light.hpp"

#include "engine/trace/sampling.hpp"
#include "engine/util/vector_angle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace wt {

namespace {
constexpr float kPi = std::numbers::pi_v<float>;
// Emitters are skipped while all the skipped ones together give at most this share of a
// point's unshadowed irradiance: a far aisle lamp costs shadow rays and changes nothing
// visible. (A cut per emitter would drop most of a lamp cut into many triangles.)
constexpr float kCullShare = 0.002f;

// The cosine at the emitter toward a point in direction -w from it (w: from the point to
// the emitter, unit or not): from its front face only, unless it is two-sided.
// A sample of an emitter that faces p: its direction from p and what it gives unoccluded.
struct Seen {
  const V3f* sample;
  V3f w;
  float g;
};

float emitter_cosine(const V3f& normal, bool two_sided, const V3f& w) {
  const float c = -normal.dot(w);
  return two_sided ? std::abs(c) : std::max(c, 0.0f);
}
// The unoccluded irradiance from a uniform polygon (count 3 or 4 vertices, planar) of
// unit radiance at p with normal n: the integral of the cosine over its solid angle above
// p's horizon, in closed form (Lambert's polygon formula: half the sum over edges of the
// angle an edge subtends times the cosine of its plane's normal with n), after clipping
// the polygon to the horizon.
// Double precision: the angles of far, small emitters are tiny.
double polygon_cosine_integral(const V3f& p, const V3f& n, const V3f* vertex, int count) {
  using D3 = Imath::V3d;
  const D3 nd(n.x, n.y, n.z);
  D3 q[4];
  double h[4];
  for (int i = 0; i < count; ++i) {
    q[i] = D3(vertex[i].x - p.x, vertex[i].y - p.y, vertex[i].z - p.z);
    h[i] = nd.dot(q[i]);
  }
  D3 poly[5];
  int clipped = 0;
  for (int i = 0; i < count; ++i) {  // Sutherland-Hodgman against the plane h = 0
    const int j = (i + 1) % count;
    if (h[i] >= 0) poly[clipped++] = q[i];
    if ((h[i] >= 0) != (h[j] >= 0))
      poly[clipped++] = q[i] + (q[j] - q[i]) * (h[i] / (h[i] - h[j]));
  }
  if (clipped < 3) return 0.0;
  double sum = 0;
  for (int i = 0; i < clipped; ++i) {
    const D3& a = poly[i];
    const D3& b = poly[(i + 1) % clipped];
    const D3 c = a.cross(b);
    const double s = c.length();
    if (!(s > 0)) continue;  // an edge through p, or of zero length
    sum += vector_angle(s, a.dot(b)) * nd.dot(c) / s;
  }
  return 0.5 * std::abs(sum);
}

// Whether triangles t and u (vertex positions) lie in one plane and share an edge, and if
// so the quad they make, in t's winding: t's edge (i, i + 1) is u's reversed, and u's
// third vertex goes between them.
bool quad_of(const V3f (&t)[3], const V3f (&u)[3], V3f (&quad)[4]) {
  const V3f nt = (t[1] - t[0]).cross(t[2] - t[0]), nu = (u[1] - u[0]).cross(u[2] - u[0]);
  const float lt = nt.length(), lu = nu.length();
  if (!(lt > 0) || !(lu > 0) || nt.dot(nu) < (1.0f - 1e-5f) * lt * lu) return false;
  for (int i = 0; i < 3; ++i) {
    const V3f &a = t[i], &b = t[(i + 1) % 3];
    for (int k = 0; k < 3; ++k) {
      if (!(u[k] == b && u[(k + 1) % 3] == a)) continue;
      const V3f& q = u[(k + 2) % 3];
      // In t's plane (the normals agree; a fold along the edge would not).
      if (std::abs((q - a).dot(nt / lt)) > 1e-5f * std::sqrt(lt)) return false;
      quad[0] = a;
      quad[1] = q;
      quad[2] = b;
      quad[3] = t[(i + 2) % 3];
      return true;
    }
  }
  return false;
}

}  // namespace

DirectLight::DirectLight(const Scene& scene, RTCScene rtc, int sample_budget)
    : scene_(scene), rtc_(rtc) {
  // Each emitting triangle gets its share of the budget's samples by power, at least one;
  // two triangles of a quad then make one emitter, whose closed form has four edges
  // instead of six (the shared diagonal's two terms cancel): the closed forms' arc
  // tangents were a tenth of a frame's time.
  struct Triangle {
    V3f v[3];
    float area;
    V3f emission;
    bool two_sided;
  };
  std::vector<std::vector<Triangle>> by_object;
  float total_power = 0;
  for (const Mesh& m : scene.objects) {
    const Material& mat = scene.materials[m.material];
    if (mat.kind != MaterialClass::Emissive) continue;
    std::vector<Triangle>& tris = by_object.emplace_back();
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const V3f &a = m.positions[m.indices[3 * t]],
                &b = m.positions[m.indices[3 * t + 1]],
                &c = m.positions[m.indices[3 * t + 2]];
      const float area = 0.5f * (b - a).cross(c - a).length();
      if (!(area > 0)) continue;
      tris.push_back({{a, b, c}, area, mat.emission, mat.two_sided});
      total_power += area * luminance(mat.emission);
    }
  }
  auto add_samples = [&](Emitter& e, const Triangle& t) {
    const float share =
        total_power > 0 ? t.area * luminance(t.emission) / total_power : 0.0f;
    const auto n = static_cast<std::uint32_t>(
        std::clamp(std::lround(share * static_cast<float>(sample_budget)), 1l,
                   static_cast<long>(sample_budget)));
    for (std::uint32_t i = 0; i < n; ++i) {
      // Both coordinates centred in their strata: Hammersley's second one starts at 0,
      // which puts a sample on the triangle's edge, in the plane of whatever the
      // emitter touches there (a wall beside a glowing ceiling), and shadows it.
      Imath::V2f u = hammersley(i, n);
      u.y = std::min(u.y + 0.5f / static_cast<float>(n),
                     1.0f - 0.5f / static_cast<float>(n));
      const Imath::V2f bc = uniform_triangle(u);
      e.samples.push_back({t.v[0] * (1.0f - bc.x - bc.y) + t.v[1] * bc.x + t.v[2] * bc.y,
                           t.area / static_cast<float>(n)});
    }
  };
  for (const std::vector<Triangle>& tris : by_object) {
    for (std::size_t k = 0; k < tris.size(); ++k) {
      const Triangle& t = tris[k];
      Emitter e;
      V3f quad[4];
      const bool merged = k + 1 < tris.size() && quad_of(t.v, tris[k + 1].v, quad);
      if (merged) {
        std::copy(quad, quad + 4, e.vertex);
        e.vertex_count = 4;
      } else {
        std::copy(t.v, t.v + 3, e.vertex);
        e.vertex_count = 3;
      }
      e.normal = (t.v[1] - t.v[0]).cross(t.v[2] - t.v[0]).normalized();
      e.emission = t.emission;
      e.two_sided = t.two_sided;
      e.area = t.area;
      e.centre = (t.v[0] + t.v[1] + t.v[2]) * (t.area / 3.0f);
      add_samples(e, t);
      if (merged) {
        const Triangle& u = tris[++k];
        e.area += u.area;
        e.centre += (u.v[0] + u.v[1] + u.v[2]) * (u.area / 3.0f);
        add_samples(e, u);
      }
      e.centre /= e.area;
      e.root_area = std::sqrt(e.area);
      emitters_.push_back(std::move(e));
    }
  }
}

std::size_t DirectLight::bytes_upper_bound(const Scene& scene, int sample_budget) {
  std::size_t emitters = 0;
  for (const Mesh& m : scene.objects)
    if (scene.materials[m.material].kind == MaterialClass::Emissive)
      emitters += m.triangle_count();
  // Each emitter gets at least one of the budget's samples; vectors grow to twice their
  // size.
  return emitters * 2 * sizeof(Emitter) +
         2 * (static_cast<std::size_t>(std::max(sample_budget, 0)) + emitters) *
             sizeof(Sample);
}

int DirectLight::sample_count() const {
  std::size_t n = scene_.point_lights.size();
  for (const Emitter& e : emitters_) n += e.samples.size();
  return static_cast<int>(n);
}

// Calls visit(target, w, light) for every light sample that counts at p (normal n): the
// point it is traced to, the unit direction toward it and what it gives unoccluded, as
// light.radiance * (light.g * scales.of(light.emitter)).
template <class Visit>
void DirectLight::for_each_sample(const V3f& p, const V3f& n, EmitterScales& scales,
                                  Visit&& visit) const {
  scales.reset(p, n, emitters_.size());
  // Unshadowed estimates first, to skip emitters that do not matter here.
  float total = 0;
  thread_local std::vector<float> estimate;
  estimate.assign(emitters_.size(), 0.0f);
  for (std::size_t i = 0; i < emitters_.size(); ++i) {
    const Emitter& e = emitters_[i];
    const V3f d = e.centre - p;
    const float d2 = std::max(d.length2(), 1e-8f);
    const float inv_d = 1.0f / std::sqrt(d2);  // one divide: this runs per emitter
    const float cos_p = n.dot(d) * inv_d;
    const float cos_l = emitter_cosine(e.normal, e.two_sided, d) * inv_d;
    const float near =
        std::max(cos_p, 0.0f) +
        0.5f * e.root_area * inv_d;  // emitters near the horizon still count
    // Every sample lies in the emitter's plane: behind it, a one-sided one gives nothing.
    const bool behind = !e.two_sided && e.normal.dot(p - e.centre) <= 0.0f;
    estimate[i] = behind ? 0.0f
                         : luminance(e.emission) * e.area * near *
                               std::max(cos_l, 0.05f) / (d2 + e.area);
    total += estimate[i];
  }
  // Each emitter below the mean share of the budget is skipped: at most kCullShare of
  // the total in all.
  const float cut =
      kCullShare * total / static_cast<float>(std::max<std::size_t>(1, emitters_.size()));
  for (std::size_t i = 0; i < emitters_.size(); ++i) {
    const Emitter& e = emitters_[i];
    if (estimate[i] < cut) continue;
    // The samples say which share of the emitter is visible, each weighted by what it
    // would give unoccluded; the closed form says how much light that share is (a ratio
    // estimator: exact for an unoccluded emitter however near, where a fixed set of
    // samples is far off).
    // One pass over the samples: what each would give unoccluded, then the scale.
    thread_local std::vector<Seen> seen;
    seen.clear();
    float weights = 0;
    for (const Sample& smp : e.samples) {
      const V3f d = smp.position - p;
      // Keep the 1/d^2 of a sample finite right next to the emitter.
      const float d2 = std::max(d.length2(), 0.25f * smp.area);
      const float inv_d = 1.0f / std::sqrt(d2);  // one divide: this runs per sample
      const V3f w = d * inv_d;
      const float cos_p = n.dot(w);
      if (cos_p <= 0.0f) continue;
      const float cos_l = emitter_cosine(e.normal, e.two_sided, w);
      if (cos_l <= 0.0f) continue;
      const float g = cos_p * cos_l * smp.area * (inv_d * inv_d);
      weights += g;
      seen.push_back({&smp.position, w, g});
    }
    if (!(weights > 0)) continue;
    scales.weights[i] = weights;
    for (const Seen& s : seen) {
      // The ray ends a hair off the emitter, on p's side (and, in queue, short of it).
      const V3f lift = e.normal.dot(p - *s.sample) >= 0.0f ? e.normal : -e.normal;
      visit(offset_origin(*s.sample, lift), s.w,
            PendingLight{e.emission, s.g, static_cast<int>(i)});
    }
  }
  for (const PointLight& l : scene_.point_lights) {
    const V3f d = l.position - p;
    const float d2 = d.length2();
    if (!(d2 > 0)) continue;
    const V3f w = d / std::sqrt(d2);
    const float cos_p = n.dot(w);
    if (cos_p <= 0.0f) continue;
    visit(l.position, w, PendingLight{l.intensity, cos_p / d2, -1});
  }
}

void DirectLight::EmitterScales::reset(const V3f& at, const V3f& normal,
                                       std::size_t emitters) {
  p = at;
  n = normal;
  weights.resize(emitters);  // set for each emitter before its first sample is visited
  scale.resize(emitters);
  known.assign(emitters, 0);
}

float DirectLight::EmitterScales::of(const std::vector<Emitter>& emitters, int emitter) {
  if (emitter < 0) return 1.0f;  // a point light: its contribution is exact
  const auto i = static_cast<std::size_t>(emitter);
  if (!known[i]) {
    const Emitter& e = emitters[i];
    scale[i] = static_cast<float>(
        polygon_cosine_integral(p, n, e.vertex, e.vertex_count) / weights[i]);
    known[i] = 1;
  }
  return scale[i];
}

namespace {
// The glossy lobe's radiance toward wo per unit irradiance from unit direction w.
struct GlossyLobe {
  const Material& material;
  V3f n, wo;
  float norm;
  GlossyLobe(const Material& m, const V3f& normal, const V3f& toward_viewer)
      : material(m),
        n(normal),
        wo(toward_viewer),
        norm((m.exponent + 8.0f) / (8.0f * kPi)) {}
  V3f operator()(const V3f& w, const V3f& e) const {
    const V3f h = (w + wo).normalized();
    const float c = std::max(0.0f, n.dot(h));
    return material.specular * e * (norm * std::pow(c, material.exponent));
  }
};
}  // namespace

void DirectLight::evaluate(const V3f& p, const V3f& n, V3f& irradiance,
                           const Material* glossy, const V3f* wo, V3f* highlight) const {
  irradiance = V3f(0, 0, 0);
  if (highlight) *highlight = V3f(0, 0, 0);
  const V3f origin = offset_origin(p, n);
  const bool want_highlight =
      glossy && wo && highlight && glossy->kind == MaterialClass::Glossy;
  std::optional<GlossyLobe> lobe;
  if (want_highlight) lobe.emplace(*glossy, n, *wo);
  auto add = [&](const V3f& dir_unit, const V3f& e) {
    irradiance += e;
    if (lobe) *highlight += (*lobe)(dir_unit, e);
  };

  // Shadow rays leave from one point toward nearby samples: a coherent bundle, traced
  // 16 at a time.
  struct alignas(64) Bundle {
    RTCRay16 rays;
    int valid[16];
    V3f dir[16];
    PendingLight light[16];
    int count = 0;
  } bundle;
  // An emitter's closed form is computed once one of its shadow rays arrives: a point
  // shadowed from an emitter (under the galleries, behind a column) never needs it.
  thread_local EmitterScales scales;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  auto flush = [&] {
    if (bundle.count == 0) return;
    // Inactive lanes hold a harmless ray as well: Embree's AVX2 build splits a 16-wide
    // packet in two and asserts that every lane of a half it traverses is a valid ray.
    for (int k = bundle.count; k < 16; ++k) {
      bundle.valid[k] = 0;
      bundle.rays.org_x[k] = bundle.rays.org_y[k] = bundle.rays.org_z[k] = 0.0f;
      bundle.rays.dir_x[k] = bundle.rays.dir_y[k] = 0.0f;
      bundle.rays.dir_z[k] = 1.0f;
      bundle.rays.tnear[k] = 0.0f;
      bundle.rays.tfar[k] = 0.0f;
      bundle.rays.time[k] = 0.0f;
      bundle.rays.mask[k] = 0;
      bundle.rays.flags[k] = 0;
      bundle.rays.id[k] = static_cast<unsigned>(k);
    }
    rtcOccluded16(bundle.valid, rtc_, &context, &bundle.rays);
    for (int k = 0; k < bundle.count; ++k)
      if (bundle.rays.tfar[k] >= 0.0f) {
        const PendingLight& l = bundle.light[k];
        add(bundle.dir[k], l.radiance * (l.g * scales.of(emitters_, l.emitter)));
      }
    bundle.count = 0;
  };
  for_each_sample(p, n, scales,
                  [&](const V3f& target, const V3f& w, const PendingLight& l) {
                    const int k = bundle.count++;
                    const V3f d = target - origin;
                    bundle.valid[k] = -1;
                    bundle.rays.org_x[k] = origin.x;
                    bundle.rays.org_y[k] = origin.y;
                    bundle.rays.org_z[k] = origin.z;
                    bundle.rays.dir_x[k] = d.x;
                    bundle.rays.dir_y[k] = d.y;
                    bundle.rays.dir_z[k] = d.z;
                    bundle.rays.tnear[k] = 0.0f;
                    // Short of the target, which is lifted off the emitter: a sample on
                    // the emitter's edge may lie in the plane of the surface it touches.
                    bundle.rays.tfar[k] = 0.9995f;
                    bundle.rays.mask[k] = 0xFFFFFFFFu;
                    bundle.rays.time[k] = 0.0f;
                    bundle.rays.flags[k] = 0;
                    bundle.rays.id[k] = static_cast<unsigned>(k);
                    bundle.dir[k] = w;
                    bundle.light[k] = l;
                    if (bundle.count == 16) flush();
                  });
  flush();
}

void DirectLight::unshadowed_highlights(const V3f& p, const V3f& n,
                                        const Material& glossy, std::span<const V3f> wo,
                                        std::span<V3f> highlights) const {
  const std::size_t count = std::min(wo.size(), highlights.size());
  for (std::size_t k = 0; k < count; ++k) highlights[k] = V3f(0, 0, 0);
  if (glossy.kind != MaterialClass::Glossy || count == 0) return;
  thread_local EmitterScales scales;
  for_each_sample(p, n, scales, [&](const V3f&, const V3f& w, const PendingLight& l) {
    const V3f e = l.radiance * (l.g * scales.of(emitters_, l.emitter));
    for (std::size_t k = 0; k < count; ++k)
      highlights[k] += GlossyLobe(glossy, n, wo[k])(w, e);
  });
}

}  // namespace wt
