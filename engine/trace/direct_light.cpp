#include "engine/trace/direct_light.hpp"

#include "engine/trace/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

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
// The unoccluded irradiance from a uniform triangle of unit radiance at p with normal n:
// the integral of the cosine over its solid angle above p's horizon, in closed form
// (Lambert's polygon formula: half the sum over edges of the angle an edge subtends times
// the cosine of its plane's normal with n), after clipping the triangle to the horizon.
// Double precision and atan2: the angles of far, small emitters are tiny.
double triangle_cosine_integral(const V3f& p, const V3f& n, const V3f (&vertex)[3]) {
  using D3 = Imath::V3d;
  const D3 nd(n.x, n.y, n.z);
  D3 q[3];
  double h[3];
  for (int i = 0; i < 3; ++i) {
    q[i] = D3(vertex[i].x - p.x, vertex[i].y - p.y, vertex[i].z - p.z);
    h[i] = nd.dot(q[i]);
  }
  D3 poly[4];
  int count = 0;
  for (int i = 0; i < 3; ++i) {  // Sutherland-Hodgman against the plane h = 0
    const int j = (i + 1) % 3;
    if (h[i] >= 0) poly[count++] = q[i];
    if ((h[i] >= 0) != (h[j] >= 0))
      poly[count++] = q[i] + (q[j] - q[i]) * (h[i] / (h[i] - h[j]));
  }
  if (count < 3) return 0.0;
  double sum = 0;
  for (int i = 0; i < count; ++i) {
    const D3& a = poly[i];
    const D3& b = poly[(i + 1) % count];
    const D3 c = a.cross(b);
    const double s = c.length();
    if (!(s > 0)) continue;  // an edge through p, or of zero length
    sum += std::atan2(s, a.dot(b)) * nd.dot(c) / s;
  }
  return 0.5 * std::abs(sum);
}

}  // namespace

