#include "engine/trace/indirect_light.hpp"

#include "engine/texture/pattern.hpp"
#include "engine/trace/sampling.hpp"
#include "engine/trace/single_ray.hpp"
#include "engine/util/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace wt {

namespace {
// Lattice cell edge as a share of the scene's diagonal, and its most cells per edge.
constexpr float kCellShare = 1.0f / 64.0f;
constexpr std::uint32_t kMaxCells = 32;
// At most this many gather rays and shadow rays in all, so that set-up stays a few
// seconds on scenes of a million points: the light that is gathered is smooth, and needs
// fewer shadow samples than the direct light of a pixel.
constexpr std::size_t kRayBudget = 6'000'000;
constexpr std::size_t kShadowBudget = 16'000'000;
constexpr int kMaxShadowSamples = 16;

// Index of lattice point (i, j), i along the triangle's second vertex, j along its third,
// i + j <= n: row j holds n + 1 - j points.
std::size_t lattice_index(std::uint32_t n, std::uint32_t i, std::uint32_t j) {
  return static_cast<std::size_t>(j) * (n + 1) -
         static_cast<std::size_t>(j) * (j - 1) / 2 + i;
}

struct PointRef {
  std::size_t point;  // into the object's point list (vertices, then lattice)
  V3f position, normal;
};

// The value at barycentrics (u, v) of triangle prim, on one side.
V3f interpolate(const Mesh& m, const IndirectLight::Store& store,
                const std::vector<V3f>& values, std::uint32_t prim, float u, float v,
                bool back) {
  const std::size_t side = back ? 1 : 0;
  const std::uint32_t n = store.cells[prim];
  if (n <= 1) {
    const std::uint32_t* t = &m.indices[3 * static_cast<std::size_t>(prim)];
    return values[2 * t[0] + side] * (1.0f - u - v) + values[2 * t[1] + side] * u +
           values[2 * t[2] + side] * v;
  }
  const std::size_t base = m.positions.size() + store.offset[prim];
  auto at = [&](std::uint32_t i, std::uint32_t j) -> const V3f& {
    return values[2 * (base + lattice_index(n, i, j)) + side];
  };
  const float nf = static_cast<float>(n);
  const float a = std::clamp(u, 0.0f, 1.0f) * nf, b = std::clamp(v, 0.0f, 1.0f) * nf;
  auto i = static_cast<std::uint32_t>(std::min(a, nf - 1.0f)),
       j = static_cast<std::uint32_t>(std::min(b, nf - 1.0f));
  if (i + j > n - 1) {  // rounding past the hypotenuse
    if (i > 0)
      --i;
    else
      --j;
  }
  float fa = a - static_cast<float>(i), fb = b - static_cast<float>(j);
  if (fa + fb <= 1.0f || i + j + 2 > n) {
    const float s = fa + fb;
    if (s > 1.0f) {
      fa /= s;
      fb /= s;
    }
    return at(i, j) * (1.0f - fa - fb) + at(i + 1, j) * fa + at(i, j + 1) * fb;
  }
  return at(i + 1, j + 1) * (fa + fb - 1.0f) + at(i, j + 1) * (1.0f - fa) +
         at(i + 1, j) * (1.0f - fb);
}
}  // namespace

// Lattice cells per edge of a triangle whose longest edge is `longest`.
// Edges of overflowing size (a triangle 1e30 across: its length and the scene's diagonal
// are both +inf) give NaN, which std::clamp passes through and whose conversion to an
// integer is undefined (0xFFFFFFFF with AVX-512's vcvttss2usi: a lattice of 2^63 points).
std::uint32_t lattice_cells(float longest, float cell) {
  const float n = std::ceil(longest / cell);
  if (!(n > 1.0f)) return 1;
  return n < static_cast<float>(kMaxCells) ? static_cast<std::uint32_t>(n) : kMaxCells;
}

std::size_t IndirectLight::setup_bytes(const Scene& scene) {
  const float cell = std::max(scene.bounds().size().length() * kCellShare, 1e-6f);
  std::size_t points = 0, triangles = 0, largest = 0;
  for (const Mesh& m : scene.objects) {
    std::size_t object_points = m.positions.size();
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const std::uint32_t* idx = &m.indices[3 * t];
      const V3f &p0 = m.positions[idx[0]], &p1 = m.positions[idx[1]],
                &p2 = m.positions[idx[2]];
      const std::uint32_t n = lattice_cells(
          std::max({(p1 - p0).length(), (p2 - p1).length(), (p0 - p2).length()}), cell);
      if (n > 1) object_points += lattice_index(n, 0, n) + 1;
    }
    points += object_points;
    triangles += m.triangle_count();
    largest = std::max(largest, object_points);
  }
  // Per point: two values kept; while building, a PointRef (vectors grow to twice their
  // size at worst) and two work items.
  return points * (2 * sizeof(V3f) + 2 * sizeof(PointRef) + 2 * 12) +
         triangles * 2 * sizeof(std::uint32_t) + largest * sizeof(PointRef);
}