DirectLight::DirectLight(const Scene& scene, RTCScene rtc, int sample_budget)
    : scene_(scene), rtc_(rtc) {
  float total_power = 0;
  for (const Mesh& m : scene.objects) {
    const Material& mat = scene.materials[m.material];
    if (mat.kind != MaterialClass::Emissive) continue;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const V3f &a = m.positions[m.indices[3 * t]],
                &b = m.positions[m.indices[3 * t + 1]],
                &c = m.positions[m.indices[3 * t + 2]];
      const V3f cr = (b - a).cross(c - a);
      const float area = 0.5f * cr.length();
      if (!(area > 0)) continue;
      Emitter e;
      e.vertex[0] = a;
      e.vertex[1] = b;
      e.vertex[2] = c;
      e.centre = (a + b + c) / 3.0f;
      e.normal = cr.normalized();
      e.area = area;
      e.emission = mat.emission;
      e.two_sided = mat.two_sided;
      // Vertices stored temporarily: samples are placed once the count is known.
      e.samples = {a, b, c};
      total_power += area * luminance(mat.emission);
      emitters_.push_back(std::move(e));
    }
  }
  for (Emitter& e : emitters_) {
    const float share =
        total_power > 0 ? e.area * luminance(e.emission) / total_power : 0.0f;
    const auto n = static_cast<std::uint32_t>(
        std::clamp(std::lround(share * static_cast<float>(sample_budget)), 1l,
                   static_cast<long>(sample_budget)));
    const V3f a = e.samples[0], b = e.samples[1], c = e.samples[2];
    e.samples.clear();
    for (std::uint32_t i = 0; i < n; ++i) {
      // Both coordinates centred in their strata: Hammersley's second one starts at 0,
      // which puts a sample on the triangle's edge, in the plane of whatever the
      // emitter touches there (a wall beside a glowing ceiling), and shadows it.
      Imath::V2f u = hammersley(i, n);
      u.y = std::min(u.y + 0.5f / static_cast<float>(n),
                     1.0f - 0.5f / static_cast<float>(n));
      const Imath::V2f bc = uniform_triangle(u);
      e.samples.push_back(a * (1.0f - bc.x - bc.y) + b * bc.x + c * bc.y);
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
  return emitters * (2 * sizeof(Emitter) + 6 * sizeof(V3f)) +
         2 * (static_cast<std::size_t>(std::max(sample_budget, 0)) + emitters) *
             sizeof(V3f);
}

int DirectLight::sample_count() const {
  std::size_t n = scene_.point_lights.size();
  for (const Emitter& e : emitters_) n += e.samples.size();
  return static_cast<int>(n);
}

void DirectLight::evaluate(const V3f& p, const V3f& n, V3f& irradiance,
                           const Material* glossy, const V3f* wo, V3f* highlight) const {
  irradiance = V3f(0, 0, 0);
  if (highlight) *highlight = V3f(0, 0, 0);
  const V3f origin = offset_origin(p, n);
  const bool want_highlight =
      glossy && wo && highlight && glossy->kind == MaterialClass::Glossy;
  const float exponent = want_highlight ? glossy->exponent : 0.0f;
  const float lobe_norm = (exponent + 8.0f) / (8.0f * kPi);
  auto add = [&](const V3f& dir_unit, const V3f& e) {
    irradiance += e;
    if (want_highlight) {
      const V3f h = (dir_unit + *wo).normalized();
      const float c = std::max(0.0f, n.dot(h));
      *highlight += glossy->specular * e * (lobe_norm * std::pow(c, exponent));
    }
  };

  // Unshadowed estimates first, to skip emitters that do not matter here.
  float total = 0;
  thread_local std::vector<float> estimate;
  estimate.assign(emitters_.size(), 0.0f);
  for (std::size_t i = 0; i < emitters_.size(); ++i) {
    const Emitter& e = emitters_[i];
    const V3f d = e.centre - p;
    const float d2 = std::max(d.length2(), 1e-8f);
    const float cos_p = n.dot(d) / std::sqrt(d2);
    const float cos_l = emitter_cosine(e.normal, e.two_sided, d) / std::sqrt(d2);
    const float near =
        std::max(cos_p, 0.0f) +
        0.5f * std::sqrt(e.area / d2);  // emitters near the horizon still count
    // Every sample lies in the emitter's plane: behind it, a one-sided one gives nothing.
    const bool behind = !e.two_sided && e.normal.dot(p - e.centre) <= 0.0f;
    estimate[i] = behind ? 0.0f
                         : luminance(e.emission) * e.area * near *
                               std::max(cos_l, 0.05f) / (d2 + e.area);
    total += estimate[i];
  }
  // Shadow rays leave from one point toward nearby samples: a coherent bundle, traced
  // 16 at a time.
  struct alignas(64) Bundle {
    RTCRay16 rays;
    int valid[16];
    V3f dir[16];
    V3f contribution[16];
    int count = 0;
  } bundle;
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
      if (bundle.rays.tfar[k] >= 0.0f) add(bundle.dir[k], bundle.contribution[k]);
    bundle.count = 0;
  };
  auto queue = [&](const V3f& target, const V3f& w, const V3f& contribution) {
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
    // Short of the target, which is lifted off the emitter: a sample on the emitter's
    // edge may lie in the plane of the surface it touches.
    bundle.rays.tfar[k] = 0.9995f;
    bundle.rays.mask[k] = 0xFFFFFFFFu;
    bundle.rays.time[k] = 0.0f;
    bundle.rays.flags[k] = 0;
    bundle.rays.id[k] = static_cast<unsigned>(k);
    bundle.dir[k] = w;
    bundle.contribution[k] = contribution;
    if (bundle.count == 16) flush();
  };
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
    const float per_sample = e.area / static_cast<float>(e.samples.size());
    // Keep the 1/d^2 of a sample finite right next to the emitter.
    const float min_d2 = 0.25f * per_sample;
    // One pass over the samples: what each would give unoccluded, then the scale.
    thread_local std::vector<Seen> seen;
    seen.clear();
    float weights = 0;
    for (const V3f& smp : e.samples) {
      const V3f d = smp - p;
      const float d2 = std::max(d.length2(), min_d2);
      const V3f w = d / std::sqrt(d2);
      const float cos_p = n.dot(w);
      if (cos_p <= 0.0f) continue;
      const float cos_l = emitter_cosine(e.normal, e.two_sided, w);
      if (cos_l <= 0.0f) continue;
      const float g = cos_p * cos_l * per_sample / d2;
      weights += g;
      seen.push_back({&smp, w, g});
    }
    if (!(weights > 0)) continue;
    const auto scale =
        static_cast<float>(triangle_cosine_integral(p, n, e.vertex) / weights);
    for (const Seen& s : seen) {
      // The ray ends a hair off the emitter, on p's side (and, in queue, short of it).
      const V3f lift = e.normal.dot(p - *s.sample) >= 0.0f ? e.normal : -e.normal;
      queue(offset_origin(*s.sample, lift), s.w, e.emission * (s.g * scale));
    }
  }
  for (const PointLight& l : scene_.point_lights) {
    const V3f d = l.position - p;
    const float d2 = d.length2();
    if (!(d2 > 0)) continue;
    const V3f w = d / std::sqrt(d2);
    const float cos_p = n.dot(w);
    if (cos_p <= 0.0f) continue;
    queue(l.position, w, l.intensity * (cos_p / d2));
  }
  flush();
}

}  // namespace wt