IndirectLight::IndirectLight(const Scene& scene, RTCScene rtc, int rays_per_point,
                             int threads)
    : scene_(scene) {
  const float cell = std::max(scene.bounds().size().length() * kCellShare, 1e-6f);
  stores_.resize(scene.objects.size());
  values_.resize(scene.objects.size());
  std::vector<std::vector<PointRef>> points(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Mesh& m = scene.objects[o];
    Store& st = stores_[o];
    auto& pts = points[o];
    for (std::size_t v = 0; v < m.positions.size(); ++v)
      pts.push_back({v, m.positions[v], m.normals[v]});
    st.cells.resize(m.triangle_count());
    st.offset.resize(m.triangle_count());
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const std::uint32_t* idx = &m.indices[3 * t];
      const V3f &p0 = m.positions[idx[0]], &p1 = m.positions[idx[1]],
                &p2 = m.positions[idx[2]];
      const float longest =
          std::max({(p1 - p0).length(), (p2 - p1).length(), (p0 - p2).length()});
      const std::uint32_t n = lattice_cells(longest, cell);
      st.cells[t] = n;
      if (n <= 1) continue;
      st.offset[t] = static_cast<std::uint32_t>(st.lattice_points);
      const V3f &n0 = m.normals[idx[0]], &n1 = m.normals[idx[1]], &n2 = m.normals[idx[2]];
      for (std::uint32_t j = 0; j <= n; ++j)
        for (std::uint32_t i = 0; i + j <= n; ++i) {
          const float u = static_cast<float>(i) / static_cast<float>(n),
                      v = static_cast<float>(j) / static_cast<float>(n);
          V3f nrm = n0 * (1.0f - u - v) + n1 * u + n2 * v;
          nrm = nrm.length() > 0 ? nrm.normalized() : n0;
          pts.push_back({m.positions.size() + st.lattice_points + lattice_index(n, i, j),
                         p0 * (1.0f - u - v) + p1 * u + p2 * v, nrm});
        }
      st.lattice_points += lattice_index(n, 0, n) + 1;
    }
    values_[o].assign(2 * pts.size(), V3f(0, 0, 0));
    points_ += pts.size();
  }
  if (rays_per_point <= 0) return;

  // Work items: (object, point, side), split evenly over threads in fixed batches.
  struct Item {
    std::uint32_t object;
    std::uint32_t entry;  // into points[object]
    bool back;
  };
  std::vector<Item> items;
  items.reserve(2 * points_);
  for (std::uint32_t o = 0; o < scene.objects.size(); ++o)
    for (std::uint32_t k = 0; k < points[o].size(); ++k) {
      items.push_back({o, k, false});
      items.push_back({o, k, true});
    }
  constexpr int kBatch = 256;
  const int batches = static_cast<int>((items.size() + kBatch - 1) / kBatch);
  auto for_items = [&](auto&& f) {
    parallel_for(batches, threads, [&](int b) {
      const std::size_t end =
          std::min(items.size(), static_cast<std::size_t>(b + 1) * kBatch);
      for (std::size_t i = static_cast<std::size_t>(b) * kBatch; i < end; ++i)
        f(items[i]);
    });
  };

  // Pass 1: direct irradiance at every point, on both sides.
  const int shadow_samples = static_cast<int>(std::clamp<std::size_t>(
      kShadowBudget / std::max<std::size_t>(1, items.size()), 4, kMaxShadowSamples));
  const DirectLight direct(scene, rtc, shadow_samples);
  std::vector<std::vector<V3f>> direct_at(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
    direct_at[o].assign(values_[o].size(), V3f(0, 0, 0));
  for_items([&](const Item& it) {
    const PointRef& p = points[it.object][it.entry];
    direct_at[it.object][2 * p.point + (it.back ? 1 : 0)] =
        direct.irradiance(p.position, it.back ? -p.normal : p.normal);
  });

  // Pass 2: gather the light that diffuse surfaces reflect toward each point.
  const auto n = static_cast<std::uint32_t>(
      std::clamp<std::size_t>(kRayBudget / std::max<std::size_t>(1, items.size()), 8,
                              static_cast<std::size_t>(rays_per_point)));
  rays_per_point_ = static_cast<int>(n);
  for_items([&](const Item& it) {
    const PointRef& p = points[it.object][it.entry];
    const V3f nrm = it.back ? -p.normal : p.normal;
    const V3f origin = offset_origin(p.position, nrm);
    V3f sum(0, 0, 0);
    for (std::uint32_t k = 0; k < n; ++k) {
      const V3f d = cosine_hemisphere(hammersley(k, n), nrm);
      const RTCRayHit rh = intersect_incoherent(rtc, origin, d);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
      const Mesh& hm = scene.objects[rh.hit.geomID];
      const Material& mat = scene.materials[hm.material];
      const SurfacePoint hit =
          surface_at(scene, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v, d);
      // Emitters seen from the front are the direct light, already counted per pixel;
      // the back of a one-sided one reflects like any diffuse surface.
      if (mat.kind == MaterialClass::Emissive && (mat.two_sided || hit.entering))
        continue;
      const V3f e = interpolate(hm, stores_[rh.hit.geomID], direct_at[rh.hit.geomID],
                                rh.hit.primID, rh.hit.u, rh.hit.v, hit.back_side);
      sum += mean_albedo(mat) * e * std::numbers::inv_pi_v<float>;
    }
    // Cosine-weighted estimator of irradiance: pi times the mean radiance.
    values_[it.object][2 * p.point + (it.back ? 1 : 0)] =
        sum * (std::numbers::pi_v<float> / static_cast<float>(n));
  });
}

V3f IndirectLight::irradiance(const SurfacePoint& s) const {
  return interpolate(scene_.objects[s.object], stores_[s.object], values_[s.object],
                     s.primitive, s.u, s.v, s.back_side);
}

}  // namespace wt
